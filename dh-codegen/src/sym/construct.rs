//! Smart constructors: every node passes through local simplification before it is interned.

use super::{ExprId, Graph, Node};

impl Graph {
    /// The constant `v` (must be finite; `-0.0` becomes `0.0`).
    pub fn constant(&mut self, v: f64) -> ExprId {
        debug_assert!(v.is_finite(), "non-finite constant {v}");
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// Input `i` (joint variable `q[i]`).
    pub fn input(&mut self, i: u32) -> ExprId {
        self.intern(Node::Input(i))
    }

    /// `-x`.
    pub fn neg(&mut self, x: ExprId) -> ExprId {
        match self.node(x) {
            Node::Const(_) => {
                let v = -self.as_const(x).unwrap_or(0.0);
                self.constant(v)
            }
            Node::Neg(y) => y,
            // -(a - b) = b - a: same cost, one node fewer (unless both orientations are
            // kept apart, for `one_sign_per_difference`).
            Node::Sub(a, b) if !self.keep_differences => self.sub(b, a),
            _ => self.intern(Node::Neg(x)),
        }
    }

    /// `x + y`.
    pub fn add(&mut self, x: ExprId, y: ExprId) -> ExprId {
        match (self.node(x), self.node(y)) {
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(x).unwrap_or(0.0) + self.as_const(y).unwrap_or(0.0);
                self.constant(v)
            }
            _ if self.is_const(x, 0.0) => y,
            _ if self.is_const(y, 0.0) => x,
            (Node::Neg(a), Node::Neg(b)) => {
                let s = self.add(a, b);
                self.neg(s)
            }
            (Node::Neg(a), _) => self.sub(y, a),
            (_, Node::Neg(b)) => self.sub(x, b),
            _ => {
                let (a, b) = if x <= y { (x, y) } else { (y, x) };
                self.intern(Node::Add(a, b))
            }
        }
    }

    /// `x - y`.
    pub fn sub(&mut self, x: ExprId, y: ExprId) -> ExprId {
        if x == y {
            return self.constant(0.0);
        }
        match (self.node(x), self.node(y)) {
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(x).unwrap_or(0.0) - self.as_const(y).unwrap_or(0.0);
                self.constant(v)
            }
            _ if self.is_const(y, 0.0) => x,
            _ if self.is_const(x, 0.0) => self.neg(y),
            (_, Node::Neg(b)) => self.add(x, b),
            (Node::Neg(a), _) => {
                let s = self.add(a, y);
                self.neg(s)
            }
            _ => self.intern(Node::Sub(x, y)),
        }
    }

    /// `x * y`.
    pub fn mul(&mut self, x: ExprId, y: ExprId) -> ExprId {
        // Constants first, so the cases below see `c * e`.
        let (x, y) = if self.as_const(y).is_some() && self.as_const(x).is_none() {
            (y, x)
        } else {
            (x, y)
        };
        match (self.node(x), self.node(y)) {
            (Node::Const(_), Node::Const(_)) => {
                let v = self.as_const(x).unwrap_or(0.0) * self.as_const(y).unwrap_or(0.0);
                self.constant(v)
            }
            _ if self.is_const(x, 0.0) => self.constant(0.0),
            _ if self.is_const(x, 1.0) => y,
            _ if self.is_const(x, -1.0) => self.neg(y),
            (Node::Neg(a), Node::Neg(b)) => self.mul(a, b),
            (Node::Neg(a), _) => {
                let p = self.mul(a, y);
                self.neg(p)
            }
            (_, Node::Neg(b)) => {
                let p = self.mul(x, b);
                self.neg(p)
            }
            // c1 * (c2 * e) = (c1 c2) * e
            (Node::Const(_), Node::Mul(a, b)) if self.as_const(a).is_some() => {
                let c = self.as_const(x).unwrap_or(0.0) * self.as_const(a).unwrap_or(0.0);
                let c = self.constant(c);
                self.mul(c, b)
            }
            (Node::Const(_), _) if self.as_const(x).is_some_and(|c| c < 0.0) => {
                // Keep constants positive and the sign as a negation, which sums absorb.
                let c = -self.as_const(x).unwrap_or(0.0);
                let c = self.constant(c);
                let p = self.mul(c, y);
                self.neg(p)
            }
            _ => {
                let (a, b) = if x <= y { (x, y) } else { (y, x) };
                self.intern(Node::Mul(a, b))
            }
        }
    }

    /// `x / y` (`y` must not be the constant 0).
    pub fn div(&mut self, x: ExprId, y: ExprId) -> ExprId {
        match (self.node(x), self.node(y)) {
            (Node::Const(_), Node::Const(_)) if !self.is_const(y, 0.0) => {
                let v = self.as_const(x).unwrap_or(0.0) / self.as_const(y).unwrap_or(1.0);
                self.constant(v)
            }
            _ if self.is_const(x, 0.0) => x,
            _ if self.is_const(y, 1.0) => x,
            _ if self.is_const(y, -1.0) => self.neg(x),
            _ => self.intern(Node::Div(x, y)),
        }
    }

    /// `sin x`.
    pub fn sin(&mut self, x: ExprId) -> ExprId {
        match self.node(x) {
            Node::Const(_) => {
                let v = self.as_const(x).unwrap_or(0.0).sin();
                self.constant(v)
            }
            Node::Neg(a) => {
                let s = self.sin(a);
                self.neg(s)
            }
            _ => self.intern(Node::Sin(x)),
        }
    }

    /// `cos x`.
    pub fn cos(&mut self, x: ExprId) -> ExprId {
        match self.node(x) {
            Node::Const(_) => {
                let v = self.as_const(x).unwrap_or(0.0).cos();
                self.constant(v)
            }
            Node::Neg(a) => self.cos(a),
            _ => self.intern(Node::Cos(x)),
        }
    }

    /// `sqrt x`.
    pub fn sqrt(&mut self, x: ExprId) -> ExprId {
        match self.as_const(x) {
            Some(v) if v >= 0.0 => self.constant(v.sqrt()),
            _ => self.intern(Node::Sqrt(x)),
        }
    }

    /// `sum_i a_i * b_i`, skipping products that fold to zero.
    pub fn dot(&mut self, a: &[ExprId], b: &[ExprId]) -> ExprId {
        let mut acc = self.constant(0.0);
        for (&x, &y) in a.iter().zip(b) {
            let p = self.mul(x, y);
            acc = self.add(acc, p);
        }
        acc
    }
}
