//! The interpreted plan: an arm in product-of-exponentials form, its class checked, solved
//! for every branch of a target pose.

use super::arm::{ArmDataError, PoeArm, joint_motion};
use super::class::{Class, ClassError, Geometry, PlanShape};
use super::linalg::{
    Axis, add, cross, dot, mul, mul_t_vec, mul_vec, rotation_defect, scale, sub, transpose,
};
#[cfg(feature = "std")]
use super::solution::Branch;
use super::solution::{ALL_BRANCHES, IkSolution, IkSolutions, Singularity, angle_in_limits};
use super::target::{Displacement, Raw};
use super::{parallel, spherical};
use crate::pose::Pose;
use crate::subproblem::{Vec3, sqrt_const};

/// How far a target's rotation may be from orthonormal (the largest entry of
/// `|R R^T - I|`, and `|det R - 1|`); it is used as given, not projected.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// A branch the subproblems flag inexact is exact all the same when the arm's product of
/// exponentials puts the tool within this of the target (metres, and radians):
/// near a singular pose their residual tests see rounding amplified by `1 / sin` of the angle
/// from it (the UR5 at `q5 = 2e-6`), while the solution itself is accurate.
pub const REACH_TOLERANCE: f64 = 5e-10;

/// The largest seed entry (radians) a plan accepts. A free angle at a singular pose is taken
/// from the seed and turned by, while the value reported is its representative within the
/// limits; the two agree modulo `2 pi` only while `|seed| * eps` is far below the tolerance
/// (here `2e-12` rad). A seed of many turns is a caller's bug, refused by name.
pub const SEED_LIMIT: f64 = 1e4;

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
    /// A seed entry's magnitude exceeds [`SEED_LIMIT`].
    SeedOutOfRange {
        /// The joint (0-based).
        joint: usize,
        /// Its seed value.
        value: f64,
    },
    /// A 7R plan was given no free value, or a 6R plan one.
    FreeValue {
        /// Whether the plan has a free joint (and so needs the value).
        expected: bool,
    },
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
            SolveError::SeedOutOfRange { joint, value } => write!(
                f,
                "the seed of joint {} is {value:e} rad, beyond {SEED_LIMIT:e} rad (angles of so \
                 many turns lose their precision modulo 2 pi)",
                joint + 1
            ),
            SolveError::FreeValue { expected: true } => {
                write!(f, "the plan has a free joint: its value must be given")
            }
            SolveError::FreeValue { expected: false } => {
                write!(f, "the plan has no free joint, but a free value was given")
            }
            SolveError::FixedOutsideLimits { joint, value } => write!(
                f,
                "joint {}'s fixed value {value} is outside its limits (or not finite)",
                joint + 1
            ),
        }
    }
}

/// The closed-form plan of an arm of `N` revolute joints: every branch of a pose by the
/// subproblems of the [`Class`] of its 6R, as its [`PlanShape`] says (for a 7R arm, the free
/// joint's value is given per solve and its motion folded into the chain, [`PoeArm::six`];
/// a reversed plan solves the chain from the tool, [`PoeArm::reversed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan<const N: usize> {
    arm: PoeArm<N>,
    shape: PlanShape,
    /// Joint `k` of the 6R solved (after reversing) is joint `map[k]` of the arm.
    map: [usize; 6],
    /// The 6R solved (reversed when the shape is; a 7R's free joint at 0) and its class's
    /// points.
    solved: PoeArm<6>,
    geometry: Geometry,
    /// A 7R plan's free joint in the solved frame (axis, point) and the first joint of the
    /// solved 6R its motion carries (it carries the tool too): per solve, the 6R and the
    /// points at the free value are `solved` and `geometry` moved by it, without recomputing.
    free_motion: Option<(Vec3, Vec3, usize)>,
    /// Whether the shape fits `N` (a 6R without a free joint, a 7R with one).
    fits: bool,
    /// A 7R plan whose free joint's motion fixes the meeting point of axes 1, 2 and comes
    /// between joints 2 and 3 of the 6R (the JACO2's and the iiwa14's joint 3): its 6R is solved
    /// unmoved, the free joint's rotation applied where it acts (`spherical::Free`), and the
    /// steps before it once per target ([`PreparedTarget`]).
    unmoved_free: bool,
    /// A branch whose `Raw::miss` exceeds this cannot reach the target within
    /// [`REACH_TOLERANCE`] (its wrist point is then at least that far off, and a pose within
    /// `e` m and `e` rad puts it within `e (1 + L)`, `L` the lever from the wrist point to the
    /// tool; twice that, for rounding): its exactness is not checked by the forward kinematics.
    unreachable_miss: f64,
}

