//! Prosthesis cost models: instantaneous cost rates of the ankle motor.
//!
//! - Torque-squared with torque rate (eq. 4, the main model): `(tau / r)² + eps (taudot / r)²`.
//! - Torque-squared (SI eq. S1): `(tau / r)²`.
//! - Absolute mechanical work (SI eq. S2): rate `|tau omega|`, whose integral is the
//!   prosthesis work counted positive in both directions (a motor that does not recover
//!   energy). The paper writes this term `|W_pros|`; reading it as the magnitude of the net
//!   work over a stride would make equal positive and negative work free, so this crate takes
//!   the absolute power. The absolute value is smoothed as `abs_δ(x) = sqrt(x² + δ²)` with
//!   `δ = smoothing.power_width` (see [`crate::smooth`]).
//!
//! `tau` is the motor torque (units `M g l`), `taudot` its rate (`M g l / sqrt(l/g)`),
//! `omega` the prosthetic-ankle angular velocity (`1 / sqrt(l/g)`), and `r` the scaling
//! constant of eq. 4, non-dimensional (units `l`). The torque costs are in units of
//! `(M g)²`, the work cost in units of power: the paper adds both to the human cost as
//! non-dimensional numbers, and `r` sets their relative weight.

use crate::smooth::{self, Smoothing};
use gaitopt_ad::Scalar;

/// Default scaling constant `r` of eq. 4, in metres. The paper calls `r` "a typical muscle
/// moment arm" and does not give its value; 0.05 m is the size of the ankle muscles'
/// moment arms in Table S3 (37 and 53 mm). Divide by the length scale `l` before use
/// ([`ProsthesisCostParams::from_metres`]).
pub const DEFAULT_R_METRES: f64 = 0.05;

/// Default weight `eps` of the torque-rate term in eq. 4 (non-dimensional, in units of the
/// squared time scale `l / g`).
pub const DEFAULT_EPSILON: f64 = 0.01;

/// Parameters of the prosthesis cost models (non-dimensional).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProsthesisCostParams {
    /// Scaling constant `r` of eq. 4, in units of the length scale `l`.
    pub r: f64,
    /// Weight `eps` of the torque-rate term of eq. 4.
    pub epsilon: f64,
}

impl ProsthesisCostParams {
    /// Parameters from `r` in metres and the model's length scale `l` in metres, with the
    /// default `eps`.
    pub fn from_metres(r_metres: f64, length_scale_metres: f64) -> Self {
        Self {
            r: r_metres / length_scale_metres,
            epsilon: DEFAULT_EPSILON,
        }
    }

    /// Checks `r` finite and positive and `epsilon` finite and non-negative.
    pub fn validate(&self) -> Result<(), ProsthesisCostParamsError> {
        if !(self.r.is_finite() && self.r > 0.0) {
            return Err(ProsthesisCostParamsError {
                field: "r",
                value: self.r,
                allowed: "finite and > 0",
            });
        }
        if !(self.epsilon.is_finite() && self.epsilon >= 0.0) {
            return Err(ProsthesisCostParamsError {
                field: "epsilon",
                value: self.epsilon,
                allowed: "finite and >= 0",
            });
        }
        Ok(())
    }
}

/// A [`ProsthesisCostParams`] field outside its allowed range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("prosthesis cost parameter {field} = {value} is invalid: must be {allowed}")]
pub struct ProsthesisCostParamsError {
    /// The field's name.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The allowed range.
    pub allowed: &'static str,
}

/// Torque-squared cost rate with torque-rate penalty, `(tau / r)² + eps (taudot / r)²` (eq. 4).
#[inline]
pub fn torque_and_rate_squared<S: Scalar>(params: &ProsthesisCostParams, tau: S, taudot: S) -> S {
    let t = tau / params.r;
    let td = taudot / params.r;
    t * t + td * td * params.epsilon
}

/// Torque-squared cost rate `(tau / r)²` (SI eq. S1).
#[inline]
pub fn torque_squared<S: Scalar>(params: &ProsthesisCostParams, tau: S) -> S {
    let t = tau / params.r;
    t * t
}

/// Absolute mechanical power `|tau omega|`, smoothed as `sqrt((tau omega)² + δ²)` with
/// `δ = smoothing.power_width` (SI eq. S2; exact for `δ = 0`).
#[inline]
pub fn absolute_power<S: Scalar>(tau: S, omega: S, smoothing: &Smoothing) -> S {
    smooth::abs(tau * omega, smoothing.power_width)
}

/// The prosthesis cost model paired with each human cost model (see
/// [`crate::CostModel::prosthesis`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ProsthesisCost {
    /// [`torque_and_rate_squared`] (with Alexander-Minetti).
    TorqueAndRateSquared,
    /// [`torque_squared`] (with scaled force-squared).
    TorqueSquared,
    /// [`absolute_power`] (with work-based).
    AbsoluteWork,
}

impl ProsthesisCost {
    /// Name for reports: `torque-and-rate-squared`, `torque-squared` or `absolute-work`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::TorqueAndRateSquared => "torque-and-rate-squared",
            Self::TorqueSquared => "torque-squared",
            Self::AbsoluteWork => "absolute-work",
        }
    }

    /// Cost rate of this model; each model reads only the inputs it needs.
    #[inline]
    pub fn rate<S: Scalar>(
        self,
        params: &ProsthesisCostParams,
        tau: S,
        taudot: S,
        omega: S,
        smoothing: &Smoothing,
    ) -> S {
        match self {
            Self::TorqueAndRateSquared => torque_and_rate_squared(params, tau, taudot),
            Self::TorqueSquared => torque_squared(params, tau),
            Self::AbsoluteWork => absolute_power(tau, omega, smoothing),
        }
    }
}

impl std::fmt::Display for ProsthesisCost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: ProsthesisCostParams = ProsthesisCostParams {
        r: 0.05,
        epsilon: 0.01,
    };

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{a} != {b}");
    }

    #[test]
    fn hand_values() {
        // tau / r = 2, taudot / r = 10: 4 + 0.01 * 100.
        close(torque_and_rate_squared(&P, 0.1, 0.5), 5.0);
        close(torque_and_rate_squared(&P, -0.1, -0.5), 5.0);
        close(torque_squared(&P, 0.1), 4.0);
        close(absolute_power(0.1, -3.0, &Smoothing::EXACT), 0.3);
        close(absolute_power(-0.1, -3.0, &Smoothing::EXACT), 0.3);
        close(
            absolute_power(0.0, 2.0, &Smoothing::default()),
            Smoothing::default().power_width,
        );
        let s = Smoothing::EXACT;
        close(
            ProsthesisCost::TorqueAndRateSquared.rate(&P, 0.1, 0.5, 9.0, &s),
            5.0,
        );
        close(
            ProsthesisCost::TorqueSquared.rate(&P, 0.1, 0.5, 9.0, &s),
            4.0,
        );
        close(
            ProsthesisCost::AbsoluteWork.rate(&P, 0.1, 0.5, 2.0, &s),
            0.2,
        );
    }

    #[test]
    fn from_metres_and_validate() {
        let p = ProsthesisCostParams::from_metres(DEFAULT_R_METRES, 0.9538);
        close(p.r, 0.05 / 0.9538);
        close(p.epsilon, 0.01);
        assert!(p.validate().is_ok());
        let bad = ProsthesisCostParams { r: 0.0, ..p };
        assert!(bad.validate().unwrap_err().to_string().contains("r = 0"));
        let bad = ProsthesisCostParams {
            epsilon: f64::NAN,
            ..p
        };
        assert!(bad.validate().unwrap_err().to_string().contains("epsilon"));
    }
}
