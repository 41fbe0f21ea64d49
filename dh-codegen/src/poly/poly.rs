//! Sparse multivariate polynomials with rational coefficients.

use super::{Monomial, PolyError, PolyResult, Rational, VarId, VarSet};
use core::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

/// A polynomial: a map from [`Monomial`] to nonzero [`Rational`] coefficient.
///
/// Terms are kept in the graded-lex monomial order of [`Monomial`], so every traversal is
/// deterministic. Arithmetic is checked: anything that could overflow returns
/// [`PolyError::Overflow`]. Negation is infallible.
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Poly {
    terms: BTreeMap<Monomial, Rational>,
}

fn add_term(map: &mut BTreeMap<Monomial, Rational>, m: Monomial, c: Rational) -> PolyResult<()> {
    if c.is_zero() {
        return Ok(());
    }
    match map.entry(m) {
        std::collections::btree_map::Entry::Vacant(e) => {
            e.insert(c);
        }
        std::collections::btree_map::Entry::Occupied(mut e) => {
            let s = e.get().checked_add(c)?;
            if s.is_zero() {
                e.remove();
            } else {
                *e.get_mut() = s;
            }
        }
    }
    Ok(())
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The constant one.
    pub fn one() -> Poly {
        Poly::constant(Rational::ONE)
    }

    /// A constant.
    pub fn constant(c: Rational) -> Poly {
        Poly::term(Monomial::one(), c)
    }

    /// An integer constant.
    pub fn int(n: i64) -> Poly {
        Poly::constant(Rational::int(n))
    }

    /// A variable.
    pub fn var(v: VarId) -> Poly {
        Poly::term(Monomial::var(v), Rational::ONE)
    }

    /// A single term `c * m`.
    pub fn term(m: Monomial, c: Rational) -> Poly {
        let mut terms = BTreeMap::new();
        if !c.is_zero() {
            terms.insert(m, c);
        }
        Poly { terms }
    }

    /// The sum of terms given in any order (equal monomials are added).
    pub fn from_terms(terms: impl IntoIterator<Item = (Monomial, Rational)>) -> PolyResult<Poly> {
        let mut map = BTreeMap::new();
        for (m, c) in terms {
            add_term(&mut map, m, c)?;
        }
        Ok(Poly { terms: map })
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether this is the constant one.
    pub fn is_one(&self) -> bool {
        self.constant_value() == Some(Rational::ONE)
    }

    /// Whether no variable occurs (zero included).
    pub fn is_constant(&self) -> bool {
        self.terms.keys().all(Monomial::is_one)
    }

    /// The value, if constant (zero gives `Some(0)`).
    pub fn constant_value(&self) -> Option<Rational> {
        match self.terms.len() {
            0 => Some(Rational::ZERO),
            1 => self.terms.get(&Monomial::one()).copied(),
            _ => None,
        }
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether there are no terms (same as [`Poly::is_zero`]).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The terms in *descending* monomial order (leading term first), coefficients nonzero.
    /// This is the order of [`Poly::display`], and the one to lower into expression trees.
    pub fn terms(&self) -> impl DoubleEndedIterator<Item = (&Monomial, Rational)> + '_ {
        self.terms.iter().rev().map(|(m, c)| (m, *c))
    }

    /// The coefficient of a monomial (zero if absent).
    pub fn coeff(&self, m: &Monomial) -> Rational {
        self.terms.get(m).copied().unwrap_or(Rational::ZERO)
    }

    /// The greatest term under the monomial order.
    pub fn leading_term(&self) -> Option<(&Monomial, Rational)> {
        self.terms.iter().next_back().map(|(m, c)| (m, *c))
    }

    /// The coefficient of the leading term (zero for the zero polynomial).
    pub fn leading_coeff(&self) -> Rational {
        self.leading_term().map_or(Rational::ZERO, |t| t.1)
    }

    /// The variables that occur, in id order.
    pub fn variables(&self) -> BTreeSet<VarId> {
        self.terms
            .keys()
            .flat_map(|m| m.exponents().map(|p| p.0))
            .collect()
    }

    /// The highest power of `v` (0 if absent or zero polynomial).
    pub fn degree_in(&self, v: VarId) -> u32 {
        self.terms.keys().map(|m| m.degree(v)).max().unwrap_or(0)
    }

    /// The highest total degree of a term (0 for constants and zero).
    pub fn total_degree(&self) -> u32 {
        // The last key has the highest total degree in graded order.
        self.terms
            .keys()
            .next_back()
            .map_or(0, Monomial::total_degree)
    }

    /// `self + rhs`.
    pub fn checked_add(&self, rhs: &Poly) -> PolyResult<Poly> {
        let (big, small) = if self.len() >= rhs.len() {
            (self, rhs)
        } else {
            (rhs, self)
        };
        let mut terms = big.terms.clone();
        for (m, c) in &small.terms {
            add_term(&mut terms, m.clone(), *c)?;
        }
        Ok(Poly { terms })
    }

    /// `self - rhs`.
    pub fn checked_sub(&self, rhs: &Poly) -> PolyResult<Poly> {
        let mut terms = self.terms.clone();
        for (m, c) in &rhs.terms {
            add_term(&mut terms, m.clone(), -*c)?;
        }
        Ok(Poly { terms })
    }

    /// `self * rhs`.
    pub fn checked_mul(&self, rhs: &Poly) -> PolyResult<Poly> {
        let mut terms = BTreeMap::new();
        for (ma, ca) in &self.terms {
            for (mb, cb) in &rhs.terms {
                add_term(&mut terms, ma.checked_mul(mb)?, ca.checked_mul(*cb)?)?;
            }
        }
        Ok(Poly { terms })
    }

    /// `self^e` by repeated squaring (`p^0 = 1`, also for zero).
    pub fn checked_pow(&self, mut e: u32) -> PolyResult<Poly> {
        let mut acc = Poly::one();
        let mut base = self.clone();
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.checked_mul(&base)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.checked_mul(&base)?;
            }
        }
        Ok(acc)
    }

    /// `c * self`.
    pub fn checked_scale(&self, c: Rational) -> PolyResult<Poly> {
        if c.is_zero() {
            return Ok(Poly::zero());
        }
        let mut terms = BTreeMap::new();
        for (m, x) in &self.terms {
            terms.insert(m.clone(), x.checked_mul(c)?);
        }
        Ok(Poly { terms })
    }

    /// `c * m * self`.
    pub fn checked_mul_term(&self, m: &Monomial, c: Rational) -> PolyResult<Poly> {
        if c.is_zero() {
            return Ok(Poly::zero());
        }
        let mut terms = BTreeMap::new();
        for (mm, x) in &self.terms {
            terms.insert(mm.checked_mul(m)?, x.checked_mul(c)?);
        }
        Ok(Poly { terms })
    }

    /// `self / m` when `m` divides every term.
    pub fn div_monomial(&self, m: &Monomial) -> Option<Poly> {
        let mut terms = BTreeMap::new();
        for (mm, c) in &self.terms {
            terms.insert(mm.checked_div(m)?, *c);
        }
        Some(Poly { terms })
    }

    /// The value at `value(v)` for each variable `v`.
    pub fn eval_with(&self, mut value: impl FnMut(VarId) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| c.to_f64() * m.eval_with(&mut value))
            .sum()
    }

    /// The value with `values[v.index()]` for each variable; `None` if the slice is too short.
    pub fn eval(&self, values: &[f64]) -> Option<f64> {
        let mut missing = false;
        let r = self.eval_with(|v| {
            values.get(v.index()).copied().unwrap_or_else(|| {
                missing = true;
                0.0
            })
        });
        if missing { None } else { Some(r) }
    }

    /// Sum of the absolute values of the terms at a point: the scale against which a
    /// floating-point evaluation of `self` should be judged (cancellation makes the value
    /// itself a poor reference).
    pub fn eval_abs_with(&self, mut value: impl FnMut(VarId) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| (c.to_f64() * m.eval_with(&mut value)).abs())
            .sum()
    }

    /// The canonical normal form modulo `s_j^2 + c_j^2 = 1` for every joint of `vars`: each
    /// `c_j^e` with `e >= 2` becomes `c_j^(e mod 2) (1 - s_j^2)^(e div 2)`. The result has
    /// degree at most 1 in every cosine, and such representatives are unique (the relations
    /// are monic in distinct `c_j`), so two trigonometric polynomials are equal as functions
    /// of the angles exactly when their normal forms are equal.
    pub fn trig_reduce(&self, vars: &VarSet) -> PolyResult<Poly> {
        let mut out = BTreeMap::new();
        let mut cache: BTreeMap<(VarId, u32), Poly> = BTreeMap::new();
        for (m, c) in &self.terms {
            let mut base = m.clone();
            let mut extra: Vec<(VarId, u32)> = Vec::new();
            for (v, e) in m.exponents() {
                if e >= 2
                    && let Some(s) = vars.sin_of_cos(v)
                {
                    base = base.with_exponent(v, e % 2);
                    extra.push((s, e / 2));
                }
            }
            if extra.is_empty() {
                add_term(&mut out, m.clone(), *c)?;
                continue;
            }
            let mut t = Poly::term(base, *c);
            for key in extra {
                let f = match cache.entry(key) {
                    std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::btree_map::Entry::Vacant(e) => {
                        let one_minus_s2 =
                            Poly::one().checked_sub(&Poly::var(key.0).checked_pow(2)?)?;
                        e.insert(one_minus_s2.checked_pow(key.1)?)
                    }
                };
                t = t.checked_mul(f)?;
            }
            for (mm, cc) in t.terms {
                add_term(&mut out, mm, cc)?;
            }
        }
        Ok(Poly { terms: out })
    }

    /// Equality as functions of the angles (after [`Poly::trig_reduce`] of both).
    pub fn trig_eq(&self, other: &Poly, vars: &VarSet) -> PolyResult<bool> {
        Ok(self.checked_sub(other)?.trig_reduce(vars)?.is_zero())
    }

    /// The largest monomial dividing every term (one for the zero polynomial).
    pub fn monomial_content(&self) -> Monomial {
        let mut it = self.terms.keys();
        let Some(first) = it.next() else {
            return Monomial::one();
        };
        let mut g = first.clone();
        for m in it {
            if g.is_one() {
                break;
            }
            g = g.gcd(m);
        }
        g
    }

    /// The positive GCD of the coefficients (`gcd(numerators) / lcm(denominators)`), so
    /// dividing by it leaves coprime integers. Zero for the zero polynomial.
    pub fn numeric_content(&self) -> PolyResult<Rational> {
        let mut g = Rational::ZERO;
        for c in self.terms.values() {
            g = g.gcd(*c)?;
        }
        Ok(g)
    }

    /// `(k, p)` with `self = k * p`, `p` having coprime integer coefficients and a positive
    /// leading coefficient: the canonical representative up to a constant factor.
    /// The zero polynomial gives `(0, 0)`, a nonzero constant `(c, 1)`.
    pub fn primitive_part(&self) -> PolyResult<(Rational, Poly)> {
        if self.is_zero() {
            return Ok((Rational::ZERO, Poly::zero()));
        }
        let mut k = self.numeric_content()?;
        if self.leading_coeff().is_negative() {
            k = -k;
        }
        if k.is_one() {
            return Ok((k, self.clone()));
        }
        let inv = k.checked_recip()?;
        Ok((k, self.checked_scale(inv)?))
    }

    /// Division with remainder by `d` under the monomial order: `self = q*d + r` where no term
    /// of `r` is divisible by the leading monomial of `d`. With a single divisor the remainder
    /// is unique, and zero exactly when `d` divides `self`.
    pub fn div_rem(&self, d: &Poly) -> PolyResult<(Poly, Poly)> {
        self.divide(d, false).map(|o| o.unwrap_or_default())
    }

    /// `Some(self / d)` when `d` divides `self` exactly, `None` otherwise (stopping at the
    /// first term that cannot be cancelled). Errors on a zero divisor or overflow.
    pub fn div_exact(&self, d: &Poly) -> PolyResult<Option<Poly>> {
        if d.is_zero() {
            return Err(PolyError::DivisionByZero);
        }
        if self.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        // Cheap necessary conditions: degrees per variable and the leading monomial.
        for v in d.variables() {
            if d.degree_in(v) > self.degree_in(v) {
                return Ok(None);
            }
        }
        if d.len() == 1
            && let Some((m, c)) = d.leading_term()
        {
            let Some(q) = self.div_monomial(m) else {
                return Ok(None);
            };
            return Ok(Some(q.checked_scale(c.checked_recip()?)?));
        }
        Ok(self.divide(d, true)?.map(|(q, _)| q))
    }

    fn divide(&self, d: &Poly, exact: bool) -> PolyResult<Option<(Poly, Poly)>> {
        let Some((lm, lc)) = d.leading_term() else {
            return Err(PolyError::DivisionByZero);
        };
        let (lm, inv) = (lm.clone(), lc.checked_recip()?);
        let mut p = self.terms.clone();
        let mut q = BTreeMap::new();
        let mut r = BTreeMap::new();
        while let Some((m, c)) = p.pop_last() {
            match m.checked_div(&lm) {
                Some(mq) => {
                    let cq = c.checked_mul(inv)?;
                    // Subtract cq*mq*d; its leading term cancels (m, c), already popped.
                    for (md, cd) in d.terms.iter().rev().skip(1) {
                        add_term(&mut p, md.checked_mul(&mq)?, -cd.checked_mul(cq)?)?;
                    }
                    q.insert(mq, cq);
                }
                None if exact => return Ok(None),
                None => {
                    r.insert(m, c);
                }
            }
        }
        Ok(Some((Poly { terms: q }, Poly { terms: r })))
    }

    /// The coefficients of `self` viewed as a polynomial in `v` (index = power of `v`), each
    /// free of `v`. Empty for the zero polynomial.
    pub fn coefficients_in(&self, v: VarId) -> Vec<Poly> {
        let n = self.degree_in(v) as usize;
        let mut out = vec![Poly::zero(); if self.is_zero() { 0 } else { n + 1 }];
        for (m, c) in &self.terms {
            let e = m.degree(v);
            out[e as usize].terms.insert(m.with_exponent(v, 0), *c);
        }
        out
    }

    /// `sum_k coeffs[k] * v^k` (the inverse of [`Poly::coefficients_in`]).
    pub fn from_coefficients_in(v: VarId, coeffs: &[Poly]) -> PolyResult<Poly> {
        let mut terms = BTreeMap::new();
        for (k, p) in coeffs.iter().enumerate() {
            let vk = Monomial::var_pow(v, u32::try_from(k).map_err(|_| PolyError::Overflow)?);
            for (m, c) in &p.terms {
                add_term(&mut terms, m.checked_mul(&vk)?, *c)?;
            }
        }
        Ok(Poly { terms })
    }

    /// `self` with `v` replaced by `q` (Horner in `v`).
    pub fn substitute(&self, v: VarId, q: &Poly) -> PolyResult<Poly> {
        let coeffs = self.coefficients_in(v);
        let mut acc = Poly::zero();
        for c in coeffs.iter().rev() {
            acc = acc.checked_mul(q)?.checked_add(c)?;
        }
        Ok(acc)
    }

    /// The partial derivative with respect to `v`.
    pub fn derivative(&self, v: VarId) -> PolyResult<Poly> {
        let mut terms = BTreeMap::new();
        for (m, c) in &self.terms {
            let e = m.degree(v);
            if e > 0 {
                let k = c.checked_mul(Rational::int(e as i64))?;
                add_term(&mut terms, m.with_exponent(v, e - 1), k)?;
            }
        }
        Ok(Poly { terms })
    }
}

