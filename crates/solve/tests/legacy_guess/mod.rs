//! The built-in guess as it was before the guess family (commit c58b9f5), frozen as the
//! oracle of the test that the family's default member reproduces it bit for bit.
#![allow(clippy::all)]

use gaitopt_transcription::{GaitProblem, Layout, Node};

/// Phase boundaries as fractions of the stride for the paper's phase order (bio heel
/// strike at 0, bio foot flat, pros toe-off, bio heel-off, pros heel strike, pros foot
/// flat, bio toe-off, pros heel-off).
const EVENTS: [f64; 8] = [0.0, 0.04, 0.10, 0.35, 0.50, 0.54, 0.60, 0.85];
/// Duty factor of each leg in the guess.
const DUTY: f64 = 0.6;
/// Foot angle at heel strike and at toe-off, rad.
const FOOT_STRIKE: f64 = 0.25;
const FOOT_TOEOFF: f64 = -0.7;
/// Swing ankle lift, non-dimensional.
const SWING_LIFT: f64 = 0.06;
/// Initial muscle force as a fraction of `F_iso`.
const INITIAL_ACTIVATION: f64 = 0.02;

/// Stride time of the guess for a speed (non-dimensional): 2.9 at the paper's 0.425,
/// slower strides at lower speeds (stride frequency grows with about the square root of
/// speed).
fn guess_stride_time(speed: f64) -> f64 {
    2.9 * (0.425 / speed).sqrt()
}

struct Geometry {
    thigh: f64,
    shank: f64,
    heel: [f64; 2],
    toe: [f64; 2],
}

impl Geometry {
    fn of(problem: &GaitProblem) -> Self {
        let m = &problem.model;
        let leg = &m.legs()[0];
        let seg = |i: usize| m.segments()[i].length;
        let thigh_i = m.segments()[leg.foot]
            .parent
            .and_then(|s| m.segments()[s].parent)
            .expect("leg chain");
        let shank_i = m.segments()[leg.foot].parent.expect("leg chain");
        Self {
            thigh: seg(thigh_i),
            shank: seg(shank_i),
            heel: m.points()[leg.heel].local,
            toe: m.points()[leg.toe].local,
        }
    }

    /// Ground-frame offset of a foot-local point from the ankle at foot angle `phi`.
    fn rotate(local: [f64; 2], phi: f64) -> [f64; 2] {
        let (s, c) = phi.sin_cos();
        // local x = (sin phi, -cos phi), local y = (cos phi, sin phi)
        [local[0] * s + local[1] * c, -local[0] * c + local[1] * s]
    }
}

/// Absolute foot angle and ankle position of one leg at leg-time `tau` in [0, 1) (0 =
/// heel strike) with the flat-foot ankle at `x_a`.
fn foot_pose(g: &Geometry, tau: f64, x_a: f64, stride_len: f64) -> (f64, [f64; 2]) {
    let heel_flat = Geometry::rotate(g.heel, 0.0);
    let toe_flat = Geometry::rotate(g.toe, 0.0);
    let ankle_h = -heel_flat[1];
    let flat = EVENTS[1];
    let heel_off = EVENTS[3];
    let pose_about = |pivot_local: [f64; 2], pivot: [f64; 2], phi: f64| {
        let off = Geometry::rotate(pivot_local, phi);
        (phi, [pivot[0] - off[0], pivot[1] - off[1]])
    };
    let heel_ground = [x_a + heel_flat[0], 0.0];
    let toe_ground = [x_a + toe_flat[0], 0.0];
    if tau < flat {
        let s = tau / flat;
        pose_about(g.heel, heel_ground, FOOT_STRIKE * (1.0 - s))
    } else if tau < heel_off {
        (0.0, [x_a, ankle_h])
    } else if tau < DUTY {
        let s = (tau - heel_off) / (DUTY - heel_off);
        pose_about(g.toe, toe_ground, FOOT_TOEOFF * s)
    } else {
        let s = (tau - DUTY) / (1.0 - DUTY);
        let (phi0, a0) = pose_about(g.toe, toe_ground, FOOT_TOEOFF);
        let (phi1, a1) = pose_about(g.heel, [heel_ground[0] + stride_len, 0.0], FOOT_STRIKE);
        let w = 0.5 - 0.5 * (std::f64::consts::PI * s).cos();
        let phi = phi0 + (phi1 - phi0) * w;
        let x = a0[0] + (a1[0] - a0[0]) * w;
        let y = a0[1] + (a1[1] - a0[1]) * s + SWING_LIFT * (std::f64::consts::PI * s).sin();
        (phi, [x, y])
    }
}

