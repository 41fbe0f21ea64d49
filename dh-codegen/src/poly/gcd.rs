//! Multivariate GCD over the rationals: recursive content / primitive part with a primitive
//! pseudo-remainder sequence in one main variable at a time.

use super::{Monomial, Poly, PolyResult, VarId, modp};
use std::collections::BTreeSet;

/// The normalised GCD of `a` and `b` in `Q[variables]` (no trigonometric identity): coprime
/// integer coefficients and a positive leading coefficient, so equal inputs give identical
/// output. `gcd(0, 0) = 0`; the GCD with a nonzero constant is 1.
pub fn gcd(a: &Poly, b: &Poly) -> PolyResult<Poly> {
    if a.is_zero() {
        return Ok(b.primitive_part()?.1);
    }
    if b.is_zero() {
        return Ok(a.primitive_part()?.1);
    }
    if a.is_constant() || b.is_constant() {
        return Ok(Poly::one());
    }
    if a == b {
        return Ok(a.primitive_part()?.1);
    }
    // Monomial contents split off exactly: the rest of each is divisible by no variable.
    let (ma, mb) = (a.monomial_content(), b.monomial_content());
    let mg = ma.gcd(&mb);
    let a1 = a.div_monomial(&ma).unwrap_or_default();
    let b1 = b.div_monomial(&mb).unwrap_or_default();
    let g = gcd_no_monomial(&a1, &b1)?;
    Poly::term(mg, super::Rational::ONE).checked_mul(&g.primitive_part()?.1)
}

/// The GCD of polynomials that no variable divides.
fn gcd_no_monomial(a: &Poly, b: &Poly) -> PolyResult<Poly> {
    if a.is_constant() || b.is_constant() || coprime_by_images(a, b) {
        return Ok(Poly::one());
    }
    let (va, vb) = (a.variables(), b.variables());
    // A variable in only one of them: the GCD divides that one's content in it.
    if let Some(&x) = va.difference(&vb).next() {
        return gcd(&content_in(a, x)?, b);
    }
    if let Some(&x) = vb.difference(&va).next() {
        return gcd(a, &content_in(b, x)?);
    }
    let Some(x) = main_var(a, b, &va) else {
        return Ok(Poly::one());
    };
    let (ca, cb) = (content_in(a, x)?, content_in(b, x)?);
    let gc = gcd(&ca, &cb)?;
    let pa = a.div_exact(&ca)?.unwrap_or_default();
    let pb = b.div_exact(&cb)?.unwrap_or_default();
    let gp = primitive_prs(pa, pb, x)?;
    gc.checked_mul(&gp)
}

/// The common variable of lowest degree: the shortest remainder sequence.
fn main_var(a: &Poly, b: &Poly, common: &BTreeSet<VarId>) -> Option<VarId> {
    let mut best: Option<(u32, VarId)> = None;
    for &v in common {
        let d = a.degree_in(v).max(b.degree_in(v));
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, v));
        }
    }
    best.map(|b| b.1)
}

/// The content of `p` with respect to `x`: the GCD of its coefficients as a polynomial in `x`.
/// A non-constant content is a factor of `p` free of `x` (the kinematic use: in
/// `d4*s3 + c3*d5*s4`, the content in `d4` is `gcd(s3, c3*d5*s4) = 1`).
/// Normalised like [`gcd`]; `p` itself (normalised) when `x` does not occur.
pub fn content_in(p: &Poly, x: VarId) -> PolyResult<Poly> {
    let mut coeffs = p.coefficients_in(x);
    // Fewest terms first: the GCD reaches 1 soonest.
    coeffs.retain(|c| !c.is_zero());
    coeffs.sort_by_key(Poly::len);
    let mut g = Poly::zero();
    for c in &coeffs {
        g = gcd(&g, c)?;
        if g.is_one() {
            break;
        }
    }
    Ok(g)
}

/// The primitive part of `p` with respect to `x`, numerically normalised.
fn pp_in(p: &Poly, x: VarId) -> PolyResult<Poly> {
    let c = content_in(p, x)?;
    let q = p.div_exact(&c)?.unwrap_or_default();
    Ok(q.primitive_part()?.1)
}

/// GCD of two polynomials primitive in `x`, by the primitive PRS.
fn primitive_prs(mut a: Poly, mut b: Poly, x: VarId) -> PolyResult<Poly> {
    if a.degree_in(x) < b.degree_in(x) {
        core::mem::swap(&mut a, &mut b);
    }
    loop {
        if b.is_zero() {
            return pp_in(&a, x);
        }
        if b.degree_in(x) == 0 {
            // b is free of x and primitive in x, so it is a unit of Q[others][x] up to content.
            return Ok(Poly::one());
        }
        let r = pseudo_rem(&a, &b, x)?;
        a = b;
        b = if r.is_zero() { r } else { pp_in(&r, x)? };
    }
}

