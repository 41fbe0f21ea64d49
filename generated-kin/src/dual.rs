//! A tiny forward-mode dual number with `M` derivative directions, so generated (generic) code
//! gives all its partial derivatives in one evaluation, exactly to rounding: `dJ/dq_k` for the
//! avoidance strategies, the gradients of the singularity factors for the class distances, and
//! the derivative checks in `verify`. No finite differences anywhere.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::pose::Jacobian;
use crate::scalar::Scalar;

/// `re + sum_k eps[k] e_k` with `e_j e_k = 0`: a value and its `M` partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const M: usize> {
    /// The value.
    pub re: f64,
    /// The partial derivatives, one per seeded direction.
    pub eps: [f64; M],
}

impl<const M: usize> Dual<M> {
    /// A constant (all derivatives zero).
    #[inline]
    pub fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; M] }
    }

    /// The `k`-th independent variable at value `re` (derivative 1 in direction `k`; an
    /// out-of-range `k` gives a constant).
    #[inline]
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; M];
        if let Some(e) = eps.get_mut(k) {
            *e = 1.0;
        }
        Dual { re, eps }
    }

    /// Every entry of `x` seeded as its own variable.
    #[inline]
    pub fn seed(x: &[f64; M]) -> [Self; M] {
        core::array::from_fn(|k| Self::variable(x[k], k))
    }

    /// The value `f` with derivatives `df * eps` (the chain rule of a unary function).
    #[inline]
    fn chain(self, f: f64, df: f64) -> Self {
        Dual {
            re: f,
            eps: self.eps.map(|e| e * df),
        }
    }
}

impl<const M: usize> Add for Dual<M> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual {
            re: self.re + o.re,
            eps: core::array::from_fn(|k| self.eps[k] + o.eps[k]),
        }
    }
}

impl<const M: usize> Sub for Dual<M> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual {
            re: self.re - o.re,
            eps: core::array::from_fn(|k| self.eps[k] - o.eps[k]),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl, reason = "the product rule adds")]
impl<const M: usize> Mul for Dual<M> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual {
            re: self.re * o.re,
            eps: core::array::from_fn(|k| self.eps[k] * o.re + self.re * o.eps[k]),
        }
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "the quotient rule multiplies"
)]
impl<const M: usize> Div for Dual<M> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let re = self.re * inv;
        Dual {
            re,
            eps: core::array::from_fn(|k| (self.eps[k] - re * o.eps[k]) * inv),
        }
    }
}

impl<const M: usize> Neg for Dual<M> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            eps: self.eps.map(|e| -e),
        }
    }
}

impl<const M: usize> Scalar for Dual<M> {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Self::constant(x)
    }

    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = crate::math::sin_cos(self.re);
        (self.chain(s, c), self.chain(c, -s))
    }

    /// The square root; at `0` the (infinite) derivative is replaced by `0`, so a constant
    /// `sqrt(0)` in emitted code never turns derivatives into NaN.
    #[inline]
    fn sqrt(self) -> Self {
        let r = crate::math::sqrt(self.re);
        let d = if r > 0.0 { 0.5 / r } else { 0.0 };
        self.chain(r, d)
    }
}

/// The Jacobian and its `N` partial derivatives from one evaluation of a generic Jacobian
/// function at dual joint values: `(J, [dJ/dq_0, ..., dJ/dq_{N-1}])`.
///
/// `jacobian` is typically a generated arm's `Arm::jacobian::<Dual<N>>`.
pub fn jacobian_derivatives_with<const N: usize>(
    q: &[f64; N],
    jacobian: impl FnOnce(&[Dual<N>; N]) -> Jacobian<Dual<N>, N>,
) -> (Jacobian<f64, N>, [Jacobian<f64, N>; N]) {
    let jd = jacobian(&Dual::seed(q));
    let mut j = [[0.0; N]; 6];
    let mut dj = [[[0.0; N]; 6]; N];
    for (r, row) in jd.iter().enumerate() {
        for (c, entry) in row.iter().enumerate() {
            j[r][c] = entry.re;
            for (k, d) in entry.eps.iter().enumerate() {
                dj[k][r][c] = *d;
            }
        }
    }
    (j, dj)
}
