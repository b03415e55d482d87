//! Human metabolic cost models: instantaneous cost rates per muscle.
//!
//! Each function returns a non-dimensional cost RATE for one muscle (units of power,
//! `M g^1.5 l^0.5`); a transcription integrates the sum over muscles in time to get
//! `C_met` and divides by the stride time (eq. 1).
//!
//! - Alexander-Minetti (eq. 2, Figure S2): `(psi(a) + a phi(vbar)) F_iso v_max` with
//!   `psi(a) = 0.05 (a + a²)` and `phi(v) = 0.1 + 0.9 v⁺ + 0.2 v⁻ + 9 v⁺ v⁺`.
//! - Scaled force-squared (SI eq. S1): `(F / F_iso)² F_iso v_max`.
//! - Work-based (SI eq. S2): `4 P⁺ + 0.83 P⁻`, with fibre power `P = F v_fibre`, whose
//!   integral is `4 W⁺ + 0.83 W⁻` (4 and 0.83 are the reciprocals of the efficiencies of
//!   positive and negative work, 25% and -120%).
//!
//! `v⁺`, `v⁻ >= 0` are the positive and negative parts of `vbar`, smoothed with
//! `smoothing.velocity_width` (see [`crate::smooth`]). Because a muscle's tension is
//! `F >= 0`, its power's parts are `P⁺ = F v_max vbar⁺` and `P⁻ = F v_max vbar⁻`; the
//! work-based cost smooths `vbar` in this product rather than `P` itself, so that a muscle
//! without force costs exactly zero and one width serves every muscle.

use crate::cost_model::CostModel;
use crate::muscle::{MuscleParams, MuscleState};
use crate::smooth::{self, Smoothing};
use gaitopt_ad::Scalar;

/// Factor of positive fibre work in the work-based cost (1 / 0.25 efficiency).
pub const POSITIVE_WORK_FACTOR: f64 = 4.0;
/// Factor of negative fibre work (magnitude) in the work-based cost (1 / 1.2 efficiency).
pub const NEGATIVE_WORK_FACTOR: f64 = 0.83;

/// Activation cost `psi(a) = 0.05 (a + a²)` (Figure S2 caption; dimensionless).
#[inline]
pub fn psi<S: Scalar>(a: S) -> S {
    (a + a * a) * 0.05
}

/// Velocity cost `phi(vbar) = 0.1 + 0.9 v⁺ + 0.2 v⁻ + 9 v⁺ v⁺` (Figure S2; dimensionless),
/// `v⁺ = pos_δ(vbar)`, `v⁻ = neg_δ(vbar)`, `δ = smoothing.velocity_width`.
///
/// The exact function has its minimum 0.1 at `vbar = 0`, grows with shortening and
/// lengthening speed, and is larger for shortening than for lengthening at the same speed.
/// Smoothed, `phi(0) = 0.1 + 0.55 δ + 2.25 δ²` and the minimum moves to
/// `vbar ≈ -0.83 δ` (value `0.1 + 0.42 δ`); an isometric muscle's velocity cost is thus at
/// most `0.55%` high with the default `δ = 1e-3`.
#[inline]
pub fn phi<S: Scalar>(vbar: S, smoothing: &Smoothing) -> S {
    let vp = smooth::pos(vbar, smoothing.velocity_width);
    let vn = smooth::neg(vbar, smoothing.velocity_width);
    vp * 0.9 + vn * 0.2 + vp * vp * 9.0 + 0.1
}

/// Alexander-Minetti cost rate of one muscle, `(psi(a) + a phi(vbar)) F_iso v_max` (eq. 2),
/// with `a` from [`MuscleState::activation`].
#[inline]
pub fn alexander_minetti_rate<S: Scalar>(
    params: &MuscleParams,
    state: &MuscleState<S>,
    smoothing: &Smoothing,
) -> S {
    let a = state.activation(params, smoothing);
    (psi(a) + a * phi(state.vbar, smoothing)) * (params.f_iso * params.v_max)
}

/// Scaled force-squared cost rate of one muscle, `(F / F_iso)² F_iso v_max` (SI eq. S1).
#[inline]
pub fn force_squared_rate<S: Scalar>(params: &MuscleParams, force: S) -> S {
    force * force * (params.v_max / params.f_iso)
}

