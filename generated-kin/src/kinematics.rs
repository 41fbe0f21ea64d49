//! The one trait that generated arms and the generic chain both implement, so inverse
//! kinematics and singularity avoidance work with either.

use crate::closed_form::PlanShape;
use crate::pose::{Jacobian, Pose};
use crate::scalar::Scalar;
use crate::table::{ArmChain, JointLimits};

/// Forward kinematics and the geometric Jacobian of an N-joint serial arm, in `f64`.
///
/// Frames: `fk` is `world_T_tool`; `jacobian` is the geometric Jacobian of the tool frame's
/// origin in world coordinates, rows `[v; w]`. Every method is total: finite joint values give
/// finite results.
pub trait Kinematics<const N: usize> {
    /// The arm's name.
    fn name(&self) -> &str;
    /// The joint limits; `None` for a joint without limits.
    fn limits(&self) -> [Option<JointLimits>; N];
    /// The base-to-tool pose at `q`.
    fn fk(&self, q: &[f64; N]) -> Pose<f64>;
    /// The 6xN geometric Jacobian at `q`.
    fn jacobian(&self, q: &[f64; N]) -> Jacobian<f64, N>;
    /// Both at once; implementations share the work.
    fn fk_jacobian(&self, q: &[f64; N]) -> (Pose<f64>, Jacobian<f64, N>) {
        (self.fk(q), self.jacobian(q))
    }
}

/// The generic entry points of a generated arm: the same straight-line code in any
/// [`Scalar`] (`f64`, `f32`, dual numbers for derivatives, SIMD lanes for batches), so generic
/// code (batch evaluation, gradients in the avoidance strategies) can reach it.
pub trait GeneratedArm<const N: usize>: Kinematics<N> {
    /// The arm's general chain (the type's own `CHAIN`, emitted for every source), so generic
    /// code can build the same arm's generic chain ([`crate::Chain::from_chain`]) or another
    /// baseline from it.
    const CHAIN: ArmChain<N>;
    /// The shape of the closed-form plan the arm's emitted `ik` solves with (the type's own
    /// `IK_SHAPE`), `None` for an arm without one.
    const IK_SHAPE: Option<PlanShape>;
    /// `world_T_tool` at `q`.
    fn fk_in<T: Scalar>(q: &[T; N]) -> Pose<T>;
    /// The geometric Jacobian at `q`.
    fn jacobian_in<T: Scalar>(q: &[T; N]) -> Jacobian<T, N>;
    /// Both at once.
    fn fk_jacobian_in<T: Scalar>(q: &[T; N]) -> (Pose<T>, Jacobian<T, N>);
    /// `det(J J^T)` (`det(J^T J)` for fewer than six joints), from the derived predicates.
    fn det_jjt_in<T: Scalar>(q: &[T; N]) -> T;
}
