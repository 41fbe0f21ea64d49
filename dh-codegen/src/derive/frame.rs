//! A symbolic coordinate frame walked along the chain.

use crate::joints::Axis;
use crate::sym::{ExprId, Graph};

/// The current frame: its rotation (row-major, columns are the frame's axes in world
/// coordinates) and the translation increments recorded so far.
#[derive(Debug, Clone)]
pub(super) struct Frame {
    r: [[ExprId; 3]; 3],
    increments: Vec<[ExprId; 3]>,
}

impl Frame {
    /// A frame with a constant rotation and no increments.
    pub(super) fn constant(g: &mut Graph, r: [[f64; 3]; 3]) -> Frame {
        Frame {
            r: r.map(|row| row.map(|v| g.constant(v))),
            increments: Vec::new(),
        }
    }

    pub(super) fn rotation(&self) -> [[ExprId; 3]; 3] {
        self.r
    }

    fn col(&self, c: usize) -> [ExprId; 3] {
        [self.r[0][c], self.r[1][c], self.r[2][c]]
    }

    fn set_col(&mut self, c: usize, v: [ExprId; 3]) {
        for (row, x) in self.r.iter_mut().zip(v) {
            row[c] = x;
        }
    }

    /// The number of increments recorded: a mark for [`Frame::suffix_sums`].
    pub(super) fn increments(&self) -> usize {
        self.increments.len()
    }

    /// Rotates columns `a` and `b` in their plane: `a' = c a + s b`, `b' = c b - s a`.
    fn rotate_pair(&mut self, g: &mut Graph, a: usize, b: usize, s: ExprId, c: ExprId) {
        let (ca, cb) = (self.col(a), self.col(b));
        let mut na = [ca[0]; 3];
        let mut nb = [cb[0]; 3];
        for k in 0..3 {
            let x = g.mul(c, ca[k]);
            let y = g.mul(s, cb[k]);
            na[k] = g.add(x, y);
            let x = g.mul(c, cb[k]);
            let y = g.mul(s, ca[k]);
            nb[k] = g.sub(x, y);
        }
        self.set_col(a, na);
        self.set_col(b, nb);
    }

    /// `R <- R Rz(angle)`, given the angle's sine and cosine.
    pub(super) fn rot_z(&mut self, g: &mut Graph, s: ExprId, c: ExprId) {
        self.rotate_pair(g, 0, 1, s, c);
    }

    /// `R <- R Rx(angle)`.
    pub(super) fn rot_x(&mut self, g: &mut Graph, s: ExprId, c: ExprId) {
        self.rotate_pair(g, 1, 2, s, c);
    }

    /// `R <- R Ry(angle)`.
    pub(super) fn rot_y(&mut self, g: &mut Graph, s: ExprId, c: ExprId) {
        self.rotate_pair(g, 2, 0, s, c);
    }

    /// The frame's `axis`.
    pub(super) fn axis(&self, axis: Axis) -> [ExprId; 3] {
        self.col(axis.index())
    }

    /// `R <- R R_axis(angle)`.
    pub(super) fn rot(&mut self, g: &mut Graph, axis: Axis, s: ExprId, c: ExprId) {
        match axis {
            Axis::X => self.rot_x(g, s, c),
            Axis::Y => self.rot_y(g, s, c),
            Axis::Z => self.rot_z(g, s, c),
        }
    }

    /// Moves the origin by `d` along the current `axis`.
    pub(super) fn shift(&mut self, g: &mut Graph, axis: Axis, d: ExprId) {
        let zero = g.constant(0.0);
        let mut t = [zero; 3];
        t[axis.index()] = d;
        self.translate(g, t);
    }

    /// Moves the origin by `t` in the current frame's coordinates.
    pub(super) fn translate(&mut self, g: &mut Graph, t: [ExprId; 3]) {
        let rows = self.r;
        let inc = rows.map(|row| g.dot(&row, &t));
        if inc.iter().any(|&x| !g.is_const(x, 0.0)) {
            self.increments.push(inc);
        }
    }

    /// `S[k] = increments[k] + ... + increments[last]` for every mark `k`, and `S[len] = 0`:
    /// the vector from the origin at mark `k` to the final origin.
    pub(super) fn suffix_sums(&self, g: &mut Graph) -> Vec<[ExprId; 3]> {
        let zero = g.constant(0.0);
        let mut sums = vec![[zero; 3]; self.increments.len() + 1];
        for k in (0..self.increments.len()).rev() {
            let (inc, next) = (self.increments[k], sums[k + 1]);
            sums[k] = [
                g.add(inc[0], next[0]),
                g.add(inc[1], next[1]),
                g.add(inc[2], next[2]),
            ];
        }
        sums
    }
}
