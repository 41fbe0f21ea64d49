//! The D-H table of an arm as plain data: what the macro emits as `Arm::TABLE`, and what the
//! generic chain runs.

use crate::pose::Pose;

/// Which D-H convention a table is written in. A table always says; nothing is guessed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// Standard (distal) D-H: `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; joint `i` turns
    /// about `z_{i-1}`.
    Standard,
    /// Modified (proximal, Craig) D-H: `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`;
    /// joint `i` turns about `z_i`. Row `i` of the table holds `alpha_{i-1}` and `a_{i-1}`.
    Modified,
}

/// Whether a joint turns (`theta = q + offset`) or slides (`d = q + offset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// `theta_i = q_i + theta` (radians).
    Revolute,
    /// `d_i = q_i + d` (metres).
    Prismatic,
}

/// One row of a D-H table. The column that holds the joint variable holds its offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Twist, radians.
    pub alpha: f64,
    /// Length, metres.
    pub a: f64,
    /// Offset along z, metres (for a prismatic joint: the offset added to `q`).
    pub d: f64,
    /// Angle about z, radians (for a revolute joint: the offset added to `q`).
    pub theta: f64,
}

/// Position limits of one joint, in the joint's unit (radians or metres), `lower <= upper`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Smallest allowed value of `q`.
    pub lower: f64,
    /// Largest allowed value of `q`.
    pub upper: f64,
}

impl JointLimits {
    /// Whether `q` lies within the limits (inclusive).
    #[inline]
    pub fn contains(&self, q: f64) -> bool {
        self.lower <= q && q <= self.upper
    }
}

/// A whole arm: what the D-H table file says, in metres and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmTable<const N: usize> {
    /// The arm's name as written in the table.
    pub name: &'static str,
    /// The convention of `links`.
    pub convention: Convention,
    /// The joints' names, base to tool.
    pub joint_names: [&'static str; N],
    /// The D-H rows, base to tool.
    pub links: [Link; N],
    /// Joint limits; `None` for a joint that turns without limit.
    pub limits: [Option<JointLimits>; N],
    /// World (base) frame to the frame of the first row.
    pub base: Pose<f64>,
    /// Frame of the last row to the tool frame.
    pub tool: Pose<f64>,
}
