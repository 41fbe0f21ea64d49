//! The lane programs ([`crate::lanes`]) as Rust: calls of `::generated_kin::lanes`, compiled
//! where the target has what they need ([`target`]).

use super::local;
use crate::lanes::{LaneExpr, LaneProgram, LaneStmt};
use crate::lower::BinOp;
use dh_core::lanes::group_count;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The `cfg` predicate of the lane form: the one `generated_kin::lanes` is compiled under.
pub(super) fn target() -> TokenStream {
    quote! { all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma") }
}

/// The body of the `f64` entry point `scalar` names (`Self::fk(q)`, ...): the lane program where
/// the target has AVX2 and FMA, the scalar one elsewhere.
pub(super) fn dispatch(lanes: TokenStream, scalar: TokenStream) -> TokenStream {
    let target = target();
    quote! {
        #[cfg(#target)]
        let out = { #lanes };
        #[cfg(not(#target))]
        let out = #scalar;
        out
    }
}

/// `lets...; assemble(outputs)` of one lane program.
pub(super) fn body(
    p: &LaneProgram,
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

/// The pose from the 4 registers of an `fk` program.
pub(super) fn pose(outs: &[TokenStream]) -> TokenStream {
    let (x, y, z, p) = (&outs[0], &outs[1], &outs[2], &outs[3]);
    quote! { ::generated_kin::lanes::pose(#x, #y, #z, #p) }
}

/// The Jacobian from the row registers of a `jacobian` program (rows, each with its groups).
pub(super) fn jacobian(outs: &[TokenStream], dof: usize) -> TokenStream {
    let groups = group_count(dof);
    let rows = outs.chunks(groups).map(|row| quote! { [#(#row),*] });
    let (n, g) = (
        Literal::usize_unsuffixed(dof),
        Literal::usize_unsuffixed(groups),
    );
    quote! { ::generated_kin::lanes::jacobian::<#n, #g>([#(#rows),*]) }
}

fn stmt(p: &LaneProgram, s: &LaneStmt) -> TokenStream {
    let pat = |v: &Option<usize>| match v {
        Some(v) => {
            let n = local(&p.names[*v]);
            quote! { #n }
        }
        None => quote! { _ },
    };
    match s {
        LaneStmt::Let { var, expr: e } => {
            let name = local(&p.names[*var]);
            let e = expr(p, e, 0);
            quote! { let #name = #e; }
        }
        LaneStmt::SinCos { sin, cos, args } => {
            let (s, c): (Vec<_>, Vec<_>) =
                (sin.iter().map(pat).collect(), cos.iter().map(pat).collect());
            let args = args.iter().map(|a| expr(p, a, 0));
            quote! {
                let ([#(#s),*], [#(#c),*]) = ::generated_kin::lanes::sin_cos([#(#args),*]);
            }
        }
        LaneStmt::Transpose { rows, inputs } => {
            let rows = rows.iter().map(pat);
            let inputs = inputs.iter().map(|a| expr(p, a, 0));
            quote! {
                let [#(#rows),*] = ::generated_kin::lanes::transpose3(#(#inputs),*);
            }
        }
    }
}

fn f64_lit(v: f64) -> Literal {
    Literal::f64_unsuffixed(v)
}

// Precedence contexts as in `expr.rs`: 0 = a sum's operand, 1 = a product's operand, 2 = an atom.
fn expr(p: &LaneProgram, e: &LaneExpr, ctx: u8) -> TokenStream {
    let call = |f: &str, args: &[&LaneExpr]| {
        let f = local(f);
        let args = args.iter().map(|a| expr(p, a, 0));
        quote! { ::generated_kin::lanes::#f(#(#args),*) }
    };
    let (prec, tokens) = match e {
        LaneExpr::Var(v) => {
            let n = local(&p.names[*v]);
            (2, quote! { #n })
        }
        LaneExpr::Const(c) if c.iter().all(|&x| x == c[0]) => {
            let x = f64_lit(c[0]);
            (2, quote! { ::generated_kin::lanes::F64x4::splat(#x) })
        }
        LaneExpr::Const(c) => {
            let c = c.map(f64_lit);
            (2, quote! { ::generated_kin::lanes::F64x4::new(#(#c),*) })
        }
        LaneExpr::Load(g) => {
            let (n, g) = (
                Literal::usize_unsuffixed(p.dof),
                Literal::usize_unsuffixed(*g),
            );
            (
                2,
                quote! { ::generated_kin::lanes::load_group::<#n, #g>(q) },
            )
        }
        LaneExpr::Splat(j) => {
            let j = Literal::usize_unsuffixed(*j);
            (2, quote! { ::generated_kin::lanes::F64x4::splat(q[#j]) })
        }
        LaneExpr::Lane(x, l) => {
            let (x, l) = (expr(p, x, 0), Literal::usize_unsuffixed(*l as usize));
            (2, quote! { ::generated_kin::lanes::lane::<#l>(#x) })
        }
        LaneExpr::Blend(m, x, y) => {
            let (x, y, m) = (
                expr(p, x, 0),
                expr(p, y, 0),
                Literal::i32_unsuffixed(i32::from(*m)),
            );
            (2, quote! { ::generated_kin::lanes::blend::<#m>(#x, #y) })
        }
        LaneExpr::Neg(x) => {
            let x = expr(p, x, 2);
            (1, quote! { -#x })
        }
        // The four sign variants of the fused instruction absorb the negations.
        LaneExpr::MulAdd(a, b, c) => match (&**a, &**c) {
            (LaneExpr::Neg(a), LaneExpr::Neg(c)) => (2, call("neg_mul_sub", &[a, b, c])),
            (LaneExpr::Neg(a), c) => (2, call("neg_mul_add", &[a, b, c])),
            (a, LaneExpr::Neg(c)) => (2, call("mul_sub", &[a, b, c])),
            (a, c) => (2, call("mul_add", &[a, b, c])),
        },
        LaneExpr::Bin(op, x, y) => {
            let (prec, lhs, rhs) = match op {
                BinOp::Add | BinOp::Sub => (0, 0, 1),
                BinOp::Mul | BinOp::Div => (1, 1, 2),
            };
            let (x, y) = (expr(p, x, lhs), expr(p, y, rhs));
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
