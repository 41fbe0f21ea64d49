//! From factored minors to singular conditions: which factor zeros which minor, the minimal
//! combinations of factors that zero every minor of a block, and their classes.

use super::chain::Symbols;
use super::{Analysis, Factor, Factored, Minor, Wrist};
use crate::poly::Poly;
use std::collections::BTreeSet;

/// The kind of a singular configuration, as the paper sorts them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Class {
    /// External (workspace boundary): the wrist centre at the edge of its reach, a factor of
    /// one joint alone (the JACO2's elbow stretched, `s4 = 0`).
    Boundary,
    /// Internal: shoulder-elbow combinations inside the workspace.
    Internal,
    /// Wrist: conditions that involve the wrist factor `det(J22)`.
    Wrist,
}

impl Class {
    /// The lowercase name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Class::Boundary => "boundary",
            Class::Internal => "internal",
            Class::Wrist => "wrist",
        }
    }
}

/// A combination of factors whose simultaneous vanishing makes the end Jacobian lose rank.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Condition {
    /// Indices into [`Analysis::factors`]: all of them zero.
    pub factors: Vec<usize>,
    /// Its class.
    pub class: Class,
}

/// The non-constant factors of a minor: the ways it can vanish. `None` for a minor that is
/// identically zero (it vanishes everywhere and constrains nothing).
fn zero_set(m: &Minor, factors: &[Factor]) -> Option<BTreeSet<usize>> {
    if m.value.constant.is_zero() {
        return None;
    }
    Some(
        m.value
            .factors
            .iter()
            .map(|&(i, _)| i)
            .filter(|&i| !factors[i].is_constant())
            .collect(),
    )
}

/// Whether the factors can vanish together: not both the sine and the cosine of one angle.
fn feasible(set: &[usize], factors: &[Factor], symbols: &Symbols) -> bool {
    let single: Vec<_> = set
        .iter()
        .filter_map(|&i| {
            let vars = factors[i].poly.variables();
            (vars.len() == 1 && factors[i].poly.len() == 1).then(|| vars.into_iter().next())
        })
        .flatten()
        .collect();
    !single.iter().any(|&a| {
        single
            .iter()
            .any(|&b| symbols.vars.sin_of_cos(b) == Some(a))
    })
}

/// Whether the factors have a common zero: Gauss-Newton on the joint angles from fixed
/// starting points (minimum-norm steps), accepted when every factor falls below `1e-10` of its
/// bound. Rules out combinations like `{d5 s3 s4 - c3 d4, c3 d5 s4 + d4 s3}`, which together
/// force `d4 = 0`.
fn solvable(set: &[usize], factors: &[Factor], symbols: &Symbols) -> bool {
    use crate::poly::VarKind;
    let polys: Vec<&Poly> = set.iter().map(|&i| &factors[i].poly).collect();
    let joints: Vec<usize> = set
        .iter()
        .flat_map(|&i| factors[i].joints.iter().copied())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    // d f / d (joint variable): for an angle, c * df/ds - s * df/dc; for a length, df/dd.
    let mut partials: Vec<Vec<(Poly, Poly)>> = Vec::new();
    for p in &polys {
        let mut row = Vec::new();
        for &j in &joints {
            let vars = &symbols.joint_vars[j];
            let d = |k: usize| {
                vars.get(k)
                    .and_then(|&v| p.derivative(v).ok())
                    .unwrap_or_else(Poly::zero)
            };
            row.push((d(0), d(1)));
        }
        partials.push(row);
    }
    let value = |x: &[f64], v: crate::poly::VarId| -> f64 {
        if let Some(c) = symbols.constant_value(v) {
            return c;
        }
        match symbols.vars.kind(v) {
            Some(VarKind::Sin(j)) => joints
                .iter()
                .position(|&k| k + 1 == *j)
                .map_or(0.0, |k| x[k].sin()),
            Some(VarKind::Cos(j)) => joints
                .iter()
                .position(|&k| k + 1 == *j)
                .map_or(1.0, |k| x[k].cos()),
            _ => joints
                .iter()
                .position(|&k| symbols.joint_vars[k].contains(&v))
                .map_or(0.0, |k| x[k]),
        }
    };
    let is_angle = |k: usize| symbols.joint_vars[joints[k]].len() == 2;
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    for _start in 0..24 {
        let mut x: Vec<f64> = joints.iter().map(|_| next()).collect();
        for _iter in 0..60 {
            let f: Vec<f64> = polys
                .iter()
                .map(|p| p.eval_with(|v| value(&x, v)))
                .collect();
            if f.iter()
                .zip(set)
                .all(|(fi, &i)| fi.abs() <= 1e-10 * factors[i].bound.max(1e-300))
            {
                return true;
            }
            // Rows of the Jacobian of f with respect to x.
            let jac: Vec<Vec<f64>> = partials
                .iter()
                .map(|row| {
                    row.iter()
                        .enumerate()
                        .map(|(k, (ds, dc))| {
                            let (a, b) = (
                                ds.eval_with(|v| value(&x, v)),
                                dc.eval_with(|v| value(&x, v)),
                            );
                            if is_angle(k) {
                                a * x[k].cos() - b * x[k].sin()
                            } else {
                                a
                            }
                        })
                        .collect()
                })
                .collect();
            let Some(step) = min_norm_step(&jac, &f) else {
                break;
            };
            for (xi, si) in x.iter_mut().zip(step) {
                *xi -= si;
            }
        }
    }
    false
}

