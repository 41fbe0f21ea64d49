//! Images of polynomials in `F_p[x]` (`p = 2^61 - 1`) at deterministic pseudo-random points:
//! fast, overflow-free necessary conditions for the exact algorithms (a GCD of degree 0, a
//! candidate factor that cannot divide). Nothing here decides a result on its own except in
//! the direction that is certain.

use super::{Poly, Rational, VarId, VarKind, VarSet};

/// The Mersenne prime `2^61 - 1`.
const P: u64 = (1 << 61) - 1;

fn mul(a: u64, b: u64) -> u64 {
    ((a as u128 * b as u128) % P as u128) as u64
}

fn add(a: u64, b: u64) -> u64 {
    (a + b) % P
}

fn sub(a: u64, b: u64) -> u64 {
    (a + P - b) % P
}

fn pow(mut a: u64, mut e: u64) -> u64 {
    let mut acc = 1;
    while e > 0 {
        if e & 1 == 1 {
            acc = mul(acc, a);
        }
        a = mul(a, a);
        e >>= 1;
    }
    acc
}

/// The inverse of a nonzero residue.
fn inv(a: u64) -> Option<u64> {
    if a == 0 { None } else { Some(pow(a, P - 2)) }
}

fn from_i128(n: i128) -> u64 {
    (n.rem_euclid(P as i128)) as u64
}

/// `r mod p`, unless `p` divides the denominator.
fn from_rational(r: Rational) -> Option<u64> {
    Some(mul(from_i128(r.numer()), inv(from_i128(r.denom()))?))
}

/// A pseudo-random residue for variable `v` (splitmix64 of the id and a salt).
fn point(v: VarId, salt: u64) -> u64 {
    let mut z =
        (v.index() as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt.wrapping_add(0x5851_f42d);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) % P
}

/// The image of `p` in `F_p[x]`, every other variable at its point for `salt`; dense
/// coefficients, index = power, without trailing zeros (empty for zero).
pub(crate) fn image(p: &Poly, x: VarId, salt: u64) -> Option<Vec<u64>> {
    let mut out = vec![0u64; p.degree_in(x) as usize + 1];
    for (m, c) in p.terms() {
        let mut t = from_rational(c)?;
        for (v, e) in m.exponents() {
            if v != x {
                t = mul(t, pow(point(v, salt), e as u64));
            }
        }
        let k = m.degree(x) as usize;
        out[k] = add(out[k], t);
    }
    while out.last() == Some(&0) {
        out.pop();
    }
    Some(out)
}

/// Horner evaluation of a dense image at `r`.
pub(crate) fn eval(coeffs: &[u64], r: u64) -> u64 {
    coeffs.iter().rev().fold(0, |acc, &c| add(mul(acc, r), c))
}

/// The root `-b/a` of `a*x + b` (from a dense image `[b, a]`), if the image has degree 1.
pub(crate) fn linear_root(coeffs: &[u64]) -> Option<u64> {
    match coeffs {
        [b, a] => Some(mul(sub(0, *b), inv(*a)?)),
        _ => None,
    }
}

/// The degree of the GCD of two dense images (Euclid over the field).
pub(crate) fn gcd_degree(a: &[u64], b: &[u64]) -> usize {
    let (mut a, mut b) = (a.to_vec(), b.to_vec());
    if a.len() < b.len() {
        core::mem::swap(&mut a, &mut b);
    }
    while let Some(&lb) = b.last() {
        let Some(il) = inv(lb) else { break };
        while a.len() >= b.len() {
            let Some(&la) = a.last() else { break };
            let q = mul(la, il);
            let shift = a.len() - b.len();
            for (k, &bk) in b.iter().enumerate() {
                a[shift + k] = sub(a[shift + k], mul(q, bk));
            }
            a.pop();
            while a.last() == Some(&0) {
                a.pop();
            }
        }
        core::mem::swap(&mut a, &mut b);
    }
    a.len().saturating_sub(1)
}

/// `-a`.
pub(crate) fn neg(a: u64) -> u64 {
    sub(0, a)
}

