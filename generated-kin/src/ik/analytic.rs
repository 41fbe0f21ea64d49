//! Closed-form inverse kinematics of a 7-DOF arm with a spherical shoulder, an offset elbow
//! and a spherical wrist (the Kinova JACO2), with theta3 as the redundancy parameter.
//!
//! # The structure it applies to
//!
//! Standard D-H, all joints revolute, `theta_i = q_i + offset_i`, all `a_i = 0`,
//! `alpha_1 .. alpha_6 = pi/2`, `d_2 = d_6 = 0`, `d_3 != 0`, `d_5 != 0`; `d_1`, `d_4`,
//! `d_7`, `alpha_7`, the base and the tool transform arbitrary (checked by
//! [`AnalyticIk::new`]). Each link is `T_i = Rz(theta_i) Tz(d_i) Rx(alpha_i)`, so the origin of
//! frame `i` is `o_i = o_{i-1} + d_i z_{i-1}` and joint `i` turns about `z_{i-1}` through
//! `o_{i-1}`. With `R_i = Rz(theta_i) Rx(pi/2) = [[c, 0, s], [s, 0, -c], [0, 1, 0]]`
//! (`c = cos theta_i`, `s = sin theta_i`), `R_i e3 = [s, -c, 0]`.
//!
//! - **Shoulder.** Axes 1, 2, 3 (`z_0, z_1, z_2`) all pass through `o_1 = d_1 e3` (frame-0
//!   coordinates): `z_0` through `o_0` and `o_1 = o_0 + d_1 z_0`, `z_1` and `z_2` through
//!   `o_1 = o_2` because `d_2 = 0`.
//! - **Wrist.** Axes 5, 6, 7 (`z_4, z_5, z_6`) all pass through the wrist centre
//!   `o_5 = o_6` (`d_6 = 0`; `o_5 = o_4 + d_5 z_4`).
//! - **Elbow.** `o_3 = o_1 + d_3 z_2`, `o_4 = o_3 + d_4 z_3`, `o_5 = o_4 + d_5 z_4`.
//!
//! # The derivation (every formula is checked against the generated `fk` in the tests)
//!
//! 1. *Flange and wrist centre.* The target `X = world_T_tool` gives
//!    `T_07 = B^-1 X T^-1` (`B`, `T` the base and tool transforms): `R_07 = R_B^T R_X R_T^T`,
//!    `p_07 = R_B^T (p_X - p_B) - R_07 p_T`. Since `T_7 = Rz(theta_7) Tz(d_7) Rx(alpha_7)`,
//!    `z_6 = R_07 Rx(alpha_7)^T e3 = R_07 [0, sin alpha_7, cos alpha_7]^T` and the wrist centre
//!    is `p_wc = o_6 = p_07 - d_7 z_6`. Its offset from the shoulder is `w = p_wc - d_1 e3`.
//! 2. *Elbow (theta4).* In frame 2, `z_2 = e3`, `z_3 = R_3 e3 = [s3, -c3, 0]`,
//!    `z_4 = R_3 R_4 e3 = [c3 s4, s3 s4, -c4]`, so the shoulder-to-wrist vector is
//!    `u = d_3 z_2 + d_4 z_3 + d_5 z_4 = [d4 s3 + d5 c3 s4, -d4 c3 + d5 s3 s4, d3 - d5 c4]`.
//!    Its length: the cross terms `2 d4 d5 (s3 c3 s4 - c3 s3 s4)` cancel, so
//!    `|u|^2 = d3^2 + d4^2 + d5^2 - 2 d3 d5 c4` depends on theta4 only (not on theta3):
//!    `cos theta4 = (d3^2 + d4^2 + d5^2 - |w|^2) / (2 d3 d5)`, `theta4 = atan2(+-sqrt(1 - c4^2), c4)`
//!    (the elbow branch). `|c4| > 1`: out of reach for every theta3.
//! 3. *Shoulder (theta2, theta1).* `w = R_1 R_2 u` in frame 0. With
//!    `R_2 u = [c2 ux + s2 uz, s2 ux - c2 uz, uy]` and `R_1 [a, b, c] = [c1 a + s1 c, s1 a - c1 c, b]`:
//!    - `w_z = s2 ux - c2 uz`. With `rho^2 = ux^2 + uz^2` and `a = c2 ux + s2 uz`,
//!      `a^2 + w_z^2 = rho^2`, so `a = +-sqrt(rho^2 - w_z^2)` (the shoulder branch) and
//!      `[c2, s2] = [ux a - uz w_z, uz a + ux w_z] / rho^2`. `w_z^2 > rho^2`: no solution at this
//!      theta3 (`rho` depends on theta3 through `uy`: `rho^2 = |u|^2 - uy^2`).
//!    - `[w_x, w_y] = Rz(theta1) [a, -uy]`, so
//!      `theta1 = atan2(a w_y + uy w_x, a w_x - uy w_y)`. Undefined (any theta1) when
//!      `a = uy = 0`: the wrist centre on axis 1; the reference's theta1 (or 0) is used.
//! 4. *Wrist (theta5, theta6, theta7).* `M = R_04^T R_07 Rx(alpha_7)^T = R_5 R_6 Rz(theta_7)`
//!    with `R_5 R_6 = [[c5 c6, s5, c5 s6], [s5 c6, -c5, s5 s6], [s6, 0, -c6]]`:
//!    - third column `[c5 s6, s5 s6, -c6]`: `theta6 = atan2(+-sqrt(M02^2 + M12^2), -M22)`
//!      (the wrist branch), `theta5 = atan2(+-M12, +-M02)`;
//!    - first column `[c5 c6 c7 + s5 s7, s5 c6 c7 - c5 s7, s6 c7]`: given theta5, theta6,
//!      `s7 = s5 M00 - c5 M10`, `c7 = c6 (c5 M00 + s5 M10) + s6 M20` (exact identities), so
//!      theta7 is consistent with theta5 even at and near the wrist singularity `s6 = 0`, where
//!      only `theta5 +- theta7` is defined and the reference's theta5 (or 0) is used.
//!
//!    Flipping the wrist branch turns theta5 and theta7 by pi and negates theta6.
//!
//! Then `q_i = theta_i - offset_i`, each mapped to its representative in the joint limits
//! ([`angle_in_limits`]); a branch with a joint outside its limits is dropped, and every
//! returned branch is verified by the arm's forward kinematics against the tolerance.

