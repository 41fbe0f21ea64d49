//! The geometric subproblems of closed-form inverse kinematics, solved at run time: the
//! building blocks that the compiled and the interpreted IK plans call, one per joint or pair
//! of joints (the chain of subproblems per arm class is named by `dh_codegen::geometry`).
//!
//! `R(k, t)` is the rotation about the unit axis `k` by the angle `t` (right-handed). Every
//! vector is in one frame, the caller's (a plan expresses the axes and points of one step in
//! one frame; none of these functions knows about frames), and the axes pass through the
//! origin: a plan subtracts the point on the axis first.
//!
//! | function | finds | solutions |
//! |---|---|---|
//! | [`sp1`] | `t` with `R(k, t) p1 = p2` | 1 |
//! | [`sp2`] | `t1, t2` with `R(k1, t1) p1 = R(k2, t2) p2` | 0, 1 or 2 |
//! | [`sp3`] | `t` with `\|R(k, t) p1 - p2\| = d` | 0, 1 or 2 |
//! | [`sp4`] | `t` with `h^T R(k, t) p = d` | 0, 1 or 2 |
//!
//! The extended SP2 (`p0 + R(k1, t1) p1 = R(k2, t2) p2`), SP5 and SP6 (quartics) are not here.
//! The planar 3R of the UR class needs none of its own: SP3 gives its middle joint, SP1 the
//! first, and the last is the known sum minus the two ([`wrap_angle`] brings it into range).
//!
//! # Results
//!
//! Each function returns a [`Solutions`]: up to `N` values in a fixed array (no heap), and
//! two flags for the set:
//! - **exact** ([`Solutions::is_exact`]): every value satisfies the equation within the
//!   tolerance. Otherwise the values are the **least-squares candidates**: where the equation
//!   has no solution, the values that minimise its residual (each function's doc says which
//!   residual). A valid input always gets at least one value: the exact solutions, or else
//!   the least-squares candidates.
//! - **degenerate** ([`Solutions::is_degenerate`]): an angle is free, i.e. the residual varies
//!   by at most `2 tol · scale` over it (a point on the axis, parallel axes of SP2, `h`
//!   parallel to `k` in SP4). The value returned for a free angle is the minimiser of the
//!   residual where there is a meaningful one, else 0; a plan takes it from a seed instead.
//!
//! A result is empty only for an invalid input: a NaN or infinite entry, or an axis (or SP4's
//! `h`) of length zero. Axes need not be unit: one whose squared length differs from 1 by more
//! than `8 eps` is normalised first (a plan passes exact unit axes, which skip that).
//!
//! # Tolerance
//!
//! "Within the tolerance" is relative: the residual is at most `tol · scale`, with `scale` the
//! largest absolute coordinate of the points (and `|d|`) of the call, and `tol` =
//! [`EXACT_TOLERANCE`] (`1e-12`) unless given (the `*_with_tolerance` forms). A distance or
//! height beyond the end of its range by at most `tol · scale` gives one (double) root at the
//! end, flagged exact; inside the range, two roots closer than [`DOUBLE_ROOT_SINE`] (in the sine
//! of their half-distance) are one double root. (Inside, the angle decides, not the residual:
//! a residual tolerance would snap roots up to `sqrt(2 tol)` rad apart onto one.)
//!
//! # Numerics
//!
//! Angles come from `atan2` only, as `atan2(sin, cos)` of unnormalised pairs, in `[-pi, pi]`
//! (`-pi` only from a signed zero). Where a textbook form takes `acos(c / r)` the sine is
//! computed from factored differences instead (`sqrt((r - c)(r + c))`, and for SP3 the
//! product of the distance differences), and the two roots `phi ± psi` are formed as one
//! `atan2` each by the angle-sum identities. Components along and across an axis are taken
//! from cross products (`|k × p|`, `(k × p1) · (k × p2)`), not by subtracting the projection,
//! so that points near an axis keep their relative accuracy. Inputs whose largest coordinate
//! is outside `[2^-250, 2^250]` are first scaled by a power of two (exact, and the angles do
//! not change), so that no product overflows or underflows: every finite input gives finite
//! angles.
//!
//! Everything is `f64`: the generic [`Scalar`](crate::Scalar) has no `atan2`, comparison or
//! absolute value, which these need. Nothing allocates, nothing panics, and the module builds
//! without `std` (through `libm`).

mod fixed;
#[cfg(feature = "std")]
pub(crate) mod lanes;
mod solutions;
mod sp1;
mod sp2;
mod sp3;
mod sp4;
mod turn;
pub(crate) mod vector;

#[cfg(test)]
mod tests;

pub use solutions::{AnglePairs, Angles, Solutions};
pub use sp1::{sp1, sp1_with_tolerance};
pub use sp2::{sp2, sp2_with_tolerance};
pub use sp3::{sp3, sp3_with_tolerance};
pub use sp4::{sp4, sp4_with_tolerance};
pub use vector::{Vec3, rotate, wrap_angle};
// The forms with angles as `Turn`s, for the plans (`closed_form`): they rotate by the pairs
// and take the angles only for their output.
pub(crate) use fixed::{FixedFirst, FixedSp2, FixedSp3, FixedSp4, FixedSp4Point, Sp2Point};
pub(crate) use sp1::sp1_turn;
pub(crate) use turn::Turn;
pub(crate) use vector::sqrt_const;

/// Two roots of SP3 or SP4 whose half-distance has a sine below this are one double root. Near a
/// double root a root's rounding error is about `eps / sin` of that half-distance, so above
/// this the two roots are accurate to about `1e-10` rad and both are returned; below it they are
/// one. (A tolerance on the equation's residual instead would be one on the square of the
/// angle, snapping roots up to `sqrt(2 tol)` apart onto one: 1.4e-5 rad for the plans' wrist
/// tolerance.)
pub const DOUBLE_ROOT_SINE: f64 = 1e-6;

/// The default relative tolerance for "exact" and for double roots (see the module doc).
pub const EXACT_TOLERANCE: f64 = 1e-12;