impl core::ops::Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly {
            terms: self.terms.iter().map(|(m, c)| (m.clone(), -*c)).collect(),
        }
    }
}

impl core::ops::Neg for Poly {
    type Output = Poly;
    fn neg(mut self) -> Poly {
        for c in self.terms.values_mut() {
            *c = -*c;
        }
        self
    }
}

impl From<VarId> for Poly {
    fn from(v: VarId) -> Poly {
        Poly::var(v)
    }
}

impl From<Rational> for Poly {
    fn from(c: Rational) -> Poly {
        Poly::constant(c)
    }
}

/// A total order for sorting (smaller total degree first, then fewer terms, then terms
/// compared from the leading one); it has no algebraic meaning.
impl Ord for Poly {
    fn cmp(&self, other: &Poly) -> Ordering {
        self.total_degree()
            .cmp(&other.total_degree())
            .then(self.len().cmp(&other.len()))
            .then_with(|| self.terms().cmp(other.terms()))
    }
}

impl PartialOrd for Poly {
    fn partial_cmp(&self, other: &Poly) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    struct Ctx {
        vs: VarSet,
    }

    impl Ctx {
        fn new() -> Ctx {
            Ctx { vs: VarSet::new() }
        }
        fn v(&mut self, name: &str) -> Poly {
            let id = if let Some(j) = name.strip_prefix('s').and_then(|j| j.parse().ok()) {
                self.vs.sin(j).unwrap()
            } else if let Some(j) = name.strip_prefix('c').and_then(|j| j.parse().ok()) {
                self.vs.cos(j).unwrap()
            } else {
                self.vs.other(name).unwrap()
            };
            Poly::var(id)
        }
    }

