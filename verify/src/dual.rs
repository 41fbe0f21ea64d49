//! Forward-mode automatic differentiation with N directions at once.

use core::ops::{Add, Div, Mul, Neg, Sub};
use generated_kin::Scalar;

/// `re + sum_k eps[k] e_k` with `e_j e_k = 0`: evaluating a function on
/// `Dual::variable(x_k, k)` carries its N partial derivatives along exactly (to rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub re: f64,
    /// The partial derivatives.
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: all derivatives zero.
    pub fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; N] }
    }

    /// The `k`-th independent variable at value `re`.
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        if let Some(e) = eps.get_mut(k) {
            *e = 1.0;
        }
        Dual { re, eps }
    }

    /// Seeds every entry of `x` as its own variable.
    pub fn seed(x: &[f64; N]) -> [Self; N] {
        core::array::from_fn(|k| Self::variable(x[k], k))
    }

    fn map(self, f: f64, df: f64) -> Self {
        Dual { re: f, eps: self.eps.map(|e| e * df) }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual { re: self.re + o.re, eps: core::array::from_fn(|k| self.eps[k] + o.eps[k]) }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual { re: self.re - o.re, eps: core::array::from_fn(|k| self.eps[k] - o.eps[k]) }
    }
}

#[allow(clippy::suspicious_arithmetic_impl, reason = "the product rule adds")]
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual {
            re: self.re * o.re,
            eps: core::array::from_fn(|k| self.eps[k] * o.re + self.re * o.eps[k]),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl, reason = "the quotient rule multiplies")]
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        Dual {
            re: self.re * inv,
            eps: core::array::from_fn(|k| (self.eps[k] * o.re - self.re * o.eps[k]) * inv * inv),
        }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual { re: -self.re, eps: self.eps.map(|e| -e) }
    }
}

impl<const N: usize> Scalar for Dual<N> {
    fn from_f64(x: f64) -> Self {
        Self::constant(x)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.map(s, c), self.map(c, -s))
    }
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.map(r, 0.5 / r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_known_function() {
        // f(x, y) = sin(x) * y / sqrt(x + y^2)
        let (x, y) = (0.7, 1.3);
        let [dx, dy] = Dual::<2>::seed(&[x, y]);
        let (s, _) = dx.sin_cos();
        let f = s * dy / (dx + dy * dy).sqrt();
        let g = |x: f64, y: f64| x.sin() * y / (x + y * y).sqrt();
        let h = 1e-6;
        let fx = (g(x + h, y) - g(x - h, y)) / (2.0 * h);
        let fy = (g(x, y + h) - g(x, y - h)) / (2.0 * h);
        assert!((f.re - g(x, y)).abs() < 1e-15);
        assert!((f.eps[0] - fx).abs() < 1e-8);
        assert!((f.eps[1] - fy).abs() < 1e-8);
    }
}
