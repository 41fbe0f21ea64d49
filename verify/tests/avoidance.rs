//! Singularity avoidance as properties over random straight paths through or from exactly
//! singular JACO2 configurations (issue 5, "What it must show"): `dls` and `consistent` never
//! produce NaN and never exceed the configured joint-speed limits; `consistent` stays within
//! 2 mm of the path point at its current path parameter; `none` may blow up but reports it
//! (an outcome, or flagged cycles) and never panics. And its numerics over random JACO2
//! configurations: the LQ-based sigma_min (also near and at the singularities), pseudo-inverse,
//! null-space projector and adjugate against nalgebra's SVD and cofactors; the dual-number
//! derivatives of the Jacobian against the chain's closed form and central differences; the
//! cost gradients against central differences; the singular-class rule.
//!
//! Each path case runs the follower three or four times over a 2 s path (200 cycles), so those
//! default case counts are small; `PROPTEST_CASES=500 cargo test --release -p verify --test
//! avoidance` is a long run. The scenario tests (experiment 4.2, settings, paths, the DLS step
//! along a random walk) stay in `generated-kin/tests/avoid.rs`.

use std::f64::consts::PI;

use generated_kin::arms::{Jaco2, Panda};
use generated_kin::avoid;
use generated_kin::avoid::sigma::PINV_RCOND;
use generated_kin::avoid::{
    Consistent, Cost, Dls, Feedback, Follower, FollowerConfig, JacobianDerivatives, LinePath, Lq,
    Outcome, RateError, Run, Segment, SingularJjt, sigma_min,
};
use generated_kin::paper::exp42::{KINOVA_SPEED_LIMITS, singular_class};
use generated_kin::{Chain, Jacobian, Kinematics, SingularClass, Singularities};
use nalgebra::{DMatrix, Matrix6, SMatrix, SVector, Vector6};
use proptest::prelude::*;
use verify::strategies::{
    Jaco2Singular, cases, config_inside_limits, jaco2_singular_config, unit_vector,
};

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

/// A JACO2 configuration 10 degrees inside its joint limits (free joints in `[-pi, pi]`).
fn jaco2_q() -> impl Strategy<Value = [f64; 7]> {
    config_inside_limits::<7>(Jaco2::TABLE.limits, 10f64.to_radians())
}

fn matrix(j: &Jacobian<f64, 7>) -> SMatrix<f64, 6, 7> {
    SMatrix::<f64, 6, 7>::from_fn(|r, c| j[r][c])
}

/// The singular values of `J` by nalgebra's SVD, ascending.
fn svd_sigmas(j: &Jacobian<f64, 7>) -> [f64; 6] {
    let s = matrix(j).svd(false, false).singular_values;
    let mut s = [s[0], s[1], s[2], s[3], s[4], s[5]];
    s.sort_by(f64::total_cmp);
    s
}

/// The adjugate by cofactors: `adj(A)_{ij} = (-1)^{i+j} det(A without row j, column i)`.
fn adjugate(a: &Matrix6<f64>) -> Matrix6<f64> {
    let d = DMatrix::from_fn(6, 6, |r, c| a[(r, c)]);
    Matrix6::from_fn(|i, j| {
        let minor = d.clone().remove_row(j).remove_column(i);
        let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
        sign * minor.determinant()
    })
}

fn max_abs_diff<const R: usize, const C: usize>(a: &[[f64; C]; R], b: &[[f64; C]; R]) -> f64 {
    let mut m = 0.0f64;
    for r in 0..R {
        for c in 0..C {
            m = m.max((a[r][c] - b[r][c]).abs());
        }
    }
    m
}

