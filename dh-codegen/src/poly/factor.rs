//! Factoring of trigonometric polynomials into `constant * product of factors`, modulo
//! `s_j^2 + c_j^2 = 1`: the normal form factored in `Q[variables]` ([`super::plain`]), then
//! the factors the reduction hides (trial divisions here, the half-angle substitution in
//! [`super::halfangle`]).
//!
//! See [`factor`] for the strategy and its limits.

use super::halfangle::{HalfAngle, half_angle_split};
use super::plain::{Factorization, Search, factor_core, merge, soft, sort_factors};
use super::{Monomial, Poly, PolyResult, Rational, VarId, VarSet, modp};

/// Factors `p` modulo `s_j^2 + c_j^2 = 1`: the product of the result equals `p` as a function
/// of the angles (check with [`Factorization::expand`] and [`Poly::trig_eq`]). Errors only if
/// the normal form itself overflows; overflow inside the optional searches just leaves a piece
/// unsplit.
///
/// Strategy. First the trigonometric normal form (degree <= 1 in every cosine), factored in
/// `Q[variables]`:
/// 1. numeric content (into the constant) and monomial content (each variable a factor);
/// 2. per remaining piece: the content with respect to each variable in turn (a non-constant
///    content is a factor free of that variable); a piece of degree 1 in some variable with
///    trivial content in it is *irreducible* (certified), which covers almost every kinematic
///    factor, since cosines and link lengths occur linearly;
/// 3. square-free splitting: `gcd(p, dp/dx)`;
/// 4. a search for factors linear in some variable `x`: `a*x + b` with `a` dividing the leading
///    and `b` the trailing coefficient in `x` (both factored recursively), and for univariate
///    pieces a search for quadratic factors (Kronecker), bounded by a budget.
///
/// GCDs are exact (primitive remainder sequences), with a modular pre-test that certifies the
/// common case of coprime inputs cheaply. Then, for factors the reduction hid (the ring modulo
/// `s^2 + c^2 = 1` is not a unique factorisation domain: `c2 * (c1*c2 - s1*s2)` reduces to
/// an irreducible polynomial):
/// 5. trial division modulo the identity by `c_j`, `s_j +- c_j`, `c_j +- 1` and the sines and
///    cosines of sums and differences of two angles (after a modular vanishing test);
/// 6. the tangent half-angle substitution (`t_j = tan(theta_j/2)`): factor in `Q[t_j, ...]` and
///    map the factors back;
/// 7. `(s_j - 1)(s_j + 1)` is written `-c_j^2`.
///
/// Limits: a factor that is of degree >= 2 in every one of its variables (after the
/// substitution, for hidden ones) is found only when the piece is univariate; such a piece
/// stays whole and [`Factorization::proven_irreducible`] is false. Factorisations modulo the
/// identity are not unique (`s^2 = (1 - c)(1 + c)`); the one returned is the finest found,
/// preferring the normal form's own factors, and deterministic.
pub fn factor(p: &Poly, vars: &VarSet) -> PolyResult<Factorization> {
    let n = p.trig_reduce(vars)?;
    let mut s = Search::new();
    let mut f = factor_core(&n, &mut s)?;
    // Factors hidden by the reduction (`c2 * (c1*c2 - s1*s2)` reduces to an irreducible
    // `c1 - c1*s2^2 - c2*s1*s2`). Overflow there just keeps the piece whole.
    let mut out = Vec::new();
    let mut work = core::mem::take(&mut f.factors);
    while let Some((q, e)) = work.pop() {
        match soft(split_hidden(&q, vars, &mut s))? {
            Some(Some(h)) => {
                f.constant = f.constant.checked_mul(h.constant.checked_pow(e)?)?;
                f.proven_irreducible &= h.proven;
                out.extend(h.done.into_iter().map(|(g, k)| (g, k.saturating_mul(e))));
                work.extend(h.again.into_iter().map(|(g, k)| (g, k.saturating_mul(e))));
            }
            _ => out.push((q, e)),
        }
    }
    f.factors = merge(out);
    combine_cos_squares(&mut f, vars)?;
    sort_factors(&mut f.factors, Some(vars));
    Ok(f)
}

/// A piece split modulo the identity: `constant * done * again == piece`, where `again` still
/// has to be searched for hidden factors.
struct Hidden {
    constant: Rational,
    done: Vec<(Poly, u32)>,
    again: Vec<(Poly, u32)>,
    proven: bool,
}

