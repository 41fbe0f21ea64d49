//! Closed-form inverse kinematics of a 7R arm with one joint as the redundancy parameter
//! (the Kinova JACO2 with joint 3 free, the paper's choice; the KUKA iiwa14 likewise; the
//! Panda with joint 7 free), on the interpreted subproblem plan of [`crate::closed_form`].
//!
//! The plan gives, at one value of the free joint, every branch of the 6R left (see
//! [`Plan`] and `docs/ik.md`). This module maps each into the joint limits, verifies it by the
//! arm's forward kinematics against a [`Tolerance`] and reports residuals ([`IkSolution`]);
//! [`AnalyticIk::search`] (Algorithm 1, in `search.rs`) sweeps the free joint over these
//! solutions.
//!
//! The plan solves an unlimited copy of the arm, so that the branches outside the limits stay
//! available as the closest candidates of an error; the limits are applied here.
//!
//! A candidate the plan flags inexact (a subproblem had to take its least-squares root) is
//! kept when it reaches the pose within the tolerance anyway: close to the wrist singularity
//! (`|sin theta6|` of 1e-6 on the JACO2) the plan's wrist tolerance of 1e-10 flags true
//! solutions inexact (see `verify/tests/jaco2_plan_agreement.rs`).

use super::error::IkError;
use super::options::Tolerance;
use super::report::{Branch, IkSolution, Sign};
use super::{angle_in_limits, check_seed, validate_target, wrap_angle};
use crate::arms::Jaco2;
use crate::closed_form::{
    Class, ClassError, Plan, PlanShape, PoeArm, Position, PreparedTarget, SolveError,
    WRIST_TOLERANCE,
};
use crate::kinematics::Kinematics;
use crate::pose::Pose;
use crate::pose_error::pose_residuals;
use crate::table::{ArmTable, JointLimits};

/// The tolerance below which the plan takes the wrist as singular (the JACO2 at
/// `sin theta6 = 0`) and the free angle of the coupled joints from the reference: the plan's
/// [`WRIST_TOLERANCE`].
pub const SINGULAR_WRIST: f64 = WRIST_TOLERANCE;

/// The plan shape of the JACO2 (and of the iiwa14): spherical shoulder (axes 1, 2 meet) and
/// wrist, joint 3 free.
pub const JACO2_SHAPE: PlanShape = PlanShape {
    class: Class::SphericalWrist {
        position: Position::TwoIntersecting,
    },
    reversed: false,
    free_joint: Some(2),
};

/// A closed-form candidate of the plan before the limits: joint values (unlimited
/// representatives), its branch, and whether the plan solved every subproblem exactly.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    pub(crate) q: [f64; 7],
    pub(crate) branch: Branch,
    pub(crate) exact: bool,
}

impl Candidate {
    pub(crate) const EMPTY: Candidate = Candidate {
        q: [0.0; 7],
        branch: Branch {
            shoulder: Sign::Plus,
            elbow: Sign::Plus,
            wrist: Sign::Plus,
        },
        exact: false,
    };
}

/// A placeholder for the unused slots of [`AnalyticSolutions`].
const EMPTY_SOLUTION: IkSolution<7> = IkSolution {
    q: [0.0; 7],
    position_error_m: f64::INFINITY,
    orientation_error_rad: f64::INFINITY,
    iterations: 0,
    restarts: 0,
    singular_steps: 0,
    branch: None,
};

/// The up-to-8 solutions of one target at one value of the free joint, verified and within the limits, in
/// [`Branch::index`] order. A fixed-capacity list (no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticSolutions {
    items: [IkSolution<7>; 8],
    len: usize,
}

impl AnalyticSolutions {
    /// The solutions found.
    pub fn as_slice(&self) -> &[IkSolution<7>] {
        self.items.get(..self.len).unwrap_or(&[])
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> core::slice::Iter<'_, IkSolution<7>> {
        self.as_slice().iter()
    }

