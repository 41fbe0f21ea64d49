//! One damped-least-squares control step, as a controller runs it: no SVD, no factorisation of
//! `J` itself, only the 6x6 Gram matrix `G = J J^T` and its inverse.
//!
//! The inverse `H = G^-1` is formed explicitly, by 3x3 blocks: `G = [[A, B], [B^T, C]]`, the
//! Schur complement `S = C - B^T A^-1 B`, and the 3x3 inverses by their adjugates. Every step of
//! a Cholesky factorisation waits for the square root and the division of the step before
//! (the 6x6 factorisation measured 80 ns, nearly all of it that dependency chain); the block
//! inverse has two divisions on its critical path and is otherwise independent products, as are
//! the products with `H` that follow. `G` is positive definite exactly when `A` and `S` are,
//! which their leading minors decide (Sylvester's criterion). The block elimination is the
//! 3x3-block form of Cholesky's, without pivoting, as Cholesky's is stable for SPD matrices;
//! its rounding is that of a solve with `cond(G)`, and the tests compare the step with the
//! SVD-based one.
//!
//! The damping needs `sigma_min` only inside the singular region, so the step first asks
//! whether it is surely outside: `trace(H)` is the sum of `1 / sigma_i^2`, so
//! `trace(H) <= 1 / eps^2` proves `sigma_min >= eps`. Otherwise (inside, or near the region's
//! edge where the bound is not tight) `sigma_min^2` is the smallest eigenvalue of `G`, found by
//! power iteration on `H` warm-started from the previous step's eigenvector (a control loop moves
//! little between cycles, so two or three iterations suffice); only a non-zero damping needs a
//! second inverse, of `G + lambda^2 I`.

use super::sigma::normalize;
use super::strategy::{Dls, RateError};
use crate::pose::Jacobian;

/// The state a DLS controller keeps between steps: the last eigenvector of `G` for `sigma_min`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsState {
    u: [f64; 6],
}

impl Default for DlsState {
    fn default() -> Self {
        // Any unit vector starts the iteration; the first step in the region takes a few more.
        DlsState {
            u: [0.408_248_290_463_863; 6],
        }
    }
}

/// The result of [`Dls::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsStep<const N: usize> {
    /// Joint rates `J^T (J J^T + lambda^2 I)^-1 x'`.
    pub dq: [f64; N],
    /// The damping `lambda^2` used.
    pub damping: f64,
    /// `sigma_min` when it was computed: always inside the region (`sigma_min < eps`), and near
    /// its edge where the cheap bound could not prove `sigma_min >= eps`; `None` when the bound
    /// did (and then `sigma_min >= eps`, `damping = 0`).
    pub sigma_min: Option<f64>,
}

type M6 = [[f64; 6]; 6];
type M3 = [[f64; 3]; 3];

impl Dls {
    /// One control step: the rates for the end velocity `x` (`[v; w]`) at Jacobian `j`.
    ///
    /// Errors: [`RateError::NotPositiveDefinite`] when `J J^T + lambda^2 I` is not positive
    /// definite: at an exact singularity with `lambda_max_sq = 0`, or when `j` is not finite.
    pub fn step<const N: usize>(
        &self,
        j: &Jacobian<f64, N>,
        x: &[f64; 6],
        state: &mut DlsState,
    ) -> Result<DlsStep<N>, RateError> {
        let g = gram(j);
        let plain = spd_inverse(&g, 0.0);
        let (damping, sigma_min, h) = match plain {
            Some(h) if trace(&h) * (self.eps * self.eps) <= 1.0 => (0.0, None, Some(h)),
            _ => {
                let s = smallest_eigenvalue(&g, plain.as_ref(), &mut state.u)
                    .max(0.0)
                    .sqrt();
                let damping = self.damping(s);
                let h = if damping == 0.0 {
                    plain
                } else {
                    spd_inverse(&g, damping)
                };
                (damping, Some(s), h)
            }
        };
        let y = mul(&h.ok_or(RateError::NotPositiveDefinite)?, x);
        let dq = core::array::from_fn(|c| (0..6).map(|r| j[r][c] * y[r]).sum());
        Ok(DlsStep {
            dq,
            damping,
            sigma_min,
        })
    }
}

/// `J J^T` (symmetric; the full matrix is filled).
fn gram<const N: usize>(j: &Jacobian<f64, N>) -> M6 {
    let mut g = [[0.0; 6]; 6];
    for r in 0..6 {
        for c in 0..=r {
            let v: f64 = (0..N).map(|k| j[r][k] * j[c][k]).sum();
            g[r][c] = v;
            g[c][r] = v;
        }
    }
    g
}

