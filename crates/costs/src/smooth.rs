//! Smooth positive part, negative part, absolute value and floor.
//!
//! Every non-smooth term in the costs is written with one function, the smooth positive part
//!
//! ```text
//! pos_δ(x) = (x + sqrt(x² + δ²)) / 2,   neg_δ(x) = pos_δ(-x),   abs_δ(x) = pos_δ(x) + neg_δ(x) = sqrt(x² + δ²)
//! ```
//!
//! and the floor `max_δ(x, m) = m + pos_δ(x - m)`. Properties used by the rest of the crate:
//! `pos_δ(x) > 0` and `pos_δ(x) - neg_δ(x) = x` exactly; `pos_δ` is convex, infinitely
//! differentiable, `0 < pos_δ' < 1`, `0 < pos_δ'' <= 1 / (2δ)` (at `x = 0`); its error
//! `pos_δ(x) - max(x, 0)` is largest at `x = 0`, where it is `δ/2`, and falls off as
//! `δ² / (4|x|)`. `δ = 0` gives the exact, non-smooth functions (for reports).
//!
//! For `x < 0` the positive part is evaluated as `δ² / (2 (sqrt(x² + δ²) - x))`, which is
//! the same function written without the cancellation of `x + sqrt(x² + δ²)`.

use gaitopt_ad::Scalar;
use serde::{Deserialize, Serialize};

/// Widths of the smooth positive part used by the cost models, and the floor of the
/// force-velocity factor used by the activation.
///
/// Each width is in the units of the quantity it smooths, so that one number means the same
/// thing for every muscle: the muscle terms smooth the normalised fibre velocity
/// `vbar = v_fibre / v_max`, the prosthesis work term smooths the non-dimensional power
/// `tau * omega`. The defaults change the integrated cost of a gait-like trajectory by
/// less than 0.03% for every model (see the crate's `smoothing_effect` test).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Smoothing {
    /// Width `δ_v` of the positive and negative parts of the normalised fibre velocity `vbar`
    /// (dimensionless, in units of the muscle's `v_max`); used by the Alexander-Minetti `phi`,
    /// the work-based cost and the activation's floor. `0` is exact. Default `1e-3`
    /// (largest curvature `1 / (2 δ_v) = 500`).
    pub velocity_width: f64,
    /// Width `δ_P` of the absolute value of the prosthesis power `tau * omega`
    /// (non-dimensional power, unit `M g^1.5 l^0.5`, about 2.2 kW for a 74 kg, 0.95 m
    /// person); used by the prosthesis work cost. `0` is exact. Default `1e-4` (0.2 W).
    /// Its error is at most `δ_P` per unit time where the power is near zero, so it should
    /// stay about 100 times below the stride-mean absolute prosthesis power (0.046 in the
    /// test trajectory); lower it for gaits with very small prosthesis power.
    pub power_width: f64,
    /// Smallest value of the force-velocity factor `1 - vbar` in the activation
    /// `a = F / (F_iso (1 - vbar))` (dimensionless). It only acts at infeasible points
    /// (`vbar` near or above 1) and must be positive and below `1 - vbar_max`. Default `0.01`.
    pub force_velocity_floor: f64,
}

impl Default for Smoothing {
    fn default() -> Self {
        Self {
            velocity_width: 1e-3,
            power_width: 1e-4,
            force_velocity_floor: 0.01,
        }
    }
}

impl Smoothing {
    /// The exact, non-smooth functions (widths zero, default floor): for reporting costs of a
    /// solution, not for an optimiser.
    pub const EXACT: Self = Self {
        velocity_width: 0.0,
        power_width: 0.0,
        force_velocity_floor: 0.01,
    };

    /// The same smoothing with both widths multiplied by `factor` (the floor unchanged): the
    /// smoother problem of a homotopy stage, whose optimum the narrow problem starts from.
    pub fn widened(&self, factor: f64) -> Self {
        Self {
            velocity_width: self.velocity_width * factor,
            power_width: self.power_width * factor,
            ..*self
        }
    }

    /// Checks every field: widths finite and `>= 0`, floor finite and in `(0, 1)`.
    pub fn validate(&self) -> Result<(), SmoothingError> {
        let check_width = |field: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(SmoothingError {
                    field,
                    value,
                    allowed: "finite and >= 0",
                })
            }
        };
        check_width("velocity_width", self.velocity_width)?;
        check_width("power_width", self.power_width)?;
        let floor = self.force_velocity_floor;
        if !(floor.is_finite() && floor > 0.0 && floor < 1.0) {
            return Err(SmoothingError {
                field: "force_velocity_floor",
                value: floor,
                allowed: "in (0, 1)",
            });
        }
        Ok(())
    }
}

/// A [`Smoothing`] field outside its allowed range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("smoothing.{field} = {value} is invalid: must be {allowed}")]
pub struct SmoothingError {
    /// The field's name.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The allowed range.
    pub allowed: &'static str,
}

/// Smooth positive part `pos_δ(x) = (x + sqrt(x² + δ²)) / 2`; exact `max(x, 0)` for `δ = 0`.
#[inline]
pub fn pos<S: Scalar>(x: S, delta: f64) -> S {
    if delta == 0.0 {
        return if x.value() > 0.0 { x } else { S::zero() };
    }
    let s = (x * x + delta * delta).sqrt();
    if x.value() >= 0.0 {
        (x + s) * 0.5
    } else {
        S::from_f64(0.5 * delta * delta) / (s - x)
    }
}