/// How far (metres) the meeting point of axes 1 and 2 may be from a free joint's axis for the
/// plan to solve its 6R unmoved (`Plan::unmoved_free`): rounding, not a tolerance of the class
/// (the unmoved solution is off by that distance).
const UNMOVED_FREE_TOLERANCE: f64 = 1e-12;

/// The free values at which [`Plan::new`] checks a 7R arm's class (it must hold for every
/// value; these are generic ones).
const CHECK_VALUES: [f64; 3] = [0.0, 1.137, -2.291];

/// Axis entries this close to zero are rounding of an exact zero (a table's `cos(pi/2)` is
/// `6.1e-17`), and [`Plan::new`] takes them as zero: an axis then along a coordinate direction
/// is that direction exactly, as the compiler's exact geometry gives it, and rotations about it
/// take four products (`linalg::Axis`). The arm moves by at most this much.
const AXIS_ROUNDING: f64 = 1e-15;

/// `h` (unit) with its entries within [`AXIS_ROUNDING`] of zero set to zero, made unit again
/// when any was.
fn snapped(h: &Vec3) -> Vec3 {
    let small = |x: f64| x.abs() <= AXIS_ROUNDING;
    if !h.iter().any(|&x| small(x) && x != 0.0) {
        return *h;
    }
    let kept = h.map(|x| if small(x) { 0.0 } else { x });
    let n = crate::math::sqrt(dot(&kept, &kept));
    kept.map(|x| x / n)
}

/// `(sin, cos)` of four values of a plan's free joint, by the SIMD kernel of `crate::trig`
/// (within an ulp of libm): one value at a time and four together are the same, so that
/// Algorithm 1's samples (four at once, `PreparedTarget::solve_branch_at`) are those of one
/// solve each, at a fraction of four libm calls.
#[inline(always)]
fn free_sin_cos(values: [f64; 4]) -> [(f64, f64); 4] {
    let (s, c) = crate::trig::sin_cos_f64x4(wide::f64x4::from(values));
    let (s, c) = (s.to_array(), c.to_array());
    core::array::from_fn(|i| (s[i], c[i]))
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
        Some(s) => match s.iter().position(|x| x.abs() > SEED_LIMIT) {
            Some(joint) => Err(SolveError::SeedOutOfRange {
                joint,
                value: s[joint],
            }),
            None => Ok(()),
        },
        None => Ok(()),
    }
}

/// `T^{-1}`.
fn inverse(t: &Pose<f64>) -> Pose<f64> {
    let rotation = transpose(&t.rotation);
    let r = mul_vec(&rotation, &t.translation);
    Pose {
        rotation,
        translation: [-r[0], -r[1], -r[2]],
    }
}

impl<const N: usize> Plan<N> {
    /// The plan of `arm` for `shape`, after checking that the arm fits it within
    /// [`GEOMETRY_TOLERANCE`](super::GEOMETRY_TOLERANCE) and that none of its subproblems is
    /// degenerate for every pose (a 7R arm at a few values of its free joint).
    pub fn new(arm: PoeArm<N>, shape: PlanShape) -> Result<Plan<N>, ClassError> {
        let mut arm = arm.checked().map_err(ClassError::Arm)?;
        for h in &mut arm.axes {
            *h = snapped(h);
        }
        let plan = Plan::exact(arm, shape);
        let values: &[Option<f64>] = match shape.free_joint {
            None => &[None],
            Some(_) => &[
                Some(CHECK_VALUES[0]),
                Some(CHECK_VALUES[1]),
                Some(CHECK_VALUES[2]),
            ],
        };
        for &value in values {
            let six = plan.six(value).map_err(ClassError::Arm)?;
            Geometry::checked(&six, shape.class).map_err(|e| e.renumber(&plan.map))?;
        }
        Ok(plan)
    }

