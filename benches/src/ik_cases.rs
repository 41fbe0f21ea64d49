//! The inputs of the inverse-kinematics benchmarks: the JACO2's (`benches/ik.rs`, shared with
//! the instruction-count driver `examples/ik_search.rs`) and any arm's ([`crate::compare`]).

use std::f64::consts::PI;

use generated_kin::arms::Jaco2;
use generated_kin::ik::angle_in_limits;
use generated_kin::rng::XorShift;
use generated_kin::{JointLimits, Kinematics, Pose};

use crate::{N, SEED};

/// How far the previous configuration of a path is from the true one, per joint, radians.
pub const PATH_STEP: f64 = 0.01;

/// One benchmark input of an `M`-joint arm (the JACO2's by default).
#[derive(Debug, Clone)]
pub struct Case<const M: usize = N> {
    /// `fk(q)` of a random in-limit configuration `q`.
    pub target: Pose<f64>,
    /// That configuration.
    pub q: [f64; M],
    /// The previous configuration of a path: `q` with each joint moved by up to 0.01 rad
    /// (kept within the limits).
    pub previous: [f64; M],
    /// A random in-limit configuration.
    pub random_seed: [f64; M],
}

/// A configuration uniform within `limits` (free joints in `[-pi, pi)`).
fn in_limits<const M: usize>(rng: &mut XorShift, limits: &[Option<JointLimits>; M]) -> [f64; M] {
    std::array::from_fn(|i| match limits[i] {
        Some(l) => rng.uniform(l.lower, l.upper),
        None => rng.uniform(-PI, PI),
    })
}

/// `n` random reachable poses of `arm` with a previous configuration and a random seed (fixed
/// seed).
pub fn cases_of<K: Kinematics<M>, const M: usize>(arm: &K, n: usize) -> Vec<Case<M>> {
    let mut rng = XorShift::new(SEED ^ 0x1c);
    let limits = arm.limits();
    (0..n)
        .map(|_| {
            let q = in_limits(&mut rng, &limits);
            let previous = std::array::from_fn(|i| {
                let d = rng.uniform(-PATH_STEP, PATH_STEP);
                // Moved away from a limit if the step would cross it.
                angle_in_limits(q[i] + d, limits[i], None)
                    .or_else(|| angle_in_limits(q[i] - d, limits[i], None))
                    .unwrap_or(q[i])
            });
            Case {
                target: arm.fk(&q),
                q,
                previous,
                random_seed: in_limits(&mut rng, &limits),
            }
        })
        .collect()
}

/// The JACO2's `n` cases ([`cases_of`]; the inputs of every earlier run of `benches/ik.rs`).
pub fn cases(n: usize) -> Vec<Case> {
    cases_of(&Jaco2, n)
}