/// A cost and its gradient at `q` by `Cost::value_and_gradient` (the dual-number derivatives).
fn cost_at(cost: Cost, q: &[f64; 7]) -> Result<(f64, [f64; 7]), TestCaseError> {
    let (j, dj) = Jaco2.jacobian_derivatives(q);
    let lq = Lq::new(&j);
    let s = lq.sigma_min(None);
    cost.value_and_gradient(&j, &dj, &lq, &s)
        .map_err(|e| TestCaseError::fail(format!("{cost:?} at {q:?}: {e:?}")))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// The LQ's sigma_min equals the SVD's (1e-9 relative), `sigma_min` returns the same value,
    /// the LQ's sigma_max equals the SVD's (1e-10 relative), `det(J J^T)` is the product of the
    /// squared singular values (1e-9 relative), and a warm start from the answer gives it back
    /// (1e-12 relative).
    #[test]
    fn sigma_min_matches_svd_on_random_configurations(q in jaco2_q()) {
        let j = Jaco2::jacobian(&q);
        let s = svd_sigmas(&j);
        let (smin, smax) = (s[0], s[5]);
        let lq = Lq::new(&j);
        let est = lq.sigma_min(None);
        let rel = (est.sigma - smin).abs() / smin;
        prop_assert!(rel < 1e-9, "lq {} svd {smin} (rel {rel:e})", est.sigma);
        prop_assert_eq!(sigma_min(&j), est.sigma);
        let (top, _) = lq.sigma_max();
        prop_assert!((top - smax).abs() < 1e-10 * smax, "{top} vs {smax}");
        let det: f64 = s.iter().map(|s| s * s).product();
        prop_assert!((lq.det_jjt() - det).abs() <= 1e-9 * det, "{} vs {det}", lq.det_jjt());
        let warm = lq.sigma_min(Some(&est.u));
        prop_assert!((warm.sigma - est.sigma).abs() <= 1e-12 * est.sigma, "{} vs {}", warm.sigma, est.sigma);
    }

    /// Near and at the elbow-stretched boundary (`q4 = pi + offset`, offset 0 to 1e-2), also
    /// with the wrist pair (`s2 = s6 = 0`): sigma_min is finite and as accurate as the SVD
    /// itself (absolute error at the rounding level of sigma_max).
    #[test]
    fn sigma_min_is_accurate_near_and_at_singular_configurations(
        mut q in jaco2_q(),
        offset in prop_oneof![Just(0.0), Just(1e-12), Just(1e-9), Just(1e-6), Just(1e-3), Just(1e-2), 0.0..1e-2f64],
        wrist in any::<bool>(),
    ) {
        q[3] = PI + offset;
        if wrist {
            q[1] = PI;
            q[5] = PI;
        }
        let j = Jaco2::jacobian(&q);
        let s = svd_sigmas(&j);
        let (smin, smax) = (s[0], s[5]);
        let est = Lq::new(&j).sigma_min(None);
        prop_assert!(est.sigma.is_finite());
        prop_assert!(
            (est.sigma - smin).abs() <= 1e-9 * smin + 1e-14 * smax,
            "offset {offset}: lq {} svd {smin}", est.sigma
        );
    }

    /// `J J^T = L L^T`; the LQ pseudo-inverse equals nalgebra's (1e-9 at the scale of the
    /// answer) and `J J^+ x = x`; the null-space projector gives `J P phi = 0` and `P P = P`;
    /// `adj(J J^T) x` equals `det(A) A^-1 x` and the cofactor adjugate (1e-8 relative).
    #[test]
    fn lq_pseudo_inverse_null_space_and_adjugate(
        q in jaco2_q(),
        x in proptest::array::uniform6(-0.5..=0.5f64),
        phi in proptest::array::uniform7(-1.5..=1.5f64),
    ) {
        let j = Jaco2::jacobian(&q);
        let m = matrix(&j);
        let lq = Lq::new(&j);
        let l = lq.l();
        let ll = Matrix6::from_fn(|r, c| (0..6).map(|k| l[r][k] * l[c][k]).sum::<f64>());
        prop_assert!((ll - m * m.transpose()).abs().max() < 1e-12);
        let reference = m.pseudo_inverse(1e-14).map_err(TestCaseError::fail)? * Vector6::from(x);
        let dq = lq.pinv(&x);
        prop_assert!(dq.is_ok(), "{:?}", dq.err());
        let Ok(dq) = dq else { unreachable!() };
        let scale = reference.norm();
        for i in 0..7 {
            prop_assert!((dq[i] - reference[i]).abs() < 1e-9 * scale.max(1.0), "dq[{i}] {} vs {}", dq[i], reference[i]);
        }
        let back = m * SVector::<f64, 7>::from(dq);
        prop_assert!((back - Vector6::from(x)).norm() < 1e-10, "J J^+ x - x = {}", back - Vector6::from(x));
        let p = lq.null_project(&phi);
        let jp = m * SVector::<f64, 7>::from(p);
        prop_assert!(jp.norm() < 1e-12, "J P phi = {jp}");
        let pp = lq.null_project(&p);
        for i in 0..7 {
            prop_assert!((pp[i] - p[i]).abs() < 1e-12, "P P phi - P phi at {i}: {}", pp[i] - p[i]);
        }
        let a = m * m.transpose();
        let adj_x = Vector6::from(lq.adj_jjt(&x));
        let inverse = a.try_inverse();
        prop_assert!(inverse.is_some(), "J J^T not invertible");
        let Some(inverse) = inverse else { unreachable!() };
        let via_inverse = a.determinant() * inverse * Vector6::from(x);
        let via_cofactors = adjugate(&a) * Vector6::from(x);
        let s = via_cofactors.norm().max(1e-300);
        prop_assert!((adj_x - via_inverse).norm() < 1e-8 * s, "{adj_x} vs {via_inverse}");
        prop_assert!((adj_x - via_cofactors).norm() < 1e-8 * s, "{adj_x} vs {via_cofactors}");
    }

    /// At exact singularities (`q4 = pi`, half also `q2 = q6 = pi`): `adj(J J^T) x` is finite
    /// and equals the cofactor adjugate at the scale of `A^5` (1e-10), `J^T adj(J J^T) x`
    /// vanishes (1e-9 at that scale), and the pseudo-inverse refuses, as a value
    /// (`SingularJjt`), for any `x`.
    ///
    /// Found by this property (fixed): `Lq::rcond` was the ratio of the extreme diagonal
    /// entries of `L`, which without pivoting does not reveal the rank. At
    /// `q = [0, 2.1930016359362963, 0.06335207959817951, pi, 0, 2.842500258116366, 0]`
    /// (`s4 = 0`; nalgebra's SVD: sigma_min 0 at sigma_max 2.04, the LQ's own sigma_min
    /// 9.5e-17) the diagonal of `L` is `[0.576, -0.844, 0.119, -1.48, 0.00152, 1.57e-13]`:
    /// the small `l_55` leaves `l_66` at 1.57e-13, so `rcond` = 1.06e-13 > `PINV_RCOND` = 1e-13
    /// and `pinv` returned `Ok`, amplifying rounding by about 6e12. With the seeded loop this
    /// replaced (200 draws) it never showed. Now `rcond` is `1 / (|L|_F |L^-1|_F)`, a lower
    /// bound of the ratio.
    #[test]
    fn adjugate_is_right_and_pinv_refuses_at_exact_singularities(
        mut q in jaco2_q(),
        wrist in any::<bool>(),
        x in proptest::array::uniform6(-0.5..=0.5f64),
    ) {
        q[3] = PI;
        if wrist {
            q[1] = PI;
            q[5] = PI;
        }
        let j = Jaco2::jacobian(&q);
        let m = matrix(&j);
        let lq = Lq::new(&j);
        let adj_x = Vector6::from(lq.adj_jjt(&x));
        prop_assert!(adj_x.iter().all(|v| v.is_finite()), "{adj_x}");
        let a = m * m.transpose();
        let via_cofactors = adjugate(&a) * Vector6::from(x);
        // Rank 5: adj(A) is rank one, prod(lambda_1..5) u6 u6^T; compare at the scale of A^5.
        let scale = a.norm().powi(5) * 0.5;
        prop_assert!((adj_x - via_cofactors).norm() <= 1e-10 * scale, "{adj_x} vs {via_cofactors}");
        let f = m.transpose() * adj_x;
        prop_assert!(f.norm() <= 1e-9 * scale, "|J^T adj x| = {}", f.norm());
        let r = lq.pinv(&x);
        prop_assert!(matches!(r, Err(SingularJjt { .. })), "rcond {:e}: {r:?}", lq.rcond());
    }

    /// The generated dual-number derivatives of the Jacobian equal the generic chain's closed
    /// form (1e-12) and central differences of the generated Jacobian (1e-8), their Jacobian the
    /// `f64` one (1e-14); on the Panda (modified D-H) the generated duals equal the chain's.
    #[test]
    fn dual_jacobian_derivatives_match_closed_form_and_differences(
        q in jaco2_q(),
        qp in config_inside_limits::<7>(Panda::TABLE.limits, 0.0),
    ) {
        let chain = Chain::new(&Jaco2::TABLE);
        let (j, dj) = Jaco2.jacobian_derivatives(&q);
        let (jc, djc) = chain.jacobian_derivatives(&q);
        prop_assert!(max_abs_diff(&j, &jc) < 1e-12);
        // The f64 code may fuse multiply-adds; the dual code does not.
        prop_assert!(max_abs_diff(&j, &Jaco2::jacobian(&q)) < 1e-14);
        for k in 0..7 {
            prop_assert!(max_abs_diff(&dj[k], &djc[k]) < 1e-12, "joint {k}");
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (jp, jm) = (Jaco2::jacobian(&qp), Jaco2::jacobian(&qm));
            let fd: Jacobian<f64, 7> =
                std::array::from_fn(|r| std::array::from_fn(|c| (jp[r][c] - jm[r][c]) / (2.0 * h)));
            let d = max_abs_diff(&dj[k], &fd);
            prop_assert!(d < 1e-8, "joint {k}: {d:e} from central differences");
        }
        let panda = Chain::new(&Panda::TABLE);
        let (_, dpa) = Panda.jacobian_derivatives(&qp);
        let (_, dpc) = panda.jacobian_derivatives(&qp);
        for k in 0..7 {
            prop_assert!(max_abs_diff(&dpa[k], &dpc[k]) < 1e-12, "Panda joint {k}");
        }
    }

    /// The singular-class rule: `q4` 0.05 rad from pi (elbow nearly stretched) is the boundary;
    /// `q2` 0.01 and `q6` 0.02 rad from pi with the elbow bent is the wrist; each within 0.1 rad
    /// by the report's distances, and the class returned unless another class is as near (within
    /// the report's 2 % tie): the internal condition (`s2 = 0` with `c3 d5 s4 + d4 s3 = 0`) is,
    /// where `q2` happens to be near pi too, or `q3` near pi/2.
    #[test]
    fn singular_class_rule(mut q in jaco2_q(), mut w in jaco2_q()) {
        q[3] = PI - 0.05;
        q[5] = 2.0;
        class_unless_as_near(&q, SingularClass::Boundary)?;
        w[3] = 2.0;
        w[1] = PI - 0.01;
        w[5] = PI + 0.02;
        class_unless_as_near(&w, SingularClass::Wrist)?;
    }
}

