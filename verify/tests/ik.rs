//! Inverse kinematics of the JACO2 as properties over random in-limit configurations (issue 4,
//! "What it must show"): the pose error is the rotation angle; the closed form recovers the
//! configuration it was given and every branch it returns reaches the target, also on a table
//! with offsets, base and tool and at an exactly singular wrist; other theta3 values reach it
//! too or say why not; Algorithm 1 (`AnalyticIk::search`) is within tolerance for every cost
//! and rarely worse than a fine scan; Algorithm 2 (`solve_numeric`) converges from nearby seeds
//! on the generated arm and the generic chain, also with null-space objectives;
//! Levenberg-Marquardt (`solve_lm`) solves reachable poses from random seeds on the generated
//! arm, the generic chain and the Panda; bad targets are error values from every solver, never
//! a solution beyond tolerance.
//!
//! Case counts are modest by default (`cases`); `PROPTEST_CASES=2000 cargo test --release -p
//! verify --test ik` is a long run. The scenario tests (the home pose, specific error cases,
//! the paper's path) stay in `generated-kin/tests/ik.rs`.

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

use generated_kin::arms::{Jaco2, Panda};
use generated_kin::ik::{
    AnalyticIk, BranchPolicy, Cost, CostContext, IkError, IkSolution, LmOptions, NullSpace,
    NumericOptions, SINGULAR_WRIST, SearchCost, SearchOptions, angle_distance, solve_lm,
    solve_numeric, within_limits, wrap_angle,
};
use generated_kin::manipulability;
use generated_kin::pose_error::{pose_residuals, rotation_log};
use generated_kin::{ArmTable, Chain, Kinematics, Pose};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestRunner};
use verify::strategies::{cases, config_in_limits, config_inside_limits, unit_vector};

/// The smallest singular value of the arm's Jacobian without joint 3's column: the
/// conditioning of the closed form at a fixed theta3.
fn sigma_min_theta3_fixed(arm: &impl Kinematics<7>, q: &[f64; 7]) -> f64 {
    let j = arm.jacobian(q);
    nalgebra::SMatrix::<f64, 6, 6>::from_fn(|r, c| j[r][if c < 2 { c } else { c + 1 }])
        .singular_values()
        .min()
}

/// `s` reaches `target` within `max_m` and `max_rad` (recomputed by the generated `fk`) and lies
/// in the JACO2's limits; `label` starts the failure message.
fn reaches_in_limits(
    label: impl std::fmt::Display,
    s: &IkSolution<7>,
    target: &Pose<f64>,
    max_m: f64,
    max_rad: f64,
) -> Result<(), TestCaseError> {
    let (p, o) = pose_residuals(target, &Jaco2::fk(&s.q));
    prop_assert!(
        p <= max_m && o <= max_rad,
        "{label}: recomputed {p:e} m {o:e} rad for {s}"
    );
    prop_assert!(within_limits(&s.q, &Jaco2::TABLE.limits), "{label}: {s}");
    Ok(())
}

fn jaco2_config() -> impl Strategy<Value = [f64; 7]> {
    config_in_limits::<7>(Jaco2::TABLE.limits)
}

/// Runs `test` over `cases(default)` inputs from `strategy` with a plain [`TestRunner`] (for
/// properties that also keep a statistic across cases, which `proptest!` bodies cannot), and
/// panics with the shrunk counterexample on failure.
fn check<S: Strategy>(
    default: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    run(cases(default), RngSeed::Random, strategy, test);
}

/// [`check`] for a statistic too costly to run on enough cases by default to make a chance
/// failure negligible: the default run draws its `default` cases from a fixed seed (so it
/// cannot fail by chance, as the seeded loop it replaces could not), a long run
/// (`PROPTEST_CASES` set) draws fresh ones.
fn check_fixed_by_default<S: Strategy>(
    default: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let seed = match std::env::var_os("PROPTEST_CASES") {
        Some(_) => RngSeed::Random,
        None => RngSeed::Fixed(0x5EED_0003),
    };
    run(cases(default), seed, strategy, test);
}