    fn add(a: &Poly, b: &Poly) -> Poly {
        a.checked_add(b).unwrap()
    }
    fn sub(a: &Poly, b: &Poly) -> Poly {
        a.checked_sub(b).unwrap()
    }
    fn mul(a: &Poly, b: &Poly) -> Poly {
        a.checked_mul(b).unwrap()
    }

    #[test]
    fn ring_identities() {
        let mut cx = Ctx::new();
        let (x, y, z) = (cx.v("x"), cx.v("y"), cx.v("z"));
        let a = add(&mul(&x, &y), &Poly::int(3));
        let b = sub(&z, &mul(&x, &x));
        let c = add(&y, &Poly::constant(Rational::new(1, 2).unwrap()));
        assert_eq!(add(&a, &b), add(&b, &a));
        assert_eq!(mul(&a, &b), mul(&b, &a));
        assert_eq!(mul(&a, &add(&b, &c)), add(&mul(&a, &b), &mul(&a, &c)));
        assert_eq!(mul(&mul(&a, &b), &c), mul(&a, &mul(&b, &c)));
        assert!(sub(&a, &a).is_zero());
        assert_eq!(add(&a, &-&a), Poly::zero());
        assert_eq!(a.checked_pow(3).unwrap(), mul(&a, &mul(&a, &a)));
        assert_eq!(a.checked_pow(0).unwrap(), Poly::one());
        assert_eq!(a.checked_scale(Rational::int(2)).unwrap(), add(&a, &a));
        // (x + y)^2 = x^2 + 2xy + y^2
        let s = add(&x, &y).checked_pow(2).unwrap();
        assert_eq!(
            s,
            add(
                &add(&mul(&x, &x), &mul(&Poly::int(2), &mul(&x, &y))),
                &mul(&y, &y)
            )
        );
        assert_eq!(s.len(), 3);
        assert_eq!(s.degree_in(x.variables().into_iter().next().unwrap()), 2);
        assert_eq!(s.total_degree(), 2);
    }

