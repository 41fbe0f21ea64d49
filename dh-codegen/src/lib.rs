//! dh-codegen: the dhkin kinematics compiler as a library.
//!
//! Pipeline, one stage a module:
//!
//! 1. [`parse`]: one grammar, from macro tokens or from text, into
//! 2. [`model`]: the validated D-H table ([`DhTable`]).
//! 3. [`derive`](mod@derive): the kinematics (forward kinematics, Jacobian) as expressions in
//!    the [`sym`] engine, and the singularity analysis ([`derive::singular`]: spherical wrist,
//!    minors, factors, conditions, why a minor vanishes), computed exactly in [`poly`]
//!    (polynomials over the rationals: normal forms, gcds, factoring; the largest part).
//! 4. [`lower`]: scheduled straight-line programs with operation counts ([`ArmPrograms`]).
//! 5. [`emit`]: Rust tokens (`quote!` only there), paths into the runtime `generated_kin`.
//!
//! Beside the pipeline, [`geometry`] sees the arm as joint axes and points rather than D-H rows
//! (an exact general joint model, its product-of-exponentials form, which axes meet or are
//! parallel, and the arm's closed-form IK class): the front of the IK compiler, written so that
//! any source of a chain (a D-H table today, a URDF next) lowers to it.
//!
//! [`compile`] runs stages 3 and 4 for one table (through its general joint chain,
//! [`joints::JointChain`]) and returns them as a [`Compiled`], whose [`Compiled::tokens`] runs
//! stage 5; [`compile_chain`] does the same for a chain that no table wrote (a URDF's); [`expand`] is the macro's whole job (parse, compile,
//! emit). [`report`] only formats a [`Compiled`]'s analysis as text and data (`dhkin derive`).
//! [`urdf`] is the second source of arms: a URDF's chain between two links, read into the same
//! general joint model ([`joints::JointChain`]) as a D-H table.
//!
//! Nothing here needs a compiler in the loop: the CLI derives and emits for any table at run
//! time.
//!
//! Feature `pretty`: `Compiled::source`, the emitted items as formatted Rust.
//!
//! The macro's whole job, [`expand`], as a library call: tokens of a table in, the arm's items
//! out (a malformed table gives `compile_error!` items instead, never a panic):
//!
//! ```
//! let table: proc_macro2::TokenStream = "
//!     arm Planar2 {
//!         convention: standard,
//!         joints: {
//!             j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
//!             j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
//!         },
//!     }"
//! .parse()
//! .unwrap();
//! let items = dh_codegen::expand(table).to_string();
//! assert!(items.contains("Planar2") && items.contains("fn fk_jacobian"));
//! assert!(!items.contains("compile_error"));
//!
//! let broken: proc_macro2::TokenStream = "arm Broken { convention: sideways }".parse().unwrap();
//! assert!(dh_codegen::expand(broken).to_string().contains("compile_error"));
//! ```

pub mod derive;
pub mod emit;
pub mod geometry;
pub mod joints;
pub mod lanes;
pub mod lower;
pub mod model;
pub mod parse;
mod pipeline;
pub mod poly;
pub mod report;
pub mod sym;
pub mod urdf;

pub use derive::{Derived, derive};
pub use lower::{ArmCounts, ArmPrograms, OpCounts, Program};
pub use model::DhTable;
pub use pipeline::{Compiled, UrdfSource, compile, compile_chain, compile_urdf, expand};
