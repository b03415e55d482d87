//! The mass matrix is symmetric, positive definite and agrees with the kinetic energy.

mod common;

use common::{amputee, non_amputee, random_state, rng};
use gaitopt_ad::Dual;
use gaitopt_model::{inverse_dynamics, kinetic_energy, mass_matrix, ContactSet, Data, Model};

/// Plain Cholesky; `None` when a pivot is not positive.
fn cholesky_pivots(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    let mut piv = Vec::new();
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d <= 0.0 {
            return None;
        }
        piv.push(d);
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    Some(piv)
}

fn check(model: &Model, seed: u64) {
    let nq = model.nq();
    let mut data = Data::<f64>::new(model);
    let mut r = rng(seed);
    for _ in 0..50 {
        let (q, qd) = random_state(model, &mut r);
        mass_matrix(model, &mut data, &q).unwrap();
        let m = data.mass_matrix().to_vec();
        for i in 0..nq {
            for j in 0..nq {
                assert_eq!(m[i * nq + j], m[j * nq + i], "asymmetric at ({i},{j})");
            }
        }
        let piv = cholesky_pivots(&m, nq).expect("mass matrix positive definite");
        assert!(piv.iter().all(|&p| p > 1e-6), "pivots {piv:?}");
        // d(KE)/d(qd) = M qd, computed through the segment velocities instead.
        let qdd: Vec<Dual<9>> = qd
            .iter()
            .enumerate()
            .map(|(i, &v)| Dual::variable(v, i))
            .collect();
        let qq: Vec<Dual<9>> = q.iter().map(|&v| Dual::constant(v)).collect();
        let ke = kinetic_energy(model, &qq, &qdd);
        for i in 0..nq {
            let mqd: f64 = (0..nq).map(|j| m[i * nq + j] * qd[j]).sum();
            assert!(
                (ke.eps[i] - mqd).abs() < 1e-12,
                "row {i}: {} vs {mqd}",
                ke.eps[i]
            );
        }
        let ke_m: f64 = 0.5
            * (0..nq)
                .map(|i| qd[i] * (0..nq).map(|j| m[i * nq + j] * qd[j]).sum::<f64>())
                .sum::<f64>();
        assert!((ke.re - ke_m).abs() < 1e-12);
        // Inverse dynamics is linear in qdd with slope M.
        let zero = vec![0.0; nq];
        let mut h = vec![0.0; nq];
        let mut t = vec![0.0; nq];
        inverse_dynamics(
            model,
            &mut data,
            &q,
            &qd,
            &zero,
            &ContactSet::none(),
            &[],
            &mut h,
        )
        .unwrap();
        let e3: Vec<f64> = (0..nq).map(|k| if k == 3 { 1.0 } else { 0.0 }).collect();
        inverse_dynamics(
            model,
            &mut data,
            &q,
            &qd,
            &e3,
            &ContactSet::none(),
            &[],
            &mut t,
        )
        .unwrap();
        for i in 0..nq {
            assert!((t[i] - h[i] - m[i * nq + 3]).abs() < 1e-12);
        }
    }
}

#[test]
fn amputee_mass_matrix_is_symmetric_positive_definite_and_matches_kinetic_energy() {
    check(&amputee(), 1);
}

#[test]
fn non_amputee_mass_matrix_is_symmetric_positive_definite_and_matches_kinetic_energy() {
    check(&non_amputee(), 2);
}

#[test]
fn translational_block_is_total_mass() {
    let model = amputee();
    let mut data = Data::<f64>::new(&model);
    let (q, _) = random_state(&model, &mut rng(3));
    mass_matrix(&model, &mut data, &q).unwrap();
    let m = data.mass_matrix();
    assert!((m[0] - model.total_mass()).abs() < 1e-15);
    assert!((m[10] - model.total_mass()).abs() < 1e-15);
    assert_eq!(m[1], 0.0);
}