    /// The plan of `arm` for `shape` without [`Plan::new`]'s numeric checks, in `const`: for
    /// data whose class is proved exactly, as `arm!` emits it (the compiler's exact structure
    /// detection, `dh_codegen::geometry`, chose the shape; each arm's `IK_PLAN` is this,
    /// evaluated at compile time). The axes must be unit. The points the class's subproblems
    /// need are computed here, by the same code as in [`Plan::new`], for a 6R plan; a 7R plan
    /// computes them per solve, for the free joint's value. Data that does not fit the shape
    /// gives wrong solutions, not an error: use [`Plan::new`] for data read at run time.
    pub const fn exact(arm: PoeArm<N>, shape: PlanShape) -> Plan<N> {
        // The 6R's joints in the arm's numbering, in solve order.
        let mut map = [0; 6];
        let (mut j, mut k) = (0, 0);
        while j < N && k < 6 {
            let free = matches!(shape.free_joint, Some(f) if f == j);
            if !free {
                map[if shape.reversed { 5 - k } else { k }] = j;
                k += 1;
            }
            j += 1;
        }
        let (fits, skip) = match shape.free_joint {
            None => (N == 6, N),
            Some(f) => (N == 7 && f < N, f),
        };
        let dropped = arm.without(skip);
        let solved = if shape.reversed {
            dropped.reversed()
        } else {
            dropped
        };
        let free_motion = match shape.free_joint {
            Some(f) if fits => Some(if shape.reversed {
                // The free joint seen from the tool (as `PoeArm::reversed` turns an axis);
                // its motion carries the joints before it, which come last reversed.
                let (r0, t0) = (&arm.tool.rotation, &arm.tool.translation);
                (
                    scale(&mul_t_vec(r0, &arm.axes[f]), -1.0),
                    mul_t_vec(r0, &sub(&arm.points[f], t0)),
                    6 - f,
                )
            } else {
                (arm.axes[f], arm.points[f], f)
            }),
            _ => None,
        };
        let geometry = Geometry::of(&solved, shape.class);
        let unmoved_free = match (geometry, free_motion) {
            (
                Geometry::SphericalWrist {
                    position, shoulder, ..
                },
                Some((axis, point, 2)),
            ) if !shape.reversed && matches!(position, super::Position::TwoIntersecting) => {
                let off = cross(&sub(&shoulder, &point), &axis);
                dot(&off, &off) <= UNMOVED_FREE_TOLERANCE * UNMOVED_FREE_TOLERANCE
            }
            _ => false,
        };
        let wrist_point = match &geometry {
            Geometry::SphericalWrist { centre, .. } => *centre,
            Geometry::ThreeParallel { wrist, .. } => *wrist,
        };
        let lever = sub(&wrist_point, &solved.tool.translation);
        let unreachable_miss = 2.0 * REACH_TOLERANCE * (1.0 + sqrt_const(dot(&lever, &lever)));
        Plan {
            arm,
            shape,
            map,
            solved,
            geometry,
            free_motion,
            fits,
            unmoved_free,
            unreachable_miss,
        }
    }

    /// The plan of a D-H table ([`PoeArm::from_table`]).
    #[cfg(feature = "std")]
    pub fn from_table(
        table: &crate::table::ArmTable<N>,
        shape: PlanShape,
    ) -> Result<Plan<N>, ClassError> {
        Plan::new(PoeArm::from_table(table).map_err(ClassError::Arm)?, shape)
    }

    /// The arm.
    pub fn arm(&self) -> &PoeArm<N> {
        &self.arm
    }

