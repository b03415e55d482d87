//! Bad model files, bad arguments and singular contact configurations give errors
//! that say what is wrong.

mod common;

use common::{amputee, model_path};
use gaitopt_model::{forward_dynamics, impact, ContactSet, Data, Model, ModelError, Stabilization};

fn shipped() -> String {
    std::fs::read_to_string(model_path("amputee.toml")).unwrap()
}

/// Loads the shipped amputee file with one textual substitution and returns the error.
fn error_after(from: &str, to: &str) -> String {
    let text = shipped();
    assert!(text.contains(from), "fixture text {from:?} not in file");
    let text = text.replacen(from, to, 1);
    match Model::from_toml_str(&text, "edited.toml") {
        Ok(_) => panic!("edited file {from:?} -> {to:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "error {msg:?} does not mention {p:?}");
    }
}

#[test]
fn unknown_key_is_rejected_by_name() {
    let msg = error_after("mass = 50.85", "masss = 50.85");
    assert_mentions(&msg, &["edited.toml", "masss"]);
}

#[test]
fn negative_mass_names_field_value_and_range() {
    let msg = error_after("mass = 7.5", "mass = -7.5");
    assert_mentions(&msg, &["segment 'thigh_bio'.mass", "-7.5", "> 0"]);
}

#[test]
fn unknown_joint_in_a_moment_arm() {
    let msg = error_after("hip_bio = 0.050", "hip_biox = 0.050");
    assert_mentions(
        &msg,
        &[
            "muscle 'iliopsoas_bio'.moment_arms.hip_biox",
            "hip_bio",
            "knee_bio",
        ],
    );
}

#[test]
fn moment_arm_on_the_other_leg() {
    let msg = error_after("hip_bio = 0.050", "hip_pros = 0.050");
    assert_mentions(&msg, &["moment_arms.hip_pros", "a joint of leg 'bio'"]);
}

#[test]
fn unknown_parent() {
    let msg = error_after("parent = \"thigh_bio\"", "parent = \"tigh_bio\"");
    assert_mentions(&msg, &["segment 'shank_bio'.parent", "tigh_bio", "\"hat\""]);
}

#[test]
fn lower_limit_above_upper() {
    let msg = error_after("range = [-1.885, -0.05]", "range = [-0.05, -1.885]");
    assert_mentions(&msg, &["segment 'shank_bio'.range", "lower < upper"]);
}

#[test]
fn duplicate_names() {
    let msg = error_after("name = \"glutei_bio\"", "name = \"iliopsoas_bio\"");
    assert_mentions(
        &msg,
        &["muscle[1].name", "iliopsoas_bio", "not used before"],
    );
    let msg = error_after("name = \"toe_bio\"", "name = \"heel_bio\"");
    assert_mentions(&msg, &["point", "heel_bio"]);
}

#[test]
fn other_invalid_values() {
    assert_mentions(
        &error_after("gravity = 9.81", "gravity = 0.0"),
        &["units.gravity", "> 0"],
    );
    assert_mentions(
        &error_after("torque_limit = 175.0", "torque_limit = -1.0"),
        &["actuator 'ankle_motor'.torque_limit"],
    );
    assert_mentions(
        &error_after(
            "joint = \"ankle_pros\"\ntorque_limit",
            "joint = \"ankle_prosx\"\ntorque_limit",
        ),
        &["actuator 'ankle_motor'.joint", "ankle_prosx"],
    );
    assert_mentions(
        &error_after("heel = \"heel_pros\"", "heel = \"heel_bio\""),
        &["leg 'pros'.heel", "foot_pros"],
    );
    assert_mentions(
        &error_after("v_max = 1.020", "v_max = nan"),
        &["v_max", "NaN"],
    );
    assert_mentions(
        &error_after("inertia = 0.0624", "inertia = 0.0"),
        &["inertia"],
    );
    assert!(Model::from_toml_str("units = 3", "x.toml").is_err());
    let e = Model::from_file(std::path::Path::new("/nonexistent/model.toml")).unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }));
}

#[test]
fn phase_names_are_checked() {
    let model = amputee();
    let set = ContactSet::from_phase_name(&model, "HT0T").unwrap();
    let names: Vec<(String, bool)> = set
        .rows()
        .iter()
        .map(|r| (model.points()[r.point].name.clone(), r.is_normal()))
        .collect();
    let expect = [
        ("heel_bio", false),
        ("heel_bio", true),
        ("toe_bio", true),
        ("toe_pros", false),
        ("toe_pros", true),
    ];
    assert_eq!(names.len(), expect.len());
    for (a, b) in names.iter().zip(expect) {
        assert_eq!((a.0.as_str(), a.1), b);
    }
    assert!(set.contains(model.point_index("toe_pros").unwrap()));
    assert!(!set.contains(model.point_index("heel_pros").unwrap()));
    assert_eq!(set.points().len(), 3);
    for bad in ["HT0", "HX0T", "TH00", "ht0t", "HT0T0"] {
        let e = ContactSet::from_phase_name(&model, bad).unwrap_err();
        assert!(e.to_string().contains(bad), "{e}");
    }
    assert!(ContactSet::none().is_empty());
}

