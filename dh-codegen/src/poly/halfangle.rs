//! Factors hidden by the trigonometric reduction, found with the tangent half-angle
//! substitution.
//!
//! The reduced ring `A[s, c]/(s^2 + c^2 - 1)` is not a unique factorisation domain, and a
//! product of two factors that are both linear in `c` (`(c3*d5*s4 + d4*s3)*(d5*s3*s4 - c3*d4)`)
//! reduces to a polynomial that is irreducible in `Q[variables]`. With `t = tan(theta/2)`,
//! `s = 2t/(1+t^2)` and `c = (1-t^2)/(1+t^2)`, a trigonometric polynomial of degree `m` in
//! `(s, c)` becomes `P~(t) / (1+t^2)^m` with `P~` an ordinary polynomial, which factors in a
//! UFD. Every polynomial `F(t)` of degree `<= 2d` maps back to a trigonometric polynomial
//! `F / (1+t^2)^d` of degree `d` (`t^i/(1+t^2)^d = sin^i(theta/2) cos^(2d-i)(theta/2)`), so the
//! factors of `P~` are grouped (odd-degree ones paired, or left single while the degree
//! deficit `2m - deg P~` allows), mapped back, and the leftover powers of `1/(1+t^2)` become
//! factors `(1 + c)/2`.

use super::factor::{Search, factor_core, soft};
use super::{Poly, PolyResult, Rational, VarId, VarSet};
use std::collections::BTreeMap;

/// Most factors of `P~` (with multiplicity) considered for grouping.
const MAX_PIECES: usize = 12;
/// Most odd-degree factors for which every pairing is tried (beyond: pairs in order).
const MAX_ODD_EXHAUSTIVE: usize = 6;

/// `Some((k, parts))` with `k * product(parts) == p` modulo the identity and at least two
/// non-constant parts, each of lower degree in `(s_j, c_j)` than `p`; `c` is the cosine `c_j`.
pub(super) fn half_angle_split(
    p: &Poly,
    c: VarId,
    vars: &VarSet,
    search: &mut Search,
) -> PolyResult<Option<(Rational, Vec<Poly>)>> {
    let (Some(s), Some(t)) = (vars.sin_of_cos(c), vars.fresh_id()) else {
        return Ok(None);
    };
    let m = p
        .terms()
        .map(|(mo, _)| mo.degree(s) + mo.degree(c))
        .max()
        .unwrap_or(0);
    if m < 2 {
        return Ok(None);
    }
    let Some(pt) = soft(to_half_angle(p, s, c, t, m))? else {
        return Ok(None);
    };
    let Some(ft) = soft(factor_core(&pt, search))? else {
        return Ok(None);
    };
    let mut pieces: Vec<(Poly, u32)> = Vec::new();
    for (f, e) in &ft.factors {
        for _ in 0..*e {
            pieces.push((f.clone(), f.degree_in(t)));
            if pieces.len() > MAX_PIECES {
                return Ok(None);
            }
        }
    }
    if pieces.len() < 2 {
        return Ok(None);
    }
    let deficit = (2 * m).saturating_sub(pt.degree_in(t));
    let conv = Converter::new(s, c, t, m, vars)?;
    let mut best: Option<(usize, Vec<Poly>, u32)> = None;
    for groups in groupings(&pieces, deficit) {
        let Some(option) = soft(conv.convert_groups(&pieces, &groups, m))? else {
            continue;
        };
        let Some((parts, e)) = option else { continue };
        let nonconst = parts.iter().filter(|q| !q.is_constant()).count() + e as usize;
        if nonconst < 2 {
            continue;
        }
        let cost = parts.iter().map(Poly::len).sum::<usize>() + 2 * e as usize;
        let better = match &best {
            None => true,
            Some((bc, bp, be)) => {
                cost < *bc || (cost == *bc && parts.len() + e as usize > bp.len() + *be as usize)
            }
        };
        if better {
            best = Some((cost, parts, e));
        }
    }
    let Some((_, parts, e)) = best else {
        return Ok(None);
    };
    // p = k * prod(parts) * ((1 + c)/2)^e.
    let mut k = ft
        .constant
        .checked_mul(Rational::new(1, 2)?.checked_pow(e)?)?;
    let mut out = Vec::new();
    for q in parts {
        match q.constant_value() {
            Some(v) => k = k.checked_mul(v)?,
            None => out.push(q),
        }
    }
    let one_plus_c = Poly::var(c).checked_add(&Poly::one())?;
    out.extend((0..e).map(|_| one_plus_c.clone()));
    // Safety net: the product must give back p.
    let mut prod = Poly::constant(k);
    for q in &out {
        prod = prod.checked_mul(q)?.trig_reduce(vars)?;
    }
    if !prod.trig_eq(p, vars)? {
        return Ok(None);
    }
    Ok(Some((k, out)))
}