/// Work-based cost rate of one muscle, `4 P⁺ + 0.83 P⁻` (SI eq. S2) with
/// `P⁺ = F v_max pos_δ(vbar)` and `P⁻ = F v_max neg_δ(vbar)` (exact for `F >= 0`, `δ = 0`).
#[inline]
pub fn work_rate<S: Scalar>(
    params: &MuscleParams,
    state: &MuscleState<S>,
    smoothing: &Smoothing,
) -> S {
    let d = smoothing.velocity_width;
    let parts = smooth::pos(state.vbar, d) * POSITIVE_WORK_FACTOR
        + smooth::neg(state.vbar, d) * NEGATIVE_WORK_FACTOR;
    state.force * parts * params.v_max
}

/// Cost rate of one muscle under `model`.
#[inline]
pub fn human_cost_rate<S: Scalar>(
    model: CostModel,
    params: &MuscleParams,
    state: &MuscleState<S>,
    smoothing: &Smoothing,
) -> S {
    match model {
        CostModel::AlexanderMinetti => alexander_minetti_rate(params, state, smoothing),
        CostModel::ForceSquared => force_squared_rate(params, state.force),
        CostModel::Work => work_rate(params, state, smoothing),
    }
}

/// Cost rates of all muscles: writes muscle `i`'s rate into `per_muscle[i]` and returns the
/// sum (for reports of each muscle's share, and for the objective).
///
/// # Errors
/// When `params`, `states` and `per_muscle` do not all have the same length.
pub fn human_cost_rates<S: Scalar>(
    model: CostModel,
    params: &[MuscleParams],
    states: &[MuscleState<S>],
    smoothing: &Smoothing,
    per_muscle: &mut [S],
) -> Result<S, LengthMismatch> {
    if states.len() != params.len() || per_muscle.len() != params.len() {
        return Err(LengthMismatch {
            params: params.len(),
            states: states.len(),
            per_muscle: per_muscle.len(),
        });
    }
    let mut total = S::zero();
    for ((p, s), out) in params.iter().zip(states).zip(per_muscle.iter_mut()) {
        *out = human_cost_rate(model, p, s, smoothing);
        total += *out;
    }
    Ok(total)
}

/// The slices given to [`human_cost_rates`] differ in length.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "human_cost_rates: {params} muscle parameters, {states} muscle states and {per_muscle} output slots; all must be equal"
)]
pub struct LengthMismatch {
    /// Length of the parameter slice.
    pub params: usize,
    /// Length of the state slice.
    pub states: usize,
    /// Length of the output slice.
    pub per_muscle: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::Tendon;

