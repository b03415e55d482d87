//! Muscle state: fibre velocity, normalised velocity, activation and the feasibility
//! constraints of the linear force-velocity relation.
//!
//! Muscle model (docs/model.md section 3, Table S3 caption): constant moment arms, no
//! force-length dependence, linear force-velocity relation
//!
//! ```text
//! F = a F_iso (1 - vbar),   vbar = v_fibre / v_max   (eq. 3; shortening positive),   0 <= a <= 1,
//! ```
//!
//! with a series tendon of linear stiffness `k_tendon`. With `L_mtu = L_fibre + L_tendon`,
//! `L_tendon = L_slack + F / k_tendon` and shortening velocities `v = -dL/dt`,
//!
//! ```text
//! v_fibre = v_mtu + Fdot / k_tendon   (elastic tendon),    v_fibre = v_mtu   (rigid tendon):
//! ```
//!
//! a rising force stretches the tendon, so the fibre shortens faster than the whole unit.
//! Muscle forces are the optimiser's controls; the activation follows from force and
//! velocity.
//!
//! # Using the feasibility constraints in a transcription
//!
//! `0 <= a <= 1` is imposed without dividing by `1 - vbar`:
//! - `F >= 0`: a lower bound of 0 ([`MIN_FORCE`]) on each muscle-force variable;
//! - `g_fv = F - F_iso (1 - vbar) <= 0` ([`force_velocity_constraint`]): `a <= 1`;
//! - `g_v = vbar - vbar_max <= 0` ([`shortening_velocity_constraint`], default
//!   [`DEFAULT_VBAR_MAX`] = 0.95): keeps `1 - vbar >= 0.05`, so that `a` is well defined
//!   and `F >= 0` is the same as `a >= 0`.
//!
//! Both functions are constraint rows with upper bound 0 and lower bound `-inf`, evaluated
//! wherever the transcription imposes the activation bounds (e.g. at every control node).

use crate::smooth::{self, Smoothing};
use gaitopt_ad::Scalar;
use serde::{Deserialize, Serialize};

/// Default bound `vbar_max` on the normalised shortening velocity.
pub const DEFAULT_VBAR_MAX: f64 = 0.95;

/// Lower bound on every muscle force (muscles pull): `F >= 0`.
pub const MIN_FORCE: f64 = 0.0;

/// Parameters of one muscle (non-dimensional; docs/model.md section 3, Table S3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleParams {
    /// Maximum isometric force `F_iso`, in units of body weight `M g`.
    pub f_iso: f64,
    /// Maximum shortening velocity `v_max`, in units of `sqrt(g l)`.
    pub v_max: f64,
    /// Tendon stiffness `k_tendon`, in units of `M g / l` (may be `+inf`; unused for a
    /// rigid tendon).
    pub k_tendon: f64,
}

impl MuscleParams {
    /// Checks that `f_iso` and `v_max` are finite and positive and `k_tendon` is positive.
    pub fn validate(&self) -> Result<(), MuscleParamsError> {
        let fields = [
            ("f_iso", self.f_iso, self.f_iso.is_finite()),
            ("v_max", self.v_max, self.v_max.is_finite()),
            ("k_tendon", self.k_tendon, !self.k_tendon.is_nan()),
        ];
        for (field, value, ok) in fields {
            if !(ok && value > 0.0) {
                return Err(MuscleParamsError { field, value });
            }
        }
        Ok(())
    }
}

/// A [`MuscleParams`] field that is not positive (or not finite).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("muscle parameter {field} = {value} is invalid: must be positive and finite (k_tendon may be inf)")]
pub struct MuscleParamsError {
    /// The field's name.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
}

/// Series tendon model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tendon {
    /// Linear spring of stiffness `k_tendon`: `v_fibre = v_mtu + Fdot / k_tendon`.
    Elastic,
    /// Inextensible: `v_fibre = v_mtu`.
    Rigid,
}

