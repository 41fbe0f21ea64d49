//! The paper's experiment 4.2 (`generated_kin::paper::exp42`, feature `paper`): its path, its
//! summary on the JACO2 and, ignored, its variants for `docs/avoidance.md`.
#![cfg(feature = "paper")]
// Tests fail loudly on None/Err.
#![allow(clippy::expect_used, clippy::unwrap_used)]

use generated_kin::SingularClass;
use generated_kin::arms::{Jaco2, jaco2_home};
use generated_kin::avoid::*;
use generated_kin::paper::exp42::*;

#[test]
fn experiment_path_cuts_back_to_home() {
    let start = Jaco2::fk(&jaco2_home());
    let p0 = start.translation;
    // The experiment's path, cut at 2 s: the way down is re-aimed to end at home.
    let mut exp = experiment_path(&start, 0.1, 7.5).unwrap();
    assert!((exp.duration() - 15.0).abs() < 1e-12);
    exp.cut(0, 2.0);
    assert!((exp.duration() - 4.0).abs() < 1e-12);
    let end = exp.sample(exp.duration());
    for i in 0..3 {
        assert!((end.position[i] - p0[i]).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// The paper's experiment 4.2
// ---------------------------------------------------------------------------------------------

/// One strategy's summary of experiment 4.2 as a line of the test output.
fn summary_line(s: &Summary) -> String {
    format!(
        "{:<11} entry {:>6} class {:<9} peak {:>10.3} rad/s (joint {}, t {:.2}) max err {:.4} m {:.4} rad completed {} duration {:.2} s min sigma {:.2e} at {:.2} s",
        s.strategy,
        s.singular_entry_s.map_or("-".into(), |t| format!("{t:.2}")),
        s.singular_class.map_or("-", |c| c.name()),
        s.peak_joint_speed_rad_s,
        s.peak_joint + 1,
        s.peak_joint_speed_t_s,
        s.max_position_error_m,
        s.max_orientation_error_rad,
        s.completed,
        s.duration_s,
        s.min_sigma_min,
        s.min_sigma_t_s,
    )
}

#[test]
fn experiment_4_2_runs_and_its_summary_is_sane() {
    let t0 = std::time::Instant::now();
    let exp = run_experiment_4_2(&Experiment42Config::default()).unwrap();
    let elapsed = t0.elapsed();
    assert_eq!(exp.runs.len(), 4);
    let names: Vec<_> = exp.runs.iter().map(|r| r.summary.strategy).collect();
    assert_eq!(names, ["none", "dls", "redundancy", "consistent"]);
    for r in &exp.runs {
        let s = &r.summary;
        println!("{}", summary_line(s));
        assert!(s.peak_joint_speed_rad_s.is_finite() && s.peak_joint_speed_rad_s >= 0.0);
        assert!(s.max_position_error_m.is_finite() && s.max_orientation_error_rad.is_finite());
        assert!(s.duration_s > 0.0 && s.duration_s <= exp.config.time_budget + 1e-9);
        assert_eq!(s.speed_limits_rad_s, None);
        // The log: one sample per 0.01 s cycle, plus the end state.
        let n = r.run.samples.len();
        assert!((r.run.samples[n - 1].t - s.duration_s).abs() < 1e-9);
        assert!(r.run.every(0.1).count() >= (s.duration_s / 0.1) as usize);
        for w in r.run.samples.windows(2) {
            assert!((w[1].t - w[0].t - 0.01).abs() < 1e-9);
        }
        // Everyone reaches the singular region, at the boundary (elbow stretched), the same
        // time: the path is the same up to there.
        let entry = s.singular_entry_s.unwrap();
        assert!((4.0..4.3).contains(&entry), "{entry}");
        assert_eq!(s.singular_class, Some(SingularClass::Boundary));
    }
    let get = |name: &str| {
        &exp.runs
            .iter()
            .find(|r| r.summary.strategy == name)
            .unwrap()
            .summary
    };
    // none: joint speeds explode at the boundary, joint 4 through pi, and it is reported.
    let none = get("none");
    assert!(none.peak_joint_speed_rad_s > 10.0 && none.blow_up_cycles > 0);
    // dls: every joint below 1.5 rad/s, bounded tracking error, path completed.
    let dls = get("dls");
    assert!(dls.peak_joint_speed_rad_s < 1.5 && dls.completed);
    assert!(dls.max_position_error_m < 0.5);
    // consistent: smooth bounded speeds, on the path, completed by slowing down.
    let sc = get("consistent");
    assert!(sc.peak_joint_speed_rad_s <= 1.0 + 1e-9);
    assert!(
        sc.max_position_error_m < 2e-3,
        "{}",
        sc.max_position_error_m
    );
    assert!(sc.completed);
    let sc_run = &exp.runs[3].run;
    assert!(
        sc_run
            .samples
            .iter()
            .all(|s| s.b.is_some_and(f64::is_finite) || s.t == sc.duration_s)
    );
    let slowest = sc_run
        .samples
        .iter()
        .map(|s| s.path_rate)
        .fold(f64::INFINITY, f64::min);
    assert!(slowest < 0.1);
    println!("experiment 4.2 in {elapsed:?} (this build's profile)");
}

/// Not a check: prints experiment 4.2 under other settings, for `docs/avoidance.md`
/// (`cargo test --release -p generated-kin --test avoid variants -- --ignored --nocapture`).
#[test]
#[ignore]
fn variants_of_experiment_4_2() {
    let print = |label: &str, cfg: &Experiment42Config| {
        let t0 = std::time::Instant::now();
        let exp = run_experiment_4_2(cfg).unwrap();
        let dt = t0.elapsed();
        println!("## {label} ({dt:?})");
        for r in &exp.runs {
            let s = &r.summary;
            let slowest = r
                .run
                .samples
                .iter()
                .map(|x| x.path_rate)
                .fold(f64::INFINITY, f64::min);
            println!(
                "{} blow-up {} slowest-rate {slowest:.3} limits-hit {}",
                summary_line(s),
                s.first_blow_up_s.map_or("-".into(), |t| format!("{t:.2}")),
                s.joint_limit_cycles,
            );
        }
    };
    let base = Experiment42Config::default();
    print("paper setting: open loop, no speed limits", &base);
    print(
        "closed loop, gain 10/s",
        &Experiment42Config {
            feedback: Feedback::ClosedLoop { gain: 10.0 },
            ..base.clone()
        },
    );
    print(
        "Kinova speed limits",
        &Experiment42Config {
            speed_limits: Some(KINOVA_SPEED_LIMITS),
            ..base.clone()
        },
    );
    print(
        "no joint limits",
        &Experiment42Config {
            joint_limits: false,
            ..base.clone()
        },
    );
    let mut strategies = vec![];
    for dq_max in [0.2, 0.3, 0.4, 0.5, 1.0] {
        strategies.push(Strategy::Consistent(Consistent {
            dq_max,
            time_scaling: TimeScaling::ConstantJointSpeed,
            ..Consistent::default()
        }));
    }
    strategies.push(Strategy::Consistent(Consistent {
        step_control: None,
        ..Consistent::default()
    }));
    println!(
        "consistent variants: ConstantJointSpeed dq_max 0.2, 0.3, 0.4, 0.5, 1.0; Nominal without step control"
    );
    print(
        "consistent variants",
        &Experiment42Config {
            strategies,
            ..base.clone()
        },
    );
    let mut strategies = vec![];
    for cost in [
        Cost::InverseDet,
        Cost::InverseSigmaMinSq,
        Cost::InverseConditionNumber,
    ] {
        for alpha in [1e-4, 1e-2, 1.0] {
            strategies.push(Strategy::Redundancy(Redundancy { cost, alpha }));
        }
    }
    println!(
        "redundancy variants: 1/det, 1/sigma^2, inverse condition number x alpha 1e-4, 1e-2, 1"
    );
    print(
        "redundancy variants",
        &Experiment42Config {
            strategies,
            ..base.clone()
        },
    );
    let t0 = std::time::Instant::now();
    let n = 20;
    for _ in 0..n {
        std::hint::black_box(run_experiment_4_2(&base).unwrap());
    }
    println!(
        "one run of the whole experiment (4 strategies): {:?}",
        t0.elapsed() / n
    );
}
