//! The D-H table of an arm as plain data: what the macro emits as `Arm::TABLE`, and what the
//! generic chain runs.

use crate::pose::Pose;

// Defined in `dh-core`, shared with the compiler that emits them.
#[doc(inline)]
pub use dh_core::{Convention, JointKind};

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
    /// Whether `q` enters negated (`theta = -q + theta`, or `d = -q + d`): the joint turns
    /// (slides) the other way about (along) z.
    pub reversed: bool,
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
