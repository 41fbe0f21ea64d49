//! The avoidance strategies, one enum with configurable parameters, and the joint rates each
//! computes from the Jacobian (through its [`Lq`] factorisation) and a reference end twist.
//!
//! - [`Strategy::PseudoInverse`] (`none`): `dq = J^+ x'`, `J^+ = J^T (J J^T)^-1` (the paper's
//!   eq. 14) computed as `Q^T L^-1` from `J = L Q`; a numerically singular `J J^T` is an
//!   error value, never a panic.
//! - [`Strategy::Dls`] (`dls`): `dq = J^T (J J^T + lambda^2 I)^-1 x'` with the variable damping
//!   `lambda^2 = 0` if `sigma_min > eps`, else `(1 - (sigma_min/eps)^2) lambda_max^2` (eq.
//!   22-23; defaults `eps = 0.1`, `lambda_max^2 = 0.1`).
//! - [`Strategy::Redundancy`] (`redundancy`): `dq = J^+ x' + alpha (I - J^+ J) phi`,
//!   `phi = -grad H(q)` for a manipulability cost `H` ([`Cost`]; eq. 15-19), the gradient
//!   analytic from the exact `dJ/dq_k` of forward-mode differentiation
//!   ([`JacobianDerivatives`]).
//! - [`Strategy::Consistent`] (`consistent`): the singularity-consistent method (Section 3.2),
//!   `dq = b f`, `f = J^T adj(J J^T) x'`, `ds/dt = b det(J J^T)` with the time scaling `b`
//!   of [`TimeScaling`], bounded so that no joint exceeds its speed limit.
//!
//! [`JacobianDerivatives`]: super::JacobianDerivatives

use super::sigma::{Lq, SigmaMin, SingularJjt};
/// The costs of the redundancy strategy: the manipulability costs, shared with the IK search.
pub use crate::manipulability::Cost;
use crate::manipulability::{CostError, jt_mul};
use crate::pose::Jacobian;

/// Damped least squares with variable damping (the paper's eq. 22-23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dls {
    /// The singular region: damping starts when `sigma_min < eps` (default 0.1).
    pub eps: f64,
    /// The largest damping `lambda_max^2`, reached at `sigma_min = 0` (default 0.1).
    pub lambda_max_sq: f64,
}

impl Default for Dls {
    fn default() -> Self {
        Dls {
            eps: 0.1,
            lambda_max_sq: 0.1,
        }
    }
}

impl Dls {
    /// `lambda^2` at `sigma_min`.
    pub fn damping(&self, sigma_min: f64) -> f64 {
        if sigma_min >= self.eps {
            0.0
        } else {
            let r = sigma_min / self.eps;
            (1.0 - r * r) * self.lambda_max_sq
        }
    }
}

/// Null-space gradient motion on top of the pseudo-inverse (the paper's eq. 15-19).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Redundancy {
    /// The cost.
    pub cost: Cost,
    /// The gain `alpha` (units: rad/s per unit of `-grad H`).
    pub alpha: f64,
}

impl Default for Redundancy {
    /// The inverse condition number (its gradient stays bounded at singularities, unlike
    /// those of `1/det` and `1/sigma_min^2`) with `alpha = 1` (see `docs/avoidance.md`).
    fn default() -> Self {
        Redundancy {
            cost: Cost::InverseConditionNumber,
            alpha: 1.0,
        }
    }
}

/// How the singularity-consistent method picks the scalar `b` of `dq = b f`, `ds = b det`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TimeScaling {
    /// `b = min(1 / det(J J^T), b_max)`: the nominal path speed (`ds/dt = 1`) wherever the
    /// joints can follow it within `dq_max` (there `dq = J^+ x'`), slowing down only near a
    /// singularity.
    Nominal,
    /// `b = b_max = dq_max / |f|` always (the paper's `b*`): the joints always move at
    /// `|dq| = dq_max`, so the end moves faster or slower than nominal.
    ConstantJointSpeed,
}

