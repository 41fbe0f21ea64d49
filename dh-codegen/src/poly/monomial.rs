//! Power products of variables and the monomial order.

use super::{PolyError, PolyResult, VarId};
use core::cmp::Ordering;

/// A power product `x1^e1 * x2^e2 * ...` with positive exponents, stored sorted by [`VarId`].
///
/// The order ([`Ord`]) is *graded lexicographic*: higher total degree is greater; on equal
/// degree, the first variable (lowest id) where the exponents differ decides, the larger
/// exponent being greater. It is a monomial order (compatible with multiplication), which
/// division with remainder and "positive leading coefficient" normalisation rely on.
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Monomial {
    degree: u32,
    exps: Vec<(VarId, u32)>,
}

impl Monomial {
    /// The empty product (the monomial of constants).
    pub fn one() -> Monomial {
        Monomial::default()
    }

    /// A single variable.
    pub fn var(v: VarId) -> Monomial {
        Monomial {
            degree: 1,
            exps: vec![(v, 1)],
        }
    }

    /// `v^e` (the unit monomial for `e = 0`).
    pub fn var_pow(v: VarId, e: u32) -> Monomial {
        if e == 0 {
            Monomial::one()
        } else {
            Monomial {
                degree: e,
                exps: vec![(v, e)],
            }
        }
    }

    /// From `(variable, exponent)` pairs in any order; repeated variables add up, zero
    /// exponents are dropped.
    pub fn from_pairs(pairs: impl IntoIterator<Item = (VarId, u32)>) -> PolyResult<Monomial> {
        let mut v: Vec<(VarId, u32)> = pairs.into_iter().filter(|p| p.1 > 0).collect();
        v.sort_by_key(|p| p.0);
        let mut exps: Vec<(VarId, u32)> = Vec::with_capacity(v.len());
        for (var, e) in v {
            match exps.last_mut() {
                Some(last) if last.0 == var => {
                    last.1 = last.1.checked_add(e).ok_or(PolyError::Overflow)?;
                }
                _ => exps.push((var, e)),
            }
        }
        Monomial::from_sorted(exps)
    }

    fn from_sorted(exps: Vec<(VarId, u32)>) -> PolyResult<Monomial> {
        let mut degree: u32 = 0;
        for &(_, e) in &exps {
            degree = degree.checked_add(e).ok_or(PolyError::Overflow)?;
        }
        Ok(Monomial { degree, exps })
    }

    /// Whether this is the unit monomial.
    pub fn is_one(&self) -> bool {
        self.exps.is_empty()
    }

    /// The total degree.
    pub fn total_degree(&self) -> u32 {
        self.degree
    }

    /// The exponent of `v` (0 if absent).
    pub fn degree(&self, v: VarId) -> u32 {
        match self.exps.binary_search_by_key(&v, |p| p.0) {
            Ok(i) => self.exps[i].1,
            Err(_) => 0,
        }
    }