    #[test]
    fn evaluation_and_substitution() {
        let mut cx = Ctx::new();
        let (x, y) = (cx.v("x"), cx.v("y"));
        let xv = *x.variables().iter().next().unwrap();
        let p = add(&mul(&x, &mul(&x, &y)), &sub(&y, &Poly::int(2)));
        assert_eq!(p.eval(&[3.0, 0.5]), Some(9.0 * 0.5 + 0.5 - 2.0));
        assert_eq!(p.eval(&[3.0]), None);
        let q = p.substitute(xv, &add(&y, &Poly::one())).unwrap();
        let expect = add(
            &mul(&add(&y, &Poly::one()).checked_pow(2).unwrap(), &y),
            &sub(&y, &Poly::int(2)),
        );
        assert_eq!(q, expect);
        let d = p.derivative(xv).unwrap();
        assert_eq!(d, mul(&Poly::int(2), &mul(&x, &y)));
        let cs = p.coefficients_in(xv);
        assert_eq!(cs.len(), 3);
        assert_eq!(Poly::from_coefficients_in(xv, &cs).unwrap(), p);
    }

    #[test]
    fn trig_reduce_is_canonical() {
        let mut cx = Ctx::new();
        let (s1, c1, s2, c2) = (cx.v("s1"), cx.v("c1"), cx.v("s2"), cx.v("c2"));
        let vs = cx.vs.clone();
        let one = add(&mul(&s1, &s1), &mul(&c1, &c1))
            .trig_reduce(&vs)
            .unwrap();
        assert_eq!(one, Poly::one());
        // sin^2(t1 + t2) + cos^2(t1 + t2) = 1
        let sin12 = add(&mul(&c1, &s2), &mul(&s1, &c2));
        let cos12 = sub(&mul(&c1, &c2), &mul(&s1, &s2));
        let e = add(
            &sin12.checked_pow(2).unwrap(),
            &cos12.checked_pow(2).unwrap(),
        );
        assert_eq!(e.trig_reduce(&vs).unwrap(), Poly::one());
        // c^4 = (1 - s^2)^2, and c^3 = c (1 - s^2)
        let c4 = c1.checked_pow(4).unwrap().trig_reduce(&vs).unwrap();
        assert_eq!(
            c4,
            sub(&Poly::one(), &mul(&s1, &s1)).checked_pow(2).unwrap()
        );
        let c3 = c1.checked_pow(3).unwrap().trig_reduce(&vs).unwrap();
        assert_eq!(c3, mul(&c1, &sub(&Poly::one(), &mul(&s1, &s1))));
        assert!(
            c3.trig_eq(&sub(&c1, &mul(&c1, &mul(&s1, &s1))), &vs)
                .unwrap()
        );
        // Double angle: cos(2t) two ways.
        let a = sub(&mul(&c1, &c1), &mul(&s1, &s1));
        let b = sub(&mul(&Poly::int(2), &mul(&c1, &c1)), &Poly::one());
        assert!(a.trig_eq(&b, &vs).unwrap());
        assert!(!a.trig_eq(&c1, &vs).unwrap());
        // Idempotent, and the result is of degree <= 1 in each cosine.
        let big = mul(&e, &add(&c1, &c2).checked_pow(5).unwrap());
        let r = big.trig_reduce(&vs).unwrap();
        assert_eq!(r.trig_reduce(&vs).unwrap(), r);
        for cv in [&c1, &c2] {
            assert!(r.degree_in(*cv.variables().iter().next().unwrap()) <= 1);
        }
        // Numerically equal at an angle.
        let (t1, t2) = (0.37f64, -1.21f64);
        let vals = [t1.sin(), t1.cos(), t2.sin(), t2.cos()];
        let (x, y) = (big.eval(&vals).unwrap(), r.eval(&vals).unwrap());
        assert!((x - y).abs() < 1e-12 * big.eval_abs_with(|v| vals[v.index()]));
    }