/// One step of the search for hidden factors of a piece of the normal form: the candidates of
/// [`trig_split`], then the half-angle substitution, all joints at once (factors mixing joints
/// hide through each) and then one at a time (smaller substitutions), unless the first
/// attempt proved the piece irreducible.
fn split_hidden(q: &Poly, vars: &VarSet, s: &mut Search) -> PolyResult<Option<Hidden>> {
    if let Some((a, b)) = trig_split(q, vars)? {
        let fb = factor_core(&b, s)?;
        return Ok(Some(Hidden {
            constant: fb.constant,
            done: vec![(a, 1)],
            again: fb.factors,
            proven: fb.proven_irreducible,
        }));
    }
    let cosines: Vec<VarId> = q
        .variables()
        .into_iter()
        .filter(|&c| vars.sin_of_cos(c).is_some())
        .collect();
    if q.total_degree() < 2 || cosines.is_empty() {
        return Ok(None);
    }
    let mut found = half_angle_split(q, &cosines, vars, s)?;
    if cosines.len() > 1 {
        for c in &cosines {
            if !matches!(found, HalfAngle::Unknown) {
                break;
            }
            found = half_angle_split(q, &[*c], vars, s)?;
        }
    }
    let HalfAngle::Split(k, parts) = found else {
        return Ok(None);
    };
    let mut h = Hidden {
        constant: k,
        done: vec![],
        again: vec![],
        proven: true,
    };
    for part in parts {
        let fp = factor_core(&part, s)?;
        h.constant = h.constant.checked_mul(fp.constant)?;
        h.proven &= fp.proven_irreducible;
        h.again.extend(fp.factors);
    }
    Ok(Some(h))
}

/// `Some((f, q))` with `f * q == p` modulo the identity and `q` reduced, `f` a candidate that
/// the reduction can hide: `c_j`, `s_j +- c_j`, `c_j +- 1` for a cosine `c_j` of `p`, and the
/// sines and cosines of sums and differences of two angles (`s_i*c_j + c_i*s_j`, ...) for two
/// cosines of `p`. Each split lowers the total degree.
fn trig_split(p: &Poly, vars: &VarSet) -> PolyResult<Option<(Poly, Poly)>> {
    if p.total_degree() < 2 {
        return Ok(None);
    }
    let joints: Vec<(VarId, VarId)> = p
        .variables()
        .into_iter()
        .filter_map(|c| vars.sin_of_cos(c).map(|s| (s, c)))
        .collect();
    // (candidate, its cosines, zeros: (sine, cosine, value of s, value of c) on one joint)
    type Zero = (VarId, VarId, u64, u64);
    let mut cands: Vec<(Poly, Vec<VarId>, Vec<Zero>)> = Vec::new();
    let base = modp::Point::on_circles(vars, 0);
    let (one, m1, half_root) = (1u64, modp::neg(1), modp::sqrt_half());
    for &(s, c) in &joints {
        let (cp, sp, po) = (Poly::var(c), Poly::var(s), Poly::one());
        let z = |a: u64, b: u64| (s, c, a, b);
        cands.push((cp.clone(), vec![c], vec![z(one, 0), z(m1, 0)]));
        // s = -+c on the circle: s = c = +-sqrt(1/2) (no filter if the root is missing).
        let diag = |plus: bool| match half_root {
            Some(r) if plus => vec![z(r, modp::neg(r)), z(modp::neg(r), r)],
            Some(r) => vec![z(r, r), z(modp::neg(r), modp::neg(r))],
            None => vec![],
        };
        cands.push((sp.checked_add(&cp)?, vec![c], diag(true)));
        cands.push((sp.checked_sub(&cp)?, vec![c], diag(false)));
        cands.push((cp.checked_add(&po)?, vec![c], vec![z(0, m1)]));
        cands.push((cp.checked_sub(&po)?, vec![c], vec![z(0, one)]));
    }
    for (k, &(si, ci)) in joints.iter().enumerate() {
        for &(sj, cj) in &joints[k + 1..] {
            let (psi, pci, psj, pcj) = (Poly::var(si), Poly::var(ci), Poly::var(sj), Poly::var(cj));
            let (sc, cs) = (psi.checked_mul(&pcj)?, pci.checked_mul(&psj)?);
            let (cc, ss) = (pci.checked_mul(&pcj)?, psi.checked_mul(&psj)?);
            // Zeros of each, with joint i at its base angle (a, b) = (sin, cos).
            let (a, b) = match &base {
                Some(pt) => (pt.get(si).unwrap_or(0), pt.get(ci).unwrap_or(0)),
                None => (0, 0),
            };
            let n = modp::neg;
            let z = |x: u64, y: u64| (sj, cj, x, y);
            // sin(ti + tj) = 0: tj = -ti or pi - ti; sin(ti - tj) = 0: tj = ti or ti + pi;
            // cos(ti + tj) = 0: tj = pi/2 - ti or -pi/2 - ti; cos(ti - tj) = 0: tj = ti -+ pi/2.
            cands.push((
                sc.checked_add(&cs)?,
                vec![ci, cj],
                vec![z(n(a), b), z(a, n(b))],
            ));
            cands.push((
                sc.checked_sub(&cs)?,
                vec![ci, cj],
                vec![z(a, b), z(n(a), n(b))],
            ));
            cands.push((
                cc.checked_sub(&ss)?,
                vec![ci, cj],
                vec![z(b, a), z(n(b), n(a))],
            ));
            cands.push((
                cc.checked_add(&ss)?,
                vec![ci, cj],
                vec![z(n(b), a), z(b, n(a))],
            ));
        }
    }
    for (f, cos, zeros) in cands {
        let (_, f) = f.primitive_part()?;
        if f.total_degree() >= p.total_degree() {
            continue;
        }
        // Necessary: p vanishes on the zero set of f (checked at points of the variety mod p).
        if let Some(pt) = &base {
            let vanishes = zeros.iter().all(|&(s, c, x, y)| {
                let mut q = pt.clone();
                q.set(s, x);
                q.set(c, y);
                q.eval(p).is_none_or(|v| v == 0)
            });
            if !vanishes {
                continue;
            }
        }
        if let Some(Some(q)) = soft(div_mod_identity(p, &f, &cos, vars))?
            && !q.is_constant()
        {
            return Ok(Some((f, q)));
        }
    }
    Ok(None)
}

