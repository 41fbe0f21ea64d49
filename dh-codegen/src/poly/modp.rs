//! Images of polynomials in `F_p[x]` (`p = 2^61 - 1`) at deterministic pseudo-random points:
//! fast, overflow-free necessary conditions for the exact algorithms (a GCD of degree 0, a
//! candidate factor that cannot divide). Nothing here decides a result on its own except in
//! the direction that is certain.

use super::{Poly, Rational, VarId};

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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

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
    }
}
