//! SP1: the rotation about one axis that takes one point onto another.

use super::turn::Turn;
use super::vector::{
    Vec3, abs, cross, dot, max_abs, max_or_nan, norm, scale_factor, scaled, unit_axis,
};
use super::{EXACT_TOLERANCE, Solutions};
use crate::math;

/// The parts of `p1` and `p2` along and across a unit axis `k`, shared by SP1 and SP3.
///
/// With `p = (k · p) k + p_perp`, `R(k, t) p = (k · p) k + cos t p_perp + sin t (k × p)`, so
/// `p2 · R(k, t) p1 = (k · p1)(k · p2) + a cos t + b sin t` with `a = p1_perp · p2_perp` and
/// `b = k · (p1 × p2)`: the distance `|R(k, t) p1 - p2|` is least at `t = atan2(b, a)` and
/// greatest at the opposite angle, and runs between [`AboutAxis::d_min`] and
/// [`AboutAxis::d_max`] (methods: SP1 needs neither square root on its common path).
#[derive(Debug, Clone, Copy)]
pub(super) struct AboutAxis {
    /// `(k × p1) · (k × p2)`: `p1_perp · p2_perp`.
    pub a: f64,
    /// `(k × p1) · p2`: `k · (p1 × p2)`.
    pub b: f64,
    /// `|p1_perp|`, `|p2_perp|` and `k · p1 - k · p2`.
    pub r1: f64,
    pub r2: f64,
    pub dz: f64,
}

impl AboutAxis {
    #[inline(always)]
    pub fn new(k: &Vec3, p1: &Vec3, p2: &Vec3) -> AboutAxis {
        let u1 = cross(k, p1);
        let u2 = cross(k, p2);
        let r1 = norm(&u1);
        let r2 = norm(&u2);
        let dz = dot(k, p1) - dot(k, p2);
        AboutAxis {
            a: dot(&u1, &u2),
            b: dot(&u1, p2),
            r1,
            r2,
            dz,
        }
    }

    /// The angle of least distance, `atan2(b, a)` (0 when both are 0).
    #[inline(always)]
    pub fn closest(&self) -> Turn {
        Turn::new(self.a, self.b)
    }

    /// The angle of greatest distance.
    #[inline(always)]
    pub fn farthest(&self) -> Turn {
        Turn::new(-self.a, -self.b)
    }

    /// `sqrt((k·p1 - k·p2)^2 + (|p1_perp| - |p2_perp|)^2)`: the least distance.
    #[inline(always)]
    pub fn d_min(&self) -> f64 {
        let lo = self.r1 - self.r2;
        math::sqrt(self.dz * self.dz + lo * lo)
    }

    /// `sqrt((k·p1 - k·p2)^2 + (|p1_perp| + |p2_perp|)^2)`: the greatest distance.
    #[inline(always)]
    pub fn d_max(&self) -> f64 {
        let hi = self.r1 + self.r2;
        math::sqrt(self.dz * self.dz + hi * hi)
    }

    /// The least distance is within `tol_abs` (compared squared: no square root).
    #[inline(always)]
    pub fn closest_within(&self, tol_abs: f64) -> bool {
        let lo = self.r1 - self.r2;
        self.dz * self.dz + lo * lo <= tol_abs * tol_abs
    }

    /// The distance does not depend on the angle within `tol_abs`: `d_max - d_min` is
    /// `4 r1 r2 / (d_max + d_min)`, formed so to keep its relative accuracy. Since
    /// `d_max + d_min <= 2 (|dz| + r1 + r2)`, a product `r1 r2` above
    /// `tol_abs (|dz| + r1 + r2)` is not free, which settles the common case without the
    /// two square roots.
    #[inline(always)]
    pub fn is_free(&self, tol_abs: f64) -> bool {
        self.is_free_with(tol_abs, self.d_min(), self.d_max())
    }

    /// [`AboutAxis::is_free`] with [`AboutAxis::d_min`] and [`AboutAxis::d_max`] given.
    #[inline(always)]
    pub fn is_free_with(&self, tol_abs: f64, d_min: f64, d_max: f64) -> bool {
        let product = 4.0 * self.r1 * self.r2;
        if product > 4.0 * tol_abs * (abs(self.dz) + self.r1 + self.r2) {
            return false;
        }
        product <= 2.0 * tol_abs * (d_max + d_min)
    }
}

/// The scaled inputs of a two-point call, or `None` for a non-finite one.
#[inline(always)]
pub(super) fn prepare(p1: &Vec3, p2: &Vec3, extra: f64) -> Option<(Vec3, Vec3, f64, f64)> {
    let m = max_or_nan(max_or_nan(max_abs(p1), max_abs(p2)), abs(extra));
    // Rejects NaN (`max_or_nan` keeps it) and infinity.
    if !m.is_finite() {
        return None;
    }
    let f = scale_factor(m);
    Some((scaled(p1, f), scaled(p2, f), extra * f, m * f))
}

/// SP1: `t` with `R(k, t) p1 = p2`, `k` a unit axis through the origin, `p1` and `p2`
/// points of the same frame.
///
/// A solution exists when `p1` and `p2` have the same component along `k` and the same
/// distance from it. The one value is always `atan2((k × p1) · p2, (k × p1) · (k × p2))`,
/// the angle that minimises `|R(k, t) p1 - p2|` (it turns `p1`'s part across `k` onto `p2`'s);
/// it is exact when that least distance,
/// `sqrt((k·p1 - k·p2)^2 + (|k × p1| - |k × p2|)^2)`, is within the tolerance, and the
/// least-squares candidate otherwise. Degenerate when either point is on the axis (within the
/// tolerance): then every `t` gives the same distance, and the value is 0 or whatever the
/// remaining offset gives.
pub fn sp1(k: &Vec3, p1: &Vec3, p2: &Vec3) -> Solutions<f64, 1> {
    sp1_with_tolerance(k, p1, p2, EXACT_TOLERANCE)
}

/// [`sp1`] with a relative tolerance `tol` in place of [`EXACT_TOLERANCE`].
pub fn sp1_with_tolerance(k: &Vec3, p1: &Vec3, p2: &Vec3, tol: f64) -> Solutions<f64, 1> {
    sp1_turn(k, p1, p2, tol).map(0.0, Turn::angle)
}

/// [`sp1_with_tolerance`] with its angle as a [`Turn`].
#[inline(always)]
pub(crate) fn sp1_turn(k: &Vec3, p1: &Vec3, p2: &Vec3, tol: f64) -> Solutions<Turn, 1> {
    let (Some(k), Some((p1, p2, _, scale))) = (unit_axis(k), prepare(p1, p2, 0.0)) else {
        return Solutions::invalid(Turn::new(1.0, 0.0));
    };
    let geometry = AboutAxis::new(&k, &p1, &p2);
    let tol_abs = tol * scale;
    Solutions::from_values(
        &[geometry.closest()],
        Turn::new(1.0, 0.0),
        geometry.closest_within(tol_abs),
        geometry.is_free(tol_abs),
    )
}
