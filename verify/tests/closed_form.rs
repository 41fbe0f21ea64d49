//! Properties of the interpreted closed-form IK (`generated_kin::closed_form`) on the bundled
//! arms, checked by each arm's generated `fk`:
//! - the product-of-exponentials data of every table reproduces the generic chain;
//! - the classes are checked: arms that fit are accepted, others refused with a reason;
//! - for random configurations in the limits, the solution set of `fk(q)` contains `q`
//!   (modulo 2 pi) unless `q` is near singular, every exact solution reaches the pose within
//!   1e-9 m and 1e-9 rad, and there are at most 8 (the JACO2 and iiwa14 with joint 3 fixed,
//!   the Panda with joint 7 fixed as the reversed chain);
//! - at exact singularities (PUMA s5 = 0 and the elbow stretched; the UR5's wrist and
//!   shoulder; the JACO2's s6 = 0 and s4 = 0) the results are finite, flagged and reach the
//!   pose; unreachable poses give no exact solution.
//!
//! Case counts are modest (`cases(256)`); set `PROPTEST_CASES` for a long run.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{PI, TAU};

use generated_kin::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};
use generated_kin::closed_form::{
    Class, ClassError, IkSolutions, Plan, PlanShape, PoeArm, Position, distance,
};
use generated_kin::subproblem::{rotate, sp1};
use generated_kin::{Chain, Kinematics, Pose};
use nalgebra::{Matrix3, Matrix6};
use proptest::prelude::*;
use verify::strategies::{any_config, cases, config_in_limits, config_inside_limits};

/// The shape of a 6R plan of `class`.
fn six(class: Class) -> PlanShape {
    PlanShape {
        class,
        reversed: false,
        free_joint: None,
    }
}

/// The shape of a 7R plan with joint `free` (0-based) fixed.
fn fixed(free: usize, class: Class) -> PlanShape {
    PlanShape {
        class,
        reversed: false,
        free_joint: Some(free),
    }
}

const WRIST_TWO_AXES: Class = Class::SphericalWrist {
    position: Position::TwoIntersecting,
};
const WRIST_PARALLEL: Class = Class::SphericalWrist {
    position: Position::TwoParallel,
};

/// Position (m) and orientation (rad) error of `pose` against `target`.
fn pose_error(pose: &Pose<f64>, target: &Pose<f64>) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (pose.translation[i] - target.translation[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let a = Matrix3::from_fn(|r, c| pose.rotation[r][c]);
    let b = Matrix3::from_fn(|r, c| target.rotation[r][c]);
    let e = a * b.transpose();
    // The angle from the skew part (accurate near 0) and the trace.
    let s = ((e[(2, 1)] - e[(1, 2)]).powi(2)
        + (e[(0, 2)] - e[(2, 0)]).powi(2)
        + (e[(1, 0)] - e[(0, 1)]).powi(2))
    .sqrt();
    let c = e.trace() - 1.0;
    (dp, s.atan2(c))
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let r = (a - b).rem_euclid(TAU);
    r.min(TAU - r)
}

/// The largest joint difference, modulo 2 pi.
fn config_gap<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| angle_gap(*x, *y))
        .fold(0.0, f64::max)
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `|det|` of the 6x6 Jacobian of the joints other than `fixed`.
fn det6<const N: usize>(jac: &[[f64; N]; 6], fixed: Option<usize>) -> f64 {
    let cols: Vec<usize> = (0..N).filter(|&j| Some(j) != fixed).collect();
    Matrix6::from_fn(|r, c| jac[r][cols[c]]).determinant().abs()
}