fn run<S: Strategy>(
    cases: u32,
    rng_seed: RngSeed,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let mut runner = TestRunner::new(ProptestConfig {
        cases,
        rng_seed,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// The rotation by `angle` about the unit `axis` (Rodrigues).
fn axis_angle([x, y, z]: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

/// The JACO2's table with joint offsets, alpha7 = 0.4, d4 = 0.05, no limits, a base
/// rotated by 0.5 rad about y and translated, and a tool rotated by 0.5 rad about z and offset.
fn offset_table() -> ArmTable<7> {
    let mut table = Jaco2::TABLE;
    let offsets = [0.3, -0.7, 0.2, 1.1, -0.4, 0.9, 2.0];
    for (l, o) in table.links.iter_mut().zip(offsets) {
        l.theta = o;
    }
    table.links[6].alpha = 0.4;
    table.links[3].d = 0.05;
    table.limits = [None; 7];
    let (s, c) = 0.5f64.sin_cos();
    table.base = Pose {
        rotation: [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        translation: [0.1, -0.2, 0.3],
    };
    table.tool = Pose {
        rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.01, 0.02, 0.15],
    };
    table
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    /// `solve_all(fk(q), q3)` contains q (1e-9 rad modulo 2 pi) under the label `branch_of(q)`,
    /// and every branch it returns is in the limits, has theta3 = q3 and satisfies `fk = target`
    /// to 1e-10 m and 1e-10 rad, as reported and as recomputed by the generated `fk` and by the
    /// generic chain.
    #[test]
    fn analytic_ik_recovers_q_and_every_branch_reaches_the_target(q in jaco2_config()) {
        let ik = AnalyticIk::jaco2();
        let chain = Chain::new(&Jaco2::TABLE);
        let target = Jaco2::fk(&q);
        let sols = ik.solve_all(&target, q[2], None);
        prop_assert!(sols.is_ok(), "{:?}", sols.err());
        let Ok(sols) = sols else { unreachable!() };
        prop_assert!(!sols.is_empty() && sols.len() <= 8, "{} branches", sols.len());
        // 1e-9 rad, the figure, wherever the theta3-fixed problem is well conditioned;
        // where the 6x6 Jacobian without joint 3 has sigma_min < 1e-5 the closed form loses
        // digits like any solver (1e-14 / sigma_min; measured, release: every one of the 1e-5 of
        // configurations recovered only beyond 1e-9 had sigma_min < 2e-6, worst 5.7e-9 rad).
        let recovery = 1e-9f64.max(1e-14 / sigma_min_theta3_fixed(&Jaco2, &q));
        let mut found = false;
        for s in &sols {
            prop_assert!(within_limits(&s.q, &Jaco2::TABLE.limits), "{s}");
            prop_assert!(s.position_error_m <= 1e-10 && s.orientation_error_rad <= 1e-10, "{s}");
            let (p, o) = pose_residuals(&target, &Jaco2::fk(&s.q));
            prop_assert!(p <= 1e-10 && o <= 1e-10, "fk: {p:e} m {o:e} rad for {s}");
            let (p, o) = pose_residuals(&target, &chain.fk(&s.q));
            prop_assert!(p <= 1e-10 && o <= 1e-10, "chain: {p:e} m {o:e} rad for {s}");
            prop_assert!(wrap_angle(s.q[2] - q[2]).abs() < 1e-15, "theta3 {} vs {}", s.q[2], q[2]);
            let branch = s.branch;
            prop_assert!(branch.is_some(), "analytic solutions carry their branch: {s}");
            prop_assert_eq!(Some(ik.branch_of(&s.q)), branch);
            if angle_distance(&s.q, &q) < recovery {
                found = true;
                prop_assert_eq!(Some(ik.branch_of(&q)), branch);
            }
        }
        prop_assert!(found, "q = {q:?} not among {:?}", sols.as_slice());
        prop_assert!(sols.get(ik.branch_of(&q)).is_some(), "q's branch is not returned");
    }

    /// The pose error is zero at the target, and against the target rotated (in world
    /// coordinates) by `angle` about a unit `axis` it is `angle` (1e-9 rad), the rotation's
    /// logarithm being `angle * axis` (1e-8).
    #[test]
    fn pose_error_is_zero_at_the_target_and_the_rotation_angle_elsewhere(
        q in jaco2_config(),
        axis in unit_vector(),
        angle in 0.0..PI,
    ) {
        let p = Jaco2::fk(&q);
        let (ep, eo) = pose_residuals(&p, &p);
        prop_assert!(ep == 0.0 && eo < 1e-15, "{ep:e} m {eo:e} rad");
        let r = axis_angle(axis, angle);
        let rotated = Pose {
            rotation: std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| r[i][k] * p.rotation[k][j]).sum())
            }),
            translation: p.translation,
        };
        let (_, eo) = pose_residuals(&rotated, &p);
        prop_assert!((eo - angle).abs() < 1e-9, "{eo} vs {angle}");
        let w = rotation_log(&r);
        for k in 0..3 {
            prop_assert!((w[k] - axis[k] * angle).abs() < 1e-8, "log {w:?} vs {axis:?} x {angle}");
        }
    }

    /// On a JACO2-like table with joint offsets, another alpha7, another d4, a translated and
    /// rotated base and a tool with an offset (no limits), the closed form follows: 4 or 8
    /// branches at q's theta3 (the other elbow root changes whether the shoulder reaches), q
    /// among them (1e-9 rad, or `1e-13 / sigma_min` where the theta3-fixed problem is
    /// ill-conditioned, as for the JACO2: a 10,000-case run found q = `[0, 0.266, -2.239, -1.100,
    /// 0, 0, 0]`, two elbow roots 6e-5 rad apart, recovered to 1.3e-9 rad), each reaching the
    /// target by the generic chain (1e-10 m and rad).
    #[test]
    fn analytic_ik_handles_offsets_base_and_tool_transforms_in_general(
        q in proptest::array::uniform7(-PI..PI),
    ) {
        let table = offset_table();
        let chain = Chain::new(&table);
        let ik = AnalyticIk::new(chain.clone(), &table);
        prop_assert!(ik.is_ok(), "structure: {:?}", ik.err());
        let Ok(ik) = ik else { unreachable!() };
        let target = chain.fk(&q);
        let sols = ik.solve_all(&target, q[2], None);
        prop_assert!(sols.is_ok(), "{:?}", sols.err());
        let Ok(sols) = sols else { unreachable!() };
        prop_assert!(sols.len() == 4 || sols.len() == 8, "{} branches", sols.len());
        // Since the solve runs on the subproblem plan, 1e-13 / sigma_min: at q = [0, 0, 0,
        // 1.483, 0, 2.242, 0] (sigma_min 4.0e-6) the nearest branch is 5.7e-9 rad from q, joint
        // error x sigma_min = 2.3e-14, reaching the pose to 3.6e-12 rad.
        let recovery = 1e-9f64.max(1e-13 / sigma_min_theta3_fixed(&chain, &q));
        prop_assert!(sols.iter().any(|s| angle_distance(&s.q, &q) < recovery), "q = {q:?} not among {:?}", sols.as_slice());
        for s in &sols {
            let (p, o) = pose_residuals(&target, &chain.fk(&s.q));
            prop_assert!(p <= 1e-10 && o <= 1e-10, "{p:e} m {o:e} rad for {s}");
        }
    }

    /// With the wrist exactly singular (`q6 = pi`, within the limits [65, 295] deg: only
    /// `q5 + q7` is defined) and q as the reference, every branch of `solve_all` still reaches
    /// the target (1e-10 m and rad), and q itself (the reference's q5) is among the branches
    /// (1e-7 rad) wherever the closed form can tell that
    /// the wrist is singular: the branch of q's joints 1-4 comes back with errors `e` (summed
    /// over joints 1-4, modulo 2 pi), which tilt the computed axis 7 by up to `e`, so the
    /// computed `|s6| <= e`; where `e <= SINGULAR_WRIST / 2` (half, for rounding) the wrist
    /// counts as singular and the reference's theta5 must be kept. Where the theta3-fixed
    /// problem is ill-conditioned (two shoulder roots nearly meet) `e` is larger (measured,
    /// release: 10-17 of 20,000 cases in three runs, `e` from 1.1e-11 to 6e-9 rad), and the
    /// closed form cannot tell the singular wrist from rounding noise.
    ///
    /// Found by this property, with the threshold at 1e-12: theta5 taken from `atan2` of
    /// rounding noise, every branch still reaching the target but q5 and q7 1.5 rad from the
    /// reference's (189 of 20,000; 7 at 1e-11, none at 2e-11 where `e` allows the test); see
    /// docs/ik.md.
    #[test]
    fn analytic_ik_at_a_singular_wrist_reaches_and_keeps_the_reference_q5(mut q in jaco2_config()) {
        q[5] = PI;
        let target = Jaco2::fk(&q);
        let sols = AnalyticIk::jaco2().solve_all(&target, q[2], Some(&q));
        let sols = sols.map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        for s in &sols {
            let (p, o) = pose_residuals(&target, &Jaco2::fk(&s.q));
            prop_assert!(p <= 1e-10 && o <= 1e-10, "{p:e} m {o:e} rad for {s}");
        }
        let arm_error = |s: &[f64; 7]| (0..4).map(|i| wrap_angle(s[i] - q[i]).abs()).sum::<f64>();
        let nearest = sols.iter().min_by(|a, b| arm_error(&a.q).total_cmp(&arm_error(&b.q)));
        let nearest = nearest.ok_or_else(|| TestCaseError::fail("no branch"))?;
        if arm_error(&nearest.q) <= SINGULAR_WRIST / 2.0 {
            prop_assert!(angle_distance(&nearest.q, &q) < 1e-7, "q = {q:?} not among {:?}", sols.as_slice());
        }
    }

    /// Algorithm 1 with each of the four costs, from q or from nowhere: every `Ok` is within the
    /// tolerance (reported and recomputed), in the limits, labelled with its branch; every
    /// failure is `NoSolutionInLimits` or `Unreachable` with a closest candidate. It must
    /// succeed from q, and from nowhere unless q has two joints or more within 1e-5 of a limit:
    /// the feasible theta3 set can be far narrower than the grid (about 0.01 rad where a
    /// 10-sample layer is 0.63 rad apart), down to a point where several joints sit on their
    /// limits. The search shrinks around the least infeasible sample, then polishes each
    /// branch's closest candidate with Algorithm 2; measured, release, 400,000 cases of
    /// `config_in_limits` (half from nowhere): 3 misses, each with joints 2, 4 and 6 within
    /// 1e-6 of a limit (15 in another 400,000 without the polishing, 61 in 40,000 without the
    /// shrinking).
    #[test]
    fn search_finds_solutions_within_tolerance_for_every_cost(
        q in jaco2_config(),
        cost in prop_oneof![
            Just(Cost::default()),
            Just(Cost::Manipulability(manipulability::Cost::InverseDet)),
            Just(Cost::Manipulability(manipulability::Cost::InverseSigmaMinSq)),
            Just(Cost::Manipulability(manipulability::Cost::InverseConditionNumber)),
        ],
        from_q in any::<bool>(),
    ) {
        let ik = AnalyticIk::jaco2();
        let options = SearchOptions::default();
        let target = Jaco2::fk(&q);
        let previous = from_q.then_some(q);
        match ik.search(&target, previous.as_ref(), &cost, &options) {
            Ok(s) => {
                prop_assert!(s.within(&options.tolerance), "{s}");
                let t = options.tolerance;
                reaches_in_limits("", &s, &target, t.position_m, t.orientation_rad)?;
                prop_assert!(s.iterations >= 10 && s.branch.is_some(), "{s}");
            }
            Err(e) => {
                prop_assert!(!from_q && joints_near_limits(&q, 1e-5) >= 2, "{cost:?}: {e:?}");
                prop_assert!(
                    matches!(e, IkError::NoSolutionInLimits { closest: Some(_) }),
                    "{cost:?}: {e:?}"
                );
            }
        }
    }

    /// Algorithm 1 with the motion cost from the true configuration returns it (1e-4 rad: the
    /// search stops at epsilon in theta3) on its own branch.
    #[test]
    fn search_with_motion_cost_from_the_true_configuration_returns_it(q in jaco2_config()) {
        let ik = AnalyticIk::jaco2();
        let target = Jaco2::fk(&q);
        let s = ik.search(&target, Some(&q), &Cost::default(), &SearchOptions::default());
        prop_assert!(s.is_ok(), "{:?}", s.err());
        let Ok(s) = s else { unreachable!() };
        prop_assert!(angle_distance(&s.q, &q) < 1e-4, "{s} vs {q:?}");
        prop_assert_eq!(s.branch, Some(ik.branch_of(&q)));
    }

}

