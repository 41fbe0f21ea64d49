//! The manipulability costs `H(q)` of a 6xN Jacobian, each defined once and used twice: the
//! IK search minimises them over its candidates ([`crate::ik::Cost::Manipulability`]) and the
//! `redundancy` avoidance strategy follows their negative gradient in the null space
//! ([`crate::avoid::Redundancy`]).
//!
//! Every cost is lower where the arm is farther from a singularity, and is computed from the
//! LQ factorisation `J = L Q` of [`crate::avoid::sigma`] (no SVD): `det(J J^T) = det(L)^2`,
//! `sigma_min` by inverse iteration on `L L^T`, `sigma_max` by power iteration.
//!
//! ```
//! use generated_kin::Kinematics;
//! use generated_kin::arms::Jaco2;
//! use generated_kin::manipulability::Cost;
//!
//! let q = [0.3, 2.9, 0.2, 0.8, 1.7, 3.6, 0.5];
//! let j = Jaco2::jacobian(&q);
//! let det = Cost::InverseDet.value(&j);
//! let inv_cond = Cost::InverseConditionNumber.value(&j);
//! assert!(det > 0.0 && det.is_finite());
//! // -sigma_min / sigma_max lies in [-1, 0].
//! assert!((-1.0..0.0).contains(&inv_cond));
//! ```

use crate::avoid::sigma::{Lq, SigmaMin, SingularJjt};
use crate::pose::Jacobian;

/// A manipulability cost `H(q)` (lower: farther from singularities).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cost {
    /// `H = 1 / det(J J^T)` (the inverse squared manipulability):
    /// `dH/dq_k = -2 tr(J^+ dJ/dq_k) / det(J J^T)` (from `d det(A) = det(A) tr(A^-1 dA)`,
    /// `dA = dJ J^T + J dJ^T`).
    InverseDet,
    /// `H = 1 / sigma_min^2`, `sigma_min` the smallest singular value of `J`:
    /// `d sigma_min^2/dq_k = 2 u^T (dJ/dq_k) J^T u` (`u` the unit left singular vector; simple
    /// `sigma_min` assumed).
    InverseSigmaMinSq,
    /// `H = -sigma_min / sigma_max` (maximise the inverse condition number; `H` in `[-1, 0]`),
    /// with `d sigma_i/dq_k = u_i^T (dJ/dq_k) v_i`, `v_i = J^T u_i / sigma_i`. Its gradient stays
    /// bounded at singularities, unlike those of the other two.
    InverseConditionNumber,
}

/// Why a cost's value and gradient could not be given.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum CostError {
    /// `J J^T` is numerically singular where the gradient inverts it ([`Cost::InverseDet`]).
    Singular(SingularJjt),
    /// The cost or its gradient is not finite (e.g. `1/sigma_min^2` at `sigma_min = 0`).
    NonFinite,
}

impl From<SingularJjt> for CostError {
    fn from(e: SingularJjt) -> Self {
        CostError::Singular(e)
    }
}

/// [`Cost::InverseDet`] from `det(J J^T)`.
fn inverse_det(det_jjt: f64) -> f64 {
    1.0 / det_jjt
}

/// [`Cost::InverseSigmaMinSq`] from `sigma_min^2`.
fn inverse_sigma_min_sq(sigma_min_sq: f64) -> f64 {
    1.0 / sigma_min_sq
}

/// [`Cost::InverseConditionNumber`] from the extreme singular values.
fn inverse_condition_number(sigma_min: f64, sigma_max: f64) -> f64 {
    -sigma_min / sigma_max
}

impl Cost {
    /// The three costs, in the order of the enum.
    pub const ALL: [Cost; 3] = [
        Cost::InverseDet,
        Cost::InverseSigmaMinSq,
        Cost::InverseConditionNumber,
    ];

