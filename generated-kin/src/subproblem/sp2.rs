//! SP2: rotations about two axes through one point that bring two points together.

use super::sp1::{AboutAxis, prepare};
use super::turn::Turn;
use super::vector::{Vec3, abs, combine, cross, dot, norm, scaled, unit_axis};
use super::{AnglePairs, EXACT_TOLERANCE, Solutions};
use crate::math;

/// SP2: `t1, t2` with `R(k1, t1) p1 = R(k2, t2) p2`, `k1` and `k2` unit axes through the
/// origin (joints 1-2 of a spherical shoulder, or 4-5 of a spherical wrist, meeting there).
///
/// The common point `x` lies on the cone of `p1` about `k1` (`k1 · x = k1 · p1`) and on the
/// cone of `p2` about `k2`, and has length `|p1| = |p2|`. Work with the directions
/// `u_i = p_i / |p_i|`: with `c = k1 · k2`, `s = |k1 × k2|`, `a_i = k_i · u_i`, the direction
/// is `x = alpha k1 + beta k2 + gamma (k1 × k2)` with `alpha = (a1 - c a2) / s^2`,
/// `beta = (a2 - c a1) / s^2` and `gamma^2 s^2 = g = 1 - alpha a1 - beta a2`. So:
/// - `g > 0` (beyond the tolerance): the cones meet in two directions, `gamma > 0` first;
///   each angle is the SP1 angle turning `u_i` onto `x`. Exact when `|p1|` and `|p2|` agree
///   within the tolerance; otherwise the two are least-squares candidates (they attain the
///   least residual, `||p1| - |p2||`).
/// - otherwise the cones do not meet (or touch: a double root): the least-squares candidate
///   is the one pair that minimises `|R(k1, t1) p1 - R(k2, t2) p2|`, i.e. the angle between
///   the two rotated vectors (for fixed lengths the distance grows with that angle). The
///   nearest directions of two disjoint cones lie in the plane of `k1` and `k2`, at the
///   in-plane angles `±theta_1` from `k1` and `±theta_2` from `k2`: of the four pairs the
///   candidate is the closest one. Exact (a double root) when its residual is within the
///   tolerance.
///
/// Degenerate when a solution is not isolated:
/// - parallel axes (`s` within the tolerance): only `t1 - t2` (`k2 = k1`) or `t1 + t2`
///   (`k2 = -k1`) is determined; the one pair has `t2 = 0` and `t1` from SP1 of `p1` onto
///   `p2` about `k1`, and every `(t1 + v, t2 + v)` (or `(t1 + v, t2 - v)`) is as good;
/// - a point on its axis (`|k_i × u_i|` within the tolerance): its angle is free (returned
///   as SP1 gives it);
/// - a zero point (length within the tolerance of the scale): both angles are free; the pair
///   is `[0, 0]`, exact only when both are zero.
pub fn sp2(k1: &Vec3, p1: &Vec3, k2: &Vec3, p2: &Vec3) -> AnglePairs {
    sp2_with_tolerance(k1, p1, k2, p2, EXACT_TOLERANCE)
}

/// [`sp2`] with a relative tolerance `tol` in place of [`EXACT_TOLERANCE`].
pub fn sp2_with_tolerance(k1: &Vec3, p1: &Vec3, k2: &Vec3, p2: &Vec3, tol: f64) -> AnglePairs {
    sp2_turns(k1, p1, k2, p2, tol).map([0.0; 2], |[t1, t2]| [t1.angle(), t2.angle()])
}

/// The pairs of SP2 as [`Turn`]s.
pub(crate) type TurnPairs = Solutions<[Turn; 2], 2>;

