//! The LQ factorisation of a 6xN Jacobian, and what the strategies need from it without an
//! SVD: the smallest (and largest) singular value, `det(J J^T)`, the pseudo-inverse, the
//! null-space projector and the adjugate of `J J^T`.
//!
//! `J = L Q` by six Householder reflections from the right (`L` 6x6 lower triangular, `Q` 6xN
//! with orthonormal rows), so `J J^T = L L^T`, the singular values of `L` are those of `J`,
//! `J^+ = J^T (J J^T)^-1 = Q^T L^-1` and `I - J^+ J = I - Q^T Q`. Working on `L` rather than on
//! `J J^T` keeps the accuracy of the small singular values (forming `J J^T` would square the
//! condition number).
//!
//! - `sigma_min`: subspace inverse iteration on `L L^T` (a block of three vectors, two
//!   triangular solves each, Rayleigh-Ritz on the block; seeded with LINPACK-style growth
//!   vectors or the previous step's vector), the value taken as `|L^T u|` for the converged
//!   unit vector `u`: the error is second order in the error of `u`, and the result agrees
//!   with an SVD to ~1e-12 relative on ordinary configurations, and to the rounding level
//!   `~1e-16 sigma_max` at singular ones.
//! - `adj(J J^T) x = adj(L)^T adj(L) x`, with `adj(L) = det(L) L^-1` applied by a
//!   division-free substitution (products of the diagonal instead of divisions by it): an
//!   exact polynomial in the entries of `L`, finite (and exactly zero where it should be) at
//!   exact singularities.
//!
//! Everything is fixed-size (arrays on the stack); nothing allocates. `N >= 6` is required
//! (checked at compile time).

// Index loops mirror the formulas (triangular solves, Householder steps); `!(x > t)` is the
// NaN-safe form of the tests (true for NaN).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::pose::Jacobian;

/// [`Lq::rcond`] `<= PINV_RCOND` makes [`Lq::pinv`] refuse: `J J^T` is numerically singular
/// (the pseudo-inverse would amplify rounding by more than about `1 / PINV_RCOND`).
pub const PINV_RCOND: f64 = 1e-13;

/// The pseudo-inverse does not exist: `J J^T` is (numerically) singular.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularJjt {
    /// [`Lq::rcond`]: a lower bound of `sigma_min / sigma_max` (0 when exact).
    pub rcond: f64,
}

/// The smallest singular value of `J` and its left singular vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaMin {
    /// `sigma_min(J) >= 0`.
    pub sigma: f64,
    /// The unit left singular vector `u` (`J J^T u = sigma^2 u`), up to sign.
    pub u: [f64; 6],
    /// Inverse-iteration steps taken.
    pub iterations: usize,
}

/// `J = L Q`: the LQ factorisation of a 6xN Jacobian (`N >= 6`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lq<const N: usize> {
    /// `L`, lower triangular, row-major.
    l: [[f64; 6]; 6],
    /// Householder vectors `v_k` (zero before entry `k`): `H_k = I - beta_k v_k v_k^T`.
    v: [[f64; N]; 6],
    /// `beta_k = 2 / |v_k|^2` (0 for an identity reflection).
    beta: [f64; 6],
}

impl<const N: usize> Lq<N> {
    const AT_LEAST_SIX: () = assert!(N >= 6, "the LQ factorisation needs N >= 6 joints");

    /// Factors `j` (rows `[v; w]`, columns joints). Total: finite input gives finite output.
    pub fn new(j: &Jacobian<f64, N>) -> Lq<N> {
        #[allow(clippy::let_unit_value, reason = "forces the compile-time check")]
        let () = Self::AT_LEAST_SIX;
        let mut a = *j;
        let mut v = [[0.0; N]; 6];
        let mut beta = [0.0; 6];
        for k in 0..6 {
            // Reflect row k's tail a[k][k..] onto -sign(a_kk) |tail| e_k.
            let norm = a[k][k..].iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm == 0.0 {
                continue;
            }
            let alpha = if a[k][k] >= 0.0 { -norm } else { norm };
            let vk = &mut v[k];
            vk[k..].copy_from_slice(&a[k][k..]);
            vk[k] -= alpha;
            let vv: f64 = vk[k..].iter().map(|x| x * x).sum();
            if vv == 0.0 {
                continue;
            }
            let b = 2.0 / vv;
            beta[k] = b;
            for row in a.iter_mut().skip(k) {
                let dot: f64 = row[k..].iter().zip(&vk[k..]).map(|(x, y)| x * y).sum();
                let f = b * dot;
                for (x, y) in row[k..].iter_mut().zip(&vk[k..]) {
                    *x -= f * y;
                }
            }
            a[k][k] = alpha;
            for x in a[k][k + 1..].iter_mut() {
                *x = 0.0;
            }
        }
        let mut l = [[0.0; 6]; 6];
        for (r, row) in l.iter_mut().enumerate() {
            row[..=r].copy_from_slice(&a[r][..=r]);
        }
        Lq { l, v, beta }
    }

