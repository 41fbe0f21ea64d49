//! An angle as the pair of which `atan2` gives it, so that a plan rotates by it without
//! trigonometry and takes the angle itself only for its output.

use wide::f64x2;

use crate::math;

/// The angle `t = atan2(y, x)` held as the unnormalised pair `(x, y) = r (cos t, sin t)`,
/// `r >= 0`: what each subproblem computes before its `atan2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Turn {
    pub x: f64,
    pub y: f64,
}

impl Turn {
    #[inline(always)]
    pub const fn new(x: f64, y: f64) -> Turn {
        Turn { x, y }
    }

    /// `atan2(y, x)`, in `[-pi, pi]`.
    #[inline(always)]
    pub fn angle(self) -> f64 {
        crate::atan2::atan2(self.y, self.x)
    }

    /// `(sin t, cos t)` of [`Turn::angle`]: the pair normalised, the same angle's
    /// `sin_cos` where the pair is too small to normalise (signed zeros included, so
    /// `(-0, 0)` is `pi` both ways), or not finite.
    #[inline(always)]
    pub fn sin_cos(self) -> (f64, f64) {
        let r2 = self.x * self.x + self.y * self.y;
        if r2 >= f64::MIN_POSITIVE && r2.is_finite() {
            let inv = 1.0 / math::sqrt(r2);
            (self.y * inv, self.x * inv)
        } else {
            self.sin_cos_slow()
        }
    }

    #[cold]
    fn sin_cos_slow(self) -> (f64, f64) {
        math::sin_cos(self.angle())
    }

    /// The angles of two turns, by one two-lane `atan2` (each as [`Turn::angle`]).
    #[inline(always)]
    pub fn angles(a: Turn, b: Turn) -> [f64; 2] {
        crate::atan2::atan2_x2([a.y, b.y], [a.x, b.x])
    }

    /// [`Turn::sin_cos`] of two turns, in two lanes (each as the one-turn function).
    #[inline(always)]
    pub fn sin_cos_pair(a: Turn, b: Turn) -> [(f64, f64); 2] {
        let (x, y) = (f64x2::from([a.x, b.x]), f64x2::from([a.y, b.y]));
        let r2 = x * x + y * y;
        let normal = r2.simd_ge(f64x2::splat(f64::MIN_POSITIVE)) & r2.is_finite();
        if !normal.all() {
            return [a.sin_cos(), b.sin_cos()];
        }
        let inv = f64x2::ONE / r2.sqrt();
        let ([s0, s1], [c0, c1]) = ((y * inv).to_array(), (x * inv).to_array());
        [(s0, c0), (s1, c1)]
    }
}
