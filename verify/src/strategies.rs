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
