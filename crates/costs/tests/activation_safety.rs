//! The activation's denominator is safe at every point an optimiser may visit: positive and
//! finite, with finite derivatives, for normalised velocities well outside the feasible
//! range, so costs are never negative, infinite or NaN.

use gaitopt_ad::{Dual, Scalar as _};
use gaitopt_costs::human::alexander_minetti_rate;
use gaitopt_costs::muscle::force_velocity_factor;
use gaitopt_costs::{activation, MuscleParams, MuscleState, Smoothing, DEFAULT_VBAR_MAX};

const P: MuscleParams = MuscleParams {
    f_iso: 5.5,
    v_max: 0.19,
    k_tendon: 540.0,
};

#[test]
fn denominator_positive_and_finite_for_vbar_in_minus_5_to_5() {
    for smoothing in [Smoothing::default(), Smoothing::EXACT] {
        let floor = smoothing.force_velocity_floor;
        for i in -100_000..=100_000 {
            let vbar = f64::from(i) * 5e-5;
            let d = force_velocity_factor(Dual::<1>::variable(vbar, 0), &smoothing);
            assert!(d.is_finite(), "vbar = {vbar}: {d:?}");
            assert!(d.re >= floor && d.re > 0.0, "vbar = {vbar}: {}", d.re);
            for force in [0.0, 0.5, P.f_iso] {
                let state = MuscleState::from_fibre_velocity(
                    &P,
                    Dual::<2>::variable(force, 0),
                    Dual::<2>::variable(vbar * P.v_max, 1),
                );
                let a = state.activation(&P, &smoothing);
                let cost = alexander_minetti_rate(&P, &state, &smoothing);
                assert!(a.is_finite() && a.re >= 0.0, "vbar = {vbar}, F = {force}");
                assert!(
                    cost.is_finite() && cost.re >= 0.0,
                    "vbar = {vbar}, F = {force}"
                );
            }
        }
    }
}

/// At feasible velocities the safe denominator is `1 - vbar` to within
/// `δ² / (4 (1 - vbar_max - m)) = 6.25e-6` (1.3e-4 relative at `vbar_max`).
#[test]
fn denominator_is_one_minus_vbar_where_feasible() {
    let s = Smoothing::default();
    for i in -5000..=950 {
        let vbar = f64::from(i) * 1e-3;
        assert!(vbar <= DEFAULT_VBAR_MAX + 1e-12);
        let d = force_velocity_factor(vbar, &s);
        assert!(d > 1.0 - vbar, "vbar = {vbar}: {d}");
        assert!(d - (1.0 - vbar) < 6.25e-6, "vbar = {vbar}: {d}");
        let a = activation(&P, 1.0, vbar, &s);
        assert!((a * P.f_iso * (1.0 - vbar) - 1.0).abs() < 1.3e-4);
    }
}

/// The constraint pair `F - F_iso (1 - vbar) <= 0`, `F >= 0` is the same as `0 <= a <= 1`
/// wherever `vbar <= vbar_max`.
#[test]
fn constraints_match_activation_bounds() {
    for i in -40..=19 {
        let vbar = f64::from(i) * 0.05;
        for j in 0..=40 {
            let force = f64::from(j) * 0.25;
            let state = MuscleState::from_fibre_velocity(&P, force, vbar * P.v_max);
            let c = state.activation_constraints(&P, DEFAULT_VBAR_MAX);
            assert!(c.shortening_velocity <= 1e-12);
            let a = state.activation(&P, &Smoothing::EXACT);
            if c.force_velocity.abs() > 1e-9 {
                assert_eq!(
                    c.force_velocity < 0.0,
                    a < 1.0,
                    "vbar = {vbar}, F = {force}"
                );
            } else {
                assert!((a - 1.0).abs() < 1e-9);
            }
            assert!(a >= 0.0);
        }
    }
}