/// A pseudo-remainder of `a` by `b` in `x` (up to a factor that is a power of the leading
/// coefficient of `b`, which the primitive part removes anyway).
fn pseudo_rem(a: &Poly, b: &Poly, x: VarId) -> PolyResult<Poly> {
    let mut r = a.coefficients_in(x);
    let bc = b.coefficients_in(x);
    let n = bc.len() - 1;
    let lb = &bc[n];
    while r.len() > n && !r.is_empty() {
        let d = r.len() - 1;
        let lr = r[d].clone();
        // r = lb * r - lr * x^(d-n) * b
        for (k, rk) in r.iter_mut().enumerate() {
            let mut t = lb.checked_mul(rk)?;
            if k >= d - n {
                t = t.checked_sub(&lr.checked_mul(&bc[k - (d - n)])?)?;
            }
            *rk = t;
        }
        while r.last().is_some_and(Poly::is_zero) {
            r.pop();
        }
    }
    let p = Poly::from_coefficients_in(x, &r)?;
    // Keep the numbers small.
    Ok(p.primitive_part()?.1)
}

/// Whether `gcd(a, b)` is certainly 1 (false means "unknown"). For each variable `x`, images
/// in `F_p[x]` at a point where both leading coefficients in `x` survive have a GCD whose
/// degree bounds that of the true GCD; degree 0 in every variable means a constant GCD. Cheap
/// compared with a remainder sequence, and the common case when looking for contents.
pub(crate) fn coprime_by_images(a: &Poly, b: &Poly) -> bool {
    let vars: BTreeSet<VarId> = a.variables().union(&b.variables()).copied().collect();
    'vars: for &x in &vars {
        let (da, db) = (a.degree_in(x) as usize, b.degree_in(x) as usize);
        if da == 0 || db == 0 {
            continue;
        }
        for salt in 0..3 {
            let (Some(ia), Some(ib)) = (modp::image(a, x, salt), modp::image(b, x, salt)) else {
                return false;
            };
            if ia.len() != da + 1 || ib.len() != db + 1 {
                continue; // a leading coefficient vanished at this point
            }
            if modp::gcd_degree(&ia, &ib) == 0 {
                continue 'vars;
            }
            return false;
        }
        return false;
    }
    true
}

/// Whether `p` is a single monomial `m` with coefficient one.
pub(crate) fn as_monomial(p: &Poly) -> Option<&Monomial> {
    match (p.len(), p.leading_term()) {
        (1, Some((m, c))) if c.is_one() => Some(m),
        _ => None,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::{Rational, VarSet};
    use super::*;

    #[test]
    fn coprimality_by_images() {
        let mut vs = VarSet::new();
        let x = Poly::var(vs.other("x").unwrap());
        let y = Poly::var(vs.other("y").unwrap());
        let m = |a: &Poly, b: &Poly| a.checked_mul(b).unwrap();
        let ad = |a: &Poly, b: &Poly| a.checked_add(b).unwrap();
        let f = ad(&m(&x, &y), &Poly::int(1));
        let g = ad(&x, &m(&y, &y));
        assert!(coprime_by_images(&f, &g));
        assert!(!coprime_by_images(&m(&f, &g), &m(&f, &x)));
        // A common factor free of x is caught through y.
        assert!(!coprime_by_images(
            &m(&ad(&y, &Poly::int(2)), &x),
            &ad(&y, &Poly::int(2))
        ));
    }

    #[test]
    fn gcd_of_products() {
        let mut vs = VarSet::new();
        let x = Poly::var(vs.other("x").unwrap());
        let y = Poly::var(vs.other("y").unwrap());
        let z = Poly::var(vs.other("z").unwrap());
        let m = |a: &Poly, b: &Poly| a.checked_mul(b).unwrap();
        let ad = |a: &Poly, b: &Poly| a.checked_add(b).unwrap();
        let f = ad(&m(&x, &y), &ad(&z, &Poly::int(1)));
        let g1 = ad(&m(&x, &x), &m(&Poly::int(3), &y));
        let g2 = ad(&m(&y, &z), &Poly::int(-2));
        let a = m(&m(&f, &g1), &x);
        let b = m(&m(&f, &g2), &m(&x, &y))
            .checked_scale(Rational::new(-5, 7).unwrap())
            .unwrap();
        let g = gcd(&a, &b).unwrap();
        assert_eq!(g, m(&f, &x));
        assert_eq!(gcd(&g1, &g2).unwrap(), Poly::one());
        assert_eq!(
            gcd(&Poly::zero(), &b).unwrap(),
            b.primitive_part().unwrap().1
        );
        // Repeated factors.
        let a = m(&f.checked_pow(3).unwrap(), &g1);
        let b = m(&f.checked_pow(2).unwrap(), &g1.checked_pow(2).unwrap());
        assert_eq!(gcd(&a, &b).unwrap(), m(&f.checked_pow(2).unwrap(), &g1));
        // Content in a variable.
        let p = m(&g1, &ad(&z, &Poly::int(1)));
        let zv = *z.variables().iter().next().unwrap();
        assert_eq!(content_in(&p, zv).unwrap(), g1);
    }
}
