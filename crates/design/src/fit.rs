//! A phase-based impedance law fitted to the optimal torque: `τ = -K_k (θ - θ0_k) -
//! B_k θ̇` with its parameters switched at the gait events of the prosthetic foot.
//!
//! The controller's phases are the runs of the solution's contact phases with the same
//! prosthesis-foot contact (the last two letters of the phase code): heel only (`H0`),
//! flat foot (`HT`), toe only (`0T`) and swing (`00`); a run that wraps round the end of
//! the stride joins the one at its start. Each phase is entered at a gait event of the
//! prosthetic foot (heel strike, toe-down, heel-off, toe-off).
//!
//! The law is linear in `(K, K θ0, B)`: per phase, `τ ≈ a θ + b + c θ̇` with `K = -a`,
//! `B = -c`, `θ0 = b / K`, solved by time-weighted linear least squares (trapezoid
//! weights of the phase's samples, so that the fit is of the time integral, not of where
//! samples happen to be dense). The normal equations are solved through the eigen-
//! decomposition of their (column-scaled) 3×3 matrix; a direction with an eigenvalue below
//! [`RANK_TOLERANCE`] of the largest is dropped (minimum-norm solution) and the phase is
//! marked rank-deficient: then `K`, `θ0` and `B` are not separately determined by the
//! optimal trajectory (e.g. an angle that sits on its bound).

use crate::profile::{Profile, TIME_EPS_S};
use serde::{Deserialize, Serialize};

/// Relative eigenvalue below which a direction of the normal equations is dropped.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// The fitted law of one controller phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseFit {
    /// The prosthesis-foot contact code (`H0`, `HT`, `0T`, `00`).
    pub code: String,
    /// Its name (`heel contact`, `flat foot`, `toe contact`, `swing`).
    pub name: String,
    /// The gait event that starts it.
    pub entered_at: String,
    /// The solution's contact phases it covers, in stride order.
    pub solution_phases: Vec<String>,
    /// Start, % of the stride (from the first solution phase's start).
    pub start_percent: f64,
    /// End, % of the stride (above 100 when it wraps round the stride's end).
    pub end_percent: f64,
    /// Stiffness `K`, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// Equilibrium angle `θ0`, rad (`None` when `K` is 0).
    pub equilibrium_rad: Option<f64>,
    /// The same in degrees.
    pub equilibrium_deg: Option<f64>,
    /// Damping `B`, N m s/rad.
    pub damping_nm_s_per_rad: f64,
    /// Coefficient of determination (time-weighted).
    pub r_squared: f64,
    /// RMS error (time-weighted), N m.
    pub rms_error_nm: f64,
    /// Whether the least-squares problem was rank-deficient (see the module doc).
    pub rank_deficient: bool,
}

/// The whole fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpedanceFit {
    /// One law per controller phase, in stride order.
    pub phases: Vec<PhaseFit>,
    /// R² of the piecewise law over the whole stride.
    pub r_squared: f64,
    /// RMS error over the whole stride, N m.
    pub rms_error_nm: f64,
    /// The fitted torque at every sample, N m.
    pub fitted_torque_nm: Vec<f64>,
}

/// A controller phase: which samples, which solution phases.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerPhase {
    /// Contact code of the prosthetic foot.
    pub code: String,
    /// Indices into the profile's phases, in stride order.
    pub phases: Vec<usize>,
}

/// The controller phases of a profile (see the module doc). A phase name shorter than
/// four letters counts as one code of its own.
pub fn controller_phases(p: &Profile) -> Vec<ControllerPhase> {
    let code = |name: &str| -> String {
        if name.len() == 4 {
            name[2..].to_string()
        } else {
            name.to_string()
        }
    };
    let mut out: Vec<ControllerPhase> = Vec::new();
    for (k, ph) in p.phases.iter().enumerate() {
        let c = code(&ph.name);
        match out.last_mut() {
            Some(last) if last.code == c => last.phases.push(k),
            _ => out.push(ControllerPhase {
                code: c,
                phases: vec![k],
            }),
        }
    }
    if out.len() > 1 && out[0].code == out[out.len() - 1].code {
        let last = out.pop().unwrap_or_else(|| unreachable!());
        let mut phases = last.phases;
        phases.extend(&out[0].phases);
        out[0].phases = phases;
        out.rotate_left(1);
    }
    out
}

fn describe(code: &str) -> (&'static str, &'static str) {
    match code {
        "H0" => ("heel contact", "prosthesis heel strike"),
        "HT" => ("flat foot", "prosthesis toe-down"),
        "0T" => ("toe contact", "prosthesis heel-off"),
        "00" => ("swing", "prosthesis toe-off"),
        _ => ("phase", "phase start"),
    }
}

/// Fits the law to the profile's torque, one law per controller phase.
pub fn fit(p: &Profile) -> ImpedanceFit {
    law_over(p, |_, w| solve(p, w))
}

/// The given law (per controller-phase code: stiffness N m/rad, equilibrium rad or `None`
/// with zero stiffness, damping N m s/rad), e.g. an impedance prosthesis's optimised one,
/// against the profile's torque: its torque at every sample's state, R² and RMS error per
/// phase and over the stride. A phase whose code the law lacks gets zero torque.
pub fn evaluate(p: &Profile, law: &[(String, f64, Option<f64>, f64)]) -> ImpedanceFit {
    law_over(p, |g, _| {
        let coef = law
            .iter()
            .find(|(code, ..)| *code == g.code)
            .map_or([0.0; 3], |&(_, k, theta0, b)| {
                [-k, k * theta0.unwrap_or(0.0), -b]
            });
        (coef, false)
    })
}

