//! SP3: the rotation about one axis that puts a point at a given distance from another.

use super::sp1::{AboutAxis, prepare};
use super::turn::Turn;
use super::vector::{Vec3, unit_axis};
use super::{Angles, DOUBLE_ROOT_SINE, EXACT_TOLERANCE, Solutions};
use crate::math;

/// SP3: `t` with `|R(k, t) p1 - p2| = d`, `k` a unit axis through the origin (the elbow: `p1`
/// the wrist centre as the elbow joint carries it, `p2` the point whose distance is known).
///
/// As `t` turns, `R(k, t) p1` runs on a circle about `k`, and its distance from `p2` runs
/// between `d_min = sqrt((k·p1 - k·p2)^2 + (|k × p1| - |k × p2|)^2)`, at
/// `phi = atan2((k × p1) · p2, (k × p1) · (k × p2))`, and `d_max` (the same with the sum of the
/// distances from the axis), at `phi + pi`. So:
/// - `d_min < d < d_max`: two solutions, `phi + psi` then `phi - psi` with `psi` in `(0, pi)`
///   given by `cos psi = c / r`, `r = |k × p1| |k × p2|`,
///   `c = (|k×p1|^2 + |k×p2|^2 + (k·p1 - k·p2)^2 - d^2) / 2`, its sine from
///   `r^2 - c^2 = (d^2 - d_min^2)(d_max^2 - d^2) / 4` (factored, so exact near the ends).
/// - `d` below `d_min` (or above `d_max`) by at most the tolerance, or inside with the two
///   roots closer than [`DOUBLE_ROOT_SINE`]: one double root, `phi` (or `phi + pi`), exact.
/// - `d` outside `[d_min, d_max]` by more: no solution; the least-squares candidate is the end
///   nearer `d`, which minimises `| |R(k, t) p1 - p2| - d |` (and `| |..|^2 - d^2 |`).
///
/// Degenerate when the distance does not depend on `t` (`d_max - d_min` within twice the
/// tolerance: `p1` or `p2` on the axis): one value, `phi`, exact when `d` is in the range. A
/// negative `d` is never reached; its candidate is `phi`.
pub fn sp3(k: &Vec3, p1: &Vec3, p2: &Vec3, d: f64) -> Angles {
    sp3_with_tolerance(k, p1, p2, d, EXACT_TOLERANCE)
}

/// [`sp3`] with a relative tolerance `tol` in place of [`EXACT_TOLERANCE`].
pub fn sp3_with_tolerance(k: &Vec3, p1: &Vec3, p2: &Vec3, d: f64, tol: f64) -> Angles {
    sp3_turns(k, p1, p2, d, tol).map(0.0, Turn::angle)
}

/// [`sp3_with_tolerance`] with its angles as [`Turn`]s.
#[inline(always)]
pub(crate) fn sp3_turns(k: &Vec3, p1: &Vec3, p2: &Vec3, d: f64, tol: f64) -> Solutions<Turn, 2> {
    let (Some(k), Some((p1, p2, d, scale))) = (unit_axis(k), prepare(p1, p2, d)) else {
        return Solutions::invalid(Turn::new(1.0, 0.0));
    };
    let g = AboutAxis::new(&k, &p1, &p2);
    let tol_abs = tol * scale;
    let one = |t: Turn, exact: bool, free: bool| {
        Solutions::from_values(&[t], Turn::new(1.0, 0.0), exact, free)
    };
    let (d_min, d_max) = (g.d_min(), g.d_max());
    if g.is_free(tol_abs) {
        let reached = d >= d_min - tol_abs && d <= d_max + tol_abs;
        return one(g.closest(), reached, true);
    }
    if d <= d_min {
        return one(g.closest(), d >= d_min - tol_abs, false);
    }
    if d >= d_max {
        return one(g.farthest(), d <= d_max + tol_abs, false);
    }
    // Strictly inside the range: (cos, sin) of t = phi ± psi is (a, b) turned by ±psi,
    // scaled by r^2, so each root is one atan2 of unnormalised sums.
    let c = 0.5 * (g.r1 * g.r1 + g.r2 * g.r2 + g.dz * g.dz - d * d);
    let w = 0.5 * math::sqrt((d - d_min) * (d + d_min) * ((d_max - d) * (d_max + d)));
    if w <= DOUBLE_ROOT_SINE * g.r1 * g.r2 {
        let end = if d - d_min <= d_max - d {
            g.closest()
        } else {
            g.farthest()
        };
        return one(end, true, false);
    }
    let (a, b) = (g.a, g.b);
    let plus = Turn::new(a * c - b * w, b * c + a * w);
    let minus = Turn::new(a * c + b * w, b * c - a * w);
    Solutions::from_values(&[plus, minus], Turn::new(1.0, 0.0), true, false)
}
