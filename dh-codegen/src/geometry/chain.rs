//! The general joint model and its product-of-exponentials form at the zero configuration.
//!
//! An arm is `base · J_1(q_1) · J_2(q_2) ··· J_n(q_n) · tool` with `J_i(q) = fixed_i · M_i(q)`:
//! an exact fixed transform, then a motion about (revolute) or along (prismatic) the exact unit
//! `axis` of the joint's own frame. A reversed joint (`-q`) is the same joint with the axis
//! negated. D-H tables lower into it here; a URDF joint is the same shape (`<origin xyz rpy>`
//! is `fixed`, `<axis>` is `axis`).

use super::exact::{self, QResult};
use super::frame::{Frame, Vec3, scale3, to_f64_3, unit};
use super::{Exact, GeometryError};
use crate::joints::{JointChain, Op, OpKind, ops_of};
use crate::model::{DhTable, JointKind, Value};

/// Whether a joint turns or slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Rotation by `q` about the axis.
    Revolute,
    /// Translation by `q` along the axis.
    Prismatic,
}

/// One joint of the general model.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub motion: Motion,
    /// The previous joint's frame after its motion (or the base frame) to this joint's frame.
    pub fixed: Frame,
    /// The exact unit axis of the motion in this joint's frame (`-z` for a reversed joint).
    pub axis: Vec3,
    /// Position limits of `q` (radians or metres), if any.
    pub limits: Option<(f64, f64)>,
}

/// The arm as a chain of exact joints between exact base and tool transforms.
#[derive(Debug, Clone, PartialEq)]
pub struct JointModel {
    /// The arm's name.
    pub name: String,
    /// World frame to the first joint's `fixed` transform.
    pub base: Frame,
    /// The joints, base to tool.
    pub joints: Vec<ChainJoint>,
    /// The last joint's frame after its motion to the tool frame.
    pub tool: Frame,
}

/// One joint of the product-of-exponentials form: its axis in the world frame at `q = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoeAxis {
    /// Revolute or prismatic.
    pub motion: Motion,
    /// The exact unit direction `h_i`.
    pub h: Vec3,
    /// An exact point `p_i` on the axis (the origin of the joint's frame).
    pub p: Vec3,
}

/// The product-of-exponentials form at the zero configuration:
/// `fk(q) = exp(ξ_1 q_1) ··· exp(ξ_n q_n) · tool`, with `ξ_i` from `(h_i, p_i)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Poe {
    /// The joint axes in the world frame at `q = 0`.
    pub axes: Vec<PoeAxis>,
    /// The tool frame in the world frame at `q = 0`.
    pub tool: Frame,
}

impl JointModel {
    /// Lowers a D-H table (standard or modified): exact where its angles are multiples of
    /// pi/12, an [`GeometryError::InexactAngle`] naming the value otherwise.
    ///
    /// Standard: `T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)` with the motion first, so joint `i`'s
    /// fixed transform is the constant part of row `i - 1` (the identity for the first) and the
    /// last row's constant part moves into the tool. Modified: `T_i = Rx(α) Tx(a) Rz(θ) Tz(d)`,
    /// the motion last, so each row's constant part is its own joint's fixed transform.
    pub fn from_dh(table: &DhTable) -> Result<JointModel, GeometryError> {
        JointModel::from_chain(&JointChain::from_dh(table))
    }

