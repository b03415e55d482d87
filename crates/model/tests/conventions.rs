//! Joint-angle signs and muscle torque directions follow the documented anatomy.

mod common;

use common::{amputee, non_amputee};
use gaitopt_model::{generalized_forces, point_position, Model};

fn torque_of(model: &Model, muscle: &str) -> Vec<f64> {
    let m = model
        .muscles()
        .iter()
        .position(|x| x.name == muscle)
        .unwrap();
    let mut u = vec![0.0; model.n_controls()];
    u[m] = 1.0;
    let mut tau = vec![0.0; model.nq()];
    generalized_forces(model, &u, &mut tau);
    tau
}

#[test]
fn muscle_torques_match_anatomy() {
    for (model, side) in [
        (amputee(), "bio"),
        (amputee(), "pros"),
        (non_amputee(), "left"),
    ] {
        let leg = model
            .legs()
            .iter()
            .find(|l| l.name == side)
            .unwrap()
            .clone();
        let t = |name: &str| torque_of(&model, &format!("{name}_{side}"));
        let (hip, knee, ankle) = (leg.hip, leg.knee, leg.ankle);
        // Vasti extend the knee: positive knee torque.
        assert!(t("vasti")[knee] > 0.0);
        // Hamstrings extend the hip and flex the knee.
        assert!(t("hamstrings")[hip] < 0.0 && t("hamstrings")[knee] < 0.0);
        // Iliopsoas flexes the hip, glutei extend it.
        assert!(t("iliopsoas")[hip] > 0.0);
        assert!(t("glutei")[hip] < 0.0);
        // Rectus femoris flexes the hip and extends the knee.
        assert!(t("rectus_femoris")[hip] > 0.0 && t("rectus_femoris")[knee] > 0.0);
        if side != "pros" {
            // Gastrocnemius flexes the knee and plantarflexes; soleus plantarflexes;
            // tibialis anterior dorsiflexes.
            assert!(t("gastrocnemius")[knee] < 0.0 && t("gastrocnemius")[ankle] < 0.0);
            assert!(t("soleus")[ankle] < 0.0 && t("soleus")[knee] == 0.0);
            assert!(t("tibialis_anterior")[ankle] > 0.0);
        }
        // Muscles act on their own leg's joints only, never on the base.
        for name in model.muscles().iter().filter(|m| m.name.ends_with(side)) {
            let tau = torque_of(&model, &name.name);
            for (k, v) in tau.iter().enumerate() {
                if *v != 0.0 {
                    assert!([hip, knee, ankle].contains(&k), "{} at {k}", name.name);
                }
            }
        }
    }
    // The motor drives the prosthetic ankle with unit gain.
    let model = amputee();
    let mut u = vec![0.0; model.n_controls()];
    u[13] = 0.1;
    let mut tau = vec![0.0; 9];
    generalized_forces(&model, &u, &mut tau);
    assert_eq!(tau, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1]);
}

#[test]
fn joint_angle_signs_follow_the_convention() {
    let model = amputee();
    let pos = |q: &[f64], name: &str| point_position(&model, q, model.point_index(name).unwrap());
    let mut q = vec![0.0; 9];
    // Upright: head above hip, knee and ankle below, sole at y = hip height - 1.
    assert!((pos(&q, "head")[1] - 0.6 / 0.9538).abs() < 1e-14);
    assert!((pos(&q, "knee_bio")[1] + 0.441 / 0.9538).abs() < 1e-14);
    assert!((pos(&q, "heel_bio")[1] + 1.0).abs() < 1e-14);
    assert!(pos(&q, "toe_bio")[0] > 0.0 && pos(&q, "heel_bio")[0] < 0.0);
    // Positive phi_hat leans the trunk backward (CCW): head moves to -x.
    q[2] = 0.2;
    assert!(pos(&q, "head")[0] < 0.0);
    q[2] = 0.0;
    // Hip flexion (+) swings the knee forward.
    q[3] = 0.3;
    assert!(pos(&q, "knee_bio")[0] > 0.0);
    q[3] = 0.0;
    // Knee flexion is negative: the ankle moves backward and the leg shortens.
    q[4] = -0.5;
    assert!(pos(&q, "ankle_bio")[0] < 0.0);
    assert!(pos(&q, "ankle_bio")[1] > -(0.441 + 0.4428) / 0.9538);
    q[4] = 0.0;
    // Dorsiflexion (+) lifts the toe.
    q[5] = 0.2;
    assert!(pos(&q, "toe_bio")[1] > -1.0 + 0.01);
    q[5] = -0.2;
    assert!(pos(&q, "toe_bio")[1] < -1.0 - 0.01);
}