/// [`sp2_with_tolerance`] with its angles as [`Turn`]s.
#[inline(always)]
pub(crate) fn sp2_turns(k1: &Vec3, p1: &Vec3, k2: &Vec3, p2: &Vec3, tol: f64) -> TurnPairs {
    let (Some(k1), Some(k2), Some((p1, p2, _, scale))) =
        (unit_axis(k1), unit_axis(k2), prepare(p1, p2, 0.0))
    else {
        return Solutions::invalid([Turn::new(1.0, 0.0); 2]);
    };
    let tol_abs = tol * scale;
    let (n1, n2) = (norm(&p1), norm(&p2));
    if n1 <= tol_abs || n2 <= tol_abs {
        let both = n1 <= tol_abs && n2 <= tol_abs;
        return Solutions::from_values(
            &[[Turn::new(1.0, 0.0); 2]],
            [Turn::new(1.0, 0.0); 2],
            both,
            true,
        );
    }
    let w = cross(&k1, &k2);
    let s2 = dot(&w, &w);
    let c = dot(&k1, &k2);
    if s2 <= tol * tol {
        return parallel(&k1, &p1, &p2, tol_abs);
    }
    let u1 = scaled(&p1, 1.0 / n1);
    let u2 = scaled(&p2, 1.0 / n2);
    let (a1, a2) = (dot(&k1, &u1), dot(&k2, &u2));
    let alpha = (a1 - c * a2) / s2;
    let beta = (a2 - c * a1) / s2;
    let g = 1.0 - alpha * a1 - beta * a2;
    // Points on their axes: the angle is free (the cone is a line).
    // |k x u| <= tol, compared squared.
    let (c1, c2) = (cross(&k1, &u1), cross(&k2, &u2));
    let free = dot(&c1, &c1) <= tol * tol || dot(&c2, &c2) <= tol * tol;
    // Two meeting directions `2 sqrt(g)` apart; closer than the tolerance is a double root.
    if g > 0.25 * tol * tol {
        let gamma = math::sqrt(g / s2);
        let v = combine(alpha, &k1, beta, &k2);
        let mut pairs = [[Turn::new(1.0, 0.0); 2]; 2];
        for (pair, sign) in pairs.iter_mut().zip([1.0, -1.0]) {
            let x = combine(1.0, &v, sign * gamma, &w);
            *pair = [turn(&k1, &u1, &x), turn(&k2, &u2, &x)];
        }
        let exact = abs(n1 - n2) <= tol_abs;
        return Solutions::from_values(&pairs, [Turn::new(1.0, 0.0); 2], exact, free);
    }
    nearest_in_plane(&k1, &u1, n1, &k2, &u2, n2, c, s2, tol_abs, free)
}

/// The SP1 angle turning the direction `u` onto the direction `x` about `k`.
#[inline(always)]
fn turn(k: &Vec3, u: &Vec3, x: &Vec3) -> Turn {
    let kxu = cross(k, u);
    Turn::new(dot(&kxu, &cross(k, x)), dot(&kxu, x))
}

/// Parallel axes: `t2 = 0` and `t1` from SP1 about `k1`.
#[cold]
pub(super) fn parallel(k1: &Vec3, p1: &Vec3, p2: &Vec3, tol_abs: f64) -> TurnPairs {
    let g = AboutAxis::new(k1, p1, p2);
    let pair = [g.closest(), Turn::new(1.0, 0.0)];
    Solutions::from_values(
        &[pair],
        [Turn::new(1.0, 0.0); 2],
        g.closest_within(tol_abs),
        true,
    )
}

/// The least-squares pair of two cones that do not meet: the closest of the four pairs of
/// their directions in the plane of `k1` and `k2`.
#[allow(
    clippy::too_many_arguments,
    reason = "the parts of one computation, split out to keep the common path short"
)]
#[cold]
pub(super) fn nearest_in_plane(
    k1: &Vec3,
    u1: &Vec3,
    n1: f64,
    k2: &Vec3,
    u2: &Vec3,
    n2: f64,
    c: f64,
    s2: f64,
    tol_abs: f64,
    free: bool,
) -> TurnPairs {
    let s = math::sqrt(s2);
    // In-plane frame: e1 = k1, e2 = the unit part of k2 across k1; k2 = (c, s).
    let e2 = scaled(&combine(1.0, k2, -c, k1), 1.0 / s);
    let (a1, r1) = (dot(k1, u1), norm(&cross(k1, u1)));
    let (a2, r2) = (dot(k2, u2), norm(&cross(k2, u2)));
    // Cone 1 meets the plane at (a1, ±r1); cone 2 at a2 k2 ± r2 k2_perp, k2_perp = (-s, c).
    let mut best = (f64::NEG_INFINITY, [0.0; 2], [0.0; 2]);
    for sigma1 in [1.0, -1.0] {
        for sigma2 in [1.0, -1.0] {
            let x1 = [a1, sigma1 * r1];
            let x2 = [a2 * c - sigma2 * r2 * s, a2 * s + sigma2 * r2 * c];
            let cosine = x1[0] * x2[0] + x1[1] * x2[1];
            if cosine > best.0 {
                best = (cosine, x1, x2);
            }
        }
    }
    let (_, x1, x2) = best;
    let residual = {
        let dx = n1 * x1[0] - n2 * x2[0];
        let dy = n1 * x1[1] - n2 * x2[1];
        math::sqrt(dx * dx + dy * dy)
    };
    let x1 = combine(x1[0], k1, x1[1], &e2);
    let x2 = combine(x2[0], k1, x2[1], &e2);
    let pair = [turn(k1, u1, &x1), turn(k2, u2, &x2)];
    Solutions::from_values(&[pair], [Turn::new(1.0, 0.0); 2], residual <= tol_abs, free)
}
