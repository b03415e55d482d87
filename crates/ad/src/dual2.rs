//! Second-order forward mode: a value with its gradient and Hessian along `N` directions.
//!
//! Every operation applies the second-order chain rule
//! `(f o g)'' = f'(g) g'' + f''(g) g' g'^T`, so code written over [`Scalar`] yields exact
//! Hessians in `N` inputs at `O(N^2)` per operation: meant for small `N` (the gaitopt cost
//! rates use `N = 3`).

use crate::Scalar;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A value, its gradient and its (symmetric, stored full) Hessian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual2<const N: usize> {
    /// Value.
    pub re: f64,
    /// Gradient.
    pub grad: [f64; N],
    /// Hessian, `hess[i][j] = d2 value / d i d j`.
    pub hess: [[f64; N]; N],
}

impl<const N: usize> Default for Dual2<N> {
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize> Dual2<N> {
    /// A constant.
    #[inline]
    pub const fn constant(re: f64) -> Self {
        Self {
            re,
            grad: [0.0; N],
            hess: [[0.0; N]; N],
        }
    }

    /// The independent variable number `index`.
    ///
    /// # Panics
    /// When `index >= N`.
    #[inline]
    pub fn variable(re: f64, index: usize) -> Self {
        let mut v = Self::constant(re);
        v.grad[index] = 1.0;
        v
    }

    /// `f(self)` from the value `f`, slope `df` and curvature `d2f` of `f` at `self.re`.
    #[inline]
    fn chain(self, f: f64, df: f64, d2f: f64) -> Self {
        let mut out = Self::constant(f);
        for i in 0..N {
            out.grad[i] = df * self.grad[i];
            for j in 0..N {
                out.hess[i][j] = df * self.hess[i][j] + d2f * self.grad[i] * self.grad[j];
            }
        }
        out
    }

    /// `a * x + b * y` component-wise (value, gradient and Hessian).
    #[inline]
    fn lin(x: &Self, a: f64, y: &Self, b: f64) -> Self {
        let mut out = Self::constant(a * x.re + b * y.re);
        for i in 0..N {
            out.grad[i] = a * x.grad[i] + b * y.grad[i];
            for j in 0..N {
                out.hess[i][j] = a * x.hess[i][j] + b * y.hess[i][j];
            }
        }
        out
    }
}

impl<const N: usize> Add for Dual2<N> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        Self::lin(&self, 1.0, &rhs, 1.0)
    }
}

impl<const N: usize> Sub for Dual2<N> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        Self::lin(&self, 1.0, &rhs, -1.0)
    }
}

impl<const N: usize> Mul for Dual2<N> {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        let mut out = Self::lin(&self, rhs.re, &rhs, self.re);
        out.re = self.re * rhs.re;
        for i in 0..N {
            for j in 0..N {
                out.hess[i][j] += self.grad[i] * rhs.grad[j] + rhs.grad[i] * self.grad[j];
            }
        }
        out
    }
}

impl<const N: usize> Div for Dual2<N> {
    type Output = Self;
    #[inline]
    fn div(self, rhs: Self) -> Self {
        let r = rhs.re;
        self * rhs.chain(1.0 / r, -1.0 / (r * r), 2.0 / (r * r * r))
    }
}

impl<const N: usize> Neg for Dual2<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl<const N: usize> Add<f64> for Dual2<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, rhs: f64) -> Self {
        self.re += rhs;
        self
    }
}

impl<const N: usize> Sub<f64> for Dual2<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, rhs: f64) -> Self {
        self.re -= rhs;
        self
    }
}

impl<const N: usize> Mul<f64> for Dual2<N> {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: f64) -> Self {
        Self::lin(&self, rhs, &self, 0.0)
    }
}

impl<const N: usize> Div<f64> for Dual2<N> {
    type Output = Self;
    #[inline]
    fn div(self, rhs: f64) -> Self {
        self * (1.0 / rhs)
    }
}

macro_rules! assign_ops {
    ($($tr:ident $m:ident $op:tt $rhs:ty),*) => {$(
        impl<const N: usize> $tr<$rhs> for Dual2<N> {
            #[inline]
            fn $m(&mut self, rhs: $rhs) {
                *self = *self $op rhs;
            }
        }
    )*};
}
assign_ops!(
    AddAssign add_assign + Self, SubAssign sub_assign - Self, MulAssign mul_assign * Self,
    DivAssign div_assign / Self, AddAssign add_assign + f64, SubAssign sub_assign - f64,
    MulAssign mul_assign * f64, DivAssign div_assign / f64
);

impl<const N: usize> Scalar for Dual2<N> {
    #[inline]
    fn from_f64(value: f64) -> Self {
        Self::constant(value)
    }
    #[inline]
    fn value(&self) -> f64 {
        self.re
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.re))
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e, e)
    }
    #[inline]
    fn ln(self) -> Self {
        let x = self.re;
        self.chain(x.ln(), 1.0 / x, -1.0 / (x * x))
    }
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        let d = 1.0 - t * t;
        self.chain(t, d, -2.0 * t * d)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        let x = self.re;
        let nf = f64::from(n);
        let d2 = if n == 0 || n == 1 {
            0.0
        } else {
            nf * (nf - 1.0) * x.powi(n - 2)
        };
        let d1 = if n == 0 { 0.0 } else { nf * x.powi(n - 1) };
        self.chain(x.powi(n), d1, d2)
    }
    #[inline]
    fn abs(self) -> Self {
        let s = if self.re > 0.0 {
            1.0
        } else if self.re < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.chain(self.re.abs(), s, 0.0)
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.re.is_finite()
            && self.grad.iter().all(|g| g.is_finite())
            && self.hess.iter().flatten().all(|h| h.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function of two variables using every operation.
    fn f<S: Scalar>(x: S, y: S) -> S {
        let a = (x * y + 2.0).sqrt() * x.sin() - y.cos() / (x * x + 1.0);
        let b = (x - y * 0.5).exp() * (y + 3.0).ln() + (x * 0.3).tanh() * y.powi(3);
        let c = (x - 4.0).abs() * y - S::from_f64(1.5) / (y + 2.0) + (x - y) * (x + y);
        a + b * c - (-x)
    }

    #[test]
    fn hessian_matches_central_differences() {
        for &(x, y) in &[(0.3, 0.7), (1.2, -0.4), (-0.8, 1.5)] {
            let d = f(Dual2::<2>::variable(x, 0), Dual2::<2>::variable(y, 1));
            assert!((d.re - f(x, y)).abs() < 1e-14);
            let h = 1e-4;
            let grad = |x: f64, y: f64| {
                let g = f(
                    crate::Dual::<2>::variable(x, 0),
                    crate::Dual::<2>::variable(y, 1),
                );
                g.eps
            };
            for (i, (dx, dy)) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
                let gp = grad(x + dx, y + dy);
                let gm = grad(x - dx, y - dy);
                for j in 0..2 {
                    let fd = (gp[j] - gm[j]) / (2.0 * h);
                    assert!(
                        (fd - d.hess[j][i]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "at ({x}, {y}) d2/d{j}d{i}: {} vs {fd}",
                        d.hess[j][i]
                    );
                }
                assert!((d.grad[i] - grad(x, y)[i]).abs() < 1e-12);
            }
            assert_eq!(d.hess[0][1], d.hess[1][0]);
        }
    }
}
