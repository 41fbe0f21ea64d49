//! A coordinate frame walked along the chain, in either form of [`Algebra`].

use super::algebra::Algebra;
use crate::joints::Axis;

/// The current frame: its axes (the columns of its rotation, in world coordinates) and the
/// translation increments recorded so far.
#[derive(Debug, Clone)]
pub(super) struct Frame<V> {
    cols: [V; 3],
    increments: Vec<V>,
}

impl<V: Copy> Frame<V> {
    /// A frame with a constant rotation (row-major) and no increments.
    pub(super) fn constant<A: Algebra<V = V>>(a: &mut A, r: [[f64; 3]; 3]) -> Frame<V> {
        Frame {
            cols: [0, 1, 2].map(|c| a.vector([r[0][c], r[1][c], r[2][c]])),
            increments: Vec::new(),
        }
    }

    /// The axes `x, y, z`.
    pub(super) fn columns(&self) -> [V; 3] {
        self.cols
    }

    /// The number of increments recorded: a mark for [`Frame::suffix_sums`].
    pub(super) fn increments(&self) -> usize {
        self.increments.len()
    }

    /// Rotates axes `i` and `j` in their plane: `i' = c i + s j`, `j' = c j - s i`.
    fn rotate_pair<A: Algebra<V = V>>(&mut self, a: &mut A, i: usize, j: usize, s: A::S, c: A::S) {
        (self.cols[i], self.cols[j]) = a.rotate(s, c, self.cols[i], self.cols[j]);
    }

    /// The frame's `axis`.
    pub(super) fn axis(&self, axis: Axis) -> V {
        self.cols[axis.index()]
    }

    /// `R <- R R_axis(angle)`, given the angle's sine and cosine.
    pub(super) fn rot<A: Algebra<V = V>>(&mut self, a: &mut A, axis: Axis, s: A::S, c: A::S) {
        match axis {
            Axis::X => self.rotate_pair(a, 1, 2, s, c),
            Axis::Y => self.rotate_pair(a, 2, 0, s, c),
            Axis::Z => self.rotate_pair(a, 0, 1, s, c),
        }
    }

    /// Moves the origin by `d` along the current `axis`.
    pub(super) fn shift<A: Algebra<V = V>>(&mut self, a: &mut A, axis: Axis, d: A::S) {
        let inc = a.scale(d, self.cols[axis.index()]);
        if !a.is_zero(inc) {
            self.increments.push(inc);
        }
    }

    /// Moves the origin by `t` in the current frame's coordinates.
    pub(super) fn translate<A: Algebra<V = V>>(&mut self, a: &mut A, t: [A::S; 3]) {
        let inc = a.combine(t, self.cols);
        if !a.is_zero(inc) {
            self.increments.push(inc);
        }
    }

    /// `S[k] = increments[k] + ... + increments[last]` for every mark `k`, and `S[len] = 0`:
    /// the vector from the origin at mark `k` to the final origin, summed from the tool back.
    pub(super) fn suffix_sums<A: Algebra<V = V>>(&self, a: &mut A) -> Vec<V> {
        let mut sums = vec![a.vector([0.0; 3]); self.increments.len() + 1];
        for k in (0..self.increments.len()).rev() {
            sums[k] = a.vadd(self.increments[k], sums[k + 1]);
        }
        sums
    }
}