/// Seeds of Algorithm 2 are drawn within this distance (rad, per joint) of the solution.
const SEED_RADIUS: f64 = 0.1;

/// The smallest distance of a limited joint from one of its limits.
fn joints_near_limits(q: &[f64; 7], within: f64) -> usize {
    Jaco2::TABLE
        .limits
        .iter()
        .zip(q)
        .filter(|(l, x)| l.is_some_and(|l| (**x - l.lower).min(l.upper - **x) < within))
        .count()
}

/// Algorithm 2 from a seed within 0.1 rad of the solution, kept in the limits, on the generated
/// arm and on the generic chain: every `Ok` is within tolerance (reported, and recomputed to
/// 1e-9), in the limits, with the free joints within pi of the seed; every failure is
/// `NotConverged` with a closest candidate in the limits. And over the uniform half of the
/// cases at least 97 % converge (as before). A statistic, not a per-case assertion: a local
/// method that clamps at the limits may stall when the solution is near one, the pseudo-inverse
/// step pushing into it (measured, release, 50,000 uniform in-limit configurations: 99
/// failures, all but rare ones within 0.042 rad of a limit). The other half comes from
/// `config_in_limits` (a joint within 1e-6 of a limit in 58 % of them; 915 of 5,000 fail)
/// and is checked per case only.
#[test]
fn algorithm2_converges_from_nearby_seeds_for_generated_and_generic_arms() {
    let chain = Chain::new(&Jaco2::TABLE);
    let options = NumericOptions::default();
    let (uniform, converged) = (Cell::new(0u32), Cell::new(0u32));
    let q = prop_oneof![
        config_inside_limits::<7>(Jaco2::TABLE.limits, 0.0).prop_map(|q| (true, q)),
        jaco2_config().prop_map(|q| (false, q)),
    ];
    let delta = proptest::array::uniform7(-SEED_RADIUS..=SEED_RADIUS);
    check(128, (q, delta), |((is_uniform, q), delta)| {
        let target = Jaco2::fk(&q);
        let seed: [f64; 7] = std::array::from_fn(|i| match Jaco2::TABLE.limits[i] {
            Some(l) => (q[i] + delta[i]).clamp(l.lower, l.upper),
            None => q[i] + delta[i],
        });
        let mut both = true;
        for (arm, r) in [
            ("generated", solve_numeric(&Jaco2, &target, &seed, &options)),
            ("chain", solve_numeric(&chain, &target, &seed, &options)),
        ] {
            match r {
                Ok(s) => {
                    prop_assert!(s.within(&options.tolerance), "{arm}: {s}");
                    reaches_in_limits(arm, &s, &target, 1e-9, 1e-9)?;
                    for i in [0, 2, 4, 6] {
                        prop_assert!((s.q[i] - seed[i]).abs() <= PI, "{arm}: joint {i} of {s}");
                    }
                }
                Err(e) => {
                    both = false;
                    prop_assert!(matches!(e, IkError::NotConverged { .. }), "{arm}: {e:?}");
                    prop_assert!(
                        e.closest()
                            .is_some_and(|c| within_limits(&c.q, &Jaco2::TABLE.limits)),
                        "{arm}: {e:?}"
                    );
                }
            }
        }
        if is_uniform {
            uniform.set(uniform.get() + 1);
            converged.set(converged.get() + u32::from(both));
        }
        Ok(())
    });
    let (uniform, converged) = (uniform.get(), converged.get());
    assert!(
        100 * converged >= 97 * uniform,
        "Algorithm 2 converged on {converged} of {uniform} uniform cases"
    );
}

