//! Why an inverse-kinematics solve gave no solution, with the evidence.

use core::fmt;

use super::report::IkSolution;

/// Why a solver returned no solution. Every variant carries the evidence: the offending
/// value, or the closest candidate found (its residuals say how close).
///
/// A `closest` candidate is *not* a solution: its residual exceeds the tolerance, or (for
/// [`IkError::NoSolutionInLimits`]) some of its joints are outside their limits.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum IkError<const N: usize> {
    /// An entry of the target pose is NaN or infinite.
    NonFiniteTarget {
        /// Entry index in [`Pose::to_row_major`](crate::Pose::to_row_major) order: 0..9 the
        /// rotation row-major, 9..12 the translation.
        entry: usize,
        /// The offending value.
        value: f64,
    },
    /// The target rotation is not a rotation matrix within the tolerance.
    NotARotation {
        /// The larger of `max |R R^T - I|` (entrywise) and `|det R - 1|`.
        error: f64,
        /// The tolerance it exceeds
        /// ([`ROTATION_TOLERANCE`](crate::pose_error::ROTATION_TOLERANCE)).
        tolerance: f64,
    },
    /// A seed or previous configuration has a NaN or infinite entry.
    NonFiniteSeed {
        /// Joint index, 0-based.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A solver parameter is out of its range (for instance fewer than 4 samples a layer,
    /// a non-positive epsilon or tolerance, a NaN theta3).
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value (counts converted to `f64`).
        value: f64,
    },
    /// The analytic solver does not apply to this arm's table.
    UnsupportedArm {
        /// Which structural requirement fails.
        reason: &'static str,
    },
    /// The pose is out of reach (analytic: the wrist centre is too far from or too near to
    /// the shoulder, or no theta3 places it; the closed-form values with their square-root
    /// and arc-sine arguments clamped are the closest candidate).
    Unreachable {
        /// The closest candidate, with its residuals.
        closest: Option<IkSolution<N>>,
    },
    /// Closed-form solutions exist but none has every joint within its limits.
    NoSolutionInLimits {
        /// A candidate that reaches the pose but violates a limit (its `q` is outside).
        closest: Option<IkSolution<N>>,
    },
    /// An iterative solver used its whole budget without reaching the tolerance.
    NotConverged {
        /// The best iterate (lowest residual), within the limits.
        closest: Option<IkSolution<N>>,
        /// Iterations spent, over all restarts.
        iterations: usize,
    },
}

impl<const N: usize> IkError<N> {
    /// The closest candidate, when the variant carries one.
    pub fn closest(&self) -> Option<&IkSolution<N>> {
        match self {
            IkError::Unreachable { closest }
            | IkError::NoSolutionInLimits { closest }
            | IkError::NotConverged { closest, .. } => closest.as_ref(),
            _ => None,
        }
    }
}

fn write_closest<const N: usize>(
    f: &mut fmt::Formatter<'_>,
    closest: &Option<IkSolution<N>>,
) -> fmt::Result {
    match closest {
        Some(c) => write!(f, "; closest candidate: {c}"),
        None => Ok(()),
    }
}

impl<const N: usize> fmt::Display for IkError<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NonFiniteTarget { entry, value } => write!(
                f,
                "target pose entry {entry} (R row-major, then p) = {value} is not finite"
            ),
            IkError::NotARotation { error, tolerance } => write!(
                f,
                "target rotation is not orthonormal with det +1: error {error:.3e} exceeds \
                 {tolerance:.0e}"
            ),
            IkError::NonFiniteSeed { index, value } => {
                write!(f, "seed joint {index} = {value} is not finite")
            }
            IkError::InvalidParameter { name, value } => {
                write!(f, "invalid solver parameter {name} = {value}")
            }
            IkError::UnsupportedArm { reason } => {
                write!(
                    f,
                    "the analytic solver does not apply to this arm: {reason}"
                )
            }
            IkError::Unreachable { closest } => {
                write!(f, "the target pose is out of reach")?;
                write_closest(f, closest)
            }
            IkError::NoSolutionInLimits { closest } => {
                write!(f, "no solution within the joint limits")?;
                write_closest(f, closest)
            }
            IkError::NotConverged {
                closest,
                iterations,
            } => {
                write!(f, "not converged after {iterations} iterations")?;
                write_closest(f, closest)
            }
        }
    }
}

impl<const N: usize> core::error::Error for IkError<N> {}
