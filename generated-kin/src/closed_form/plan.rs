//! The interpreted plan: an arm in product-of-exponentials form, its class checked, solved
//! for every branch of a target pose.

use super::arm::PoeArm;
use super::class::{Class, ClassError, Geometry};
use super::linalg::{Mat3, mul_t, mul_vec, rotation_defect, sub};
use super::solution::{Branch, IkSolution, IkSolutions, Singularity, angle_in_limits};
use super::{parallel, spherical};
use crate::pose::Pose;
use crate::subproblem::Vec3;

/// How far a target's rotation may be from orthonormal (the largest entry of
/// `|R R^T - I|`, and `|det R - 1|`); it is used as given, not projected.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Why a target (or seed, or fixed value) cannot be solved for; never an unreachable pose,
/// which gives least-squares candidates instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveError {
    /// A target entry is NaN or infinite.
    NonFiniteTarget,
    /// The target's rotation is not one within [`ROTATION_TOLERANCE`].
    NotARotation {
        /// Its defect (see [`ROTATION_TOLERANCE`]).
        defect: f64,
    },
    /// A seed entry is NaN or infinite.
    NonFiniteSeed,
    /// The fixed joint's value has no representative within its limits (or is not finite).
    FixedOutsideLimits {
        /// The joint (0-based).
        joint: usize,
        /// The value given.
        value: f64,
    },
}

impl core::fmt::Display for SolveError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SolveError::NonFiniteTarget => write!(f, "the target has a NaN or infinite entry"),
            SolveError::NotARotation { defect } => write!(
                f,
                "the target's rotation is not orthonormal (defect {defect:e} > {ROTATION_TOLERANCE:e})"
            ),
            SolveError::NonFiniteSeed => write!(f, "the seed has a NaN or infinite entry"),
            SolveError::FixedOutsideLimits { joint, value } => write!(
                f,
                "joint {}'s fixed value {value} is outside its limits (or not finite)",
                joint + 1
            ),
        }
    }
}

/// What the class solvers produce for each branch before the limits: `q`, the branch, the
/// exact flag and the singularity.
pub(super) struct Raw {
    pub q: [f64; 6],
    pub branch: Branch,
    pub exact: bool,
    pub singular: Singularity,
}

/// The displacement `G = T_target T_0^{-1}` that the joints' motions make: `E_1 ... E_6 = G`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Displacement {
    pub rotation: Mat3,
    pub translation: Vec3,
}

impl Displacement {
    fn new(target: &Pose<f64>, tool: &Pose<f64>) -> Displacement {
        let rotation = mul_t(&target.rotation, &tool.rotation);
        let translation = sub(&target.translation, &mul_vec(&rotation, &tool.translation));
        Displacement {
            rotation,
            translation,
        }
    }

    /// `G x`.
    pub fn apply(&self, x: &Vec3) -> Vec3 {
        let r = mul_vec(&self.rotation, x);
        [
            r[0] + self.translation[0],
            r[1] + self.translation[1],
            r[2] + self.translation[2],
        ]
    }
}

/// The closed-form plan of a 6R arm: every branch of a pose by the subproblems of its
/// [`Class`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    arm: PoeArm<6>,
    class: Class,
    geometry: Geometry,
}

fn check_target(target: &Pose<f64>) -> Result<(), SolveError> {
    if !target.to_row_major().iter().all(|x| x.is_finite()) {
        return Err(SolveError::NonFiniteTarget);
    }
    let defect = rotation_defect(&target.rotation);
    if defect.is_nan() || defect > ROTATION_TOLERANCE {
        return Err(SolveError::NotARotation { defect });
    }
    Ok(())
}

fn check_seed<const N: usize>(seed: Option<&[f64; N]>) -> Result<(), SolveError> {
    match seed {
        Some(s) if !s.iter().all(|x| x.is_finite()) => Err(SolveError::NonFiniteSeed),
        _ => Ok(()),
    }
}

impl Plan {
    /// The plan of `arm` for `class`, after checking that the arm fits the class within
    /// [`GEOMETRY_TOLERANCE`](super::GEOMETRY_TOLERANCE) and that none of its subproblems is
    /// degenerate for every pose.
    pub fn new(arm: PoeArm<6>, class: Class) -> Result<Plan, ClassError> {
        let arm = arm.checked().map_err(ClassError::Arm)?;
        let geometry = Geometry::checked(&arm, class)?;
        Ok(Plan {
            arm,
            class,
            geometry,
        })
    }

    /// The plan of a D-H table ([`PoeArm::from_table`]).
    #[cfg(feature = "std")]
    pub fn from_table(table: &crate::table::ArmTable<6>, class: Class) -> Result<Plan, ClassError> {
        Plan::new(PoeArm::from_table(table).map_err(ClassError::Arm)?, class)
    }

    /// The arm.
    pub fn arm(&self) -> &PoeArm<6> {
        &self.arm
    }

    /// The class.
    pub fn class(&self) -> Class {
        self.class
    }

    /// Every branch of `target` (`world_T_tool`) within the limits: the exact solutions, or,
    /// for an unreachable pose, the least-squares candidates (`exact` false). `seed` gives a
    /// free joint's value at a singular pose and the representatives of joints whose limits
    /// span a turn or more. Errors only for a non-finite target or seed, or a target whose
    /// rotation is not one.
    pub fn solve(
        &self,
        target: &Pose<f64>,
        seed: Option<&[f64; 6]>,
    ) -> Result<IkSolutions<6>, SolveError> {
        check_target(target)?;
        check_seed(seed)?;
        Ok(solve_checked(&self.arm, &self.geometry, target, seed))
    }
}

