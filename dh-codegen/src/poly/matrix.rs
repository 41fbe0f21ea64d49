//! Small matrices of polynomials: products and exact determinants.

use super::{Poly, PolyError, PolyResult, VarSet};

/// The largest matrix [`determinant`] accepts: its cost is `n * 2^(n-1)` polynomial products.
pub const MAX_DET_SIZE: usize = 12;

/// The matrix product `a * b` (rows of polynomials), without reduction: callers reduce once at
/// the end, or use [`determinant`] which reduces as it goes.
pub fn mat_mul(a: &[Vec<Poly>], b: &[Vec<Poly>]) -> PolyResult<Vec<Vec<Poly>>> {
    let inner = b.len();
    let cols = b.first().map_or(0, Vec::len);
    if b.iter().any(|r| r.len() != cols) || a.iter().any(|r| r.len() != inner) {
        return Err(PolyError::Dimension);
    }
    let mut out = Vec::with_capacity(a.len());
    for row in a {
        let mut orow = Vec::with_capacity(cols);
        for j in 0..cols {
            let mut acc = Poly::zero();
            for (x, brow) in row.iter().zip(b) {
                let y = &brow[j];
                if !x.is_zero() && !y.is_zero() {
                    acc = acc.checked_add(&x.checked_mul(y)?)?;
                }
            }
            orow.push(acc);
        }
        out.push(orow);
    }
    Ok(out)
}

/// The determinant of a square matrix of polynomials, in trigonometric normal form
/// ([`Poly::trig_reduce`] with `vars`).
///
/// Division-free Laplace expansion along the rows with every minor of the lower rows memoised
/// by its column set (`n * 2^(n-1)` products instead of `n!`), reducing each minor as it is
/// formed so intermediate sizes stay small. Zero entries, common in Jacobians, are skipped.
/// (Bareiss elimination would need exact division in the quotient ring, which reduced forms do
/// not provide.) The empty matrix has determinant 1.
pub fn determinant(m: &[Vec<Poly>], vars: &VarSet) -> PolyResult<Poly> {
    let n = m.len();
    if m.iter().any(|r| r.len() != n) {
        return Err(PolyError::Dimension);
    }
    if n > MAX_DET_SIZE {
        return Err(PolyError::MatrixTooLarge(n));
    }
    if n == 0 {
        return Ok(Poly::one());
    }
    // minors[mask] = det of rows (n - |mask|)..n restricted to the columns in mask.
    let full = (1usize << n) - 1;
    let mut minors: Vec<Poly> = vec![Poly::zero(); full + 1];
    minors[0] = Poly::one();
    let mut masks: Vec<usize> = (1..=full).collect();
    masks.sort_by_key(|k| (k.count_ones(), *k));
    for mask in masks {
        let size = mask.count_ones() as usize;
        let row = &m[n - size];
        let mut acc = Poly::zero();
        let mut pos = 0usize;
        for (j, x) in row.iter().enumerate() {
            if mask & (1 << j) == 0 {
                continue;
            }
            let sub = &minors[mask & !(1 << j)];
            if !x.is_zero() && !sub.is_zero() {
                let t = x.checked_mul(sub)?;
                acc = if pos.is_multiple_of(2) {
                    acc.checked_add(&t)?
                } else {
                    acc.checked_sub(&t)?
                };
            }
            pos += 1;
        }
        minors[mask] = acc.trig_reduce(vars)?;
    }
    Ok(core::mem::take(&mut minors[full]))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn p(vs: &mut VarSet, name: &str) -> Poly {
        Poly::var(vs.other(name).unwrap())
    }

    #[test]
    fn det3_matches_the_rule_of_sarrus() {
        let mut vs = VarSet::new();
        let e: Vec<Vec<Poly>> = (0..3)
            .map(|i| (0..3).map(|j| p(&mut vs, &format!("m{i}{j}"))).collect())
            .collect();
        let d = determinant(&e, &vs).unwrap();
        let t = |a: (usize, usize), b: (usize, usize), c: (usize, usize)| {
            e[a.0][a.1]
                .checked_mul(&e[b.0][b.1])
                .unwrap()
                .checked_mul(&e[c.0][c.1])
                .unwrap()
        };
        let plus = [
            t((0, 0), (1, 1), (2, 2)),
            t((0, 1), (1, 2), (2, 0)),
            t((0, 2), (1, 0), (2, 1)),
        ];
        let minus = [
            t((0, 2), (1, 1), (2, 0)),
            t((0, 0), (1, 2), (2, 1)),
            t((0, 1), (1, 0), (2, 2)),
        ];
        let mut expect = Poly::zero();
        for x in &plus {
            expect = expect.checked_add(x).unwrap();
        }
        for x in &minus {
            expect = expect.checked_sub(x).unwrap();
        }
        assert_eq!(d, expect);
        assert_eq!(d.len(), 6);
    }

    #[test]
    fn det_of_numbers_and_products() {
        let vs = VarSet::new();
        let num = |rows: &[&[i64]]| -> Vec<Vec<Poly>> {
            rows.iter()
                .map(|r| r.iter().map(|&x| Poly::int(x)).collect())
                .collect()
        };
        let a = num(&[&[2, -1, 0, 3], &[1, 4, 2, 0], &[0, 5, -3, 1], &[7, 0, 1, 2]]);
        let b = num(&[&[1, 2, 0, 0], &[0, 1, 3, 0], &[4, 0, 1, 1], &[0, 0, 2, 1]]);
        let da = determinant(&a, &vs).unwrap();
        let db = determinant(&b, &vs).unwrap();
        let dab = determinant(&mat_mul(&a, &b).unwrap(), &vs).unwrap();
        assert_eq!(dab, da.checked_mul(&db).unwrap());
        assert_eq!(da, Poly::int(358));
        assert_eq!(determinant(&[], &vs).unwrap(), Poly::one());
        assert_eq!(determinant(&a[..2], &vs), Err(PolyError::Dimension));
    }
}
