//! Small checks on JACO2 configurations shared by the IK tests: `verify/tests/ik.rs` uses them
//! as `verify::jaco2`, and `generated-kin/tests/ik.rs` (which cannot depend on `verify`)
//! includes this file with `#[path]`, so each exists once.

use generated_kin::Pose;
use generated_kin::arms::Jaco2;
use generated_kin::ik::wrap_angle;
use generated_kin::pose_error::pose_residuals;

/// Largest joint difference modulo 2 pi.
pub fn angle_distance(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(x - y).abs())
        .fold(0.0, f64::max)
}

/// Whether every limited joint of `q` is within the JACO2's limits.
pub fn in_limits(q: &[f64; 7]) -> bool {
    Jaco2::TABLE
        .limits
        .iter()
        .zip(q)
        .all(|(l, &x)| l.is_none_or(|l| l.contains(x)))
}

/// Position (m) and orientation (rad) residuals of the JACO2's `fk(q)` against `target`.
pub fn residuals(q: &[f64; 7], target: &Pose<f64>) -> (f64, f64) {
    pose_residuals(target, &Jaco2::fk(q))
}
