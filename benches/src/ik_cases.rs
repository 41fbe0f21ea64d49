//! The inputs of the inverse-kinematics benchmark (`benches/ik.rs`), shared with the
//! instruction-count driver (`examples/ik_search.rs`).

use std::f64::consts::PI;

use generated_kin::arms::Jaco2;
use generated_kin::ik::angle_in_limits;
use generated_kin::rng::XorShift;
use generated_kin::{Kinematics, Pose};

use crate::{N, SEED};

/// How far the previous configuration of a path is from the true one, per joint, radians.
pub const PATH_STEP: f64 = 0.01;

/// One benchmark input.
#[derive(Debug, Clone)]
pub struct Case {
    /// `Jaco2::fk(q)` of a random in-limit configuration `q`.
    pub target: Pose<f64>,
    /// The previous configuration of a path: `q` with each joint moved by up to 0.01 rad
    /// (kept within the limits).
    pub previous: [f64; N],
    /// A random in-limit configuration.
    pub random_seed: [f64; N],
}

/// A configuration uniform within the JACO2's limits (free joints in `[-pi, pi)`).
fn in_limits(rng: &mut XorShift) -> [f64; N] {
    let limits = Jaco2.limits();
    std::array::from_fn(|i| match limits[i] {
        Some(l) => rng.uniform(l.lower, l.upper),
        None => rng.uniform(-PI, PI),
    })
}

/// `n` random reachable poses with a previous configuration and a random seed (fixed seed).
pub fn cases(n: usize) -> Vec<Case> {
    let mut rng = XorShift::new(SEED ^ 0x1c);
    let limits = Jaco2.limits();
    (0..n)
        .map(|_| {
            let q = in_limits(&mut rng);
            let previous = std::array::from_fn(|i| {
                let d = rng.uniform(-PATH_STEP, PATH_STEP);
                // Moved away from a limit if the step would cross it.
                angle_in_limits(q[i] + d, limits[i], None)
                    .or_else(|| angle_in_limits(q[i] - d, limits[i], None))
                    .unwrap_or(q[i])
            });
            Case {
                target: Jaco2.fk(&q),
                previous,
                random_seed: in_limits(&mut rng),
            }
        })
        .collect()
}