/// Levenberg-Marquardt from a random in-limit seed (uniform over the limits), for the pose of a
/// random in-limit configuration (`config_in_limits`: a joint within 1e-6 of a limit in 58 % of
/// them), on the generated arm and on the generic chain. Every `Ok` is within tolerance
/// (recomputed to 1e-9) and in the limits, every failure is `NotConverged` with a closest
/// candidate; and on each arm at least 99 % of the cases succeed, the figure. A
/// statistic, not a per-case assertion: single failures are legitimate for a local method from
/// a random seed (measured, release, generated arm: 2 in 50,000 of these targets, 0 in 50,000
/// uniform ones), so asserting each case would make long runs fail by chance. Before LM locked
/// joints pushing against a limit, 136 of 5,000 of these targets failed, so the targets were
/// drawn uniformly.
#[test]
fn levenberg_marquardt_from_random_seeds_solves_reachable_poses() {
    let chain = Chain::new(&Jaco2::TABLE);
    let options = LmOptions::default();
    let failures = RefCell::new(Vec::new());
    let total = Cell::new(0u32);
    let targets = config_in_limits::<7>(Jaco2::TABLE.limits);
    let seeds = config_inside_limits::<7>(Jaco2::TABLE.limits, 0.0);
    check(128, (targets, seeds), |(q, seed)| {
        total.set(total.get() + 1);
        let target = Jaco2::fk(&q);
        for (arm, r) in [
            ("generated", solve_lm(&Jaco2, &target, &seed, &options)),
            ("chain", solve_lm(&chain, &target, &seed, &options)),
        ] {
            match r {
                Ok(s) => {
                    reaches_in_limits(arm, &s, &target, 1e-9, 1e-9)?;
                }
                Err(e) => {
                    prop_assert!(
                        matches!(
                            e,
                            IkError::NotConverged {
                                closest: Some(_),
                                ..
                            }
                        ),
                        "{arm}: {e:?}"
                    );
                    failures.borrow_mut().push((arm, q, seed));
                }
            }
        }
        Ok(())
    });
    let (failures, total) = (failures.into_inner(), total.get() as usize);
    for arm in ["generated", "chain"] {
        let n = failures.iter().filter(|f| f.0 == arm).count();
        assert!(
            100 * n <= total,
            "LM ({arm}) failed on {n} of {total} reachable poses (arm, target q, seed): {failures:?}"
        );
    }
}

