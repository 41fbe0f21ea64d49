//! generated-kin: the runtime of dhkin.
//!
//! The bundled arms (generated at compile time by [`arm!`] from `arms/*.dh`, listed once in
//! [`bundled_arms!`]), the one
//! [`Kinematics`] trait that generated arms and the generic numeric [`chain`] both implement,
//! and the plain-array [`Pose`] and [`Jacobian`] types the emitted code returns.
//!
//! ```
//! use generated_kin::arms::Jaco2;
//! use generated_kin::{Chain, Kinematics};
//!
//! // The paper's home configuration of the JACO2, in degrees.
//! let q = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(f64::to_radians);
//! let (pose, jacobian) = Jaco2::fk_jacobian(&q);
//! let t = pose.translation;
//! assert!((t[0] - 0.2113).abs() < 1e-4 && (t[1] + 0.2656).abs() < 1e-4);
//! // The generated code agrees with the generic numeric chain of the same table.
//! let (generic, generic_jacobian) = Chain::new(&Jaco2::TABLE).fk_jacobian(&q);
//! assert!((0..3).all(|i| (generic.translation[i] - t[i]).abs() < 1e-12));
//! assert!((0..6).all(|r| (0..7).all(|c| (generic_jacobian[r][c] - jacobian[r][c]).abs() < 1e-12)));
//! ```
// Without the `std` feature the core (the generated arms, the trait, poses, the scalar trait,
// the singularity predicates, the batched trigonometry) builds for targets without an operating
// system; the numeric parts (the generic chain, IK, avoidance, batches) need `std`.
#![cfg_attr(not(feature = "std"), no_std)]

// Lets the macro's absolute paths (`::generated_kin::...`) work inside this crate too.
extern crate self as generated_kin;

pub mod arms;
mod atan2;
pub mod closed_form;
pub mod dual;
pub mod kinematics;
// The registers the lane form of the emitted `f64` code computes in (AVX2 and FMA targets).
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    target_feature = "fma"
))]
pub mod lanes;
mod math;
pub mod ops;
pub mod pose;
/// The random generator of reproducible inputs (defined in `dh-core`, shared with the compiler's
/// tests).
pub use dh_core::rng;
pub mod scalar;
pub mod simd;
pub mod singularity;
pub mod subproblem;
pub mod table;
pub mod trig;

#[cfg(feature = "std")]
pub mod avoid;
#[cfg(feature = "std")]
pub mod batch;
#[cfg(feature = "std")]
pub mod chain;
#[cfg(feature = "std")]
pub mod error;
#[cfg(feature = "std")]
pub mod ik;
#[cfg(feature = "std")]
pub mod manipulability;
#[cfg(feature = "std")]
pub mod pose_error;

#[cfg(feature = "paper")]
pub mod paper;

pub use dh_macro::arm;
pub use kinematics::{GeneratedArm, Kinematics};
pub use ops::OpCounts;
pub use pose::{Jacobian, Pose};
pub use scalar::Scalar;
pub use singularity::{
    SingularClass, Singularities, SingularityInfo, SingularityReport, SingularityValues,
};
pub use table::{ArmChain, ArmTable, ChainJoint, Convention, JointKind, JointLimits, Link};

#[cfg(feature = "std")]
pub use batch::BatchError;
#[cfg(feature = "std")]
pub use chain::{Chain, DynChain};
#[cfg(feature = "std")]
pub use error::ChainError;
#[cfg(feature = "std")]
pub use ik::{IkError, IkSolution};
