//! The smoothing of positive parts and absolute values changes the integrated cost of a
//! gait-like trajectory by a negligible amount for every cost model.
//!
//! The trajectory: one stride of the paper's asymmetric optimum's length (2.876
//! non-dimensional), the eight muscles of Table S3 with bursts of force (zero between
//! bursts, as in optimal gaits), muscle-tendon velocities of one and two cycles per stride
//! crossing zero several times, an elastic or rigid tendon, and a prosthesis torque with a
//! stance push-off, a small swing torque and an ankle velocity crossing zero.

mod common;

use common::table_s3;
use gaitopt_costs::{
    human_cost_rates, CostModel, MuscleState, ProsthesisCostParams, Smoothing, Tendon,
};
use std::f64::consts::TAU;

const STRIDE: f64 = 2.876;
const SAMPLES: usize = 20_000;

/// A smooth force burst `peak * sin²` over `[start, start + width)` of the stride (as
/// fractions), zero elsewhere; returns value and time derivative at `t`.
fn burst(t: f64, start: f64, width: f64, peak: f64) -> (f64, f64) {
    let s = (t / STRIDE - start).rem_euclid(1.0);
    if s >= width {
        return (0.0, 0.0);
    }
    let w = std::f64::consts::PI / width;
    let (sin, cos) = (w * s).sin_cos();
    (peak * sin * sin, peak * 2.0 * sin * cos * w / STRIDE)
}

/// Per muscle: (force bursts as (start, width, peak / F_iso), v_mtu amplitudes of the
/// first and second harmonic as fractions of v_max, phases).
#[allow(clippy::type_complexity)]
fn patterns() -> Vec<(Vec<(f64, f64, f64)>, f64, f64, f64, f64)> {
    vec![
        (vec![(0.45, 0.25, 0.35)], 0.30, 0.10, 0.3, 1.1),
        (vec![(0.95, 0.30, 0.25)], 0.15, 0.05, 1.9, 0.4),
        (vec![(0.80, 0.35, 0.30)], 0.25, 0.10, 2.6, 0.9),
        (
            vec![(0.40, 0.15, 0.20), (0.90, 0.15, 0.10)],
            0.35,
            0.15,
            0.8,
            2.2,
        ),
        (vec![(0.98, 0.20, 0.30)], 0.20, 0.12, 4.0, 3.0),
        (vec![(0.10, 0.40, 0.40)], 0.25, 0.08, 5.1, 0.2),
        (vec![(0.05, 0.45, 0.50)], 0.20, 0.06, 5.3, 0.7),
        (
            vec![(0.55, 0.20, 0.15), (0.95, 0.10, 0.20)],
            0.30,
            0.10,
            2.0,
            4.1,
        ),
    ]
}

fn integrated_human_cost(model: CostModel, tendon: Tendon, smoothing: &Smoothing) -> f64 {
    let muscles = table_s3();
    let params: Vec<_> = muscles.iter().map(|(_, p)| *p).collect();
    let pats = patterns();
    let dt = STRIDE / SAMPLES as f64;
    let mut per_muscle = vec![0.0; params.len()];
    let mut total = 0.0;
    for k in 0..SAMPLES {
        let t = k as f64 * dt;
        let phase = TAU * t / STRIDE;
        let states: Vec<_> = params
            .iter()
            .zip(&pats)
            .map(|(p, (bursts, a1, a2, p1, p2))| {
                let (mut f, mut fdot) = (0.0, 0.0);
                for &(start, width, peak) in bursts {
                    let (v, d) = burst(t, start, width, peak * p.f_iso);
                    f += v;
                    fdot += d;
                }
                let v_mtu = p.v_max * (a1 * (phase + p1).sin() + a2 * (2.0 * phase + p2).sin());
                MuscleState::new(p, tendon, f, fdot, v_mtu)
            })
            .collect();
        total +=
            human_cost_rates(model, &params, &states, smoothing, &mut per_muscle).unwrap() * dt;
    }
    total
}

