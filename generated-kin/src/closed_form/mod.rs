//! Closed-form inverse kinematics by subproblems, every branch, from numeric
//! product-of-exponentials data: for an arm read at run time ([`Plan::new`],
//! [`Plan::from_table`], checked), and for the arms `arm!` generates, whose exact structure has
//! a plan: each gets `IK_SHAPE`, `POE` (the exact geometry rounded once), `IK_PLAN =
//! Plan::exact(POE, shape)` evaluated at compile time, and `ik`. What is "compiled" there is
//! the plan's data, not per-arm code: `ik` runs [`Plan::solve`], one solver per class and
//! joint count with its subproblems inlined, over the constant plan (a branch is a fixed
//! sequence of subproblem calls, no plan interpreted step by step), so the emitted and the
//! run-time plan give the same results (verify's `emitted_ik` test) at the same speed.
//!
//! The subproblems give their angles as `(x, y)` pairs; a later step rotates by their
//! `(sin, cos)` without trigonometry, and each angle's `atan2` is taken once, for the output.
//! A branch with a joint outside its limits stops as soon as that joint is known.
//!
//! An arm is a [`PoeArm`]: unit axes `h_i` and points `p_i` at `q = 0` and the tool pose
//! `T_0`, so that `T(q) = E_1(q_1) ... E_N(q_N) T_0` ([`PoeArm::from_table`] builds it from any
//! D-H table through the generic chain's frames). The caller names its [`PlanShape`] (what
//! `dh_codegen::geometry` detects exactly: the [`Class`], whether the chain is solved
//! reversed, the free joint of a 7R arm); [`Plan::new`] checks numerically that the data fits
//! it within [`GEOMETRY_TOLERANCE`] and returns a [`ClassError`] if not.
//!
//! | class | arms | steps (see [`crate::subproblem`]) | branches |
//! |---|---|---|---|
//! | [`Class::SphericalWrist`], [`Position::TwoIntersecting`] | PUMA 560; JACO2, iiwa14 with joint 3 fixed | wrist centre; SP3 (joint 3), SP2 (1, 2); SP2 (4, 5), SP1 (6) | 8 |
//! | [`Class::SphericalWrist`], [`Position::TwoParallel`] | PUMA 560, KUKA KR | SP4 (1), SP3 (3), SP1 (2); SP2 (4, 5), SP1 (6) | 8 |
//! | [`Class::ThreeParallel`] | UR5 | SP4 (1), SP4 (5), SP1 (6), SP1 (sum of 2-4), SP3 (3), SP1 (2), sum (4) | 8 |
//!
//! A 7R arm with one joint as the redundancy parameter is a `Plan<7>` whose shape names that
//! joint: per solve its motion is folded into the joints after it ([`PoeArm::six`]) and the
//! 6R left is solved by its class. A reversed shape solves the chain from the tool
//! ([`PoeArm::reversed`]): a spherical shoulder (the Panda with q7 fixed) is the reversed
//! chain's spherical wrist.
//!
//! An arm near a decomposable one (a calibrated description, whose exact structure has no
//! class) is a [`NearPlan`]: the plan of its idealisation (`dh_codegen::geometry::ideal`)
//! gives every branch, Newton steps on the real arm polish each, and only branches verified to
//! [`POLISH_TOLERANCE`] are returned.
//!
//! # Results
//!
//! [`IkSolutions`] holds up to [`MAX_SOLUTIONS`] (8) solutions in a fixed array. Each has its
//! joint values mapped into the limits modulo `2 pi` (a branch with a joint outside them is
//! dropped), its [`Branch`] (the root of each two-root step), `exact` (false for the
//! least-squares candidates of an unreachable pose: every subproblem then returns its
//! candidate and the branch goes on) and its [`Singularity`]: the joints that are coupled
//! when one is free (one consistent solution, the free joint from the seed, 0 without one)
//! and the joints at a double root (two branches met; one is returned). [`distance`],
//! [`IkSolutions::sort_by_distance`] and [`IkSolutions::nearest`] compare angles modulo
//! `2 pi`.
//!
//! Nothing allocates and nothing panics; bad input gives a [`SolveError`], and every finite
//! target gives finite joint values. Everything but the table constructors builds without
//! `std`.

mod arm;
mod class;
mod linalg;
mod parallel;
mod plan;
#[cfg(feature = "std")]
mod polish;
mod solution;
mod spherical;
mod target;

pub use arm::{ArmDataError, PoeArm};
pub use class::{
    Class, ClassError, GEOMETRY_TOLERANCE, NONDEGENERATE_MARGIN, PlanShape, Position,
    WRIST_TOLERANCE,
};
#[cfg(feature = "std")]
pub(crate) use plan::PreparedTarget;
pub use plan::{Plan, REACH_TOLERANCE, ROTATION_TOLERANCE, SEED_LIMIT, SolveError};
#[cfg(feature = "std")]
pub use polish::{BESIDE_STEP, NearPlan, POLISH_STEPS, POLISH_TOLERANCE};
pub use solution::{
    Branch, IkSolution, IkSolutions, Joints, LIMIT_SLACK, MAX_SOLUTIONS, Sign, Singularity,
    angle_in_limits, distance,
};
