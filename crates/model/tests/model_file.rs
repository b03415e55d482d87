//! The shipped model files load with the right structure and non-dimensional values.

mod common;

use common::{amputee, close, non_amputee};
use gaitopt_model::Quantity;

#[test]
// The file holds Table S4's rounded numbers, not pi and pi / 2.
#[allow(clippy::approx_constant)]
fn amputee_structure() {
    let m = amputee();
    assert_eq!(m.nq(), 9);
    assert_eq!(
        m.coordinate_names(),
        [
            "x",
            "y",
            "phi_hat",
            "hip_bio",
            "knee_bio",
            "ankle_bio",
            "hip_pros",
            "knee_pros",
            "ankle_pros"
        ]
    );
    assert_eq!(m.segments().len(), 7);
    assert_eq!(m.muscles().len(), 13);
    assert_eq!(m.actuators().len(), 1);
    assert_eq!(m.n_controls(), 14);
    assert_eq!(m.actuators()[0].coordinate, 8);
    let legs: Vec<&str> = m.legs().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(legs, ["bio", "pros"]);
    let pros = &m.legs()[1];
    assert!(pros.prosthesis && !m.legs()[0].prosthesis);
    assert_eq!(m.segments()[pros.foot].name, "foot_pros");
    assert_eq!((pros.hip, pros.knee, pros.ankle), (6, 7, 8));
    assert_eq!(m.point_index("heel_pros"), Some(pros.heel));
    assert_eq!(m.point_index("toe_bio"), Some(m.legs()[0].toe));
    for name in ["hip", "head", "knee_bio", "ankle_pros"] {
        assert!(m.point_index(name).is_some(), "{name}");
    }
    // No muscle crosses the prosthetic ankle.
    assert!(m.muscles().iter().all(|mu| !mu.crosses(8)));
    let limits = m.coordinate_limits();
    assert!(limits[0].0.is_infinite() && limits[2].1.is_infinite());
    assert_eq!(limits[3], (-1.5708, 3.1416));
    assert_eq!(limits[4], (-1.885, -0.05));
    assert_eq!(limits[8], (-0.9599, 0.3491));
}

#[test]
fn non_amputee_structure() {
    let m = non_amputee();
    assert_eq!(m.nq(), 9);
    assert_eq!(m.muscles().len(), 16);
    assert!(m.actuators().is_empty());
    assert_eq!(m.coordinate_names()[6], "hip_left");
    assert!(m.segments().iter().all(|s| !s.prosthesis));
    assert!(m.clone().with_prosthesis_mass_factor(1.2).is_err());
    assert!(m.with_prosthesis_mass_factor(1.0).is_ok());
}

#[test]
fn non_dimensional_values_are_si_over_scales() {
    let m = amputee();
    let u = *m.units();
    let hat = &m.segments()[0];
    assert!(
        (hat.inertia - 0.04725).abs() < 5e-6,
        "HAT inertia {}",
        hat.inertia
    );
    assert!(close(
        hat.inertia,
        3.177 / (73.917 * 0.9538 * 0.9538),
        1e-14
    ));
    assert!(close(hat.mass, 50.85 / 73.917, 1e-14));
    assert!(close(hat.com[0], 0.3155 / 0.9538, 1e-14));
    assert!(close(m.total_mass(), 75.004 / 73.917, 1e-12));
    let foot = &m.segments()[3];
    assert!(close(foot.com[1], 0.0768 / 0.9538, 1e-14));
    assert!(close(
        foot.inertia,
        0.0184 / (73.917 * 0.9538f64.powi(2)),
        1e-14
    ));
    let heel = &m.points()[m.point_index("heel_bio").unwrap()];
    assert!(close(heel.local[0], 0.0734, 1e-3) && close(heel.local[1], -0.0629, 1e-3));
    let sol = &m.muscles()[6];
    assert_eq!(sol.name, "soleus_bio");
    assert!(close(sol.f_iso, 4000.0 / (73.917 * 9.81), 1e-14));
    assert!(close(sol.f_iso, 5.516, 1e-4));
    // v_max = 10 L_ceopt per second (0.055 m for the soleus): the paper's non-dimensional
    // column, 0.1798
    assert!(close(sol.v_max, 0.550 / (9.81f64 * 0.9538).sqrt(), 1e-14));
    assert!(close(sol.v_max, 0.1798, 1e-4));
    assert!(close(
        sol.k_tendon,
        408.2e3 * 0.9538 / (73.917 * 9.81),
        1e-14
    ));
    assert!(close(sol.k_tendon, 536.9, 1e-4));
    assert!(close(sol.moment_arms[5], -0.053 / 0.9538, 1e-14));
    let tau = m.actuators()[0].torque_limit;
    assert!(close(tau, 175.0 / u.torque(), 1e-14));
    assert!((tau - 0.253).abs() < 5e-4);
    assert!(close(u.to_si(Quantity::Torque, tau), 175.0, 1e-14));
    assert_eq!(m.gravity(), 1.0);
    // Leg length is one unit: thigh + shank + foot length.
    let leg: f64 = m.segments()[1..4].iter().map(|s| s.length).sum();
    assert!(close(leg, 1.0, 1e-14));
}

#[test]
fn mass_factor_scales_only_the_prosthetic_foot() {
    let base = amputee();
    let heavy = base.clone().with_prosthesis_mass_factor(1.5).unwrap();
    for (a, b) in base.segments().iter().zip(heavy.segments()) {
        let f = if a.name == "foot_pros" { 1.5 } else { 1.0 };
        assert!(close(b.mass, f * a.mass, 1e-15), "{}", a.name);
        assert!(close(b.inertia, f * a.inertia, 1e-15), "{}", a.name);
        assert_eq!(a.com, b.com);
    }
    assert!(close(
        heavy.total_mass() - base.total_mass(),
        0.5 * 1.087 / 73.917,
        1e-12
    ));
    // Absolute, not compounding.
    let again = heavy.with_prosthesis_mass_factor(0.5).unwrap();
    assert!(close(
        again.segments()[6].mass,
        0.5 * base.segments()[6].mass,
        1e-15
    ));
    assert_eq!(again.prosthesis_mass_factor(), 0.5);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = base.clone().with_prosthesis_mass_factor(bad).unwrap_err();
        assert!(e.to_string().contains("prosthesis_mass_factor"), "{e}");
    }
}
