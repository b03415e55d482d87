//! The family of built-in initial guesses: five documented parameters (stride time,
//! stance-knee posture, the duty factor of each leg, trunk lean), the phase event times
//! they imply, and deterministic quasi-random draws over the parameter box.
//!
//! Member 0 is the default parameters, which reproduce the original single guess exactly
//! (bit for bit); members 1, 2, ... are points of a digit-scrambled Halton sequence over
//! [`GuessParams::BOX`].

use rand::seq::SliceRandom;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Speed (non-dimensional) at which [`GuessParams::stride_time`] is the stride time
/// itself: the paper's 1.3 m/s.
pub const REFERENCE_SPEED: f64 = 0.425;

/// Phase boundaries of the default member as fractions of the stride, for the paper's
/// phase order H00T, HT0T, HT00, 0T00, 0TH0, 0THT, 00HT, 000T (first-leg heel strike at 0,
/// first-leg foot flat, second-leg toe-off, first-leg heel-off, second-leg heel strike,
/// second-leg foot flat, first-leg toe-off, second-leg heel-off).
pub const EVENTS: [f64; 8] = [0.0, 0.04, 0.10, 0.35, 0.50, 0.54, 0.60, 0.85];

/// Foot-flat and heel-off times of a leg as fractions of its stance at the default duty
/// factor 0.6 (foot flat at 0.04 of the stride, heel-off at 0.35).
const FLAT_PER_STANCE: f64 = 0.04;
const HEEL_OFF_PER_STANCE: f64 = 0.35;
const DEFAULT_DUTY: f64 = 0.6;
/// Foot flat comes at most this fraction of the way through the leg's double support.
const FLAT_IN_DOUBLE_SUPPORT: f64 = 0.4;
/// Shortest double support (each of the two per stride) as a fraction of the stride.
pub const MIN_DOUBLE_SUPPORT: f64 = 0.03;

/// The parameters of one member of the guess family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuessParams {
    /// Stride time (non-dimensional) at [`REFERENCE_SPEED`]; at another speed `v` the
    /// guess uses `stride_time * sqrt(REFERENCE_SPEED / v)` (stride frequency grows with
    /// about the square root of speed). Default 2.9.
    pub stride_time: f64,
    /// Stance-knee posture: hip height at mid-stance above the flat-foot ankle, as a
    /// fraction of the leg length (thigh + shank). Up to 0.93 the hip moves at this
    /// constant height (bent stance knee: 0.93 is about 43 deg of knee flexion at
    /// mid-stance, the default); above 0.93 the hip vaults over the stance foot: it rides
    /// on the stance leg(s) kept at this fraction of full length, so it reaches this
    /// height at mid-stance and is lower in double support (the lower of the two legs'
    /// reach).
    pub stance_height: f64,
    /// Duty factor (stance time over stride time) of each leg in the model's leg order
    /// (amputee: bio, pros). Default 0.6 each. The second leg's heel strike is placed so
    /// that the two double supports are equally long.
    pub duty: [f64; 2],
    /// Forward trunk lean, rad (0 = upright). Forward is negative `phi_hat` (which is a
    /// counter-clockwise rotation with x forward), so the trunk angle is `-lean`.
    pub lean: f64,
}

impl Default for GuessParams {
    fn default() -> Self {
        Self {
            stride_time: 2.9,
            stance_height: 0.93,
            duty: [DEFAULT_DUTY; 2],
            lean: 0.0,
        }
    }
}

/// A parameter set the guess cannot be built from.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("guess parameter {field} = {value} is not allowed: {allowed}")]
pub struct ParamsError {
    /// Parameter.
    pub field: &'static str,
    /// Value.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// Timing of one leg within the stride (fractions of the stride from its heel strike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LegTiming {
    /// Heel strike, from the stride start.
    pub shift: f64,
    /// Foot flat after heel strike.
    pub flat: f64,
    /// Heel-off after heel strike.
    pub heel_off: f64,
    /// Toe-off after heel strike (the duty factor).
    pub duty: f64,
}