/// Thigh and shank absolute angles placing the ankle at `ankle` from the hip (knee forward).
fn leg_ik(g: &Geometry, hip: [f64; 2], ankle: [f64; 2]) -> (f64, f64) {
    let dx = ankle[0] - hip[0];
    let dy = ankle[1] - hip[1];
    let reach = (g.thigh + g.shank) * 0.998;
    let d = (dx * dx + dy * dy).sqrt().clamp(0.2, reach);
    let line = dx.atan2(-dy);
    let alpha = ((g.thigh.powi(2) + d * d - g.shank.powi(2)) / (2.0 * g.thigh * d))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((g.shank.powi(2) + d * d - g.thigh.powi(2)) / (2.0 * g.shank * d))
        .clamp(-1.0, 1.0)
        .acos();
    (line + alpha, line - beta)
}

/// Generalised coordinates of the guess at time `t` of a stride of duration `period`.
fn coordinates(
    problem: &GaitProblem,
    g: &Geometry,
    t: f64,
    period: f64,
    hip_height: f64,
) -> Vec<f64> {
    let model = &problem.model;
    let v = problem.speed;
    let stride_len = v * period;
    let mut q = vec![0.0; model.nq()];
    let hip = [v * t, hip_height];
    q[0] = hip[0];
    q[1] = hip[1];
    q[2] = 0.0;
    let mid_flat = 0.5 * (EVENTS[1] + EVENTS[3]);
    for (k, leg) in model.legs().iter().enumerate() {
        let shift = k as f64 * 0.5;
        let phase = (t / period - shift).rem_euclid(1.0);
        let cycles = ((t / period - shift) - phase).round();
        // ankle over which the hip passes at mid flat-foot
        let x_a = v * period * (mid_flat + shift) + cycles * stride_len;
        let (phi_f, ankle) = foot_pose(g, phase, x_a, stride_len);
        let (phi_t, phi_s) = leg_ik(g, hip, ankle);
        q[leg.hip] = phi_t - q[2];
        q[leg.knee] = phi_s - phi_t;
        q[leg.ankle] = phi_f - phi_s;
    }
    for (j, &(lo, hi)) in model.coordinate_limits().iter().enumerate() {
        if lo.is_finite() && hi.is_finite() {
            let margin = 0.02 * (hi - lo);
            q[j] = q[j].clamp(lo + margin, hi - margin);
        }
    }
    q
}

/// The built-in guess as a decision vector.
pub fn initial_guess(problem: &GaitProblem, layout: &Layout) -> Vec<f64> {
    let g = Geometry::of(problem);
    let period = guess_stride_time(problem.speed);
    let ankle_h = -Geometry::rotate(g.heel, 0.0)[1];
    let hip_height = ankle_h + 0.93 * (g.thigh + g.shank);
    let mut z = vec![0.0; layout.len()];
    let n_phases = layout.phases;
    let events: Vec<f64> = if n_phases == EVENTS.len() {
        EVENTS.to_vec()
    } else {
        (0..n_phases).map(|k| k as f64 / n_phases as f64).collect()
    };
    let mut starts = Vec::with_capacity(n_phases);
    for k in 0..n_phases {
        let end = if k + 1 < n_phases { events[k + 1] } else { 1.0 };
        z[layout.duration(k)] = (end - events[k]) * period;
        starts.push(events[k] * period);
    }
    let nq = problem.model.nq();
    let nm = problem.model.muscles().len();
    let dt = 1e-5;
    for node in layout.all_nodes() {
        let t = starts[node.phase]
            + node.seg as f64 * z[layout.duration(node.phase)] / layout.segments as f64;
        let q = coordinates(problem, &g, t, period, hip_height);
        let qa = coordinates(problem, &g, t + dt, period, hip_height);
        let qb = coordinates(problem, &g, t - dt, period, hip_height);
        let xs = layout.state(node).start;
        for j in 0..nq {
            z[xs + j] = q[j];
            z[xs + nq + j] = (qa[j] - qb[j]) / (2.0 * dt);
        }
        let cs = layout.controls(node).start;
        for i in 0..layout.nu {
            z[cs + i] = if i < nm { INITIAL_ACTIVATION } else { 0.0 };
        }
    }
    z[layout.state(Node { phase: 0, seg: 0 }).start] = 0.0;
    z
}
