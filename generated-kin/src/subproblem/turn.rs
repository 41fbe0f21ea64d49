//! An angle as the pair of which `atan2` gives it, so that a plan rotates by it without
//! trigonometry and takes the angle itself only for its output.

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
}