/// The common checks of one solve of a reachable pose: finite, at most 8, within the limits,
/// every exact solution reaching it within 1e-9 by the generated fk.
fn check_solutions<const N: usize>(
    solutions: &IkSolutions<N>,
    target: &Pose<f64>,
    fk: impl Fn(&[f64; N]) -> Pose<f64>,
    limits: &[Option<generated_kin::JointLimits>; N],
) -> Result<(), TestCaseError> {
    prop_assert!(solutions.len() <= 8, "{} solutions", solutions.len());
    for s in solutions {
        prop_assert!(s.q.iter().all(|x| x.is_finite()), "not finite: {:?}", s.q);
        for (j, (q, lim)) in s.q.iter().zip(limits).enumerate() {
            if let Some(l) = lim {
                prop_assert!(l.contains(*q), "joint {j} = {q} outside {l:?}");
            }
        }
        if s.exact {
            let (dp, dr) = pose_error(&fk(&s.q), target);
            prop_assert!(
                dp <= 1e-9 && dr <= 1e-9,
                "exact solution {:?} ({}) misses by {dp:e} m, {dr:e} rad",
                s.q,
                s.branch
            );
        }
    }
    Ok(())
}

/// `q` is among the solutions (modulo 2 pi) unless the arm is near singular there.
fn check_contains<const N: usize>(
    solutions: &IkSolutions<N>,
    q: &[f64; N],
    jacobian: &[[f64; N]; 6],
    fixed: Option<usize>,
) -> Result<(), TestCaseError> {
    let best = solutions
        .iter()
        .map(|s| config_gap(&s.q, q))
        .fold(f64::INFINITY, f64::min);
    if best <= 1e-7 {
        return Ok(());
    }
    let det = det6(jacobian, fixed);
    prop_assert!(
        det < 1e-6,
        "q = {q:?} not among the {} solutions (nearest {best:e} rad), |det J| = {det:e}",
        solutions.len()
    );
    Ok(())
}

fn puma_plan(class: Class) -> Plan<6> {
    Plan::from_table(&Puma560::TABLE, six(class)).unwrap()
}

#[test]
fn poe_data_reproduce_the_generic_chain() {
    fn check<const N: usize>(table: &generated_kin::ArmTable<N>) {
        let arm = PoeArm::from_table(table).unwrap();
        let chain = Chain::new(table);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..200 {
            let q: [f64; N] = std::array::from_fn(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 * TAU - 2.0 * TAU
            });
            let err = max_abs_diff(&arm.fk(&q).to_row_major(), &chain.fk(&q).to_row_major());
            assert!(
                err < 1e-12,
                "{}: POE fk differs by {err:e} at {q:?}",
                table.name
            );
        }
    }
    check(&Puma560::TABLE);
    check(&Ur5::TABLE);
    check(&Jaco2::TABLE);
    check(&Iiwa14::TABLE);
    check(&Panda::TABLE);
}

#[test]
fn classes_are_checked_against_the_data() {
    assert!(Plan::from_table(&Puma560::TABLE, six(WRIST_TWO_AXES)).is_ok());
    assert!(Plan::from_table(&Puma560::TABLE, six(WRIST_PARALLEL)).is_ok());
    assert!(Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).is_ok());
    assert!(matches!(
        Plan::from_table(&Puma560::TABLE, six(Class::ThreeParallel)),
        Err(ClassError::NotParallel { axes: [1, 3], .. })
    ));
    let ur_wrist = Plan::from_table(&Ur5::TABLE, six(WRIST_TWO_AXES)).unwrap_err();
    assert!(
        matches!(ur_wrist, ClassError::WristNotConcurrent { .. }),
        "{ur_wrist}"
    );
    assert!(Plan::from_table(&Jaco2::TABLE, fixed(2, WRIST_TWO_AXES)).is_ok());
    assert!(Plan::from_table(&Iiwa14::TABLE, fixed(2, WRIST_TWO_AXES)).is_ok());
    // JACO2 with the elbow fixed: no spherical wrist class (axes 5-7 still meet, but joints
    // 1, 2, 3 no longer place the centre the plan's way).
    assert!(Plan::from_table(&Jaco2::TABLE, fixed(3, WRIST_TWO_AXES)).is_err());
    // The Panda's wrist is offset: fixing q3 leaves no spherical wrist.
    let panda = Plan::from_table(&Panda::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap_err();
    assert!(matches!(panda, ClassError::AxesDoNotMeet { .. }), "{panda}");
    // A calibration-size offset (0.1 mm) of the wrist: refused, with the distance.
    let mut table = Puma560::TABLE;
    table.links[4].d = 1e-4;
    let e = Plan::from_table(&table, six(WRIST_TWO_AXES)).unwrap_err();
    assert!(format!("{e}").contains("apart"), "{e}");
}

