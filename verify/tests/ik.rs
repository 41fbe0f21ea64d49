//! Inverse kinematics of the JACO2 as properties over random in-limit configurations (issue 4,
//! "What it must show"): the closed form recovers the configuration it was given and every
//! branch it returns reaches the target; other theta3 values reach it too or say why not;
//! Algorithm 1 (`AnalyticIk::search`) is within tolerance for every cost; Algorithm 2
//! (`solve_numeric`) converges from nearby seeds on the generated arm and the generic chain;
//! Levenberg-Marquardt (`solve_lm`) solves reachable poses from random seeds; bad targets are
//! error values from every solver, never a solution beyond tolerance.
//!
//! Case counts are modest by default (`cases`); `PROPTEST_CASES=5000 cargo test --release -p
//! verify --test ik` is a long run. The scenario tests (the home pose, specific error cases,
//! the paper's path) stay in `generated-kin/tests/ik.rs`.

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

use generated_kin::arms::Jaco2;
use generated_kin::ik::{
    AnalyticIk, Cost, IkError, LmOptions, NumericOptions, SearchOptions, solve_lm, solve_numeric,
    wrap_angle,
};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{Chain, Kinematics, Pose};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use verify::strategies::{cases, config_in_limits, config_inside_limits, unit_vector};

/// Largest joint difference modulo 2 pi.
fn angle_distance(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(x - y).abs())
        .fold(0.0, f64::max)
}

fn in_limits(q: &[f64; 7]) -> bool {
    Jaco2::TABLE
        .limits
        .iter()
        .zip(q)
        .all(|(l, &x)| l.is_none_or(|l| l.contains(x)))
}

fn residuals(q: &[f64; 7], target: &Pose<f64>) -> (f64, f64) {
    pose_residuals(target, &Jaco2::fk(q))
}

