//! What the chain walk computes with, so that one walk derives both forms of the kinematics:
//! scalar expressions in the [`Graph`] (a 3-vector is three of them, one a component) and
//! 4-lane registers in the [`LaneGraph`](crate::lanes::LaneGraph) (a 3-vector is one
//! register, a scalar is one broadcast to every lane).

use crate::sym::{ExprId, Graph};

/// The operations of [`super::walk`]: scalars, 3-vectors, and the joint variables' terms.
pub(crate) trait Algebra {
    /// A scalar.
    type S: Copy;
    /// A 3-vector.
    type V: Copy;
    /// The constant `v`.
    fn scalar(&mut self, v: f64) -> Self::S;
    /// The constant vector `v`.
    fn vector(&mut self, v: [f64; 3]) -> Self::V;
    /// Joint variable `q[joint]`.
    fn input(&mut self, joint: usize) -> Self::S;
    /// `-x`.
    fn neg(&mut self, x: Self::S) -> Self::S;
    /// `x + y`.
    fn add(&mut self, x: Self::S, y: Self::S) -> Self::S;
    /// `x - y`.
    fn sub(&mut self, x: Self::S, y: Self::S) -> Self::S;
    /// `u + v`.
    fn vadd(&mut self, u: Self::V, v: Self::V) -> Self::V;
    /// `-v`.
    fn vneg(&mut self, v: Self::V) -> Self::V;
    /// `s v`.
    fn scale(&mut self, s: Self::S, v: Self::V) -> Self::V;
    /// `(c u + s v, c v - s u)`: `u` and `v` turned by the angle of `(s, c)` in their plane.
    fn rotate(&mut self, s: Self::S, c: Self::S, u: Self::V, v: Self::V) -> (Self::V, Self::V);
    /// `t[0] e[0] + t[1] e[1] + t[2] e[2]`.
    fn combine(&mut self, t: [Self::S; 3], e: [Self::V; 3]) -> Self::V;
    /// Whether `v` is exactly the zero vector.
    fn is_zero(&self, v: Self::V) -> bool;
    /// `(sin, cos)` of joint `joint`'s angle: of `q[joint]` itself for `None`, else of
    /// `offset - q` (`reversed`) or `q + offset` for `Some((reversed, offset))`.
    fn sin_cos(&mut self, joint: usize, affine: Option<(bool, f64)>) -> (Self::S, Self::S);
}

impl Algebra for Graph {
    type S = ExprId;
    type V = [ExprId; 3];

    fn scalar(&mut self, v: f64) -> ExprId {
        self.constant(v)
    }
    fn vector(&mut self, v: [f64; 3]) -> [ExprId; 3] {
        v.map(|x| self.constant(x))
    }
    fn input(&mut self, joint: usize) -> ExprId {
        Graph::input(self, joint as u32)
    }
    fn neg(&mut self, x: ExprId) -> ExprId {
        Graph::neg(self, x)
    }
    fn add(&mut self, x: ExprId, y: ExprId) -> ExprId {
        Graph::add(self, x, y)
    }
    fn sub(&mut self, x: ExprId, y: ExprId) -> ExprId {
        Graph::sub(self, x, y)
    }
    fn vadd(&mut self, u: [ExprId; 3], v: [ExprId; 3]) -> [ExprId; 3] {
        [0, 1, 2].map(|k| Graph::add(self, u[k], v[k]))
    }
    fn vneg(&mut self, v: [ExprId; 3]) -> [ExprId; 3] {
        v.map(|x| Graph::neg(self, x))
    }
    fn scale(&mut self, s: ExprId, v: [ExprId; 3]) -> [ExprId; 3] {
        v.map(|x| self.mul(s, x))
    }
    // Component by component, each as the formula reads (the order the nodes are made in
    // is the order of the emitted statements).
    fn rotate(
        &mut self,
        s: ExprId,
        c: ExprId,
        u: [ExprId; 3],
        v: [ExprId; 3],
    ) -> ([ExprId; 3], [ExprId; 3]) {
        let (mut nu, mut nv) = (u, v);
        for k in 0..3 {
            let x = self.mul(c, u[k]);
            let y = self.mul(s, v[k]);
            nu[k] = Graph::add(self, x, y);
            let x = self.mul(c, v[k]);
            let y = self.mul(s, u[k]);
            nv[k] = Graph::sub(self, x, y);
        }
        (nu, nv)
    }
    fn combine(&mut self, t: [ExprId; 3], e: [[ExprId; 3]; 3]) -> [ExprId; 3] {
        [0, 1, 2].map(|r| {
            let row = [e[0][r], e[1][r], e[2][r]];
            self.dot(&row, &t)
        })
    }
    fn is_zero(&self, v: [ExprId; 3]) -> bool {
        v.iter().all(|&x| self.is_const(x, 0.0))
    }
    fn sin_cos(&mut self, joint: usize, affine: Option<(bool, f64)>) -> (ExprId, ExprId) {
        let q = Graph::input(self, joint as u32);
        let th = match affine {
            None => q,
            Some((reversed, offset)) => {
                let off = self.constant(offset);
                if reversed {
                    Graph::sub(self, off, q)
                } else {
                    Graph::add(self, q, off)
                }
            }
        };
        (self.sin(th), self.cos(th))
    }
}
