//! One program as a function body: its statements as `let`s, then the outputs assembled.

use super::local;
use crate::lower::{BinOp, Expr, Operand, Program, Stmt};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// `{ lets...; assemble(outputs) }` as tokens.
pub(super) fn body(
    p: &Program,
    assemble: impl FnOnce(&[TokenStream]) -> TokenStream,
) -> TokenStream {
    let stmts = p.stmts.iter().map(|s| stmt(p, s));
    let outs: Vec<TokenStream> = p.outputs.iter().map(|e| expr(p, e, 0)).collect();
    let result = assemble(&outs);
    quote! {
        #(#stmts)*
        #result
    }
}

fn stmt(p: &Program, s: &Stmt) -> TokenStream {
    match s {
        Stmt::Let { var, expr: e } => {
            let name = local(&p.names[*var]);
            let e = expr(p, e, 0);
            quote! { let #name = #e; }
        }
        Stmt::SinCos { sin, cos, args } => {
            let pat = |v: &Option<usize>| match v {
                Some(v) => {
                    let n = local(&p.names[*v]);
                    quote! { #n }
                }
                None => quote! { _ },
            };
            let (s, c): (Vec<_>, Vec<_>) =
                (sin.iter().map(pat).collect(), cos.iter().map(pat).collect());
            let args: Vec<_> = args.iter().map(|a| expr(p, a, 0)).collect();
            match (s.as_slice(), c.as_slice(), args.as_slice()) {
                ([s], [c], [arg]) => {
                    quote! { let (#s, #c) = ::generated_kin::Scalar::sin_cos(#arg); }
                }
                _ => quote! {
                    let ([#(#s),*], [#(#c),*]) = ::generated_kin::Scalar::sin_cos_array([#(#args),*]);
                },
            }
        }
    }
}

// Precedence contexts: 0 = a sum's operand, 1 = a product's operand, 2 = an atom.
fn expr(p: &Program, e: &Expr, ctx: u8) -> TokenStream {
    let (prec, tokens) = match e {
        Expr::Operand(o) => (2, operand(p, o)),
        Expr::Neg(x) => {
            let x = expr(p, x, 2);
            (1, quote! { -#x })
        }
        Expr::Sqrt(x) => {
            let x = expr(p, x, 0);
            (2, quote! { ::generated_kin::Scalar::sqrt(#x) })
        }
        Expr::MulAdd(a, b, c) => {
            let (a, b, c) = (expr(p, a, 0), expr(p, b, 0), expr(p, c, 0));
            (2, quote! { ::generated_kin::Scalar::mul_add(#a, #b, #c) })
        }
        Expr::Bin(op, x, y) => {
            let (prec, lhs_ctx, rhs_ctx) = match op {
                // Rust's operators associate to the left; floating-point arithmetic does not
                // reassociate, so a right operand of the same precedence keeps its parentheses.
                BinOp::Add | BinOp::Sub => (0, 0, 1),
                BinOp::Mul | BinOp::Div => (1, 1, 2),
            };
            let (x, y) = (expr(p, x, lhs_ctx), expr(p, y, rhs_ctx));
            let t = match op {
                BinOp::Add => quote! { #x + #y },
                BinOp::Sub => quote! { #x - #y },
                BinOp::Mul => quote! { #x * #y },
                BinOp::Div => quote! { #x / #y },
            };
            (prec, t)
        }
    };
    if prec < ctx {
        quote! { (#tokens) }
    } else {
        tokens
    }
}

fn operand(p: &Program, o: &Operand) -> TokenStream {
    match *o {
        Operand::Var(v) => {
            let n = local(&p.names[v]);
            quote! { #n }
        }
        Operand::Input(i) => {
            let i = Literal::usize_unsuffixed(i as usize);
            quote! { q[#i] }
        }
        Operand::Const(c) => {
            let lit = Literal::f64_unsuffixed(c);
            quote! { T::from_f64(#lit) }
        }
    }
}