use core::f64::consts::{FRAC_PI_2, PI};

use super::atan2::atan2;
use super::error::IkError;
use super::options::Tolerance;
use super::report::{Branch, IkSolution, Sign};
use super::{angle_in_limits, check_seed, validate_target, wrap_angle};
use crate::arms::Jaco2;
use crate::kinematics::Kinematics;
use crate::pose::Pose;
use crate::pose_error::{mat_mul, mat_mul_transpose, pose_residuals, rotation_defect, transpose};
use crate::table::{ArmTable, Convention, JointKind, JointLimits};

/// Below this, `rho^2` or `a^2 + uy^2` (m^2) count as zero: the shoulder or joint 1 is
/// singular and the free angle is taken from the reference.
const DEGENERATE: f64 = 1e-12;

/// Below this, `|sin theta6|` counts as zero: the wrist is singular and theta5 is taken from the
/// reference. At an exact wrist singularity joints 1-4 come back with errors of about 1e-12 rad
/// (the theta3-fixed problem is singular there), up to 1.7e-11 where two shoulder roots nearly
/// meet as well, so the computed `|sin theta6|` is rounding noise of that size and so would
/// theta5 be. Keeping the reference's theta5 instead moves the end's orientation by at most
/// twice this (4e-11 rad), inside the verification tolerance of 1e-10.
pub const SINGULAR_WRIST: f64 = 2e-11;

/// The geometry of a table the analytic solver applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Geometry {
    d1: f64,
    d3: f64,
    d4: f64,
    d5: f64,
    d7: f64,
    /// `(sin, cos)` of `alpha_7`.
    alpha7: (f64, f64),
    offsets: [f64; 7],
    base: Pose<f64>,
    tool: Pose<f64>,
}