    const P: MuscleParams = MuscleParams {
        f_iso: 4.0,
        v_max: 0.25,
        k_tendon: 400.0,
    };
    const EXACT: Smoothing = Smoothing::EXACT;

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{a} != {b}");
    }

    #[test]
    fn psi_and_phi_hand_values() {
        close(psi(0.0), 0.0, 1e-15);
        close(psi(0.5), 0.05 * 0.75, 1e-15);
        close(psi(1.0), 0.1, 1e-15);
        close(phi(0.0, &EXACT), 0.1, 1e-15);
        // Shortening at vbar = 0.5: 0.1 + 0.45 + 9 * 0.25.
        close(phi(0.5, &EXACT), 2.8, 1e-15);
        // Lengthening at vbar = -0.5: 0.1 + 0.2 * 0.5.
        close(phi(-0.5, &EXACT), 0.2, 1e-15);
        // Smoothed at vbar = 0: v⁺ = v⁻ = δ/2.
        let s = Smoothing::default();
        let h = 0.5e-3;
        close(phi(0.0, &s), 0.1 + 1.1 * h + 9.0 * h * h, 1e-15);
    }

    #[test]
    fn alexander_minetti_hand_values() {
        // Shortening, rigid tendon: v_mtu = 0.05 -> vbar = 0.2; F = 1.2 -> a = 1.2 / (4 * 0.8) = 0.375.
        let st = MuscleState::new(&P, Tendon::Rigid, 1.2, 0.0, 0.05);
        let a: f64 = 0.375;
        let phi_v = 0.1 + 0.9 * 0.2 + 9.0 * 0.04;
        let expected = (0.05 * (a + a * a) + a * phi_v) * 4.0 * 0.25;
        close(alexander_minetti_rate(&P, &st, &EXACT), expected, 1e-14);
        // Same force, elastic tendon with Fdot = -8: v_fibre = 0.05 - 0.02 = 0.03, vbar = 0.12.
        let st = MuscleState::new(&P, Tendon::Elastic, 1.2, -8.0, 0.05);
        close(st.vbar, 0.12, 1e-14);
        let a = 1.2 / (4.0 * 0.88);
        let expected = (0.05 * (a + a * a) + a * (0.1 + 0.9 * 0.12 + 9.0 * 0.0144)) * 1.0;
        close(alexander_minetti_rate(&P, &st, &EXACT), expected, 1e-14);
        // Lengthening, rigid: v_mtu = -0.1 -> vbar = -0.4, a = 2 / (4 * 1.4).
        let st = MuscleState::new(&P, Tendon::Rigid, 2.0, 0.0, -0.1);
        let a = 2.0 / 5.6;
        let expected = 0.05 * (a + a * a) + a * (0.1 + 0.2 * 0.4);
        close(alexander_minetti_rate(&P, &st, &EXACT), expected, 1e-14);
        // The default smoothing is close at these points.
        close(
            alexander_minetti_rate(&P, &st, &Smoothing::default()),
            expected,
            1e-5,
        );
    }

    #[test]
    fn force_squared_hand_values() {
        // (2 / 4)² * 4 * 0.25 = 0.25, independent of velocity and tendon.
        close(force_squared_rate(&P, 2.0), 0.25, 1e-15);
        let st = MuscleState::new(&P, Tendon::Elastic, 2.0, 30.0, -0.2);
        close(
            human_cost_rate(CostModel::ForceSquared, &P, &st, &EXACT),
            0.25,
            1e-15,
        );
    }

    #[test]
    fn work_hand_values() {
        // Shortening: P = 2 * 0.05 = 0.1 -> 4 * 0.1.
        let st = MuscleState::new(&P, Tendon::Rigid, 2.0, 0.0, 0.05);
        close(work_rate(&P, &st, &EXACT), 0.4, 1e-14);
        // Lengthening: P = 2 * (-0.05) -> 0.83 * 0.1.
        let st = MuscleState::new(&P, Tendon::Rigid, 2.0, 0.0, -0.05);
        close(work_rate(&P, &st, &EXACT), 0.083, 1e-14);
        // Elastic: v_mtu = 0.01 but Fdot = -20 -> v_fibre = 0.01 - 0.05 = -0.04 (lengthening).
        let st = MuscleState::new(&P, Tendon::Elastic, 2.0, -20.0, 0.01);
        close(work_rate(&P, &st, &EXACT), 0.83 * 0.08, 1e-14);
        // No force, no cost, smoothed or not.
        let st = MuscleState::new(&P, Tendon::Rigid, 0.0, 0.0, 0.0);
        assert_eq!(work_rate(&P, &st, &Smoothing::default()), 0.0);
        // Isometric with force: smoothed cost F v_max (4 + 0.83) δ/2.
        let st = MuscleState::new(&P, Tendon::Rigid, 2.0, 0.0, 0.0);
        close(
            work_rate(&P, &st, &Smoothing::default()),
            2.0 * 0.25 * 4.83 * 0.5e-3,
            1e-14,
        );
    }

    #[test]
    fn breakdown_sums_and_checks_lengths() {
        let params = [P, MuscleParams { f_iso: 8.0, ..P }];
        let states = [
            MuscleState::new(&params[0], Tendon::Rigid, 2.0, 0.0, 0.05),
            MuscleState::new(&params[1], Tendon::Rigid, 4.0, 0.0, -0.05),
        ];
        let mut out = [0.0; 2];
        for model in CostModel::ALL {
            let total = human_cost_rates(model, &params, &states, &EXACT, &mut out).unwrap();
            close(total, out[0] + out[1], 1e-15);
            close(
                out[1],
                human_cost_rate(model, &params[1], &states[1], &EXACT),
                0.0,
            );
        }
        let mut short = [0.0; 1];
        let err =
            human_cost_rates(CostModel::Work, &params, &states, &EXACT, &mut short).unwrap_err();
        assert_eq!(
            err,
            LengthMismatch {
                params: 2,
                states: 2,
                per_muscle: 1
            }
        );
    }
}
