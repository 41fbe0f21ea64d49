//! What a solver returns: the joint values with their residuals and how they were found.

use core::fmt;

/// The branch labels are the closed-form plan's ([`crate::closed_form::Branch`]: the root
/// each two-root subproblem took), one type for both. For the JACO2 with joint 3 free they
/// coincide with the geometric signs of `docs/ik.md` (`verify/tests/jaco2_plan_agreement.rs`):
/// `elbow` the sign of `sin theta4`, `shoulder` that of `cos(theta2 - psi)`, `wrist` that of
/// `sin theta6`.
pub use crate::closed_form::{Branch, Sign};

// The solvers' helpers on the plan's labels (inherent impls may live anywhere in the crate).
impl Sign {
    /// `+1.0` or `-1.0`.
    #[inline]
    pub fn value(self) -> f64 {
        match self {
            Sign::Plus => 1.0,
            Sign::Minus => -1.0,
        }
    }

    /// `Plus` for `x >= 0`, `Minus` otherwise.
    #[inline]
    pub fn of(x: f64) -> Sign {
        if x >= 0.0 { Sign::Plus } else { Sign::Minus }
    }
}

impl Branch {
    /// All 8 branches, in [`Branch::index`] order.
    pub const ALL: [Branch; 8] = {
        let mut all = [Branch {
            shoulder: Sign::Plus,
            elbow: Sign::Plus,
            wrist: Sign::Plus,
        }; 8];
        let mut i = 0;
        while i < 8 {
            all[i] = Branch::from_bits(i);
            i += 1;
        }
        all
    };

    const fn from_bits(i: usize) -> Branch {
        const fn s(i: usize, bit: usize) -> Sign {
            if i & bit == 0 {
                Sign::Plus
            } else {
                Sign::Minus
            }
        }
        Branch {
            elbow: s(i, 4),
            shoulder: s(i, 2),
            wrist: s(i, 1),
        }
    }

    /// The branch of an index `0..8` ([`Branch::index`]); `None` otherwise.
    pub fn from_index(i: usize) -> Option<Branch> {
        (i < 8).then(|| Branch::from_bits(i))
    }
}

/// A joint configuration with its residuals against the (validated) target.
///
/// The residuals are recomputed by the arm's forward kinematics from `q`:
/// `position_error_m = |p_target - p(q)|`, `orientation_error_rad` the angle of
/// `R_target R(q)^T`. In an `Ok` they are within the solver's tolerance; in an error's
/// `closest` they say how far the best candidate is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// Joint values (radians / metres); see the module documentation for representatives.
    pub q: [f64; N],
    /// Residual position error, metres.
    pub position_error_m: f64,
    /// Residual orientation error, radians, in `[0, pi]`.
    pub orientation_error_rad: f64,
    /// Work done: iterations of a numerical solver (over all restarts), theta3 samples
    /// evaluated by [`AnalyticIk::search`](super::AnalyticIk::search), `1` for one closed-form
    /// solve.
    pub iterations: usize,
    /// Random restarts used (Levenberg-Marquardt), otherwise 0.
    pub restarts: usize,
    /// Iterations in which `J J^T` was singular (numerically) and a damped step was taken
    /// instead of the pseudo-inverse step (Algorithm 2), otherwise 0.
    pub singular_steps: usize,
    /// The analytic branch, when the analytic solver produced the configuration.
    pub branch: Option<Branch>,
}

impl<const N: usize> IkSolution<N> {
    /// Whether both residuals are within `tolerance`.
    #[inline]
    pub fn within(&self, tolerance: &super::Tolerance) -> bool {
        self.position_error_m <= tolerance.position_m
            && self.orientation_error_rad <= tolerance.orientation_rad
    }
}

impl<const N: usize> fmt::Display for IkSolution<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "q = [")?;
        for (i, q) in self.q.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{q:.6}")?;
        }
        write!(
            f,
            "], position error {:.3e} m, orientation error {:.3e} rad",
            self.position_error_m, self.orientation_error_rad
        )?;
        if let Some(b) = self.branch {
            write!(f, ", {b}")?;
        }
        Ok(())
    }
}
