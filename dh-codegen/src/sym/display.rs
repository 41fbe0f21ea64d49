//! Infix printing of expressions, for reports, snapshots and error messages.

use super::{ExprId, Graph, Node};
use std::fmt::Write;

impl Graph {
    /// `id` as an infix expression with minimal parentheses, inputs written `q1`, `q2`, ...
    pub fn to_infix(&self, id: ExprId) -> String {
        let mut s = String::new();
        self.write_infix(&mut s, id, 0);
        s
    }

    // Precedence: 0 = sum context, 1 = product context, 2 = atom context.
    fn write_infix(&self, out: &mut String, id: ExprId, ctx: u8) {
        let (prec, _) = match self.node(id) {
            Node::Add(..) | Node::Sub(..) => (0, ()),
            Node::Mul(..) | Node::Div(..) => (1, ()),
            Node::Neg(_) => (1, ()),
            _ => (2, ()),
        };
        let paren = prec < ctx;
        if paren {
            out.push('(');
        }
        match self.node(id) {
            Node::Const(bits) => {
                let _ = write!(out, "{}", f64::from_bits(bits));
            }
            Node::Input(i) => {
                let _ = write!(out, "q{}", i + 1);
            }
            Node::Neg(a) => {
                out.push('-');
                self.write_infix(out, a, 2);
            }
            Node::Add(a, b) => {
                self.write_infix(out, a, 0);
                out.push_str(" + ");
                self.write_infix(out, b, 0);
            }
            Node::Sub(a, b) => {
                self.write_infix(out, a, 0);
                out.push_str(" - ");
                self.write_infix(out, b, 1);
            }
            Node::Mul(a, b) => {
                self.write_infix(out, a, 1);
                out.push('*');
                self.write_infix(out, b, 1);
            }
            Node::Div(a, b) => {
                self.write_infix(out, a, 1);
                out.push('/');
                self.write_infix(out, b, 2);
            }
            Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) => {
                let f = match self.node(id) {
                    Node::Sin(_) => "sin",
                    Node::Cos(_) => "cos",
                    _ => "sqrt",
                };
                out.push_str(f);
                out.push('(');
                self.write_infix(out, a, 0);
                out.push(')');
            }
        }
        if paren {
            out.push(')');
        }
    }
}
