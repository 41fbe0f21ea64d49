//! Inverse kinematics of the JACO2: scenario tests of the closed form (structure checks, the
//! home pose, poses out of reach), Algorithm 1 (policies, narrow intervals, user costs, slivers
//! narrower than the grid), bad targets and parameters, and a path. The random-input properties
//! (the pose error, recovery of random configurations, every branch reaching its target,
//! offsets and other tables, the singular wrist, Algorithm 1 within tolerance and against a
//! fine scan, Algorithm 2 with and without null-space objectives, LM on the generated arm, the
//! generic chain and the Panda, bad targets) are proptest properties in `verify/tests/ik.rs`.
//! Run with `--nocapture` (in `--release`) to see timings.

#![allow(clippy::needless_range_loop, clippy::expect_used, clippy::unwrap_used)]

use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

use generated_kin::arms::{Jaco2, Panda};
use generated_kin::ik::{
    AnalyticIk, Branch, BranchPolicy, Cost, CostContext, IkError, LmOptions, NumericOptions,
    SearchCost, SearchOptions, Tolerance, angle_distance, angle_in_limits, solve_lm, solve_numeric,
    validate_target, within_limits,
};
use generated_kin::manipulability;
use generated_kin::pose_error::pose_residuals;
use generated_kin::rng::XorShift;
use generated_kin::{Chain, Kinematics};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A configuration within the JACO2's limits (free joints in [-pi, pi)).
fn config(rng: &mut XorShift) -> [f64; 7] {
    let limits = Jaco2::TABLE.limits;
    std::array::from_fn(|i| match limits[i] {
        Some(l) => rng.uniform(l.lower, l.upper),
        None => rng.uniform(-PI, PI),
    })
}