fn integrated_prosthesis_cost(model: CostModel, smoothing: &Smoothing) -> f64 {
    let params = ProsthesisCostParams::from_metres(0.05, common::LENGTH);
    let dt = STRIDE / SAMPLES as f64;
    let mut total = 0.0;
    for k in 0..SAMPLES {
        let t = k as f64 * dt;
        let phase = TAU * t / STRIDE;
        // Stance plantarflexion torque peaking at 0.15 (about 100 N m), a swing dorsiflexion
        // torque of 0.005, and an ankle velocity of a few rad per time unit.
        let (push, push_rate) = burst(t, 0.0, 0.6, -0.15);
        let (swing, swing_rate) = burst(t, 0.62, 0.35, 0.005);
        let tau = push + swing;
        let taudot = push_rate + swing_rate;
        let omega = 1.5 * (phase + 0.9).sin() + 0.8 * (2.0 * phase + 0.3).sin();
        total += model.prosthesis_rate(&params, tau, taudot, omega, smoothing) * dt;
    }
    total
}

#[test]
fn smoothing_changes_integrated_costs_by_less_than_half_a_percent() {
    let smooth = Smoothing::default();
    for model in CostModel::ALL {
        for tendon in [Tendon::Elastic, Tendon::Rigid] {
            let exact = integrated_human_cost(model, tendon, &Smoothing::EXACT);
            let smoothed = integrated_human_cost(model, tendon, &smooth);
            let rel = smoothed / exact - 1.0;
            println!("human {model} {tendon:?}: exact {exact:.6e}, smoothed {smoothed:.6e}, relative {rel:.2e}");
            assert!(exact > 0.0);
            assert!(rel.abs() < 5e-3, "{model} {tendon:?}: {rel}");
        }
        let exact = integrated_prosthesis_cost(model, &Smoothing::EXACT);
        let smoothed = integrated_prosthesis_cost(model, &smooth);
        let rel = smoothed / exact - 1.0;
        println!(
            "prosthesis {}: exact {exact:.6e}, smoothed {smoothed:.6e}, relative {rel:.2e}",
            model.prosthesis()
        );
        assert!(exact > 0.0);
        assert!(rel.abs() < 5e-3, "{model} prosthesis: {rel}");
    }
}

/// The trajectory is a fair test: muscles stay within the activation bounds and the
/// velocities cross zero, so the smoothed kinks are visited.
#[test]
fn trajectory_is_feasible_and_crosses_zero_velocity() {
    let muscles = table_s3();
    let pats = patterns();
    let dt = STRIDE / SAMPLES as f64;
    for ((name, p), (bursts, a1, a2, p1, p2)) in muscles.iter().zip(&pats) {
        let (mut pos, mut neg, mut max_a) = (0, 0, 0.0f64);
        for k in 0..SAMPLES {
            let t = k as f64 * dt;
            let phase = TAU * t / STRIDE;
            let (mut f, mut fdot) = (0.0, 0.0);
            for &(start, width, peak) in bursts {
                let (v, d) = burst(t, start, width, peak * p.f_iso);
                f += v;
                fdot += d;
            }
            let v_mtu = p.v_max * (a1 * (phase + p1).sin() + a2 * (2.0 * phase + p2).sin());
            let s = MuscleState::new(p, Tendon::Elastic, f, fdot, v_mtu);
            let c = s.activation_constraints(p, gaitopt_costs::DEFAULT_VBAR_MAX);
            assert!(
                c.force_velocity <= 0.0 && c.shortening_velocity <= 0.0,
                "{name} at t = {t}"
            );
            max_a = max_a.max(s.activation(p, &Smoothing::EXACT));
            if s.vbar > 0.0 {
                pos += 1
            } else {
                neg += 1
            }
        }
        assert!(
            pos > SAMPLES / 10 && neg > SAMPLES / 10,
            "{name}: {pos} {neg}"
        );
        assert!(max_a > 0.1, "{name}: peak activation {max_a}");
    }
}
