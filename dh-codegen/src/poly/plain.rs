//! Factoring in `Q[variables]`, ignoring the trigonometric identity: contents, square-free
//! splitting and bounded searches for linear and quadratic factors. [`factor`](super::factor)
//! builds on it for trigonometric polynomials, as does the half-angle search.

use super::gcd::{as_monomial, content_in, gcd};
use super::{Poly, PolyError, PolyResult, Rational, VarId, VarSet, modp};
use std::collections::BTreeSet;

/// `constant * product(factor^multiplicity)`, equal to the factored polynomial modulo
/// `s_j^2 + c_j^2 = 1` (exactly equal for [`factor_plain`]).
///
/// Each factor is non-constant, normalised (coprime integer coefficients, positive leading
/// coefficient under the monomial order) and distinct; order: single variables first (by name
/// for [`factor`](super::factor), by id for [`factor_plain`]), then by degree, size and terms.
/// Zero has constant 0 and no factors.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Factorization {
    /// The numeric factor, carrying the sign.
    pub constant: Rational,
    /// The factors with their multiplicities (>= 1).
    pub factors: Vec<(Poly, u32)>,
    /// Whether every factor is proven irreducible in `Q[variables]` (a single variable, or of
    /// degree 1 in a variable with trivial content); false when a piece resisted the search.
    pub proven_irreducible: bool,
}

impl Factorization {
    /// The product, multiplied out (not reduced): compare with [`Poly::trig_eq`].
    pub fn expand(&self) -> PolyResult<Poly> {
        let mut acc = Poly::constant(self.constant);
        for (f, e) in &self.factors {
            acc = acc.checked_mul(&f.checked_pow(*e)?)?;
        }
        Ok(acc)
    }

    /// The value of the product at a point.
    pub fn eval_with(&self, mut value: impl FnMut(VarId) -> f64) -> f64 {
        let mut acc = self.constant.to_f64();
        for (f, e) in &self.factors {
            acc *= super::monomial::powu(f.eval_with(&mut value), *e);
        }
        acc
    }

    /// Whether the factored polynomial is zero.
    pub fn is_zero(&self) -> bool {
        self.constant.is_zero()
    }
}

/// Factors `p` in `Q[variables]`, ignoring the trigonometric identity (the product equals `p`
/// exactly).
pub fn factor_plain(p: &Poly) -> PolyResult<Factorization> {
    let mut f = factor_with_budget(p)?;
    sort_factors(&mut f.factors, None);
    Ok(f)
}

/// Trial divisions allowed per call of the linear-factor search (keeps the worst case bounded
/// and the result deterministic).
const BUDGET: usize = 4000;
/// Most polynomial divisors of a leading or trailing coefficient tried.
const MAX_DIVISORS: usize = 48;
/// Most integer divisors of a coefficient's content tried.
const MAX_INT_DIVISORS: usize = 12;

/// The trial divisions left to one factoring (shared by its recursive searches).
pub(super) struct Search {
    budget: usize,
}

impl Search {
    /// A fresh budget of [`BUDGET`] trial divisions.
    pub(super) fn new() -> Search {
        Search { budget: BUDGET }
    }
}

fn factor_with_budget(p: &Poly) -> PolyResult<Factorization> {
    factor_core(p, &mut Search::new())
}

/// Overflow in an optional step means "no information", other errors are real.
pub(super) fn soft<T>(r: PolyResult<T>) -> PolyResult<Option<T>> {
    match r {
        Ok(x) => Ok(Some(x)),
        Err(PolyError::Overflow) => Ok(None),
        Err(e) => Err(e),
    }
}

/// Factors `p` in `Q[variables]` within the budget of `s`.
pub(super) fn factor_core(p: &Poly, s: &mut Search) -> PolyResult<Factorization> {
    if p.is_zero() {
        return Ok(Factorization {
            constant: Rational::ZERO,
            factors: vec![],
            proven_irreducible: true,
        });
    }
    let (mut k, pp) = p.primitive_part()?;
    let m = pp.monomial_content();
    let rest = pp.div_monomial(&m).unwrap_or_default();
    let mut factors: Vec<(Poly, u32)> = m.exponents().map(|(v, e)| (Poly::var(v), e)).collect();
    let mut proven = true;
    let mut work = vec![rest];
    while let Some(q) = work.pop() {
        let (kq, q) = q.primitive_part()?;
        k = k.checked_mul(kq)?;
        if q.is_constant() {
            continue;
        }
        match split(&q, s)? {
            Split::Parts(a, b) => {
                work.push(b);
                work.push(a);
            }
            Split::Irreducible => factors.push((q, 1)),
            Split::Unknown => {
                proven = false;
                factors.push((q, 1));
            }
        }
    }
    Ok(Factorization {
        constant: k,
        factors: merge(factors),
        proven_irreducible: proven,
    })
}