    /// The shape.
    pub fn shape(&self) -> PlanShape {
        self.shape
    }

    /// The class of the 6R solved.
    pub fn class(&self) -> Class {
        self.shape.class
    }

    /// The free joint (0-based) of a 7R arm's plan.
    pub fn free_joint(&self) -> Option<usize> {
        self.shape.free_joint
    }

    /// The 6R solved, with the free joint (if any) at `value`, reversed when the shape is.
    fn six(&self, value: Option<f64>) -> Result<PoeArm<6>, ArmDataError> {
        let six = self.arm.six(self.shape.free_joint.zip(value))?;
        Ok(if self.shape.reversed {
            six.reversed()
        } else {
            six
        })
    }

    /// Every branch of `target` (`world_T_tool`) within the limits: the exact solutions, or,
    /// for an unreachable pose, the least-squares candidates (`exact` false). `free` is the
    /// free joint's value (radians, taken modulo 2 pi into its limits) for a 7R plan, `None`
    /// for a 6R one. `seed` gives a free joint's value at a singular pose and the
    /// representatives of joints whose limits span a turn or more. Errors only for a
    /// non-finite target or seed, a target whose rotation is not one, or a free value
    /// missing, extra or outside its limits.
    pub fn solve(
        &self,
        target: &Pose<f64>,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
    ) -> Result<IkSolutions<N>, SolveError> {
        check_target(target)?;
        check_seed(seed)?;
        let mut out = IkSolutions::new();
        self.solve_branches(target, free, seed, ALL_BRANCHES, |s| out.push(s))?;
        Ok(out)
    }

    /// [`Plan::solve`] for a target and seed already checked (finite, the rotation within
    /// [`ROTATION_TOLERANCE`]: neither is checked again), each solution given to `push`, and
    /// only the branches whose bit (`1 << Branch::index`: bit 2 elbow, bit 1 shoulder, bit 0
    /// wrist, `1` for `Minus`) is set in `mask`. A branch left out is stopped as soon as the
    /// root that excludes it is known (the shoulder and elbow roots before the wrist), and
    /// the branches kept are computed exactly as by [`Plan::solve`], in the same order.
    /// Errors: the free value's, as [`Plan::solve`].
    pub(crate) fn solve_branches(
        &self,
        target: &Pose<f64>,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
        mask: u8,
        push: impl FnMut(IkSolution<N>),
    ) -> Result<(), SolveError> {
        self.prepare(target).solve_branches(free, seed, mask, push)
    }

    /// `target` (checked, as for [`Plan::solve_branches`]) prepared for solving at many free
    /// values: Algorithm 1 (`ik::AnalyticIk::search`) prepares it once a search.
    pub(crate) fn prepare(&self, target: &Pose<f64>) -> PreparedTarget<'_, N> {
        let unmoved = match &self.geometry {
            Geometry::SphericalWrist {
                position,
                centre,
                shoulder,
                across6,
                parts,
            } if self.unmoved_free => {
                let g = Displacement::new(target, &self.solved.tool);
                let points = spherical::Points {
                    position: *position,
                    centre: *centre,
                    shoulder: *shoulder,
                    across6: *across6,
                };
                Some((spherical::prepare(&self.solved, &points, parts, &g), parts))
            }
            _ => None,
        };
        PreparedTarget {
            plan: self,
            target: if self.shape.reversed {
                inverse(target)
            } else {
                *target
            },
            unmoved,
        }
    }

    /// The free joint's value mapped into its limits (`None` for a 6R plan), or why not.
    fn fixed_value(
        &self,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
    ) -> Result<Option<f64>, SolveError> {
        let fixed = match (self.shape.free_joint, free) {
            (None, None) => None,
            (Some(joint), Some(value)) => Some(
                angle_in_limits(value, self.arm.limits[joint], seed.map(|s| s[joint]))
                    .filter(|v| v.is_finite())
                    .ok_or(SolveError::FixedOutsideLimits { joint, value })?,
            ),
            (expected, _) => {
                return Err(SolveError::FreeValue {
                    expected: expected.is_some(),
                });
            }
        };
        if !self.fits {
            return Err(SolveError::FixedOutsideLimits {
                joint: self.shape.free_joint.unwrap_or(0),
                value: free.unwrap_or(f64::NAN),
            });
        }
        Ok(fixed)
    }

    /// A 6R solution of the plan in the arm's numbering, the free joint at `fixed`.
    #[inline(always)]
    fn renumbered(&self, s: IkSolution<6>, fixed: Option<f64>) -> IkSolution<N> {
        let mut q = [fixed.unwrap_or(0.0); N];
        for (k, &j) in self.map.iter().enumerate() {
            q[j] = s.q[k];
        }
        IkSolution {
            q,
            branch: s.branch,
            exact: s.exact,
            singular: Singularity {
                coupled: s.singular.coupled.renumber(&self.map),
                double_root: s.singular.double_root.renumber(&self.map),
            },
        }
    }
}

