//! Inverse kinematics: analytic for the JACO2-type 7-DOF arm with theta3 as the redundancy
//! parameter ([`AnalyticIk`], the paper's Algorithm 1 in [`AnalyticIk::search`]), and
//! numerical for any arm through [`Kinematics`](crate::Kinematics) (the paper's Algorithm 2
//! in [`solve_numeric`], a damped Levenberg-Marquardt variant with random restarts in
//! [`solve_lm`]).
//!
//! Every solver returns a value: an [`IkSolution`] whose residual position and orientation
//! errors (recomputed by the arm's own forward kinematics) are within the requested
//! [`Tolerance`], or an [`IkError`] that says why not and carries the closest candidate
//! found. Nothing panics, and an `Ok` never exceeds its tolerance.
//!
//! Targets are checked first ([`validate_target`]): every entry finite, the rotation
//! orthonormal with `det = +1` within [`ROTATION_TOLERANCE`]
//! (`1e-6` on the entries of `R R^T - I` and on `det R - 1`); a rotation within the tolerance
//! is replaced by its nearest rotation before solving, and residuals are measured against
//! that projected target.
//!
//! Angles: a joint with limits is reported by its representative modulo 2 pi inside the limits;
//! a joint without limits by the representative nearest the reference configuration (the seed
//! or the previous solution), or in `(-pi, pi]` when there is none. The derivation of the
//! analytic solution and the algorithms are documented in `docs/ik.md`.

pub mod analytic;
pub mod error;
pub mod numeric;
pub mod options;
pub mod report;
pub mod search;

use core::f64::consts::{PI, TAU};

pub use analytic::{AnalyticIk, AnalyticSolutions, SINGULAR_WRIST};
pub use error::IkError;
pub use numeric::{solve_lm, solve_numeric};
pub use options::{BranchPolicy, LmOptions, NullSpace, NumericOptions, SearchOptions, Tolerance};
pub use report::{Branch, IkSolution, Sign};
pub use search::{Cost, CostContext, SearchCost};

use crate::pose::Pose;
use crate::pose_error::{ROTATION_TOLERANCE, nearest_rotation, rotation_defect};
use crate::table::JointLimits;

/// Checks a target pose and returns it with its rotation projected onto the nearest rotation.
///
/// Errors: [`IkError::NonFiniteTarget`] if an entry is NaN or infinite (the entry index in
/// [`Pose::to_row_major`] order); [`IkError::NotARotation`] if
/// [`rotation_defect`] exceeds [`ROTATION_TOLERANCE`] (reflections included: `det = -1`).
pub fn validate_target<const N: usize>(target: &Pose<f64>) -> Result<Pose<f64>, IkError<N>> {
    if let Some((entry, &value)) = target
        .to_row_major()
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(IkError::NonFiniteTarget { entry, value });
    }
    let defect = rotation_defect(&target.rotation);
    if defect.is_nan() || defect > ROTATION_TOLERANCE {
        return Err(IkError::NotARotation {
            error: defect,
            tolerance: ROTATION_TOLERANCE,
        });
    }
    Ok(Pose {
        rotation: nearest_rotation(&target.rotation),
        translation: target.translation,
    })
}

/// Checks that a seed (or previous configuration) is finite.
pub(crate) fn check_seed<const N: usize>(seed: &[f64; N]) -> Result<(), IkError<N>> {
    match seed.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(IkError::NonFiniteSeed { index, value }),
        None => Ok(()),
    }
}

/// `x` wrapped into `(-pi, pi]`.
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    // Fast paths without `fmod` for the common cases (within one or two turns).
    if x > -PI && x <= PI {
        return x;
    }
    let r = if x > PI { x - TAU } else { x + TAU };
    if r > -PI && r <= PI {
        return r;
    }
    let r = (x + PI).rem_euclid(TAU) - PI;
    // rem_euclid gives [0, 2pi): r in [-pi, pi); move -pi to pi.
    if r <= -PI { r + TAU } else { r }
}

/// The largest joint difference between `a` and `b` modulo 2 pi (in `[0, pi]`): how far apart
/// two configurations are when whole turns of a joint do not count.
pub fn angle_distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(x - y).abs())
        .fold(0.0, f64::max)
}

/// Whether every joint of `q` that has limits lies within them (the bounds included).
pub fn within_limits<const N: usize>(q: &[f64; N], limits: &[Option<JointLimits>; N]) -> bool {
    limits
        .iter()
        .zip(q)
        .all(|(l, &x)| l.is_none_or(|l| l.contains(x)))
}

/// `x` moved by whole turns into `[lower, lower + 2 pi)`.
#[inline]
fn from_lower(x: f64, lower: f64) -> f64 {
    let r = if x < lower { x + TAU } else { x - TAU };
    if r >= lower && r < lower + TAU {
        r
    } else {
        lower + (x - lower).rem_euclid(TAU)
    }
}