/// `singular_class(q)` is `want`, which is within 0.1 rad, or a class at most 2 % farther.
fn class_unless_as_near(q: &[f64; 7], want: SingularClass) -> Result<(), TestCaseError> {
    let mut factors = [0.0; 16];
    let report = Jaco2.singularity_report(q, &mut factors);
    let d = |c: SingularClass| report.distance[c as usize];
    prop_assert!(d(want) < 0.1, "{want:?} at {} rad", d(want));
    let class = singular_class(q);
    let tied = class.is_some_and(|c| d(c) <= 1.02 * d(want));
    prop_assert!(
        class == Some(want) || tied,
        "{class:?}, wanted {want:?}, at distances {:?}",
        report.distance
    );
    Ok(())
}

proptest! {
    // About nine in ten random configurations are rejected (near-repeated singular values).
    #![proptest_config(ProptestConfig {
        cases: cases(128),
        max_global_rejects: 64 * cases(128),
        ..ProptestConfig::default()
    })]

    /// The gradients of the three costs equal central differences of the costs (1e-6 relative
    /// to the value and the entry, at least 1e-3), away from near-repeated smallest or largest
    /// singular values (the smallest must be simple) and from `sigma_min < 0.02`.
    #[test]
    fn cost_gradients_match_central_differences(
        q in jaco2_q(),
        cost in prop_oneof![Just(Cost::InverseDet), Just(Cost::InverseSigmaMinSq), Just(Cost::InverseConditionNumber)],
    ) {
        let s = svd_sigmas(&Jaco2::jacobian(&q));
        prop_assume!(s[1] >= 1.2 * s[0] && s[5] >= 1.2 * s[4] && s[0] >= 0.02);
        let (value, grad) = cost_at(cost, &q)?;
        for k in 0..7 {
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let fd = (cost_at(cost, &qp)?.0 - cost_at(cost, &qm)?.0) / (2.0 * h);
            let tol = 1e-6 * (value.abs() + grad[k].abs()).max(1e-3);
            prop_assert!((grad[k] - fd).abs() < tol, "{cost:?} joint {k}: {} vs {fd}", grad[k]);
        }
    }
}