/// The smallest singular value of the JACO2's Jacobian without joint 3's column: the
/// conditioning of the closed form at a fixed theta3.
fn sigma_min_theta3_fixed(q: &[f64; 7]) -> f64 {
    let j = Jaco2::jacobian(q);
    nalgebra::SMatrix::<f64, 6, 6>::from_fn(|r, c| j[r][if c < 2 { c } else { c + 1 }])
        .singular_values()
        .min()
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
    let mut runner = TestRunner::new(ProptestConfig {
        cases: cases(default),
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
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
        let recovery = 1e-9f64.max(1e-14 / sigma_min_theta3_fixed(&q));
        let mut found = false;
        for s in &sols {
            prop_assert!(in_limits(&s.q), "{s}");
            prop_assert!(s.position_error_m <= 1e-10 && s.orientation_error_rad <= 1e-10, "{s}");
            let (p, o) = residuals(&s.q, &target);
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

    /// Algorithm 1 with each of the four costs, from q or from nowhere: every `Ok` is within the
    /// tolerance (reported and recomputed), in the limits, labelled with its branch; every
    /// failure is `NoSolutionInLimits` or `Unreachable` with a closest candidate. It must
    /// succeed from q, and from nowhere unless q has a joint within 1e-5 of a limit: there the
    /// feasible theta3 set can be far narrower than the grid (about 0.01 rad where a 10-sample
    /// layer is 0.63 rad apart, down to a point with several joints exactly on their limits).
    /// The search then shrinks around the least infeasible sample; measured, release, 40,000
    /// cases of `config_in_limits` each: 1 and 3 misses in two runs (61 before that step), all
    /// without a previous configuration and with a joint within 1e-6 of a limit.
    #[test]
    fn search_finds_solutions_within_tolerance_for_every_cost(
        q in jaco2_config(),
        cost in prop_oneof![
            Just(Cost::default()),
            Just(Cost::InverseManipulability),
            Just(Cost::InverseSigmaMinSquared),
            Just(Cost::InverseConditionNumber),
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
                let (p, o) = residuals(&s.q, &target);
                prop_assert!(p <= options.tolerance.position_m && o <= options.tolerance.orientation_rad,
                    "recomputed {p:e} m {o:e} rad for {s}");
                prop_assert!(in_limits(&s.q), "{s}");
                prop_assert!(s.iterations >= 10 && s.branch.is_some(), "{s}");
            }
            Err(e) => {
                prop_assert!(!from_q && margin_to_limits(&q) < 1e-5, "{cost:?}: {e:?}");
                prop_assert!(
                    matches!(e, IkError::NoSolutionInLimits { closest: Some(_) } | IkError::Unreachable { closest: Some(_) }),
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
fn margin_to_limits(q: &[f64; 7]) -> f64 {
    Jaco2::TABLE
        .limits
        .iter()
        .zip(q)
        .filter_map(|(l, &x)| l.map(|l| (x - l.lower).min(l.upper - x)))
        .fold(f64::INFINITY, f64::min)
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
                    let (p, o) = residuals(&s.q, &target);
                    prop_assert!(
                        p <= 1e-9 && o <= 1e-9,
                        "{arm}: recomputed {p:e} m {o:e} rad"
                    );
                    prop_assert!(in_limits(&s.q), "{arm}: {s}");
                    for i in [0, 2, 4, 6] {
                        prop_assert!((s.q[i] - seed[i]).abs() <= PI, "{arm}: joint {i} of {s}");
                    }
                }
                Err(e) => {
                    both = false;
                    prop_assert!(matches!(e, IkError::NotConverged { .. }), "{arm}: {e:?}");
                    prop_assert!(e.closest().is_some_and(|c| in_limits(&c.q)), "{arm}: {e:?}");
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

/// Levenberg-Marquardt from a random in-limit seed, for the pose of a random in-limit
/// configuration (both uniform over the limits). Every `Ok` is within tolerance (recomputed
/// to 1e-9) and in the limits, every failure is `NotConverged` with a closest candidate; and at
/// least 99 % of the cases succeed, the figure. A statistic, not a per-case assertion:
/// single failures are legitimate for a local method from a random seed (measured, release:
/// 3 in 50,000 cases), so asserting each case would make long runs fail by chance. Targets
/// from `config_in_limits` (a joint within 1e-6 of a limit in 58 % of them) fail more often,
/// 120 in 5,000, mostly those at a limit: so both are drawn uniformly here, as before.
#[test]
fn levenberg_marquardt_from_random_seeds_solves_reachable_poses() {
    let uniform = || config_inside_limits::<7>(Jaco2::TABLE.limits, 0.0);
    let options = LmOptions::default();
    let failures = RefCell::new(Vec::new());
    let total = Cell::new(0u32);
    check(128, (uniform(), uniform()), |(q, seed)| {
        total.set(total.get() + 1);
        let target = Jaco2::fk(&q);
        match solve_lm(&Jaco2, &target, &seed, &options) {
            Ok(s) => {
                let (p, o) = residuals(&s.q, &target);
                prop_assert!(
                    p <= 1e-9 && o <= 1e-9,
                    "recomputed {p:e} m {o:e} rad for {s}"
                );
                prop_assert!(in_limits(&s.q), "{s}");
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
                    "{e:?}"
                );
                failures.borrow_mut().push((q, seed));
            }
        }
        Ok(())
    });
    let (failures, total) = (failures.into_inner(), total.get());
    assert!(
        100 * failures.len() <= total as usize,
        "LM failed on {} of {total} reachable poses (target q, seed): {failures:?}",
        failures.len()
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
                    let (p, o) = residuals(&s.q, &target);
                    prop_assert!(p <= 1e-10 && o <= 1e-10, "{p:e} m {o:e} rad for {s}");
                    prop_assert!(in_limits(&s.q), "{s}");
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
                prop_assert!(!in_limits(&c.q), "{c}");
                let (p, o) = residuals(&c.q, &target);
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
                let (p, _) = residuals(&c.q, &target);
                prop_assert!(p > 0.4, "{solver}: a closest candidate {p} m from a far target");
            }
        }
    }
}