/// A PUMA configuration at the stretched elbow: the joint-3 value at which the wrist centre
/// is farthest from the shoulder point (axes 1, 2 meet at the origin), by a scan and a
/// golden-section refinement.
fn puma_stretched_q3() -> f64 {
    let arm = PoeArm::from_table(&Puma560::TABLE).unwrap();
    let reach = |q3: f64| {
        let q = [0.0, 0.0, q3, 0.0, 0.0, 0.0];
        let p = arm.fk(&q).translation;
        (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
    };
    // PUMA's tool frame is the wrist centre (no tool offset, d6 = 0).
    let mut best = (0..3600)
        .map(|i| -PI + TAU * i as f64 / 3600.0)
        .max_by(|a, b| reach(*a).total_cmp(&reach(*b)))
        .unwrap();
    let (mut lo, mut hi) = (best - 0.01, best + 0.01);
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let a = hi - ratio * (hi - lo);
        let b = lo + ratio * (hi - lo);
        if reach(a) > reach(b) {
            hi = b;
        } else {
            lo = a;
        }
        best = 0.5 * (lo + hi);
    }
    best
}

macro_rules! six_dof_properties {
    ($name:ident, $arm:ident, $class:expr) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(cases(256)))]

                #[test]
                fn every_branch_reaches_and_q_is_found(
                    q in config_in_limits::<6>($arm::TABLE.limits)
                ) {
                    let plan = Plan::from_table(&$arm::TABLE, six($class)).unwrap();
                    let target = $arm::fk(&q);
                    let solutions = plan.solve(&target, None, None).unwrap();
                    check_solutions(&solutions, &target, $arm::fk, &$arm::TABLE.limits)?;
                    check_contains(&solutions, &q, &$arm::jacobian(&q), None)?;
                    // The seed helper: q itself is the nearest.
                    let mut sorted = solutions;
                    sorted.sort_by_distance(&q);
                    if let (Some(first), Some(nearest)) = (sorted.as_slice().first(), solutions.nearest(&q)) {
                        prop_assert_eq!(first.q, nearest.q);
                        for pair in sorted.as_slice().windows(2) {
                            prop_assert!(
                                pair[0].exact > pair[1].exact
                                    || distance(&pair[0].q, &q) <= distance(&pair[1].q, &q)
                            );
                        }
                    }
                }

                #[test]
                fn unreachable_poses_give_no_exact_solution(
                    q in any_config::<6>(),
                    direction in verify::strategies::unit_vector(),
                    far in 2.0..50.0f64,
                ) {
                    let plan = Plan::from_table(&$arm::TABLE, six($class)).unwrap();
                    let mut target = $arm::fk(&q);
                    for (t, d) in target.translation.iter_mut().zip(direction) {
                        *t = d * far;
                    }
                    let solutions = plan.solve(&target, None, None).unwrap();
                    prop_assert!(solutions.len() <= 8);
                    for s in &solutions {
                        prop_assert!(!s.exact, "exact solution {:?} of an unreachable pose", s.q);
                        prop_assert!(s.q.iter().all(|x| x.is_finite()));
                    }
                }
            }
        }
    };
}

six_dof_properties!(puma560_two_intersecting, Puma560, WRIST_TWO_AXES);
six_dof_properties!(puma560_two_parallel, Puma560, WRIST_PARALLEL);
six_dof_properties!(ur5, Ur5, Class::ThreeParallel);