/// `sqrt(1/2)`: 2 is a square modulo `p` (`p = 7 mod 8`), and `p = 3 mod 4` gives the root as a
/// power.
pub(crate) fn sqrt_half() -> Option<u64> {
    let half = inv(2)?;
    let r = pow(half, (P + 1) / 4);
    (mul(r, r) == half).then_some(r)
}

/// A point of the variety `s_j^2 + c_j^2 = 1` over `F_p`: every joint of a [`VarSet`] at a
/// pseudo-random angle (`s = 2u/(1+u^2)`, `c = (1-u^2)/(1+u^2)`; `1 + u^2` never vanishes
/// since -1 is not a square), every other variable at a pseudo-random value. A polynomial that
/// vanishes wherever a candidate factor does must vanish here when the candidate's zero set
/// is imposed on one or two joints.
#[derive(Debug, Clone)]
pub(crate) struct Point {
    vals: Vec<u64>,
}

impl Point {
    pub(crate) fn on_circles(vars: &VarSet, salt: u64) -> Option<Point> {
        let mut vals = vec![0u64; vars.len()];
        for (v, _, kind) in vars.iter() {
            match kind {
                VarKind::Sin(_) => {
                    let c = vars.cos_of_sin(v)?;
                    let u = point(v, salt);
                    let d = inv(add(1, mul(u, u)))?;
                    vals[v.index()] = mul(mul(2, u), d);
                    vals[c.index()] = mul(sub(1, mul(u, u)), d);
                }
                VarKind::Cos(_) => {}
                VarKind::Length | VarKind::Other => vals[v.index()] = point(v, salt),
            }
        }
        Some(Point { vals })
    }

    /// The value of a variable.
    pub(crate) fn get(&self, v: VarId) -> Option<u64> {
        self.vals.get(v.index()).copied()
    }

    /// Sets a variable's value.
    pub(crate) fn set(&mut self, v: VarId, x: u64) {
        if let Some(slot) = self.vals.get_mut(v.index()) {
            *slot = x;
        }
    }

    /// `p` at this point (`None` for a variable outside the set or a denominator `p` divides).
    pub(crate) fn eval(&self, p: &Poly) -> Option<u64> {
        let mut acc = 0;
        for (m, c) in p.terms() {
            let mut t = from_rational(c)?;
            for (v, e) in m.exponents() {
                t = mul(t, pow(self.get(v)?, e as u64));
            }
            acc = add(acc, t);
        }
        Some(acc)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn points_lie_on_the_circles() {
        let mut vs = VarSet::new();
        let (s1, c1) = vs.sin_cos(1).unwrap();
        let d = vs.length("d").unwrap();
        let pt = Point::on_circles(&vs, 3).unwrap();
        let one = Poly::var(s1)
            .checked_pow(2)
            .unwrap()
            .checked_add(&Poly::var(c1).checked_pow(2).unwrap())
            .unwrap();
        assert_eq!(pt.eval(&one), Some(1));
        assert!(pt.get(d).is_some_and(|x| x != 0));
    }

    #[test]
    fn field_arithmetic() {
        let a = 123_456_789_012_345u64;
        assert_eq!(mul(a, inv(a).unwrap()), 1);
        assert_eq!(from_i128(-1), P - 1);
        assert_eq!(
            from_rational(Rational::new(1, 2).unwrap()).map(|h| mul(h, 2)),
            Some(1)
        );
        // (x - 2)(x - 3) and (x - 2)(x + 5): GCD of degree 1.
        let f = [6, sub(0, 5), 1];
        let g = [sub(0, 10), 3, 1];
        assert_eq!(gcd_degree(&f, &g), 1);
        assert_eq!(gcd_degree(&f, &[1, 1]), 0);
        assert_eq!(eval(&f, 2), 0);
        assert_eq!(linear_root(&[sub(0, 6), 3]), Some(2));
        let r = sqrt_half().unwrap();
        assert_eq!(mul(mul(r, r), 2), 1);
    }
}