    /// Lowers a joint chain: each joint's constant motions and the constant part of its own
    /// motion (the offset: a turn about or shift along its axis, which commutes with the
    /// motion) compose into the fixed transforms.
    pub fn from_chain(chain: &JointChain) -> Result<JointModel, GeometryError> {
        let base = ops(&ops_of(&chain.base, "base"))?;
        let mut joints = Vec::with_capacity(chain.joints.len());
        // A prismatic joint's offset is a shift along its axis, which commutes with the
        // slide: it goes after it (into the next fixed transform), so that the joint's point
        // is the frame origin before the slide, as the generic chain reports it.
        let mut carried = Frame::identity();
        for joint in &chain.joints {
            let axis = joint.axis.index();
            let (before, after) = match joint.kind {
                JointKind::Revolute => (
                    Frame::rotation_twelfths(axis, angle(joint.offset, &joint.offset_what)?)?,
                    Frame::identity(),
                ),
                JointKind::Prismatic => {
                    let mut t = [exact::ZERO; 3];
                    t[axis] = exact::length(joint.offset)?;
                    (Frame::identity(), Frame::translation(t))
                }
            };
            let fixed = carried.compose(&ops(&joint.fixed)?)?.compose(&before)?;
            carried = after;
            joints.push(ChainJoint {
                name: joint.name.clone(),
                motion: match joint.kind {
                    JointKind::Revolute => Motion::Revolute,
                    JointKind::Prismatic => Motion::Prismatic,
                },
                fixed,
                axis: unit(axis, joint.reversed),
                limits: joint.limits.map(|l| (l.lower, l.upper)),
            });
        }
        Ok(JointModel {
            name: chain.name.clone(),
            base,
            joints,
            tool: carried.compose(&ops(&chain.tool)?)?,
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The exact axes and tool frame at `q = 0`.
    pub fn poe(&self) -> QResult<Poe> {
        let mut frame = self.base;
        let mut axes = Vec::with_capacity(self.joints.len());
        for joint in &self.joints {
            frame = frame.compose(&joint.fixed)?;
            axes.push(PoeAxis {
                motion: joint.motion,
                h: frame.rotate(&joint.axis)?,
                p: frame.p,
            });
        }
        Ok(Poe {
            axes,
            tool: frame.compose(&self.tool)?,
        })
    }

    /// The forward kinematics at `q` in `f64` (`world_T_tool`: rotation row-major,
    /// translation), `None` when `q` has the wrong length. A plain numeric evaluation of the
    /// model, for checks and interpreted use.
    pub fn fk_f64(&self, q: &[f64]) -> Option<([[f64; 3]; 3], [f64; 3])> {
        if q.len() != self.joints.len() {
            return None;
        }
        let mut t = self.base.to_f64();
        for (joint, &qi) in self.joints.iter().zip(q) {
            t = mul_f64(&t, &joint.fixed.to_f64());
            let axis = to_f64_3(&joint.axis);
            let motion = match joint.motion {
                Motion::Revolute => (rodrigues(axis, qi), [0.0; 3]),
                Motion::Prismatic => (IDENTITY, axis.map(|a| a * qi)),
            };
            t = mul_f64(&t, &motion);
        }
        Some(mul_f64(&t, &self.tool.to_f64()))
    }
}

type F64Frame = ([[f64; 3]; 3], [f64; 3]);

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn mul_f64(a: &F64Frame, b: &F64Frame) -> F64Frame {
    let mut r = [[0.0; 3]; 3];
    let mut p = a.1;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a.0[i][k] * b.0[k][j]).sum();
        }
        p[i] += (0..3).map(|k| a.0[i][k] * b.1[k]).sum::<f64>();
    }
    (r, p)
}

/// The rotation about the unit `k` by `t`.
fn rodrigues(k: [f64; 3], t: f64) -> [[f64; 3]; 3] {
    let (s, c) = t.sin_cos();
    let v = 1.0 - c;
    let [x, y, z] = k;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ]
}

/// The exact angle `k * pi/12`, or the error naming it.
fn angle(v: Value, what: &str) -> Result<i64, GeometryError> {
    exact::twelfths(v).ok_or_else(|| GeometryError::InexactAngle {
        what: what.to_owned(),
        value: v.value,
    })
}

/// Constant motions, composed exactly.
fn ops(ops: &[Op]) -> Result<Frame, GeometryError> {
    let mut out = Frame::identity();
    for op in ops {
        let f = match op.kind {
            OpKind::Rot(axis, v) => Frame::rotation_twelfths(axis.index(), angle(v, &op.what)?)?,
            OpKind::Shift(axis, v) => {
                let mut t = [exact::ZERO; 3];
                t[axis.index()] = exact::length(v)?;
                Frame::translation(t)
            }
            OpKind::Trans(t) => Frame::translation([
                exact::length(t[0])?,
                exact::length(t[1])?,
                exact::length(t[2])?,
            ]),
        };
        out = out.compose(&f)?;
    }
    Ok(out)
}

impl PoeAxis {
    /// The point `p + s h` on the axis.
    pub fn point_at(&self, s: &Exact) -> QResult<Vec3> {
        super::frame::add3(&self.p, &scale3(&self.h, s)?)
    }
}