    /// `"inverse_det"`, `"inverse_sigma_min_sq"` or `"inverse_condition_number"`.
    pub const fn name(self) -> &'static str {
        match self {
            Cost::InverseDet => "inverse_det",
            Cost::InverseSigmaMinSq => "inverse_sigma_min_sq",
            Cost::InverseConditionNumber => "inverse_condition_number",
        }
    }

    /// `H` at the configuration whose Jacobian is `j` (`N >= 6`): `+inf` where it is not
    /// finite (`1/det` and `1/sigma_min^2` at an exact singularity, or a non-finite `j`).
    pub fn value<const N: usize>(self, j: &Jacobian<f64, N>) -> f64 {
        let lq = Lq::new(j);
        let h = match self {
            Cost::InverseDet => inverse_det(lq.det_jjt()),
            Cost::InverseSigmaMinSq => {
                let s = lq.sigma_min(None).sigma;
                inverse_sigma_min_sq(s * s)
            }
            Cost::InverseConditionNumber => {
                inverse_condition_number(lq.sigma_min(None).sigma, lq.sigma_max().0)
            }
        };
        if h.is_finite() { h } else { f64::INFINITY }
    }

    /// `H` and its gradient in the joints at the configuration factored in `lq` (with `sigma`
    /// its smallest singular value), from `J` and `dj[k] = dJ/dq_k`.
    ///
    /// Errors: the cost or the gradient is not finite; `J J^T` singular for
    /// [`Cost::InverseDet`].
    pub fn value_and_gradient<const N: usize>(
        self,
        j: &Jacobian<f64, N>,
        dj: &[Jacobian<f64, N>; N],
        lq: &Lq<N>,
        sigma: &SigmaMin,
    ) -> Result<(f64, [f64; N]), CostError> {
        let (value, grad) = match self {
            Cost::InverseDet => {
                let det = lq.det_jjt();
                let p = lq.pinv_matrix()?;
                // tr(J^+ dJ_k) = sum_{c,r} p[c][r] dJ_k[r][c].
                let grad = core::array::from_fn(|k| {
                    let tr: f64 = (0..N)
                        .map(|c| (0..6).map(|r| p[c][r] * dj[k][r][c]).sum::<f64>())
                        .sum();
                    -2.0 * tr / det
                });
                (inverse_det(det), grad)
            }
            Cost::InverseSigmaMinSq => {
                let lambda = sigma.sigma * sigma.sigma;
                let w = jt_mul(j, &sigma.u);
                let grad = core::array::from_fn(|k| {
                    let dl = 2.0 * bilinear(&sigma.u, &dj[k], &w);
                    -dl / (lambda * lambda)
                });
                (inverse_sigma_min_sq(lambda), grad)
            }
            Cost::InverseConditionNumber => {
                let (smax, umax) = lq.sigma_max();
                let smin = sigma.sigma;
                let vmin = unit(&jt_mul(j, &sigma.u));
                let vmax = unit(&jt_mul(j, &umax));
                let grad = core::array::from_fn(|k| {
                    let dmin = bilinear(&sigma.u, &dj[k], &vmin);
                    let dmax = bilinear(&umax, &dj[k], &vmax);
                    -(dmin * smax - smin * dmax) / (smax * smax)
                });
                (inverse_condition_number(smin, smax), grad)
            }
        };
        if value.is_finite() && grad.iter().all(|g| g.is_finite()) {
            Ok((value, grad))
        } else {
            Err(CostError::NonFinite)
        }
    }
}

/// `J^T y` (N-vector).
#[inline]
pub(crate) fn jt_mul<const N: usize>(j: &Jacobian<f64, N>, y: &[f64; 6]) -> [f64; N] {
    core::array::from_fn(|c| (0..6).map(|r| j[r][c] * y[r]).sum())
}

/// `u^T M w` for a 6xN matrix `M`.
#[inline]
fn bilinear<const N: usize>(u: &[f64; 6], m: &Jacobian<f64, N>, w: &[f64; N]) -> f64 {
    (0..6)
        .map(|r| u[r] * m[r].iter().zip(w).map(|(a, b)| a * b).sum::<f64>())
        .sum()
}

/// The unit vector of `x` (zero stays zero).
fn unit<const N: usize>(x: &[f64; N]) -> [f64; N] {
    let n = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n > 0.0 && n.is_finite() {
        x.map(|v| v / n)
    } else {
        *x
    }
}