impl Geometry {
    /// The parameters, without checking the structure.
    fn extract(table: &ArmTable<7>) -> Geometry {
        let l = &table.links;
        Geometry {
            d1: l[0].d,
            d3: l[2].d,
            d4: l[3].d,
            d5: l[4].d,
            d7: l[6].d,
            alpha7: l[6].alpha.sin_cos(),
            offsets: core::array::from_fn(|i| l[i].theta),
            base: table.base,
            tool: table.tool,
        }
    }

    /// Checks the structure the closed form needs.
    fn check(table: &ArmTable<7>) -> Result<(), &'static str> {
        const EPS: f64 = 1e-12;
        if table.convention != Convention::Standard {
            return Err("the table must use standard D-H");
        }
        let l = &table.links;
        if l.iter().any(|l| l.kind != JointKind::Revolute) {
            return Err("all joints must be revolute");
        }
        if l.iter()
            .any(|l| ![l.alpha, l.a, l.d, l.theta].iter().all(|v| v.is_finite()))
        {
            return Err("a D-H parameter is not finite");
        }
        if l.iter().any(|l| l.a.abs() > EPS) {
            return Err("all a_i must be 0");
        }
        if l[..6].iter().any(|l| (l.alpha - FRAC_PI_2).abs() > EPS) {
            return Err("alpha_1 .. alpha_6 must be pi/2");
        }
        if l[1].d.abs() > EPS || l[5].d.abs() > EPS {
            return Err("d_2 and d_6 must be 0 (spherical shoulder and wrist)");
        }
        if l[2].d.abs() <= EPS || l[4].d.abs() <= EPS {
            return Err("d_3 and d_5 (upper arm and forearm) must be non-zero");
        }
        for pose in [&table.base, &table.tool] {
            if !pose.to_row_major().iter().all(|v| v.is_finite())
                || rotation_defect(&pose.rotation) > 1e-9
            {
                return Err("the base and tool transforms must be finite rigid transforms");
            }
        }
        Ok(())
    }
}

/// A target prepared once for all theta3 values: the frame-0 quantities of the derivation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prepared {
    /// The validated (projected) target.
    pub(crate) target: Pose<f64>,
    /// First column of `R_07 Rx(alpha_7)^T` (= of `R_07`).
    col0: [f64; 3],
    /// Third column of `R_07 Rx(alpha_7)^T`: `z_6`.
    col2: [f64; 3],
    /// Shoulder to wrist centre, frame 0.
    w: [f64; 3],
    /// `cos theta4` clamped to `[-1, 1]` and `|sin theta4|`.
    c4: f64,
    s4: f64,
    /// `atan2(|sin theta4|, cos theta4)`: the `Plus` elbow's theta4.
    th4: f64,
    /// Whether `|cos theta4| <= 1` before clamping (the elbow reaches).
    pub(crate) elbow_reaches: bool,
}

/// The free angles of a degenerate closed form (singular shoulder, wrist centre on axis 1,
/// singular wrist): the reference's D-H `theta1`, `theta2`, `theta5` (or 0), each as
/// `(angle, sin, cos)`. Computed once per target and reference, not per theta3 sample (the
/// compiler evaluates such `sin_cos` calls speculatively, degenerate or not).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fallback {
    theta1: (f64, f64, f64),
    theta2: (f64, f64, f64),
    theta5: (f64, f64, f64),
}

impl Fallback {
    /// From the reference's D-H angles (offsets included).
    pub(crate) fn new(reference_theta: Option<&[f64; 7]>) -> Fallback {
        let at = |i: usize| {
            let t = reference_theta.map_or(0.0, |r| r[i]);
            let (s, c) = t.sin_cos();
            (t, s, c)
        };
        Fallback {
            theta1: at(0),
            theta2: at(1),
            theta5: at(4),
        }
    }
}