/// Slack (radians) with which an angle just outside a joint limit through rounding is still
/// accepted (and clamped onto the limit). Near a double root of the closed form (where the
/// shoulder's two branches meet) a joint that is exactly on its limit comes back a few 1e-12
/// rad outside; clamping moves the pose by at most the slack times the arm's reach, and every
/// analytic solution is verified against the target afterwards, so a clamp that spoils it is
/// dropped, not returned.
pub const LIMIT_SLACK: f64 = 1e-11;

/// The representative of the angle `x` (modulo 2 pi) for a joint with `limits`:
///
/// - with limits: `lower + ((x - lower) mod 2 pi)` if that is within the limits (up to
///   [`LIMIT_SLACK`], clamped onto them); if the limits span 2 pi or more, the in-limit
///   representative nearest `reference` when there is one; `None` if no representative lies
///   within the limits;
/// - without limits: the representative nearest `reference`, or `x` wrapped into `(-pi, pi]`.
#[inline]
pub fn angle_in_limits(x: f64, limits: Option<JointLimits>, reference: Option<f64>) -> Option<f64> {
    // The common cases inline (Algorithm 1 maps every joint of every sample): no limits, or
    // limits spanning less than a turn that contain `x`; the rest out of line.
    match limits {
        None => Some(match reference {
            Some(r) => r + wrap_angle(x - r),
            None => wrap_angle(x),
        }),
        Some(lim) if lim.upper - lim.lower < TAU && lim.contains(x) => Some(x),
        _ => representative(x, limits, reference),
    }
}

/// [`angle_in_limits`] past its common cases.
fn representative(x: f64, limits: Option<JointLimits>, reference: Option<f64>) -> Option<f64> {
    let Some(lim) = limits else {
        return Some(match reference {
            Some(r) => r + wrap_angle(x - r),
            None => wrap_angle(x),
        });
    };
    let span = lim.upper - lim.lower;
    if span >= TAU {
        // Several representatives fit: the one nearest the reference (or x itself).
        let target = reference.unwrap_or(x);
        let near = target + wrap_angle(x - target);
        let mut best: Option<f64> = None;
        for v in [near, near - TAU, near + TAU] {
            if lim.contains(v) && best.is_none_or(|b| (v - target).abs() < (b - target).abs()) {
                best = Some(v);
            }
        }
        return best.or_else(|| {
            // Only by rounding outside: clamp.
            let v = near.clamp(lim.lower, lim.upper);
            (wrap_angle(v - x).abs() <= LIMIT_SLACK).then_some(v)
        });
    }
    if lim.contains(x) {
        return Some(x);
    }
    let r = from_lower(x, lim.lower);
    if r <= lim.upper {
        return Some(r);
    }
    if r - lim.upper <= LIMIT_SLACK {
        return Some(lim.upper);
    }
    if lim.lower + TAU - r <= LIMIT_SLACK {
        return Some(lim.lower);
    }
    None
}

/// `x` moved into `limits` for an iterative solver: its in-limit representative if it has one,
/// otherwise the limit nearest to it around the circle. Joints without limits are unchanged.
#[inline]
pub(crate) fn project_into_limits(x: f64, limits: Option<JointLimits>) -> f64 {
    let Some(lim) = limits else { return x };
    if lim.contains(x) {
        return x;
    }
    if let Some(r) = angle_in_limits(x, limits, Some(x)) {
        return r;
    }
    let to_lower = wrap_angle(lim.lower - x).abs();
    let to_upper = wrap_angle(x - lim.upper).abs();
    if to_lower <= to_upper {
        lim.lower
    } else {
        lim.upper
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_is_half_open() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
        assert!((wrap_angle(-0.3) + 0.3).abs() < 1e-15);
    }

    #[test]
    fn representatives_respect_limits() {
        let lim = Some(JointLimits {
            lower: 49f64.to_radians(),
            upper: 311f64.to_radians(),
        });
        let r = angle_in_limits((-60f64).to_radians(), lim, None);
        assert!((r.unwrap_or(0.0) - 300f64.to_radians()).abs() < 1e-12);
        assert_eq!(angle_in_limits(0.3, lim, None), None);
        let r = angle_in_limits(0.1, None, Some(10.0)).unwrap_or(0.0);
        assert!((r - (0.1 + 2.0 * TAU)).abs() < 1e-12);
        assert!((project_into_limits(0.5, lim) - 49f64.to_radians()).abs() < 1e-12);
        assert!((project_into_limits(-0.5, lim) - 311f64.to_radians()).abs() < 1e-12);
        // Limits wider than a turn: the in-limit representative nearest the reference.
        let wide = Some(JointLimits {
            lower: (-200f64).to_radians(),
            upper: 200f64.to_radians(),
        });
        let r = angle_in_limits(240f64.to_radians(), wide, Some(250f64.to_radians()));
        assert!((r.unwrap_or(0.0) - (-120f64).to_radians()).abs() < 1e-12);
        let r = angle_in_limits(190f64.to_radians(), wide, Some(170f64.to_radians()));
        assert!((r.unwrap_or(0.0) - 190f64.to_radians()).abs() < 1e-12);
        let r = angle_in_limits(190f64.to_radians(), wide, Some(-170f64.to_radians()));
        assert!((r.unwrap_or(0.0) - (-170f64).to_radians()).abs() < 1e-12);
    }
}
