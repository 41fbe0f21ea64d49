//! Parameters of the solvers, each with a documented `Default`.

use super::error::IkError;
use super::report::Branch;

/// The residuals a solution must meet: position (metres) and orientation (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest accepted `|p_target - p(q)|`, metres.
    pub position_m: f64,
    /// Largest accepted rotation angle of `R_target R(q)^T`, radians.
    pub orientation_rad: f64,
}

impl Default for Tolerance {
    /// `1e-9` m and `1e-9` rad: the closed form meets it by orders of magnitude, and
    /// Newton-type iterations converge quadratically, so reaching it costs one or two
    /// iterations more than `1e-6` would.
    fn default() -> Self {
        Tolerance {
            position_m: 1e-9,
            orientation_rad: 1e-9,
        }
    }
}

impl Tolerance {
    pub(crate) fn check<const N: usize>(&self) -> Result<(), IkError<N>> {
        positive("tolerance.position_m", self.position_m)?;
        positive("tolerance.orientation_rad", self.orientation_rad)
    }
}

/// `Err(InvalidParameter)` unless `value` is finite and positive.
pub(crate) fn positive<const N: usize>(name: &'static str, value: f64) -> Result<(), IkError<N>> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(IkError::InvalidParameter { name, value })
    }
}

/// Which analytic branches Algorithm 1 considers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BranchPolicy {
    /// Every branch at every sample of every layer (8 evaluations a sample).
    All,
    /// Every branch in the first (coarse) layer; the refinement layers keep the branch of the
    /// best sample, so the refined solution cannot jump to another branch. The default: with
    /// the motion cost this is the branch nearest the previous configuration.
    #[default]
    Refine,
    /// The branch of the previous configuration ([`AnalyticIk::branch_of`]) only, falling
    /// back to [`BranchPolicy::Refine`] when there is no previous configuration or that branch
    /// has no feasible sample. For tracking a path with a singularity cost.
    ///
    /// [`AnalyticIk::branch_of`]: super::AnalyticIk::branch_of
    Previous,
    /// This branch only.
    Fixed(Branch),
}

/// Parameters of Algorithm 1, the coarse-to-fine search over theta3
/// ([`AnalyticIk::search`](super::AnalyticIk::search)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Samples a layer, `n >= 4` (each layer shrinks the interval by `2 / (n - 1)`).
    /// Default 10.
    pub samples: usize,
    /// Stop when the interval is narrower than this, radians. Default `1e-6`.
    pub epsilon: f64,
    /// The theta3 interval `[min, max]`, radians. `None` (the default): the whole circle,
    /// centred on the previous configuration's theta3 (or on 0), searched periodically.
    pub theta3_interval: Option<(f64, f64)>,
    /// When no sample of the first layer is feasible, the first layer is repeated with 2, 4,
    /// ... times as many samples, at most this many times. Default 4 (up to `16 n`).
    pub densify: u32,
    /// Which branches to consider. Default [`BranchPolicy::Refine`].
    pub branch: BranchPolicy,
    /// The residual the final solution must meet. Default [`Tolerance::default`].
    pub tolerance: Tolerance,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            samples: 10,
            epsilon: 1e-6,
            theta3_interval: None,
            densify: 4,
            branch: BranchPolicy::Refine,
            tolerance: Tolerance::default(),
        }
    }
}

/// The null-space objective of Algorithm 2: `phi` in `dq = J^+ e + (I - J^+ J) phi`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum NullSpace {
    /// `phi = 0`.
    #[default]
    None,
    /// Stay away from joint limits: `phi = -gain * grad c` with
    /// `c(q) = sum over limited joints ((q_i - mid_i) / (upper_i - lower_i))^2`, gradient
    /// analytic.
    JointLimits {
        /// Gain of the gradient step.
        gain: f64,
    },
    /// Stay away from singularities: `phi = gain * grad w`, `w = sqrt(det(J J^T))`, the
    /// gradient by central differences with `2 N` evaluations of the Jacobian (the
    /// trait gives no Jacobian derivatives; the generated Jacobian is cheap).
    Manipulability {
        /// Gain of the gradient step.
        gain: f64,
        /// Difference step, radians.
        step: f64,
    },
}

