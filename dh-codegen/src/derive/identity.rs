//! Jacobian columns by identities of orthonormal frames, for the scalar form.
//!
//! A revolute joint's linear column is `z x (p - o)`. When the lever `p - o` is a single
//! translation increment, made along the axes of a later orientation of the frame, the cross
//! product can be taken in an orientation between the two, where both vectors have simple
//! coordinates: with `e_a x e_b = e_c` for right-handed orthonormal axes it is often one axis
//! of that orientation, scaled. The JACO2's last joints are the classic case: `z_5 x d_7 z_6`
//! is `d_7 x_6`, and `z_4 x d_7 z_6` is `-d_7 s_6 z_5` (three products, or four, where the
//! cross product of the components takes six). Nothing is assumed about the arm: the
//! coordinates are carried through the walk's own turns symbolically, and the identity is used
//! only where the result is one axis times one coefficient.
//!
//! (The lane form computes four joints' cross products in 6 register operations and needs none
//! of this.)

use super::frame::Turn;
use super::{Walk, cross as cross3};
use crate::joints::Axis;
use crate::sym::{ExprId, Graph};

/// `z x lever` of `joint` (axis `axis` of its orientation, negated if `reversed`) by an
/// identity, or `None` where no orientation makes it one scaled axis.
pub(super) fn cross(
    g: &mut Graph,
    w: &Walk<Graph>,
    joint: usize,
    axis: Axis,
    reversed: bool,
) -> Option<[ExprId; 3]> {
    let mark = w.marks[joint];
    let inc = *w.increments.get(mark)?;
    let first = w.axis_states[joint];
    if mark + 1 != w.increments.len() || inc.state < first {
        return None;
    }
    // The increment's coordinates in every orientation from the axis's to its own.
    let mut lever = vec![inc.t; inc.state - first + 1];
    for k in (first..inc.state).rev() {
        lever[k - first] = unturn(g, w.turns[k], lever[k + 1 - first]);
    }
    let zero = g.constant(0.0);
    let mut z = [zero; 3];
    z[axis.index()] = g.constant(if reversed { -1.0 } else { 1.0 });
    // (cost, orientation, axis, coefficient): a unit coefficient costs nothing, a constant
    // three products, anything else one more to form it.
    let mut best: Option<(u32, usize, usize, ExprId)> = None;
    for state in first..=inc.state {
        let v = cross3(g, z, lever[state - first]);
        let nonzero: Vec<usize> = (0..3).filter(|&j| !g.is_const(v[j], 0.0)).collect();
        match nonzero.as_slice() {
            [] => return Some([zero; 3]),
            &[j] => {
                let cost = match g.as_const(v[j]) {
                    Some(c) if c.abs() == 1.0 => 0,
                    Some(_) => 3,
                    None => 4,
                };
                if best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, state, j, v[j]));
                }
            }
            _ => {}
        }
        if state < inc.state {
            z = turn(g, w.turns[state], z);
        }
    }
    let (_, state, j, k) = best?;
    let col = w.states[state][j];
    Some(col.map(|x| g.mul(k, x)))
}

/// Coordinates of a fixed vector after `t` turns the axes (`i' = c i + s j`, `j' = c j - s i`).
fn turn(g: &mut Graph, t: Turn<ExprId>, u: [ExprId; 3]) -> [ExprId; 3] {
    let mut out = u;
    let (a, b) = (g.mul(t.c, u[t.i]), g.mul(t.s, u[t.j]));
    out[t.i] = g.add(a, b);
    let (a, b) = (g.mul(t.c, u[t.j]), g.mul(t.s, u[t.i]));
    out[t.j] = g.sub(a, b);
    out
}

/// Coordinates of a fixed vector before `t` turned the axes.
fn unturn(g: &mut Graph, t: Turn<ExprId>, u: [ExprId; 3]) -> [ExprId; 3] {
    let mut out = u;
    let (a, b) = (g.mul(t.c, u[t.i]), g.mul(t.s, u[t.j]));
    out[t.i] = g.sub(a, b);
    let (a, b) = (g.mul(t.s, u[t.i]), g.mul(t.c, u[t.j]));
    out[t.j] = g.add(a, b);
    out
}
