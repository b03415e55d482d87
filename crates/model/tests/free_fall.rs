//! A passive model in flight conserves energy and angular momentum about its centre of
//! mass, and its linear momentum changes at rate `m g`.

mod common;

use common::{amputee, random_state, rk4_step, rng};
use gaitopt_model::{
    angular_momentum_about, center_of_mass, kinetic_energy, linear_momentum, potential_energy,
    ContactSet, Data, Stabilization,
};

#[test]
fn passive_flight_conserves_energy_and_momenta() {
    let model = amputee();
    let m = model.total_mass();
    let g = model.gravity();
    let mut data = Data::new(&model);
    let u = vec![0.0; model.n_controls()];
    let none = ContactSet::none();
    let mut r = rng(11);
    for _ in 0..3 {
        let (mut q, mut qd) = random_state(&model, &mut r);
        for v in qd.iter_mut() {
            *v *= 2.0;
        }
        let e0 = kinetic_energy(&model, &q, &qd) + potential_energy(&model, &q);
        let p0 = linear_momentum(&model, &q, &qd);
        let h0 = angular_momentum_about(&model, &q, &qd, center_of_mass(&model, &q));
        let dt = 1e-3;
        let steps = 500;
        for _ in 0..steps {
            rk4_step(
                &model,
                &mut data,
                &mut q,
                &mut qd,
                &u,
                &none,
                Stabilization::NONE,
                dt,
            )
            .unwrap();
        }
        let t = dt * steps as f64;
        let e1 = kinetic_energy(&model, &q, &qd) + potential_energy(&model, &q);
        let p1 = linear_momentum(&model, &q, &qd);
        let h1 = angular_momentum_about(&model, &q, &qd, center_of_mass(&model, &q));
        assert!(
            (e1 - e0).abs() < 1e-8 * (1.0 + e0.abs()),
            "energy {e0} -> {e1}"
        );
        assert!((p1[0] - p0[0]).abs() < 1e-9, "px {} -> {}", p0[0], p1[0]);
        assert!(
            (p1[1] - (p0[1] - m * g * t)).abs() < 1e-9,
            "py {} -> {}",
            p0[1],
            p1[1]
        );
        assert!((h1 - h0).abs() < 1e-9, "H_com {h0} -> {h1}");
        // The trajectory really moved.
        assert!(kinetic_energy(&model, &q, &qd) > 0.01);
    }
}