    /// The lower-triangular factor `L` (`J J^T = L L^T`), row-major.
    pub fn l(&self) -> &[[f64; 6]; 6] {
        &self.l
    }

    /// `det(L)` (its sign depends on the reflections; `det(J J^T) = det(L)^2`).
    pub fn det_l(&self) -> f64 {
        (0..6).map(|k| self.l[k][k]).product()
    }

    /// `det(J J^T) >= 0`: the manipulability squared.
    pub fn det_jjt(&self) -> f64 {
        let d = self.det_l();
        d * d
    }

    /// A lower bound of `sigma_min / sigma_max` (within a factor 6 of it): `1 / (|L|_F |L^-1|_F)`,
    /// 0 for a singular `L`. (The ratio of the extreme diagonal entries, the cheaper estimate,
    /// does not reveal the rank of a triangular factor without pivoting: at an exact
    /// singularity of the JACO2 it gave 1.06e-13 where the ratio is 5e-17.)
    pub fn rcond(&self) -> f64 {
        let l = &self.l;
        let norm2: f64 = l.iter().flatten().map(|v| v * v).sum();
        // |L^-1|_F^2, column by column of L^-1 (forward substitution on the unit vectors).
        let mut inv2 = 0.0;
        for c in 0..6 {
            let mut x = [0.0; 6];
            for i in c..6 {
                let rhs = if i == c { 1.0 } else { 0.0 };
                let acc: f64 = (c..i).map(|k| l[i][k] * x[k]).sum();
                x[i] = (rhs - acc) / l[i][i];
                inv2 += x[i] * x[i];
            }
        }
        let r = 1.0 / (norm2 * inv2).sqrt();
        if r.is_finite() { r } else { 0.0 }
    }

    /// `H_k x` in place.
    #[inline]
    fn reflect(&self, k: usize, x: &mut [f64; N]) {
        let (vk, b) = (&self.v[k], self.beta[k]);
        if b == 0.0 {
            return;
        }
        let dot: f64 = x[k..].iter().zip(&vk[k..]).map(|(a, c)| a * c).sum();
        let f = b * dot;
        for (a, c) in x[k..].iter_mut().zip(&vk[k..]) {
            *a -= f * c;
        }
    }

    /// `Q^T y` (an N-vector in the row space of `J`).
    pub fn q_transpose(&self, y: &[f64; 6]) -> [f64; N] {
        let mut x = [0.0; N];
        x[..6].copy_from_slice(y);
        for k in (0..6).rev() {
            self.reflect(k, &mut x);
        }
        x
    }

    /// `Q x` (the coordinates of `x`'s row-space part).
    pub fn q(&self, x: &[f64; N]) -> [f64; 6] {
        let mut z = *x;
        for k in 0..6 {
            self.reflect(k, &mut z);
        }
        core::array::from_fn(|i| z[i])
    }

    /// `(I - J^+ J) x = (I - Q^T Q) x`: the projection onto the null space of `J` (exact for any
    /// `J`, singular or not: it projects out the span of `Q`'s rows).
    pub fn null_project(&self, x: &[f64; N]) -> [f64; N] {
        let mut z = *x;
        for k in 0..6 {
            self.reflect(k, &mut z);
        }
        for zi in z.iter_mut().take(6) {
            *zi = 0.0;
        }
        for k in (0..6).rev() {
            self.reflect(k, &mut z);
        }
        z
    }

    /// `L^-1 x` (forward substitution), or `None` if [`Lq::rcond`] is not above `PINV_RCOND`.
    fn solve_l(&self, x: &[f64; 6]) -> Result<[f64; 6], SingularJjt> {
        let rcond = self.rcond();
        if !(rcond > PINV_RCOND) {
            return Err(SingularJjt { rcond });
        }
        let mut z = [0.0; 6];
        for i in 0..6 {
            let acc: f64 = (0..i).map(|j| self.l[i][j] * z[j]).sum();
            z[i] = (x[i] - acc) / self.l[i][i];
        }
        Ok(z)
    }