/// A checked target of a plan, prepared for solving at many free values
/// ([`Plan::prepare`]): for a plan whose 6R is solved unmoved (`Plan::unmoved_free`), the
/// steps before the free joint's rotation are done.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PreparedTarget<'a, const N: usize> {
    plan: &'a Plan<N>,
    /// The target (inverted for a reversed plan).
    target: Pose<f64>,
    unmoved: Option<(spherical::Prepared, &'a spherical::Parts)>,
}

impl<'a, const N: usize> PreparedTarget<'a, N> {
    /// [`PreparedTarget::solve_branches`] of the one branch `branch` at each of the first
    /// `count` free values of `values`: `out[i]` gets the solution that call would push for
    /// `values[i]`, or `None`. Where the plan's 6R is solved unmoved (`Plan::unmoved_free`)
    /// the values are solved together, one a lane (`spherical::branch_lanes`); else, and for a
    /// value outside the lanes' common case, one at a time. Errors: a value's, as
    /// [`PreparedTarget::solve_branches`].
    #[cfg(feature = "std")]
    pub(crate) fn solve_branch_at(
        &self,
        values: &[f64; 4],
        count: usize,
        seed: Option<&[f64; N]>,
        branch: Branch,
        out: &mut [Option<IkSolution<N>>; 4],
    ) -> Result<(), SolveError> {
        let plan = self.plan;
        let mask = 1u8 << branch.index();
        let count = count.min(4);
        *out = [None; 4];
        let mut one_at_a_time = [true; 4];
        if let (Some((prepared, parts)), Some((axis, _, _))) = (&self.unmoved, plan.free_motion) {
            let mut fixed = [0.0; 4];
            for i in 0..count {
                fixed[i] = plan.fixed_value(Some(values[i]), seed)?.unwrap_or(0.0);
            }
            // Unused lanes repeat the first value.
            for i in count..4 {
                fixed[i] = fixed[0];
            }
            let seed6 = seed.map(|s| plan.map.map(|j| s[j]));
            let target = &self.target;
            one_at_a_time = spherical::branch_lanes(
                &plan.solved,
                parts,
                prepared,
                Axis::new(&axis),
                &free_sin_cos(fixed),
                count,
                branch,
                seed6.as_ref(),
                |i, raw| {
                    let s = plan.renumbered(
                        IkSolution {
                            q: raw.q,
                            branch: raw.branch,
                            exact: raw.exact,
                            singular: raw.singular,
                        },
                        Some(fixed[i]),
                    );
                    // The 7R's own product of exponentials (the 6R is unmoved).
                    let exact = s.exact
                        || (raw.miss <= plan.unreachable_miss && reaches(&plan.arm, &s.q, target));
                    out[i] = Some(IkSolution { exact, ..s });
                },
            );
        }
        for i in (0..count).filter(|&i| one_at_a_time[i]) {
            self.solve_branches(Some(values[i]), seed, mask, |s| out[i] = Some(s))?;
        }
        Ok(())
    }