#[test]
fn wrong_lengths_and_non_finite_inputs_are_errors() {
    let model = amputee();
    let mut data = Data::new(&model);
    let q = vec![0.0; 9];
    let qd = vec![0.0; 9];
    let u = vec![0.0; 14];
    let none = ContactSet::none();
    let s = Stabilization::NONE;
    let e = forward_dynamics(&model, &mut data, &q[..8], &qd, &u, &none, s).unwrap_err();
    assert!(matches!(
        e,
        ModelError::Dimension {
            argument: "q",
            expected: 9,
            got: 8
        }
    ));
    let e = forward_dynamics(&model, &mut data, &q, &qd, &u[..13], &none, s).unwrap_err();
    assert!(matches!(
        e,
        ModelError::Dimension {
            argument: "controls",
            ..
        }
    ));
    let mut bad = qd.clone();
    bad[4] = f64::NAN;
    let e = forward_dynamics(&model, &mut data, &q, &bad, &u, &none, s).unwrap_err();
    assert!(matches!(
        e,
        ModelError::NonFinite {
            argument: "qd",
            index: 4,
            ..
        }
    ));
    let e = forward_dynamics(
        &model,
        &mut data,
        &q,
        &qd,
        &u,
        &none,
        Stabilization { alpha: -1.0 },
    )
    .unwrap_err();
    assert!(e.to_string().contains("alpha"), "{e}");
    let e = impact(&model, &mut data, &q, &qd[..3], &none).unwrap_err();
    assert!(matches!(
        e,
        ModelError::Dimension {
            argument: "qd_minus",
            ..
        }
    ));
    // A workspace of another model (one leg only: nq = 6).
    let text = shipped();
    let cut = text.find("[[segment]]\nname = \"thigh_pros\"").unwrap();
    let one_leg = format!(
        "{}{}",
        &text[..cut],
        "[[point]]\nname = \"toe_bio\"\nsegment = \"foot_bio\"\nposition = [0.07, 0.15]\n"
    );
    let other = Model::from_toml_str(&one_leg, "one-leg").unwrap();
    assert_eq!(other.nq(), 6);
    let mut small = Data::<f64>::new(&other);
    assert!(forward_dynamics(&model, &mut small, &q, &qd, &u, &none, s).is_err());
}

#[test]
fn singular_contact_configurations_are_errors_not_nan() {
    let model = amputee();
    let mut data = Data::new(&model);
    let qd = vec![0.0; 9];
    let u = vec![0.0; 14];
    // Foot vertical (ankle dorsiflexed 90 degrees): heel y and toe y rows coincide.
    let mut q = vec![0.0; 9];
    q[1] = 1.0;
    q[5] = std::f64::consts::FRAC_PI_2;
    let flat = ContactSet::from_phase_name(&model, "HT00").unwrap();
    let e =
        forward_dynamics(&model, &mut data, &q, &qd, &u, &flat, Stabilization::NONE).unwrap_err();
    assert!(matches!(e, ModelError::Singular { .. }), "{e}");
    assert!(e.to_string().contains("HT00"));
    assert!(impact(&model, &mut data, &q, &qd, &flat).is_err());
    // Both feet flat with straight knees side by side: the closed loop is at a
    // singularity (the hip cannot move vertically).
    let q = {
        let mut q = vec![0.0; 9];
        q[1] = 1.0;
        q
    };
    let both = ContactSet::from_phase_name(&model, "HTHT").unwrap();
    let e =
        forward_dynamics(&model, &mut data, &q, &qd, &u, &both, Stabilization::NONE).unwrap_err();
    assert!(matches!(e, ModelError::Singular { .. }), "{e}");
    // Slightly bent knees are fine.
    let mut q = q;
    q[3] = 0.1;
    q[4] = -0.2;
    q[5] = 0.1;
    q[6] = 0.1;
    q[7] = -0.2;
    q[8] = 0.1;
    forward_dynamics(&model, &mut data, &q, &qd, &u, &both, Stabilization::NONE).unwrap();
    assert!(data.qdd.iter().all(|v| v.is_finite()));
}
