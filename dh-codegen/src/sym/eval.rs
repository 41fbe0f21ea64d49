//! A numeric interpreter of the graph, so the engine and the derivations can be tested without
//! compiling generated code.

use super::{Graph, Node};

/// The value of every node of `g` for the given inputs (`inputs[i]` is `Input(i)`; a missing
/// input reads as NaN).
pub fn eval(g: &Graph, inputs: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = Vec::with_capacity(g.len());
    for node in g.nodes() {
        let x = match *node {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Input(i) => inputs.get(i as usize).copied().unwrap_or(f64::NAN),
            Node::Neg(a) => -v[a.index()],
            Node::Add(a, b) => v[a.index()] + v[b.index()],
            Node::Sub(a, b) => v[a.index()] - v[b.index()],
            Node::Mul(a, b) => v[a.index()] * v[b.index()],
            Node::Div(a, b) => v[a.index()] / v[b.index()],
            Node::Sin(a) => v[a.index()].sin(),
            Node::Cos(a) => v[a.index()].cos(),
            Node::Sqrt(a) => v[a.index()].sqrt(),
        };
        v.push(x);
    }
    v
}
