//! Experiment 4.2 of `dhkin reproduce`: from home, +z then -z through the singular region at
//! 0.1 m/s, every avoidance strategy; its figures and its Markdown and JSON summaries.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use generated_kin::avoid::{Feedback, Sample};
use generated_kin::paper::exp42::{
    Experiment42, Experiment42Config, StrategyRun, run_experiment_4_2,
};
use serde_json::{Value, json};

use super::section::{finite, progress};
use crate::error::Error;
use crate::figures::{Chart, Series, figure};

/// Runs the experiment (closed loop with `closed_loop`'s gain, else the paper's open loop),
/// draws its figures into `dir`, returns the Markdown section, the JSON object and the figure
/// paths.
pub fn experiment_4_2(
    closed_loop: Option<f64>,
    dir: &Path,
) -> Result<(String, Value, Vec<PathBuf>), Error> {
    let mut config = Experiment42Config::default();
    if let Some(gain) = closed_loop {
        if !(gain.is_finite() && gain > 0.0) {
            return Err(Error::input(format!(
                "--closed-loop: the gain must be positive and finite, got {gain}"
            )));
        }
        config.feedback = Feedback::ClosedLoop { gain };
    }
    let exp =
        run_experiment_4_2(&config).map_err(|e| Error::Failure(format!("experiment 4.2: {e}")))?;
    progress("experiment 4.2: figures");
    let figures = figures_4_2(&exp, dir)?;
    Ok((summary_4_2_md(&exp), summary_4_2_json(&exp), figures))
}

fn joint_series(samples: &[&Sample<7>], value: impl Fn(&Sample<7>, usize) -> f64) -> Vec<Series> {
    (0..7)
        .map(|j| {
            Series::new(
                format!("joint {}", j + 1),
                samples.iter().map(|s| (s.t, value(s, j))).collect(),
            )
        })
        .collect()
}

fn figures_4_2(exp: &Experiment42, dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut out = Vec::new();
    for r in &exp.runs {
        let name = r.summary.strategy;
        // Logged at 0.1 s as the paper plots, and at every cycle for the zoom.
        let coarse: Vec<&Sample<7>> = r.run.every(0.1).collect();
        let fine: Vec<&Sample<7>> = r
            .run
            .samples
            .iter()
            .filter(|s| (4.5..=4.9).contains(&s.t))
            .collect();
        let label = strategy_label(name);
        out.push(figure(
            dir,
            &format!("exp42_{name}_joint_positions.png"),
            &Chart {
                title: &format!("Experiment 4.2, {label}: joint positions"),
                x_label: "time (s)",
                y_label: "joint angle (rad)",
                series: &joint_series(&coarse, |s, j| s.q[j]),
                x_range: None,
            },
        )?);
        out.push(figure(
            dir,
            &format!("exp42_{name}_joint_speeds.png"),
            &Chart {
                title: &format!("Experiment 4.2, {label}: joint speeds"),
                x_label: "time (s)",
                y_label: "joint speed (rad/s)",
                series: &joint_series(&coarse, |s, j| s.dq[j]),
                x_range: None,
            },
        )?);
        out.push(figure(
            dir,
            &format!("exp42_{name}_joint_speeds_zoom.png"),
            &Chart {
                title: &format!(
                    "Experiment 4.2, {label}: joint speeds, 4.5-4.9 s (every 0.01 s cycle)"
                ),
                x_label: "time (s)",
                y_label: "joint speed (rad/s)",
                series: &joint_series(&fine, |s, j| s.dq[j]),
                x_range: Some((4.5, 4.9)),
            },
        )?);
        let errors = [
            Series::new(
                "position error (m)",
                coarse
                    .iter()
                    .map(|s| (s.t, s.position_error_norm()))
                    .collect(),
            ),
            Series::new(
                "orientation error (rad)",
                coarse
                    .iter()
                    .map(|s| (s.t, s.orientation_error_norm()))
                    .collect(),
            ),
        ];
        out.push(figure(
            dir,
            &format!("exp42_{name}_tracking_errors.png"),
            &Chart {
                title: &format!("Experiment 4.2, {label}: tracking errors against the path point"),
                x_label: "time (s)",
                y_label: "error (m, rad)",
                series: &errors,
                x_range: None,
            },
        )?);
        if name == "consistent" {
            let speeds = [
                Series::new(
                    "end speed (m/s)",
                    coarse.iter().map(|s| (s.t, s.end_speed)).collect(),
                ),
                Series::new(
                    "path rate ds/dt (1 = nominal speed)",
                    coarse.iter().map(|s| (s.t, s.path_rate)).collect(),
                ),
            ];
            out.push(figure(dir, "exp42_consistent_end_speed.png", &Chart {
                title: "Experiment 4.2, singularity-consistent: the end slows down near the singularity",
                x_label: "time (s)",
                y_label: "m/s; ds/dt",
                series: &speeds,
                x_range: None,
            })?);
            let b = [Series::new(
                "b",
                coarse
                    .iter()
                    .map(|s| (s.t, s.b.unwrap_or(f64::NAN)))
                    .collect(),
            )];
            out.push(figure(dir, "exp42_consistent_b.png", &Chart {
                title: "Experiment 4.2, singularity-consistent: the scalar b of dq = b f(q), ds = b det(J J^T)",
                x_label: "time (s)",
                y_label: "b",
                series: &b,
                x_range: None,
            })?);
        }
    }
    let sigma: Vec<Series> = exp
        .runs
        .iter()
        .map(|r| {
            Series::new(
                strategy_label(r.summary.strategy),
                r.run.every(0.1).map(|s| (s.t, s.sigma_min)).collect(),
            )
        })
        .collect();
    out.push(figure(
        dir,
        "exp42_sigma_min.png",
        &Chart {
            title: "Experiment 4.2: smallest singular value of J (singular region: below 0.1)",
            x_label: "time (s)",
            y_label: "sigma_min",
            series: &sigma,
            x_range: None,
        },
    )?);
    Ok(out)
}

