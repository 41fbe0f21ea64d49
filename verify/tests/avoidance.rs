//! Singularity avoidance as properties over random straight paths through or from exactly
//! singular JACO2 configurations (issue 5, "What it must show"): `dls` and `consistent` never
//! produce NaN and never exceed the configured joint-speed limits; `consistent` stays within
//! 2 mm of the path point at its current path parameter; `none` may blow up but reports it
//! (an outcome, or flagged cycles) and never panics.
//!
//! Each case runs the follower three or four times over a 2 s path (200 cycles), so the default
//! case counts are small; `PROPTEST_CASES=500 cargo test --release -p verify --test avoidance`
//! is a long run. The scenario tests (experiment 4.2, settings, paths) stay in
//! `generated-kin/tests/avoid.rs`.

use generated_kin::Kinematics;
use generated_kin::arms::Jaco2;
use generated_kin::avoid;
use generated_kin::avoid::sigma::PINV_RCOND;
use generated_kin::avoid::{
    Consistent, Dls, Feedback, Follower, FollowerConfig, KINOVA_SPEED_LIMITS, LinePath, Lq,
    Outcome, RateError, Run, Segment,
};
use proptest::prelude::*;
use verify::strategies::{Jaco2Singular, cases, jaco2_singular_config, unit_vector};

/// A straight path's velocity (0.03-0.1 m/s) and angular velocity (none in half of the cases,
/// else up to 0.2 rad/s).
fn twist() -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    let v = (unit_vector(), 0.03..=0.1f64).prop_map(|(u, s)| u.map(|x| x * s));
    let w = prop_oneof![
        Just([0.0; 3]),
        (unit_vector(), 0.0..=0.2f64).prop_map(|(u, s)| u.map(|x| x * s)),
    ];
    (v, w)
}

/// Joint-speed limits: none (the paper's setting), Kinova's, or random ones per joint.
fn speed_limits() -> impl Strategy<Value = Option<[f64; 7]>> {
    prop_oneof![
        Just(None),
        Just(Some(KINOVA_SPEED_LIMITS)),
        proptest::array::uniform7(0.02..=1.5f64).prop_map(Some),
    ]
}

/// Open loop (the default) or closed loop with a gain of 2-20 per second.
fn feedback() -> impl Strategy<Value = Feedback> {
    prop_oneof![
        2 => Just(Feedback::OpenLoop),
        1 => (2.0..=20.0f64).prop_map(|gain| Feedback::ClosedLoop { gain }),
    ]
}

fn segment(v: [f64; 3], w: [f64; 3], duration: f64) -> Segment {
    Segment {
        velocity: v,
        angular_velocity: w,
        duration,
    }
}

/// Start configuration and path for the singular configuration `q_s`: starting exactly at
/// `q_s`, or, for `through`, starting where a backward `dls` run from `q_s` ends, so that the
/// forward path passes (near) `q_s` and ends at its pose.
fn singular_case(
    q_s: [f64; 7],
    (v, w): ([f64; 3], [f64; 3]),
    through: bool,
    duration: f64,
) -> Result<([f64; 7], LinePath), TestCaseError> {
    let line = |q: &[f64; 7], v: [f64; 3], w: [f64; 3], d: f64| {
        LinePath::new(&Jaco2.fk(q), vec![segment(v, w, d)])
            .map_err(|e| TestCaseError::fail(format!("path: {e}")))
    };
    if !through {
        return Ok((q_s, line(&q_s, v, w, duration)?));
    }
    let back = line(&q_s, v.map(|x| -x), w.map(|x| -x), 0.5 * duration)?;
    let config = FollowerConfig {
        joint_limits: false,
        ..FollowerConfig::default()
    };
    let run = Follower::new(
        &Jaco2,
        back,
        q_s,
        avoid::Strategy::Dls(Dls::default()),
        config,
    )
    .map_err(|e| TestCaseError::fail(format!("backward run: {e}")))?
    .run();
    let q0 = run.samples.last().map_or(q_s, |s| s.q);
    Ok((q0, line(&q0, v, w, duration)?))
}

fn follow(
    q0: [f64; 7],
    path: &LinePath,
    strategy: avoid::Strategy,
    config: FollowerConfig<7>,
) -> Result<Run<7>, TestCaseError> {
    Follower::new(&Jaco2, path.clone(), q0, strategy, config)
        .map(Follower::run)
        .map_err(|e| TestCaseError::fail(format!("{}: {e}", strategy.name())))
}

/// No failure outcome, every logged value finite, every joint speed within `limits` (if any)
/// and the joint-speed norm within `norm_max` (if any).
fn finite_and_within_limits(
    run: &Run<7>,
    limits: Option<&[f64; 7]>,
    norm_max: Option<f64>,
    what: &str,
) -> Result<(), TestCaseError> {
    prop_assert!(
        !matches!(
            run.outcome,
            Outcome::NonFinite { .. } | Outcome::Failed { .. }
        ),
        "{what}: {:?}",
        run.outcome
    );
    for s in &run.samples {
        let mut values =
            s.q.iter()
                .chain(&s.dq)
                .chain(&s.position_error)
                .chain(&s.orientation_error);
        prop_assert!(values.all(|v| v.is_finite()), "{what}: NaN at t = {}", s.t);
        prop_assert!(
            s.sigma_min.is_finite() && s.det_jjt.is_finite() && s.s.is_finite(),
            "{what}: sigma_min {} det {} s {} at t = {}",
            s.sigma_min,
            s.det_jjt,
            s.s,
            s.t
        );
        if let Some(lim) = limits {
            for i in 0..7 {
                prop_assert!(
                    s.dq[i].abs() <= lim[i] * (1.0 + 1e-9),
                    "{what}: joint {i} at {} rad/s, limit {} (t = {})",
                    s.dq[i],
                    lim[i],
                    s.t
                );
            }
        }
        if let Some(m) = norm_max {
            let n = s.dq.iter().map(|v| v * v).sum::<f64>().sqrt();
            prop_assert!(n <= m * (1.0 + 1e-9), "{what}: |dq| = {n} at t = {}", s.t);
        }
    }
    Ok(())
}

