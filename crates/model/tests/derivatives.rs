//! Exact Jacobians of the dynamics and the impact map against central finite
//! differences, and dual-number runs against the f64 run.

mod common;

use common::{amputee, non_amputee, random_controls, random_state, rng};
use gaitopt_ad::Dual;
use gaitopt_model::{
    forward_dynamics, forward_dynamics_jacobian, forward_dynamics_weighted_jacobian, impact,
    impact_jacobian, ContactSet, Data, DynamicsJacobian, ImpactJacobian, JacobianWorkspace, Model,
    Stabilization,
};

const H: f64 = 1e-6;
const TOL: f64 = 1e-6;

/// Checks `analytic` (row-major, `rows x cols`) against central differences of `f`.
fn check_fd(
    what: &str,
    x: &[f64],
    analytic: &[f64],
    rows: usize,
    mut f: impl FnMut(&[f64]) -> Vec<f64>,
) {
    let cols = x.len();
    assert_eq!(analytic.len(), rows * cols, "{what}: size");
    let scale = 1.0 + analytic.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut xp = x.to_vec();
    for j in 0..cols {
        xp[j] = x[j] + H;
        let fp = f(&xp);
        xp[j] = x[j] - H;
        let fm = f(&xp);
        xp[j] = x[j];
        for i in 0..rows {
            let num = (fp[i] - fm[i]) / (2.0 * H);
            let a = analytic[i * cols + j];
            assert!(
                (a - num).abs() <= TOL * scale,
                "{what}: d[{i}]/d[{j}] analytic {a} vs finite difference {num}"
            );
        }
    }
}

fn check_dynamics(model: &Model, phases: &[&str], alpha: f64, seed: u64) {
    let nq = model.nq();
    let nu = model.n_controls();
    let mut ws = JacobianWorkspace::new(model);
    let mut out = DynamicsJacobian::default();
    let mut data = Data::new(model);
    let mut r = rng(seed);
    let stab = Stabilization { alpha };
    for phase in phases {
        let set = ContactSet::from_phase_name(model, phase).unwrap();
        for _ in 0..3 {
            let (q, qd) = random_state(model, &mut r);
            let u = random_controls(model, &mut r);
            forward_dynamics_jacobian(model, &mut ws, &q, &qd, &u, &set, stab, &mut out).unwrap();
            forward_dynamics(model, &mut data, &q, &qd, &u, &set, stab).unwrap();
            assert_eq!(out.qdd, data.qdd);
            assert_eq!(out.forces, data.contact_forces);
            let x: Vec<f64> = q.iter().chain(&qd).chain(&u).copied().collect();
            let mut eval = |x: &[f64], forces: bool| {
                forward_dynamics(
                    model,
                    &mut data,
                    &x[..nq],
                    &x[nq..2 * nq],
                    &x[2 * nq..],
                    &set,
                    stab,
                )
                .unwrap();
                if forces {
                    data.contact_forces.clone()
                } else {
                    data.qdd.clone()
                }
            };
            check_fd(&format!("{phase} qdd"), &x, &out.d_qdd, nq, |x| {
                eval(x, false)
            });
            check_fd(
                &format!("{phase} forces"),
                &x,
                &out.d_forces,
                set.n_rows(),
                |x| eval(x, true),
            );
            assert_eq!(x.len(), 2 * nq + nu);
        }
    }
}

#[test]
fn dynamics_jacobian_matches_finite_differences_amputee() {
    check_dynamics(
        &amputee(),
        &["HT0T", "0T00", "H00T", "0000", "HTHT"],
        0.0,
        41,
    );
}

#[test]
fn dynamics_jacobian_with_baumgarte_matches_finite_differences() {
    check_dynamics(&amputee(), &["HT0T", "00HT"], 5.0, 42);
}

#[test]
fn dynamics_jacobian_matches_finite_differences_non_amputee() {
    check_dynamics(&non_amputee(), &["0THT", "H000"], 0.0, 43);
}

