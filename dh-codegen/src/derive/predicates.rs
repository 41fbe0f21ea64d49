//! The singularity predicates as expressions: the factors of the analysis, the minors of
//! `J11`, `det(J22)` and `det(J J^T)`, built in the same graph as the kinematics so the
//! sines and cosines are shared.

use super::singular::{Analysis, Factored, Wrist};
use super::{Derived, JointTerm};
use crate::poly::{Poly, VarId};
use crate::sym::{ExprId, Graph};
use std::collections::HashMap;

/// The predicate outputs, in the order `singularity(q)` returns them.
#[derive(Debug, Clone)]
pub struct Predicates {
    /// One per factor of the analysis.
    pub factors: Vec<ExprId>,
    /// One per minor of `J11`.
    pub minors: Vec<ExprId>,
    /// `det(J22)` (the constant 1 without a spherical wrist).
    pub det_j22: ExprId,
    /// `det(J J^T)` (`det(J^T J)` for fewer than six joints).
    pub det_jjt: ExprId,
}

impl Predicates {
    /// All outputs in order: factors, minors, `det_j22`, `det_jjt`.
    pub fn outputs(&self) -> Vec<ExprId> {
        let mut v = self.factors.clone();
        v.extend(&self.minors);
        v.push(self.det_j22);
        v.push(self.det_jjt);
        v
    }
}

/// Builds the predicates of `analysis` (or only `det(J J^T)`, without one) in `d.graph`.
pub fn build(d: &mut Derived, analysis: Option<&Analysis>) -> Predicates {
    let wrist = analysis.and_then(|a| a.wrist.as_ref().map(|w| (a, w)));
    match wrist.and_then(|(a, w)| wrist_predicates(d, a, w)) {
        Some(p) => p,
        None => {
            let det_jjt = gram_determinant(&mut d.graph, &d.jacobian);
            let one = d.graph.constant(1.0);
            Predicates {
                factors: Vec::new(),
                minors: Vec::new(),
                det_j22: one,
                det_jjt,
            }
        }
    }
}

/// The predicates of a wrist arm; `None` if a variable of the analysis has no expression
/// (which would be a bug in the derivation: the caller then emits `det(J J^T)` only).
fn wrist_predicates(d: &mut Derived, a: &Analysis, w: &Wrist) -> Option<Predicates> {
    let values = var_values(d, a);
    let g = &mut d.graph;
    let factors: Vec<ExprId> = a
        .factors
        .iter()
        .map(|f| poly_expr(g, &f.poly, &values))
        .collect::<Option<_>>()?;
    let factored = |g: &mut Graph, f: &Factored| {
        let mut acc = g.constant(f.constant.to_f64());
        for &(i, e) in &f.factors {
            for _ in 0..e {
                acc = g.mul(acc, factors[i]);
            }
        }
        acc
    };
    let minors = w.minors.iter().map(|m| factored(g, &m.value)).collect();
    let det_j22 = factored(g, &w.det_j22);
    // det(J J^T) = det(Jw Jw^T) = sum of the squared maximal minors of Jw (Cauchy-Binet).
    let mut det_jjt = g.constant(0.0);
    for m in &w.full_minors {
        let v = factored(g, &m.value);
        let sq = g.mul(v, v);
        det_jjt = g.add(det_jjt, sq);
    }
    Some(Predicates {
        factors,
        minors,
        det_j22,
        det_jjt,
    })
}

/// The expression of every variable of the analysis: joint sines/cosines and prismatic
/// lengths from the kinematics, constants as numbers.
fn var_values(d: &mut Derived, a: &Analysis) -> HashMap<VarId, ExprId> {
    let mut values = HashMap::new();
    for (joint, vars) in a.symbols.joint_vars.iter().enumerate() {
        match (d.joint_terms.get(joint), vars.as_slice()) {
            (Some(&JointTerm::Angle(s, c)), &[vs, vc]) => {
                values.insert(vs, s);
                values.insert(vc, c);
            }
            (Some(&JointTerm::Length(l)), &[vd]) => {
                values.insert(vd, l);
            }
            _ => {}
        }
    }
    for &(v, x) in &a.symbols.constants {
        values.insert(v, d.graph.constant(x));
    }
    values
}

/// `sum_terms coef * prod var^e`.
fn poly_expr(g: &mut Graph, p: &Poly, values: &HashMap<VarId, ExprId>) -> Option<ExprId> {
    let mut acc = g.constant(0.0);
    for (m, c) in p.terms() {
        let mut term = g.constant(c.to_f64());
        for (v, e) in m.exponents() {
            let x = *values.get(&v)?;
            for _ in 0..e {
                term = g.mul(term, x);
            }
        }
        acc = g.add(acc, term);
    }
    Some(acc)
}

/// `det(J J^T)` for six joints or more, `det(J^T J)` for fewer, by Cauchy-Binet: the sum of
/// the squared maximal minors, each by Laplace expansion with shared sub-minors.
pub fn gram_determinant(g: &mut Graph, columns: &[[ExprId; 6]]) -> ExprId {
    let n = columns.len();
    let k = n.min(6);
    let mut memo = HashMap::new();
    let mut acc = g.constant(0.0);
    for rows in super::singular::subsets(6, k) {
        for cols in super::singular::subsets(n, k) {
            let m = minor(g, columns, &rows, &cols, &mut memo);
            let sq = g.mul(m, m);
            acc = g.add(acc, sq);
        }
        if n >= 6 {
            break; // all six rows: the row subset is unique
        }
    }
    acc
}

fn minor(
    g: &mut Graph,
    columns: &[[ExprId; 6]],
    rows: &[usize],
    cols: &[usize],
    memo: &mut HashMap<(Vec<usize>, Vec<usize>), ExprId>,
) -> ExprId {
    if let Some(&m) = memo.get(&(rows.to_vec(), cols.to_vec())) {
        return m;
    }
    let value = match (rows, cols) {
        ([r], [c]) => columns[*c][*r],
        _ => {
            let (r, rest) = (rows[0], &rows[1..]);
            let mut acc = g.constant(0.0);
            for (pos, &c) in cols.iter().enumerate() {
                let entry = columns[c][r];
                if g.is_const(entry, 0.0) {
                    continue;
                }
                let others: Vec<usize> = cols.iter().copied().filter(|&x| x != c).collect();
                let sub = minor(g, columns, rest, &others, memo);
                let t = g.mul(entry, sub);
                acc = if pos % 2 == 0 {
                    g.add(acc, t)
                } else {
                    g.sub(acc, t)
                };
            }
            acc
        }
    };
    memo.insert((rows.to_vec(), cols.to_vec()), value);
    value
}