macro_rules! seven_dof_properties {
    ($name:ident, $arm:ident, $free:expr, $shape:expr) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(cases(256)))]

                #[test]
                fn every_branch_reaches_and_q_is_found(
                    q in config_in_limits::<7>($arm::TABLE.limits)
                ) {
                    let plan = Plan::from_table(&$arm::TABLE, $shape).unwrap();
                    let target = $arm::fk(&q);
                    let solutions = plan.solve(&target, Some(q[$free]), None).unwrap();
                    check_solutions(&solutions, &target, $arm::fk, &$arm::TABLE.limits)?;
                    for s in &solutions {
                        prop_assert!(angle_gap(s.q[$free], q[$free]) < 1e-12, "the free joint moved: {:?}", s.q);
                    }
                    check_contains(&solutions, &q, &$arm::jacobian(&q), Some($free))?;
                }

                #[test]
                fn unreachable_poses_give_no_exact_solution(
                    q in config_in_limits::<7>($arm::TABLE.limits),
                    direction in verify::strategies::unit_vector(),
                    far in 2.0..50.0f64,
                ) {
                    let plan = Plan::from_table(&$arm::TABLE, $shape).unwrap();
                    let mut target = $arm::fk(&q);
                    for (t, d) in target.translation.iter_mut().zip(direction) {
                        *t = d * far;
                    }
                    let solutions = plan.solve(&target, Some(q[$free]), None).unwrap();
                    prop_assert!(solutions.len() <= 8);
                    for s in &solutions {
                        prop_assert!(!s.exact, "exact solution {:?} of an unreachable pose", s.q);
                        prop_assert!(s.q.iter().all(|x| x.is_finite()));
                    }
                }
            }
        }
    };
}

seven_dof_properties!(jaco2, Jaco2, 2, fixed(2, WRIST_TWO_AXES));
seven_dof_properties!(iiwa14, Iiwa14, 2, fixed(2, WRIST_TWO_AXES));
// The Panda with q7 fixed: a spherical shoulder, solved as the reversed chain's wrist.
seven_dof_properties!(
    panda,
    Panda,
    6,
    PlanShape {
        reversed: true,
        ..fixed(6, WRIST_TWO_AXES)
    }
);