/// Levenberg-Marquardt on the Panda (a modified-D-H arm, through the same trait) from a fixed
/// seed, for the pose of a random in-limit configuration: every `Ok` reaches the target (1e-9 m
/// and rad, by the Panda's `fk`), every failure is `NotConverged`, and at least 98 % succeed
/// (measured, release: 19,998 of 20,000; 1,993 of 2,000 before LM locked joints at limits).
#[test]
fn levenberg_marquardt_solves_the_panda() {
    let seed = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
    let (ok, total) = (Cell::new(0u32), Cell::new(0u32));
    check(
        64,
        config_inside_limits::<7>(Panda::TABLE.limits, 0.0),
        |q| {
            total.set(total.get() + 1);
            let target = Panda::fk(&q);
            match solve_lm(&Panda, &target, &seed, &LmOptions::default()) {
                Ok(s) => {
                    let (p, o) = pose_residuals(&target, &Panda::fk(&s.q));
                    prop_assert!(p <= 1e-9 && o <= 1e-9, "{p:e} m {o:e} rad for {s}");
                    ok.set(ok.get() + 1);
                }
                Err(e) => prop_assert!(matches!(e, IkError::NotConverged { .. }), "{e:?}"),
            }
            Ok(())
        },
    );
    let (ok, total) = (ok.get(), total.get());
    println!("LM on the Panda: {ok}/{total}");
    assert!(100 * ok >= 98 * total, "LM on the Panda: {ok} of {total}");
}