/// Parameters of Algorithm 2, `q <- q + step (J^+ e + (I - J^+ J) phi)`
/// ([`solve_numeric`](super::solve_numeric)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericOptions {
    /// Step size `lambda` in `(0, 1]`. Default 1 (the full Gauss-Newton step).
    pub step: f64,
    /// Largest change of any joint in one iteration, radians; a longer step is scaled down.
    /// Default 0.5.
    pub max_joint_step: f64,
    /// Iteration budget. Default 100.
    pub max_iterations: usize,
    /// Convergence tolerance. Default [`Tolerance::default`].
    pub tolerance: Tolerance,
    /// Null-space objective. Default [`NullSpace::None`].
    pub null_space: NullSpace,
    /// The null-space term is scaled by `min(1, |e| / null_space_fade)` (`|e|` the norm of
    /// the 6-vector pose error): it acts fully while far from the target and vanishes with the
    /// error, since its second-order effect on the pose would otherwise hold the error above a
    /// tight tolerance. Default `1e-3`.
    pub null_space_fade: f64,
    /// `J J^T` counts as singular when its smallest Cholesky pivot is below this (or the
    /// factorisation fails). Default `1e-12`.
    pub singular_pivot: f64,
    /// The damping `mu` of the fallback step `J^T (J J^T + mu I)^-1 e` taken at a singular
    /// `J J^T`. Default `1e-6`.
    pub singular_damping: f64,
}

impl Default for NumericOptions {
    fn default() -> Self {
        NumericOptions {
            step: 1.0,
            max_joint_step: 0.5,
            max_iterations: 100,
            tolerance: Tolerance::default(),
            null_space: NullSpace::None,
            null_space_fade: 1e-3,
            singular_pivot: 1e-12,
            singular_damping: 1e-6,
        }
    }
}

/// Parameters of the damped Levenberg-Marquardt solver
/// `dq = J^T (J J^T + lambda I)^-1 e` with adaptive `lambda` (Nielsen's gain-ratio update) and
/// random restarts ([`solve_lm`](super::solve_lm)).
///
/// Budget: at most `(max_restarts + 1) * max_iterations` evaluations of `fk_jacobian`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Iterations (each one trial step: accepted or rejected) per attempt. Default 100.
    pub max_iterations: usize,
    /// Random restarts after the attempt from the seed. Default 20.
    pub max_restarts: usize,
    /// Convergence tolerance. Default [`Tolerance::default`].
    pub tolerance: Tolerance,
    /// `lambda` at the start of an attempt, relative to the largest diagonal entry of
    /// `J J^T` there. Default `1e-3`.
    pub initial_damping: f64,
    /// Floor of `lambda` (near the solution the step is Gauss-Newton's). Default `1e-12`.
    pub min_damping: f64,
    /// Ceiling of `lambda`: reaching it means no descent is possible (a local minimum or a
    /// joint limit) and the attempt is abandoned. Default `1e6`.
    pub max_damping: f64,
    /// An attempt is abandoned when 10 accepted steps in a row each reduce the squared error
    /// by less than this fraction (a local minimum). Default `1e-3`.
    pub stall_ratio: f64,
    /// Seed of the deterministic random restarts ([`crate::rng::XorShift`], started from this
    /// seed mixed with a constant). Default `0x9E37_79B9_7F4A_7C15`.
    pub rng_seed: u64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 100,
            max_restarts: 20,
            tolerance: Tolerance::default(),
            initial_damping: 1e-3,
            min_damping: 1e-12,
            max_damping: 1e6,
            stall_ratio: 1e-3,
            rng_seed: 0x9E37_79B9_7F4A_7C15,
        }
    }
}