/// `(1+t^2)^m * p(s = 2t/(1+t^2), c = (1-t^2)/(1+t^2))`, a polynomial.
fn to_half_angle(p: &Poly, s: VarId, c: VarId, t: VarId, m: u32) -> PolyResult<Poly> {
    let tp = Poly::var(t);
    let t2 = tp.checked_pow(2)?;
    let two_t = tp.checked_scale(Rational::int(2))?;
    let one_minus = Poly::one().checked_sub(&t2)?;
    let one_plus = Poly::one().checked_add(&t2)?;
    let mut cache: BTreeMap<(u32, u32), Poly> = BTreeMap::new();
    let mut terms = Vec::new();
    for (mo, k) in p.terms() {
        let (a, b) = (mo.degree(s), mo.degree(c));
        let rest = mo.with_exponent(s, 0).with_exponent(c, 0);
        let f = match cache.entry((a, b)) {
            std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::btree_map::Entry::Vacant(e) => {
                let f = two_t
                    .checked_pow(a)?
                    .checked_mul(&one_minus.checked_pow(b)?)?
                    .checked_mul(&one_plus.checked_pow(m - a - b)?)?;
                e.insert(f)
            }
        };
        for (fm, fc) in f.terms() {
            terms.push((fm.checked_mul(&rest)?, fc.checked_mul(k)?));
        }
    }
    Poly::from_terms(terms)
}

/// Candidate groupings of the pieces (indices), each group becoming one trigonometric factor:
/// even-degree pieces alone; odd-degree pieces all single (when the deficit allows) or paired
/// (all pairings for few pieces, else in order), with one single if their number is odd.
fn groupings(pieces: &[(Poly, u32)], deficit: u32) -> Vec<Vec<Vec<usize>>> {
    let evens: Vec<Vec<usize>> = (0..pieces.len())
        .filter(|&i| pieces[i].1 % 2 == 0)
        .map(|i| vec![i])
        .collect();
    let odds: Vec<usize> = (0..pieces.len())
        .filter(|&i| pieces[i].1 % 2 == 1)
        .collect();
    let mut out = Vec::new();
    let with = |extra: Vec<Vec<usize>>| {
        let mut g = evens.clone();
        g.extend(extra);
        g
    };
    if odds.len() <= deficit as usize {
        out.push(with(odds.iter().map(|&i| vec![i]).collect()));
    }
    let (singles, rest): (Vec<Vec<usize>>, Vec<Vec<usize>>) = if odds.len() % 2 == 1 {
        if deficit == 0 {
            return out;
        }
        (0..odds.len())
            .map(|k| {
                let mut r = odds.clone();
                let single = r.remove(k);
                (vec![single], r)
            })
            .unzip()
    } else {
        (vec![vec![]], vec![odds.clone()])
    };
    for (single, rest) in singles.into_iter().zip(rest) {
        let mut matchings = Vec::new();
        if rest.len() <= MAX_ODD_EXHAUSTIVE {
            perfect_matchings(&rest, &mut Vec::new(), &mut matchings);
        } else {
            matchings.push(rest.chunks(2).map(<[usize]>::to_vec).collect());
        }
        for mut mt in matchings {
            if !single.is_empty() {
                mt.push(single.clone());
            }
            let g = with(mt);
            if !out.contains(&g) {
                out.push(g);
            }
        }
        if odds.len() > MAX_ODD_EXHAUSTIVE + 1 {
            break;
        }
    }
    out
}

