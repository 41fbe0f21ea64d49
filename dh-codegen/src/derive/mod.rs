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

mod algebra;
mod frame;
mod identity;
pub mod predicates;
pub mod singular;

use crate::joints::{Axis, JointChain, Op, OpKind};
use crate::model::{DhTable, JointKind, Value};
use crate::sym::{ExprId, Graph};
pub(crate) use algebra::Algebra;
use frame::Frame;
pub(crate) use frame::{Increment, Turn};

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
    let w = walk(&mut g, chain);
    let translation = add3(&mut g, w.origin, w.suffix[0]);
    let zero = g.constant(0.0);
    let dof = chain.dof();
    let mut jacobian = Vec::with_capacity(dof);
    let mut axes = Vec::with_capacity(dof);
    let mut joint_terms = Vec::with_capacity(dof);
    for (i, joint) in chain.joints.iter().enumerate() {
        let z = w.axes[i];
        let lever = w.suffix[w.marks[i]];
        let col = match joint.kind {
            JointKind::Revolute => {
                let v = identity::cross(&mut g, &w, i, joint.axis, joint.reversed)
                    .unwrap_or_else(|| cross(&mut g, z, lever));
                [v[0], v[1], v[2], z[0], z[1], z[2]]
            }
            JointKind::Prismatic => [z[0], z[1], z[2], zero, zero, zero],
        };
        jacobian.push(col);
        axes.push(JointAxis { z, lever });
        joint_terms.push(match w.terms[i] {
            Term::Angle(s, c) => JointTerm::Angle(s, c),
            Term::Length(d) => JointTerm::Length(d),
        });
    }
    let [x, y, z] = w.tool;
    Derived {
        rotation: [0, 1, 2].map(|r| [x[r], y[r], z[r]]),
        translation,
        jacobian,
        axes,
        joint_terms,
        dof,
        graph: g,
    }
}

/// What walking a chain gives, in either form.
pub(crate) struct Walk<A: Algebra> {
    /// The tool frame's axes `x, y, z` in world coordinates.
    pub tool: [A::V; 3],
    /// The base frame's origin.
    pub origin: A::V,
    /// The suffix sums of the translation increments (`Frame::suffix_sums`): `suffix[0]` is
    /// the tool point relative to `origin`.
    pub suffix: Vec<A::V>,
    /// Per joint, its axis (the direction `q` turns or slides positively).
    pub axes: Vec<A::V>,
    /// Per joint, where its lever starts: `suffix[marks[i]]` is `p_tool - o_i`.
    pub marks: Vec<usize>,
    /// Per joint, how its variable enters.
    pub terms: Vec<Term<A::S>>,
    /// Per joint, the orientation (an index into `states`) its axis was taken from.
    pub axis_states: Vec<usize>,
    /// Every orientation the frame took, base to tool.
    pub states: Vec<[A::V; 3]>,
    /// `turns[k]` turns `states[k]` into `states[k + 1]`.
    pub turns: Vec<Turn<A::S>>,
    /// The translation increments, where they lay (`suffix` sums them).
    pub increments: Vec<Increment<A::S, A::V>>,
}

/// How a joint variable enters the walk (the form-generic [`JointTerm`]).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Term<S> {
    /// `(sin theta_i, cos theta_i)`.
    Angle(S, S),
    /// `d_i`.
    Length(S),
}

/// Walks `chain` base to tool, applying each constant motion and joint motion to a frame.
pub(crate) fn walk<A: Algebra>(a: &mut A, chain: &JointChain) -> Walk<A> {
    let (base_r, base_p) = chain.base.matrix();
    let mut frame = Frame::constant(a, base_r);
    let origin = a.vector(base_p);
    let dof = chain.dof();
    let mut marks = Vec::with_capacity(dof);
    let mut axes = Vec::with_capacity(dof);
    let mut terms = Vec::with_capacity(dof);
    let mut axis_states = Vec::with_capacity(dof);
    // The axis of the last joint while only shifts along it followed its motion: the point
    // the lever starts from moves with them (the component along the axis, which the cross
    // product cancels, is then left out).
    let mut along: Option<Axis> = None;

    for (i, joint) in chain.joints.iter().enumerate() {
        for op in &joint.fixed {
            apply(a, &mut frame, op, &mut along, &mut marks);
        }
        let axis = frame.axis(joint.axis);
        axes.push(if joint.reversed { a.vneg(axis) } else { axis });
        axis_states.push(frame.state());
        let term = match joint.kind {
            JointKind::Revolute => {
                let (s, c) = variable_sin_cos(a, i, joint.reversed, joint.offset);
                frame.rot(a, joint.axis, s, c);
                Term::Angle(s, c)
            }
            JointKind::Prismatic => {
                let q = a.input(i);
                let off = a.scalar(joint.offset.value);
                let d = if joint.reversed {
                    a.sub(off, q)
                } else {
                    a.add(q, off)
                };
                frame.shift(a, joint.axis, d);
                Term::Length(d)
            }
        };
        terms.push(term);
        marks.push(frame.increments());
        along = Some(joint.axis);
    }
    for op in &chain.tool {
        apply(a, &mut frame, op, &mut along, &mut marks);
    }
    Walk {
        tool: frame.columns(),
        origin,
        suffix: frame.suffix_sums(a),
        axes,
        marks,
        terms,
        axis_states,
        states: frame.states().to_vec(),
        turns: frame.turns().to_vec(),
        increments: frame.increment_list().to_vec(),
    }
}

/// Applies one constant motion; a shift along the last joint's axis right after its motion
/// moves that joint's lever mark along.
fn apply<A: Algebra>(
    a: &mut A,
    frame: &mut Frame<A::S, A::V>,
    op: &Op,
    along: &mut Option<Axis>,
    marks: &mut [usize],
) {
    match op.kind {
        OpKind::Rot(axis, v) => {
            let (s, c) = v.sin_cos();
            let (s, c) = (a.scalar(s), a.scalar(c));
            frame.rot(a, axis, s, c);
        }
        OpKind::Shift(axis, v) => {
            let d = a.scalar(v.value);
            frame.shift(a, axis, d);
        }
        OpKind::Trans(t) => {
            let t = t.map(|v| a.scalar(v.value));
            frame.translate(a, t);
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
fn variable_sin_cos<A: Algebra>(
    a: &mut A,
    joint: usize,
    reversed: bool,
    offset: Value,
) -> (A::S, A::S) {
    match offset.quarter_turns() {
        Some(k) => {
            let (s, c) = a.sin_cos(joint, None);
            let s = if reversed { a.neg(s) } else { s };
            match k.rem_euclid(4) {
                0 => (s, c),
                1 => (c, a.neg(s)),
                2 => (a.neg(s), a.neg(c)),
                _ => (a.neg(c), s),
            }
        }
        None => a.sin_cos(joint, Some((reversed, offset.value))),
    }
}

fn add3(g: &mut Graph, a: [ExprId; 3], b: [ExprId; 3]) -> [ExprId; 3] {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

/// `a x b`, component by component.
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