/// Smooth negative part `neg_δ(x) = pos_δ(-x)` (non-negative: the magnitude of `x < 0`).
#[inline]
pub fn neg<S: Scalar>(x: S, delta: f64) -> S {
    pos(-x, delta)
}

/// Smooth absolute value `abs_δ(x) = pos_δ(x) + neg_δ(x) = sqrt(x² + δ²)`; exact `|x|` for
/// `δ = 0`.
#[inline]
pub fn abs<S: Scalar>(x: S, delta: f64) -> S {
    if delta == 0.0 {
        x.abs()
    } else {
        (x * x + delta * delta).sqrt()
    }
}

/// Smooth floor `max_δ(x, m) = m + pos_δ(x - m)`: always `> m` for `δ > 0`, equal to `x`
/// up to `δ² / (4 (x - m))` well above the floor.
#[inline]
pub fn floor<S: Scalar>(x: S, min: f64, delta: f64) -> S {
    pos(x - min, delta) + min
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_values() {
        let d = 0.1;
        // pos(0) = δ/2, pos(±δ) = (±δ + δ√2) / 2.
        assert!((pos(0.0, d) - 0.05).abs() < 1e-15);
        assert!((pos(d, d) - d * (1.0 + 2f64.sqrt()) / 2.0).abs() < 1e-15);
        assert!((pos(-d, d) - d * (2f64.sqrt() - 1.0) / 2.0).abs() < 1e-15);
        assert!((neg(-d, d) - pos(d, d)).abs() < 1e-15);
        assert!((abs(0.3, d) - (0.09f64 + 0.01).sqrt()).abs() < 1e-15);
        assert!((floor(0.0, 0.2, d) - (0.2 + pos(-0.2, d))).abs() < 1e-15);
    }

    #[test]
    fn exact_when_width_is_zero() {
        for x in [-2.0, -1e-12, 0.0, 1e-12, 3.0] {
            assert_eq!(pos(x, 0.0), x.max(0.0));
            assert_eq!(neg(x, 0.0), (-x).max(0.0));
            assert_eq!(abs(x, 0.0), x.abs());
        }
    }

    #[test]
    fn positive_part_minus_negative_part_is_the_argument() {
        for i in -400..=400 {
            let x = f64::from(i) * 0.0125;
            assert!((pos(x, 1e-3) - neg(x, 1e-3) - x).abs() < 1e-14, "x = {x}");
            assert!(pos(x, 1e-3) > 0.0);
        }
    }

    /// The form used for x < 0 avoids cancellation: far from zero the value is still the
    /// positive number δ² / (4|x|) rather than 0 or a rounding error.
    #[test]
    fn negative_side_has_no_cancellation() {
        let d = 1e-3;
        let x = -1e4;
        let expected = d * d / (4.0 * 1e4);
        assert!((pos(x, d) - expected).abs() < 1e-6 * expected);
    }

    /// The curvature is bounded by `1 / (2δ)` (`1 / δ` for `abs`), reached at `x = 0`:
    /// checked with finite differences of the exact first derivative.
    #[test]
    fn second_derivative_is_bounded() {
        use gaitopt_ad::Dual;
        let d = 1e-3;
        let slope = |f: fn(Dual<1>, f64) -> Dual<1>, x: f64| f(Dual::variable(x, 0), d).eps[0];
        let h = 1e-7;
        let mut max = [0.0f64; 2];
        for i in -2000..=2000 {
            let x = f64::from(i) * 1e-5;
            for (k, f) in [pos::<Dual<1>> as fn(Dual<1>, f64) -> Dual<1>, abs]
                .into_iter()
                .enumerate()
            {
                let curvature = (slope(f, x + h) - slope(f, x - h)) / (2.0 * h);
                assert!(curvature > 0.0);
                max[k] = max[k].max(curvature);
            }
        }
        assert!((max[0] * 2.0 * d - 1.0).abs() < 1e-3, "{}", max[0]);
        assert!((max[1] * d - 1.0).abs() < 1e-3, "{}", max[1]);
    }

    #[test]
    fn serde_defaults_and_unknown_fields() {
        let s: Smoothing = serde_json::from_str(r#"{"velocity_width": 1e-4}"#).unwrap();
        assert_eq!(s.velocity_width, 1e-4);
        assert_eq!(s.power_width, Smoothing::default().power_width);
        let err = serde_json::from_str::<Smoothing>(r#"{"delta": 1e-4}"#).unwrap_err();
        assert!(err.to_string().contains("delta"), "{err}");
    }

    #[test]
    fn validate_names_field_and_range() {
        assert!(Smoothing::default().validate().is_ok());
        assert!(Smoothing::EXACT.validate().is_ok());
        let bad = Smoothing {
            power_width: -1.0,
            ..Smoothing::default()
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("power_width") && msg.contains("-1") && msg.contains(">= 0"));
        let bad = Smoothing {
            force_velocity_floor: 0.0,
            ..Smoothing::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("force_velocity_floor"));
    }
}
