//! Kinematics derived on expressions: the forward kinematics and the geometric Jacobian of a
//! D-H table, built in the [`sym`](crate::sym) engine.
//!
//! The chain is walked once, base to tool, applying each D-H row as its elementary motions
//! (`Rz(theta) Tz(d) Tx(a) Rx(alpha)`, or `Rx Tx Rz Tz` for modified D-H) to a symbolic frame.
//! Rotations touch two columns at a time and translations are recorded as increments, so the
//! structure the engine sees (zero lengths, twists of multiples of pi/2) costs nothing.
//! The Jacobian of the tool point, `z_i x (p_tool - o_i)`, uses suffix sums of the increments
//! for `p_tool - o_i`, so no large position is ever subtracted from another, and the component
//! of an offset along the joint's own axis (which the cross product would cancel) is left out
//! by taking `o_i` after the row's `Tz(d_i)`.

mod frame;
pub mod predicates;
pub mod singular;

use crate::joints::{Axis, JointChain, Op, OpKind};
use crate::model::{DhTable, JointKind, Value};
use crate::sym::{ExprId, Graph};
use frame::Frame;

/// The joint axis and the Jacobian column of one joint.
#[derive(Debug, Clone, Copy)]
pub struct JointAxis {
    /// Unit direction of the joint's axis in world coordinates.
    pub z: [ExprId; 3],
    /// `p_tool - o`, from a point `o` on the axis to the tool point, world coordinates.
    pub lever: [ExprId; 3],
}

/// Everything derived from one table, sharing one expression graph.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The expressions; inputs `0..dof` are the joint variables `q`.
    pub graph: Graph,
    /// Number of joints.
    pub dof: usize,
    /// `world_R_tool`, row-major.
    pub rotation: [[ExprId; 3]; 3],
    /// `world_p_tool`, metres.
    pub translation: [ExprId; 3],
    /// Jacobian columns, one a joint: `[v_x, v_y, v_z, w_x, w_y, w_z]`.
    pub jacobian: Vec<[ExprId; 6]>,
    /// The axes, one a joint.
    pub axes: Vec<JointAxis>,
    /// Per joint, what its motion enters the chain through: `(sin, cos)` of the D-H angle of
    /// a revolute joint, or the D-H length `d` of a prismatic one.
    pub joint_terms: Vec<JointTerm>,
}

/// How a joint variable enters the expressions.
#[derive(Debug, Clone, Copy)]
pub enum JointTerm {
    /// `(sin theta_i, cos theta_i)` of a revolute joint (`theta_i = q_i + offset`).
    Angle(ExprId, ExprId),
    /// `d_i = q_i + offset` of a prismatic joint.
    Length(ExprId),
}

impl Derived {
    /// The outputs of `fk`: the 9 rotation entries row-major, then the 3 of the translation.
    pub fn fk_outputs(&self) -> Vec<ExprId> {
        let mut out: Vec<ExprId> = self.rotation.iter().flatten().copied().collect();
        out.extend(self.translation);
        out
    }

    /// The outputs of `jacobian`: 6 rows of `dof` entries, row-major.
    pub fn jacobian_outputs(&self) -> Vec<ExprId> {
        (0..6)
            .flat_map(|row| self.jacobian.iter().map(move |col| col[row]))
            .collect()
    }
}

/// Derives the forward kinematics and the Jacobian of `table`.
pub fn derive(table: &DhTable) -> Derived {
    derive_chain(&JointChain::from_dh(table))
}