fn strategy_label(name: &str) -> &'static str {
    match name {
        "none" => "no avoidance (pseudo-inverse)",
        "dls" => "damped least squares",
        "redundancy" => "redundancy (null-space gradient)",
        "consistent" => "singularity-consistent",
        _ => "strategy",
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or("never".into(), |v| format!("{v:.2}"))
}

fn summary_4_2_md(exp: &Experiment42) -> String {
    let c = &exp.config;
    let mut s = String::from("\n## Experiment 4.2: singularity avoidance\n\n");
    let _ = writeln!(
        s,
        "From home, +z at {} m/s for {} s, then -z for {} s, orientation held; control cycle {} s; \
         {}; joint speed limits: {}; joint limits {}. Singular region: sigma_min < {}.\n",
        c.speed,
        c.leg_duration,
        c.leg_duration,
        c.dt,
        match c.feedback {
            Feedback::OpenLoop =>
                "open-loop rates from the desired end velocity (the paper's equations)".to_string(),
            Feedback::ClosedLoop { gain } => format!("closed-loop error feedback, gain {gain} 1/s"),
        },
        if c.speed_limits.is_some() {
            "Kinova's"
        } else {
            "none (as the paper)"
        },
        if c.joint_limits {
            "enforced"
        } else {
            "not enforced"
        },
        c.eps,
    );
    s.push_str("| strategy | enters singular region (s) | class | first joint speed over 10 rad/s (s) | peak joint speed (rad/s) | max position error (m) | max orientation error (rad) | completed | duration (s) |\n|---|---|---|---|---|---|---|---|---|\n");
    for StrategyRun { summary: r, .. } in &exp.runs {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.3} (joint {} at {:.2} s) | {:.4} | {:.4} | {} | {:.2} |",
            r.strategy,
            opt(r.singular_entry_s),
            r.singular_class.map_or("-", |c| c.name()),
            opt(r.first_blow_up_s),
            r.peak_joint_speed_rad_s,
            r.peak_joint + 1,
            r.peak_joint_speed_t_s,
            r.max_position_error_m,
            r.max_orientation_error_rad,
            r.completed,
            r.duration_s,
        );
    }
    s.push_str(
        "\nThe class is the nearest class of the derived singularity analysis at the configuration \
         of smallest sigma_min. Against the paper (without avoidance the arm reaches an external \
         singularity, joint 4 near pi, at about 4.65 s and the joint speeds explode; DLS keeps the \
         joint speeds under about 1.5 rad/s with some tracking error; the singularity-consistent \
         method enters the region at about 4.1 s, stays smooth and on the path by slowing down): \
         see docs/avoidance.md for the comparison and the reasons where the figures differ. \
         `none` and `redundancy` after the singular crossing are chaotic (their figures change with \
         rounding); the stable facts are the blow-up time and the joint.\n",
    );
    s
}

fn summary_4_2_json(exp: &Experiment42) -> Value {
    let mut m = serde_json::Map::new();
    for StrategyRun { summary: r, .. } in &exp.runs {
        m.insert(
            r.strategy.into(),
            json!({
                "singular_entry_s": r.singular_entry_s,
                "singular_class": r.singular_class.map(|c| c.name()),
                "peak_joint_speed_rad_s": finite(r.peak_joint_speed_rad_s),
                "peak_joint": r.peak_joint + 1,
                "max_position_error_m": finite(r.max_position_error_m),
                "max_orientation_error_rad": finite(r.max_orientation_error_rad),
                "completed": r.completed,
                "duration_s": r.duration_s,
                "min_sigma_min": finite(r.min_sigma_min),
                "outcome": r.outcome.name(),
                "first_blow_up_s": r.first_blow_up_s,
            }),
        );
    }
    Value::Object(m)
}