    #[test]
    fn division_round_trips() {
        let mut cx = Ctx::new();
        let (x, y, z) = (cx.v("x"), cx.v("y"), cx.v("z"));
        let a = add(&mul(&x, &y), &sub(&z, &Poly::int(3)));
        let b = add(
            &mul(&x, &x),
            &mul(&Poly::constant(Rational::new(-2, 3).unwrap()), &mul(&y, &z)),
        );
        let p = mul(&a, &b);
        assert_eq!(p.div_exact(&a).unwrap(), Some(b.clone()));
        assert_eq!(p.div_exact(&b).unwrap(), Some(a.clone()));
        assert_eq!(p.div_exact(&add(&a, &Poly::one())).unwrap(), None);
        assert_eq!(p.div_exact(&x).unwrap(), None);
        assert_eq!(mul(&p, &x).div_exact(&x).unwrap(), Some(p.clone()));
        assert_eq!(p.div_exact(&Poly::zero()), Err(PolyError::DivisionByZero));
        // Division with remainder: p + r = q*b + r with r reduced.
        let r0 = add(&y, &Poly::int(7));
        let (q, r) = add(&p, &r0).div_rem(&b).unwrap();
        assert_eq!(add(&mul(&q, &b), &r), add(&p, &r0));
        assert_eq!(q, a);
        assert_eq!(r, r0);
    }

