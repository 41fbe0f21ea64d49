//! Proptest strategies over joint configurations (free functions, as nalgebra's are).

use generated_kin::JointLimits;
use proptest::prelude::*;

/// How many cases each property runs: `PROPTEST_CASES` if set (for long runs), else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Configurations anywhere, well beyond `+-pi` (`|q| <= 4 pi`), for total functions like `fk`.
pub fn any_config<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    let four_pi = 4.0 * std::f64::consts::PI;
    proptest::array::uniform(-four_pi..four_pi)
}

/// Configurations within the joint limits (joints without limits over `[-2 pi, 2 pi]`), with
/// about one joint in four pushed to within `1e-6` of one of its limits.
pub fn config_in_limits<const N: usize>(
    limits: [Option<JointLimits>; N],
) -> impl Strategy<Value = [f64; N]> {
    let per_joint: Vec<BoxedStrategy<f64>> = limits
        .iter()
        .map(|l| {
            let (lo, hi) = match l {
                Some(l) => (l.lower, l.upper),
                None => (-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI),
            };
            prop_oneof![
                6 => lo..=hi,
                1 => (0.0..1e-6f64).prop_map(move |e| lo + e),
                1 => (0.0..1e-6f64).prop_map(move |e| hi - e),
            ]
            .boxed()
        })
        .collect();
    per_joint.prop_map(|v| {
        let mut q = [0.0; N];
        for (qi, vi) in q.iter_mut().zip(v) {
            *qi = vi;
        }
        q
    })
}

/// Configurations at least `margin` inside the joint limits (joints without limits over
/// `[-pi, pi]`), uniform per joint: starts that leave room to move in every direction.
pub fn config_inside_limits<const N: usize>(
    limits: [Option<JointLimits>; N],
    margin: f64,
) -> impl Strategy<Value = [f64; N]> {
    let per_joint: Vec<core::ops::RangeInclusive<f64>> = limits
        .iter()
        .map(|l| match l {
            Some(l) => (l.lower + margin)..=(l.upper - margin),
            None => -std::f64::consts::PI..=std::f64::consts::PI,
        })
        .collect();
    per_joint.prop_map(|v| {
        let mut q = [0.0; N];
        for (qi, vi) in q.iter_mut().zip(v) {
            *qi = vi;
        }
        q
    })
}

/// A unit 3-vector, uniform on the sphere (`z` uniform in `[-1, 1]`, azimuth uniform).
pub fn unit_vector() -> impl Strategy<Value = [f64; 3]> {
    (-1.0..=1.0f64, 0.0..std::f64::consts::TAU).prop_map(|(z, phi): (f64, f64)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    })
}

/// Which of the JACO2's singular factors a configuration from [`jaco2_singular_config`] zeroes
/// exactly (its joints 2, 4 and 6 are the ones set to `pi`; see docs/jaco2-singularities.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Jaco2Singular {
    /// `s4 = 0` (`q4 = pi`): the elbow stretched, the boundary singularity.
    Elbow,
    /// `s6 = 0` (`q6 = pi`) alone: a zero factor, but full rank on the redundant arm.
    Wrist,
    /// `s2 = s6 = 0` (`q2 = q6 = pi`): the wrist singularity.
    WristAndShoulder,
    /// `s4 = s6 = 0` (`q4 = q6 = pi`).
    ElbowAndWrist,
}

/// A JACO2 configuration (10 degrees inside its limits, free joints in `[-pi, pi]`) with the
/// factors of the drawn [`Jaco2Singular`] set exactly to zero, in proportions 3 : 2 : 1 : 3
/// (`s4 = 0`, `s6 = 0`, `s2 = s6 = 0`, `s4 = s6 = 0`).
pub fn jaco2_singular_config() -> impl Strategy<Value = (Jaco2Singular, [f64; 7])> {
    use generated_kin::arms::Jaco2;
    use std::f64::consts::PI;
    let kind = prop_oneof![
        3 => Just(Jaco2Singular::Elbow),
        2 => Just(Jaco2Singular::Wrist),
        1 => Just(Jaco2Singular::WristAndShoulder),
        3 => Just(Jaco2Singular::ElbowAndWrist),
    ];
    (
        kind,
        config_inside_limits::<7>(Jaco2::TABLE.limits, 10f64.to_radians()),
    )
        .prop_map(|(kind, mut q)| {
            let joints: &[usize] = match kind {
                Jaco2Singular::Elbow => &[3],
                Jaco2Singular::Wrist => &[5],
                Jaco2Singular::WristAndShoulder => &[1, 5],
                Jaco2Singular::ElbowAndWrist => &[3, 5],
            };
            for &j in joints {
                q[j] = PI;
            }
            (kind, q)
        })
}