/// `(g + shift I)^-1` for a symmetric `g`, `None` if `g + shift I` is not positive definite
/// (by 3x3 blocks, see the module doc).
///
/// The Schur complement is formed scaled by `det A`, `S' = det(A) S = det(A) C - B^T adj(A) B`,
/// so that no division waits for another: with `Y = A^-1 B S^-1 = adj(A) B adj(S') / det(S')`,
/// the inverse is `[[(adj(A) + Y (adj(A) B)^T) / det(A), -Y], [-Y^T, det(A) adj(S') / det(S')]]`.
fn spd_inverse(g: &M6, shift: f64) -> Option<M6> {
    let block = |r: usize, c: usize, s: f64| -> M3 {
        core::array::from_fn(|i| {
            core::array::from_fn(|k| g[r + i][c + k] + if i == k { s } else { 0.0 })
        })
    };
    let (a, b, c) = (block(0, 0, shift), block(0, 3, 0.0), block(3, 3, shift));
    let (adj_a, det_a) = spd_adjugate(&a)?;
    let x = mul3(&adj_a, &b); // det(A) A^-1 B
    let s: M3 = core::array::from_fn(|i| {
        core::array::from_fn(|k| det_a * c[i][k] - (0..3).map(|m| b[m][i] * x[m][k]).sum::<f64>())
    });
    let (adj_s, det_s) = spd_adjugate(&s)?;
    let (inv_a, inv_s) = (1.0 / det_a, 1.0 / det_s);
    let y = mul3(&x, &adj_s).map(|row| row.map(|v| v * inv_s));
    let s_scale = det_a * inv_s;
    let mut h = [[0.0; 6]; 6];
    for i in 0..3 {
        for k in 0..3 {
            h[i][k] = (adj_a[i][k] + (0..3).map(|m| y[i][m] * x[k][m]).sum::<f64>()) * inv_a;
            h[i][k + 3] = -y[i][k];
            h[k + 3][i] = -y[i][k];
            h[i + 3][k + 3] = adj_s[i][k] * s_scale;
        }
    }
    Some(h)
}

/// The adjugate and determinant of a symmetric 3x3 matrix, `None` unless it is positive
/// definite (its leading minors `a00`, `a00 a11 - a01^2` and the determinant positive:
/// Sylvester's criterion; NaN is not positive).
fn spd_adjugate(a: &M3) -> Option<(M3, f64)> {
    let c00 = a[1][1] * a[2][2] - a[1][2] * a[1][2];
    let c01 = a[0][2] * a[1][2] - a[0][1] * a[2][2];
    let c02 = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    let c11 = a[0][0] * a[2][2] - a[0][2] * a[0][2];
    let c12 = a[0][1] * a[0][2] - a[0][0] * a[1][2];
    let c22 = a[0][0] * a[1][1] - a[0][1] * a[0][1];
    let det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    let positive = |m: f64| m > 0.0 && m.is_finite();
    if !(positive(a[0][0]) && positive(c22) && positive(det)) {
        return None;
    }
    Some(([[c00, c01, c02], [c01, c11, c12], [c02, c12, c22]], det))
}

fn mul3(a: &M3, b: &M3) -> M3 {
    core::array::from_fn(|i| core::array::from_fn(|k| (0..3).map(|m| a[i][m] * b[m][k]).sum()))
}

/// `h v`.
fn mul(h: &M6, v: &[f64; 6]) -> [f64; 6] {
    core::array::from_fn(|r| (0..6).map(|c| h[r][c] * v[c]).sum())
}

fn trace(h: &M6) -> f64 {
    (0..6).map(|i| h[i][i]).sum()
}