    /// [`Plan::solve_branches`] of the prepared target.
    pub(crate) fn solve_branches(
        &self,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
        mask: u8,
        mut push: impl FnMut(IkSolution<N>),
    ) -> Result<(), SolveError> {
        let plan = self.plan;
        let fixed = plan.fixed_value(free, seed)?;
        let seed6 = seed.map(|s| plan.map.map(|j| s[j]));
        if let (Some((prepared, parts)), Some(value), Some((axis, _, _))) =
            (&self.unmoved, fixed, plan.free_motion)
        {
            let free = spherical::Free {
                axis: Axis::new(&axis),
                sc: free_sin_cos([value; 4])[0],
            };
            let target = &self.target;
            let mut emit = |raw: Raw| {
                let miss = raw.miss;
                let s = plan.renumbered(
                    IkSolution {
                        q: raw.q,
                        branch: raw.branch,
                        exact: raw.exact,
                        singular: raw.singular,
                    },
                    fixed,
                );
                // The 7R's own product of exponentials (the 6R is unmoved).
                let exact =
                    s.exact || (miss <= plan.unreachable_miss && reaches(&plan.arm, &s.q, target));
                push(IkSolution { exact, ..s });
            };
            spherical::solve_prepared(
                &plan.solved,
                parts,
                prepared,
                Some(free),
                seed6.as_ref(),
                mask,
                &mut emit,
            );
            return Ok(());
        }
        // Built in place (no copy of the solved 6R or its geometry per solve).
        let (moved, moved_geometry);
        let (six, geometry) = match (plan.free_motion, fixed) {
            (Some((axis, point, split)), Some(value)) => {
                // The free joint's motion E(value) carries joints split.. and the tool
                // (`PoeArm::six`, and for a reversed plan its mirror image).
                let (r, t) = joint_motion(&axis, &point, value);
                let solved = &plan.solved;
                moved = PoeArm {
                    axes: core::array::from_fn(|k| {
                        if k >= split {
                            mul_vec(&r, &solved.axes[k])
                        } else {
                            solved.axes[k]
                        }
                    }),
                    points: core::array::from_fn(|k| {
                        if k >= split {
                            add(&mul_vec(&r, &solved.points[k]), &t)
                        } else {
                            solved.points[k]
                        }
                    }),
                    tool: Pose {
                        rotation: mul(&r, &solved.tool.rotation),
                        translation: add(&mul_vec(&r, &solved.tool.translation), &t),
                    },
                    limits: solved.limits,
                };
                moved_geometry = plan.geometry.moved(split, &r, &t, &moved);
                (&moved, &moved_geometry)
            }
            _ => (&plan.solved, &plan.geometry),
        };
        // Each branch straight into the arm's numbering (no intermediate set of the six).
        let miss = plan.unreachable_miss;
        solve_checked(
            six,
            geometry,
            miss,
            &self.target,
            seed6.as_ref(),
            mask,
            |s| {
                push(plan.renumbered(s, fixed));
            },
        );
        Ok(())
    }
}

/// Whether the 6R at `q` puts the tool within [`REACH_TOLERANCE`] of `target`: the position's
/// distance, and the angle of `R_target^T R` (its sine from the skew part, the cosine's sign
/// from the trace, so a half-turn is not mistaken for none).
fn reaches<const M: usize>(arm: &PoeArm<M>, q: &[f64; M], target: &Pose<f64>) -> bool {
    let pose = arm.fk(q);
    let d = sub(&pose.translation, &target.translation);
    let e = super::linalg::t_mul(&target.rotation, &pose.rotation);
    let w = [e[2][1] - e[1][2], e[0][2] - e[2][0], e[1][0] - e[0][1]];
    let sine = 0.5 * crate::math::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    let trace = e[0][0] + e[1][1] + e[2][2];
    crate::math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) <= REACH_TOLERANCE
        && sine <= REACH_TOLERANCE
        && trace > 1.0
}