/// `p / f` modulo the identity, for `f` whose cosines are `cos`: with `f'` the product of the
/// other conjugates of `f` (every sign pattern of `c -> -c` on `cos`), `n = f f'` is free of
/// cosines, and `f | p` exactly when `n` divides the normal form of `p f'` (the reduced ring is
/// a free module over the cosine-free polynomials, with a basis of square-free cosine
/// monomials).
fn div_mod_identity(p: &Poly, f: &Poly, cos: &[VarId], vars: &VarSet) -> PolyResult<Option<Poly>> {
    let mut conj = Poly::one();
    for mask in 1..(1usize << cos.len()) {
        let mut g = f.clone();
        for (k, &c) in cos.iter().enumerate() {
            if mask & (1 << k) != 0 {
                g = g.substitute(c, &-Poly::var(c))?;
            }
        }
        conj = conj.checked_mul(&g)?.trig_reduce(vars)?;
    }
    let n = f.checked_mul(&conj)?.trig_reduce(vars)?;
    if n.is_zero() || cos.iter().any(|&c| n.degree_in(c) > 0) {
        return Ok(None);
    }
    let g = p.checked_mul(&conj)?.trig_reduce(vars)?;
    g.div_exact(&n)
}

/// `(s_j - 1)^k (s_j + 1)^k = (-1)^k c_j^(2k)` modulo the identity.
fn combine_cos_squares(f: &mut Factorization, vars: &VarSet) -> PolyResult<()> {
    let mut changed = false;
    for i in 0..f.factors.len() {
        let Some(sv) = single_var_plus(&f.factors[i].0, -1) else {
            continue;
        };
        let Some(cv) = vars.cos_of_sin(sv) else {
            continue;
        };
        let plus = Poly::var(sv).checked_add(&Poly::one())?;
        let Some(j) = f.factors.iter().position(|(p, _)| *p == plus) else {
            continue;
        };
        let k = f.factors[i].1.min(f.factors[j].1);
        if k == 0 {
            continue;
        }
        f.factors[i].1 -= k;
        f.factors[j].1 -= k;
        if k % 2 == 1 {
            f.constant = -f.constant;
        }
        f.factors.push((Poly::var(cv), k.saturating_mul(2)));
        changed = true;
    }
    if changed {
        f.factors.retain(|(_, e)| *e > 0);
        f.factors = merge(core::mem::take(&mut f.factors));
    }
    Ok(())
}