/// Fibre shortening velocity (units of `sqrt(g l)`): `v_mtu + Fdot / k_tendon` for an
/// elastic tendon, `v_mtu` for a rigid one. `v_mtu` is the muscle-tendon shortening
/// velocity, `force_rate` is `dF/dt` (units `M g / sqrt(l/g)`).
#[inline]
pub fn fibre_velocity<S: Scalar>(
    params: &MuscleParams,
    tendon: Tendon,
    v_mtu: S,
    force_rate: S,
) -> S {
    match tendon {
        Tendon::Elastic => v_mtu + force_rate / params.k_tendon,
        Tendon::Rigid => v_mtu,
    }
}

/// Normalised fibre velocity `vbar = v_fibre / v_max` (eq. 3; shortening positive).
#[inline]
pub fn normalised_velocity<S: Scalar>(params: &MuscleParams, v_fibre: S) -> S {
    v_fibre / params.v_max
}

/// The force-velocity factor `1 - vbar` with a safe value: `max_δ(1 - vbar, m)` with
/// `m = smoothing.force_velocity_floor` and `δ = smoothing.velocity_width` (see
/// [`smooth::floor`]).
///
/// Always finite and `> m > 0` (`>= m` when `δ = 0`), so the activation and the
/// Alexander-Minetti cost stay finite and non-negative for `F >= 0` at any point an optimiser
/// visits, including `vbar >= 1`. At feasible points (`vbar <= vbar_max = 0.95`) it differs
/// from `1 - vbar` by less than `δ² / (4 (1 - vbar_max - m))` (`6e-6` with the defaults).
#[inline]
pub fn force_velocity_factor<S: Scalar>(vbar: S, smoothing: &Smoothing) -> S {
    smooth::floor(
        S::one() - vbar,
        smoothing.force_velocity_floor,
        smoothing.velocity_width,
    )
}

/// Activation `a = F / (F_iso (1 - vbar))` from the linear force-velocity relation, with the
/// safe denominator of [`force_velocity_factor`] (dimensionless).
#[inline]
pub fn activation<S: Scalar>(params: &MuscleParams, force: S, vbar: S, smoothing: &Smoothing) -> S {
    force / (force_velocity_factor(vbar, smoothing) * params.f_iso)
}

/// Feasibility constraint for `a <= 1` written without division:
/// `g_fv = F - F_iso (1 - vbar) <= 0` (units of `M g`).
#[inline]
pub fn force_velocity_constraint<S: Scalar>(params: &MuscleParams, force: S, vbar: S) -> S {
    force - (S::one() - vbar) * params.f_iso
}

/// Bound on the shortening speed: `g_v = vbar - vbar_max <= 0` (dimensionless).
#[inline]
pub fn shortening_velocity_constraint<S: Scalar>(vbar: S, vbar_max: f64) -> S {
    vbar - vbar_max
}

/// The two constraint values of one muscle at one instant, each feasible when `<= 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivationConstraints<S> {
    /// [`force_velocity_constraint`]: `F - F_iso (1 - vbar)`.
    pub force_velocity: S,
    /// [`shortening_velocity_constraint`]: `vbar - vbar_max`.
    pub shortening_velocity: S,
}

/// The kinematic state of one muscle at one instant, from which every cost is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleState<S> {
    /// Tension `F >= 0` (units of `M g`).
    pub force: S,
    /// Fibre shortening velocity (units of `sqrt(g l)`).
    pub v_fibre: S,
    /// Normalised fibre velocity `v_fibre / v_max`.
    pub vbar: S,
}

impl<S: Scalar> MuscleState<S> {
    /// State from force, force rate and muscle-tendon shortening velocity.
    #[inline]
    pub fn new(params: &MuscleParams, tendon: Tendon, force: S, force_rate: S, v_mtu: S) -> Self {
        let v_fibre = fibre_velocity(params, tendon, v_mtu, force_rate);
        Self {
            force,
            v_fibre,
            vbar: normalised_velocity(params, v_fibre),
        }
    }

    /// State from force and an already computed fibre shortening velocity.
    #[inline]
    pub fn from_fibre_velocity(params: &MuscleParams, force: S, v_fibre: S) -> Self {
        Self {
            force,
            v_fibre,
            vbar: normalised_velocity(params, v_fibre),
        }
    }