/// Step control of the singularity-consistent method: a control step is halved (up to
/// `max_halvings` times) while its error after the step, measured against the path point at
/// the new path parameter as `E = |p_d - p| + length_scale |log(R_d R^T)|`, exceeds both
/// `tolerance` and what the linearisation predicts (`E` unchanged open loop, decayed by the
/// gain closed loop) plus `growth` times the commanded end displacement. Away from
/// singularities the explicit-Euler error of a step is far below that and nothing is halved;
/// near one, where the joint direction turns within a step, the step shrinks instead of
/// leaving the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepControl {
    /// Error always accepted, metres (default 0.2 mm).
    pub tolerance: f64,
    /// Error growth accepted per unit of commanded end displacement (default 0.005).
    pub growth: f64,
    /// Metres per radian of orientation error in `E` (default 0.1).
    pub length_scale: f64,
    /// Halvings at most per control step (default 10); the last candidate is taken.
    pub max_halvings: u32,
}

impl Default for StepControl {
    fn default() -> Self {
        StepControl {
            tolerance: 2e-4,
            growth: 0.005,
            length_scale: 0.1,
            max_halvings: 10,
        }
    }
}

/// The singularity-consistent method (the paper's Section 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Consistent {
    /// Bound of the joint-speed norm `|dq|_2`, rad/s (default 1.0); joint-speed limits of the
    /// follower, if any, bound each joint on top.
    pub dq_max: f64,
    /// The choice of `b` (default [`TimeScaling::Nominal`]).
    pub time_scaling: TimeScaling,
    /// Step control (default on); `None`: plain explicit Euler steps.
    pub step_control: Option<StepControl>,
}

impl Default for Consistent {
    fn default() -> Self {
        Consistent {
            dq_max: 1.0,
            time_scaling: TimeScaling::Nominal,
            step_control: Some(StepControl::default()),
        }
    }
}

/// A way to turn a desired end motion into joint rates: pick one and configure it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Strategy {
    /// `none`: the plain pseudo-inverse.
    PseudoInverse,
    /// `dls`: damped least squares with variable damping.
    Dls(Dls),
    /// `redundancy`: pseudo-inverse plus a null-space gradient of a cost.
    Redundancy(Redundancy),
    /// `consistent`: singularity-consistent path tracking.
    Consistent(Consistent),
}

impl Strategy {
    /// The four strategies of the paper's experiment with their default parameters, in the
    /// order `none`, `dls`, `redundancy`, `consistent`.
    pub fn all_default() -> [Strategy; 4] {
        [
            Strategy::PseudoInverse,
            Strategy::Dls(Dls::default()),
            Strategy::Redundancy(Redundancy::default()),
            Strategy::Consistent(Consistent::default()),
        ]
    }

    /// `"none"`, `"dls"`, `"redundancy"` or `"consistent"` (the keys of `summary.json`).
    pub const fn name(&self) -> &'static str {
        match self {
            Strategy::PseudoInverse => "none",
            Strategy::Dls(_) => "dls",
            Strategy::Redundancy(_) => "redundancy",
            Strategy::Consistent(_) => "consistent",
        }
    }

    /// The strategy called `name` ([`Strategy::name`]) with default parameters.
    pub fn from_name(name: &str) -> Option<Strategy> {
        Strategy::all_default()
            .into_iter()
            .find(|s| s.name() == name)
    }

    /// Whether it needs `dJ/dq` ([`super::JacobianDerivatives`]).
    pub const fn needs_derivatives(&self) -> bool {
        matches!(self, Strategy::Redundancy(_))
    }
}

/// Why a strategy could not give joint rates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum RateError {
    /// `J J^T` is numerically singular where the strategy inverts it.
    Singular(SingularJjt),
    /// The damped matrix was not positive definite (a non-positive damping).
    NotPositiveDefinite,
    /// The cost or its gradient is not finite (e.g. `1/sigma_min^2` at `sigma_min = 0`).
    NonFiniteCost,
}

impl From<SingularJjt> for RateError {
    fn from(e: SingularJjt) -> Self {
        RateError::Singular(e)
    }
}

impl From<CostError> for RateError {
    fn from(e: CostError) -> Self {
        match e {
            CostError::Singular(e) => RateError::Singular(e),
            CostError::NonFinite => RateError::NonFiniteCost,
        }
    }
}