/// A joint-limit objective: the squared distances of the limited joints from the middle of
/// their ranges, relative to the ranges.
fn limit_cost(q: &[f64; 7]) -> f64 {
    Jaco2::TABLE
        .limits
        .iter()
        .zip(q)
        .filter_map(|(l, &x)| {
            l.map(|l| ((x - 0.5 * (l.lower + l.upper)) / (l.upper - l.lower)).powi(2))
        })
        .sum()
}

/// Yoshikawa's manipulability `sqrt(det(J J^T))`.
fn manipulability(q: &[f64; 7]) -> f64 {
    let j = Jaco2::jacobian(q);
    let m = nalgebra::SMatrix::<f64, 6, 7>::from_fn(|r, c| j[r][c]);
    (m * m.transpose()).determinant().max(0.0).sqrt()
}

/// Algorithm 2 with a null-space objective (joint limits or manipulability, gain 0.1, 200
/// iterations) from a seed within 0.05 rad of a uniform in-limit configuration keeps the task:
/// every `Ok` reaches the target (recomputed to 1e-9) and is in the limits, every failure is
/// `NotConverged`; and for each objective at least 90 % converge (the 45 of 50 of the seeded
/// loop this replaces). Whether the objective improved on the plain solution is not asserted
/// (a local method from one seed), only counted.
#[test]
fn algorithm2_null_space_objectives_keep_the_task() {
    let objectives = [
        NullSpace::JointLimits { gain: 0.1 },
        NullSpace::Manipulability {
            gain: 0.1,
            step: 1e-6,
        },
    ];
    let counts = RefCell::new([[0u32; 3]; 2]); // per objective: cases, converged, improved
    let delta = proptest::array::uniform7(-0.05..=0.05f64);
    check(
        64,
        (
            config_inside_limits::<7>(Jaco2::TABLE.limits, 0.0),
            delta,
            0..2usize,
        ),
        |(q, delta, which)| {
            let null_space = objectives[which];
            let options = NumericOptions {
                null_space,
                max_iterations: 200,
                ..NumericOptions::default()
            };
            let target = Jaco2::fk(&q);
            let seed: [f64; 7] = std::array::from_fn(|i| q[i] + delta[i]);
            counts.borrow_mut()[which][0] += 1;
            match solve_numeric(&Jaco2, &target, &seed, &options) {
                Ok(s) => {
                    reaches_in_limits(format!("{null_space:?}"), &s, &target, 1e-9, 1e-9)?;
                    counts.borrow_mut()[which][1] += 1;
                    let plain = solve_numeric(&Jaco2, &target, &seed, &NumericOptions::default());
                    if let Ok(plain) = plain {
                        let better = match null_space {
                            NullSpace::JointLimits { .. } => {
                                limit_cost(&s.q) <= limit_cost(&plain.q)
                            }
                            _ => manipulability(&s.q) >= manipulability(&plain.q),
                        };
                        counts.borrow_mut()[which][2] += u32::from(better);
                    }
                }
                Err(e) => prop_assert!(
                    matches!(e, IkError::NotConverged { .. }),
                    "{null_space:?}: {e:?}"
                ),
            }
            Ok(())
        },
    );
    for (null_space, [n, ok, improved]) in objectives.iter().zip(counts.into_inner()) {
        println!(
            "algorithm 2 with {null_space:?}: {ok}/{n} converged, objective improved on {improved}"
        );
        assert!(10 * ok >= 9 * n, "{null_space:?}: {ok} of {n} converged");
    }
}

/// Algorithm 1 (every branch) with each singularity cost, from nowhere, for the pose of a
/// uniform in-limit configuration, against a scan of 720 theta3 values over every branch: it
/// succeeds, and it is worse than the scan (by more than 1e-6 relative) on at most 15 % of the
/// poses (the 3 of 20 per cost of the seeded loop this replaces). Greedy: it may miss a narrow
/// basin now and then, not often (measured, release: 44 of 600). 720 analytic solves a case
/// make a case about 0.75 s in debug, too slow for enough cases to keep a 7 % rate below
/// 15 % by chance alone: so the default 16 cases come from a fixed seed.
#[test]
fn search_minimises_the_singularity_costs_against_a_fine_scan() {
    let ik = AnalyticIk::jaco2();
    let options = SearchOptions {
        branch: BranchPolicy::All,
        ..SearchOptions::default()
    };
    let ctx = CostContext {
        kinematics: &Jaco2,
        previous: None,
        limits: &Jaco2::TABLE.limits,
    };
    let (worse, total) = (Cell::new(0u32), Cell::new(0u32));
    let cost = prop_oneof![
        Just(Cost::Manipulability(manipulability::Cost::InverseDet)),
        Just(Cost::Manipulability(
            manipulability::Cost::InverseSigmaMinSq
        )),
        Just(Cost::Manipulability(
            manipulability::Cost::InverseConditionNumber
        )),
    ];
    check_fixed_by_default(
        16,
        (config_inside_limits::<7>(Jaco2::TABLE.limits, 0.0), cost),
        |(q, cost)| {
            total.set(total.get() + 1);
            let target = Jaco2::fk(&q);
            let s = ik.search(&target, None, &cost, &options);
            prop_assert!(s.is_ok(), "{cost:?}: {:?}", s.err());
            let Ok(s) = s else { unreachable!() };
            let found = cost.cost(&ctx, &s.q);
            let mut scan = f64::INFINITY;
            for k in 0..720 {
                let t = -PI + std::f64::consts::TAU * f64::from(k) / 720.0;
                if let Ok(sols) = ik.solve_all(&target, t, None) {
                    for x in &sols {
                        scan = scan.min(cost.cost(&ctx, &x.q));
                    }
                }
            }
            // Relative to |scan|: the inverse condition number's cost is negative.
            if found > scan + 1e-6 * scan.abs() {
                worse.set(worse.get() + 1);
            }
            Ok(())
        },
    );
    let (worse, total) = (worse.get(), total.get());
    println!("greedy worse than a 720-point scan on {worse}/{total} poses");
    assert!(
        100 * worse <= 15 * total,
        "greedy worse than a 720-point scan on {worse} of {total} poses"
    );
}

