//! What the class solvers (`spherical`, `parallel`) take and give: the displacement the joints
//! must make, and each branch before the limits. Apart from `plan`, which calls them, so that
//! neither imports the other's caller.

use super::linalg::{Mat3, mul_t, mul_vec, sub};
use super::solution::{Branch, Singularity};
use crate::pose::Pose;
use crate::subproblem::Vec3;

/// What the class solvers produce for each branch: `q` (mapped into the limits), the branch,
/// the exact flag (of the subproblems) and the singularity.
pub(super) struct Raw {
    pub q: [f64; 6],
    pub branch: Branch,
    pub exact: bool,
    pub singular: Singularity,
    /// A lower bound (metres) of how far the branch's wrist point (the spherical wrist's centre,
    /// the meeting point of axes 5, 6) misses the target's, whatever the solution: the elbow's
    /// SP3 residual; 0 where none is known.
    pub miss: f64,
}

/// The displacement `G = T_target T_0^{-1}` that the joints' motions make: `E_1 ... E_6 = G`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Displacement {
    pub rotation: Mat3,
    pub translation: Vec3,
}

impl Displacement {
    pub(super) fn new(target: &Pose<f64>, tool: &Pose<f64>) -> Displacement {
        let rotation = mul_t(&target.rotation, &tool.rotation);
        let translation = sub(&target.translation, &mul_vec(&rotation, &tool.translation));
        Displacement {
            rotation,
            translation,
        }
    }

    /// `G x`.
    pub fn apply(&self, x: &Vec3) -> Vec3 {
        let r = mul_vec(&self.rotation, x);
        [
            r[0] + self.translation[0],
            r[1] + self.translation[1],
            r[2] + self.translation[2],
        ]
    }
}
