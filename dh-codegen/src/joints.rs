//! The general joint model every source lowers to: each joint is a list of constant
//! elementary motions followed by the joint's own motion about (or along) one axis of its
//! frame, with the sign of `q` and a constant offset. The symbolic derivation
//! ([`crate::derive`](mod@crate::derive)) and the exact geometry ([`crate::geometry`]) both
//! walk it, so a D-H table (standard or modified) and a URDF chain are one thing to them.
//!
//! A D-H table lowers with its rows' elementary motions in their own order (so the derivation
//! builds exactly the expressions it always built); its `theta: -q + offset` (or `d: -q +
//! offset`) is a reversed joint.

use crate::model::{Convention, DhTable, Elementary, JointKind, Limits, Transform, Value};
use proc_macro2::Span;

/// A frame axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// What a constant motion is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OpKind {
    /// Rotation about a frame axis by the angle (radians).
    Rot(Axis, Value),
    /// Translation along a frame axis (metres).
    Shift(Axis, Value),
    /// Translation by `[x, y, z]` (metres).
    Trans([Value; 3]),
}

/// One constant elementary motion, with where it came from (for messages: `alpha of j5`,
/// `tool factor 2 (rot_y)`).
#[derive(Debug, Clone, PartialEq)]
pub struct Op {
    /// The motion.
    pub kind: OpKind,
    /// Where the value was written.
    pub what: String,
}

/// One joint: constant motions, then the joint's motion.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The constant motions from the previous joint's frame (after its motion) or the base.
    pub fixed: Vec<Op>,
    /// The frame axis the joint turns about or slides along.
    pub axis: Axis,
    /// Whether `q` enters negated: the motion is by `-q + offset`.
    pub reversed: bool,
    /// The constant added to `±q` (radians or metres), exact where the source wrote pi.
    pub offset: Value,
    /// What the offset is called in the source (`theta of j2`).
    pub offset_what: String,
    /// Position limits of `q`.
    pub limits: Option<Limits>,
    /// Where the joint was written.
    pub span: Span,
}

/// An arm as joints between a base and a tool transform.
#[derive(Debug, Clone)]
pub struct JointChain {
    /// The arm's name (the generated type's).
    pub name: String,
    /// World frame to the first joint's constant motions.
    pub base: Transform,
    /// The joints, base to tool.
    pub joints: Vec<Joint>,
    /// The last joint's frame after its motion to the tool frame.
    pub tool: Vec<Op>,
}

impl JointChain {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Lowers a D-H table.
    ///
    /// Standard: row `i` is `Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)` with the motion first (`Rz` of a
    /// revolute joint, `Tz` of a prismatic one), so a joint's constant motions are the rest of
    /// row `i - 1` (and `Rz(θ_i)` before a prismatic motion), and the last row's rest goes into
    /// the tool. Modified: `Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`, the motion last once the
    /// row's other z motion (which commutes with it) goes first. Either way a joint's point
    /// (its frame's origin at the motion) is the D-H frame origin on its axis that the
    /// convention defines.
    pub fn from_dh(table: &DhTable) -> JointChain {
        lower_dh(table).0
    }
}

/// Which entry of a D-H row a constant motion of a lowered table holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DhField {
    /// The twist `alpha`.
    Alpha,
    /// The length `a`.
    A,
    /// The offset `d` along z.
    D,
    /// The angle `theta` about z.
    Theta,
}

/// Where a constant motion of a lowered table came from: the entry and its row (1-based). The
/// singularity analysis names its symbols after them (`alpha2`, `d3`), as the D-H literature
/// does, and numbers its frames by the rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct DhTag {
    /// The entry.
    pub field: DhField,
    /// The row, 1-based.
    pub row: usize,
}

/// The tags of a lowered table, in the chain's shape: one per constant motion of each joint,
/// then one per constant motion of the tool (`None` for the tool transform's own factors).
#[derive(Debug, Clone)]
pub(crate) struct DhTags {
    /// The convention of the table.
    pub convention: Convention,
    /// Per joint, per constant motion.
    pub joints: Vec<Vec<DhTag>>,
    /// Per constant motion of the tool.
    pub tool: Vec<Option<DhTag>>,
}

