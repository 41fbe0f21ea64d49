//! The shape of a closed-form IK plan: what the compiler's structure detection decides
//! (`dh_codegen::geometry`) and what the runtime's plans solve (`generated_kin::closed_form`),
//! named once so that the emitted code, the command line and the runtime agree.

/// The closed-form class of a 6R arm, in the chain order its plan solves (see
/// [`PlanShape::reversed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// Axes 4, 5, 6 meet in one point (PUMA 560, KUKA KR): the wrist centre is placed by
    /// joints 1-3 as `position` says, then SP2 gives joints 4, 5 and SP1 joint 6.
    SphericalWrist {
        /// How joints 1-3 place the wrist centre.
        position: Position,
    },
    /// Axes 2, 3, 4 are parallel and axes 5, 6 meet (the UR family): SP4 for joint 1, SP4
    /// for joint 5, SP1 for joint 6, then the planar 3R of joints 2-4 (SP3 for joint 3, SP1
    /// for joint 2, joint 4 from the known sum).
    ThreeParallel,
}

/// How joints 1-3 place a spherical wrist's centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Position {
    /// Axes 1, 2 meet: SP3 for joint 3 (the centre's distance from the meeting point), then
    /// SP2 for joints 1, 2.
    TwoIntersecting,
    /// Axes 2, 3 are parallel: SP4 for joint 1 (the centre's height along them), SP3 for
    /// joint 3, SP1 for joint 2.
    TwoParallel,
}

/// Which plan solves an arm: the [`Class`] of its 6R, whether that 6R is solved from the tool
/// towards the base, and for a 7R arm the joint fixed to the caller's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PlanShape {
    /// The class of the 6R (after fixing `free_joint`, and reversing when `reversed`).
    pub class: Class,
    /// Solve the reversed chain (tool to base, target inverted): a spherical shoulder is the
    /// reversed chain's spherical wrist (the Panda with q7 fixed), and three parallel axes
    /// next to the tool with the first two axes meeting are the reversed UR.
    pub reversed: bool,
    /// For a 7R arm, the redundancy parameter (0-based): the joint whose value the caller
    /// passes.
    pub free_joint: Option<usize>,
}

impl Class {
    /// A short name: `"spherical wrist"`, `"three parallel axes"`.
    pub const fn name(self) -> &'static str {
        match self {
            Class::SphericalWrist { .. } => "spherical wrist",
            Class::ThreeParallel => "three parallel axes",
        }
    }
}