impl GuessParams {
    /// The parameter box the quasi-random members are drawn from, per parameter
    /// `(low, high)`: stride time, stance height, first-leg duty, second-leg duty, lean.
    /// A draw whose duty factors leave less than [`MIN_DOUBLE_SUPPORT`] of double support
    /// has its second duty factor moved up into the allowed part of the box.
    pub const BOX: [(f64, f64); 5] = [
        (2.5, 3.6),
        (0.90, 0.99),
        (0.50, 0.72),
        (0.50, 0.72),
        (0.0, 0.25),
    ];

    /// Checks that every parameter lies in [`Self::BOX`] and the duty factors leave
    /// double support.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // also rejects NaN
    pub fn validate(&self) -> Result<(), ParamsError> {
        let names = ["stride_time", "stance_height", "duty[0]", "duty[1]", "lean"];
        let values = [
            self.stride_time,
            self.stance_height,
            self.duty[0],
            self.duty[1],
            self.lean,
        ];
        for ((name, v), (lo, hi)) in names.iter().zip(values).zip(Self::BOX) {
            if !(v >= lo - 1e-12 && v <= hi + 1e-12) {
                return Err(ParamsError {
                    field: name,
                    value: v.to_string(),
                    allowed: format!("{lo} ..= {hi}"),
                });
            }
        }
        let ds = double_support(self.duty);
        if !(ds >= MIN_DOUBLE_SUPPORT - 1e-12) {
            return Err(ParamsError {
                field: "duty",
                value: format!("{:?}", self.duty),
                allowed: format!(
                    "duty[0] + duty[1] >= {} (each double support at least {MIN_DOUBLE_SUPPORT} of the stride)",
                    1.0 + 2.0 * MIN_DOUBLE_SUPPORT
                ),
            });
        }
        Ok(())
    }

    /// Member `k` of the family: 0 is the default parameters, `k >= 1` the `k`-th point of
    /// the scrambled Halton sequence mapped onto [`Self::BOX`].
    pub fn member(k: u32) -> Self {
        if k == 0 {
            return Self::default();
        }
        let u = halton(k, 5);
        let at = |i: usize| Self::BOX[i].0 + u[i] * (Self::BOX[i].1 - Self::BOX[i].0);
        let d0 = at(2);
        // the second duty factor spans the part of its range that leaves double support
        let lo1 = Self::BOX[3].0.max(1.0 + 2.0 * MIN_DOUBLE_SUPPORT - d0);
        let d1 = lo1 + u[3] * (Self::BOX[3].1 - lo1);
        Self {
            stride_time: at(0),
            stance_height: at(1),
            duty: [d0, d1],
            lean: at(4),
        }
    }

    /// Stride time of the guess at non-dimensional speed `speed`.
    pub fn stride_time_at(&self, speed: f64) -> f64 {
        self.stride_time * (REFERENCE_SPEED / speed).sqrt()
    }

    /// The 8 phase event times (fractions of the stride) for the paper's phase order.
    /// Computed as the default table [`EVENTS`] plus the change the duty factors make, so
    /// that the default member gives the table exactly.
    pub fn events(&self) -> [f64; 8] {
        let now = raw_events(self.duty);
        let default = raw_events([DEFAULT_DUTY; 2]);
        std::array::from_fn(|i| EVENTS[i] + (now[i] - default[i]))
    }

    /// Timing of each leg, anchored like [`Self::events`] so that the default member
    /// gives the original constants (foot flat 0.04, heel-off 0.35, toe-off 0.6, second
    /// leg half a stride later).
    pub(crate) fn leg_timing(&self) -> [LegTiming; 2] {
        let now = raw_legs(self.duty);
        let default = raw_legs([DEFAULT_DUTY; 2]);
        let anchored = [0.0, FLAT_PER_STANCE, HEEL_OFF_PER_STANCE, DEFAULT_DUTY];
        let legs: [[f64; 4]; 2] = [
            [0.0, anchored[1], anchored[2], anchored[3]],
            [0.5, anchored[1], anchored[2], anchored[3]],
        ];
        std::array::from_fn(|k| {
            let v: [f64; 4] = std::array::from_fn(|j| legs[k][j] + (now[k][j] - default[k][j]));
            LegTiming {
                shift: v[0],
                flat: v[1],
                heel_off: v[2],
                duty: v[3],
            }
        })
    }
}

/// Length of each of the two double supports as a fraction of the stride.
fn double_support(duty: [f64; 2]) -> f64 {
    0.5 * (duty[0] + duty[1] - 1.0)
}

