//! `arm!`: a D-H table in, straight-line forward kinematics and Jacobian out.
//!
//! This crate only converts token streams at the edges; everything else lives in
//! [`dh_codegen`], a normal library that the CLI and the tests use too.
//!
//! The macro is meant to be used through `generated-kin` (as `generated_kin::arm!`), whose types
//! the generated code names:
//!
//! ```
//! dh_macro::arm! {
//!     arm Planar2 {
//!         convention: standard,
//!         joints: {
//!             j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
//!             j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
//!         },
//!     }
//! }
//!
//! // Stretched out along x: the end at 1.5 m.
//! let pose = Planar2::fk(&[0.0_f64, 0.0]);
//! assert!((pose.translation[0] - 1.5).abs() < 1e-12);
//! // Folded back at the elbow: 1.0 - 0.5.
//! let pose = Planar2::fk(&[0.0, std::f64::consts::PI]);
//! assert!((pose.translation[0] - 0.5).abs() < 1e-12);
//! ```

/// Generates a zero-sized arm type with `fk`, `jacobian`, `fk_jacobian`, its table and its
/// operation counts, from a D-H table written inline or in a file:
///
/// ```ignore
/// generated_kin::arm!(file = "arms/jaco2.dh"); // relative to the invoking crate's Cargo.toml
/// generated_kin::arm! {
///     arm Planar2 {
///         convention: standard,
///         joints: {
///             j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
///             j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
///         },
///     }
/// }
/// ```
///
/// Or from a URDF, the chain between two links (`base` defaults to the root link, `tip` to the
/// single leaf; `snap = 1e-9` or `snap = off` sets the snapping of near-exact angles, default
/// 1e-5 rad; `name` is required):
///
/// ```ignore
/// generated_kin::arm!(urdf = "urdf/ur5.urdf", base = "base_link", tip = "tool0", name = Ur5Urdf);
/// ```
///
/// A malformed table is a compile error pointing at the offending token (for a file: its
/// `line:column` in the message, under the file name; a URDF's error likewise, at the path).
#[proc_macro]
pub fn arm(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    dh_codegen::expand(input.into()).into()
}