proptest! {
    // Generous on rejects: the UR5 wrist property keeps the elbow away from stretched, which
    // rejects about a third of its draws (a long run has thousands).
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 20, ..ProptestConfig::with_cases(cases(256)) })]

    /// PUMA at s5 = 0: joints 4 and 6 turn about one line; one solution per arm branch,
    /// flagged, joint 4 from the seed, reaching the pose.
    #[test]
    fn puma_wrist_singularity_is_flagged(
        q in config_in_limits::<6>(Puma560::TABLE.limits),
        seed4 in -1.5..2.5f64,
        class in prop_oneof![Just(WRIST_TWO_AXES), Just(WRIST_PARALLEL)],
    ) {
        let mut q = q;
        q[4] = 0.0;
        let target = Puma560::fk(&q);
        let mut seed = q;
        seed[3] = seed4;
        let solutions = puma_plan(class).solve(&target, None, Some(&seed)).unwrap();
        check_solutions(&solutions, &target, Puma560::fk, &Puma560::TABLE.limits)?;
        // The branch of q's joints 1-3 has s5 = 0: one solution, flagged, joint 4 from the
        // seed (the other arm branches need other wrist angles).
        let arm_part = |s: &[f64; 6]| -> [f64; 3] { [s[0], s[1], s[2]] };
        let same_arm: Vec<_> = solutions
            .iter()
            .filter(|s| config_gap(&arm_part(&s.q), &arm_part(&q)) < 1e-7)
            .collect();
        prop_assert_eq!(same_arm.len(), 1, "{:?}", solutions);
        let s = same_arm[0];
        prop_assert!(s.exact);
        prop_assert!(s.singular.coupled.contains(3) && s.singular.coupled.contains(5), "{:?}", s.singular);
        let limits4 = Puma560::TABLE.limits[3].unwrap();
        if limits4.contains(seed4) {
            prop_assert!(angle_gap(s.q[3], seed4) < 1e-12, "joint 4 {} vs seed {seed4}", s.q[3]);
        }
    }

    /// PUMA with the elbow stretched: the elbow's two roots meet; finite, flagged, reaching.
    #[test]
    fn puma_stretched_elbow_is_flagged(
        // Off the limits: at the double root, joints 1, 2 move by up to ~1e-8 (a root of a
        // maximum), which a joint on its limit would not survive.
        q in config_inside_limits::<6>(Puma560::TABLE.limits, 1e-3),
        class in prop_oneof![Just(WRIST_TWO_AXES), Just(WRIST_PARALLEL)],
    ) {
        let mut q = q;
        q[2] = puma_stretched_q3();
        prop_assume!(Puma560::TABLE.limits[2].unwrap().contains(q[2]));
        let target = Puma560::fk(&q);
        let solutions = puma_plan(class).solve(&target, None, None).unwrap();
        check_solutions(&solutions, &target, Puma560::fk, &Puma560::TABLE.limits)?;
        prop_assert!(solutions.iter().any(|s| s.exact));
        for s in solutions.iter().filter(|s| s.exact) {
            prop_assert!(s.singular.double_root.contains(2), "{:?}", s.singular);
        }
    }

    /// UR5 with axis 6 parallel to axes 2-4: joint 6 and the parallel joints couple.
    #[test]
    fn ur5_wrist_singularity_is_flagged(
        q in config_in_limits::<6>(Ur5::TABLE.limits),
        flip in any::<bool>(),
        shift6 in -0.05..0.05f64,
    ) {
        // Joint 6 from the seed turns the sum of joints 2-4 too, which moves the point the
        // planar 3R must reach (by |shift| times 0.1 m): keep the elbow away from stretched.
        prop_assume!(q[2].sin().abs() > 0.3);
        let seed6 = q[5] + shift6;
        let arm = PoeArm::from_table(&Ur5::TABLE).unwrap();
        let h = arm.axes[1];
        // R(h5, q5) h6 parallel to h (joints 1-4 turn h and the wrist alike).
        let q5 = sp1(&arm.axes[4], &arm.axes[5], &h).first().unwrap() + if flip { PI } else { 0.0 };
        let turned = rotate(&arm.axes[4], q5, &arm.axes[5]);
        prop_assert!((turned[0] * h[1] - turned[1] * h[0]).abs() < 1e-12);
        let mut q = q;
        q[4] = q5;
        let target = Ur5::fk(&q);
        let mut seed = q;
        seed[5] = seed6;
        let plan = Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).unwrap();
        let solutions = plan.solve(&target, None, Some(&seed)).unwrap();
        check_solutions(&solutions, &target, Ur5::fk, &Ur5::TABLE.limits)?;
        prop_assert!(solutions.iter().any(|s| s.exact));
        for s in solutions.iter().filter(|s| s.exact && angle_gap(s.q[4], q5) < 1e-9) {
            prop_assert!(s.singular.coupled.contains(5), "{:?} at q5 = {}", s.singular, s.q[4]);
            prop_assert!(angle_gap(s.q[5], seed6) < 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// Near (not at) the UR5's wrist singularity and the PUMA's stretched elbow the two roots
    /// of SP4 or SP3 are distinct, and both come back exact: q itself among them, not a root
    /// snapped onto the double one (a tolerance on the residual would snap roots up to 1.4e-5
    /// rad apart; below `DOUBLE_ROOT_SINE`, 1e-6, they are one by design).
    #[test]
    fn near_double_roots_keep_both_roots(
        q in config_inside_limits::<6>(Ur5::TABLE.limits, 1e-3),
        offset in 1e-5..1e-3f64,
        sign in prop_oneof![Just(1.0), Just(-1.0)],
    ) {
        // Away from the UR5's other singularities (the elbow stretched, the wrist point over
        // the shoulder), which would compound with this one.
        prop_assume!(q[2].sin().abs() > 0.1);
        let mut q = q;
        q[4] = sign * offset;
        let plan = Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).unwrap();
        let target = Ur5::fk(&q);
        let solutions = plan.solve(&target, None, None).unwrap();
        check_solutions(&solutions, &target, Ur5::fk, &Ur5::TABLE.limits)?;
        let found = solutions.iter().any(|s| s.exact && config_gap(&s.q, &q) < 1e-6);
        prop_assert!(found, "q5 = {:e}: {:?}", q[4], solutions);

        let mut p = q;
        p[2] = puma_stretched_q3() + sign * offset;
        prop_assume!(Puma560::TABLE.limits[2].unwrap().contains(p[2]));
        let puma = puma_plan(WRIST_TWO_AXES);
        let target = Puma560::fk(&p);
        let solutions = puma.solve(&target, None, None).unwrap();
        check_solutions(&solutions, &target, Puma560::fk, &Puma560::TABLE.limits)?;
    }
}