    /// Number of solutions (1 to 8 in an `Ok`).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none (never in an `Ok`).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solution of `branch`, if it is among them.
    pub fn get(&self, branch: Branch) -> Option<&IkSolution<7>> {
        self.iter().find(|s| s.branch == Some(branch))
    }
}

impl<'a> IntoIterator for &'a AnalyticSolutions {
    type Item = &'a IkSolution<7>;
    type IntoIter = core::slice::Iter<'a, IkSolution<7>>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// The analytic solver of a 7R arm with a free joint (see the module documentation),
/// verified with the forward kinematics of `K` (by default the generated [`Jaco2`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticIk<K = Jaco2> {
    kin: K,
    /// The arm's plan without joint limits.
    plan: Plan<7>,
    free: usize,
    limits: [Option<JointLimits>; 7],
    tolerance: Tolerance,
}

impl AnalyticIk<Jaco2> {
    /// The solver of the bundled JACO2 (`Jaco2::TABLE`, joint 3 free, verified by the generated
    /// `Jaco2::fk`), tolerance [`Tolerance::default`].
    pub fn jaco2() -> AnalyticIk<Jaco2> {
        match AnalyticIk::new(Jaco2, &Jaco2::TABLE) {
            Ok(ik) => ik,
            // The bundled table has the shape (tested); unreachable.
            Err(_) => unreachable!("the bundled JACO2 has a closed-form plan"),
        }
    }
}

impl Default for AnalyticIk<Jaco2> {
    fn default() -> Self {
        AnalyticIk::jaco2()
    }
}

/// The reason of a plan that does not fit, as a static string.
fn unsupported(e: &ClassError) -> IkError<7> {
    let reason = match e {
        ClassError::Arm(_) => {
            "the arm has no product-of-exponentials form (prismatic or not finite)"
        }
        _ => {
            "the arm lacks the structure of the plan (JACO2 shape: axes 1, 2, 3 meet, axes \
             5, 6, 7 meet, joint 3 free)"
        }
    };
    IkError::UnsupportedArm { reason }
}

impl<K: Kinematics<7>> AnalyticIk<K> {
    /// The solver of the arm described by `table` with the JACO2's plan shape
    /// ([`JACO2_SHAPE`]: spherical shoulder and wrist, joint 3 free; the iiwa14 fits it too),
    /// verified with `kin` (which must compute the same arm's kinematics, e.g.
    /// `Chain::new(&table)` or the generated arm), limits from `table`, tolerance
    /// [`Tolerance::default`]. Other shapes: [`AnalyticIk::with_plan`].
    ///
    /// Errors: [`IkError::UnsupportedArm`] when the table does not fit the shape.
    pub fn new(kin: K, table: &ArmTable<7>) -> Result<AnalyticIk<K>, IkError<7>> {
        let plan = Plan::from_table(table, JACO2_SHAPE).map_err(|e| unsupported(&e))?;
        AnalyticIk::with_plan(kin, plan)
    }

    /// The solver of any 7R arm with a plan that has a free joint (JACO2, iiwa14, Panda:
    /// `Plan::from_table(&table, shape)`), verified with `kin`, limits from the plan's arm,
    /// tolerance [`Tolerance::default`].
    ///
    /// Errors: [`IkError::UnsupportedArm`] for a plan without a free joint.
    pub fn with_plan(kin: K, plan: Plan<7>) -> Result<AnalyticIk<K>, IkError<7>> {
        let Some(free) = plan.free_joint() else {
            return Err(IkError::UnsupportedArm {
                reason: "the plan has no free joint (a 7R arm needs one as the redundancy parameter)",
            });
        };
        let limits = plan.arm().limits;
        let unlimited = PoeArm {
            limits: [None; 7],
            ..*plan.arm()
        };
        let plan = Plan::new(unlimited, plan.shape()).map_err(|e| unsupported(&e))?;
        Ok(AnalyticIk {
            kin,
            plan,
            free,
            limits,
            tolerance: Tolerance::default(),
        })
    }