enum Split {
    /// Two non-constant polynomials whose product is the piece.
    Parts(Poly, Poly),
    Irreducible,
    Unknown,
}

/// `a * b == q` with both non-constant, if `a` is a proper divisor.
fn parts(q: &Poly, a: Poly) -> PolyResult<Option<Split>> {
    if a.is_constant() || a.total_degree() >= q.total_degree() {
        return Ok(None);
    }
    Ok(soft(q.div_exact(&a))?.flatten().map(|b| Split::Parts(a, b)))
}

/// One step on a primitive piece that no variable divides.
fn split(q: &Poly, s: &mut Search) -> PolyResult<Split> {
    let mut vars: Vec<VarId> = q.variables().into_iter().collect();
    vars.sort_by_key(|&v| (q.degree_in(v), v));
    if q.total_degree() == 1 {
        return Ok(Split::Irreducible);
    }
    for &x in &vars {
        let Some(c) = soft(content_in(q, x))? else {
            continue;
        };
        if let Some(sp) = parts(q, c.clone())? {
            return Ok(sp);
        }
        if q.degree_in(x) == 1 && c.is_constant() {
            return Ok(Split::Irreducible);
        }
    }
    // Repeated factors show in the GCD with a derivative.
    let Some(&x) = vars.first() else {
        return Ok(Split::Irreducible);
    };
    if let Some(g) = soft(q.derivative(x).and_then(|d| gcd(q, &d)))?
        && let Some(sp) = parts(q, g)?
    {
        return Ok(sp);
    }
    for &x in &vars {
        if let Some(f) = soft(linear_search(q, x, s))?.flatten()
            && let Some(sp) = parts(q, f)?
        {
            return Ok(sp);
        }
    }
    if let [x] = vars.as_slice()
        && let Some(f) = soft(quadratic_search(q, *x, s))?.flatten()
        && let Some(sp) = parts(q, f)?
    {
        return Ok(sp);
    }
    Ok(Split::Unknown)
}

/// A quadratic factor of a univariate polynomial of degree >= 4 (Kronecker's method): a
/// factor's values at three integers divide the polynomial's values there, and three values
/// determine the quadratic. Points with few divisors are used; bounded by the budget.
fn quadratic_search(q: &Poly, x: VarId, s: &mut Search) -> PolyResult<Option<Poly>> {
    if q.degree_in(x) < 4 || s.budget == 0 {
        return Ok(None);
    }
    let coeffs: Vec<Rational> = q
        .coefficients_in(x)
        .iter()
        .map(|c| c.constant_value().unwrap_or(Rational::ZERO))
        .collect();
    // (point, positive divisors of the value there)
    let mut points: Vec<(i128, Vec<i128>)> = Vec::new();
    for xv in [0i128, 1, -1, 2, -2, 3, -3, 4, -4] {
        let mut v = Rational::ZERO;
        let mut ok = true;
        for c in coeffs.iter().rev() {
            match v
                .checked_mul(Rational::from_i128(xv)?)
                .and_then(|w| w.checked_add(*c))
            {
                Ok(w) => v = w,
                Err(_) => ok = false,
            }
        }
        if !ok || !v.is_integer() {
            continue;
        }
        if v.is_zero() {
            return Ok(Some(
                Poly::var(x).checked_sub(&Poly::constant(Rational::from_i128(xv)?))?,
            ));
        }
        let ds = all_divisors(v.numer().unsigned_abs());
        if !ds.is_empty() {
            points.push((xv, ds));
        }
    }
    if points.len() < 3 {
        return Ok(None);
    }
    points.sort_by_key(|p| p.1.len());
    points.truncate(3);
    let xs = [points[0].0, points[1].0, points[2].0];
    let signed = |ds: &Vec<i128>| ds.iter().flat_map(|&d| [d, -d]).collect::<Vec<i128>>();
    let (d1s, d2s) = (signed(&points[1].1), signed(&points[2].1));
    for &v0 in &points[0].1 {
        for &v1 in &d1s {
            for &v2 in &d2s {
                if s.budget == 0 {
                    return Ok(None);
                }
                s.budget -= 1;
                let Some(f) = soft(interpolate_quadratic(x, xs, [v0, v1, v2]))?.flatten() else {
                    continue;
                };
                if let Some(Some(_)) = soft(q.div_exact(&f))? {
                    return Ok(Some(f));
                }
            }
        }
    }
    Ok(None)
}

