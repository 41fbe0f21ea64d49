//! Both IK methods and the avoidance strategies started exactly at singular configurations
//! (s4 = 0, s6 = 0, s2 = 0 and their combinations) and at joint limits: no NaN, no panic, joint
//! speeds within their limits, and IK either meets its tolerance or returns an error value.

use generated_kin::arms::Jaco2;
use generated_kin::avoid::{Follower, FollowerConfig, LinePath, Strategy};
use generated_kin::ik::{
    AnalyticIk, Cost, LmOptions, NumericOptions, SearchOptions, solve_lm, solve_numeric,
};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{IkError, IkSolution, Kinematics};
use std::f64::consts::PI;

/// Configurations on the singular sets and at the limits of joints 2, 4 and 6.
fn special_configs() -> Vec<[f64; 7]> {
    let base = [0.4, 2.6, 0.3, 2.4, 0.5, 2.1, 0.2];
    let lim = |j: usize| {
        Jaco2::TABLE.limits[j]
            .map(|l| (l.lower, l.upper))
            .unwrap_or((-PI, PI))
    };
    let mut out = Vec::new();
    for (s2, s4, s6) in [
        (1, 0, 0),
        (0, 1, 0),
        (0, 0, 1),
        (1, 1, 0),
        (1, 0, 1),
        (0, 1, 1),
        (1, 1, 1),
    ] {
        let mut q = base;
        if s2 == 1 {
            q[1] = PI; // s2 = 0
        }
        if s4 == 1 {
            q[3] = PI; // s4 = 0: elbow stretched
        }
        if s6 == 1 {
            q[5] = PI; // s6 = 0: wrist aligned
        }
        out.push(q);
    }
    for j in [1, 3, 5] {
        let (lo, hi) = lim(j);
        for v in [lo, hi] {
            let mut q = base;
            q[j] = v;
            out.push(q);
        }
    }
    out
}

fn check_ik(name: &str, q: &[f64; 7], result: Result<IkSolution<7>, IkError<7>>) {
    let target = Jaco2.fk(q);
    match result {
        Ok(s) => {
            assert!(
                s.q.iter().all(|x| x.is_finite()),
                "{name} at {q:?}: non-finite solution"
            );
            let (p, o) = pose_residuals(&target, &Jaco2.fk(&s.q));
            assert!(
                p <= 1e-9 * 1.0001 && o <= 1e-9 * 1.0001,
                "{name} at {q:?}: Ok with {p:e} m, {o:e} rad"
            );
        }
        Err(e) => {
            // An error value is allowed; its message must say something.
            assert!(!e.to_string().is_empty());
        }
    }
}

#[test]
fn ik_at_exact_singularities_and_limits() {
    let ik = AnalyticIk::jaco2();
    let seed = [0.5, 2.5, 0.2, 2.3, 0.4, 2.0, 0.3];
    let mut solved = 0;
    for q in special_configs() {
        let target = Jaco2.fk(&q);
        let analytic = ik.search(
            &target,
            Some(&q),
            &Cost::default(),
            &SearchOptions::default(),
        );
        solved += usize::from(analytic.is_ok());
        check_ik("analytic", &q, analytic);
        check_ik(
            "numeric",
            &q,
            solve_numeric(&Jaco2, &target, &seed, &NumericOptions::default()),
        );
        check_ik(
            "lm",
            &q,
            solve_lm(&Jaco2, &target, &seed, &LmOptions::default()),
        );
        // From the singular configuration itself as the seed.
        check_ik(
            "numeric from q",
            &q,
            solve_numeric(&Jaco2, &target, &q, &NumericOptions::default()),
        );
    }
    assert!(solved > 0, "the analytic method solves some of them");
}

#[test]
fn avoidance_starting_at_exact_singularities_and_limits() {
    let limits = [0.6; 7];
    for q in special_configs() {
        let start = Jaco2.fk(&q);
        for v in [[0.0, 0.0, 0.1], [0.05, -0.05, 0.0]] {
            let path = LinePath::line(&start, v, 0.5).expect("path");
            for strategy in Strategy::all_default() {
                let config = FollowerConfig {
                    speed_limits: Some(limits),
                    time_budget: Some(2.0),
                    ..FollowerConfig::default()
                };
                let follower = match Follower::new(&Jaco2, path.clone(), q, strategy, config) {
                    Ok(f) => f,
                    Err(e) => panic!("{}: set-up failed at {q:?}: {e}", strategy.name()),
                };
                let run = follower.run();
                for s in &run.samples {
                    assert!(
                        s.q.iter().all(|x| x.is_finite()),
                        "{}: NaN joint at {q:?}",
                        strategy.name()
                    );
                    if matches!(strategy.name(), "dls" | "consistent") {
                        assert!(
                            s.dq.iter().all(|x| x.is_finite()),
                            "{}: NaN rate",
                            strategy.name()
                        );
                        for (d, l) in s.dq.iter().zip(&limits) {
                            assert!(
                                d.abs() <= l * (1.0 + 1e-9),
                                "{}: {d} rad/s at {q:?}",
                                strategy.name()
                            );
                        }
                    }
                }
            }
        }
    }
}