    #[test]
    fn contents() {
        let mut cx = Ctx::new();
        let (x, y) = (cx.v("x"), cx.v("y"));
        let p = mul(
            &mul(&x, &mul(&x, &y)),
            &add(&mul(&Poly::int(-6), &x), &Poly::int(4)),
        );
        let mc = p.monomial_content();
        assert_eq!(Poly::term(mc, Rational::ONE), mul(&x, &mul(&x, &y)));
        assert_eq!(p.numeric_content().unwrap(), Rational::int(2));
        let (k, pp) = p.primitive_part().unwrap();
        assert_eq!(k, Rational::int(-2));
        assert!(pp.leading_coeff() > Rational::ZERO);
        let half = p.checked_scale(Rational::new(1, 6).unwrap()).unwrap();
        assert_eq!(
            half.numeric_content().unwrap(),
            Rational::new(1, 3).unwrap()
        );
    }

    #[test]
    fn overflow_is_an_error() {
        let mut cx = Ctx::new();
        let x = cx.v("x");
        let huge = Poly::constant(Rational::from_i128(1i128 << 100).unwrap());
        let p = add(&x, &huge);
        assert_eq!(p.checked_mul(&p), Err(PolyError::Overflow));
        assert_eq!(huge.checked_pow(2), Err(PolyError::Overflow));
        assert_eq!(
            x.checked_pow(u32::MAX).and_then(|q| q.checked_mul(&x)),
            Err(PolyError::Overflow)
        );
        let max = Poly::constant(Rational::from_i128(i128::MAX).unwrap());
        assert_eq!(max.checked_add(&Poly::one()), Err(PolyError::Overflow));
        assert_eq!(max.checked_sub(&-&Poly::one()), Err(PolyError::Overflow));
    }
}
