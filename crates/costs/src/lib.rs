//! Cost models of gaitopt: the human metabolic cost rates, the prosthesis cost rates, and
//! the muscle activation and feasibility constraints they rest on.
//!
//! This crate owns the formulas of docs/model.md sections 3 (muscle state) and 5 (costs): the
//! fibre velocity through a series tendon, the activation implied by the linear
//! force-velocity relation and its constraints, the three human cost models
//! (Alexander-Minetti, scaled force-squared, work-based) as per-muscle cost **rates**, the
//! three matching prosthesis cost rates, and the one smoothing used for their non-smooth
//! terms. It does not own the model (muscle parameters, moment arms, the conversion of SI
//! units: `gaitopt-model`), nor time integration, the weighting `lambda` or the stride time
//! of eq. 1 (`gaitopt-transcription`). Everything is generic over
//! [`gaitopt_ad::Scalar`] and branches only on values, so `Dual` numbers give exact
//! derivatives.
//!
//! # Units
//! All quantities are non-dimensional: forces in `M g`, lengths in `l`, velocities in
//! `sqrt(g l)`, time in `sqrt(l / g)`, torques in `M g l`, power in `M g^1.5 l^0.5`.
//!
//! # Formulas
//! Stride cost rate (eq. 1, computed by the caller):
//! `Cdot = (lambda C_met + (1 - lambda) C_pros) / T_stride`, `C = integral of a rate`.
//!
//! Muscle state ([`muscle`]; docs/model.md section 3, eq. 3):
//! - `v_fibre = v_mtu + Fdot / k_tendon` (elastic) or `v_mtu` (rigid), shortening positive;
//! - `vbar = v_fibre / v_max`;
//! - `a = F / (F_iso max_δ(1 - vbar, m))` (linear force-velocity relation, safe denominator);
//! - `0 <= a <= 1` as `F >= 0`, `F - F_iso (1 - vbar) <= 0`, `vbar - vbar_max <= 0`.
//!
//! Human cost rates per muscle ([`human`], units of power):
//! - Alexander-Minetti (eq. 2, Figure S2): `(psi(a) + a phi(vbar)) F_iso v_max`,
//!   `psi(a) = 0.05 (a + a²)`, `phi(v) = 0.1 + 0.9 v⁺ + 0.2 v⁻ + 9 v⁺ v⁺`;
//! - scaled force-squared (SI eq. S1): `(F / F_iso)² F_iso v_max`;
//! - work-based (SI eq. S2): `4 P⁺ + 0.83 P⁻`, `P = F v_fibre`.
//!
//! Prosthesis cost rates ([`prosthesis`]):
//! - eq. 4: `(tau / r)² + eps (taudot / r)²`, `eps = 0.01`;
//! - SI eq. S1: `(tau / r)²`;
//! - SI eq. S2: `|tau omega|`.
//!
//! [`CostModel`] pairs them: `alexander-minetti` with eq. 4, `force-squared` with
//! `(tau / r)²`, `work` with `|tau omega|`.
//!
//! # Smoothing
//! Positive parts, negative parts and absolute values are replaced by
//! `pos_δ(x) = (x + sqrt(x² + δ²)) / 2`, `neg_δ(x) = pos_δ(-x)`,
//! `abs_δ(x) = sqrt(x² + δ²)` ([`smooth`]), which are infinitely differentiable with
//! second derivative at most `1 / (2δ)` (`1 / δ` for `abs_δ`) and satisfy
//! `pos_δ - neg_δ = x` exactly. The widths live in [`Smoothing`]: `δ_v = 1e-3` on the
//! normalised fibre velocity `vbar` (muscle terms) and `δ_P = 1e-4` on the prosthesis
//! power `tau omega`. On a gait-like test trajectory (Table S3 muscles, one stride) the
//! integrated cost changes by 0.002% (Alexander-Minetti), 0 (force-squared, which has no
//! kink), 0.004% (work-based muscles) and 0.03% (prosthesis work); the torque costs have no
//! kink (test `smoothing_effect`). [`Smoothing::EXACT`] gives the non-smooth values for
//! reports.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cost_model;
pub mod human;
pub mod muscle;
pub mod prosthesis;
pub mod smooth;

pub use cost_model::{CostModel, ParseCostModelError};
pub use human::{human_cost_rate, human_cost_rates, LengthMismatch};
pub use muscle::{
    activation, fibre_velocity, ActivationConstraints, MuscleParams, MuscleParamsError,
    MuscleState, Tendon, DEFAULT_VBAR_MAX,
};
pub use prosthesis::{
    ProsthesisCost, ProsthesisCostParams, ProsthesisCostParamsError, DEFAULT_EPSILON,
    DEFAULT_R_METRES,
};
pub use smooth::{Smoothing, SmoothingError};

/// Any error of this crate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// Unknown cost model name.
    #[error(transparent)]
    ParseCostModel(#[from] ParseCostModelError),
    /// Invalid smoothing settings.
    #[error(transparent)]
    Smoothing(#[from] SmoothingError),
    /// Invalid muscle parameters.
    #[error(transparent)]
    MuscleParams(#[from] MuscleParamsError),
    /// Invalid prosthesis cost parameters.
    #[error(transparent)]
    ProsthesisCostParams(#[from] ProsthesisCostParamsError),
    /// Slices of different lengths.
    #[error(transparent)]
    LengthMismatch(#[from] LengthMismatch),
}
