//! A coordinate frame walked along the chain, in either form of [`Algebra`], with its history:
//! every orientation it took, the turn between each and the next, and where each translation
//! increment lay (what the scalar form's Jacobian identities, `derive::identity`, look up).

use super::algebra::Algebra;
use crate::joints::Axis;

/// One turn of the frame: its axes `i` and `j` rotated in their plane by the angle of
/// `(s, c)` (`i' = c i + s j`, `j' = c j - s i`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Turn<S> {
    /// The first axis of the pair.
    pub i: usize,
    /// The second.
    pub j: usize,
    /// The sine.
    pub s: S,
    /// The cosine.
    pub c: S,
}

/// A translation increment as the walk made it: `t[0] x + t[1] y + t[2] z` of orientation
/// `state`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Increment<S, V> {
    /// The increment, world coordinates.
    pub vector: V,
    /// The orientation it was made in (an index into [`Frame::states`]).
    pub state: usize,
    /// Its coordinates in that orientation.
    pub t: [S; 3],
}

/// The current frame: its axes (the columns of its rotation, in world coordinates), the
/// orientations it went through and the translation increments recorded so far.
#[derive(Debug, Clone)]
pub(super) struct Frame<S, V> {
    /// The axes of every orientation so far, the current one last.
    states: Vec<[V; 3]>,
    /// `turns[k]` turns orientation `k` into `k + 1`.
    turns: Vec<Turn<S>>,
    increments: Vec<Increment<S, V>>,
}

impl<S: Copy, V: Copy> Frame<S, V> {
    /// A frame with a constant rotation (row-major) and no increments.
    pub(super) fn constant<A: Algebra<S = S, V = V>>(a: &mut A, r: [[f64; 3]; 3]) -> Self {
        Frame {
            states: vec![[0, 1, 2].map(|c| a.vector([r[0][c], r[1][c], r[2][c]]))],
            turns: Vec::new(),
            increments: Vec::new(),
        }
    }

    /// The current axes `x, y, z`.
    pub(super) fn columns(&self) -> [V; 3] {
        self.states[self.states.len() - 1]
    }

    /// The index of the current orientation.
    pub(super) fn state(&self) -> usize {
        self.states.len() - 1
    }

    /// Every orientation so far.
    pub(super) fn states(&self) -> &[[V; 3]] {
        &self.states
    }

    /// The turns between them.
    pub(super) fn turns(&self) -> &[Turn<S>] {
        &self.turns
    }

    /// The increments so far.
    pub(super) fn increment_list(&self) -> &[Increment<S, V>] {
        &self.increments
    }

    /// The number of increments recorded: a mark for [`Frame::suffix_sums`].
    pub(super) fn increments(&self) -> usize {
        self.increments.len()
    }

    /// The frame's `axis`.
    pub(super) fn axis(&self, axis: Axis) -> V {
        self.columns()[axis.index()]
    }

    /// `R <- R R_axis(angle)`, given the angle's sine and cosine.
    pub(super) fn rot<A: Algebra<S = S, V = V>>(&mut self, a: &mut A, axis: Axis, s: S, c: S) {
        let (i, j) = match axis {
            Axis::X => (1, 2),
            Axis::Y => (2, 0),
            Axis::Z => (0, 1),
        };
        let mut cols = self.columns();
        (cols[i], cols[j]) = a.rotate(s, c, cols[i], cols[j]);
        self.states.push(cols);
        self.turns.push(Turn { i, j, s, c });
    }

    /// Moves the origin by `d` along the current `axis`.
    pub(super) fn shift<A: Algebra<S = S, V = V>>(&mut self, a: &mut A, axis: Axis, d: S) {
        let inc = a.scale(d, self.columns()[axis.index()]);
        let zero = a.scalar(0.0);
        let mut t = [zero; 3];
        t[axis.index()] = d;
        self.record(a, inc, t);
    }

    /// Moves the origin by `t` in the current frame's coordinates.
    pub(super) fn translate<A: Algebra<S = S, V = V>>(&mut self, a: &mut A, t: [S; 3]) {
        let inc = a.combine(t, self.columns());
        self.record(a, inc, t);
    }

    fn record<A: Algebra<S = S, V = V>>(&mut self, a: &A, vector: V, t: [S; 3]) {
        if !a.is_zero(vector) {
            let state = self.state();
            self.increments.push(Increment { vector, state, t });
        }
    }

    /// `S[k] = increments[k] + ... + increments[last]` for every mark `k`, and `S[len] = 0`:
    /// the vector from the origin at mark `k` to the final origin, summed from the tool back.
    pub(super) fn suffix_sums<A: Algebra<S = S, V = V>>(&self, a: &mut A) -> Vec<V> {
        let mut sums = vec![a.vector([0.0; 3]); self.increments.len() + 1];
        for k in (0..self.increments.len()).rev() {
            sums[k] = a.vadd(self.increments[k].vector, sums[k + 1]);
        }
        sums
    }
}
