//! An arm as plain data (no heap, `no_std`): the general chain every source lowers to
//! ([`ArmChain`], what the macro emits as `Arm::CHAIN` and the generic chain runs), and the D-H
//! table of an arm that came from one ([`ArmTable`], `Arm::TABLE`), with its lowering
//! ([`ArmTable::chain`]).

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

/// One joint of the general chain: a constant transform, then a motion about (revolute) or
/// along (prismatic) a unit axis of the joint's own frame, by `±q + offset`.
///
/// Every source lowers to it: a D-H row ([`ArmTable::chain`]), a URDF joint (`<origin>` is
/// `fixed`, `<axis>` is `axis`), a chain built by hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The previous joint's frame after its motion (the base frame, for the first joint) to
    /// this joint's frame, metres.
    pub fixed: Pose<f64>,
    /// The unit axis of the motion in this joint's frame.
    pub axis: [f64; 3],
    /// Whether `q` enters negated: the joint turns about (slides along) the axis by
    /// `-q + offset`.
    pub reversed: bool,
    /// The constant added to `±q`, radians or metres.
    pub offset: f64,
    /// Position limits of `q`; `None` for a joint that turns without limit.
    pub limits: Option<JointLimits>,
}

impl ChainJoint {
    /// `+1`, or `-1` for a reversed joint: the derivative of the motion's angle (or length)
    /// by `q`.
    #[inline]
    pub fn sign(&self) -> f64 {
        if self.reversed { -1.0 } else { 1.0 }
    }

    /// The motion's angle (radians) or length (metres) at `q`: `±q + offset`.
    #[inline]
    pub fn motion(&self, q: f64) -> f64 {
        self.sign() * q + self.offset
    }
}

/// A whole arm as the general chain: `world_T_tool = base · (fixed_1 · M_1(q_1)) ···
/// (fixed_N · M_N(q_N)) · tool`. What the macro emits as `Arm::CHAIN` for every arm, and what
/// the generic chain ([`Chain`](crate::chain::Chain)) runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmChain<const N: usize> {
    /// The arm's name.
    pub name: &'static str,
    /// The joints' names, base to tool.
    pub joint_names: [&'static str; N],
    /// The world (base) frame to the first joint's `fixed` transform.
    pub base: Pose<f64>,
    /// The joints, base to tool.
    pub joints: [ChainJoint; N],
    /// The last joint's frame after its motion to the tool frame.
    pub tool: Pose<f64>,
}

impl<const N: usize> ArmChain<N> {
    /// The joint limits, one per joint.
    pub fn limits(&self) -> [Option<JointLimits>; N] {
        self.joints.map(|j| j.limits)
    }
}

impl<const N: usize> ArmTable<N> {
    /// The table as the general chain, joint by joint as the compiler lowers it
    /// ([`dh_joint`]). Equal to the D-H product to rounding.
    pub fn chain(&self) -> ArmChain<N> {
        let joints = core::array::from_fn(|i| {
            let previous = i.checked_sub(1).map(|p| &self.links[p]);
            dh_joint(self.convention, previous, &self.links[i], self.limits[i])
        });
        let tool = match self.links.last() {
            Some(last) => dh_tool(self.convention, last, &self.tool),
            None => self.tool,
        };
        ArmChain {
            name: self.name,
            joint_names: self.joint_names,
            base: self.base,
            joints,
            tool,
        }
    }
}

/// Joint `i` of a D-H table as a general joint, given row `i - 1` (`None` for the first) and
/// row `i`. The joint turns about (slides along) z by the row's `theta` (`d`) column, so that
/// column is the offset, and the fixed transform holds the rest:
/// - standard (`T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`, the motion first): what row `i - 1`
///   left after its motion (`Tz(d) Tx(a) Rx(α)`, without the `Tz(d)` of a prismatic row,
///   whose `d` is its offset), and a prismatic joint's `Rz(θ_i)`;
/// - modified (`Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`, the motion last): `Rx(α) Tx(a)`
///   and the row's other z motion (`Tz(d)` or `Rz(θ)`, which commutes with the motion).
pub fn dh_joint(
    convention: Convention,
    previous: Option<&Link>,
    link: &Link,
    limits: Option<JointLimits>,
) -> ChainJoint {
    let (offset, other) = match link.kind {
        JointKind::Revolute => (link.theta, shift_z(link.d)),
        JointKind::Prismatic => (link.d, rot_z(link.theta)),
    };
    let fixed = match convention {
        Convention::Standard => {
            let rest = previous.map_or_else(Pose::identity, rest_of_row);
            match link.kind {
                JointKind::Revolute => rest,
                JointKind::Prismatic => rest.compose(&other),
            }
        }
        Convention::Modified => rot_x(link.alpha).compose(&shift_x(link.a)).compose(&other),
    };
    ChainJoint {
        kind: link.kind,
        fixed,
        axis: [0.0, 0.0, 1.0],
        reversed: link.reversed,
        offset,
        limits,
    }
}

/// The general chain's tool transform of a D-H table whose last row is `last`: standard D-H
/// puts that row's rest (after its motion) before the table's `tool`.
pub fn dh_tool(convention: Convention, last: &Link, tool: &Pose<f64>) -> Pose<f64> {
    match convention {
        Convention::Standard => rest_of_row(last).compose(tool),
        Convention::Modified => *tool,
    }
}

/// What a standard row leaves after its motion: `Tz(d) Tx(a) Rx(α)`, or `Tx(a) Rx(α)` for a
/// prismatic row (its `d` is the slide's offset).
fn rest_of_row(link: &Link) -> Pose<f64> {
    let d = match link.kind {
        JointKind::Revolute => shift_z(link.d),
        JointKind::Prismatic => Pose::identity(),
    };
    d.compose(&shift_x(link.a)).compose(&rot_x(link.alpha))
}

fn shift_x(a: f64) -> Pose<f64> {
    Pose {
        translation: [a, 0.0, 0.0],
        ..Pose::identity()
    }
}

fn shift_z(d: f64) -> Pose<f64> {
    Pose {
        translation: [0.0, 0.0, d],
        ..Pose::identity()
    }
}

fn rot_x(angle: f64) -> Pose<f64> {
    let (s, c) = crate::math::sin_cos(angle);
    Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        translation: [0.0; 3],
    }
}

fn rot_z(angle: f64) -> Pose<f64> {
    let (s, c) = crate::math::sin_cos(angle);
    Pose {
        rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    }
}