/// The solutions of a checked target: the class's solver, then each branch's joints into the
/// limits (branches without a representative dropped).
fn solve_checked(
    arm: &PoeArm<6>,
    geometry: &Geometry,
    target: &Pose<f64>,
    seed: Option<&[f64; 6]>,
) -> IkSolutions<6> {
    let g = Displacement::new(target, &arm.tool);
    let mut out = IkSolutions::new();
    let mut emit = |raw: Raw| {
        let mut q = [0.0; 6];
        for (j, slot) in q.iter_mut().enumerate() {
            match angle_in_limits(raw.q[j], arm.limits[j], seed.map(|s| s[j])) {
                Some(v) => *slot = v,
                None => return,
            }
        }
        out.push(IkSolution {
            q,
            branch: raw.branch,
            exact: raw.exact,
            singular: raw.singular,
        });
    };
    match *geometry {
        Geometry::SphericalWrist {
            position,
            centre,
            shoulder,
            across6,
        } => spherical::solve(
            arm,
            &spherical::Points {
                position,
                centre,
                shoulder,
                across6,
            },
            &g,
            seed,
            &mut emit,
        ),
        Geometry::ThreeParallel {
            wrist,
            sign3,
            sign4,
            across,
        } => parallel::solve(
            arm,
            &parallel::Points {
                wrist,
                sign3,
                sign4,
                across,
            },
            &g,
            seed,
            &mut emit,
        ),
    }
    out
}

/// The closed-form plan of a 7R arm with one joint fixed (the redundancy parameter, its
/// value given per solve): the joint is folded into the chain ([`PoeArm::fix_joint`]) and
/// the 6R left is solved by its [`Class`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RedundantPlan {
    arm: PoeArm<7>,
    fixed: usize,
    class: Class,
    /// Index in the 6R -> index in the 7R.
    map: [usize; 6],
}

/// The fixed values at which [`RedundantPlan::new`] checks the class (it must hold for every
/// value; these are generic ones).
const CHECK_VALUES: [f64; 3] = [0.0, 1.137, -2.291];

impl RedundantPlan {
    /// The plan of `arm` with joint `fixed` (0-based) as the parameter, the other six of
    /// `class`, checked at a few fixed values.
    pub fn new(arm: PoeArm<7>, fixed: usize, class: Class) -> Result<RedundantPlan, ClassError> {
        let arm = arm.checked().map_err(ClassError::Arm)?;
        let mut map = [0; 6];
        for (slot, j) in map.iter_mut().zip((0..7).filter(|&j| j != fixed)) {
            *slot = j;
        }
        for value in CHECK_VALUES {
            let six = arm.fix_joint(fixed, value).map_err(ClassError::Arm)?;
            Geometry::checked(&six, class).map_err(|e| e.renumber(&map))?;
        }
        Ok(RedundantPlan {
            arm,
            fixed,
            class,
            map,
        })
    }

    /// The plan of a D-H table ([`PoeArm::from_table`]).
    #[cfg(feature = "std")]
    pub fn from_table(
        table: &crate::table::ArmTable<7>,
        fixed: usize,
        class: Class,
    ) -> Result<RedundantPlan, ClassError> {
        RedundantPlan::new(
            PoeArm::from_table(table).map_err(ClassError::Arm)?,
            fixed,
            class,
        )
    }

    /// The arm.
    pub fn arm(&self) -> &PoeArm<7> {
        &self.arm
    }

    /// The fixed joint (0-based).
    pub fn fixed_joint(&self) -> usize {
        self.fixed
    }

    /// The class of the six others.
    pub fn class(&self) -> Class {
        self.class
    }

    /// Every branch of `target` with the fixed joint at `value` (radians; taken modulo 2 pi
    /// into its limits), as [`Plan::solve`]. Singular joints are numbered in the 7R.
    pub fn solve(
        &self,
        target: &Pose<f64>,
        value: f64,
        seed: Option<&[f64; 7]>,
    ) -> Result<IkSolutions<7>, SolveError> {
        check_target(target)?;
        check_seed(seed)?;
        let fixed_value = angle_in_limits(
            value,
            self.arm.limits[self.fixed],
            seed.map(|s| s[self.fixed]),
        )
        .filter(|v| v.is_finite())
        .ok_or(SolveError::FixedOutsideLimits {
            joint: self.fixed,
            value,
        })?;
        let six = self.arm.fix_joint(self.fixed, fixed_value).map_err(|_| {
            SolveError::FixedOutsideLimits {
                joint: self.fixed,
                value,
            }
        })?;
        let seed6 = seed.map(|s| self.map.map(|j| s[j]));
        let geometry = Geometry::of(&six, self.class);
        let solutions = solve_checked(&six, &geometry, target, seed6.as_ref());
        let mut out = IkSolutions::new();
        for s in &solutions {
            let mut q = [fixed_value; 7];
            for (k, &j) in self.map.iter().enumerate() {
                q[j] = s.q[k];
            }
            out.push(IkSolution {
                q,
                branch: s.branch,
                exact: s.exact,
                singular: Singularity {
                    coupled: s.singular.coupled.renumber(&self.map),
                    double_root: s.singular.double_root.renumber(&self.map),
                },
            });
        }
        Ok(out)
    }
}