/// The polynomial of degree exactly 2 through `(xs[i], vs[i])`, if any.
fn interpolate_quadratic(x: VarId, xs: [i128; 3], vs: [i128; 3]) -> PolyResult<Option<Poly>> {
    let (mut a, mut b, mut c) = (Rational::ZERO, Rational::ZERO, Rational::ZERO);
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let den = Rational::from_i128((xs[i] - xs[j]) * (xs[i] - xs[k]))?;
        let w = Rational::from_i128(vs[i])?.checked_div(den)?;
        a = a.checked_add(w)?;
        b = b.checked_sub(w.checked_mul(Rational::from_i128(xs[j] + xs[k])?)?)?;
        c = c.checked_add(w.checked_mul(Rational::from_i128(xs[j] * xs[k])?)?)?;
    }
    if a.is_zero() {
        return Ok(None);
    }
    let xp = Poly::var(x);
    let f = xp
        .checked_pow(2)?
        .checked_scale(a)?
        .checked_add(&xp.checked_scale(b)?)?
        .checked_add(&Poly::constant(c))?;
    Ok(Some(f.primitive_part()?.1))
}

/// Positive divisors of `n`, smallest first: all of them when `n` has no prime factor above
/// `10^5` besides at most one cofactor, else those built from the small primes and the
/// cofactor (every entry divides `n`; 1 and `n` are always present). At most 256.
fn all_divisors(n: u128) -> Vec<i128> {
    let Ok(mut m) = i128::try_from(n) else {
        return vec![];
    };
    if m == 0 {
        return vec![];
    }
    let mut primes: Vec<(i128, u32)> = Vec::new();
    let mut p: i128 = 2;
    while p <= 100_000 && p * p <= m {
        if m % p == 0 {
            let mut e = 0;
            while m % p == 0 {
                m /= p;
                e += 1;
            }
            primes.push((p, e));
        }
        p += if p == 2 { 1 } else { 2 };
    }
    if m > 1 {
        primes.push((m, 1));
    }
    let mut out = vec![1i128];
    for (p, e) in primes {
        let mut next = Vec::new();
        for &d in &out {
            let mut x = d;
            next.push(x);
            for _ in 0..e {
                match x.checked_mul(p) {
                    Some(y) => x = y,
                    None => break,
                }
                next.push(x);
            }
        }
        next.sort_unstable();
        next.dedup();
        next.truncate(256);
        out = next;
    }
    if let Ok(full) = i128::try_from(n)
        && !out.contains(&full)
    {
        out.push(full);
    }
    out.sort_unstable();
    out
}

/// Looks for a factor `alpha*a*x + beta*b` of `q` (degree >= 2 in `x`, content 1 in `x`), with
/// `a` dividing the leading and `b` the trailing coefficient of `q` in `x`; by Gauss's lemma
/// every factor of degree 1 in `x` has this form once both coefficients are fully factored.
fn linear_search(q: &Poly, x: VarId, s: &mut Search) -> PolyResult<Option<Poly>> {
    if s.budget == 0 {
        return Ok(None);
    }
    let cs = q.coefficients_in(x);
    let (Some(an), Some(a0)) = (cs.last(), cs.first()) else {
        return Ok(None);
    };
    if a0.is_zero() {
        return Ok(Some(Poly::var(x)));
    }
    let (Some(fa), Some(fb)) = (soft(factor_core(an, s))?, soft(factor_core(a0, s))?) else {
        return Ok(None);
    };
    let da = poly_divisors(&fa.factors)?;
    let db = poly_divisors(&fb.factors)?;
    let ia = int_divisors(fa.constant);
    let ib = int_divisors(fb.constant);
    let xp = Poly::var(x);
    // Image of q in F_p[x]: a candidate whose root there is not a root of q cannot divide it.
    let q_img = modp::image(q, x, 0);
    for (a, sa) in &da {
        for &alpha in &ia {
            let ax = a
                .checked_mul(&xp)?
                .checked_scale(Rational::from_i128(alpha)?)?;
            for (b, sb) in &db {
                if !sa.is_disjoint(sb) {
                    // A common factor of a and b would be a content of q in x, which is 1.
                    continue;
                }
                for &beta in &ib {
                    if super::gcd_u128(alpha as u128, beta as u128) != 1 {
                        continue;
                    }
                    for sign in [1i128, -1] {
                        if s.budget == 0 {
                            return Ok(None);
                        }
                        s.budget -= 1;
                        let bt = b.checked_scale(Rational::from_i128(sign * beta)?)?;
                        let Some(f) = soft(ax.checked_add(&bt))? else {
                            continue;
                        };
                        if let (Some(qi), Some(r)) = (
                            &q_img,
                            modp::image(&f, x, 0).as_deref().and_then(modp::linear_root),
                        ) && modp::eval(qi, r) != 0
                        {
                            continue;
                        }
                        if let Some(Some(_)) = soft(q.div_exact(&f))? {
                            return Ok(Some(f));
                        }
                    }
                }
            }
        }
    }
    Ok(None)
}

