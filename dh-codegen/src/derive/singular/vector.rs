//! Exact 3-vectors of polynomials: the few operations the wrist analysis and the reasons a
//! minor vanishes both need.

use crate::poly::{Poly, PolyResult, VarSet};

/// `a - b`.
pub(super) fn sub(a: &[Poly; 3], b: &[Poly; 3]) -> PolyResult<[Poly; 3]> {
    Ok([
        a[0].checked_sub(&b[0])?,
        a[1].checked_sub(&b[1])?,
        a[2].checked_sub(&b[2])?,
    ])
}

/// `a x b`, each component in the trigonometric normal form (so a zero compares zero).
pub(super) fn cross(a: &[Poly; 3], b: &[Poly; 3], vars: &VarSet) -> PolyResult<[Poly; 3]> {
    let c = |i: usize, j: usize| -> PolyResult<Poly> {
        a[i].checked_mul(&b[j])?
            .checked_sub(&a[j].checked_mul(&b[i])?)?
            .trig_reduce(vars)
    };
    Ok([c(1, 2)?, c(2, 0)?, c(0, 1)?])
}

/// `a . b`, not reduced.
pub(super) fn dot(a: &[Poly; 3], b: &[Poly; 3]) -> PolyResult<Poly> {
    let mut acc = Poly::zero();
    for (x, y) in a.iter().zip(b) {
        acc = acc.checked_add(&x.checked_mul(y)?)?;
    }
    Ok(acc)
}