    /// Activation, see [`activation`].
    #[inline]
    pub fn activation(&self, params: &MuscleParams, smoothing: &Smoothing) -> S {
        activation(params, self.force, self.vbar, smoothing)
    }

    /// Fibre power `P = F v_fibre` (positive when shortening; units of `M g^1.5 l^0.5`).
    #[inline]
    pub fn fibre_power(&self) -> S {
        self.force * self.v_fibre
    }

    /// The feasibility constraints of `0 <= a <= 1` (besides the bound `F >= 0`).
    #[inline]
    pub fn activation_constraints(
        &self,
        params: &MuscleParams,
        vbar_max: f64,
    ) -> ActivationConstraints<S> {
        ActivationConstraints {
            force_velocity: force_velocity_constraint(params, self.force, self.vbar),
            shortening_velocity: shortening_velocity_constraint(self.vbar, vbar_max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: MuscleParams = MuscleParams {
        f_iso: 4.0,
        v_max: 0.2,
        k_tendon: 500.0,
    };

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{a} != {b}");
    }

    #[test]
    fn fibre_velocity_elastic_and_rigid() {
        // Rising force (Fdot = 10) stretches the tendon: the fibre shortens faster.
        close(
            fibre_velocity(&P, Tendon::Elastic, 0.05, 10.0),
            0.05 + 10.0 / 500.0,
        );
        close(fibre_velocity(&P, Tendon::Rigid, 0.05, 10.0), 0.05);
        // Falling force while the unit lengthens: the fibre lengthens faster.
        close(fibre_velocity(&P, Tendon::Elastic, -0.05, -10.0), -0.07);
        let inf = MuscleParams {
            k_tendon: f64::INFINITY,
            ..P
        };
        close(fibre_velocity(&inf, Tendon::Elastic, 0.05, 10.0), 0.05);
    }

    #[test]
    fn state_and_activation_hand_values() {
        let s = MuscleState::new(&P, Tendon::Elastic, 1.0, 10.0, 0.05);
        close(s.v_fibre, 0.07);
        close(s.vbar, 0.35);
        close(s.fibre_power(), 0.07);
        // a = 1 / (4 * 0.65); the floor's effect is ~ δ²/(4*0.64) = 4e-7 relative.
        let a = s.activation(&P, &Smoothing::default());
        assert!((a - 1.0 / 2.6).abs() < 1e-6);
        close(s.activation(&P, &Smoothing::EXACT), 1.0 / 2.6);
        // Lengthening: vbar = -0.5, a = F / (F_iso * 1.5).
        let s = MuscleState::new(&P, Tendon::Rigid, 3.0, 0.0, -0.1);
        close(s.vbar, -0.5);
        close(s.activation(&P, &Smoothing::EXACT), 0.5);
    }

    #[test]
    fn constraints_hand_values() {
        let s = MuscleState::new(&P, Tendon::Rigid, 3.0, 0.0, 0.05);
        let c = s.activation_constraints(&P, DEFAULT_VBAR_MAX);
        close(c.force_velocity, 3.0 - 4.0 * 0.75);
        close(c.shortening_velocity, 0.25 - 0.95);
        // a = 1 exactly on the boundary g_fv = 0.
        close(s.activation(&P, &Smoothing::EXACT), 1.0);
    }

    #[test]
    fn tendon_names() {
        assert_eq!(
            serde_json::to_string(&Tendon::Elastic).unwrap(),
            "\"elastic\""
        );
        assert_eq!(
            serde_json::from_str::<Tendon>("\"rigid\"").unwrap(),
            Tendon::Rigid
        );
    }

    #[test]
    fn validate_rejects_non_positive() {
        assert!(P.validate().is_ok());
        let bad = MuscleParams { v_max: 0.0, ..P };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("v_max"), "{msg}");
        let bad = MuscleParams {
            k_tendon: f64::NAN,
            ..P
        };
        assert!(bad.validate().is_err());
    }
}