    /// The `(variable, exponent)` pairs in increasing [`VarId`] order, exponents positive.
    pub fn exponents(&self) -> impl ExactSizeIterator<Item = (VarId, u32)> + '_ {
        self.exps.iter().copied()
    }

    /// The number of distinct variables.
    pub fn num_vars(&self) -> usize {
        self.exps.len()
    }

    /// The product, or an overflow error if an exponent exceeds `u32`.
    pub fn checked_mul(&self, rhs: &Monomial) -> PolyResult<Monomial> {
        let (a, b) = (&self.exps, &rhs.exps);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    let e = a[i].1.checked_add(b[j].1).ok_or(PolyError::Overflow)?;
                    out.push((a[i].0, e));
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        let degree = self
            .degree
            .checked_add(rhs.degree)
            .ok_or(PolyError::Overflow)?;
        Ok(Monomial { degree, exps: out })
    }

    /// `self^e`, or an overflow error.
    pub fn checked_pow(&self, e: u32) -> PolyResult<Monomial> {
        if e == 0 {
            return Ok(Monomial::one());
        }
        let mut exps = Vec::with_capacity(self.exps.len());
        for &(v, x) in &self.exps {
            exps.push((v, x.checked_mul(e).ok_or(PolyError::Overflow)?));
        }
        Monomial::from_sorted(exps)
    }

    /// Whether `self` divides `other`.
    pub fn divides(&self, other: &Monomial) -> bool {
        if self.degree > other.degree {
            return false;
        }
        let mut j = 0;
        for &(v, e) in &self.exps {
            while j < other.exps.len() && other.exps[j].0 < v {
                j += 1;
            }
            if j == other.exps.len() || other.exps[j].0 != v || other.exps[j].1 < e {
                return false;
            }
        }
        true
    }

    /// `self / d` when `d` divides `self`.
    pub fn checked_div(&self, d: &Monomial) -> Option<Monomial> {
        if !d.divides(self) {
            return None;
        }
        let mut out = Vec::with_capacity(self.exps.len());
        let mut j = 0;
        for &(v, e) in &self.exps {
            let mut sub = 0;
            if j < d.exps.len() && d.exps[j].0 == v {
                sub = d.exps[j].1;
                j += 1;
            }
            if e > sub {
                out.push((v, e - sub));
            }
        }
        Some(Monomial {
            degree: self.degree - d.degree,
            exps: out,
        })
    }

    /// The largest monomial dividing both (minimum exponents).
    pub fn gcd(&self, other: &Monomial) -> Monomial {
        let mut out = Vec::new();
        let mut degree = 0;
        let mut j = 0;
        for &(v, e) in &self.exps {
            while j < other.exps.len() && other.exps[j].0 < v {
                j += 1;
            }
            if j < other.exps.len() && other.exps[j].0 == v {
                let m = e.min(other.exps[j].1);
                out.push((v, m));
                degree += m;
            }
        }
        Monomial { degree, exps: out }
    }

    /// The monomial with `v`'s exponent set to `e` (removed when `e = 0`); only used to lower
    /// an exponent, so the degree cannot overflow.
    pub(crate) fn with_exponent(&self, v: VarId, e: u32) -> Monomial {
        let mut exps = self.exps.clone();
        match exps.binary_search_by_key(&v, |p| p.0) {
            Ok(i) if e == 0 => {
                exps.remove(i);
            }
            Ok(i) => exps[i].1 = e,
            Err(_) if e == 0 => {}
            Err(i) => exps.insert(i, (v, e)),
        }
        let degree = exps.iter().map(|p| p.1).sum();
        Monomial { degree, exps }
    }

    /// Evaluate at values given per variable.
    pub fn eval_with(&self, mut value: impl FnMut(VarId) -> f64) -> f64 {
        let mut acc = 1.0;
        for &(v, e) in &self.exps {
            acc *= powu(value(v), e);
        }
        acc
    }
}

pub(crate) fn powu(x: f64, e: u32) -> f64 {
    match i32::try_from(e) {
        Ok(e) => x.powi(e),
        Err(_) => x.powf(e as f64),
    }
}

impl Ord for Monomial {
    fn cmp(&self, other: &Monomial) -> Ordering {
        match self.degree.cmp(&other.degree) {
            Ordering::Equal => {}
            o => return o,
        }
        let (a, b) = (&self.exps, &other.exps);
        let mut i = 0;
        while i < a.len() && i < b.len() {
            let ((va, ea), (vb, eb)) = (a[i], b[i]);
            if va != vb {
                // The monomial with the earlier variable has a positive exponent where the other
                // has zero: it is greater.
                return if va < vb {
                    Ordering::Greater
                } else {
                    Ordering::Less
                };
            }
            if ea != eb {
                return ea.cmp(&eb);
            }
            i += 1;
        }
        a.len().cmp(&b.len())
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Monomial) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::VarSet;
    use super::*;

    #[test]
    fn order_and_division() {
        let mut vs = VarSet::new();
        let x = vs.other("x").unwrap();
        let y = vs.other("y").unwrap();
        let m = |p: &[(VarId, u32)]| Monomial::from_pairs(p.iter().copied()).unwrap();
        // grlex: degree first, then x before y.
        assert!(m(&[(x, 2)]) > m(&[(x, 1), (y, 1)]));
        assert!(m(&[(x, 1), (y, 1)]) > m(&[(y, 2)]));
        assert!(m(&[(y, 3)]) > m(&[(x, 2)]));
        assert!(m(&[(x, 1)]) > m(&[(y, 1)]));
        assert!(m(&[(y, 1)]) > Monomial::one());
        let xy2 = m(&[(x, 1), (y, 2)]);
        assert_eq!(
            xy2.checked_div(&m(&[(y, 1)])).unwrap(),
            m(&[(x, 1), (y, 1)])
        );
        assert!(xy2.checked_div(&m(&[(x, 2)])).is_none());
        assert_eq!(xy2.gcd(&m(&[(x, 3), (y, 1)])), m(&[(x, 1), (y, 1)]));
        assert_eq!(m(&[(x, 1), (x, 2)]), m(&[(x, 3)]));
        assert_eq!(xy2.with_exponent(y, 0), m(&[(x, 1)]));
        assert_eq!(
            m(&[(x, u32::MAX)]).checked_mul(&m(&[(x, 1)])),
            Err(PolyError::Overflow)
        );
    }
}
