//! Properties of the Alexander-Minetti functions stated in the paper's Figure S2 caption.

use gaitopt_costs::human::{phi, psi};
use gaitopt_costs::Smoothing;

/// Share of the isometric cost that is activation cost: `psi(a) / (psi(a) + a phi(0))`.
fn activation_share(a: f64, smoothing: &Smoothing) -> f64 {
    psi(a) / (psi(a) + a * phi(0.0, smoothing))
}

/// "about 40% of isometric muscle exertion cost is the activation cost": the share is
/// `(1 + a) / (3 + a)`, from 1/3 at small activation to 1/2 at full activation.
#[test]
fn activation_share_of_isometric_cost() {
    let exact = Smoothing::EXACT;
    assert!((activation_share(1e-9, &exact) - 1.0 / 3.0).abs() < 1e-9);
    assert!((activation_share(1.0, &exact) - 0.5).abs() < 1e-15);
    for a in [0.3, 0.4, 0.5] {
        let share = activation_share(a, &exact);
        assert!((share - (1.0 + a) / (3.0 + a)).abs() < 1e-15);
        assert!((0.38..=0.43).contains(&share), "a = {a}: share {share}");
    }
    // Increasing in activation. The default smoothing raises phi(0) by 0.55 δ_v (0.55%), which
    // lowers the share by less than 0.4%.
    let mut last = 0.0;
    for i in 1..=100 {
        let a = f64::from(i) / 100.0;
        let share = activation_share(a, &exact);
        assert!(share > last);
        last = share;
        let smoothed = activation_share(a, &Smoothing::default());
        assert!((smoothed / share - 1.0).abs() < 4e-3, "a = {a}");
    }
}

#[test]
fn phi_grows_with_shortening_and_lengthening_speed_and_shortening_costs_more() {
    for smoothing in [Smoothing::EXACT, Smoothing::default()] {
        // The smoothed minimum sits at vbar = -0.83 δ_v: lengthening is checked from 2 δ_v on.
        let lengthening_from = 2.0 * smoothing.velocity_width;
        let mut last_short = phi(0.0, &smoothing);
        let mut last_long = phi(-lengthening_from, &smoothing);
        for i in 1..=10_000 {
            let v = f64::from(i) * 1e-4;
            let short = phi(v, &smoothing);
            let long = phi(-v, &smoothing);
            assert!(
                short > last_short,
                "phi not increasing in shortening at {v}"
            );
            if v > lengthening_from {
                assert!(long > last_long, "phi not increasing in lengthening at {v}");
                last_long = long;
            }
            assert!(short > long, "shortening not costlier at {v}");
            last_short = short;
        }
    }
    // Minimum 0.1 at isometric; phi(1) = 0.1 + 0.9 + 9 = 10, phi(-1) = 0.3.
    let exact = Smoothing::EXACT;
    assert_eq!(phi(0.0, &exact), 0.1);
    assert!((phi(1.0, &exact) - 10.0).abs() < 1e-14);
    assert!((phi(-1.0, &exact) - 0.3).abs() < 1e-14);
    // Smoothed: the minimum is at most 0.45% above 0.1.
    let s = Smoothing::default();
    let min = (-5000..=5000)
        .map(|i| phi(f64::from(i) * 1e-6, &s))
        .fold(f64::INFINITY, f64::min);
    assert!(min > 0.1 && min < 0.1045, "{min}");
}
