//! generated-kin: the runtime of dhkin.
//!
//! The bundled arms (generated at compile time by [`arm!`] from `arms/*.dh`), the one
//! [`Kinematics`] trait that generated arms and the generic numeric [`chain`] both implement,
//! and the plain-array [`Pose`] and [`Jacobian`] types the emitted code returns.

// Lets the macro's absolute paths (`::generated_kin::...`) work inside this crate too.
extern crate self as generated_kin;

pub mod chain;
pub mod dual;
pub mod error;
pub mod ik;
pub mod arms;
pub mod batch;
pub mod avoid;
pub mod kinematics;
pub mod ops;
pub mod pose;
pub mod pose_error;
pub mod scalar;
pub mod simd;
pub mod singularity;
pub mod table;
pub mod trig;

pub use batch::BatchError;
pub use chain::{Chain, DynChain};
pub use dh_macro::arm;
pub use error::ChainError;
pub use ik::{IkError, IkSolution};
pub use kinematics::{GeneratedArm, Kinematics};
pub use ops::OpCounts;
pub use pose::{Jacobian, Pose};
pub use scalar::Scalar;
pub use singularity::{SingularClass, Singularities, SingularityInfo, SingularityReport, SingularityValues};
pub use table::{ArmTable, Convention, JointKind, JointLimits, Link};
