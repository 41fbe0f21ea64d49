//! Singularity avoidance: a resolved-rate path follower with four strategies (the paper's
//! experiment 4.2 with them is `generated_kin::paper::exp42`, feature `paper`).
//!
//! - [`path`]: Cartesian paths (straight segments at given velocities, orientation held or
//!   turning at a constant rate), parameterised by nominal time.
//! - [`strategy`]: the strategies as one enum with parameters: `none` (pseudo-inverse), `dls`
//!   (damped least squares, variable damping), `redundancy` (null-space gradient of a
//!   manipulability cost), `consistent` (singularity-consistent tracking).
//! - [`follower`]: the control loop (control period, open or closed loop, joint-speed and
//!   joint-position limits), logging every cycle.
//! - [`sigma`]: `sigma_min(J)`, `det(J J^T)`, the pseudo-inverse, null-space projector and the
//!   adjugate of `J J^T`, all from an LQ factorisation: no SVD in the loop.
//! - [`crate::dual`] (re-exported): forward-mode dual numbers, so a generated arm's generic Jacobian gives
//!   `dJ/dq_k` exactly ([`JacobianDerivatives`]).
//!
//! The design, the choices made and the comparison with the paper are in
//! `docs/avoidance.md`.

pub use crate::dual;
mod dls;
pub mod follower;
pub mod path;
pub mod sigma;
pub mod strategy;

pub use crate::dual::Dual;
pub use dls::{DlsState, DlsStep};
pub use follower::{
    Events, Feedback, Follower, FollowerConfig, FollowerError, Outcome, Run, Sample, Turns,
};
pub use path::{LinePath, PathError, PathPoint, Segment};
pub use sigma::{Lq, SigmaMin, SingularJjt, sigma_min};
pub use strategy::{
    Consistent, Cost, Dls, RateError, Redundancy, StepControl, Strategy, TimeScaling,
};

use nalgebra::Vector3;

use crate::chain::Chain;
use crate::kinematics::{GeneratedArm, Kinematics};
use crate::pose::Jacobian;
use crate::table::JointKind;

/// An arm whose Jacobian's partial derivatives `dJ/dq_k` are available exactly (not by
/// finite differences): what the `redundancy` strategy needs for its analytic gradients.
///
/// Every generated arm ([`GeneratedArm`], bundled or made by `arm!` in any crate) implements
/// it by evaluating its generic Jacobian at dual numbers ([`dual::jacobian_derivatives_with`]).
/// The generic [`Chain`] implements it by the closed-form derivative of the geometric
/// Jacobian (joint `k` turns every axis and point distal to it).
pub trait JacobianDerivatives<const N: usize>: Kinematics<N> {
    /// `(J(q), [dJ/dq_0, ..., dJ/dq_{N-1}])`.
    fn jacobian_derivatives(&self, q: &[f64; N]) -> (Jacobian<f64, N>, [Jacobian<f64, N>; N]);
}

impl<A: GeneratedArm<N>, const N: usize> JacobianDerivatives<N> for A {
    fn jacobian_derivatives(&self, q: &[f64; N]) -> (Jacobian<f64, N>, [Jacobian<f64, N>; N]) {
        dual::jacobian_derivatives_with(q, A::jacobian_in::<Dual<N>>)
    }
}

impl<const N: usize> JacobianDerivatives<N> for Chain<N> {
    /// Closed form, in world coordinates, with `(o_j, z_j)` the axis of joint `j` and `p` the
    /// tool point: joint `k` moves axis `j` only if `k < j`; a revolute `k` turns directions
    /// by `z_k x .` and points `x` by `z_k x (x - o_k)`, a prismatic `k` moves points by
    /// `z_k`. Then `d/dq_k [z_j x (p - o_j); z_j]` and `d/dq_k [z_j; 0]` by the product rule.
    fn jacobian_derivatives(&self, q: &[f64; N]) -> (Jacobian<f64, N>, [Jacobian<f64, N>; N]) {
        let frames = self.frames(q);
        let zero = Vector3::zeros();
        // The directions of motion: a reversed joint moves about (along) its axis negated.
        let axes: [(Vector3<f64>, Vector3<f64>); N] = core::array::from_fn(|j| {
            frames
                .joint_axis(j)
                .map_or((zero, zero), |(o, z)| (o, z * self.joints()[j].sign()))
        });
        let kinds = self.joints().map(|j| j.kind);
        let p = frames.tool_origin();
        let mut jac = [[0.0; N]; 6];
        let mut dj = [[[0.0; N]; 6]; N];
        for j in 0..N {
            let (o_j, z_j) = axes[j];
            let col = match kinds[j] {
                JointKind::Revolute => (z_j.cross(&(p - o_j)), z_j),
                JointKind::Prismatic => (z_j, zero),
            };
            for r in 0..3 {
                jac[r][j] = col.0[r];
                jac[r + 3][j] = col.1[r];
            }
        }
        for k in 0..N {
            let (o_k, z_k) = axes[k];
            let revolute_k = kinds[k] == JointKind::Revolute;
            // Motion of a point x and of a direction d under joint k.
            let dpoint = |x: &Vector3<f64>| {
                if revolute_k {
                    z_k.cross(&(x - o_k))
                } else {
                    z_k
                }
            };
            let ddir = |d: &Vector3<f64>| if revolute_k { z_k.cross(d) } else { zero };
            let dp = dpoint(&p);
            for j in 0..N {
                let (o_j, z_j) = axes[j];
                let (dz, d_o) = if k < j {
                    (ddir(&z_j), dpoint(&o_j))
                } else {
                    (zero, zero)
                };
                let dcol = match kinds[j] {
                    JointKind::Revolute => (dz.cross(&(p - o_j)) + z_j.cross(&(dp - d_o)), dz),
                    JointKind::Prismatic => (dz, zero),
                };
                for r in 0..3 {
                    dj[k][r][j] = dcol.0[r];
                    dj[k][r + 3][j] = dcol.1[r];
                }
            }
        }
        (jac, dj)
    }
}