fn perfect_matchings(rest: &[usize], acc: &mut Vec<Vec<usize>>, out: &mut Vec<Vec<Vec<usize>>>) {
    let Some((&first, tail)) = rest.split_first() else {
        out.push(acc.clone());
        return;
    };
    for k in 0..tail.len() {
        let mut remaining = tail.to_vec();
        let partner = remaining.remove(k);
        acc.push(vec![first, partner]);
        perfect_matchings(&remaining, acc, out);
        acc.pop();
    }
}

/// Back from `t` to `(s, c)`, with the powers of `(1 -+ c)/2` cached.
struct Converter<'a> {
    t: VarId,
    sin_half: Poly,
    minus: Vec<Poly>,
    plus: Vec<Poly>,
    vars: &'a VarSet,
}

impl<'a> Converter<'a> {
    fn new(s: VarId, c: VarId, t: VarId, m: u32, vars: &'a VarSet) -> PolyResult<Converter<'a>> {
        let half = Rational::new(1, 2)?;
        let cp = Poly::var(c);
        // sin^2(theta/2) = (1 - c)/2, cos^2(theta/2) = (1 + c)/2.
        let h = Poly::one().checked_sub(&cp)?.checked_scale(half)?;
        let g = Poly::one().checked_add(&cp)?.checked_scale(half)?;
        let (mut minus, mut plus) = (vec![Poly::one()], vec![Poly::one()]);
        for k in 1..=m as usize {
            minus.push(minus[k - 1].checked_mul(&h)?);
            plus.push(plus[k - 1].checked_mul(&g)?);
        }
        let sin_half = Poly::var(s).checked_scale(half)?;
        Ok(Converter {
            t,
            sin_half,
            minus,
            plus,
            vars,
        })
    }

    /// `t^i / (1+t^2)^d`: `sin^i(theta/2) cos^(2d-i)(theta/2)` in `s`, `c`.
    fn basis(&self, i: u32, d: u32) -> PolyResult<Poly> {
        let (i, d) = (i as usize, d as usize);
        let get = |v: &Vec<Poly>, k: usize| v.get(k).cloned().ok_or(super::PolyError::Overflow);
        if i % 2 == 0 {
            get(&self.minus, i / 2)?.checked_mul(&get(&self.plus, d - i / 2)?)
        } else {
            let x =
                get(&self.minus, (i - 1) / 2)?.checked_mul(&get(&self.plus, d - (i + 1) / 2)?)?;
            x.checked_mul(&self.sin_half)
        }
    }

    /// Each group's product mapped back (reduced), and the leftover power `e` of
    /// `1/(1+t^2) = (1 + c)/2`; `None` if the groups need more than degree `m`.
    fn convert_groups(
        &self,
        pieces: &[(Poly, u32)],
        groups: &[Vec<usize>],
        m: u32,
    ) -> PolyResult<Option<(Vec<Poly>, u32)>> {
        let mut used = 0u32;
        let mut parts = Vec::with_capacity(groups.len());
        for g in groups {
            let mut f = Poly::one();
            let mut k = 0u32;
            for &i in g {
                f = f.checked_mul(&pieces[i].0)?;
                k += pieces[i].1;
            }
            let d = k.div_ceil(2);
            used += d;
            if used > m {
                return Ok(None);
            }
            let mut acc = Poly::zero();
            for (i, coeff) in f.coefficients_in(self.t).iter().enumerate() {
                if !coeff.is_zero() {
                    acc = acc.checked_add(&coeff.checked_mul(&self.basis(i as u32, d)?)?)?;
                }
            }
            parts.push(acc.trig_reduce(self.vars)?);
        }
        Ok(Some((parts, m - used)))
    }
}