/// `J^T (J J^T + mu I)^-1 f` for a small `m x k` system (m <= 3): the minimum-norm Gauss-Newton
/// step, with a tiny damping so rank-deficient rows do not blow it up.
fn min_norm_step(jac: &[Vec<f64>], f: &[f64]) -> Option<Vec<f64>> {
    let m = f.len();
    let k = jac.first().map_or(0, Vec::len);
    let mut a = vec![vec![0.0; m + 1]; m];
    for r in 0..m {
        for c in 0..m {
            a[r][c] = (0..k).map(|i| jac[r][i] * jac[c][i]).sum::<f64>()
                + if r == c { 1e-14 } else { 0.0 };
        }
        a[r][m] = f[r];
    }
    // Gaussian elimination with partial pivoting.
    for col in 0..m {
        let piv = (col..m).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        a.swap(col, piv);
        if a[col][col].abs() < 1e-300 {
            return None;
        }
        for r in 0..m {
            if r != col {
                let factor = a[r][col] / a[col][col];
                for c in col..=m {
                    a[r][c] -= factor * a[col][c];
                }
            }
        }
    }
    let delta: Vec<f64> = (0..m).map(|r| a[r][m] / a[r][r]).collect();
    let step: Vec<f64> = (0..k)
        .map(|i| (0..m).map(|r| jac[r][i] * delta[r]).sum())
        .collect();
    step.iter().all(|s| s.is_finite()).then_some(step)
}

/// The minimal combinations (up to `max` factors) that hit every zero set: each set contains
/// one of the combination's factors. Smallest first, deterministic.
fn minimal_hitting_sets(
    sets: &[BTreeSet<usize>],
    factors: &[Factor],
    symbols: &Symbols,
    max: usize,
) -> Vec<Vec<usize>> {
    let candidates: Vec<usize> = sets
        .iter()
        .flatten()
        .copied()
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut found: Vec<Vec<usize>> = Vec::new();
    for size in 1..=max.min(candidates.len()) {
        for combo in super::wrist::subsets(candidates.len(), size) {
            let combo: Vec<usize> = combo.iter().map(|&i| candidates[i]).collect();
            if found.iter().any(|f| f.iter().all(|x| combo.contains(x))) {
                continue;
            }
            if sets.iter().all(|s| s.iter().any(|x| combo.contains(x)))
                && feasible(&combo, factors, symbols)
                && solvable(&combo, factors, symbols)
            {
                found.push(combo);
            }
        }
    }
    found
}

/// The conditions of a wrist arm: the position conditions (`J11` rank loss) and every
/// condition for the end Jacobian, classified.
pub(super) fn derive(
    symbols: &Symbols,
    factors: &[Factor],
    w: &Wrist,
) -> (Vec<Condition>, Vec<Vec<usize>>) {
    let position_sets: Vec<_> = w
        .minors
        .iter()
        .filter_map(|m| zero_set(m, factors))
        .collect();
    let position = minimal_hitting_sets(&position_sets, factors, symbols, 3);
    let full_sets: Vec<_> = w
        .full_minors
        .iter()
        .filter_map(|m| zero_set(m, factors))
        .collect();
    let wrist_factors: BTreeSet<usize> = w.det_j22.factors.iter().map(|&(i, _)| i).collect();
    let position = simplify_all(position, factors, symbols);
    let conditions = simplify_all(
        minimal_hitting_sets(&full_sets, factors, symbols, 3),
        factors,
        symbols,
    )
    .into_iter()
    .map(|set| {
        let class = if set.iter().any(|i| wrist_factors.contains(i)) {
            Class::Wrist
        } else if set.len() == 1 && factors[set[0]].joints.len() == 1 {
            Class::Boundary
        } else {
            Class::Internal
        };
        Condition {
            factors: set,
            class,
        }
    })
    .collect();
    (conditions, position)
}

