//! The paper's experiment 4.1 (`generated_kin::paper::exp41`, feature `paper`): both methods along the path,
//! accurate and continuous. Run with `--nocapture` to see the summaries (timings meaningful in
//! `--release` only; nothing here asserts on time).
#![cfg(feature = "paper")]

use generated_kin::Kinematics;
use generated_kin::arms::Jaco2;
use generated_kin::paper::exp41::{Experiment41, Experiment41Config, Method41, experiment_4_1};
use generated_kin::pose_error::pose_residuals;

fn check(run: &Experiment41, points: usize) {
    let config = &run.config;
    assert_eq!(run.points.len(), points);
    let last = run.points.last().map_or(0.0, |p| p.t);
    assert!((last - 3.0).abs() < 1e-12, "last point at {last} s");
    assert_eq!(run.points.first().map(|p| p.t), Some(0.0));
    for (k, point) in run.points.iter().enumerate() {
        // The target: the start moved 0.1 m/s along y, orientation held.
        let dy = point.target.translation[1] - run.start_pose.translation[1];
        assert!((dy - 0.1 * point.t).abs() < 1e-12, "point {k}: dy {dy}");
        assert_eq!(point.target.rotation, run.start_pose.rotation);
        assert_eq!(point.target.translation[0], run.start_pose.translation[0]);
        for method in Method41::ALL {
            let m = point.of(method);
            assert!(m.ok, "point {k} {method:?}: {:?}", m.error);
            assert!(m.error.is_none());
            assert!(
                m.position_error_m < 1e-9 && m.orientation_error_rad < 1e-9,
                "point {k} {method:?}: {} m, {} rad",
                m.position_error_m,
                m.orientation_error_rad
            );
            // The reported residuals are the forward kinematics' own.
            let (p, o) = pose_residuals(&point.target, &Jaco2.fk(&m.q));
            assert_eq!((p, o), (m.position_error_m, m.orientation_error_rad));
            // (Algorithm 2 takes no iteration at the start point: the seed is the solution.)
            assert!(m.solve_us >= 0.0 && (m.iterations >= 1 || method == Method41::Numeric));
        }
    }
    for method in Method41::ALL {
        let s = run.summary(method);
        assert_eq!(s.points, points);
        assert_eq!(s.successes, points, "{method:?}");
        assert!(s.max_position_error_m < 1e-9 && s.max_orientation_error_rad < 1e-9);
        assert!(s.mean_position_error_m <= s.max_position_error_m);
        assert!(s.mean_orientation_error_rad <= s.max_orientation_error_rad);
        assert!(s.mean_solve_us > 0.0);
        // Continuous joint trajectories: every step (from the start configuration on) small.
        assert!(
            s.max_joint_step_rad < 0.1,
            "{method:?}: step {} rad",
            s.max_joint_step_rad
        );
        for joint in 0..7 {
            let traj = run.joint_trajectory(method, joint);
            assert_eq!(traj.len(), points);
            let mut previous = config.start[joint];
            for (t, q) in traj {
                assert!(
                    (q - previous).abs() < 0.1,
                    "{method:?} joint {joint} at {t} s"
                );
                previous = q;
            }
        }
        assert_eq!(run.position_errors(method).len(), points);
        assert_eq!(run.orientation_errors(method).len(), points);
        println!(
            "{} points, {}: {}/{} ok, position error mean {:.2e} max {:.2e} m, orientation \
             error mean {:.2e} max {:.2e} rad, solve mean {:.1} us (median {:.1}), \
             {:.1} samples/iterations, largest joint step {:.4} rad",
            points,
            method.name(),
            s.successes,
            s.points,
            s.mean_position_error_m,
            s.max_position_error_m,
            s.mean_orientation_error_rad,
            s.max_orientation_error_rad,
            s.mean_solve_us,
            s.median_solve_us,
            s.mean_iterations,
            s.max_joint_step_rad
        );
    }
}

#[test]
fn experiment_4_1_both_methods_are_accurate_and_continuous() {
    let config = Experiment41Config::default();
    assert_eq!(config.points, 31);
    assert!((config.period_s() - 0.1).abs() < 1e-15);
    let run = experiment_4_1(&config);
    check(&run, 31);
    // The start point is the home configuration itself (the motion cost from home).
    let first = &run.points[0];
    for (a, h) in first.analytic.q.iter().zip(&config.start) {
        assert!((a - h).abs() < 1e-4, "{:?}", first.analytic.q);
    }
}

#[test]
fn experiment_4_1_dense_variant_has_200_points_on_the_same_path() {
    let config = Experiment41Config {
        timing_repeats: 3,
        ..Experiment41Config::paper_200()
    };
    let run = experiment_4_1(&config);
    check(&run, 200);
    let coarse = experiment_4_1(&Experiment41Config::default());
    let (a, b) = (
        run.points.last().map(|p| p.target),
        coarse.points.last().map(|p| p.target),
    );
    assert_eq!(a, b);
}

#[test]
fn experiment_4_1_reports_failures_as_values() {
    // A path that leaves the workspace (3 m/s along y for 3 s): the far points fail, nothing
    // panics, and each failed point carries a candidate with its residual.
    let config = Experiment41Config {
        velocity: [0.0, 1.0, 0.0],
        points: 4,
        ..Experiment41Config::default()
    };
    let run = experiment_4_1(&config);
    for method in Method41::ALL {
        let last = run.points[3].of(method);
        assert!(!last.ok && last.error.is_some(), "{method:?}");
        assert!(
            last.position_error_m > 1.0,
            "{method:?}: {}",
            last.position_error_m
        );
        assert!(run.summary(method).successes < 4);
    }
}