/// One law per controller phase, `τ = a θ + b + c θ̇` with `([a, b, c], rank-deficient)`
/// from `coefficients(phase, its time weights)`, and how well it matches the torque.
fn law_over(
    p: &Profile,
    mut coefficients: impl FnMut(&ControllerPhase, &[f64]) -> ([f64; 3], bool),
) -> ImpedanceFit {
    let groups = controller_phases(p);
    let mut fitted = vec![0.0; p.len()];
    let mut phases = Vec::new();
    for g in &groups {
        let in_group: Vec<bool> = p.phase.iter().map(|k| g.phases.contains(k)).collect();
        let w = weights(p, &in_group);
        let (coef, deficient) = coefficients(g, &w);
        for i in 0..p.len() {
            if in_group[i] {
                fitted[i] = coef[0] * p.theta[i] + coef[1] + coef[2] * p.omega[i];
            }
        }
        let (r2, rms) = goodness(&p.tau, &fitted, &w);
        let k = -coef[0];
        let theta0 = (k.abs() > 1e-9).then(|| coef[1] / k);
        let (name, event) = describe(&g.code);
        let first = &p.phases[g.phases[0]];
        let span: f64 = g.phases.iter().map(|&k| p.phases[k].duration_s).sum();
        let start = 100.0 * first.start_s / p.stride_time_s;
        phases.push(PhaseFit {
            code: g.code.clone(),
            name: name.into(),
            entered_at: event.into(),
            solution_phases: g.phases.iter().map(|&k| p.phases[k].name.clone()).collect(),
            start_percent: start,
            end_percent: start + 100.0 * span / p.stride_time_s,
            stiffness_nm_per_rad: k,
            equilibrium_rad: theta0,
            equilibrium_deg: theta0.map(f64::to_degrees),
            damping_nm_s_per_rad: -coef[2],
            r_squared: r2,
            rms_error_nm: rms,
            rank_deficient: deficient,
        });
    }
    let all = weights(p, &vec![true; p.len()]);
    let (r2, rms) = goodness(&p.tau, &fitted, &all);
    ImpedanceFit {
        phases,
        r_squared: r2,
        rms_error_nm: rms,
        fitted_torque_nm: fitted,
    }
}

/// Trapezoid weights of the samples in the group (an interval counts when both ends are
/// in it and it has a length).
fn weights(p: &Profile, in_group: &[bool]) -> Vec<f64> {
    let mut w = vec![0.0; p.len()];
    for i in 1..p.len() {
        let dt = p.t[i] - p.t[i - 1];
        if in_group[i] && in_group[i - 1] && dt > TIME_EPS_S {
            w[i - 1] += 0.5 * dt;
            w[i] += 0.5 * dt;
        }
    }
    w
}

/// Weighted R² and RMS error of `fit` against `y`.
fn goodness(y: &[f64], fit: &[f64], w: &[f64]) -> (f64, f64) {
    let sw: f64 = w.iter().sum();
    if sw <= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = y.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / sw;
    let ss_res: f64 = (0..y.len()).map(|i| w[i] * (y[i] - fit[i]).powi(2)).sum();
    let ss_tot: f64 = (0..y.len()).map(|i| w[i] * (y[i] - mean).powi(2)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        f64::NAN
    };
    (r2, (ss_res / sw).sqrt())
}

/// Weighted least squares for `τ ≈ a θ + b + c θ̇`: `([a, b, c], rank-deficient)`.
#[allow(clippy::needless_range_loop)] // 3×3 normal equations read best with indices
fn solve(p: &Profile, w: &[f64]) -> ([f64; 3], bool) {
    let cols = |i: usize| [p.theta[i], 1.0, p.omega[i]];
    let mut scale = [0.0; 3];
    for i in 0..p.len() {
        let x = cols(i);
        for j in 0..3 {
            scale[j] += w[i] * x[j] * x[j];
        }
    }
    let scale = scale.map(|s| if s > 0.0 { s.sqrt() } else { 1.0 });
    let mut a = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for i in 0..p.len() {
        let x = cols(i);
        for j in 0..3 {
            rhs[j] += w[i] * x[j] / scale[j] * p.tau[i];
            for k in 0..3 {
                a[j][k] += w[i] * x[j] / scale[j] * x[k] / scale[k];
            }
        }
    }
    let (vals, vecs) = jacobi_eigen(a);
    let top = vals.iter().copied().fold(0.0, f64::max);
    let mut z = [0.0; 3];
    let mut deficient = false;
    for m in 0..3 {
        if top <= 0.0 || vals[m] <= RANK_TOLERANCE * top {
            deficient = true;
            continue;
        }
        let proj: f64 = (0..3).map(|j| vecs[j][m] * rhs[j]).sum::<f64>() / vals[m];
        for j in 0..3 {
            z[j] += proj * vecs[j][m];
        }
    }
    (
        [z[0] / scale[0], z[1] / scale[1], z[2] / scale[2]],
        deficient,
    )
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3×3 matrix, by cyclic Jacobi.
#[allow(clippy::needless_range_loop)] // the rotation indexes rows and columns
fn jacobi_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..100 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let diag = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}