/// Simplifies every condition and keeps the minimal distinct ones, in order.
fn simplify_all(sets: Vec<Vec<usize>>, factors: &[Factor], symbols: &Symbols) -> Vec<Vec<usize>> {
    let sets: Vec<Vec<usize>> = sets
        .into_iter()
        .map(|s| simplify(s, factors, symbols))
        .collect();
    let mut out: Vec<Vec<usize>> = Vec::new();
    for (i, s) in sets.iter().enumerate() {
        let dominated = sets.iter().enumerate().any(|(j, t)| {
            j != i && t.iter().all(|x| s.contains(x)) && (t.len() < s.len() || j < i)
        });
        if !dominated && !out.contains(s) {
            out.push(s.clone());
        }
    }
    out
}

/// Drops the factors a condition implies: where the condition sets `s_j = 0` (so
/// `c_j = +-1`), a factor that then becomes a constant multiple of another factor of the
/// condition (or zero) vanishes with it. `{s2, c2*c3*d5*s4 - ... , c3*d5*s4 + d4*s3}`
/// becomes `{s2, c3*d5*s4 + d4*s3}`.
fn simplify(mut set: Vec<usize>, factors: &[Factor], symbols: &Symbols) -> Vec<usize> {
    let sines: Vec<_> = set
        .iter()
        .filter_map(|&i| {
            let p = &factors[i].poly;
            let v = p.variables().into_iter().next()?;
            let is_var = p.len() == 1 && p.variables().len() == 1 && p.total_degree() == 1;
            (is_var && symbols.vars.sin_of_cos(v).is_none()).then_some(v)
        })
        .filter_map(|s| Some((s, cos_of(symbols, s)?)))
        .collect();
    if sines.is_empty() {
        return set;
    }
    let implied = |f: usize, set: &[usize]| -> bool {
        [1i64, -1].iter().all(|&sign| {
            let mut p = factors[f].poly.clone();
            for &(s, c) in &sines {
                let Ok(q) = p
                    .substitute(s, &Poly::zero())
                    .and_then(|q| q.substitute(c, &Poly::int(sign)))
                else {
                    return false;
                };
                p = q;
            }
            p.is_zero()
                || set.iter().any(|&g| {
                    g != f && {
                        let r = &factors[g].poly;
                        matches!(p.div_exact(r), Ok(Some(k)) if k.is_constant())
                    }
                })
        })
    };
    let mut k = 0;
    while k < set.len() {
        let f = set[k];
        let is_sine = sines.iter().any(|&(s, _)| factors[f].poly == Poly::var(s));
        if !is_sine && implied(f, &set) {
            set.remove(k);
        } else {
            k += 1;
        }
    }
    set
}

fn cos_of(symbols: &Symbols, s: crate::poly::VarId) -> Option<crate::poly::VarId> {
    symbols
        .joint_vars
        .iter()
        .find(|v| v.first() == Some(&s))
        .and_then(|v| v.get(1).copied())
}

/// `constant * f1 * f2^2 ...` as text, factors in parentheses where they are sums.
pub(super) fn factored_text(a: &Analysis, f: &Factored) -> String {
    if f.constant.is_zero() {
        return "0".into();
    }
    let mut parts = Vec::new();
    let c = f.constant;
    let sign = if c.is_negative() { "-" } else { "" };
    let abs = c.abs();
    if !abs.is_one() {
        parts.push(format!("{abs}"));
    }
    for &(i, e) in &f.factors {
        let t = &a.factors[i].text;
        let t = if a.factors[i].poly.len() > 1 {
            format!("({t})")
        } else {
            t.clone()
        };
        parts.push(if e > 1 { format!("{t}^{e}") } else { t });
    }
    if parts.is_empty() {
        parts.push("1".into());
    }
    format!("{sign}{}", parts.join("*"))
}