/// The smallest eigenvalue of the symmetric positive semi-definite `g`, by power iteration on
/// its inverse `h` (or, when `g` does not invert, on that of `g + delta I`, a tiny shift), from
/// `u` (updated to the unit eigenvector). `(u . u) / (u . h u) - delta` is the Rayleigh estimate
/// (of `h`), which needs no product with `g`. Stops when it settles to `1e-8` relative
/// (`sigma_min` to about `5e-9`, far below what the damping needs), at most 100 iterations.
///
/// The iterate is not normalised in the loop: it is scaled by the previous estimate instead
/// (which keeps its norm near constant), so each iteration waits only for one product with `h`;
/// the estimate's dot products and division are off that chain.
fn smallest_eigenvalue(g: &M6, h: Option<&M6>, u: &mut [f64; 6]) -> f64 {
    let trace_g = trace(g);
    let (h, delta) = match h {
        Some(h) => (*h, 0.0),
        None => {
            let delta = trace_g * 1e-13 + f64::MIN_POSITIVE;
            match spd_inverse(g, delta) {
                Some(h) => (h, delta),
                None => return 0.0,
            }
        }
    };
    // The state is a unit vector (normalised at the end, off the chain of the iteration);
    // the estimate does not depend on the iterate's scale.
    let n2: f64 = u.iter().map(|v| v * v).sum();
    if !(n2 > 0.5 && n2 < 2.0) {
        *u = DlsState::default().u;
    }
    let floor = trace_g * 1e-16;
    let mut x = *u;
    let (mut last, mut scale) = (f64::INFINITY, 1.0);
    for _ in 0..100 {
        let w = mul(&h, &x);
        let xx: f64 = (0..6).map(|i| x[i] * x[i]).sum();
        let xw: f64 = (0..6).map(|i| x[i] * w[i]).sum();
        let shifted = xx / xw;
        let now = shifted - delta;
        if !(shifted > 0.0 && shifted.is_finite()) {
            break;
        }
        x = w.map(|v| v * scale);
        scale = shifted;
        if (now - last).abs() <= 1e-8 * now.abs().max(floor) {
            last = now;
            break;
        }
        last = now;
    }
    if normalize(&mut x) {
        *u = x;
    }
    if last.is_finite() { last } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    /// A deterministic stream of numbers in `[-1, 1)`.
    fn numbers(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = crate::rng::XorShift::new(seed);
        move || rng.uniform(-1.0, 1.0)
    }

    #[test]
    fn block_inverse_inverts_positive_definite_gram_matrices() {
        let mut next = numbers(0x9e37_79b9_7f4a_7c15);
        for case in 0..500 {
            let j: Jacobian<f64, 7> = core::array::from_fn(|_| core::array::from_fn(|_| next()));
            let g = gram(&j);
            let shift = if case % 2 == 0 { 0.0 } else { 0.05 };
            let h = spd_inverse(&g, shift).expect("a random 6x7 J has full rank");
            let gm = SMatrix::<f64, 6, 6>::from_fn(|r, c| g[r][c])
                + SMatrix::<f64, 6, 6>::identity() * shift;
            let want = gm.try_inverse().expect("invertible");
            let cond = gm.norm() * want.norm();
            for r in 0..6 {
                for c in 0..6 {
                    assert!(
                        (h[r][c] - want[(r, c)]).abs() <= 1e-13 * cond * want.norm(),
                        "case {case} ({r}, {c}): {} vs {}",
                        h[r][c],
                        want[(r, c)]
                    );
                }
            }
        }
    }

    #[test]
    fn block_inverse_refuses_what_is_not_positive_definite() {
        let mut g = [[0.0; 6]; 6];
        for (i, row) in g.iter_mut().enumerate() {
            row[i] = 1.0 + i as f64;
        }
        assert!(spd_inverse(&g, 0.0).is_some());
        // A negative eigenvalue in either block, a zero one, NaN.
        for (i, v) in [(1, -0.5), (4, -0.5), (5, 0.0), (2, f64::NAN)] {
            let mut bad = g;
            bad[i][i] = v;
            assert!(spd_inverse(&bad, 0.0).is_none(), "entry {i} = {v}");
        }
        // Positive diagonal, indefinite through the coupling between the blocks.
        let mut coupled = g;
        (coupled[0][3], coupled[3][0]) = (3.0, 3.0);
        assert!(spd_inverse(&coupled, 0.0).is_none());
        assert!(spd_inverse(&coupled, 10.0).is_some());
    }

    #[test]
    fn a_jacobian_with_nan_is_an_error_not_nan_rates() {
        let mut j: Jacobian<f64, 7> = [[0.0; 7]; 6];
        for (i, row) in j.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let mut state = DlsState::default();
        let x = [0.1; 6];
        assert!(Dls::default().step(&j, &x, &mut state).is_ok());
        j[2][4] = f64::NAN;
        assert_eq!(
            Dls::default().step(&j, &x, &mut state),
            Err(RateError::NotPositiveDefinite)
        );
    }
}
