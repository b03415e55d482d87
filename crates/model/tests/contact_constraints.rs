//! With contact constraints active, contact points keep zero velocity, the contact
//! forces do no work, and the equations of motion hold.

mod common;

use common::{amputee, random_controls, random_state, rk4_step, rng};
use gaitopt_model::{
    forward_dynamics, generalized_forces, impact, inverse_dynamics, kinetic_energy,
    linear_momentum, point_state, potential_energy, Axis, ContactSet, Data, Model, Stabilization,
};

/// Velocities consistent with the contact set (projected by the impact map).
fn consistent(model: &Model, q: &[f64], qd: &[f64], set: &ContactSet) -> Vec<f64> {
    let mut d = Data::new(model);
    impact(model, &mut d, q, qd, set).unwrap();
    d.qd_plus.clone()
}

fn row_velocity(model: &Model, q: &[f64], qd: &[f64], set: &ContactSet, r: usize) -> f64 {
    let row = set.rows()[r];
    let s = point_state(model, q, qd, row.point);
    match row.axis {
        Axis::X => s[2],
        Axis::Y => s[3],
    }
}

fn run(phase: &str, seed: u64) {
    let model = amputee();
    let set = ContactSet::from_phase_name(&model, phase).unwrap();
    let mut data = Data::new(&model);
    let u = vec![0.0; model.n_controls()];
    let (mut q, qd0) = random_state(&model, &mut rng(seed));
    let mut qd = consistent(&model, &q, &qd0, &set);
    let e0 = kinetic_energy(&model, &q, &qd) + potential_energy(&model, &q);
    let dt = 5e-4;
    let mut max_v: f64 = 0.0;
    let mut max_power: f64 = 0.0;
    for _ in 0..400 {
        rk4_step(
            &model,
            &mut data,
            &mut q,
            &mut qd,
            &u,
            &set,
            Stabilization::NONE,
            dt,
        )
        .unwrap();
        forward_dynamics(&model, &mut data, &q, &qd, &u, &set, Stabilization::NONE).unwrap();
        let mut power = 0.0;
        for r in 0..set.n_rows() {
            let v = row_velocity(&model, &q, &qd, &set, r);
            max_v = max_v.max(v.abs());
            power += data.contact_forces[r] * v;
        }
        max_power = max_power.max(power.abs());
    }
    let e1 = kinetic_energy(&model, &q, &qd) + potential_energy(&model, &q);
    assert!(max_v < 1e-8, "{phase}: contact velocity drifted to {max_v}");
    assert!(max_power < 1e-8, "{phase}: contact power {max_power}");
    assert!((e1 - e0).abs() < 1e-7, "{phase}: energy {e0} -> {e1}");
    assert!(
        kinetic_energy(&model, &q, &qd) > 1e-3,
        "{phase}: nothing moved"
    );
}

#[test]
fn double_support_ht0t_keeps_contact_points_still() {
    run("HT0T", 21);
}

#[test]
fn single_toe_support_0t00_keeps_contact_point_still() {
    run("0T00", 22);
}

#[test]
fn heel_strike_h00t_keeps_contact_points_still() {
    run("H00T", 23);
}

#[test]
fn accelerations_and_forces_satisfy_the_equations_of_motion() {
    let model = amputee();
    let nq = model.nq();
    let mut data = Data::new(&model);
    let mut r = rng(24);
    for phase in ["HT0T", "0T00", "0THT", "0000", "HT00"] {
        let set = ContactSet::from_phase_name(&model, phase).unwrap();
        let (q, qd) = random_state(&model, &mut r);
        let u = random_controls(&model, &mut r);
        let stab = Stabilization { alpha: 3.0 };
        forward_dynamics(&model, &mut data, &q, &qd, &u, &set, stab).unwrap();
        let (qdd, f) = (data.qdd.clone(), data.contact_forces.clone());
        assert_eq!(f.len(), set.n_rows());
        let mut lhs = vec![0.0; nq];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &set, &f, &mut lhs).unwrap();
        let mut tau = vec![0.0; nq];
        generalized_forces(&model, &u, &mut tau);
        for k in 0..nq {
            assert!(
                (lhs[k] - tau[k]).abs() < 1e-10,
                "{phase} row {k}: {} vs {}",
                lhs[k],
                tau[k]
            );
        }
        // Baumgarte row: a + 2 alpha v + alpha^2 y = 0, by finite differences in time.
        let h = 1e-6;
        for (i, row) in set.rows().iter().enumerate() {
            let plus: Vec<f64> = (0..nq).map(|k| qd[k] + h * qdd[k]).collect();
            let qp: Vec<f64> = (0..nq).map(|k| q[k] + h * qd[k]).collect();
            let minus: Vec<f64> = (0..nq).map(|k| qd[k] - h * qdd[k]).collect();
            let qm: Vec<f64> = (0..nq).map(|k| q[k] - h * qd[k]).collect();
            let sp = point_state(&model, &qp, &plus, row.point);
            let sm = point_state(&model, &qm, &minus, row.point);
            let s0 = point_state(&model, &q, &qd, row.point);
            let (a, v, c) = match row.axis {
                Axis::X => ((sp[2] - sm[2]) / (2.0 * h), s0[2], 0.0),
                Axis::Y => ((sp[3] - sm[3]) / (2.0 * h), s0[3], s0[1]),
            };
            let res = a + 2.0 * stab.alpha * v + stab.alpha * stab.alpha * c;
            assert!(res.abs() < 1e-5, "{phase} row {i}: residual {res}");
        }
    }
}

#[test]
fn contact_forces_change_the_linear_momentum() {
    // Newton for the whole body: sum f = dp/dt + m g e_y, with dp/dt by central
    // differences along the computed motion.
    let model = amputee();
    let nq = model.nq();
    let mut data = Data::new(&model);
    let mut r = rng(25);
    for phase in ["HTHT", "HT0T", "0T00", "00H0"] {
        let set = ContactSet::from_phase_name(&model, phase).unwrap();
        let (q, qd) = random_state(&model, &mut r);
        let u = random_controls(&model, &mut r);
        forward_dynamics(&model, &mut data, &q, &qd, &u, &set, Stabilization::NONE).unwrap();
        let qdd = data.qdd.clone();
        let (mut fx, mut fy) = (0.0, 0.0);
        for (row, f) in set.rows().iter().zip(&data.contact_forces) {
            match row.axis {
                Axis::X => fx += f,
                Axis::Y => fy += f,
            }
        }
        let h = 1e-5;
        let at = |s: f64| {
            let qs: Vec<f64> = (0..nq)
                .map(|k| q[k] + s * qd[k] + 0.5 * s * s * qdd[k])
                .collect();
            let vs: Vec<f64> = (0..nq).map(|k| qd[k] + s * qdd[k]).collect();
            linear_momentum(&model, &qs, &vs)
        };
        let (pp, pm) = (at(h), at(-h));
        let dp = [(pp[0] - pm[0]) / (2.0 * h), (pp[1] - pm[1]) / (2.0 * h)];
        let mg = model.total_mass() * model.gravity();
        assert!(
            (fx - dp[0]).abs() < 1e-6,
            "{phase}: fx {fx} vs dp/dt {}",
            dp[0]
        );
        assert!(
            (fy - mg - dp[1]).abs() < 1e-6,
            "{phase}: fy - mg {} vs dp/dt {}",
            fy - mg,
            dp[1]
        );
        assert!(set.is_empty() || fy.abs() > 1e-3);
    }
}