    /// `J^+ x = J^T (J J^T)^-1 x = Q^T L^-1 x` (the minimum-norm solution of `J dq = x`).
    ///
    /// Errors: `J J^T` numerically singular (`rcond <= PINV_RCOND`).
    pub fn pinv(&self, x: &[f64; 6]) -> Result<[f64; N], SingularJjt> {
        Ok(self.q_transpose(&self.solve_l(x)?))
    }

    /// The explicit pseudo-inverse `J^+` (N x 6, row-major).
    ///
    /// Errors: `J J^T` numerically singular.
    pub fn pinv_matrix(&self) -> Result<[[f64; 6]; N], SingularJjt> {
        let mut p = [[0.0; 6]; N];
        for c in 0..6 {
            let mut e = [0.0; 6];
            e[c] = 1.0;
            let col = self.pinv(&e)?;
            for (row, x) in p.iter_mut().zip(col) {
                row[c] = x;
            }
        }
        Ok(p)
    }

    /// `(J J^T + lambda2 I)^-1 x` by a Cholesky factorisation of `L L^T + lambda2 I`; `None` if
    /// that is not numerically positive definite (only possible for `lambda2 <= 0`).
    pub fn solve_damped(&self, lambda2: f64, x: &[f64; 6]) -> Option<[f64; 6]> {
        let l = &self.l;
        // m = L L^T + lambda2 I (lower triangle is enough).
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..=i {
                let s: f64 = (0..=j).map(|k| l[i][k] * l[j][k]).sum();
                m[i][j] = s + if i == j { lambda2 } else { 0.0 };
            }
        }
        let scale = (0..6).map(|i| m[i][i].abs()).fold(0.0, f64::max);
        // Cholesky m = c c^T.
        let mut c = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..=i {
                let s = m[i][j] - (0..j).map(|k| c[i][k] * c[j][k]).sum::<f64>();
                if i == j {
                    if !(s > scale * 1e-15) {
                        return None;
                    }
                    c[i][i] = s.sqrt();
                } else {
                    c[i][j] = s / c[j][j];
                }
            }
        }
        let mut z = [0.0; 6];
        for i in 0..6 {
            let acc: f64 = (0..i).map(|j| c[i][j] * z[j]).sum();
            z[i] = (x[i] - acc) / c[i][i];
        }
        let mut y = [0.0; 6];
        for i in (0..6).rev() {
            let acc: f64 = (i + 1..6).map(|j| c[j][i] * y[j]).sum();
            y[i] = (z[i] - acc) / c[i][i];
        }
        Some(y)
    }

    /// `adj(L) x = det(L) L^-1 x`, division-free (finite and exact polynomial at `det = 0`).
    pub fn adj_l(&self, x: &[f64; 6]) -> [f64; 6] {
        let l = &self.l;
        let d = |from: usize, to: usize| -> f64 { (from..to).map(|k| l[k][k]).product() };
        // zh_i = (prod_{k<=i} l_kk) z_i with z = L^-1 x:
        // zh_i = (prod_{k<i} l_kk) x_i - sum_{j<i} l_ij zh_j prod_{j<k<i} l_kk.
        let mut zh = [0.0; 6];
        for i in 0..6 {
            let mut acc = d(0, i) * x[i];
            for j in 0..i {
                acc -= l[i][j] * zh[j] * d(j + 1, i);
            }
            zh[i] = acc;
        }
        core::array::from_fn(|i| zh[i] * d(i + 1, 6))
    }

    /// `adj(L)^T x = adj(L^T) x = det(L) L^-T x`, division-free.
    pub fn adj_l_transpose(&self, x: &[f64; 6]) -> [f64; 6] {
        let l = &self.l;
        let d = |from: usize, to: usize| -> f64 { (from..to).map(|k| l[k][k]).product() };
        // yh_i = (prod_{k>=i} l_kk) y_i with y = L^-T x (back substitution):
        // yh_i = (prod_{k>i} l_kk) x_i - sum_{j>i} l_ji yh_j prod_{i<k<j} l_kk.
        let mut yh = [0.0; 6];
        for i in (0..6).rev() {
            let mut acc = d(i + 1, 6) * x[i];
            for j in i + 1..6 {
                acc -= l[j][i] * yh[j] * d(i + 1, j);
            }
            yh[i] = acc;
        }
        core::array::from_fn(|i| yh[i] * d(0, i))
    }

    /// `adj(J J^T) x = adj(L L^T) x = adj(L)^T adj(L) x` (equal to `det(J J^T) (J J^T)^-1 x`
    /// where that exists; finite everywhere).
    pub fn adj_jjt(&self, x: &[f64; 6]) -> [f64; 6] {
        self.adj_l_transpose(&self.adj_l(x))
    }

    /// `L^T x`.
    #[inline]
    fn lt(&self, x: &[f64; 6]) -> [f64; 6] {
        core::array::from_fn(|i| (i..6).map(|r| self.l[r][i] * x[r]).sum())
    }

    /// `L x`.
    #[inline]
    fn lmul(&self, x: &[f64; 6]) -> [f64; 6] {
        core::array::from_fn(|i| (0..=i).map(|c| self.l[i][c] * x[c]).sum())
    }

    /// The smallest singular value of `J` (and its left singular vector), by subspace
    /// inverse iteration on `L L^T` with a block of three vectors and Rayleigh-Ritz
    /// projection: the smallest Ritz value converges like `(sigma_6 / sigma_3)^(4k)`, so a
    /// close second-smallest singular value does not slow it down. `start` (e.g. the previous
    /// control step's `u`) seeds the block; `None` seeds it with LINPACK-style growth vectors.
    /// The value is `|L^T u|` for the final Ritz vector `u`.
    pub fn sigma_min(&self, start: Option<&[f64; 6]>) -> SigmaMin {
        let l = &self.l;
        let scale = (0..6).map(|k| l[k][k].abs()).fold(0.0, f64::max);
        let fallback = SigmaMin {
            sigma: 0.0,
            u: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            iterations: 0,
        };
        if !(scale > 0.0) || !scale.is_finite() {
            return fallback;
        }
        // Pivots guarded against exact zeros (a perturbation of relative size ~1e-24, far
        // below rounding of the result; the value is taken with the true L).
        let tiny = scale * f64::EPSILON * f64::EPSILON.sqrt();
        let piv: [f64; 6] = core::array::from_fn(|k| {
            let d = l[k][k];
            if d.abs() < tiny {
                if d < 0.0 { -tiny } else { tiny }
            } else {
                d
            }
        });
        // L^T y = b by back substitution.
        let back = |b: &[f64; 6]| -> [f64; 6] {
            let mut y = [0.0; 6];
            for i in (0..6).rev() {
                let acc: f64 = (i + 1..6).map(|j| l[j][i] * y[j]).sum();
                y[i] = (b[i] - acc) / piv[i];
            }
            y
        };
        // (L L^T)^-1 x: L z = x (forward), normalise, L^T y = z (back).
        let solve = |x: &[f64; 6]| -> [f64; 6] {
            let mut z = [0.0; 6];
            for i in 0..6 {
                let acc: f64 = (0..i).map(|j| l[i][j] * z[j]).sum();
                z[i] = (x[i] - acc) / piv[i];
            }
            normalize(&mut z);
            back(&z)
        };
        // The block: the start (or a growth vector: L^T y = b with b_i = +-1 picked to make
        // |y_i| grow, LINPACK's estimator, rich in the smallest singular direction), then
        // two more growth-style vectors.
        let growth = |flip: bool| -> [f64; 6] {
            let mut y = [0.0; 6];
            for i in (0..6).rev() {
                let acc: f64 = (i + 1..6).map(|j| l[j][i] * y[j]).sum();
                let b = if (acc > 0.0) != (flip && i % 2 == 0) {
                    -1.0
                } else {
                    1.0
                };
                y[i] = (b - acc) / piv[i];
            }
            y
        };
        let first = match start {
            Some(s) if s.iter().all(|v| v.is_finite()) && s.iter().any(|v| *v != 0.0) => *s,
            _ => growth(false),
        };
        let kmin = (0..6).fold(0, |k, i| if l[i][i].abs() < l[k][k].abs() { i } else { k });
        let mut e = [0.0; 6];
        e[kmin] = 1.0;
        let mut x = [first, growth(true), back(&e)];
        if !orthonormalize(&mut x) {
            return fallback;
        }
        let (lambda, u, iterations) = self.ritz_block(solve, x, true, tiny * tiny);
        SigmaMin {
            sigma: lambda.max(0.0).sqrt(),
            u,
            iterations,
        }
    }

    /// The largest singular value of `J` and its left singular vector, by block power
    /// iteration on `L L^T` with Rayleigh-Ritz (as [`Lq::sigma_min`]; used by the
    /// inverse-condition-number cost).
    pub fn sigma_max(&self) -> (f64, [f64; 6]) {
        // Start from the three rows of L with the largest norms.
        let mut rows = [0usize, 1, 2, 3, 4, 5];
        let norms: [f64; 6] = core::array::from_fn(|r| self.l[r].iter().map(|x| x * x).sum());
        rows.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
        let mut x = [[0.0; 6]; 3];
        for (xi, &r) in x.iter_mut().zip(&rows) {
            xi[r] = 1.0;
        }
        let apply = |v: &[f64; 6]| self.lmul(&self.lt(v));
        let (lambda, u, _) = self.ritz_block(apply, x, false, 0.0);
        (lambda.max(0.0).sqrt(), u)
    }

    /// Subspace iteration with a block of three vectors: `Y = apply(X)`, orthonormalise,
    /// Rayleigh-Ritz with `B = (L^T Y)^T (L^T Y)`; returns the smallest (or largest) Ritz
    /// value as `|L^T u|^2`, its vector and the iterations, stopping when the value changes
    /// by less than `1e-15` relative (`floor` absolute) or after 100 iterations.
    fn ritz_block(
        &self,
        apply: impl Fn(&[f64; 6]) -> [f64; 6],
        mut x: [[f64; 6]; 3],
        smallest: bool,
        floor: f64,
    ) -> (f64, [f64; 6], usize) {
        if !orthonormalize(&mut x) {
            return (0.0, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0);
        }
        let mut lambda = f64::INFINITY;
        let mut u = x[0];
        let mut iterations = 0;
        for _ in 0..100 {
            let mut y = [apply(&x[0]), apply(&x[1]), apply(&x[2])];
            if !orthonormalize(&mut y) {
                break;
            }
            let w = [self.lt(&y[0]), self.lt(&y[1]), self.lt(&y[2])];
            let mut b = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    b[i][j] = (0..6).map(|k| w[i][k] * w[j][k]).sum();
                }
            }
            let (vals, vecs) = jacobi3(b);
            let mut order = [0, 1, 2];
            order.sort_by(|&a, &c| {
                if smallest {
                    vals[a].total_cmp(&vals[c])
                } else {
                    vals[c].total_cmp(&vals[a])
                }
            });
            x = order.map(|c| core::array::from_fn(|k| (0..3).map(|i| y[i][k] * vecs[i][c]).sum()));
            if !normalize(&mut x[0]) {
                break;
            }
            iterations += 1;
            let next = norm2(&self.lt(&x[0]));
            let done = (lambda - next).abs() <= 1e-15 * next.max(floor);
            lambda = next;
            u = x[0];
            if done {
                break;
            }
        }
        if !lambda.is_finite() {
            lambda = norm2(&self.lt(&u));
        }
        (lambda, u, iterations)
    }
}