/// [`JointChain::from_dh`], with where each constant motion came from.
pub(crate) fn lower_dh(table: &DhTable) -> (JointChain, DhTags) {
    let mut joints = Vec::with_capacity(table.joints.len());
    let mut tags = Vec::with_capacity(table.joints.len());
    // Constant motions waiting for the next joint (or the tool).
    let mut pending: Vec<(Op, DhTag)> = Vec::new();
    for (k, row) in table.joints.iter().enumerate() {
        let name = &row.name;
        let op = |kind: OpKind, field: DhField, label: &str| {
            let op = Op {
                kind,
                what: format!("{label} of {name}"),
            };
            (op, DhTag { field, row: k + 1 })
        };
        let alpha = op(OpKind::Rot(Axis::X, row.alpha), DhField::Alpha, "alpha");
        let a = op(OpKind::Shift(Axis::X, row.a), DhField::A, "a");
        // The row's other z motion: a revolute joint's `Tz(d)` (after the motion in the
        // row, or before it: they commute) or a prismatic joint's `Rz(theta)` (before).
        let (offset, offset_what, other) = match row.kind {
            JointKind::Revolute => (
                row.theta,
                "theta",
                op(OpKind::Shift(Axis::Z, row.d), DhField::D, "d"),
            ),
            JointKind::Prismatic => (
                row.d,
                "d",
                op(OpKind::Rot(Axis::Z, row.theta), DhField::Theta, "theta"),
            ),
        };
        let mut fixed = core::mem::take(&mut pending);
        let other_first = row.kind == JointKind::Prismatic;
        match table.convention {
            Convention::Modified => fixed.extend([alpha.clone(), a.clone(), other.clone()]),
            Convention::Standard if other_first => fixed.push(other.clone()),
            Convention::Standard => pending.push(other.clone()),
        }
        let (fixed, joint_tags): (Vec<Op>, Vec<DhTag>) = fixed.into_iter().unzip();
        tags.push(joint_tags);
        joints.push(Joint {
            name: name.clone(),
            kind: row.kind,
            fixed,
            axis: Axis::Z,
            reversed: row.reversed,
            offset,
            offset_what: format!("{offset_what} of {name}"),
            limits: row.limits,
            span: row.span,
        });
        if table.convention == Convention::Standard {
            pending.extend([a, alpha]);
        }
    }
    let mut tool_tags: Vec<Option<DhTag>> = pending.iter().map(|(_, t)| Some(*t)).collect();
    let mut tool: Vec<Op> = pending.into_iter().map(|(op, _)| op).collect();
    let factors = ops_of(&table.tool, "tool");
    tool_tags.extend(factors.iter().map(|_| None));
    tool.extend(factors);
    let chain = JointChain {
        name: table.name.clone(),
        base: table.base.clone(),
        joints,
        tool,
    };
    let tags = DhTags {
        convention: table.convention,
        joints: tags,
        tool: tool_tags,
    };
    (chain, tags)
}

/// The elementary motions of a base or tool transform as constant motions.
pub fn ops_of(t: &Transform, which: &str) -> Vec<Op> {
    t.factors
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let (kind, name) = match *f {
                Elementary::RotX(v) => (OpKind::Rot(Axis::X, v), "rot_x"),
                Elementary::RotY(v) => (OpKind::Rot(Axis::Y, v), "rot_y"),
                Elementary::RotZ(v) => (OpKind::Rot(Axis::Z, v), "rot_z"),
                Elementary::Trans(t) => (OpKind::Trans(t), "trans"),
            };
            Op {
                kind,
                what: format!("{which} factor {} ({name})", i + 1),
            }
        })
        .collect()
}

/// The product of constant motions as a rotation (row-major) and translation, exact where the
/// angles are multiples of pi/2.
pub fn ops_matrix(ops: &[Op]) -> ([[f64; 3]; 3], [f64; 3]) {
    let factors = ops
        .iter()
        .map(|op| match op.kind {
            OpKind::Rot(Axis::X, v) => Elementary::RotX(v),
            OpKind::Rot(Axis::Y, v) => Elementary::RotY(v),
            OpKind::Rot(Axis::Z, v) => Elementary::RotZ(v),
            OpKind::Shift(axis, v) => {
                let mut t = [Value::ZERO; 3];
                t[axis.index()] = v;
                Elementary::Trans(t)
            }
            OpKind::Trans(t) => Elementary::Trans(t),
        })
        .collect();
    Transform { factors }.matrix()
}

/// A rigid transform in numbers: the rotation (row-major) and the translation (metres).
pub type NumericPose = ([[f64; 3]; 3], [f64; 3]);

/// One joint of a chain in numbers, as the runtime's general chain holds it
/// (`generated_kin::ChainJoint`): its fixed transform, the unit axis of its motion in its own
/// frame, the sign and offset of `q`, its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The previous joint's frame after its motion (or the base frame) to this joint's frame.
    pub fixed: NumericPose,
    /// The unit axis of the motion.
    pub axis: [f64; 3],
    /// Whether `q` enters negated.
    pub reversed: bool,
    /// The constant added to `±q`, radians or metres.
    pub offset: f64,
    /// `(lower, upper)` of `q`, if limited.
    pub limits: Option<(f64, f64)>,
}

/// A chain in numbers: what the macro emits as `Arm::CHAIN` and what the CLI builds its run-time
/// chain (`generated_kin::DynChain`) from, computed here once for both.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericChain {
    /// The arm's name.
    pub name: String,
    /// World frame to the first joint's fixed transform.
    pub base: NumericPose,
    /// The joints, base to tool.
    pub joints: Vec<NumericJoint>,
    /// The last joint's frame after its motion to the tool frame.
    pub tool: NumericPose,
}

impl JointChain {
    /// The chain in numbers: each joint's constant motions composed (exact where the angles
    /// are multiples of pi/2, so `cos(pi/2)` is 0, not `6.1e-17`).
    pub fn numeric(&self) -> NumericChain {
        NumericChain {
            name: self.name.clone(),
            base: self.base.matrix(),
            joints: self
                .joints
                .iter()
                .map(|j| {
                    let mut axis = [0.0; 3];
                    axis[j.axis.index()] = 1.0;
                    NumericJoint {
                        name: j.name.clone(),
                        kind: j.kind,
                        fixed: ops_matrix(&j.fixed),
                        axis,
                        reversed: j.reversed,
                        offset: j.offset.value,
                        limits: j.limits.map(|l| (l.lower, l.upper)),
                    }
                })
                .collect(),
            tool: ops_matrix(&self.tool),
        }
    }
}
