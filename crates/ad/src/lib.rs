//! The scalar type that gaitopt's dynamics and costs are written over.
//!
//! This crate owns two things: the [`Scalar`] trait, a small set of real-number
//! operations that every model and cost function uses, and [`Dual`], a forward-mode dual
//! number with a fixed number of derivative directions. Code written once over
//! `S: Scalar` runs on `f64` for values and on `Dual<N>` for exact first derivatives
//! (no finite differences): seed input `i` with [`Dual::variable`] and read
//! `d output / d input_i` from [`Dual::eps`]; [`Dual2`] adds exact second derivatives
//! for small input counts. It does not own linear algebra or any
//! model: callers build their small dense algorithms on top of the trait.
//!
//! Branches (`if x > 0`) must look at [`Scalar::value`]; the derivative is then the
//! one of the branch taken, which is exact away from the switching point.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod dual;
mod dual2;

pub use dual::Dual;
pub use dual2::Dual2;

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Real-number operations shared by `f64` and [`Dual`].
pub trait Scalar:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign<f64>
    + SubAssign<f64>
    + MulAssign<f64>
    + DivAssign<f64>
{
    /// A constant (zero derivative).
    fn from_f64(value: f64) -> Self;
    /// The real part.
    fn value(&self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine together.
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Square root (derivative infinite at zero).
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Integer power.
    fn powi(self, n: i32) -> Self;
    /// Absolute value (derivative `sign(x)`, 0 at 0). Non-smooth: prefer a smooth form
    /// inside an optimisation.
    fn abs(self) -> Self;
    /// The square `x * x`.
    fn square(self) -> Self {
        self * self
    }
    /// Zero.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// One.
    fn one() -> Self {
        Self::from_f64(1.0)
    }
    /// True when the value and every derivative are finite.
    fn is_finite(&self) -> bool;
}

impl Scalar for f64 {
    #[inline]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }
}

/// Jacobian of `f: R^n -> R^m` at `x` by forward mode with `N >= n` directions.
///
/// Returns `(f(x), J)` with `J` row-major, `J[i * n + j] = d f_i / d x_j`.
///
/// # Panics
/// When `x.len() > N`.
pub fn jacobian<const N: usize, F>(x: &[f64], f: F) -> (Vec<f64>, Vec<f64>)
where
    F: FnOnce(&[Dual<N>]) -> Vec<Dual<N>>,
{
    let n = x.len();
    assert!(
        n <= N,
        "jacobian: {n} inputs need at least {n} directions, have {N}"
    );
    let xd: Vec<Dual<N>> = x
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual::variable(v, i))
        .collect();
    let y = f(&xd);
    let values = y.iter().map(|d| d.re).collect();
    let mut jac = Vec::with_capacity(y.len() * n);
    for d in &y {
        jac.extend_from_slice(&d.eps[..n]);
    }
    (values, jac)
}