/// A closed-form candidate: D-H angles `theta` (offsets not yet removed), its branch, and
/// whether it is exact (no square-root or arc-cosine argument had to be clamped).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    pub(crate) theta: [f64; 7],
    pub(crate) branch: Branch,
    pub(crate) exact: bool,
    /// How far the clamping went (m^2 for the shoulder, unitless for the elbow); 0 if exact.
    pub(crate) deficit: f64,
}

impl Candidate {
    pub(crate) const EMPTY: Candidate = Candidate {
        theta: [0.0; 7],
        branch: Branch {
            shoulder: Sign::Plus,
            elbow: Sign::Plus,
            wrist: Sign::Plus,
        },
        exact: false,
        deficit: 0.0,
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

/// `R_i^T v` for `R_i = Rz(theta_i) Rx(pi/2)`, `(s, c)` of `theta_i`.
#[inline(always)]
fn rt(s: f64, c: f64, v: [f64; 3]) -> [f64; 3] {
    [c * v[0] + s * v[1], v[2], s * v[0] - c * v[1]]
}

/// The up-to-8 solutions of one target at one theta3, verified and within the limits, in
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

/// The analytic solver of a JACO2-type arm (see the module documentation), verified with
/// the forward kinematics of `K` (by default the generated [`Jaco2`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticIk<K = Jaco2> {
    kin: K,
    geom: Geometry,
    limits: [Option<JointLimits>; 7],
    tolerance: Tolerance,
}

impl AnalyticIk<Jaco2> {
    /// The solver of the bundled JACO2 (`Jaco2::TABLE`, verified by the generated `Jaco2::fk`),
    /// tolerance [`Tolerance::default`].
    pub fn jaco2() -> AnalyticIk<Jaco2> {
        AnalyticIk {
            kin: Jaco2,
            geom: Geometry::extract(&Jaco2::TABLE),
            limits: Jaco2::TABLE.limits,
            tolerance: Tolerance::default(),
        }
    }
}

impl Default for AnalyticIk<Jaco2> {
    fn default() -> Self {
        AnalyticIk::jaco2()
    }
}

impl<K: Kinematics<7>> AnalyticIk<K> {
    /// The solver of the arm described by `table`, verified with `kin` (which must compute the
    /// same arm's kinematics, e.g. `Chain::new(&table)` or the generated arm), limits from
    /// `table`, tolerance [`Tolerance::default`].
    ///
    /// Errors: [`IkError::UnsupportedArm`] when the table lacks the structure of the module
    /// documentation.
    pub fn new(kin: K, table: &ArmTable<7>) -> Result<AnalyticIk<K>, IkError<7>> {
        Geometry::check(table).map_err(|reason| IkError::UnsupportedArm { reason })?;
        Ok(AnalyticIk {
            kin,
            geom: Geometry::extract(table),
            limits: table.limits,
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

    /// Validates a target and computes everything that does not depend on theta3.
    pub(crate) fn prepare(&self, target: &Pose<f64>) -> Result<Prepared, IkError<7>> {
        let target = validate_target::<7>(target)?;
        let g = &self.geom;
        let (rb, pb) = (&g.base.rotation, &g.base.translation);
        let (rt_, pt) = (&g.tool.rotation, &g.tool.translation);
        // R_07 = R_B^T R_X R_T^T; p_07 = R_B^T (p_X - p_B) - R_07 p_T.
        let r07 = mat_mul_transpose(&mat_mul(&transpose(rb), &target.rotation), rt_);
        let px = &target.translation;
        let d = [px[0] - pb[0], px[1] - pb[1], px[2] - pb[2]];
        let mut p07 = [0.0; 3];
        for (i, p) in p07.iter_mut().enumerate() {
            *p = rb[0][i] * d[0] + rb[1][i] * d[1] + rb[2][i] * d[2]
                - (r07[i][0] * pt[0] + r07[i][1] * pt[1] + r07[i][2] * pt[2]);
        }
        let (sa, ca) = g.alpha7;
        let col0 = [r07[0][0], r07[1][0], r07[2][0]];
        let col2: [f64; 3] = core::array::from_fn(|i| sa * r07[i][1] + ca * r07[i][2]);
        // Wrist centre o_6 = p_07 - d7 z_6; shoulder o_1 = d1 e3.
        let w = [
            p07[0] - g.d7 * col2[0],
            p07[1] - g.d7 * col2[1],
            p07[2] - g.d7 * col2[2] - g.d1,
        ];
        let w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        let c4_raw = (g.d3 * g.d3 + g.d4 * g.d4 + g.d5 * g.d5 - w2) / (2.0 * g.d3 * g.d5);
        let c4 = c4_raw.clamp(-1.0, 1.0);
        let s4 = ((1.0 - c4) * (1.0 + c4)).max(0.0).sqrt();
        Ok(Prepared {
            target,
            col0,
            col2,
            w,
            c4,
            s4,
            th4: atan2(s4, c4),
            elbow_reaches: c4_raw.abs() <= 1.0,
        })
    }

    /// The closed-form candidates at `theta3` (the joint value `q3`; `sc3` the sine and cosine
    /// of `theta3 + offset3`) for the branches whose bit (`1 << Branch::index`) is set in
    /// `mask`, written to `out`; returns how many. `fallback` fills degenerate angles. With `prune`, candidates that cannot be feasible are
    /// skipped early: inexact ones, and those with joint 2 or 4 outside its limits.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn candidates(
        &self,
        p: &Prepared,
        theta3: f64,
        sc3: (f64, f64),
        mask: u8,
        fallback: &Fallback,
        prune: bool,
        out: &mut [Candidate; 8],
    ) -> usize {
        let g = &self.geom;
        let th3 = theta3 + g.offsets[2];
        let (s3, c3) = sc3;
        let w = &p.w;
        let mut n = 0;
        for elbow in [Sign::Plus, Sign::Minus] {
            let elbow_bits = if elbow == Sign::Plus { 0x0f } else { 0xf0 };
            if mask & elbow_bits == 0 {
                continue;
            }
            let (s4, c4) = (elbow.value() * p.s4, p.c4);
            let th4 = elbow.value() * p.th4;
            if prune && !self.joint_fits(3, th4) {
                continue;
            }
            // u: shoulder to wrist centre in frame 2.
            let u = [
                g.d4 * s3 + g.d5 * c3 * s4,
                -g.d4 * c3 + g.d5 * s3 * s4,
                g.d3 - g.d5 * c4,
            ];
            let rho2 = u[0] * u[0] + u[2] * u[2];
            let disc = rho2 - w[2] * w[2];
            let shoulder_reaches = disc >= 0.0;
            if prune && !(shoulder_reaches && p.elbow_reaches) {
                continue;
            }
            let root = disc.max(0.0).sqrt();
            let elbow_deficit = if p.elbow_reaches { 0.0 } else { 1.0 };
            for shoulder in [Sign::Plus, Sign::Minus] {
                let base_bit = (if elbow == Sign::Minus { 4 } else { 0 })
                    | (if shoulder == Sign::Minus { 2 } else { 0 });
                if mask & (0b11 << base_bit) == 0 {
                    continue;
                }
                let a = shoulder.value() * root;
                // theta2 from [a, w_z] = [[ux, uz], [-uz, ux]] [c2, s2].
                let (s2, c2) = if rho2 > DEGENERATE {
                    let s = (u[2] * a + u[0] * w[2]) / rho2;
                    let c = (u[0] * a - u[2] * w[2]) / rho2;
                    // Renormalise (exact in theory; guards the clamped case).
                    let h = (s * s + c * c).sqrt();
                    if h > 0.0 { (s / h, c / h) } else { (0.0, 1.0) }
                } else {
                    (fallback.theta2.1, fallback.theta2.2)
                };
                let th2 = atan2(s2, c2);
                if prune && !self.joint_fits(1, th2) {
                    continue;
                }
                // theta1: [w_x, w_y] = Rz(theta1) [a, -uy].
                let sy = a * w[1] + u[1] * w[0];
                let cx = a * w[0] - u[1] * w[1];
                let (s1, c1, th1) = if sy * sy + cx * cx > DEGENERATE * DEGENERATE {
                    let h = (sy * sy + cx * cx).sqrt();
                    (sy / h, cx / h, atan2(sy, cx))
                } else {
                    let (t, s, c) = fallback.theta1;
                    (s, c, t)
                };
                // M[:, 0] and M[:, 2] with M = R_04^T R_07 Rx(alpha7)^T.
                let m0 = rt(s4, c4, rt(s3, c3, rt(s2, c2, rt(s1, c1, p.col0))));
                let m2 = rt(s4, c4, rt(s3, c3, rt(s2, c2, rt(s1, c1, p.col2))));
                let c6 = -m2[2];
                let s6_abs = (m2[0] * m2[0] + m2[1] * m2[1]).sqrt();
                let exact = p.elbow_reaches && shoulder_reaches;
                let deficit = elbow_deficit + (-disc).max(0.0);
                // The Plus wrist: theta6 in [0, pi]. The Minus wrist is its flip
                // (theta5 + pi, -theta6, theta7 + pi), except at a singular wrist, where both
                // keep the reference's theta5.
                let singular_wrist = s6_abs <= SINGULAR_WRIST;
                let wrist_angles = |sg: f64| -> [f64; 3] {
                    let (th5, s5, c5) = if singular_wrist {
                        fallback.theta5
                    } else {
                        let (s, c) = (sg * m2[1] / s6_abs, sg * m2[0] / s6_abs);
                        (atan2(s, c), s, c)
                    };
                    let s6 = sg * s6_abs;
                    let s7 = s5 * m0[0] - c5 * m0[1];
                    let c7 = c6 * (c5 * m0[0] + s5 * m0[1]) + s6 * m0[2];
                    [th5, atan2(s6, c6), atan2(s7, c7)]
                };
                let flip = |t: f64| if t > 0.0 { t - PI } else { t + PI };
                let mut plus: Option<[f64; 3]> = None;
                for wrist in [Sign::Plus, Sign::Minus] {
                    let bit = base_bit | (if wrist == Sign::Minus { 1 } else { 0 });
                    if mask & (1 << bit) == 0 {
                        continue;
                    }
                    let [th5, th6, th7] = match (wrist, plus) {
                        (Sign::Plus, _) => {
                            let a = wrist_angles(1.0);
                            plus = Some(a);
                            a
                        }
                        (Sign::Minus, Some([t5, t6, t7])) if !singular_wrist => {
                            [flip(t5), -t6, flip(t7)]
                        }
                        (Sign::Minus, _) => wrist_angles(-1.0),
                    };
                    if let Some(slot) = out.get_mut(n) {
                        *slot = Candidate {
                            theta: [th1, th2, th3, th4, th5, th6, th7],
                            branch: Branch {
                                shoulder,
                                elbow,
                                wrist,
                            },
                            exact,
                            deficit,
                        };
                        n += 1;
                    }
                }
            }
        }
        n
    }

    /// Joint values of a candidate mapped into the limits (free joints: nearest `reference`,
    /// else in `(-pi, pi]`); `None` if some joint has no representative in its limits.
    #[inline]
    pub(crate) fn joints_in_limits(
        &self,
        c: &Candidate,
        reference: Option<&[f64; 7]>,
    ) -> Option<[f64; 7]> {
        let mut q = [0.0; 7];
        // The JACO2's limited joints (2, 4, 6) first, so that a branch outside fails fast.
        for i in [1, 3, 5, 0, 2, 4, 6] {
            q[i] = self.joint_in_limits(i, c.theta[i], reference)?;
        }
        Some(q)
    }

    /// The value of joint `i` at D-H angle `theta`, mapped as by
    /// [`joints_in_limits`](Self::joints_in_limits).
    #[inline]
    pub(crate) fn joint_in_limits(
        &self,
        i: usize,
        theta: f64,
        reference: Option<&[f64; 7]>,
    ) -> Option<f64> {
        angle_in_limits(
            theta - self.geom.offsets[i],
            self.limits[i],
            reference.map(|r| r[i]),
        )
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
            let x = c.theta[i] - self.geom.offsets[i];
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

    /// Whether the D-H angle `theta` of joint `i` has a representative in its limits.
    #[inline]
    fn joint_fits(&self, i: usize, theta: f64) -> bool {
        angle_in_limits(theta - self.geom.offsets[i], self.limits[i], None).is_some()
    }

    /// The offset of joint 3 (`theta3 = q3 + offset3`).
    pub(crate) fn offset3(&self) -> f64 {
        self.geom.offsets[2]
    }

    /// The D-H angles `theta = q + offset` of a configuration.
    pub(crate) fn theta_of(&self, q: &[f64; 7]) -> [f64; 7] {
        core::array::from_fn(|i| q[i] + self.geom.offsets[i])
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

    /// The branch a configuration lies on (the signs of the module documentation; a value
    /// exactly on a branch boundary counts as `Plus`).
    pub fn branch_of(&self, q: &[f64; 7]) -> Branch {
        let g = &self.geom;
        let th = self.theta_of(q);
        let (s2, c2) = th[1].sin_cos();
        let (s3, c3) = th[2].sin_cos();
        let (s4, c4) = th[3].sin_cos();
        let ux = g.d4 * s3 + g.d5 * c3 * s4;
        let uz = g.d3 - g.d5 * c4;
        Branch {
            shoulder: Sign::of(c2 * ux + s2 * uz),
            elbow: Sign::of(s4),
            wrist: Sign::of(th[5].sin()),
        }
    }

    /// Every closed-form solution for `target` with joint 3 at `theta3` (radians), each within
    /// the joint limits and verified by forward kinematics against [`AnalyticIk::tolerance`],
    /// in [`Branch::index`] order. `reference` (optional) picks the representatives of joints
    /// without limits and the free angle at a singular shoulder or wrist; the returned `q[2]`
    /// is `theta3`'s representative.
    ///
    /// Errors: the target's ([`validate_target`]); a non-finite
    /// `theta3` or reference; [`IkError::Unreachable`] when no branch is geometrically
    /// possible at this theta3 (closest: the clamped closed form with the least deficit);
    /// [`IkError::NoSolutionInLimits`] when every possible branch violates a limit (closest:
    /// the one with the least violation).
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
        let p = self.prepare(target)?;
        let fallback = Fallback::new(reference.map(|r| self.theta_of(r)).as_ref());
        let mut cands = [Candidate::EMPTY; 8];
        let sc3 = (theta3 + self.geom.offsets[2]).sin_cos();
        let n = self.candidates(&p, theta3, sc3, 0xff, &fallback, false, &mut cands);
        let mut out = AnalyticSolutions {
            items: [EMPTY_SOLUTION; 8],
            len: 0,
        };
        let mut closest: Option<(f64, IkSolution<7>, bool)> = None;
        for c in cands.iter().take(n) {
            let score;
            let sol;
            if c.exact {
                match self.joints_in_limits(c, reference) {
                    Some(q) => {
                        let s = self.evaluate(&p.target, q, Some(c.branch), 1);
                        if s.within(&self.tolerance) {
                            if let Some(slot) = out.items.get_mut(out.len) {
                                *slot = s;
                                out.len += 1;
                            }
                            continue;
                        }
                        // Exact but not within tolerance (rounding at the edge of the
                        // workspace): treat as out of reach.
                        score = 1e3 + s.position_error_m + s.orientation_error_rad;
                        sol = (s, false);
                    }
                    None => {
                        let (q, violation) = self.joints_ignoring_limits(c, reference);
                        score = violation;
                        sol = (self.evaluate(&p.target, q, Some(c.branch), 1), true);
                    }
                }
            } else {
                let (q, _) = self.joints_ignoring_limits(c, reference);
                score = 1e6 + c.deficit;
                sol = (self.evaluate(&p.target, q, Some(c.branch), 1), false);
            }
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