/// Products of sub-multisets of the factors (1 included), smallest first, at most
/// [`MAX_DIVISORS`], each with the set of distinct factors it uses.
fn poly_divisors(factors: &[(Poly, u32)]) -> PolyResult<Vec<(Poly, BTreeSet<Poly>)>> {
    let mut out: Vec<(Poly, BTreeSet<Poly>)> = vec![(Poly::one(), BTreeSet::new())];
    for (f, m) in factors {
        let mut next = Vec::new();
        for (d, used) in &out {
            let mut p = d.clone();
            next.push((p.clone(), used.clone()));
            for _ in 0..*m {
                p = p.checked_mul(f)?;
                let mut u = used.clone();
                u.insert(f.clone());
                next.push((p.clone(), u));
                if next.len() >= MAX_DIVISORS {
                    break;
                }
            }
            if next.len() >= MAX_DIVISORS {
                break;
            }
        }
        out = next;
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

/// Positive divisors of an integer constant, smallest first, the constant itself always
/// included (just 1 for fractional values).
fn int_divisors(c: Rational) -> Vec<i128> {
    if !c.is_integer() {
        return vec![1];
    }
    let mut ds = all_divisors(c.numer().unsigned_abs());
    if ds.is_empty() {
        return vec![1];
    }
    // Keep the largest (the whole content) among the few tried.
    if ds.len() > MAX_INT_DIVISORS {
        let last = ds[ds.len() - 1];
        ds.truncate(MAX_INT_DIVISORS - 1);
        ds.push(last);
    }
    ds
}

/// Adds multiplicities of equal factors.
pub(super) fn merge(mut factors: Vec<(Poly, u32)>) -> Vec<(Poly, u32)> {
    factors.sort_by(|a, b| a.0.cmp(&b.0));
    let mut out: Vec<(Poly, u32)> = Vec::with_capacity(factors.len());
    for (f, e) in factors {
        match out.last_mut() {
            Some(last) if last.0 == f => last.1 = last.1.saturating_add(e),
            _ => out.push((f, e)),
        }
    }
    out
}

/// Single variables first (by name when `vars` is given, else by id), then the others in order.
pub(super) fn sort_factors(factors: &mut [(Poly, u32)], vars: Option<&VarSet>) {
    factors.sort_by(|(a, _), (b, _)| {
        let single = |p: &Poly| {
            as_monomial(p).and_then(|m| match m.exponents().collect::<Vec<_>>().as_slice() {
                [(v, 1)] => Some(*v),
                _ => None,
            })
        };
        match (single(a), single(b)) {
            (Some(x), Some(y)) => match vars {
                Some(vs) => vs.name_key(x).cmp(&vs.name_key(y)).then(x.cmp(&y)),
                None => x.cmp(&y),
            },
            (Some(_), None) => core::cmp::Ordering::Less,
            (None, Some(_)) => core::cmp::Ordering::Greater,
            (None, None) => a.cmp(b),
        }
    });
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::testutil::{Rng, int};
    use super::*;

    #[test]
    fn plain_products_of_linear_forms_factor_completely() {
        let mut rng = Rng::new(7);
        for round in 0..30 {
            let mut vs = VarSet::new();
            let ids: Vec<VarId> = ["x", "y", "z", "w"]
                .iter()
                .map(|n| vs.other(n).unwrap())
                .collect();
            let mut p = Poly::int(int(&mut rng, 1, 6));
            let mut count = 0;
            for _ in 0..int(&mut rng, 2, 4) {
                let mut f = Poly::int(int(&mut rng, -3, 3));
                for &v in &ids {
                    let c = Rational::int(int(&mut rng, -2, 2));
                    f = f
                        .checked_add(&Poly::var(v).checked_scale(c).unwrap())
                        .unwrap();
                }
                if !f.is_constant() {
                    count += 1;
                }
                p = p.checked_mul(&f).unwrap();
            }
            let f = factor_plain(&p).unwrap();
            assert_eq!(f.expand().unwrap(), p);
            if !p.is_zero() {
                let n: u32 = f.factors.iter().map(|x| x.1).sum();
                assert_eq!(n, count, "round {round}: {}", f.display(&vs));
                assert!(f.proven_irreducible);
            }
        }
    }

    #[test]
    fn divisors_include_the_number_and_a_large_cofactor() {
        assert_eq!(all_divisors(12), vec![1, 2, 3, 4, 6, 12]);
        assert_eq!(
            all_divisors((1 << 62) + 1).last(),
            Some(&((1i128 << 62) + 1))
        );
    }
}