/// `J x` (6-vector).
#[inline]
pub(crate) fn j_mul<const N: usize>(j: &Jacobian<f64, N>, x: &[f64; N]) -> [f64; 6] {
    core::array::from_fn(|r| j[r].iter().zip(x).map(|(a, b)| a * b).sum())
}

/// What a time-driven strategy returns for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rates<const N: usize> {
    pub dq: [f64; N],
    /// `lambda^2` used (dls), 0 otherwise.
    pub damping: f64,
}

/// `J^T (J J^T + lambda2 I)^-1 x`, the pseudo-inverse when `lambda2 == 0`.
pub(crate) fn dls_rates<const N: usize>(
    j: &Jacobian<f64, N>,
    lq: &Lq<N>,
    lambda2: f64,
    x: &[f64; 6],
) -> Result<[f64; N], RateError> {
    if lambda2 == 0.0 {
        Ok(lq.pinv(x)?)
    } else {
        let y = lq
            .solve_damped(lambda2, x)
            .ok_or(RateError::NotPositiveDefinite)?;
        Ok(jt_mul(j, &y))
    }
}

/// `dq = J^+ x + alpha (I - J^+ J) (-grad H)`.
pub(crate) fn redundancy_rates<const N: usize>(
    params: &Redundancy,
    j: &Jacobian<f64, N>,
    dj: &[Jacobian<f64, N>; N],
    lq: &Lq<N>,
    sigma: &SigmaMin,
    x: &[f64; 6],
) -> Result<[f64; N], RateError> {
    let base = lq.pinv(x)?;
    let (_, grad) = params.cost.value_and_gradient(j, dj, lq, sigma)?;
    let phi = grad.map(|g| -g);
    let null = lq.null_project(&phi);
    Ok(core::array::from_fn(|i| base[i] + params.alpha * null[i]))
}

/// The singularity-consistent motion of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistentRates<const N: usize> {
    /// `dq = b f`, rad/s.
    pub dq: [f64; N],
    /// `ds/dt = b det(J J^T)` (1 at nominal speed).
    pub ds: f64,
    /// The time scaling `b`.
    pub b: f64,
    /// `|f|`, `f = J^T adj(J J^T) x'`.
    pub f_norm: f64,
}

/// `f = J^T adj(J J^T) x`, then `b` by `params.time_scaling`, bounded by `dq_max` on `|dq|`
/// and by `limits` (rad/s) on every `|dq_i|`.
pub fn consistent_rates<const N: usize>(
    params: &Consistent,
    j: &Jacobian<f64, N>,
    lq: &Lq<N>,
    x: &[f64; 6],
    limits: Option<&[f64; N]>,
) -> ConsistentRates<N> {
    let det = lq.det_jjt();
    let f = jt_mul(j, &lq.adj_jjt(x));
    let f_norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
    // b_max: the largest b with |b f| <= dq_max and |b f_i| <= limit_i.
    let mut b_max = if f_norm > 0.0 {
        params.dq_max / f_norm
    } else {
        f64::INFINITY
    };
    if let Some(lim) = limits {
        for (fi, li) in f.iter().zip(lim) {
            if fi.abs() > 0.0 {
                b_max = b_max.min(li / fi.abs());
            }
        }
    }
    let b_nominal = if det > 0.0 { 1.0 / det } else { f64::INFINITY };
    let b = match params.time_scaling {
        TimeScaling::Nominal => b_nominal.min(b_max),
        TimeScaling::ConstantJointSpeed if b_max.is_finite() => b_max,
        // f = 0: nothing to scale; keep the nominal rate.
        TimeScaling::ConstantJointSpeed => b_nominal,
    };
    if !b.is_finite() {
        // f = 0 and det = 0: exactly singular with the motion in the lost direction: stop.
        return ConsistentRates {
            dq: [0.0; N],
            ds: 0.0,
            b: 0.0,
            f_norm,
        };
    }
    ConsistentRates {
        dq: f.map(|v| b * v),
        ds: b * det,
        b,
        f_norm,
    }
}