/// The largest position error of a run (against the path point at its path parameter).
fn max_position_error(run: &Run<7>) -> f64 {
    run.samples
        .iter()
        .map(|s| s.position_error_norm())
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// Over a random 2 s straight path (half also turning) that starts exactly at, or passes
    /// through, a configuration with `s4 = 0`, `s6 = 0` (also with `s2 = 0`) or both; with no,
    /// Kinova's or random joint-speed limits; open or closed loop (joint position limits off, as
    /// the singular start may sit on no particular side of them):
    /// - `dls` completes, never NaN, never above the limits;
    /// - `consistent` never NaN, never above the limits nor its `dq_max` norm, and within 2 mm
    ///   of the path point at its current path parameter;
    /// - `none` runs without panicking, and reports what happens: `Failed(Singular)` at t = 0
    ///   where it starts exactly singular, `Failed` or `NonFinite` when it does not complete,
    ///   every logged value finite, and every cycle above the blow-up speed flagged.
    #[test]
    fn dls_and_consistent_stay_finite_bounded_and_consistent_stays_on_the_path(
        (kind, q_s) in jaco2_singular_config(),
        twist in twist(),
        through in any::<bool>(),
        limits in speed_limits(),
        feedback in feedback(),
    ) {
        let (q0, path) = singular_case(q_s, twist, through, 2.0)?;
        let config = FollowerConfig {
            speed_limits: limits,
            feedback,
            joint_limits: false,
            ..FollowerConfig::default()
        };
        let what = format!("{kind:?} through={through} limits={limits:?} {feedback:?}");

        let dls = follow(q0, &path, avoid::Strategy::Dls(Dls::default()), config)?;
        finite_and_within_limits(&dls, limits.as_ref(), None, &format!("dls {what}"))?;
        prop_assert!(dls.outcome.completed(), "dls {what}: {:?}", dls.outcome);

        let params = Consistent::default();
        let sc = follow(q0, &path, avoid::Strategy::Consistent(params), config)?;
        finite_and_within_limits(&sc, limits.as_ref(), Some(params.dq_max), &format!("consistent {what}"))?;
        let ep = max_position_error(&sc);
        prop_assert!(ep <= 2e-3, "consistent {what}: {ep} m off the path");

        let none = follow(q0, &path, avoid::Strategy::PseudoInverse, config)?;
        if Lq::new(&Jaco2::jacobian(&q0)).rcond() <= PINV_RCOND {
            prop_assert!(
                matches!(none.outcome, Outcome::Failed { t, error: RateError::Singular(_) } if t == 0.0),
                "none {what}: {:?}", none.outcome
            );
        }
        prop_assert!(
            matches!(none.outcome, Outcome::Completed { .. } | Outcome::Failed { .. } | Outcome::NonFinite { .. }),
            "none {what}: {:?}", none.outcome
        );
        for s in &none.samples {
            prop_assert!(s.q.iter().chain(&s.dq).all(|v| v.is_finite()), "none {what}: unreported NaN at t = {}", s.t);
            let fast = s.dq.iter().any(|v| v.abs() > config.blow_up_speed);
            prop_assert_eq!(s.events.blow_up, fast, "none {}: blow-up flag at t = {}", what, s.t);
        }
    }

    /// From the exact boundary (elbow stretched, `s4 = 0`, maybe also `s6 = 0`), `consistent`
    /// moving radially outwards (impossible: the path parameter must not run ahead of the arm)
    /// or inwards (it leaves along the path) stays within 2 mm of the path, never NaN, `|dq|`
    /// within `dq_max`.
    #[test]
    fn consistent_from_the_exact_boundary_stays_put_or_leaves_along_the_path(
        (kind, q) in jaco2_singular_config()
            .prop_filter("elbow stretched", |(k, _)| matches!(k, Jaco2Singular::Elbow | Jaco2Singular::ElbowAndWrist)),
        outwards in any::<bool>(),
        speed in 0.01..=0.1f64,
    ) {
        let start = Jaco2::fk(&q);
        // The radial direction from the shoulder (at the base's z = 0.2755) to the end.
        let p = start.translation;
        let r = [p[0], p[1], p[2] - 0.2755];
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let sign = if outwards { 1.0 } else { -1.0 };
        let v = r.map(|x| sign * speed * x / n);
        let path = LinePath::line(&start, v, 1.0).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let config = FollowerConfig { joint_limits: false, ..FollowerConfig::default() };
        let params = Consistent::default();
        let run = follow(q, &path, avoid::Strategy::Consistent(params), config)?;
        let what = format!("{kind:?} outwards={outwards} speed={speed}");
        finite_and_within_limits(&run, None, Some(params.dq_max), &what)?;
        let ep = max_position_error(&run);
        prop_assert!(ep < 2e-3, "{what}: {ep} m off the path");
    }
}