/// Derives the forward kinematics and the Jacobian of a joint chain.
pub fn derive_chain(chain: &JointChain) -> Derived {
    let mut g = Graph::new();
    let (base_r, base_p) = chain.base.matrix();
    let mut frame = Frame::constant(&mut g, base_r);
    let origin = base_p.map(|v| g.constant(v));
    let dof = chain.dof();
    let mut marks = Vec::with_capacity(dof);
    let mut zs = Vec::with_capacity(dof);
    let mut joint_terms = Vec::with_capacity(dof);
    // The axis of the last joint while only shifts along it followed its motion: the point
    // the lever starts from moves with them (the component along the axis, which the cross
    // product cancels, is then left out).
    let mut along: Option<Axis> = None;

    for (i, joint) in chain.joints.iter().enumerate() {
        for op in &joint.fixed {
            apply(&mut g, &mut frame, op, &mut along, &mut marks);
        }
        let q = g.input(i as u32);
        let axis = frame.axis(joint.axis);
        zs.push(if joint.reversed {
            axis.map(|x| g.neg(x))
        } else {
            axis
        });
        let term = match joint.kind {
            JointKind::Revolute => {
                let (s, c) = variable_sin_cos(&mut g, q, joint.reversed, joint.offset);
                frame.rot(&mut g, joint.axis, s, c);
                JointTerm::Angle(s, c)
            }
            JointKind::Prismatic => {
                let off = g.constant(joint.offset.value);
                let d = if joint.reversed {
                    g.sub(off, q)
                } else {
                    g.add(q, off)
                };
                frame.shift(&mut g, joint.axis, d);
                JointTerm::Length(d)
            }
        };
        joint_terms.push(term);
        marks.push(frame.increments());
        along = Some(joint.axis);
    }
    for op in &chain.tool {
        apply(&mut g, &mut frame, op, &mut along, &mut marks);
    }

    let suffix = frame.suffix_sums(&mut g);
    let translation = add3(&mut g, origin, suffix[0]);
    let zero = g.constant(0.0);
    let mut jacobian = Vec::with_capacity(dof);
    let mut axes = Vec::with_capacity(dof);
    for (i, joint) in chain.joints.iter().enumerate() {
        let z = zs[i];
        let lever = suffix[marks[i]];
        let col = match joint.kind {
            JointKind::Revolute => {
                let v = cross(&mut g, z, lever);
                [v[0], v[1], v[2], z[0], z[1], z[2]]
            }
            JointKind::Prismatic => [z[0], z[1], z[2], zero, zero, zero],
        };
        jacobian.push(col);
        axes.push(JointAxis { z, lever });
    }
    Derived {
        rotation: frame.rotation(),
        translation,
        jacobian,
        axes,
        joint_terms,
        dof,
        graph: g,
    }
}

/// Applies one constant motion; a shift along the last joint's axis right after its motion
/// moves that joint's lever mark along.
fn apply(g: &mut Graph, frame: &mut Frame, op: &Op, along: &mut Option<Axis>, marks: &mut [usize]) {
    match op.kind {
        OpKind::Rot(axis, v) => {
            let (s, c) = const_sin_cos(g, v);
            frame.rot(g, axis, s, c);
        }
        OpKind::Shift(axis, v) => {
            let d = g.constant(v.value);
            frame.shift(g, axis, d);
        }
        OpKind::Trans(t) => {
            let t = t.map(|v| g.constant(v.value));
            frame.translate(g, t);
        }
    }
    match (op.kind, *along, marks.last_mut()) {
        (OpKind::Shift(axis, _), Some(joint_axis), Some(mark)) if axis == joint_axis => {
            *mark = frame.increments();
        }
        _ => *along = None,
    }
}

/// `(sin, cos)` of `±q + offset`. An offset of `k * pi/2` permutes and negates `sin q` and
/// `cos q` exactly instead of adding a constant before the trigonometry; `-q` negates the
/// sine.
fn variable_sin_cos(g: &mut Graph, q: ExprId, reversed: bool, offset: Value) -> (ExprId, ExprId) {
    match offset.quarter_turns() {
        Some(k) => {
            let (s, c) = (g.sin(q), g.cos(q));
            let s = if reversed { g.neg(s) } else { s };
            match k.rem_euclid(4) {
                0 => (s, c),
                1 => (c, g.neg(s)),
                2 => (g.neg(s), g.neg(c)),
                _ => (g.neg(c), s),
            }
        }
        None => {
            let off = g.constant(offset.value);
            let th = if reversed {
                g.sub(off, q)
            } else {
                g.add(q, off)
            };
            (g.sin(th), g.cos(th))
        }
    }
}

/// Exact `(sin, cos)` of a table constant.
fn const_sin_cos(g: &mut Graph, v: Value) -> (ExprId, ExprId) {
    let (s, c) = v.sin_cos();
    (g.constant(s), g.constant(c))
}

fn add3(g: &mut Graph, a: [ExprId; 3], b: [ExprId; 3]) -> [ExprId; 3] {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

fn cross(g: &mut Graph, a: [ExprId; 3], b: [ExprId; 3]) -> [ExprId; 3] {
    let mut component = |i: usize, j: usize| {
        let p = g.mul(a[i], b[j]);
        let q = g.mul(a[j], b[i]);
        g.sub(p, q)
    };
    [component(1, 2), component(2, 0), component(0, 1)]
}

#[cfg(test)]
mod tests;