/// `Some(v)` when `p == v + c` for a variable `v`.
fn single_var_plus(p: &Poly, c: i64) -> Option<VarId> {
    if p.len() != 2 || p.coeff(&Monomial::one()) != Rational::int(c) {
        return None;
    }
    let (m, lc) = p.leading_term()?;
    match (lc.is_one(), m.exponents().collect::<Vec<_>>().as_slice()) {
        (true, [(v, 1)]) => Some(*v),
        _ => None,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::testutil::{Rng, int, parse, random_point, var};
    use super::super::{PolyError, determinant, factor_plain, mat_mul};
    use super::*;

    /// Checks the factorisation symbolically and numerically, and returns its display.
    fn check(src: &str) -> (Factorization, String, VarSet) {
        let mut vs = VarSet::new();
        let p = parse(src, &mut vs);
        let f = factor(&p, &vs).unwrap();
        check_against(&p, &f, &vs);
        let shown = f.display(&vs).to_string();
        (f, shown, vs)
    }

    fn check_against(p: &Poly, f: &Factorization, vs: &VarSet) {
        assert!(
            f.expand().unwrap().trig_eq(p, vs).unwrap(),
            "product differs from input"
        );
        for (q, e) in &f.factors {
            assert!(*e >= 1);
            assert!(!q.is_constant());
            let (k, pp) = q.primitive_part().unwrap();
            assert!(k.is_one(), "factor not normalised: {}", q.display(vs));
            assert_eq!(&pp, q);
        }
        let mut rng = Rng::new(0x5eed ^ p.len() as u64);
        for _ in 0..50 {
            let pt = random_point(vs, &mut rng);
            let x = p.eval_with(|v| pt[v.index()]);
            let y = f.eval_with(|v| pt[v.index()]);
            let scale = p.eval_abs_with(|v| pt[v.index()]).max(1e-300);
            assert!(
                (x - y).abs() <= 1e-12 * scale,
                "numeric mismatch {x} vs {y} (scale {scale})"
            );
        }
    }

    #[test]
    fn simple_products() {
        let (f, s, _) = check("x^2*y + x*y^2");
        assert_eq!(s, "x*y*(x + y)");
        assert!(f.proven_irreducible);
        assert_eq!(f.factors.len(), 3);
        let (_, s, _) = check("d3*d5*s4*(d4*s3 + c3*d5*s4)");
        assert_eq!(s, "d3*d5*s4*(c3*d5*s4 + d4*s3)");
        let (_, s, _) = check("s6*(c2*s3 - s2)");
        assert_eq!(s, "s6*(c2*s3 - s2)");
        let (_, s, _) = check("-6*s6");
        assert_eq!(s, "-6*s6");
        let (f, s, _) = check("0");
        assert_eq!(s, "0");
        assert!(f.is_zero());
        let (_, s, _) = check("7/2");
        assert_eq!(s, "7/2");
    }

    #[test]
    fn expanded_inputs_are_factored() {
        // The same products, multiplied out first (parse expands them anyway); spelled out to be
        // explicit about what factor() sees.
        let (_, s, _) = check("d3*d4*d5*s3*s4 + c3*d3*d5^2*s4^2");
        assert_eq!(s, "d3*d5*s4*(c3*d5*s4 + d4*s3)");
        let (_, s, _) = check("c2*s3*s6 - s2*s6");
        assert_eq!(s, "s6*(c2*s3 - s2)");
    }

    #[test]
    fn contents_repeats_and_linear_search() {
        // Content in a variable: (a2 + d4*c3) * (s1 + c1), no variable of degree 1 overall.
        let (f, _, _) = check("(a2 + d4*c3)*(s1 + c1)");
        assert_eq!(f.factors.len(), 2);
        assert!(f.proven_irreducible);
        // Repeated factors.
        let (f, s, _) = check("-3*(x + 1)^2*(y - 2)^3*x");
        assert_eq!(s, "-3*x*(y - 2)^3*(x + 1)^2");
        assert_eq!(f.constant, Rational::int(-3));
        // Two factors each of degree 1 in x and y: no content, square-free; needs the search.
        let (f, s, _) = check("(x + y + 1)*(x - y + 2)");
        assert_eq!(f.factors.len(), 2, "{s}");
        assert!(f.proven_irreducible);
        // With rational and integer contents in the coefficients.
        let (f, s, _) = check("(2*x*y + 3)*(3*x*y - z)/5");
        assert_eq!(f.factors.len(), 2, "{s}");
        assert_eq!(f.constant, Rational::new(1, 5).unwrap());
        let (f, _, _) = check("(2*x^2 + 3*y)*(3*x^2*y - 5*z + 1)*(x - y)");
        assert_eq!(f.factors.len(), 3);
        // A genuinely irreducible quadratic stays whole and is honest about it.
        let (f, _, _) = check("x^2 + y^2 + 1");
        assert_eq!(f.factors.len(), 1);
        assert!(!f.proven_irreducible);
    }

    #[test]
    fn trig_identity_cancellations() {
        // (1 - c1)(1 + c1) d2 = s1^2 d2
        let (_, s, _) = check("(1 - c1)*(1 + c1)*d2");
        assert_eq!(s, "d2*s1^2");
        // sin^2 + cos^2 of a sum of angles, times s3.
        let (_, s, _) = check("((c1*s2 + s1*c2)^2 + (c1*c2 - s1*s2)^2)*s3");
        assert_eq!(s, "s3");
        // c1^2 s2 (normal form (1 - s1^2) s2) comes back as c1^2.
        let (_, s, _) = check("c1^2*s2");
        assert_eq!(s, "c1^2*s2");
        let (_, s, _) = check("-c1^4*(s2 + c2)");
        assert_eq!(s, "-c1^4*(s2 + c2)");
        // cos(t1 + t2) * sin(t1 + t2) - its own expansion with c^2 rewritten: zero.
        // cos(t1 + t2) * c2, where c2^2 is rewritten and c2 no longer shows in the normal form.
        let (_, s, _) = check("(c1*c2 - s1*s2)*(1 - s1^2 - c1^2 + c2)");
        assert_eq!(s, "-c2*(s1*s2 - c1*c2)");
        let (_, s, _) = check("d5*c4*(d4*s3 + c3*d5*c4)");
        assert_eq!(s, "c4*d5*(c3*c4*d5 + d4*s3)");
        let (_, s, _) = check("c4^3*(d4*s3 + c3*d5*c4)");
        assert_eq!(s, "c4^3*(c3*c4*d5 + d4*s3)");
        let (_, s, _) = check("(1 + c1)*(s1 + c1*x)*(s2 - c2)");
        assert_eq!(s, "(s2 - c2)*(c1 + 1)*(c1*x + s1)", "half-angle factor");
        // sin(t2 + t3) * cos(t2 + t3) * d5: both hidden (c2^2 and c3^2 are rewritten).
        let (f, s, _) = check("(s2*c3 + c2*s3)*(c2*c3 - s2*s3)*d5");
        assert_eq!(f.factors.len(), 3, "{s}");
        // Two hidden factors in one joint with numeric coefficients (univariate after the
        // half-angle substitution): needs the quadratic search.
        let (f, s, _) = check("(s1 + 3*c1 - 2)*(5*c1 - 2)");
        assert_eq!(f.factors.len(), 2, "{s}");
        // s(a)c(a) forms: 2 s1 c1 (c1^2 - s1^2) = sin(4 t1)/2
        let (_, s, _) = check("2*s1*c1*(c1^2 - s1^2)");
        assert_eq!(s, "-2*c1*s1*(2*s1^2 - 1)");
    }

    /// `Rz(theta) Rx(pi/2)` as a polynomial matrix.
    fn link(vs: &mut VarSet, j: usize) -> Vec<Vec<Poly>> {
        let (s, c) = vs.sin_cos(j).unwrap();
        let (s, c) = (Poly::var(s), Poly::var(c));
        let z = Poly::zero();
        vec![
            vec![c.clone(), z.clone(), s.clone()],
            vec![s, z.clone(), -c],
            vec![z.clone(), Poly::one(), z],
        ]
    }

    #[test]
    fn spherical_wrist_determinant() {
        let mut vs = VarSet::new();
        let r4 = link(&mut vs, 4);
        let r5 = link(&mut vs, 5);
        let r6 = link(&mut vs, 6);
        let r45 = mat_mul(&r4, &r5).unwrap();
        let r456 = mat_mul(&r45, &r6).unwrap();
        // Standard D-H: the axis of joint i+1 is z_i, so z4, z5, z6 are the axes of joints 5, 6
        // and 7 (seen from frame 3), and the block is singular when the middle one, joint 6,
        // aligns the outer two: the determinant is +-s6.
        let col = |m: &Vec<Vec<Poly>>| [m[0][2].clone(), m[1][2].clone(), m[2][2].clone()];
        let (z4, z5, z6) = (col(&r4), col(&r45), col(&r456));
        let mat: Vec<Vec<Poly>> = (0..3)
            .map(|i| vec![z4[i].clone(), z5[i].clone(), z6[i].clone()])
            .collect();
        let d = determinant(&mat, &vs).unwrap();
        let f = factor(&d, &vs).unwrap();
        check_against(&d, &f, &vs);
        let shown = f.display(&vs).to_string();
        assert!(shown == "s6" || shown == "-s6", "{shown}");
        // And numerically against the rotation matrices at an angle.
        let (t4, t5, t6) = (0.3f64, 1.1f64, -0.7f64);
        let rz_rx = |t: f64| {
            [
                [t.cos(), 0.0, t.sin()],
                [t.sin(), 0.0, -t.cos()],
                [0.0, 1.0, 0.0],
            ]
        };
        let mm = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
            let mut o = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    o[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
                }
            }
            o
        };
        let a4 = rz_rx(t4);
        let a45 = mm(a4, rz_rx(t5));
        let a456 = mm(a45, rz_rx(t6));
        let z = |m: [[f64; 3]; 3]| [m[0][2], m[1][2], m[2][2]];
        let (u, v, w) = (z(a4), z(a45), z(a456));
        let det = u[0] * (v[1] * w[2] - v[2] * w[1]) - v[0] * (u[1] * w[2] - u[2] * w[1])
            + w[0] * (u[1] * v[2] - u[2] * v[1]);
        let sign = if shown.starts_with('-') { -1.0 } else { 1.0 };
        assert!((det - sign * t6.sin()).abs() < 1e-12, "{det} vs {shown}");
        assert!(t6.sin().abs() > 0.5);
    }

    #[test]
    fn random_products_round_trip() {
        let mut rng = Rng::new(42);
        let names = ["s1", "c1", "s2", "c2", "s3", "c3", "d1", "d3", "a2"];
        for round in 0..40 {
            let mut vs = VarSet::new();
            for n in names {
                super::super::testutil::var(&mut vs, n);
            }
            let ids: Vec<VarId> = names.iter().map(|n| vs.lookup(n).unwrap()).collect();
            let nf = int(&mut rng, 1, 3);
            let mut p = Poly::constant(Rational::int(int(&mut rng, -4, 4).max(1)));
            for _ in 0..nf {
                // A random linear or bilinear factor with small integer coefficients.
                let mut f = Poly::int(int(&mut rng, -2, 2));
                for _ in 0..int(&mut rng, 1, 3) {
                    let a = Poly::var(ids[int(&mut rng, 0, 8) as usize]);
                    let b = if int(&mut rng, 0, 1) == 1 {
                        Poly::var(ids[int(&mut rng, 0, 8) as usize])
                    } else {
                        Poly::one()
                    };
                    let c = Rational::int(int(&mut rng, -3, 3));
                    f = f
                        .checked_add(&a.checked_mul(&b).unwrap().checked_scale(c).unwrap())
                        .unwrap();
                }
                p = p.checked_mul(&f).unwrap();
            }
            let f = factor(&p, &vs).unwrap();
            check_against(&p, &f, &vs);
            let again = factor(&p, &vs).unwrap();
            assert_eq!(f, again, "round {round}: not deterministic");
            let plain = factor_plain(&p).unwrap();
            assert_eq!(plain.expand().unwrap(), p, "round {round}");
        }
    }

    #[test]
    fn huge_coefficients_do_not_panic() {
        let mut vs = VarSet::new();
        let x = parse("x", &mut vs);
        let y = parse("y", &mut vs);
        let big = Poly::constant(Rational::from_i128(1i128 << 100).unwrap());
        // (2^100 x + y)(x + 2^100 y) overflows while being formed: an error value.
        let a = x.checked_mul(&big).unwrap().checked_add(&y).unwrap();
        let b = y.checked_mul(&big).unwrap().checked_add(&x).unwrap();
        assert_eq!(a.checked_mul(&b), Err(PolyError::Overflow));
        // Large but representable inputs factor (or stay whole) without panicking.
        let c = Poly::constant(Rational::from_i128((1i128 << 62) + 1).unwrap());
        let p = x
            .checked_mul(&c)
            .unwrap()
            .checked_add(&y.checked_pow(3).unwrap())
            .unwrap();
        let q = y
            .checked_mul(&c)
            .unwrap()
            .checked_sub(&x.checked_pow(2).unwrap())
            .unwrap();
        let pq = p.checked_mul(&q).unwrap();
        let f = factor(&pq, &vs).unwrap();
        assert_eq!(f.expand().unwrap(), pq);
        assert_eq!(f.factors.len(), 2, "{}", f.display(&vs));
        let near_max = Poly::constant(Rational::from_i128(i128::MAX).unwrap());
        let r = x
            .checked_mul(&near_max)
            .unwrap()
            .checked_add(&y.checked_mul(&y).unwrap())
            .unwrap();
        let rx = r
            .checked_mul(&x.checked_add(&Poly::one()).unwrap())
            .unwrap();
        let f = factor(&rx, &vs).unwrap();
        assert_eq!(f.expand().unwrap(), rx);
        // Huge coefficients with the identity: (2^100 c1 + s1)^2 overflows in the reduction.
        let mut vs = VarSet::new();
        let t = parse("(s1 + c1)*(s1 - c1)", &mut vs);
        let hc = parse("c1", &mut vs)
            .checked_mul(&big)
            .unwrap()
            .checked_add(&parse("s1", &mut vs))
            .unwrap();
        let res = factor(&hc.checked_pow(2).unwrap_or(hc.clone()), &vs);
        assert!(matches!(res, Ok(_) | Err(PolyError::Overflow)));
        let f = factor(&t.checked_mul(&hc).unwrap(), &vs).unwrap();
        check_against(&t.checked_mul(&hc).unwrap(), &f, &vs);
    }

    /// Cross product of polynomial 3-vectors.
    fn cross(a: &[Poly; 3], b: &[Poly; 3]) -> [Poly; 3] {
        let m = |x: &Poly, y: &Poly| x.checked_mul(y).unwrap();
        let d = |i: usize, j: usize| m(&a[i], &b[j]).checked_sub(&m(&a[j], &b[i])).unwrap();
        [d(1, 2), d(2, 0), d(0, 1)]
    }

    /// The JACO2 chain (standard D-H, alpha_i = pi/2 for the six links used, a = 0, lengths
    /// d1, d3, d4, d5 symbolic, d2 = d6 = 0): the joint axes z_0..z_6 and origins o_0..o_6.
    fn jaco2_chain(vs: &mut VarSet) -> (Vec<[Poly; 3]>, Vec<[Poly; 3]>) {
        let ds: Vec<Option<VarId>> = [Some("d1"), None, Some("d3"), Some("d4"), Some("d5"), None]
            .iter()
            .map(|n| n.map(|n| vs.length(n).unwrap()))
            .collect();
        let mut rot: Vec<Vec<Poly>> = (0..3)
            .map(|i| (0..3).map(|j| Poly::int((i == j) as i64)).collect())
            .collect();
        let mut origin = [Poly::zero(), Poly::zero(), Poly::zero()];
        let (mut axes, mut origins) = (Vec::new(), Vec::new());
        for (j, d) in ds.iter().enumerate() {
            axes.push([rot[0][2].clone(), rot[1][2].clone(), rot[2][2].clone()]);
            origins.push(origin.clone());
            // o_{j+1} = o_j + R_j [0, 0, d_{j+1}], R_{j+1} = R_j Rz(theta) Rx(pi/2).
            if let Some(d) = d {
                for i in 0..3 {
                    let step = rot[i][2].checked_mul(&Poly::var(*d)).unwrap();
                    origin[i] = origin[i].checked_add(&step).unwrap();
                }
            }
            rot = mat_mul(&rot, &link(vs, j + 1)).unwrap();
            rot = rot
                .iter()
                .map(|r| r.iter().map(|x| x.trig_reduce(vs).unwrap()).collect())
                .collect();
        }
        axes.push([rot[0][2].clone(), rot[1][2].clone(), rot[2][2].clone()]);
        origins.push(origin);
        (axes, origins)
    }

    /// Columns `z_{i-1} x (p - o_{i-1})` (reduced) for the given 1-based joints.
    fn linear_columns(
        vs: &VarSet,
        axes: &[[Poly; 3]],
        origins: &[[Poly; 3]],
        p: &[Poly; 3],
        joints: &[usize],
    ) -> Vec<[Poly; 3]> {
        joints
            .iter()
            .map(|&i| {
                let r = [0, 1, 2].map(|k| p[k].checked_sub(&origins[i - 1][k]).unwrap());
                cross(&axes[i - 1], &r).map(|x| x.trig_reduce(vs).unwrap())
            })
            .collect()
    }

    /// The position Jacobian of the JACO2 wrist centre (o5) for joints 1-4, and the factored
    /// 3x3 minors.
    #[test]
    fn jaco2_wrist_centre_minors() {
        let mut vs = VarSet::new();
        let (axes, origins) = jaco2_chain(&mut vs);
        let cols = linear_columns(&vs, &axes, &origins, &origins[5], &[1, 2, 3, 4]);
        let mut shown = Vec::new();
        let mut sum_sq = Poly::zero();
        for skip in 0..4 {
            let keep: Vec<usize> = (0..4).filter(|&k| k != skip).collect();
            let m: Vec<Vec<Poly>> = (0..3)
                .map(|r| keep.iter().map(|&k| cols[k][r].clone()).collect())
                .collect();
            let d = determinant(&m, &vs).unwrap();
            let f = factor(&d, &vs).unwrap();
            check_against(&d, &f, &vs);
            assert!(f.proven_irreducible);
            sum_sq = sum_sq.checked_add(&d.checked_pow(2).unwrap()).unwrap();
            shown.push(f.display(&vs).to_string());
        }
        // Minors without joint 1, 2, 3, 4 in turn. Dropping joint 4 leaves the spherical shoulder, which only turns the wrist centre
        // about a point: that minor vanishes identically. Pin the texts so a change of normal
        // form or order is noticed.
        assert_eq!(
            shown,
            [
                "d3*d5*s4*(c3*d5*s4 + d4*s3)",
                "-d3*d5*s2*s4*(d5*s3*s4 - c3*d4)",
                "d3*d5*s4*(c2*c3*d5*s4 + c2*d4*s3 - c4*d5*s2 + d3*s2)",
                "0",
            ]
        );
        // det(J J^T) by Cauchy-Binet: the sum of the squared minors.
        let g = factor(&sum_sq, &vs).unwrap();
        check_against(&sum_sq, &g, &vs);
        assert!(g.display(&vs).to_string().starts_with("d3^2*d5^2*s4^2*("));
        assert_eq!(g.factors.len(), 4);
        // A product of two minors whose factors share c3: hidden in the normal form, recovered
        // by the half-angle step.
        let m0 = parse("c3*d5*s4 + d4*s3", &mut vs);
        let m1 = parse("d5*s3*s4 - c3*d4", &mut vs);
        let prod = m0
            .checked_mul(&m1)
            .unwrap()
            .checked_mul(&parse("s2*d3", &mut vs))
            .unwrap();
        let f = factor(&prod, &vs).unwrap();
        check_against(&prod, &f, &vs);
        assert_eq!(
            f.display(&vs).to_string(),
            "d3*s2*(c3*d5*s4 + d4*s3)*(d5*s3*s4 - c3*d4)"
        );
    }

    /// The 6x6 geometric Jacobian at the wrist centre with joint 3 locked: block triangular,
    /// so its determinant is (position minor of joints 1, 2, 4) * (wrist determinant, +-s6).
    #[test]
    fn jaco2_locked_elbow_jacobian_determinant() {
        let mut vs = VarSet::new();
        let (axes, origins) = jaco2_chain(&mut vs);
        let joints = [1, 2, 4, 5, 6, 7];
        let lin = linear_columns(&vs, &axes, &origins, &origins[5], &joints);
        let j6: Vec<Vec<Poly>> = (0..6)
            .map(|r| {
                joints
                    .iter()
                    .enumerate()
                    .map(|(k, &i)| {
                        if r < 3 {
                            lin[k][r].clone()
                        } else {
                            axes[i - 1][r - 3].clone()
                        }
                    })
                    .collect()
            })
            .collect();
        let d = determinant(&j6, &vs).unwrap();
        let f = factor(&d, &vs).unwrap();
        check_against(&d, &f, &vs);
        let shown = f.display(&vs).to_string();
        // The minor of joints 1, 2, 4 (see `jaco2_wrist_centre_minors`) times s6.
        assert_eq!(
            shown,
            "d3*d5*s4*s6*(c2*c3*d5*s4 + c2*d4*s3 - c4*d5*s2 + d3*s2)"
        );
    }

    #[test]
    fn hidden_trig_products_are_mostly_recovered() {
        let mut rng = Rng::new(99);
        let names = ["s1", "c1", "s2", "c2", "d1", "d3"];
        let mut ok = 0;
        let mut tot = 0;
        let t0 = std::time::Instant::now();
        for _ in 0..200 {
            let mut vs = VarSet::new();
            for n in names {
                var(&mut vs, n);
            }
            let ids: Vec<VarId> = names.iter().map(|n| vs.lookup(n).unwrap()).collect();
            let mut p = Poly::one();
            let nf = int(&mut rng, 2, 3);
            let mut count = 0;
            let mut orig: Vec<String> = Vec::new();
            for _ in 0..nf {
                let mut f = Poly::int(int(&mut rng, -2, 2));
                for _ in 0..int(&mut rng, 2, 3) {
                    let a = Poly::var(ids[int(&mut rng, 0, 5) as usize]);
                    let b = if int(&mut rng, 0, 2) == 0 {
                        Poly::var(ids[int(&mut rng, 0, 5) as usize])
                    } else {
                        Poly::one()
                    };
                    f = f
                        .checked_add(
                            &a.checked_mul(&b)
                                .unwrap()
                                .checked_scale(Rational::int(int(&mut rng, -3, 3)))
                                .unwrap(),
                        )
                        .unwrap();
                }
                let fr = f.trig_reduce(&vs).unwrap();
                if fr.is_constant() {
                    continue;
                }
                count += factor(&fr, &vs)
                    .unwrap()
                    .factors
                    .iter()
                    .map(|x| x.1)
                    .sum::<u32>();
                orig.push(factor(&fr, &vs).unwrap().display(&vs).to_string());
                p = p.checked_mul(&fr).unwrap();
            }
            let f = factor(&p, &vs).unwrap();
            let n: u32 = f.factors.iter().map(|x| x.1).sum();
            tot += 1;
            check_against(&p, &f, &vs);
            if n >= count {
                ok += 1;
            } else {
                eprintln!("not fully split: {orig:?} -> {}", f.display(&vs));
            }
        }
        // Known misses: factors that become quadratic in every variable after the substitution
        // (e.g. `(3*c1 - c2 - 2)` against another factor in c1 and c2).
        assert!(ok * 100 >= tot * 97, "{ok}/{tot} in {:?}", t0.elapsed());
    }
}
