//! Exact arm geometry: the general joint model under every source (D-H tables now, URDF
//! later), its product-of-exponentials form at the zero configuration, and structure
//! detection (which axes are parallel, which meet and where, the arm's closed-form IK class).
//!
//! - [`JointModel`]: `base · (fixed_1 · M_1(q_1)) ··· (fixed_n · M_n(q_n)) · tool`, each
//!   `fixed_i` an exact rigid transform and `M_i` a turn about or slide along an exact unit
//!   axis (a reversed joint is a negated axis). [`JointModel::from_dh`] lowers standard and
//!   modified D-H tables.
//! - [`Poe`]: the axes `(h_i, p_i)` and the tool frame at `q = 0`, exact, in the world frame.
//! - [`Structure`]: the exact relations between axes and the [`IkClass`] (spherical wrist,
//!   spherical shoulder, three parallel axes; for a 7R arm the joint to fix), with a
//!   `Display` that says in words what was found or looked for and not found.
//! - [`PlanSource`]: the plan of a table or chain, from its own structure or, for a calibrated arm
//!   near a decomposable one, from its idealisation ([`ideal`]).
//!
//! # Exact numbers
//!
//! Every coordinate is an [`Exact`]: an element `a + b√2 + c√3 + d√6` of the field Q(√2, √3)
//! with rational `a..d`. Why this and not symbols or the `poly` engine:
//! - **Angles.** Rotations by multiples of pi/12 have their sines and cosines in this field
//!   (pi/2 multiples are rational, pi/4 and pi/6 need √2 and √3, pi/12 both); that covers the
//!   D-H twists and offsets of real arms and URDF's rpy angles once snapped to pi/12. Other
//!   angles (pi/5, pi/8, a calibrated 1.5709) have no exact form here: lowering fails with
//!   [`GeometryError::InexactAngle`] naming the value, and the structure is then "none" with
//!   that reason, not a guess.
//! - **Lengths** are exact rationals: the shortest decimal of the model's `f64`, which is the
//!   decimal the table wrote (see [`exact::length`]). So sums that should cancel cancel, also
//!   between different entries (`0.1 - 0.05 - 0.05`), which symbolic lengths (one symbol per
//!   entry, as the singularity analysis uses) would miss, and equal lengths of different rows
//!   (the PUMA's `a2 = d4 = 0.4318`) are equal. A zero test is then a test of four rationals.
//! - The `poly` engine works in polynomials of joint sines and cosines with symbolic lengths;
//!   here nothing varies (the configuration is fixed at `q = 0` and relations are proved
//!   invariant by rule), so a field of numbers is enough, far cheaper, and has division (the
//!   intersection point of two lines needs it).
//!
//! The rational type comes from one adapter file, [`exact`], so that it can be re-pointed when
//! the two exact rational types of the crate are merged.

pub mod chain;
pub mod exact;
pub mod frame;
pub mod ideal;
pub mod number;
pub mod structure;
#[cfg(test)]
mod tests;

pub use chain::{ChainJoint, JointModel, Motion, Poe, PoeAxis};
pub use frame::{Frame, Vec3};
pub use ideal::{PlanSource, Snapped, Tolerance, idealise, idealise_chain};
pub use number::Exact;
pub use structure::{AxisPair, IkClass, PositionSolve, Relation, Structure};

use core::fmt;

/// Why an exact geometric model could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum GeometryError {
    /// An angle that is not an exact multiple of pi/12.
    InexactAngle {
        /// Which value (`alpha of j5`, `base factor 1 (rot_y)`).
        what: String,
        /// The angle, radians.
        value: f64,
    },
    /// Exact arithmetic overflowed `i128` (or a length was not finite).
    Overflow,
    /// Division by an exact zero.
    DivisionByZero,
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::InexactAngle { what, value } => write!(
                f,
                "{what} = {value} rad is not an exact multiple of pi/12 (exact angles are written \
                 with pi, e.g. `pi/2`)"
            ),
            GeometryError::Overflow => f.write_str("exact arithmetic overflowed"),
            GeometryError::DivisionByZero => f.write_str("division by an exact zero"),
        }
    }
}

impl std::error::Error for GeometryError {}