/// `|x|^2`.
#[inline]
fn norm2(x: &[f64; 6]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// Scales `x` to unit length; `false` (and `x` untouched) if its norm is zero or not finite.
#[inline]
pub(super) fn normalize(x: &mut [f64; 6]) -> bool {
    let n = norm2(x).sqrt();
    if !(n > 0.0) || !n.is_finite() {
        return false;
    }
    for v in x.iter_mut() {
        *v /= n;
    }
    true
}

/// Orthonormalises the three vectors in place (modified Gram-Schmidt, twice); a vector that
/// collapses (rounding: the block converged onto fewer directions) is replaced by a unit
/// vector orthogonal to the others. `false` only if nothing finite is left.
fn orthonormalize(x: &mut [[f64; 6]; 3]) -> bool {
    for i in 0..3 {
        let before = norm2(&x[i]).sqrt();
        for _ in 0..2 {
            for j in 0..i {
                let d: f64 = (0..6).map(|k| x[i][k] * x[j][k]).sum();
                for k in 0..6 {
                    x[i][k] -= d * x[j][k];
                }
            }
        }
        let after = norm2(&x[i]).sqrt();
        if !(after > 1e-8 * before) || !after.is_finite() {
            // Replace by the unit vector e_c with the largest component left after projection.
            let mut found = false;
            for c in 0..6 {
                let mut v = [0.0; 6];
                v[c] = 1.0;
                for _ in 0..2 {
                    for j in 0..i {
                        let d: f64 = (0..6).map(|k| v[k] * x[j][k]).sum();
                        for k in 0..6 {
                            v[k] -= d * x[j][k];
                        }
                    }
                }
                if norm2(&v) > 0.25 {
                    x[i] = v;
                    found = true;
                    break;
                }
            }
            if !found {
                return false;
            }
        }
        if !normalize(&mut x[i]) {
            return false;
        }
    }
    true
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3x3 matrix by cyclic Jacobi
/// rotations.
fn jacobi3(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if !(off > f64::EPSILON * 1e-3 * diag) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A <- J^T A J with the rotation in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// `sigma_min(J)` without an SVD (LQ factorisation, then inverse iteration): see [`Lq`].
pub fn sigma_min<const N: usize>(j: &Jacobian<f64, N>) -> f64 {
    Lq::new(j).sigma_min(None).sigma
}
