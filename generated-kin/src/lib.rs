//! generated-kin: the runtime of dhkin.
//!
//! The bundled arms (generated at compile time by [`arm!`] from `arms/*.dh`), the one
//! [`Kinematics`] trait that generated arms and the generic numeric [`chain`] both implement,
//! and the plain-array [`Pose`] and [`Jacobian`] types the emitted code returns.

// Lets the macro's absolute paths (`::generated_kin::...`) work inside this crate too.
extern crate self as generated_kin;

pub mod kinematics;
pub mod pose;
pub mod scalar;
pub mod table;

pub use dh_macro::arm;
pub use kinematics::Kinematics;
pub use pose::{Jacobian, Pose};
pub use scalar::Scalar;
pub use table::{ArmTable, Convention, JointKind, JointLimits, Link};
