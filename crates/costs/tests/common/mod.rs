//! Fixtures shared by the integration tests.
#![allow(dead_code)]

use gaitopt_costs::MuscleParams;

/// Base scales of docs/model.md section 1.
pub const MASS: f64 = 73.917;
pub const LENGTH: f64 = 0.9538;
pub const GRAVITY: f64 = 9.81;

/// Table S3 (F_iso N, v_max m/s = 10 L_ceopt per second, k_tendon N/mm), non-dimensionalised.
pub fn table_s3() -> Vec<(&'static str, MuscleParams)> {
    let rows = [
        ("iliopsoas", 1500.0, 1.020, 264.1),
        ("glutei", 3000.0, 2.000, 477.7),
        ("hamstrings", 3000.0, 1.040, 224.6),
        ("rectus femoris", 1200.0, 0.810, 75.37),
        ("vasti", 7000.0, 0.930, 784.8),
        ("gastrocnemius", 3000.0, 0.550, 178.6),
        ("soleus", 4000.0, 0.550, 408.2),
        ("tibialis anterior", 2500.0, 0.820, 197.2),
    ];
    let force = MASS * GRAVITY;
    let speed = (GRAVITY * LENGTH).sqrt();
    rows.iter()
        .map(|&(name, f, v, k)| {
            (
                name,
                MuscleParams {
                    f_iso: f / force,
                    v_max: v / speed,
                    k_tendon: k * 1000.0 * LENGTH / force,
                },
            )
        })
        .collect()
}

/// Central finite difference of `f` along coordinate `i` at `x`.
pub fn central_difference(f: &dyn Fn(&[f64]) -> f64, x: &[f64], i: usize, h: f64) -> f64 {
    let mut xp = x.to_vec();
    let mut xm = x.to_vec();
    xp[i] += h;
    xm[i] -= h;
    (f(&xp) - f(&xm)) / (2.0 * h)
}
