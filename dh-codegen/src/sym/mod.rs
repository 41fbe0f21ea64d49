//! The expression engine: a hash-consed arena of scalar expressions.
//!
//! Every distinct subexpression is stored once ([`Graph`] memoises nodes), children always come
//! before their parents (so index order is a topological order), and the smart constructors
//! fold constants and apply local identities *before* a node is inserted: no `1*x`, no `x+0`,
//! no `-(-x)`, negations pushed into sums. Nothing here knows about syn or tokens.

mod construct;
mod display;
mod eval;

use std::collections::HashMap;

/// The index of an expression in its [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub u32);

impl ExprId {
    /// The position of the node in [`Graph::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node of the expression DAG. Operands are always older nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite constant, stored by its bits so nodes can be hashed (`-0.0` is normalised to `0.0`).
    Const(u64),
    /// Input `i` of the program (joint variable `q[i]`, 0-based).
    Input(u32),
    /// `-x`.
    Neg(ExprId),
    /// `x + y` (operands sorted, as addition commutes).
    Add(ExprId, ExprId),
    /// `x - y`.
    Sub(ExprId, ExprId),
    /// `x * y` (operands sorted).
    Mul(ExprId, ExprId),
    /// `x / y`.
    Div(ExprId, ExprId),
    /// `sin x`.
    Sin(ExprId),
    /// `cos x`.
    Cos(ExprId),
    /// `sqrt x`.
    Sqrt(ExprId),
}

impl Node {
    /// The constant's value, if this is a constant.
    pub fn as_const(&self) -> Option<f64> {
        match *self {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = ExprId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input(_) => (None, None),
            Node::Neg(x) | Node::Sin(x) | Node::Cos(x) | Node::Sqrt(x) => (Some(x), None),
            Node::Add(x, y) | Node::Sub(x, y) | Node::Mul(x, y) | Node::Div(x, y) => {
                (Some(x), Some(y))
            }
        };
        a.into_iter().chain(b)
    }
}

/// The arena. Build expressions only through the constructors (`add`, `mul`, ...), which keep
/// the graph simplified and shared.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, ExprId>,
    /// `-(a - b)` stays a negation of the difference instead of becoming `b - a` (for
    /// [`Graph::one_sign_per_difference`]).
    keep_differences: bool,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// All nodes, children before parents.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> Node {
        self.nodes[id.index()]
    }

    /// The constant value of `id`, if it is a constant.
    pub fn as_const(&self, id: ExprId) -> Option<f64> {
        self.node(id).as_const()
    }

    /// Whether `id` is the constant `v`.
    pub fn is_const(&self, id: ExprId, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph holds no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The part of the graph `outputs` need, rebuilt so that no difference is there in both
    /// orientations: where `a - b` and `b - a` are both used, the later one becomes `-(a - b)`,
    /// which its users absorb (a sum subtracts instead of adding, a product moves the sign out)
    /// and the operands of the difference are used once fewer (so a product there can fuse).
    /// Returns the new graph and the outputs' ids in it; the values are the same bits.
    pub fn one_sign_per_difference(&self, outputs: &[ExprId]) -> (Graph, Vec<ExprId>) {
        let n = self.len();
        let mut live = vec![false; n];
        for &o in outputs {
            live[o.index()] = true;
        }
        for i in (0..n).rev() {
            if live[i] {
                for c in self.nodes[i].operands() {
                    live[c.index()] = true;
                }
            }
        }
        let mut out = Graph {
            keep_differences: true,
            ..Graph::default()
        };
        let mut map: Vec<ExprId> = Vec::with_capacity(n);
        for (i, &node) in self.nodes.iter().enumerate() {
            let m = |x: ExprId| map[x.index()];
            let new = if !live[i] {
                // Unused; any id keeps `map` indexed by old ids.
                ExprId(0)
            } else {
                match node {
                    Node::Const(bits) => out.constant(f64::from_bits(bits)),
                    Node::Input(k) => out.input(k),
                    Node::Neg(x) => out.neg(m(x)),
                    Node::Add(x, y) => out.add(m(x), m(y)),
                    Node::Sub(x, y) => match self.memo.get(&Node::Sub(y, x)) {
                        Some(&mirror) if live[mirror.index()] && mirror.index() < i => {
                            out.neg(m(mirror))
                        }
                        _ => out.sub(m(x), m(y)),
                    },
                    Node::Mul(x, y) => out.mul(m(x), m(y)),
                    Node::Div(x, y) => out.div(m(x), m(y)),
                    Node::Sin(x) => out.sin(m(x)),
                    Node::Cos(x) => out.cos(m(x)),
                    Node::Sqrt(x) => out.sqrt(m(x)),
                }
            };
            map.push(new);
        }
        let outputs = outputs.iter().map(|o| map[o.index()]).collect();
        (out, outputs)
    }

    /// Inserts `node` unless an equal node exists (hash-consing), returning its id.
    fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = ExprId(self.nodes.len() as u32);
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }
}

pub use eval::eval;

#[cfg(test)]
mod tests;