/// Heel strike of the second leg: the two double supports equally long.
fn second_strike(duty: [f64; 2]) -> f64 {
    0.5 * (1.0 + duty[0] - duty[1])
}

/// Foot flat after heel strike: at the default proportion of stance, but within the
/// first part of the double support.
fn flat_of(duty: f64, ds: f64) -> f64 {
    (FLAT_PER_STANCE * (duty / DEFAULT_DUTY)).min(FLAT_IN_DOUBLE_SUPPORT * ds)
}

/// `[shift, flat, heel_off, duty]` of each leg, unanchored.
fn raw_legs(duty: [f64; 2]) -> [[f64; 4]; 2] {
    let ds = double_support(duty);
    let shifts = [0.0, second_strike(duty)];
    std::array::from_fn(|k| {
        [
            shifts[k],
            flat_of(duty[k], ds),
            HEEL_OFF_PER_STANCE * (duty[k] / DEFAULT_DUTY),
            duty[k],
        ]
    })
}

/// The 8 events, unanchored.
fn raw_events(duty: [f64; 2]) -> [f64; 8] {
    let [a, b] = raw_legs(duty);
    let s = b[0];
    [0.0, a[1], s + b[3] - 1.0, a[2], s, s + b[1], a[3], s + b[2]]
}

/// Point `k` (k >= 1) of the `dims`-dimensional Halton sequence with the first primes as
/// bases, each base's digits permuted by a fixed permutation (0 kept at 0) so that the
/// larger bases do not start out correlated. Deterministic.
pub fn halton(k: u32, dims: usize) -> Vec<f64> {
    const PRIMES: [u32; 8] = [2, 3, 5, 7, 11, 13, 17, 19];
    assert!(dims <= PRIMES.len(), "at most {} dimensions", PRIMES.len());
    PRIMES[..dims]
        .iter()
        .map(|&b| {
            let perm = digit_permutation(b);
            let (mut n, mut f, mut x) = (k, 1.0, 0.0);
            while n > 0 {
                f /= f64::from(b);
                x += f * f64::from(perm[(n % b) as usize]);
                n /= b;
            }
            x
        })
        .collect()
}

/// A fixed permutation of the digits `0..b` with 0 kept in place (base 2: identity).
fn digit_permutation(b: u32) -> Vec<u32> {
    let mut rest: Vec<u32> = (1..b).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(0x6761_6974 + u64::from(b));
    rest.shuffle(&mut rng);
    std::iter::once(0).chain(rest).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_member_has_the_original_events_exactly() {
        let p = GuessParams::member(0);
        assert_eq!(p, GuessParams::default());
        assert_eq!(p.events(), EVENTS);
        let legs = p.leg_timing();
        assert_eq!(legs[0].flat, 0.04);
        assert_eq!(legs[0].heel_off, 0.35);
        assert_eq!(legs[1].duty, 0.6);
        assert_eq!(legs[1].shift, 0.5);
    }

    #[test]
    fn every_drawn_member_is_valid_with_ordered_events() {
        for k in 0..256 {
            let p = GuessParams::member(k);
            p.validate().unwrap_or_else(|e| panic!("member {k}: {e}"));
            let e = p.events();
            for i in 1..8 {
                assert!(e[i] > e[i - 1] + 1e-3, "member {k}: events {e:?}");
            }
            assert!(e[7] < 1.0 - 1e-3, "member {k}: events {e:?}");
        }
    }

    #[test]
    fn halton_points_are_deterministic_distinct_and_in_the_unit_cube() {
        let a: Vec<Vec<f64>> = (1..64).map(|k| halton(k, 5)).collect();
        let b: Vec<Vec<f64>> = (1..64).map(|k| halton(k, 5)).collect();
        assert_eq!(a, b);
        for p in &a {
            assert!(p.iter().all(|x| (0.0..1.0).contains(x)));
        }
        for i in 0..a.len() {
            for j in 0..i {
                assert_ne!(a[i], a[j]);
            }
        }
    }

    #[test]
    fn out_of_box_parameters_are_refused_by_name() {
        let p = GuessParams {
            lean: 0.4,
            ..GuessParams::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "lean");
        let p = GuessParams {
            duty: [0.5, 0.5],
            ..GuessParams::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "duty");
    }
}