/// The JACO2's home configuration, radians.
fn home() -> [f64; 7] {
    generated_kin::arms::jaco2_home()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

// ---------------------------------------------------------------------------------------------
// Analytic IK
// ---------------------------------------------------------------------------------------------

#[test]
fn jaco2_table_has_the_analytic_structure() {
    let checked = AnalyticIk::new(Jaco2, &Jaco2::TABLE).expect("JACO2 is supported");
    assert_eq!(checked, AnalyticIk::jaco2());
    let chain = AnalyticIk::new(Chain::new(&Jaco2::TABLE), &Jaco2::TABLE);
    assert!(chain.is_ok());
    match AnalyticIk::new(Panda, &Panda::TABLE) {
        Err(e @ IkError::UnsupportedArm { .. }) => assert!(!e.to_string().is_empty()),
        other => panic!("Panda accepted: {other:?}"),
    }
}

#[test]
fn analytic_ik_reports_poses_too_near_and_too_far() {
    let ik = AnalyticIk::jaco2();
    let mut target = Jaco2::fk(&home());
    // The wrist centre (0.2638 m behind the tool along its z) on the shoulder (0.2755 m up).
    let z = [0, 1, 2].map(|r| target.rotation[r][2]);
    let on_shoulder = [0.2638 * z[0], 0.2638 * z[1], 0.2755 + 0.2638 * z[2]];
    for p in [on_shoulder, [1.5, 0.0, 0.0], [0.0, 0.0, 1.5]] {
        target.translation = p;
        match ik.solve_all(&target, 0.0, None) {
            Err(IkError::Unreachable { closest: Some(c) }) => assert!(c.position_error_m > 1e-3),
            Err(IkError::NoSolutionInLimits { closest: Some(_) }) => {}
            other => panic!("{p:?}: {other:?}"),
        }
    }
}

#[test]
fn analytic_ik_of_the_home_pose() {
    let ik = AnalyticIk::jaco2();
    let q = home();
    let target = Jaco2::fk(&q);
    let sols = ik.solve_all(&target, q[2], None).unwrap();
    let s = sols
        .iter()
        .find(|s| angle_distance(&s.q, &q) < 1e-9)
        .expect("home among the branches");
    println!(
        "home: branch {}, {} branches in limits",
        s.branch.unwrap(),
        sols.len()
    );
    let nearest = ik.solve_nearest(&target, q[2], Some(&q)).unwrap();
    assert!(angle_distance(&nearest.q, &q) < 1e-9);
    // With the home configuration as reference, the free joints keep home's representatives.
    for i in 0..7 {
        assert!((nearest.q[i] - q[i]).abs() < 1e-9, "joint {i}");
    }
}

// ---------------------------------------------------------------------------------------------
// Algorithm 1
// ---------------------------------------------------------------------------------------------

#[test]
fn search_policies_and_narrow_intervals() {
    let ik = AnalyticIk::jaco2();
    let q = home();
    let target = Jaco2::fk(&q);
    let b = ik.branch_of(&q);
    for branch in [
        BranchPolicy::All,
        BranchPolicy::Previous,
        BranchPolicy::Fixed(b),
    ] {
        let options = SearchOptions {
            branch,
            ..SearchOptions::default()
        };
        let s = ik
            .search(&target, Some(&q), &Cost::default(), &options)
            .unwrap();
        assert_eq!(s.branch, Some(b));
        assert!(angle_distance(&s.q, &q) < 1e-4);
    }
    // An interval so narrow that the grid is coarser than it: still feasible.
    let options = SearchOptions {
        theta3_interval: Some((q[2] - 1e-7, q[2] + 1e-7)),
        ..SearchOptions::default()
    };
    let s = ik
        .search(&target, None, &Cost::default(), &options)
        .unwrap();
    assert!(angle_distance(&s.q, &q) < 1e-6 || s.branch != Some(b));
    // A fixed branch that is infeasible everywhere gives an error with a candidate.
    let far = Branch {
        elbow: match b.elbow {
            generated_kin::ik::Sign::Plus => generated_kin::ik::Sign::Minus,
            generated_kin::ik::Sign::Minus => generated_kin::ik::Sign::Plus,
        },
        ..b
    };
    let options = SearchOptions {
        branch: BranchPolicy::Fixed(far),
        ..SearchOptions::default()
    };
    match ik.search(&target, Some(&q), &Cost::default(), &options) {
        Ok(s) => assert!(s.within(&options.tolerance)),
        Err(e) => assert!(e.closest().is_some(), "{e}"),
    }
    // Invalid parameters are errors, not panics.
    for options in [
        SearchOptions {
            samples: 3,
            ..SearchOptions::default()
        },
        SearchOptions {
            epsilon: 0.0,
            ..SearchOptions::default()
        },
        SearchOptions {
            theta3_interval: Some((1.0, 0.0)),
            ..SearchOptions::default()
        },
        SearchOptions {
            theta3_interval: Some((f64::NAN, 0.0)),
            ..SearchOptions::default()
        },
    ] {
        let r = ik.search(&target, None, &Cost::default(), &options);
        assert!(matches!(r, Err(IkError::InvalidParameter { .. })), "{r:?}");
    }
}

/// A user-defined cost through the trait: distance of joint 4 from 180 degrees.
#[derive(Debug)]
struct ElbowBent;

impl SearchCost for ElbowBent {
    fn cost<K: Kinematics<7>>(&self, _: &CostContext<'_, K>, q: &[f64; 7]) -> f64 {
        -(q[3] - PI).abs()
    }
}

#[test]
fn search_accepts_user_costs() {
    let ik = AnalyticIk::jaco2();
    let target = Jaco2::fk(&home());
    let s = ik
        .search(&target, None, &ElbowBent, &SearchOptions::default())
        .unwrap();
    assert!(s.within(&Tolerance::default()));
}

// ---------------------------------------------------------------------------------------------
// Bad targets
// ---------------------------------------------------------------------------------------------

#[test]
fn bad_targets_are_error_values() {
    let ik = AnalyticIk::jaco2();
    let q = home();
    let good = Jaco2::fk(&q);

    let mut nan = good;
    nan.translation[1] = f64::NAN;
    let mut inf = good;
    inf.rotation[2][0] = f64::INFINITY;
    let mut skew = good;
    skew.rotation[0][0] += 1e-3;
    let mut mirror = good;
    for c in 0..3 {
        mirror.rotation[0][c] = -mirror.rotation[0][c];
    }
    let mut far = good;
    far.translation = [3.0, -2.0, 1.0];

    let check = |e: IkError<7>, what: &str| {
        // Display and Error work and say something.
        let msg = e.to_string();
        assert!(!msg.is_empty());
        let _: &dyn std::error::Error = &e;
        match what {
            "nan" => assert!(
                matches!(e, IkError::NonFiniteTarget { entry: 10, .. }),
                "{e:?}"
            ),
            "inf" => assert!(
                matches!(e, IkError::NonFiniteTarget { entry: 6, .. }),
                "{e:?}"
            ),
            "skew" | "mirror" => {
                assert!(
                    matches!(e, IkError::NotARotation { error, .. } if error > 1e-6),
                    "{e:?}"
                )
            }
            "far" => assert!(
                matches!(
                    e,
                    IkError::Unreachable { closest: Some(_) }
                        | IkError::NotConverged {
                            closest: Some(_),
                            ..
                        }
                ),
                "{e:?}"
            ),
            _ => unreachable!(),
        }
    };
    for (what, target) in [
        ("nan", nan),
        ("inf", inf),
        ("skew", skew),
        ("mirror", mirror),
        ("far", far),
    ] {
        check(ik.solve_all(&target, 0.0, None).unwrap_err(), what);
        check(
            ik.search(
                &target,
                Some(&q),
                &Cost::default(),
                &SearchOptions::default(),
            )
            .unwrap_err(),
            what,
        );
        check(
            solve_numeric(&Jaco2, &target, &q, &NumericOptions::default()).unwrap_err(),
            what,
        );
        let lm = LmOptions {
            max_restarts: 3,
            ..LmOptions::default()
        };
        check(solve_lm(&Jaco2, &target, &q, &lm).unwrap_err(), what);
    }

    // A far target's closest candidate says how far.
    if let Err(IkError::Unreachable { closest: Some(c) }) = ik.solve_all(&far, 0.0, None) {
        assert!(c.position_error_m > 1.0, "{c}");
    }
    // A rotation within the 1e-6 tolerance is accepted (projected).
    let mut nearly = good;
    nearly.rotation[0][1] += 5e-8;
    assert!(validate_target::<7>(&nearly).is_ok());
    assert!(ik.solve_all(&nearly, q[2], None).is_ok());
    // Bad seeds and parameters.
    let r = solve_numeric(&Jaco2, &good, &[f64::NAN; 7], &NumericOptions::default());
    assert!(matches!(r, Err(IkError::NonFiniteSeed { index: 0, .. })));
    let r = ik.solve_all(&good, f64::NAN, None);
    assert!(matches!(r, Err(IkError::InvalidParameter { .. })));
    let r = solve_numeric(
        &Jaco2,
        &good,
        &q,
        &NumericOptions {
            step: -1.0,
            ..NumericOptions::default()
        },
    );
    assert!(matches!(
        r,
        Err(IkError::InvalidParameter { name: "step", .. })
    ));
}

#[test]
fn limits_make_some_poses_unsolvable_at_a_given_theta3() {
    // A pose reached only with joint 4 outside its limits: q4 = 10 deg (limits [32, 328]).
    let ik = AnalyticIk::jaco2();
    let mut q = home();
    q[3] = 10f64.to_radians();
    let target = Jaco2::fk(&q);
    match ik.solve_all(&target, q[2], None) {
        Err(IkError::NoSolutionInLimits { closest: Some(c) }) => {
            assert!(!within_limits(&c.q, &Jaco2::TABLE.limits));
            let (p, o) = pose_residuals(&target, &Jaco2::fk(&c.q));
            assert!(p < 1e-9 && o < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    // The search over theta3 cannot help: |w| fixes q4 (or its mirror 350 deg, also outside).
    let r = ik.search(&target, None, &Cost::default(), &SearchOptions::default());
    assert!(
        matches!(r, Err(IkError::NoSolutionInLimits { closest: Some(_) })),
        "{r:?}"
    );
}

#[test]
fn representatives_are_taken_modulo_two_pi() {
    let l2 = Jaco2::TABLE.limits[1];
    let x = angle_in_limits((-60f64).to_radians(), l2, None).unwrap();
    assert!((x - 300f64.to_radians()).abs() < 1e-12);
    assert!(angle_in_limits(0.0, l2, None).is_none());
    // The analytic solver maps joint 2 into [49, 311] deg.
    let ik = AnalyticIk::jaco2();
    let q = home();
    for s in &ik.solve_all(&Jaco2::fk(&q), q[2], None).unwrap() {
        let l = l2.unwrap();
        assert!(s.q[1] >= l.lower && s.q[1] <= l.upper);
    }
    let _ = FRAC_PI_2;
}

// ---------------------------------------------------------------------------------------------
// A path: the paper's experiment 4.1 (0.1 m/s along y for 3 s, period 0.1 s)
// ---------------------------------------------------------------------------------------------

#[test]
fn path_along_y_is_continuous_for_both_methods() {
    let ik = AnalyticIk::jaco2();
    let start = Jaco2::fk(&home());
    let options = SearchOptions::default();
    let (mut prev_a, mut prev_n) = (home(), home());
    let (mut worst_a, mut worst_n) = (0.0f64, 0.0f64);
    let mut label = Some(ik.branch_of(&home()));
    let mut label_changes = 0;
    for k in 1..=30 {
        let mut target = start;
        target.translation[1] += 0.01 * k as f64;
        let a = ik
            .search(&target, Some(&prev_a), &Cost::default(), &options)
            .unwrap_or_else(|e| panic!("point {k}: {e}"));
        let n = solve_numeric(&Jaco2, &target, &prev_n, &NumericOptions::default())
            .unwrap_or_else(|e| panic!("point {k}: {e}"));
        for (s, prev, worst) in [
            (&a, &mut prev_a, &mut worst_a),
            (&n, &mut prev_n, &mut worst_n),
        ] {
            let (p, o) = pose_residuals(&target, &Jaco2::fk(&s.q));
            assert!(p <= 1e-9 && o <= 1e-9);
            // Plain differences: the reported representatives themselves are continuous.
            let jump =
                s.q.iter()
                    .zip(prev.iter())
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            assert!(jump < 0.2, "point {k}: jump {jump} rad");
            *worst = worst.max(jump);
            *prev = s.q;
        }
        // The label may change where the two shoulder roots of the theta3-fixed closed form
        // merge (a = 0): the motion stays continuous, as checked above.
        if a.branch != label {
            label_changes += 1;
            label = a.branch;
        }
    }
    println!(
        "path: largest joint step {worst_a:.4} rad (Algorithm 1), {worst_n:.4} rad (Algorithm 2); \
         {label_changes} branch-label changes"
    );
}

// ---------------------------------------------------------------------------------------------
// Timings (meaningful with --release)
// ---------------------------------------------------------------------------------------------

#[test]
fn timings() {
    let ik = AnalyticIk::jaco2();
    let mut rng = XorShift::new(2024);
    let n = 300;
    let (mut t_search, mut t_num, mut t_lm, mut t_analytic) = (vec![], vec![], vec![], vec![]);
    for _ in 0..n {
        let q = config(&mut rng);
        let target = Jaco2::fk(&q);
        // "From the previous point of a path": a configuration 1 cm / a few mrad away.
        let prev: [f64; 7] = std::array::from_fn(|i| q[i] + rng.uniform(-0.01, 0.01));
        let prev = std::array::from_fn(|i| {
            angle_in_limits(prev[i], Jaco2::TABLE.limits[i], None).unwrap_or(q[i])
        });
        let t = Instant::now();
        let a = ik.search(
            &target,
            Some(&prev),
            &Cost::default(),
            &SearchOptions::default(),
        );
        t_search.push(t.elapsed().as_secs_f64() * 1e6);
        assert!(a.is_ok());
        let t = Instant::now();
        let r = ik.solve_all(&target, q[2], None);
        t_analytic.push(t.elapsed().as_secs_f64() * 1e6);
        assert!(r.is_ok());
        let t = Instant::now();
        let r = solve_numeric(&Jaco2, &target, &prev, &NumericOptions::default());
        t_num.push(t.elapsed().as_secs_f64() * 1e6);
        let _ = r;
        let seed = config(&mut rng);
        let t = Instant::now();
        let r = solve_lm(&Jaco2, &target, &seed, &LmOptions::default());
        t_lm.push(t.elapsed().as_secs_f64() * 1e6);
        let _ = r;
    }
    println!(
        "median us: solve_all {:.2}, search (Algorithm 1) {:.2}, Algorithm 2 from previous {:.2}, LM from random seed {:.2}",
        median(&mut t_analytic),
        median(&mut t_search),
        median(&mut t_num),
        median(&mut t_lm)
    );
}

/// Poses whose feasible theta3 set is a sliver narrower than the densest coarse grid (joints
/// within 1e-6 of their limits; found by the property in `verify/tests/ik.rs`): with no previous
/// configuration the search finds them by shrinking around the least infeasible sample (before
/// that step each of these was `NoSolutionInLimits`).
#[test]
fn search_finds_a_feasible_sliver_narrower_than_the_grid() {
    let cases: [(Cost, [f64; 7]); 4] = [
        (
            Cost::Manipulability(manipulability::Cost::InverseDet),
            [
                -5.33176929673631,
                5.427973365394561,
                -5.048723871313271,
                2.7686989695198414,
                0.5582340263040693,
                5.148720620082301,
                5.48824828133292,
            ],
        ),
        (
            Cost::default(),
            [
                6.283184310984794,
                0.8552115660751682,
                -1.9448580561621818,
                4.1859977743484755,
                6.173666671833678,
                1.1344646473026725,
                0.23087403702967438,
            ],
        ),
        (
            Cost::Manipulability(manipulability::Cost::InverseConditionNumber),
            [
                -3.369532737951779,
                5.427973095008022,
                -6.206715880050392,
                2.6837396879879707,
                4.469219311996872,
                2.6029488850010236,
                6.283185140191557,
            ],
        ),
        (
            Cost::Manipulability(manipulability::Cost::InverseSigmaMinSq),
            [
                -6.283185032393228,
                0.8552116418078617,
                -0.8566091483018328,
                2.0441252014159494,
                -6.06599631489864,
                5.148720862553434,
                2.7520187790736172,
            ],
        ),
    ];
    for (cost, q) in cases {
        assert_search_from_nowhere_solves(&cost, &q);
    }
}

/// Algorithm 1 from no previous configuration on `fk(q)`: `Ok`, within 1e-9 m and rad by `fk`,
/// in the limits, labelled with its own branch.
fn assert_search_from_nowhere_solves(cost: &Cost, q: &[f64; 7]) {
    let ik = AnalyticIk::jaco2();
    let target = Jaco2::fk(q);
    match ik.search(&target, None, cost, &SearchOptions::default()) {
        Ok(s) => {
            let (p, o) = pose_residuals(&target, &Jaco2::fk(&s.q));
            assert!(p <= 1e-9 && o <= 1e-9, "{cost:?}: {p:e} m {o:e} rad");
            assert!(within_limits(&s.q, &Jaco2::TABLE.limits), "{cost:?}: {s}");
            assert_eq!(s.branch, Some(ik.branch_of(&s.q)), "{s}");
        }
        Err(e) => panic!("{cost:?} at {q:?}: {e:?}"),
    }
}

/// Poses whose feasible theta3 set is (nearly) a point: joints 2 and 6 within 1e-6 of their
/// limits, found by a 100,000-configuration scan. No sample of any grid is feasible, so the
/// search polishes each branch's least infeasible candidate with Algorithm 2 (before that step
/// each of these was `NoSolutionInLimits`, for both costs).
#[test]
fn search_polishes_a_point_like_feasible_set() {
    let cases: [[f64; 7]; 3] = [
        [
            6.283185044666458,
            5.427973895917241,
            -6.201109156869359,
            1.490064770293888,
            -1.8862519693769952,
            1.1344640656648026,
            -5.115989528387276,
        ],
        [
            6.283185016623295,
            0.8552123099151782,
            -0.3601419772530514,
            4.831130452569861,
            2.112836671836895,
            5.148721069054478,
            -6.283184662247669,
        ],
        [
            -6.283184801188938,
            5.427972984757176,
            0.7377454791800915,
            1.3145108544627688,
            -3.0220418459011293,
            1.1344646348934588,
            2.646403009483155,
        ],
    ];
    for q in cases {
        for cost in [
            Cost::default(),
            Cost::Manipulability(manipulability::Cost::InverseDet),
        ] {
            assert_search_from_nowhere_solves(&cost, &q);
        }
    }
}

/// `AnalyticIk::with_plan` serves every 7R arm with a plan (the iiwa14 with q3 free, the
/// Panda with q7 free, solved reversed): on random in-limit configurations, `solve_all` at
/// the configuration's free value contains it (modulo 2 pi, away from singular ones), and
/// Algorithm 1 from a nearby previous configuration reaches the pose within the limits,
/// sweeping the plan's free joint.
#[test]
fn with_plan_serves_the_iiwa14_and_the_panda() {
    use generated_kin::arms::Iiwa14;
    use generated_kin::closed_form::{Class, Plan, PlanShape, Position, distance};
    use generated_kin::ik::Tolerance;
    let wrist = Class::SphericalWrist {
        position: Position::TwoIntersecting,
    };
    let iiwa = PlanShape {
        class: wrist,
        reversed: false,
        free_joint: Some(2),
    };
    let panda = PlanShape {
        class: wrist,
        reversed: true,
        free_joint: Some(6),
    };
    fn check<K: Kinematics<7> + Copy>(
        kin: K,
        table: &generated_kin::ArmTable<7>,
        shape: PlanShape,
        free: usize,
    ) {
        let plan = Plan::from_table(table, shape).expect("the arm has the plan");
        let ik = AnalyticIk::with_plan(kin, plan).expect("the plan has a free joint");
        assert_eq!(ik.free_joint(), free);
        let mut rng = XorShift::new(0x5eed_0013);
        let (mut contained, mut searched) = (0, 0);
        for _ in 0..200 {
            let q: [f64; 7] = core::array::from_fn(|i| match table.limits[i] {
                Some(l) => rng.uniform(l.lower + 0.05, l.upper - 0.05),
                None => rng.uniform(-PI, PI),
            });
            let target = kin.fk(&q);
            let all = ik
                .solve_all(&target, q[free], None)
                .expect("fk(q) is reachable");
            if all.iter().any(|s| distance(&s.q, &q) < 1e-8) {
                contained += 1;
            }
            let previous: [f64; 7] = core::array::from_fn(|i| q[i] + rng.uniform(-0.01, 0.01));
            let s = ik
                .search(
                    &target,
                    Some(&previous),
                    &Cost::default(),
                    &SearchOptions::default(),
                )
                .expect("Algorithm 1 finds a solution");
            assert!(s.within(&Tolerance::default()), "{s}");
            assert!((0..7).all(|i| table.limits[i].is_none_or(|l| l.contains(s.q[i]))));
            searched += 1;
        }
        // Random configurations are almost never singular.
        assert!(contained >= 198, "{contained} of 200 contained");
        assert_eq!(searched, 200);
    }
    check(Iiwa14, &Iiwa14::TABLE, iiwa, 2);
    check(Panda, &Panda::TABLE, panda, 6);
}