/// The solutions of a checked target, each given to `push`: the class's solver (which maps
/// each joint into its limits, dropping the branches without a representative), then the
/// exactness of the branches it flags inexact by the arm's product of exponentials.
#[inline(always)]
fn solve_checked(
    arm: &PoeArm<6>,
    geometry: &Geometry,
    unreachable_miss: f64,
    target: &Pose<f64>,
    seed: Option<&[f64; 6]>,
    mask: u8,
    mut push: impl FnMut(IkSolution<6>),
) {
    let g = Displacement::new(target, &arm.tool);
    let mut emit = |raw: Raw| {
        let exact = raw.exact || (raw.miss <= unreachable_miss && reaches(arm, &raw.q, target));
        push(IkSolution {
            q: raw.q,
            branch: raw.branch,
            exact,
            singular: raw.singular,
        });
    };
    match geometry {
        Geometry::SphericalWrist {
            position,
            centre,
            shoulder,
            across6,
            parts,
        } => spherical::solve(
            arm,
            &spherical::Points {
                position: *position,
                centre: *centre,
                shoulder: *shoulder,
                across6: *across6,
            },
            parts,
            &g,
            seed,
            mask,
            &mut emit,
        ),
        Geometry::ThreeParallel {
            wrist,
            sign3,
            sign4,
            across,
            parts,
        } => parallel::solve(
            arm,
            &parallel::Points {
                wrist: *wrist,
                sign3: *sign3,
                sign4: *sign4,
                across: *across,
            },
            parts,
            &g,
            seed,
            mask,
            &mut emit,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};
    use crate::kinematics::Kinematics;
    use crate::rng::XorShift;

    /// `solve_branches` with a mask gives exactly (bit for bit, in the same order) the
    /// solutions of `solve` on those branches, for every class (and a reversed and two 7R
    /// plans), on reachable poses, singular ones (a joint at 0 or pi) and unreachable ones.
    fn masked_equals_filtered<const N: usize>(
        plan: &Plan<N>,
        fk: impl Fn(&[f64; N]) -> Pose<f64>,
        rng: &mut XorShift,
    ) {
        let mut compared = 0;
        for trial in 0..200 {
            let mut q: [f64; N] = rng.uniform_array(-3.0, 3.0);
            if trial % 4 == 1 {
                q[trial % N] = 0.0;
            }
            let mut target = fk(&q);
            if trial % 7 == 3 {
                target.translation = target.translation.map(|x| 3.0 * x);
            }
            let seed: [f64; N] = core::array::from_fn(|i| q[i] + rng.uniform(-0.1, 0.1));
            let free = plan.free_joint().map(|j| q[j]);
            for seed in [None, Some(&seed)] {
                let all = match plan.solve(&target, free, seed) {
                    Ok(all) => all,
                    Err(e) => {
                        // A free value outside the limits: refused alike.
                        let masked = plan.solve_branches(&target, free, seed, 0xff, |_| {});
                        assert_eq!(masked, Err(e), "trial {trial}");
                        continue;
                    }
                };
                for mask in 0..=255u8 {
                    let mut masked = IkSolutions::new();
                    plan.solve_branches(&target, free, seed, mask, |s| masked.push(s))
                        .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
                    let mut filtered = IkSolutions::new();
                    for s in all.iter().filter(|s| mask & (1 << s.branch.index()) != 0) {
                        filtered.push(*s);
                    }
                    assert_eq!(masked, filtered, "trial {trial}, mask {mask:#x}");
                    compared += masked.len();
                }
            }
        }
        assert!(compared > 0);
    }

    /// One branch at four free values together (`solve_branch_at`, in lanes where the 6R is
    /// solved unmoved) gives bit for bit what each value alone gives, on reachable, singular
    /// and unreachable poses, with and without a seed, for every branch.
    fn branch_at_equals_one_at_a_time(
        plan: &Plan<7>,
        fk: impl Fn(&[f64; 7]) -> Pose<f64>,
        rng: &mut XorShift,
    ) {
        let free = plan.free_joint().unwrap_or(0);
        let mut found = 0;
        for trial in 0..300 {
            let mut q: [f64; 7] = rng.uniform_array(-3.0, 3.0);
            if trial % 5 == 1 {
                q[trial % 7] = 0.0;
            }
            // The free values within the limits (+-170 deg for the iiwa14's joint 3).
            q[free] = rng.uniform(-2.4, 2.0);
            let mut target = fk(&q);
            if trial % 7 == 3 {
                target.translation = target.translation.map(|x| 3.0 * x);
            }
            let seed: [f64; 7] = core::array::from_fn(|i| q[i] + rng.uniform(-0.1, 0.1));
            let prepared = plan.prepare(&target);
            let values: [f64; 4] = core::array::from_fn(|i| q[free] + 0.3 * i as f64 - 0.4);
            for seed in [None, Some(&seed)] {
                for branch in Branch::ALL {
                    for count in [1, 3, 4] {
                        let mut together = [None; 4];
                        prepared
                            .solve_branch_at(&values, count, seed, branch, &mut together)
                            .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
                        for (i, got) in together.iter().enumerate() {
                            let mut alone = None;
                            if i < count {
                                prepared
                                    .solve_branches(
                                        Some(values[i]),
                                        seed,
                                        1 << branch.index(),
                                        |s| {
                                            alone = Some(s);
                                        },
                                    )
                                    .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
                            }
                            assert_eq!(*got, alone, "trial {trial}, {branch}, lane {i}");
                            found += usize::from(alone.is_some());
                        }
                    }
                }
            }
        }
        assert!(found > 1000, "{found}");
    }

    #[test]
    fn branches_at_four_values_are_each_value_alone() {
        let mut rng = XorShift::new(0x1a7e);
        branch_at_equals_one_at_a_time(&Jaco2::IK_PLAN, |q| Jaco2.fk(q), &mut rng);
        branch_at_equals_one_at_a_time(&Iiwa14::IK_PLAN, |q| Iiwa14.fk(q), &mut rng);
        let Ok(table) = Plan::from_table(&Jaco2::TABLE, Jaco2::IK_PLAN.shape()) else {
            panic!("the JACO2 has its plan");
        };
        branch_at_equals_one_at_a_time(&table, |q| Jaco2.fk(q), &mut rng);
        // The Panda's plan is reversed: one value at a time.
        branch_at_equals_one_at_a_time(&Panda::IK_PLAN, |q| Panda.fk(q), &mut rng);
    }

    /// A table's axes, `cos(pi/2)` and all, come out exact (as the compiler's), so that the
    /// interpreted plan's rotations take the coordinate-axis path.
    #[test]
    fn table_axes_are_snapped_to_the_exact_ones() {
        let Ok(table) = Plan::from_table(&Jaco2::TABLE, Jaco2::IK_PLAN.shape()) else {
            panic!("the JACO2 has its plan");
        };
        assert_eq!(table.arm().axes, Jaco2::IK_PLAN.arm().axes);
    }

    #[test]
    fn masked_branches_are_the_full_solve_filtered() {
        let mut rng = XorShift::new(0x5eed);
        masked_equals_filtered(&Puma560::IK_PLAN, |q| Puma560.fk(q), &mut rng);
        masked_equals_filtered(&Ur5::IK_PLAN, |q| Ur5.fk(q), &mut rng);
        masked_equals_filtered(&Jaco2::IK_PLAN, |q| Jaco2.fk(q), &mut rng);
        masked_equals_filtered(&Iiwa14::IK_PLAN, |q| Iiwa14.fk(q), &mut rng);
        masked_equals_filtered(&Panda::IK_PLAN, |q| Panda.fk(q), &mut rng);
        // The PUMA's other position class (axes 2, 3 parallel).
        let parallel = PlanShape {
            class: Class::SphericalWrist {
                position: super::super::Position::TwoParallel,
            },
            reversed: false,
            free_joint: None,
        };
        let Ok(puma) = Plan::from_table(&Puma560::TABLE, parallel) else {
            panic!("the PUMA 560 has axes 2, 3 parallel");
        };
        masked_equals_filtered(&puma, |q| Puma560.fk(q), &mut rng);
    }
}
