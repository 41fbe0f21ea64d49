//! Experiment 4.1 of `dhkin reproduce`: the end moves along the base y axis at 0.1 m/s for 3 s
//! with the orientation held; every point is solved by the analytic method (Algorithm 1) and the
//! numerical one (Algorithm 2), each seeded by its previous solution.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use generated_kin::paper::exp41::{
    Experiment41, Experiment41Config, Method41, experiment_4_1 as run_41,
};
use serde_json::{Value, json};

use super::section::{finite, progress};
use crate::error::Error;
use crate::figures::{Chart, Series, figure};

/// Runs the experiment (31 points at 0.1 s, and the paper's 200-point variant), draws the
/// figures (the paper's Figures 4-6), returns the Markdown section, the JSON object and the
/// figure paths.
pub fn experiment_4_1(dir: &Path) -> Result<(String, Value, Vec<PathBuf>), Error> {
    let exp = run_41(&Experiment41Config::default());
    progress("experiment 4.1: the 200-point variant");
    let exp200 = run_41(&Experiment41Config::paper_200());
    let mut figures = Vec::new();
    for method in Method41::ALL {
        let series: Vec<Series> = (0..7)
            .map(|j| Series::new(format!("joint {}", j + 1), exp.joint_trajectory(method, j)))
            .collect();
        let name = method.name();
        figures.push(figure(
            dir,
            &format!("exp41_{name}_joints.png"),
            &Chart {
                title: &format!("Experiment 4.1, {name} IK: joint trajectories"),
                x_label: "time (s)",
                y_label: "joint angle (rad)",
                series: &series,
                x_range: None,
            },
        )?);
    }
    let both = |f: fn(&Experiment41, Method41) -> Vec<(f64, f64)>| -> Vec<Series> {
        Method41::ALL
            .iter()
            .map(|&m| Series::new(m.name(), f(&exp, m)))
            .collect()
    };
    figures.push(figure(
        dir,
        "exp41_position_errors.png",
        &Chart {
            title: "Experiment 4.1: position error of each solution",
            x_label: "time (s)",
            y_label: "position error (m)",
            series: &both(Experiment41::position_errors),
            x_range: None,
        },
    )?);
    figures.push(figure(
        dir,
        "exp41_orientation_errors.png",
        &Chart {
            title: "Experiment 4.1: orientation error of each solution",
            x_label: "time (s)",
            y_label: "orientation error (rad)",
            series: &both(Experiment41::orientation_errors),
            x_range: None,
        },
    )?);

    let mut md = String::from("## Experiment 4.1: inverse kinematics along a line\n\n");
    let c = &exp.config;
    let _ = writeln!(
        md,
        "From home, the end moves along the base y axis at {:.2} m/s for {} s, orientation held; \
         {} points (every {:.2} s), each solved by both methods seeded by the previous solution. \
         Solve times are measured here, in release builds of the solvers (the paper: 1.4 ms \
         analytic, 2.1 ms numerical, in MATLAB).\n",
        c.velocity.iter().map(|v| v * v).sum::<f64>().sqrt(),
        c.duration_s,
        c.points,
        c.period_s(),
    );
    md.push_str("| method | points solved | mean position error (m) | max position error (m) | mean orientation error (rad) | max orientation error (rad) | mean solve (us) | 200-point variant: mean solve (us) |\n|---|---|---|---|---|---|---|---|\n");
    let mut json = serde_json::Map::new();
    for method in Method41::ALL {
        let (s, s200) = (exp.summary(method), exp200.summary(method));
        let _ = writeln!(
            md,
            "| {} | {}/{} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.1} | {:.1} |",
            method.name(),
            s.successes,
            s.points,
            s.mean_position_error_m,
            s.max_position_error_m,
            s.mean_orientation_error_rad,
            s.max_orientation_error_rad,
            s.mean_solve_us,
            s200.mean_solve_us,
        );
        json.insert(
            method.name().into(),
            json!({
                "mean_position_error_m": finite(s.mean_position_error_m),
                "max_position_error_m": finite(s.max_position_error_m),
                "mean_orientation_error_rad": finite(s.mean_orientation_error_rad),
                "max_orientation_error_rad": finite(s.max_orientation_error_rad),
                "mean_solve_us": finite(s.mean_solve_us),
                "median_solve_us": finite(s.median_solve_us),
                "points": s.points,
                "successes": s.successes,
                "max_joint_step_rad": finite(s.max_joint_step_rad),
                "points_200": {
                    "successes": s200.successes,
                    "mean_solve_us": finite(s200.mean_solve_us),
                    "max_position_error_m": finite(s200.max_position_error_m),
                },
            }),
        );
    }
    Ok((md, Value::Object(json), figures))
}