/// The amputee plus a toe segment on each foot: `nq = 11`, so the dual passes need
/// more than one chunk of directions, and the tree is not the one of the paper.
fn with_toes() -> Model {
    let mut text = std::fs::read_to_string(common::model_path("amputee.toml")).unwrap();
    for side in ["bio", "pros"] {
        text.push_str(&format!(
            "\n[[segment]]\nname = \"toes_{side}\"\nparent = \"foot_{side}\"\njoint = \"mtp_{side}\"\n\
             joint_position = [0.07, 0.12]\nrest_angle_deg = 90.0\nrange = [-0.5, 0.5]\n\
             mass = 0.2\ninertia = 0.0005\ncom = [0.02, 0.01]\nlength = 0.04\n"
        ));
    }
    let m = Model::from_toml_str(&text, "with-toes").unwrap();
    assert_eq!(m.nq(), 11);
    m
}

#[test]
fn dynamics_jacobian_matches_finite_differences_on_a_larger_tree() {
    check_dynamics(&with_toes(), &["HT0T", "0000"], 1.0, 46);
}

#[test]
fn impact_jacobian_matches_finite_differences() {
    check_impact(&amputee(), 44);
    check_impact(&with_toes(), 47);
}

fn check_impact(model: &Model, seed: u64) {
    let model = model.clone();
    let nq = model.nq();
    let mut ws = JacobianWorkspace::new(&model);
    let mut out = ImpactJacobian::default();
    let mut data = Data::new(&model);
    let mut r = rng(seed);
    for phase in ["H00T", "HT0T", "0TH0", "0THT", "H000"] {
        let set = ContactSet::from_phase_name(&model, phase).unwrap();
        for _ in 0..3 {
            let (q, qd) = random_state(&model, &mut r);
            impact_jacobian(&model, &mut ws, &q, &qd, &set, &mut out).unwrap();
            impact(&model, &mut data, &q, &qd, &set).unwrap();
            assert_eq!(out.qd_plus, data.qd_plus);
            assert_eq!(out.impulses, data.impulses);
            let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
            let mut eval = |x: &[f64], imp: bool| {
                impact(&model, &mut data, &x[..nq], &x[nq..], &set).unwrap();
                if imp {
                    data.impulses.clone()
                } else {
                    data.qd_plus.clone()
                }
            };
            check_fd(&format!("{phase} qd_plus"), &x, &out.d_qd_plus, nq, |x| {
                eval(x, false)
            });
            check_fd(
                &format!("{phase} impulses"),
                &x,
                &out.d_impulses,
                set.n_rows(),
                |x| eval(x, true),
            );
        }
    }
}

