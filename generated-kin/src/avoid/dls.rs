//! One damped-least-squares control step, as a controller runs it: no SVD, no factorisation of
//! `J` itself, only the 6x6 Gram matrix `G = J J^T` and Cholesky factorisations of it.
//!
//! The damping needs `sigma_min` only inside the singular region, so the step first asks
//! whether it is outside: `sigma_min >= eps` exactly when `G - eps^2 I` is positive
//! semi-definite, which one Cholesky factorisation decides. Inside, `sigma_min^2` is the
//! smallest eigenvalue of `G`, found by inverse iteration warm-started from the previous step's
//! eigenvector (a control loop moves little between cycles, so one or two iterations suffice).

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
    /// `sigma_min` when it was needed (inside the region), `None` when `sigma_min >= eps`.
    pub sigma_min: Option<f64>,
}

impl Dls {
    /// One control step: the rates for the end velocity `x` (`[v; w]`) at Jacobian `j`.
    ///
    /// Errors: `J J^T + lambda^2 I` not positive definite, only possible with
    /// `lambda_max_sq = 0` at an exact singularity.
    pub fn step<const N: usize>(
        &self,
        j: &Jacobian<f64, N>,
        x: &[f64; 6],
        state: &mut DlsState,
    ) -> Result<DlsStep<N>, RateError> {
        let g = gram(j);
        let eps2 = self.eps * self.eps;
        let (damping, sigma_min) = if cholesky(&g, -eps2).is_some() {
            (0.0, None)
        } else {
            let s2 = smallest_eigenvalue(&g, &mut state.u);
            let s = s2.max(0.0).sqrt();
            (self.damping(s), Some(s))
        };
        let l = cholesky(&g, damping).ok_or(RateError::NotPositiveDefinite)?;
        let y = solve(&l, x);
        let dq = core::array::from_fn(|c| (0..6).map(|r| j[r][c] * y[r]).sum());
        Ok(DlsStep {
            dq,
            damping,
            sigma_min,
        })
    }
}

/// `J J^T` (symmetric; the full matrix is filled).
fn gram<const N: usize>(j: &Jacobian<f64, N>) -> [[f64; 6]; 6] {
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

/// The Cholesky factor of `g + shift I`, `None` if that is not positive definite.
fn cholesky(g: &[[f64; 6]; 6], shift: f64) -> Option<[[f64; 6]; 6]> {
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for k in 0..=i {
            let s = g[i][k] + if i == k { shift } else { 0.0 }
                - (0..k).map(|m| l[i][m] * l[k][m]).sum::<f64>();
            if i == k {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = crate::math::sqrt(s);
            } else {
                l[i][k] = s / l[k][k];
            }
        }
    }
    Some(l)
}

/// `(L L^T)^-1 b`.
fn solve(l: &[[f64; 6]; 6], b: &[f64; 6]) -> [f64; 6] {
    let mut z = [0.0; 6];
    for i in 0..6 {
        z[i] = (b[i] - (0..i).map(|k| l[i][k] * z[k]).sum::<f64>()) / l[i][i];
    }
    let mut y = [0.0; 6];
    for i in (0..6).rev() {
        y[i] = (z[i] - (i + 1..6).map(|k| l[k][i] * y[k]).sum::<f64>()) / l[i][i];
    }
    y
}

/// The smallest eigenvalue of the symmetric positive semi-definite `g`, by inverse iteration on
/// `g + delta I` (a tiny shift so an exactly singular `g` still factors), from `u` (updated to
/// the eigenvector). Stops when the Rayleigh quotient settles to `1e-8` relative (`sigma_min` to
/// about `5e-9`, far below what the damping needs), at most 100
/// iterations.
fn smallest_eigenvalue(g: &[[f64; 6]; 6], u: &mut [f64; 6]) -> f64 {
    let trace: f64 = (0..6).map(|i| g[i][i]).sum();
    let delta = trace * 1e-13 + f64::MIN_POSITIVE;
    let Some(l) = cholesky(g, delta) else {
        return 0.0;
    };
    let rayleigh = |v: &[f64; 6]| -> f64 {
        (0..6)
            .map(|r| v[r] * (0..6).map(|c| g[r][c] * v[c]).sum::<f64>())
            .sum()
    };
    if !normalize(u) {
        *u = DlsState::default().u;
    }
    let mut last = rayleigh(u);
    for _ in 0..100 {
        let mut v = solve(&l, u);
        if !normalize(&mut v) {
            break;
        }
        *u = v;
        let now = rayleigh(u);
        if (now - last).abs() <= 1e-8 * now.abs().max(trace * 1e-16) {
            return now;
        }
        last = now;
    }
    last
}

fn normalize(v: &mut [f64; 6]) -> bool {
    let n = crate::math::sqrt(v.iter().map(|x| x * x).sum::<f64>());
    if n.is_finite() && n > 0.0 {
        v.iter_mut().for_each(|x| *x /= n);
        true
    } else {
        false
    }
}
