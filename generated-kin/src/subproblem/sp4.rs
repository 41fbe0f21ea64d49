//! SP4: the rotation about one axis that puts a point at a given height along a direction.

use super::sp1::prepare;
use super::turn::Turn;
use super::vector::{Vec3, cross, dot, unit_axis};
use super::{Angles, DOUBLE_ROOT_SINE, EXACT_TOLERANCE, Solutions};
use crate::math;

/// SP4: `t` with `h^T R(k, t) p = d`, `k` a unit axis through the origin, `h` a direction
/// (normalised if it is not unit), `p` a point, `d` a signed height: the plane `h^T x = d`
/// met by the circle of `p` about `k` (joint 1 of the UR class: the tool's offset from the
/// plane of the parallel axes).
///
/// `h^T R(k, t) p = e + a cos t + b sin t` with `e = (k · p)(k · h)`,
/// `a = (k × p) · (k × h)` (the parts across `k`) and `b = (k × p) · h`; with
/// `r = sqrt(a^2 + b^2)`, the height runs between `e - r` and `e + r`, the top at
/// `phi = atan2(b, a)`. With `c = d - e`:
/// - `|c| < r`: two solutions, `phi + psi` then `phi - psi`, `cos psi = c / r`, the sine
///   from `sqrt((r - c)(r + c))`.
/// - `c` beyond `r` (or `-r`) by at most the tolerance, or inside with the two roots closer
///   than [`DOUBLE_ROOT_SINE`] (`sin psi` below it): one double root, `phi` (or `phi + pi`),
///   exact.
/// - `|c| > r` by more: the least-squares candidate is the end nearer `d`, which minimises
///   `|h^T R(k, t) p - d|`.
///
/// Degenerate when the height does not depend on `t` (`r` within the tolerance: `h` or `p`
/// parallel to `k`): one value, `phi` (0 when `a = b = 0`), exact when `|c|` is within the
/// tolerance. The tolerance scales with `max(|p_i|, |d|)`.
pub fn sp4(h: &Vec3, k: &Vec3, p: &Vec3, d: f64) -> Angles {
    sp4_with_tolerance(h, k, p, d, EXACT_TOLERANCE)
}

/// [`sp4`] with a relative tolerance `tol` in place of [`EXACT_TOLERANCE`].
pub fn sp4_with_tolerance(h: &Vec3, k: &Vec3, p: &Vec3, d: f64, tol: f64) -> Angles {
    sp4_turns(h, k, p, d, tol).map(0.0, Turn::angle)
}

/// [`sp4_with_tolerance`] with its angles as [`Turn`]s.
#[inline(always)]
pub(crate) fn sp4_turns(h: &Vec3, k: &Vec3, p: &Vec3, d: f64, tol: f64) -> Solutions<Turn, 2> {
    let (Some(h), Some(k), Some((p, _, d, scale))) =
        (unit_axis(h), unit_axis(k), prepare(p, &[0.0; 3], d))
    else {
        return Solutions::invalid(Turn::new(1.0, 0.0));
    };
    let kxp = cross(&k, &p);
    let kxh = cross(&k, &h);
    let a = dot(&kxp, &kxh);
    let b = dot(&kxp, &h);
    let c = d - dot(&k, &p) * dot(&k, &h);
    let r = math::sqrt(a * a + b * b);
    let tol_abs = tol * scale;
    let one = |t: Turn, exact: bool, free: bool| {
        Solutions::from_values(&[t], Turn::new(1.0, 0.0), exact, free)
    };
    if r <= tol_abs {
        return one(Turn::new(a, b), c <= r + tol_abs && c >= -r - tol_abs, true);
    }
    if c >= r {
        return one(Turn::new(a, b), c <= r + tol_abs, false);
    }
    if c <= -r {
        return one(Turn::new(-a, -b), c >= -r - tol_abs, false);
    }
    let w = math::sqrt((r - c) * (r + c));
    if w <= DOUBLE_ROOT_SINE * r {
        let top = if c > 0.0 { 1.0 } else { -1.0 };
        return one(Turn::new(top * a, top * b), true, false);
    }
    let plus = Turn::new(a * c - b * w, b * c + a * w);
    let minus = Turn::new(a * c + b * w, b * c - a * w);
    Solutions::from_values(&[plus, minus], Turn::new(1.0, 0.0), true, false)
}
