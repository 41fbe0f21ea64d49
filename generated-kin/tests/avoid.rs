//! Singularity avoidance: scenario tests of the DLS schedule and step (against the SVD step
//! along a random walk), paths and follower settings (experiment 4.2: `avoid_experiment.rs`). The random-input
//! properties (straight paths through or from singular configurations; the LQ-based sigma_min,
//! pseudo-inverse, null-space projector and adjugate against nalgebra's SVD and cofactors; the
//! dual-number derivatives of the Jacobian; the cost gradients; the singular-class rule) are
//! proptest properties in `verify/tests/avoidance.rs`.

// Tests index matrices by row and column as the formulas do, and fail loudly on None/Err.
#![allow(clippy::needless_range_loop, clippy::expect_used, clippy::unwrap_used)]

use generated_kin::arms::{Jaco2, jaco2_home};
use generated_kin::avoid::*;
use generated_kin::rng::XorShift;

// ---------------------------------------------------------------------------------------------
// Damped least squares
// ---------------------------------------------------------------------------------------------

#[test]
fn dls_damping_schedule() {
    let d = Dls::default();
    assert_eq!((d.eps, d.lambda_max_sq), (0.1, 0.1));
    assert_eq!(d.damping(0.2), 0.0);
    assert_eq!(d.damping(0.1), 0.0);
    assert!((d.damping(0.05) - 0.075).abs() < 1e-15);
    assert_eq!(d.damping(0.0), 0.1);
    assert_eq!(Strategy::from_name("dls"), Some(Strategy::Dls(d)));
    let names: Vec<_> = Strategy::all_default().iter().map(|s| s.name()).collect();
    assert_eq!(names, ["none", "dls", "redundancy", "consistent"]);
}

// ---------------------------------------------------------------------------------------------
// Paths
// ---------------------------------------------------------------------------------------------

#[test]
fn line_paths_sample_and_cut() {
    let start = Jaco2::fk(&jaco2_home());
    let p0 = start.translation;
    let path = LinePath::through_points(
        &start,
        &[
            [p0[0], p0[1], p0[2] + 0.3],
            [p0[0] + 0.1, p0[1], p0[2] + 0.3],
        ],
        0.1,
    )
    .unwrap();
    assert!((path.duration() - 4.0).abs() < 1e-12);
    let a = path.sample(1.5);
    assert!((a.position[2] - (p0[2] + 0.15)).abs() < 1e-12);
    assert_eq!(a.velocity, [0.0, 0.0, 0.1]);
    assert_eq!(a.rotation, start.rotation);
    let b = path.sample(3.5);
    assert_eq!(b.segment, 1);
    assert!((b.position[0] - (p0[0] + 0.05)).abs() < 1e-12);
    assert_eq!(path.sample(10.0).velocity, [0.0; 3]);
    // Turning paths: the rotation moves at the given angular velocity.
    let turning = LinePath::new(
        &start,
        vec![Segment {
            velocity: [0.0; 3],
            angular_velocity: [0.0, 0.0, 0.2],
            duration: 1.0,
        }],
    )
    .unwrap();
    let r = turning.sample(1.0).rotation;
    let (c, s) = (0.2f64.cos(), 0.2f64.sin());
    let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    for i in 0..3 {
        for k in 0..3 {
            let v: f64 = (0..3).map(|m| rz[i][m] * start.rotation[m][k]).sum();
            assert!((r[i][k] - v).abs() < 1e-12);
        }
    }
    assert!(matches!(
        LinePath::new(&start, vec![]),
        Err(PathError::Empty)
    ));
    assert!(LinePath::line(&start, [0.0, 0.0, 0.1], -1.0).is_err());
    assert!(LinePath::through_points(&start, &[p0], f64::NAN).is_err());
}

#[test]
fn follower_rejects_bad_settings_as_values() {
    let start = Jaco2::fk(&jaco2_home());
    let path = LinePath::line(&start, [0.0, 0.0, 0.1], 1.0).unwrap();
    let q0 = jaco2_home();
    let bad = |config: FollowerConfig<7>, strategy: Strategy| {
        Follower::new(&Jaco2, path.clone(), q0, strategy, config).is_err()
    };
    let ok = FollowerConfig::<7>::default();
    assert!(bad(
        FollowerConfig { dt: 0.0, ..ok },
        Strategy::PseudoInverse
    ));
    assert!(bad(
        FollowerConfig {
            speed_limits: Some([1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0]),
            ..ok
        },
        Strategy::PseudoInverse
    ));
    assert!(bad(
        FollowerConfig {
            feedback: Feedback::ClosedLoop { gain: f64::NAN },
            ..ok
        },
        Strategy::PseudoInverse
    ));
    assert!(bad(
        ok,
        Strategy::Consistent(Consistent {
            dq_max: 0.0,
            ..Consistent::default()
        })
    ));
    assert!(bad(
        ok,
        Strategy::Dls(Dls {
            eps: -1.0,
            lambda_max_sq: 0.1
        })
    ));
    let mut q_nan = q0;
    q_nan[2] = f64::NAN;
    assert!(Follower::new(&Jaco2, path.clone(), q_nan, Strategy::PseudoInverse, ok).is_err());
}

