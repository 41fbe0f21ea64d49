//! The types dhkin's compiler and runtime share, defined once.
//!
//! `dh-codegen` (the compiler, run by the `arm!` macro) reads a table's [`Convention`] and
//! [`JointKind`]s and counts the operations of what it emits ([`OpCounts`]); `generated-kin`
//! (the runtime) re-exports all three, so generated code and its users see one type each.
//! [`ik`] names the shape of a closed-form IK plan, which the compiler detects and the runtime
//! solves; [`lanes`] how the lane form of the emitted code groups joints into registers.
//!
//! ```
//! use dh_core::{Convention, JointKind, OpCounts};
//!
//! let counts = OpCounts { add: 40, mul: 74, neg: 4, fma: 35, sin_cos: 7, ..OpCounts::default() };
//! assert_eq!(counts.arithmetic(), 118);
//! assert_eq!(counts.fused(), 83);
//! assert_eq!(Convention::Modified.name(), "modified");
//! assert_ne!(JointKind::Revolute, JointKind::Prismatic);
//! ```

#![no_std]

pub mod ik;
pub mod lanes;
pub mod rng;

/// Which D-H convention a table is written in. A table always says; nothing is guessed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// Standard (distal) D-H: `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; joint `i` turns
    /// about `z_{i-1}`.
    Standard,
    /// Modified (proximal, Craig) D-H: `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`;
    /// joint `i` turns about `z_i`. Row `i` of the table holds `alpha_{i-1}` and `a_{i-1}`.
    Modified,
}

impl Convention {
    /// `"standard"` or `"modified"`, as a table writes it.
    pub const fn name(self) -> &'static str {
        match self {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }
}

/// Whether a joint turns (`theta = q + offset`) or slides (`d = q + offset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// `theta_i = q_i + theta` (radians).
    Revolute,
    /// `d_i = q_i + d` (metres).
    Prismatic,
}

/// What one emitted function costs. Each distinct operation is counted once (shared
/// subexpressions are computed once).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: u32,
    /// Multiplications.
    pub mul: u32,
    /// Divisions.
    pub div: u32,
    /// Negations.
    pub neg: u32,
    /// `sin_cos` pairs, one per angle (however many of sine and cosine are used).
    pub sin_cos: u32,
    /// Square roots.
    pub sqrt: u32,
    /// Multiply-adds emitted as one `mul_add` (each also counted in `add` and `mul`).
    pub fma: u32,
}

impl OpCounts {
    /// Arithmetic operations: additions, multiplications, divisions and negations.
    pub const fn arithmetic(&self) -> u32 {
        self.add + self.mul + self.div + self.neg
    }

    /// Arithmetic instructions on a target with fused multiply-add: each `mul_add` is one.
    pub const fn fused(&self) -> u32 {
        self.arithmetic() - self.fma
    }
}
