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
//! factors of `P~` are grouped (every set partition is tried for a few factors), each group is
//! mapped back, and the leftover powers of `1/(1+t^2)` become factors `(1 + c)/2`. Several
//! joints are substituted at once (one `t_j` each), because factors mixing two joints are
//! hidden through both.

use super::plain::{Search, factor_core, soft};
use super::{Poly, PolyError, PolyResult, Rational, VarId, VarSet};
use std::collections::BTreeMap;

/// Most factors of `P~` (with multiplicity) for which groupings are searched (Bell(7) = 877
/// partitions, 127 distinct groups).
const MAX_PIECES: usize = 7;
/// Largest `P~` (in terms) worth factoring.
const MAX_TERMS: usize = 3000;

/// One substituted joint.
struct Joint {
    c: VarId,
    t: VarId,
    /// The degree of the polynomial in `(s_j, c_j)`.
    m: u32,
    sin_half: Poly,
    /// Powers of `(1 - c)/2 = sin^2(theta/2)` and `(1 + c)/2 = cos^2(theta/2)`, up to `m`.
    minus: Vec<Poly>,
    plus: Vec<Poly>,
}

impl Joint {
    fn new(c: VarId, s: VarId, t: VarId, m: u32) -> PolyResult<Joint> {
        let half = Rational::new(1, 2)?;
        let cp = Poly::var(c);
        let h = Poly::one().checked_sub(&cp)?.checked_scale(half)?;
        let g = Poly::one().checked_add(&cp)?.checked_scale(half)?;
        let (mut minus, mut plus) = (vec![Poly::one()], vec![Poly::one()]);
        for k in 1..=m as usize {
            minus.push(minus[k - 1].checked_mul(&h)?);
            plus.push(plus[k - 1].checked_mul(&g)?);
        }
        let sin_half = Poly::var(s).checked_scale(half)?;
        Ok(Joint {
            c,
            t,
            m,
            sin_half,
            minus,
            plus,
        })
    }

    /// `t^i / (1+t^2)^d` in `s`, `c`: `sin^i(theta/2) cos^(2d-i)(theta/2)`, for `i <= 2d`.
    fn basis(&self, i: usize, d: usize) -> PolyResult<Poly> {
        let get = |v: &Vec<Poly>, k: Option<usize>| {
            k.and_then(|k| v.get(k)).cloned().ok_or(PolyError::Overflow)
        };
        if i.is_multiple_of(2) {
            get(&self.minus, Some(i / 2))?.checked_mul(&get(&self.plus, d.checked_sub(i / 2))?)
        } else {
            get(&self.minus, Some(i / 2))?
                .checked_mul(&get(&self.plus, d.checked_sub(i / 2 + 1))?)?
                .checked_mul(&self.sin_half)
        }
    }

    /// `F / (1+t^2)^d` with `t` eliminated.
    fn back(&self, f: &Poly, d: u32) -> PolyResult<Poly> {
        let mut acc = Poly::zero();
        for (i, coeff) in f.coefficients_in(self.t).iter().enumerate() {
            if !coeff.is_zero() {
                acc = acc.checked_add(&coeff.checked_mul(&self.basis(i, d as usize)?)?)?;
            }
        }
        Ok(acc)
    }
}

/// What the substitution found.
#[derive(Debug)]
pub(super) enum HalfAngle {
    /// `k * product(parts) == p` modulo the identity, at least two non-constant parts, each of
    /// lower degree in the substituted joints than `p`.
    Split(Rational, Vec<Poly>),
    /// `P~` is proven irreducible with no degree deficit: `p` has no non-trivial factorisation
    /// even modulo the identity (a factorisation would map to one of `P~` up to powers of
    /// `1 + t_j^2`, which would show as a deficit).
    Irreducible,
    /// Nothing found (too large, too many pieces, or a search gave up).
    Unknown,
}