    /// The same solver with another verification tolerance for [`AnalyticIk::solve_all`].
    pub fn with_tolerance(mut self, tolerance: Tolerance) -> AnalyticIk<K> {
        self.tolerance = tolerance;
        self
    }

    /// The verification tolerance of [`AnalyticIk::solve_all`].
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// The kinematics used for verification.
    pub fn kinematics(&self) -> &K {
        &self.kin
    }

    /// The joint limits (`None`: a joint without limits).
    pub fn limits(&self) -> &[Option<JointLimits>; 7] {
        &self.limits
    }

    /// The free joint (0-based; 2 for the JACO2's joint 3): the redundancy parameter that
    /// [`AnalyticIk::solve_all`] takes and [`AnalyticIk::search`] sweeps.
    pub fn free_joint(&self) -> usize {
        self.free
    }

    /// A validated target prepared for [`AnalyticIk::candidates`] at many free values (once
    /// per search).
    pub(crate) fn prepare(&self, target: &Pose<f64>) -> PreparedTarget<'_, 7> {
        self.plan.prepare(target)
    }

    /// The plan's candidates for the [`prepare`](Self::prepare)d target with the free joint
    /// at `value`, for the branches whose bit (`1 << Branch::index`) is set in `mask`, written
    /// to `out`; returns how many. `reference` has been checked finite: it is not checked
    /// again, and the branches outside `mask` are not computed (Algorithm 1 calls this per
    /// sample).
    pub(crate) fn candidates(
        &self,
        target: &PreparedTarget<'_, 7>,
        value: f64,
        reference: Option<&[f64; 7]>,
        mask: u8,
        out: &mut [Candidate; 8],
    ) -> Result<usize, IkError<7>> {
        let mut n = 0;
        target
            .solve_branches(Some(value), reference, mask, |s| {
                if let Some(slot) = out.get_mut(n) {
                    *slot = Candidate {
                        q: s.q,
                        branch: s.branch,
                        exact: s.exact,
                    };
                    n += 1;
                }
            })
            .map_err(solve_error)?;
        Ok(n)
    }

    /// [`AnalyticIk::candidates`] of the one branch `branch` at each of the first `count`
    /// values of `values` (together where the plan can: `PreparedTarget::solve_branch_at`):
    /// `out[i]` the candidate at `values[i]`, if the branch has one there.
    pub(crate) fn branch_candidates(
        &self,
        target: &PreparedTarget<'_, 7>,
        values: &[f64; 4],
        count: usize,
        reference: Option<&[f64; 7]>,
        branch: Branch,
        out: &mut [Option<Candidate>; 4],
    ) -> Result<(), IkError<7>> {
        let mut solutions = [None; 4];
        target
            .solve_branch_at(values, count, reference, branch, &mut solutions)
            .map_err(solve_error)?;
        *out = solutions.map(|s| {
            s.map(|s| Candidate {
                q: s.q,
                branch: s.branch,
                exact: s.exact,
            })
        });
        Ok(())
    }

    /// Joint values of a candidate mapped into the limits (free joints: nearest `reference`,
    /// else in `(-pi, pi]`); `None` if some joint has no representative in its limits.
    #[inline(always)]
    pub(crate) fn joints_in_limits(
        &self,
        c: &Candidate,
        reference: Option<&[f64; 7]>,
    ) -> Option<[f64; 7]> {
        let mut q = [0.0; 7];
        for (i, v) in q.iter_mut().enumerate() {
            *v = self.joint_in_limits(i, c.q[i], reference)?;
        }
        Some(q)
    }

    /// The value `x` of joint `i` mapped as by [`joints_in_limits`](Self::joints_in_limits).
    #[inline(always)]
    pub(crate) fn joint_in_limits(
        &self,
        i: usize,
        x: f64,
        reference: Option<&[f64; 7]>,
    ) -> Option<f64> {
        angle_in_limits(x, self.limits[i], reference.map(|r| r[i]))
    }

    /// Joint values of a candidate ignoring limits (free representatives), and the total
    /// angle (radians) by which they violate the limits.
    pub(crate) fn joints_ignoring_limits(
        &self,
        c: &Candidate,
        reference: Option<&[f64; 7]>,
    ) -> ([f64; 7], f64) {
        let mut q = [0.0; 7];
        let mut violation = 0.0;
        for i in 0..7 {
            let x = c.q[i];
            let r = reference.map(|r| r[i]);
            q[i] = match angle_in_limits(x, self.limits[i], r) {
                Some(v) => v,
                None => {
                    let v = angle_in_limits(x, None, r).unwrap_or(x);
                    if let Some(lim) = self.limits[i] {
                        let to_lower = wrap_angle(lim.lower - v).abs();
                        let to_upper = wrap_angle(v - lim.upper).abs();
                        violation += to_lower.min(to_upper);
                    }
                    v
                }
            };
        }
        (q, violation)
    }

    /// The in-limit joint values of a candidate that reaches `target`: exact, or flagged
    /// inexact by the plan but within `tolerance` by `fk` (see the module documentation);
    /// `None` otherwise.
    pub(crate) fn feasible(
        &self,
        target: &Pose<f64>,
        c: &Candidate,
        reference: Option<&[f64; 7]>,
        tolerance: &Tolerance,
    ) -> Option<[f64; 7]> {
        let q = self.joints_in_limits(c, reference)?;
        if c.exact {
            return Some(q);
        }
        self.evaluate(target, q, None, 0)
            .within(tolerance)
            .then_some(q)
    }

    /// A solution value of `q` with residuals against `target` by the arm's `fk`.
    pub(crate) fn evaluate(
        &self,
        target: &Pose<f64>,
        q: [f64; 7],
        branch: Option<Branch>,
        iterations: usize,
    ) -> IkSolution<7> {
        let (position_error_m, orientation_error_rad) = pose_residuals(target, &self.kin.fk(&q));
        IkSolution {
            q,
            position_error_m,
            orientation_error_rad,
            iterations,
            restarts: 0,
            singular_steps: 0,
            branch,
        }
    }

    /// The branch a configuration lies on: the label of the plan's solution nearest `q`
    /// (angles modulo 2 pi) for `fk(q)` at `q`'s free value; `Plus` everywhere when the plan
    /// returns nothing (a non-finite `q`). Where two branches meet (a double root) the plan
    /// returns one, labelled `Plus`.
    pub fn branch_of(&self, q: &[f64; 7]) -> Branch {
        let plus = Branch {
            shoulder: Sign::Plus,
            elbow: Sign::Plus,
            wrist: Sign::Plus,
        };
        let target = self.kin.fk(q);
        let Ok(all) = self.plan.solve(&target, Some(q[self.free]), Some(q)) else {
            return plus;
        };
        all.iter()
            .map(|s| (crate::closed_form::distance(&s.q, q), s.branch))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(plus, |(_, b)| b)
    }

    /// Every closed-form solution for `target` with the free joint (joint 3 of the JACO2) at
    /// `theta3` (radians), each within the joint limits and verified by forward kinematics
    /// against [`AnalyticIk::tolerance`], in [`Branch::index`] order. `reference` (optional)
    /// picks the representatives of joints without limits and the free angle at a singular
    /// shoulder or wrist; the returned free joint's value is `theta3`'s representative.
    ///
    /// Errors: the target's ([`validate_target`]); a non-finite
    /// `theta3` or reference; [`IkError::Unreachable`] when no branch reaches the pose at this
    /// value (closest: the least-squares candidate with the least residual);
    /// [`IkError::NoSolutionInLimits`] when every branch that reaches it violates a limit
    /// (closest: the one with the least violation).
    pub fn solve_all(
        &self,
        target: &Pose<f64>,
        theta3: f64,
        reference: Option<&[f64; 7]>,
    ) -> Result<AnalyticSolutions, IkError<7>> {
        if !theta3.is_finite() {
            return Err(IkError::InvalidParameter {
                name: "theta3",
                value: theta3,
            });
        }
        if let Some(r) = reference {
            check_seed(r)?;
        }
        self.tolerance.check()?;
        let target = validate_target::<7>(target)?;
        let mut cands = [Candidate::EMPTY; 8];
        let n = self.candidates(&self.prepare(&target), theta3, reference, 0xff, &mut cands)?;
        let mut out = AnalyticSolutions {
            items: [EMPTY_SOLUTION; 8],
            len: 0,
        };
        let mut closest: Option<(f64, IkSolution<7>, bool)> = None;
        for c in cands.iter().take(n) {
            let (score, sol) = match self.joints_in_limits(c, reference) {
                Some(q) => {
                    let s = self.evaluate(&target, q, Some(c.branch), 1);
                    if s.within(&self.tolerance) {
                        if let Some(slot) = out.items.get_mut(out.len) {
                            *slot = s;
                            out.len += 1;
                        }
                        continue;
                    }
                    // Exact but not within tolerance (rounding at the edge of the
                    // workspace): out of reach, as the least-squares candidates.
                    let base = if c.exact { 1e3 } else { 1e6 };
                    (
                        base + s.position_error_m + s.orientation_error_rad,
                        (s, false),
                    )
                }
                None if c.exact => {
                    let (q, violation) = self.joints_ignoring_limits(c, reference);
                    (
                        violation,
                        (self.evaluate(&target, q, Some(c.branch), 1), true),
                    )
                }
                None => {
                    let (q, _) = self.joints_ignoring_limits(c, reference);
                    let s = self.evaluate(&target, q, Some(c.branch), 1);
                    (
                        1e6 + s.position_error_m + s.orientation_error_rad,
                        (s, false),
                    )
                }
            };
            if closest.as_ref().is_none_or(|(best, _, _)| score < *best) {
                closest = Some((score, sol.0, sol.1));
            }
        }
        if out.len > 0 {
            return Ok(out);
        }
        Err(match closest {
            Some((_, s, true)) => IkError::NoSolutionInLimits { closest: Some(s) },
            Some((_, s, false)) => IkError::Unreachable { closest: Some(s) },
            None => IkError::Unreachable { closest: None },
        })
    }

    /// The solution of [`AnalyticIk::solve_all`] nearest `reference` (sum of squared angle
    /// differences modulo 2 pi), or the first one without a reference.
    pub fn solve_nearest(
        &self,
        target: &Pose<f64>,
        theta3: f64,
        reference: Option<&[f64; 7]>,
    ) -> Result<IkSolution<7>, IkError<7>> {
        let all = self.solve_all(target, theta3, reference)?;
        let distance = |s: &IkSolution<7>| -> f64 {
            reference.map_or(0.0, |r| {
                s.q.iter()
                    .zip(r)
                    .map(|(a, b)| wrap_angle(a - b).powi(2))
                    .sum()
            })
        };
        let mut best: Option<(f64, &IkSolution<7>)> = None;
        for s in all.iter() {
            let d = distance(s);
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, s));
            }
        }
        best.map(|(_, s)| *s)
            .ok_or(IkError::Unreachable { closest: None })
    }
}

/// A plan's error as the solver's. The target, seed and value were checked before and the
/// plan has no limits, so none is expected; each still maps to an error, never a panic.
fn solve_error(e: SolveError) -> IkError<7> {
    match e {
        SolveError::FixedOutsideLimits { value, .. } => IkError::InvalidParameter {
            name: "theta3",
            value,
        },
        SolveError::SeedOutOfRange { value, .. } => IkError::InvalidParameter {
            name: "previous",
            value,
        },
        _ => IkError::UnsupportedArm {
            reason: "the plan refused a validated target, seed or free value",
        },
    }
}