/// `solve_all` at a random theta3 (not the configuration's) either reaches the target with every
/// branch (1e-10 m and rad, in the limits, theta3 as asked, free joints within pi of the
/// reference), or says why not: `Unreachable` with a closest candidate that misses, or
/// `NoSolutionInLimits` with one that reaches but is outside the limits. At least a fifth of
/// the cases must be solvable, so the property is not vacuous (about half are).
#[test]
fn analytic_ik_with_other_theta3_values_reaches_the_target_or_says_why_not() {
    let ik = AnalyticIk::jaco2();
    let (ok, total) = (Cell::new(0u32), Cell::new(0u32));
    check(128, (jaco2_config(), -PI..PI), |(q, theta3)| {
        total.set(total.get() + 1);
        let target = Jaco2::fk(&q);
        match ik.solve_all(&target, theta3, Some(&q)) {
            Ok(sols) => {
                ok.set(ok.get() + 1);
                for s in &sols {
                    reaches_in_limits("", s, &target, 1e-10, 1e-10)?;
                    prop_assert!(wrap_angle(s.q[2] - theta3).abs() < 1e-12, "{s}");
                    for i in [0, 2, 4, 6] {
                        prop_assert!((s.q[i] - q[i]).abs() <= PI + 1e-12, "joint {i} of {s}");
                    }
                }
            }
            Err(IkError::Unreachable { closest }) => {
                prop_assert!(closest.is_some(), "no closest candidate");
                let Some(c) = closest else { unreachable!() };
                prop_assert!(
                    c.position_error_m > 0.0 || c.orientation_error_rad > 0.0,
                    "{c}"
                );
            }
            Err(IkError::NoSolutionInLimits { closest }) => {
                prop_assert!(closest.is_some(), "no closest candidate");
                let Some(c) = closest else { unreachable!() };
                prop_assert!(!within_limits(&c.q, &Jaco2::TABLE.limits), "{c}");
                let (p, o) = pose_residuals(&target, &Jaco2::fk(&c.q));
                prop_assert!(p < 1e-9 && o < 1e-9, "out-of-limit candidate misses: {c}");
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
        Ok(())
    });
    let (ok, total) = (ok.get(), total.get());
    assert!(
        5 * ok >= total,
        "only {ok} of {total} random theta3 values solvable"
    );
}

/// How a good target is spoiled.
#[derive(Debug, Clone)]
enum Spoil {
    /// Entry `entry` (row-major order of `Pose::to_row_major`) set to NaN or +-infinity.
    NonFinite { entry: usize, value: f64 },
    /// Row `row` of the rotation scaled by `1 + by` (`|by| >= 1e-5`).
    ScaledRow { row: usize, by: f64 },
    /// `by` times row `from` added to row `row` (`|by| >= 1e-5`).
    Sheared { row: usize, from: usize, by: f64 },
    /// Row `row` negated: a reflection.
    Mirrored { row: usize },
    /// The position moved to `distance` from the shoulder (beyond the reach of about 1 m).
    Far { direction: [f64; 3], distance: f64 },
}

fn spoil() -> impl Strategy<Value = Spoil> {
    let magnitude = (1e-5..0.5f64, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m });
    prop_oneof![
        (
            0..12usize,
            prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
        )
            .prop_map(|(entry, value)| Spoil::NonFinite { entry, value }),
        (0..3usize, magnitude.clone()).prop_map(|(row, by)| Spoil::ScaledRow { row, by }),
        (0..3usize, 1..3usize, magnitude).prop_map(|(row, k, by)| Spoil::Sheared {
            row,
            from: (row + k) % 3,
            by
        }),
        (0..3usize).prop_map(|row| Spoil::Mirrored { row }),
        (unit_vector(), 1.5..10.0f64).prop_map(|(direction, distance)| Spoil::Far {
            direction,
            distance
        }),
    ]
}

fn apply(spoil: &Spoil, good: &Pose<f64>) -> Pose<f64> {
    let mut t = *good;
    match *spoil {
        Spoil::NonFinite { entry, value } if entry < 9 => t.rotation[entry / 3][entry % 3] = value,
        Spoil::NonFinite { entry, value } => t.translation[entry - 9] = value,
        Spoil::ScaledRow { row, by } => t.rotation[row] = t.rotation[row].map(|x| x * (1.0 + by)),
        Spoil::Sheared { row, from, by } => {
            for c in 0..3 {
                t.rotation[row][c] += by * good.rotation[from][c];
            }
        }
        Spoil::Mirrored { row } => t.rotation[row] = t.rotation[row].map(|x| -x),
        Spoil::Far {
            direction,
            distance,
        } => {
            // From the shoulder, 0.2755 m above the base.
            t.translation = [
                distance * direction[0],
                distance * direction[1],
                0.2755 + distance * direction[2],
            ];
        }
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// A target with a NaN or infinite entry, a rotation that is not one (scaled, sheared,
    /// mirrored rows), or a position out of reach gives the matching error value from all four
    /// solvers, never an `Ok` (which would be a solution beyond tolerance); errors that carry a
    /// closest candidate carry one that misses the target.
    #[test]
    fn bad_targets_are_error_values_from_every_solver(
        q in jaco2_config(),
        spoil in spoil(),
        theta3 in -PI..PI,
    ) {
        let ik = AnalyticIk::jaco2();
        let target = apply(&spoil, &Jaco2::fk(&q));
        let lm = LmOptions { max_restarts: 3, ..LmOptions::default() };
        let results = [
            ("solve_all", ik.solve_all(&target, theta3, None).map(|s| format!("{:?}", s.as_slice()))),
            ("search", ik.search(&target, Some(&q), &Cost::default(), &SearchOptions::default())
                .map(|s| s.to_string())),
            ("solve_numeric", solve_numeric(&Jaco2, &target, &q, &NumericOptions::default())
                .map(|s| s.to_string())),
            ("solve_lm", solve_lm(&Jaco2, &target, &q, &lm).map(|s| s.to_string())),
        ];
        for (solver, r) in results {
            prop_assert!(r.is_err(), "{solver} solved {spoil:?}: {:?}", r.ok());
            let Err(e) = r else { unreachable!() };
            prop_assert!(!e.to_string().is_empty());
            let fits = match spoil {
                Spoil::NonFinite { entry, .. } => {
                    matches!(e, IkError::NonFiniteTarget { entry: x, .. } if x == entry)
                }
                Spoil::ScaledRow { .. } | Spoil::Sheared { .. } | Spoil::Mirrored { .. } => {
                    matches!(e, IkError::NotARotation { error, tolerance } if error > tolerance)
                }
                Spoil::Far { .. } => matches!(
                    e,
                    IkError::Unreachable { closest: Some(_) }
                        | IkError::NotConverged { closest: Some(_), .. }
                ),
            };
            prop_assert!(fits, "{solver} on {spoil:?}: {e:?}");
            if let Some(c) = e.closest() {
                let (p, _) = pose_residuals(&target, &Jaco2::fk(&c.q));
                prop_assert!(p > 0.4, "{solver}: a closest candidate {p} m from a far target");
            }
        }
    }
}

/// At `q6 = pi` with the two shoulder roots 0.028 rad apart, joints 1-4 come back with errors of
/// 1.1e-11 rad and the computed `|s6|` is 1.06e-11: below `SINGULAR_WRIST` (2e-11) the closed
/// form keeps the reference's q5; with the threshold at 1e-11 q5 came back 1.54 rad away. The
/// case sits at the edge of the rounding noise, so which side it falls on depends on rounding:
/// with FMA (`-C target-cpu=native`) joints 1-4 come back 2.1e-11 rad off and `|s6|` is just
/// above the threshold (there the property exempts it), so the test is for unfused builds.
#[cfg(not(target_feature = "fma"))]
#[test]
fn singular_wrist_beside_a_near_double_shoulder_root_keeps_q5() {
    let q = [
        0.0,
        5.427973973702365,
        0.0,
        0.8148028075832912,
        0.0,
        PI,
        0.0,
    ];
    let target = Jaco2::fk(&q);
    let sols = AnalyticIk::jaco2()
        .solve_all(&target, q[2], Some(&q))
        .expect("reachable");
    assert!(
        sols.iter().any(|s| angle_distance(&s.q, &q) < 1e-7),
        "q = {q:?} not among {:?}",
        sols.as_slice()
    );
}