/// Substitutes `t_j` for each cosine in `cosines` of degree >= 2 in `(s_j, c_j)`, factors
/// `P~` and maps the best grouping of its factors back.
pub(super) fn half_angle_split(
    p: &Poly,
    cosines: &[VarId],
    vars: &VarSet,
    search: &mut Search,
) -> PolyResult<HalfAngle> {
    let mut joints = Vec::new();
    for &c in cosines {
        let (Some(s), Some(t)) = (vars.sin_of_cos(c), vars.fresh_id(joints.len())) else {
            continue;
        };
        let m = p
            .terms()
            .map(|(mo, _)| mo.degree(s) + mo.degree(c))
            .max()
            .unwrap_or(0);
        if m >= 2 {
            joints.push((Joint::new(c, s, t, m)?, s));
        }
    }
    if joints.is_empty() || p.len() > MAX_TERMS {
        return Ok(HalfAngle::Unknown);
    }
    let mut pt = p.clone();
    for (j, s) in &joints {
        let Some(q) = soft(to_half_angle(&pt, *s, j.c, j.t, j.m))? else {
            return Ok(HalfAngle::Unknown);
        };
        if q.len() > MAX_TERMS {
            return Ok(HalfAngle::Unknown);
        }
        pt = q;
    }
    let joints: Vec<Joint> = joints.into_iter().map(|x| x.0).collect();
    let Some(ft) = soft(factor_core(&pt, search))? else {
        return Ok(HalfAngle::Unknown);
    };
    let mut pieces: Vec<Poly> = Vec::new();
    for (f, e) in &ft.factors {
        for _ in 0..*e {
            pieces.push(f.clone());
        }
    }
    let no_deficit = joints.iter().all(|j| pt.degree_in(j.t) == 2 * j.m);
    if pieces.len() == 1 && ft.proven_irreducible && no_deficit {
        return Ok(HalfAngle::Irreducible);
    }
    if pieces.is_empty() || pieces.len() > MAX_PIECES {
        return Ok(HalfAngle::Unknown);
    }
    // Each group (a bit mask of pieces): its trigonometric degrees and its image, on demand.
    let n = pieces.len();
    let mut cache: BTreeMap<usize, Option<(Vec<u32>, Poly)>> = BTreeMap::new();
    let mut best: Option<(usize, usize, Vec<usize>, Vec<u32>)> = None;
    for partition in set_partitions(n) {
        let mut used = vec![0u32; joints.len()];
        let mut cost = 0usize;
        let mut valid = true;
        for &mask in &partition {
            if let std::collections::btree_map::Entry::Vacant(e) = cache.entry(mask) {
                e.insert(soft(convert_group(&pieces, mask, &joints, vars))?);
            }
            let Some(Some((ds, poly))) = cache.get(&mask) else {
                valid = false;
                break;
            };
            for (u, d) in used.iter_mut().zip(ds) {
                *u += d;
            }
            cost += poly.len();
        }
        if !valid || used.iter().zip(&joints).any(|(u, j)| *u > j.m) {
            continue;
        }
        let leftover: Vec<u32> = used.iter().zip(&joints).map(|(u, j)| j.m - u).collect();
        let e_total: usize = leftover.iter().map(|&e| e as usize).sum();
        let nonconst = partition
            .iter()
            .filter(|m| {
                cache
                    .get(m)
                    .is_some_and(|x| x.as_ref().is_some_and(|x| !x.1.is_constant()))
            })
            .count()
            + e_total;
        if nonconst < 2 {
            continue;
        }
        cost += 2 * e_total;
        let groups = partition.len() + e_total;
        let better = best
            .as_ref()
            .is_none_or(|(bc, bg, _, _)| cost < *bc || (cost == *bc && groups > *bg));
        if better {
            best = Some((cost, groups, partition, leftover));
        }
    }
    let Some((_, _, partition, leftover)) = best else {
        return Ok(HalfAngle::Unknown);
    };
    // p = k * prod(groups) * prod_j ((1 + c_j)/2)^e_j.
    let e_total: u32 = leftover.iter().sum();
    let mut k = ft
        .constant
        .checked_mul(Rational::new(1, 2)?.checked_pow(e_total)?)?;
    let mut out = Vec::new();
    for mask in &partition {
        if let Some(Some((_, q))) = cache.get(mask) {
            match q.constant_value() {
                Some(v) => k = k.checked_mul(v)?,
                None => out.push(q.clone()),
            }
        }
    }
    for (j, &e) in joints.iter().zip(&leftover) {
        let one_plus_c = Poly::var(j.c).checked_add(&Poly::one())?;
        out.extend((0..e).map(|_| one_plus_c.clone()));
    }
    // Safety net: the product must give back p.
    let mut prod = Poly::constant(k);
    for q in &out {
        prod = prod.checked_mul(q)?.trig_reduce(vars)?;
    }
    if !prod.trig_eq(p, vars)? {
        return Ok(HalfAngle::Unknown);
    }
    Ok(HalfAngle::Split(k, out))
}

/// The product of the pieces in `mask`, its degree `d_j = ceil(deg_tj / 2)` per joint, and its
/// image `F / prod (1+t_j^2)^d_j` in the sines and cosines (reduced).
fn convert_group(
    pieces: &[Poly],
    mask: usize,
    joints: &[Joint],
    vars: &VarSet,
) -> PolyResult<(Vec<u32>, Poly)> {
    let mut f = Poly::one();
    for (i, piece) in pieces.iter().enumerate() {
        if mask & (1 << i) != 0 {
            f = f.checked_mul(piece)?;
        }
    }
    let mut ds = Vec::with_capacity(joints.len());
    for j in joints {
        let d = f.degree_in(j.t).div_ceil(2);
        ds.push(d);
        if d > j.m {
            return Err(PolyError::Overflow);
        }
        f = j.back(&f, d)?;
    }
    Ok((ds, f.trig_reduce(vars)?))
}

/// All set partitions of `0..n` as lists of bit masks (restricted growth strings).
fn set_partitions(n: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut labels = vec![0usize; n];
    fn rec(i: usize, max: usize, labels: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if i == labels.len() {
            let mut masks = vec![0usize; max + 1];
            for (k, &l) in labels.iter().enumerate() {
                masks[l] |= 1 << k;
            }
            out.push(masks);
            return;
        }
        for l in 0..=max + 1 {
            if i == 0 && l > 0 {
                break;
            }
            labels[i] = l;
            rec(i + 1, if i == 0 { 0 } else { max.max(l) }, labels, out);
        }
    }
    if n > 0 {
        rec(0, 0, &mut labels, &mut out);
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partitions_are_counted_by_bell_numbers() {
        let bell = [1, 1, 2, 5, 15, 52, 203, 877];
        for (n, &b) in bell.iter().enumerate().skip(1) {
            let ps = set_partitions(n);
            assert_eq!(ps.len(), b);
            for p in &ps {
                assert_eq!(p.iter().fold(0, |a, m| a | m), (1 << n) - 1);
                assert_eq!(
                    p.iter().map(|m: &usize| m.count_ones()).sum::<u32>(),
                    n as u32
                );
            }
        }
    }
}