#[test]
fn time_driven_speed_limits_scale_the_rates_uniformly() {
    let start = Jaco2::fk(&jaco2_home());
    let path = LinePath::line(&start, [0.0, 0.0, 0.3], 1.0).unwrap();
    let config = FollowerConfig {
        speed_limits: Some([0.2; 7]),
        ..FollowerConfig::default()
    };
    let run = Follower::new(&Jaco2, path, jaco2_home(), Strategy::PseudoInverse, config)
        .unwrap()
        .run();
    assert!(run.samples.iter().any(|s| s.events.speed_scaled));
    for s in &run.samples {
        assert!(s.dq.iter().all(|v| v.abs() <= 0.2 * (1.0 + 1e-12)));
    }
}

#[test]
fn closed_loop_feedback_removes_the_open_loop_drift() {
    let start = Jaco2::fk(&jaco2_home());
    let path = LinePath::line(&start, [0.05, -0.05, 0.05], 3.0).unwrap();
    let run = |feedback| {
        let config = FollowerConfig {
            feedback,
            ..FollowerConfig::default()
        };
        let r = Follower::new(
            &Jaco2,
            path.clone(),
            jaco2_home(),
            Strategy::PseudoInverse,
            config,
        )
        .unwrap()
        .run();
        r.samples.last().unwrap().position_error_norm()
    };
    let open = run(Feedback::OpenLoop);
    let closed = run(Feedback::ClosedLoop { gain: 10.0 });
    assert!(open > 1e-5, "{open}");
    assert!(closed < 0.1 * open, "{closed} vs {open}");
}

/// Found by fuzzing (`fuzz/fuzz_targets/follower.rs`): a start outside the joint limits made the
/// first cycle jump into the limits at 113 rad/s, past any speed limit. Such a start is now an
/// error value.
#[test]
fn start_outside_the_joint_limits_is_an_error() {
    use generated_kin::Kinematics as _;
    use generated_kin::avoid::{Follower, FollowerConfig, FollowerError, LinePath, Strategy};
    let q0 = [0.0; 7]; // joint 2 = 0 is outside [49, 311] deg
    let path = LinePath::line(&Jaco2.fk(&q0), [0.0; 3], 0.01).expect("path");
    for strategy in Strategy::all_default() {
        let config = FollowerConfig {
            speed_limits: Some([0.6; 7]),
            ..FollowerConfig::default()
        };
        let err = Follower::new(&Jaco2, path.clone(), q0, strategy, config).err();
        assert!(
            matches!(
                err,
                Some(FollowerError::StartOutsideLimits { joint: 1, .. })
            ),
            "{err:?}"
        );
    }
}

/// `Dls::step` (Gram matrix and Cholesky only, no SVD) gives the rates of the textbook DLS step
/// (nalgebra's SVD for `sigma_min`, then `J^T (J J^T + lambda^2 I)^-1 x`), warm-started along
/// a random walk as in a control loop, and cold from random configurations.
#[test]
fn dls_step_matches_the_svd_step() {
    use generated_kin::avoid::{Dls, DlsState};
    use nalgebra::{SMatrix, SVector};
    let dls = Dls::default();
    let x = [0.01, -0.02, 0.1, 0.05, 0.0, -0.03];
    let mut rng = XorShift::new(0x05ee_dd15);
    let mut state = DlsState::default();
    let mut q = [0.3, 2.8, 0.1, 2.9, 0.2, 2.0, 0.4];
    let mut inside = 0;
    for k in 0..3000 {
        if k % 1000 == 0 {
            state = DlsState::default();
        }
        // A random walk (warm starts) with occasional jumps (cold-ish starts).
        for qi in q.iter_mut() {
            *qi += if k % 97 == 0 {
                rng.uniform(-3.0, 3.0)
            } else {
                rng.uniform(-0.02, 0.02)
            };
        }
        if k % 500 == 0 {
            q[3] = std::f64::consts::PI; // exactly singular: s4 = 0
        }
        let j = Jaco2::jacobian(&q);
        let step = dls
            .step(&j, &x, &mut state)
            .expect("damped Gram is positive definite");
        let jm = SMatrix::<f64, 6, 7>::from_fn(|r, c| j[r][c]);
        let sigma = jm.singular_values().min();
        // `sigma_min` is computed inside the region and near its edge; where it is not, the
        // step must have proved it outside.
        if let Some(s) = step.sigma_min {
            if sigma < dls.eps {
                inside += 1;
            }
            assert!(
                (s - sigma).abs() <= 1e-6 * dls.eps,
                "sigma_min {s} vs SVD {sigma}"
            );
        } else {
            assert!(
                sigma >= dls.eps * (1.0 - 1e-9),
                "step says outside, SVD says {sigma}"
            );
        }
        let lambda2 = dls.damping(sigma);
        assert!(
            (step.damping - lambda2).abs() <= 1e-6 * dls.lambda_max_sq,
            "damping {} vs {lambda2} from the SVD",
            step.damping
        );
        let a = jm * jm.transpose() + SMatrix::<f64, 6, 6>::identity() * lambda2;
        let Some(ch) = a.cholesky() else { continue };
        let want = jm.transpose() * ch.solve(&SVector::<f64, 6>::from(x));
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for c in 0..7 {
            assert!(
                (step.dq[c] - want[c]).abs() <= 1e-6 * scale,
                "dq[{c}] {} vs {}",
                step.dq[c],
                want[c]
            );
        }
    }
    assert!(
        inside > 100,
        "the walk should spend time in the singular region: {inside}"
    );
}