#[test]
fn dual_run_equals_f64_run_and_its_derivatives_equal_the_jacobian() {
    let model = amputee();
    let nq = model.nq();
    let nu = model.n_controls();
    let mut r = rng(45);
    let set = ContactSet::from_phase_name(&model, "HT0T").unwrap();
    let stab = Stabilization { alpha: 2.0 };
    let (q, qd) = random_state(&model, &mut r);
    let u = random_controls(&model, &mut r);
    let mut data = Data::new(&model);
    forward_dynamics(&model, &mut data, &q, &qd, &u, &set, stab).unwrap();
    let mut dd = Data::<Dual<18>>::new(&model);
    let dq: Vec<Dual<18>> = (0..nq).map(|k| Dual::variable(q[k], k)).collect();
    let dqd: Vec<Dual<18>> = (0..nq).map(|k| Dual::variable(qd[k], nq + k)).collect();
    let du: Vec<Dual<18>> = u.iter().map(|&v| Dual::constant(v)).collect();
    forward_dynamics(&model, &mut dd, &dq, &dqd, &du, &set, stab).unwrap();
    let mut ws = JacobianWorkspace::new(&model);
    let mut jac = DynamicsJacobian::default();
    forward_dynamics_jacobian(&model, &mut ws, &q, &qd, &u, &set, stab, &mut jac).unwrap();
    let ncol = 2 * nq + nu;
    for k in 0..nq {
        assert!((dd.qdd[k].re - data.qdd[k]).abs() <= 1e-12 * (1.0 + data.qdd[k].abs()));
        for j in 0..2 * nq {
            let a = jac.d_qdd[k * ncol + j];
            assert!(
                (dd.qdd[k].eps[j] - a).abs() <= 1e-9 * (1.0 + a.abs()),
                "qdd[{k}]/x[{j}]"
            );
        }
    }
    for (rr, f) in dd.contact_forces.iter().enumerate() {
        assert!((f.re - data.contact_forces[rr]).abs() <= 1e-12 * (1.0 + f.re.abs()));
        for j in 0..2 * nq {
            let a = jac.d_forces[rr * ncol + j];
            assert!(
                (f.eps[j] - a).abs() <= 1e-9 * (1.0 + a.abs()),
                "f[{rr}]/x[{j}]"
            );
        }
    }
    // The impact map in duals, too.
    let mut di = Data::<Dual<18>>::new(&model);
    impact(&model, &mut di, &dq, &dqd, &set).unwrap();
    impact(&model, &mut data, &q, &qd, &set).unwrap();
    for k in 0..nq {
        assert!((di.qd_plus[k].re - data.qd_plus[k]).abs() <= 1e-12);
    }
}

/// `w' J` from the adjoint form against the same product of the full Jacobian, for
/// several weight vectors at once (the form the Hessian's dynamics curvature uses).
fn check_weighted(model: &Model, phases: &[&str], alpha: f64, seed: u64) {
    use rand::Rng;
    let nq = model.nq();
    let nu = model.n_controls();
    let ncol = 2 * nq + nu;
    let mut ws = JacobianWorkspace::new(model);
    let mut full = DynamicsJacobian::default();
    let mut weighted = Vec::new();
    let mut r = rng(seed);
    let stab = Stabilization { alpha };
    for phase in phases {
        let set = ContactSet::from_phase_name(model, phase).unwrap();
        let nr = set.n_rows();
        let (q, qd) = random_state(model, &mut r);
        let u = random_controls(model, &mut r);
        let m = 3;
        let w: Vec<f64> = (0..m * (nq + nr)).map(|_| r.gen_range(-1.0..1.0)).collect();
        forward_dynamics_weighted_jacobian(
            model,
            &mut ws,
            &q,
            &qd,
            &u,
            &set,
            stab,
            &w,
            &mut weighted,
        )
        .unwrap();
        forward_dynamics_jacobian(model, &mut ws, &q, &qd, &u, &set, stab, &mut full).unwrap();
        assert_eq!(weighted.len(), m * ncol);
        for (i, wi) in w.chunks(nq + nr).enumerate() {
            for c in 0..ncol {
                let expect: f64 = (0..nq)
                    .map(|k| wi[k] * full.d_qdd[k * ncol + c])
                    .sum::<f64>()
                    + (0..nr)
                        .map(|k| wi[nq + k] * full.d_forces[k * ncol + c])
                        .sum::<f64>();
                let got = weighted[i * ncol + c];
                assert!(
                    (got - expect).abs() <= 1e-9 * (1.0 + expect.abs()),
                    "{phase}: weight {i}, column {c}: adjoint form {got}, from the Jacobian {expect}"
                );
            }
        }
        // a weight vector of the wrong length is refused
        assert!(forward_dynamics_weighted_jacobian(
            model,
            &mut ws,
            &q,
            &qd,
            &u,
            &set,
            stab,
            &w[1..],
            &mut weighted
        )
        .is_err());
    }
}

#[test]
fn weighted_dynamics_jacobian_equals_the_weighted_full_jacobian() {
    check_weighted(&amputee(), &["HT0T", "0T00", "0000", "HTHT"], 5.0, 47);
    check_weighted(&with_toes(), &["HT0T", "0000"], 1.0, 48);
}
