//! Fixtures shared by the integration tests.
#![allow(dead_code, clippy::needless_range_loop)]

use gaitopt_model::{forward_dynamics, ContactSet, Data, Model, ModelError, Stabilization};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// Path of a model file in `configs/models`.
pub fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/models")
        .join(name)
}

/// The amputee model as shipped.
pub fn amputee() -> Model {
    Model::from_file(&model_path("amputee.toml")).expect("amputee.toml loads")
}

/// The non-amputee model as shipped.
pub fn non_amputee() -> Model {
    Model::from_file(&model_path("non-amputee.toml")).expect("non-amputee.toml loads")
}

/// A seeded generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random plausible walking posture and velocity.
pub fn random_state(model: &Model, rng: &mut impl Rng) -> (Vec<f64>, Vec<f64>) {
    let nq = model.nq();
    let mut q = vec![0.0; nq];
    q[0] = rng.gen_range(-1.0..1.0);
    q[1] = rng.gen_range(0.8..1.05);
    q[2] = rng.gen_range(-0.3..0.3);
    for leg in model.legs() {
        q[leg.hip] = rng.gen_range(-0.5..0.8);
        q[leg.knee] = rng.gen_range(-1.2..-0.1);
        q[leg.ankle] = rng.gen_range(-0.5..0.3);
    }
    let qd = (0..nq).map(|_| rng.gen_range(-1.0..1.0)).collect();
    (q, qd)
}

/// Random controls: muscle forces in `[0, f_iso / 2]`, actuator torques within half
/// their bound.
pub fn random_controls(model: &Model, rng: &mut impl Rng) -> Vec<f64> {
    let mut u: Vec<f64> = model
        .muscles()
        .iter()
        .map(|m| rng.gen_range(0.0..0.5 * m.f_iso))
        .collect();
    for a in model.actuators() {
        u.push(rng.gen_range(-0.5..0.5) * a.torque_limit);
    }
    u
}

/// One RK4 step of the constrained dynamics with constant controls.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step(
    model: &Model,
    data: &mut Data<f64>,
    q: &mut [f64],
    qd: &mut [f64],
    u: &[f64],
    contacts: &ContactSet,
    stab: Stabilization,
    dt: f64,
) -> Result<(), ModelError> {
    let n = q.len();
    let mut f = |q: &[f64], qd: &[f64]| -> Result<Vec<f64>, ModelError> {
        forward_dynamics(model, data, q, qd, u, contacts, stab)?;
        Ok(data.qdd.clone())
    };
    let add = |a: &[f64], b: &[f64], h: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + h * y).collect()
    };
    let k1q = qd.to_vec();
    let k1v = f(q, qd)?;
    let k2q = add(qd, &k1v, dt / 2.0);
    let k2v = f(&add(q, &k1q, dt / 2.0), &k2q)?;
    let k3q = add(qd, &k2v, dt / 2.0);
    let k3v = f(&add(q, &k2q, dt / 2.0), &k3q)?;
    let k4q = add(qd, &k3v, dt);
    let k4v = f(&add(q, &k3q, dt), &k4q)?;
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
    Ok(())
}

/// `|a - b| <= tol * (1 + |b|)`.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}