/// The UR5's wrist point (where axes 5 and 6 meet) at `q`: joints 5 and 6 do not move it.
fn ur5_wrist_point(arm: &PoeArm<6>, q: &[f64; 6]) -> [f64; 3] {
    let (h, p) = (&arm.axes, &arm.points);
    // Axes 5 and 6 meet at q = 0: the point of axis 6 nearest axis 5.
    let d = [p[5][0] - p[4][0], p[5][1] - p[4][1], p[5][2] - p[4][2]];
    let along = d[0] * h[4][0] + d[1] * h[4][1] + d[2] * h[4][2];
    let w0 = [
        p[4][0] + along * h[4][0],
        p[4][1] + along * h[4][1],
        p[4][2] + along * h[4][2],
    ];
    // T(q) T(0)^{-1} w0.
    let (t, t0) = (arm.fk(q), arm.tool);
    let v = [
        w0[0] - t0.translation[0],
        w0[1] - t0.translation[1],
        w0[2] - t0.translation[2],
    ];
    let local: [f64; 3] = core::array::from_fn(|c| (0..3).map(|r| t0.rotation[r][c] * v[r]).sum());
    core::array::from_fn(|r| {
        t.translation[r] + (0..3).map(|c| t.rotation[r][c] * local[c]).sum::<f64>()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    /// UR5 at its shoulder singularity: the wrist point's distance from axis 1 equals the
    /// shoulder offset, so SP4's two roots for joint 1 meet. Finite, flagged, reaching.
    #[test]
    fn ur5_shoulder_singularity_is_flagged(
        q in config_inside_limits::<6>(Ur5::TABLE.limits, 1e-3),
    ) {
        let arm = PoeArm::from_table(&Ur5::TABLE).unwrap();
        // The wrist point's coordinate across the arm's plane, as joint 2 turns: zero there.
        let across = |q: &[f64; 6]| {
            let w = ur5_wrist_point(&arm, q);
            let h = rotate(&arm.axes[0], q[0], &arm.axes[1]);
            let u = [arm.axes[0][1] * h[2] - arm.axes[0][2] * h[1],
                     arm.axes[0][2] * h[0] - arm.axes[0][0] * h[2],
                     arm.axes[0][0] * h[1] - arm.axes[0][1] * h[0]];
            (w[0] - arm.points[0][0]) * u[0] + (w[1] - arm.points[0][1]) * u[1]
                + (w[2] - arm.points[0][2]) * u[2]
        };
        let mut q = q;
        // Secant steps on joint 2 from its drawn value.
        let (mut a, mut b) = (q[1], q[1] + 1e-3);
        for _ in 0..60 {
            let (fa, fb) = ({ q[1] = a; across(&q) }, { q[1] = b; across(&q) });
            if fb.abs() < 1e-15 || fb == fa {
                break;
            }
            (a, b) = (b, b - fb * (b - a) / (fb - fa));
        }
        q[1] = b;
        prop_assume!(across(&q).abs() < 1e-13 && q[1].is_finite());
        let target = Ur5::fk(&q);
        let plan = Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).unwrap();
        let solutions = plan.solve(&target, None, None).unwrap();
        check_solutions(&solutions, &target, Ur5::fk, &Ur5::TABLE.limits)?;
        prop_assert!(solutions.iter().any(|s| s.exact));
        for s in solutions.iter().filter(|s| s.exact) {
            prop_assert!(s.singular.double_root.contains(0), "{:?}", s.singular);
        }
    }

    /// JACO2 (theta3 fixed) at s6 = 0: the wrist axes 5 and 7 in line, joints 5 and 7
    /// coupled; finite, flagged, reaching.
    #[test]
    fn jaco2_wrist_singularity_is_flagged(
        q in config_inside_limits::<7>(Jaco2::TABLE.limits, 1e-3),
    ) {
        let mut q = q;
        q[5] = PI;
        let target = Jaco2::fk(&q);
        let plan = Plan::from_table(&Jaco2::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap();
        let solutions = plan.solve(&target, Some(q[2]), Some(&q)).unwrap();
        check_solutions(&solutions, &target, Jaco2::fk, &Jaco2::TABLE.limits)?;
        let arm_part = |s: &[f64; 7]| -> [f64; 4] { [s[0], s[1], s[2], s[3]] };
        let same_arm: Vec<_> = solutions
            .iter()
            .filter(|s| config_gap(&arm_part(&s.q), &arm_part(&q)) < 1e-7)
            .collect();
        prop_assert_eq!(same_arm.len(), 1, "{:?}", solutions);
        let s = same_arm[0];
        prop_assert!(s.exact);
        prop_assert!(s.singular.coupled.contains(4) && s.singular.coupled.contains(6), "{:?}", s.singular);
        // Joint 5 from the seed: the seed's own value comes back.
        prop_assert!(config_gap(&s.q, &q) < 1e-7, "{:?} vs {:?}", s.q, q);
    }

    /// JACO2 (theta3 fixed) at s4 = 0, the elbow stretched: the elbow's roots meet.
    #[test]
    fn jaco2_stretched_elbow_is_flagged(
        q in config_inside_limits::<7>(Jaco2::TABLE.limits, 1e-3),
    ) {
        let mut q = q;
        q[3] = PI;
        let target = Jaco2::fk(&q);
        let plan = Plan::from_table(&Jaco2::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap();
        let solutions = plan.solve(&target, Some(q[2]), None).unwrap();
        check_solutions(&solutions, &target, Jaco2::fk, &Jaco2::TABLE.limits)?;
        prop_assert!(solutions.iter().any(|s| s.exact));
        for s in solutions.iter().filter(|s| s.exact) {
            prop_assert!(s.singular.double_root.contains(3), "{:?}", s.singular);
        }
    }
}

#[test]
fn bad_input_is_an_error_value() {
    let plan = puma_plan(WRIST_TWO_AXES);
    let mut target = Puma560::fk(&[0.1; 6]);
    target.translation[1] = f64::NAN;
    assert!(plan.solve(&target, None, None).is_err());
    let mut target = Puma560::fk(&[0.1; 6]);
    target.rotation[0][0] = 2.0;
    assert!(plan.solve(&target, None, None).is_err());
    let target = Puma560::fk(&[0.1; 6]);
    assert!(
        plan.solve(&target, None, Some(&[f64::INFINITY; 6]))
            .is_err()
    );
    // A seed of 1e74 rad (found by the fuzz target): its free angle at a singular pose would be
    // turned by one value and reported as another; refused by name.
    let mut seed = [0.1; 6];
    seed[3] = 1.1e74;
    assert!(matches!(
        plan.solve(&target, None, Some(&seed)),
        Err(generated_kin::closed_form::SolveError::SeedOutOfRange { joint: 3, .. })
    ));
    let iiwa = Plan::from_table(&Iiwa14::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap();
    let target = Iiwa14::fk(&[0.1; 7]);
    // 3.0 rad is outside joint 3's +-170 deg.
    assert!(iiwa.solve(&target, Some(3.0), None).is_err());
    assert!(iiwa.solve(&target, Some(f64::NAN), None).is_err());
    assert!(iiwa.solve(&target, Some(0.1), None).unwrap().any_exact());
    // Far beyond reach, up to overflow of the squares: finite candidates, none exact.
    let ur = Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).unwrap();
    for far in [1e3, 1e150, 1e300, f64::MAX] {
        let mut target = Puma560::fk(&[0.3; 6]);
        target.translation = [far, -far, far];
        let all = [
            plan.solve(&target, None, None).unwrap(),
            puma_plan(WRIST_PARALLEL)
                .solve(&target, None, None)
                .unwrap(),
            ur.solve(&target, None, None).unwrap(),
        ];
        for s in all.iter().flatten() {
            assert!(
                !s.exact && s.q.iter().all(|x| x.is_finite()),
                "{far:e}: {s:?}"
            );
        }
        let s = iiwa.solve(&target, Some(0.1), None).unwrap();
        assert!(
            s.iter()
                .all(|s| !s.exact && s.q.iter().all(|x| x.is_finite()))
        );
    }
}

/// Timing of one all-branch solve per pose, beside one generated `fk` call in the same run:
/// `cargo test --release -p verify --test closed_form -- --ignored --nocapture`.
#[test]
#[ignore = "timing: run with --release --ignored --nocapture"]
fn timing_all_branch_solves() {
    use std::hint::black_box;
    use std::time::Instant;
    const POSES: usize = 1000;
    const REPS: usize = 20;
    fn configs<const N: usize>() -> Vec<[f64; N]> {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        (0..POSES)
            .map(|_| {
                std::array::from_fn(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
                })
            })
            .collect()
    }
    fn time(mut f: impl FnMut(usize) -> usize) -> (f64, f64) {
        let mut best = f64::INFINITY;
        let mut count = 0;
        for _ in 0..REPS {
            let start = Instant::now();
            count = 0;
            for i in 0..POSES {
                count += f(i);
            }
            best = best.min(start.elapsed().as_nanos() as f64 / POSES as f64);
        }
        (best, count as f64 / POSES as f64)
    }
    let report = |name: &str, (solve, n): (f64, f64), (fk, _): (f64, f64)| {
        println!(
            "{name:>8}: {solve:7.1} ns per all-branch solve ({n:.2} solutions), fk {fk:5.1} ns, ratio {:.1}",
            solve / fk
        );
    };
    {
        let plan = puma_plan(WRIST_TWO_AXES);
        let qs = configs::<6>();
        let targets: Vec<_> = qs.iter().map(Puma560::fk).collect();
        let solve = time(|i| {
            black_box(plan.solve(black_box(&targets[i]), None, None)).map_or(0, |s| s.len())
        });
        let fk = time(|i| black_box(Puma560::fk(black_box(&qs[i]))).translation.len());
        report("puma560", solve, fk);
    }
    {
        let plan = Plan::from_table(&Ur5::TABLE, six(Class::ThreeParallel)).unwrap();
        let qs = configs::<6>();
        let targets: Vec<_> = qs.iter().map(Ur5::fk).collect();
        let solve = time(|i| {
            black_box(plan.solve(black_box(&targets[i]), None, None)).map_or(0, |s| s.len())
        });
        let fk = time(|i| black_box(Ur5::fk(black_box(&qs[i]))).translation.len());
        report("ur5", solve, fk);
    }
    {
        let plan = Plan::from_table(&Jaco2::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap();
        let qs: Vec<[f64; 7]> = configs::<7>()
            .iter()
            .map(|q| std::array::from_fn(|j| q[j] * 2.0 + PI))
            .collect();
        let targets: Vec<_> = qs.iter().map(Jaco2::fk).collect();
        let solve = time(|i| {
            black_box(plan.solve(black_box(&targets[i]), Some(qs[i][2]), None))
                .map_or(0, |s| s.len())
        });
        let fk = time(|i| black_box(Jaco2::fk(black_box(&qs[i]))).translation.len());
        report("jaco2", solve, fk);
    }
    {
        let plan = Plan::from_table(&Iiwa14::TABLE, fixed(2, WRIST_TWO_AXES)).unwrap();
        let qs = configs::<7>();
        let targets: Vec<_> = qs.iter().map(Iiwa14::fk).collect();
        let solve = time(|i| {
            black_box(plan.solve(black_box(&targets[i]), Some(qs[i][2]), None))
                .map_or(0, |s| s.len())
        });
        let fk = time(|i| black_box(Iiwa14::fk(black_box(&qs[i]))).translation.len());
        report("iiwa14", solve, fk);
    }
}
