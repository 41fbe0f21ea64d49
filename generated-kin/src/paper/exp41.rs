//! The paper's experiment 4.1 on the JACO2: from the home configuration the end moves along the
//! base y axis at 0.1 m/s for 3 s with the orientation held, sampled every 0.1 s (31 points,
//! the start included; or the paper's 200-point variant of the same path), and every point is
//! solved by both methods, each seeded by its own previous solution:
//!
//! - analytic: Algorithm 1 ([`AnalyticIk::search`]) with the motion cost from the method's
//!   previous solution;
//! - numeric: Algorithm 2 ([`solve_numeric`]) from the method's previous solution.
//!
//! Per point: the time, the target, and for each method the joints, the residual position and
//! orientation errors (recomputed by the generated forward kinematics from the reported joints,
//! against the unprojected target) and the measured solve time. Per method: mean and max of
//! both errors, mean solve time, successes. No plotting here: the series accessors give what
//! the figures need. (The paper reports both methods accurate, mean 1.4 ms analytic and 2.1 ms
//! numerical, in MATLAB.)

use std::time::Instant;

use crate::arms::{Jaco2, jaco2_home};
use crate::ik::{
    AnalyticIk, Cost, IkError, IkSolution, NumericOptions, SearchOptions, solve_numeric,
};
use crate::kinematics::Kinematics;
use crate::pose::Pose;
use crate::pose_error::pose_residuals;

/// Settings of experiment 4.1 (defaults: the paper's, 31 points).
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment41Config {
    /// The start configuration, radians (default: the home configuration, [`jaco2_home`]).
    pub start: [f64; 7],
    /// The end's velocity in base coordinates, m/s (default `[0, 0.1, 0]`).
    pub velocity: [f64; 3],
    /// Duration of the motion, s (default 3).
    pub duration_s: f64,
    /// Number of points, the start and the end included, evenly spaced in time:
    /// `t_k = duration_s * k / (points - 1)`. Default 31 (the 0.1 s control period);
    /// [`Experiment41Config::paper_200`] takes 200. One point: the start only.
    pub points: usize,
    /// Algorithm 1's cost (default: the motion cost with unit weights).
    pub cost: Cost,
    /// Algorithm 1's parameters (default [`SearchOptions::default`]).
    pub search: SearchOptions,
    /// Algorithm 2's parameters (default [`NumericOptions::default`]).
    pub numeric: NumericOptions,
    /// Each solve is timed this many times (from the same previous solution) and the median is
    /// reported, against noise on a shared machine. Default 1; 0 counts as 1.
    pub timing_repeats: usize,
}

impl Default for Experiment41Config {
    fn default() -> Self {
        Experiment41Config {
            start: jaco2_home(),
            velocity: [0.0, 0.1, 0.0],
            duration_s: 3.0,
            points: Experiment41Config::POINTS,
            cost: Cost::default(),
            search: SearchOptions::default(),
            numeric: NumericOptions::default(),
            timing_repeats: 1,
        }
    }
}

impl Experiment41Config {
    /// The paper's sampling: 3 s at a 0.1 s control period, the start included.
    pub const POINTS: usize = 31;
    /// The point count of the paper's dense variant.
    pub const PAPER_DENSE_POINTS: usize = 200;

    /// The same path with the paper's 200 points.
    pub fn paper_200() -> Self {
        Experiment41Config {
            points: Experiment41Config::PAPER_DENSE_POINTS,
            ..Experiment41Config::default()
        }
    }

    /// The time between two points, s (0 for a single point).
    pub fn period_s(&self) -> f64 {
        if self.points > 1 {
            self.duration_s / (self.points - 1) as f64
        } else {
            0.0
        }
    }

    /// The time of point `k`, s.
    pub fn time(&self, k: usize) -> f64 {
        if self.points > 1 {
            self.duration_s * k as f64 / (self.points - 1) as f64
        } else {
            0.0
        }
    }

    /// The target at time `t`: the start pose moved by `velocity * t`, orientation held.
    pub fn target(&self, start_pose: &Pose<f64>, t: f64) -> Pose<f64> {
        let mut target = *start_pose;
        for (p, v) in target.translation.iter_mut().zip(&self.velocity) {
            *p += v * t;
        }
        target
    }
}

/// One of the two methods of the experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method41 {
    /// Algorithm 1, the search over theta3.
    Analytic,
    /// Algorithm 2, the pseudo-inverse iteration.
    Numeric,
}

impl Method41 {
    /// Both, in the order of the paper's figures.
    pub const ALL: [Method41; 2] = [Method41::Analytic, Method41::Numeric];

    /// `"analytic"` or `"numeric"` (the keys of the summary files).
    pub fn name(self) -> &'static str {
        match self {
            Method41::Analytic => "analytic",
            Method41::Numeric => "numeric",
        }
    }
}

/// One method's result at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodPoint {
    /// Whether the solver returned a solution.
    pub ok: bool,
    /// The joints, radians: the solution; when not ok, the closest candidate, or the previous
    /// configuration if there is none.
    pub q: [f64; 7],
    /// `|p_target - p(q)|`, metres (by `Jaco2::fk`).
    pub position_error_m: f64,
    /// The rotation angle of `R_target R(q)^T`, radians.
    pub orientation_error_rad: f64,
    /// The measured solve time, microseconds (the median of the timing repeats).
    pub solve_us: f64,
    /// Theta3 samples (analytic) or iterations (numeric); of the closest candidate when not ok.
    pub iterations: usize,
    /// The solver's error, when not ok.
    pub error: Option<IkError<7>>,
}

/// One point of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Point41 {
    /// Time, s.
    pub t: f64,
    /// The target pose (`world_T_tool`).
    pub target: Pose<f64>,
    /// Algorithm 1's result.
    pub analytic: MethodPoint,
    /// Algorithm 2's result.
    pub numeric: MethodPoint,
}

impl Point41 {
    /// The result of `method`.
    pub fn of(&self, method: Method41) -> &MethodPoint {
        match method {
            Method41::Analytic => &self.analytic,
            Method41::Numeric => &self.numeric,
        }
    }
}

/// One method's summary over the path (every point counted; a failed point with its candidate).
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSummary {
    /// Points solved.
    pub points: usize,
    /// Points with a solution.
    pub successes: usize,
    /// Mean position error, metres.
    pub mean_position_error_m: f64,
    /// Largest position error, metres.
    pub max_position_error_m: f64,
    /// Mean orientation error, radians.
    pub mean_orientation_error_rad: f64,
    /// Largest orientation error, radians.
    pub max_orientation_error_rad: f64,
    /// Mean solve time, microseconds.
    pub mean_solve_us: f64,
    /// Median solve time, microseconds.
    pub median_solve_us: f64,
    /// Largest solve time, microseconds.
    pub max_solve_us: f64,
    /// Mean theta3 samples / iterations.
    pub mean_iterations: f64,
    /// The largest change of any joint between consecutive points (the start configuration
    /// before the first), radians: plain differences of the reported values, which are
    /// continuous along a path (no unwrapping needed).
    pub max_joint_step_rad: f64,
}

impl MethodSummary {
    fn of(start: &[f64; 7], results: &[&MethodPoint]) -> MethodSummary {
        let n = results.len();
        let mean = |f: &dyn Fn(&MethodPoint) -> f64| {
            if n == 0 {
                0.0
            } else {
                results.iter().map(|r| f(r)).sum::<f64>() / n as f64
            }
        };
        let max = |f: &dyn Fn(&MethodPoint) -> f64| {
            results.iter().map(|r| f(r)).fold(0.0, |a: f64, b| {
                if b.is_nan() || a.is_nan() {
                    f64::NAN
                } else {
                    a.max(b)
                }
            })
        };
        let mut times: Vec<f64> = results.iter().map(|r| r.solve_us).collect();
        times.sort_by(f64::total_cmp);
        let mut previous = start;
        let mut max_step = 0.0f64;
        for r in results {
            let step =
                r.q.iter()
                    .zip(previous)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            max_step = max_step.max(step);
            previous = &r.q;
        }
        MethodSummary {
            points: n,
            successes: results.iter().filter(|r| r.ok).count(),
            mean_position_error_m: mean(&|r| r.position_error_m),
            max_position_error_m: max(&|r| r.position_error_m),
            mean_orientation_error_rad: mean(&|r| r.orientation_error_rad),
            max_orientation_error_rad: max(&|r| r.orientation_error_rad),
            mean_solve_us: mean(&|r| r.solve_us),
            median_solve_us: times.get(n / 2).copied().unwrap_or(0.0),
            max_solve_us: times.last().copied().unwrap_or(0.0),
            mean_iterations: mean(&|r| r.iterations as f64),
            max_joint_step_rad: max_step,
        }
    }
}

/// The result of experiment 4.1.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment41 {
    /// The settings it ran with.
    pub config: Experiment41Config,
    /// The start pose, `Jaco2::fk(config.start)`.
    pub start_pose: Pose<f64>,
    /// Every point, in time order.
    pub points: Vec<Point41>,
    /// Algorithm 1's summary.
    pub analytic: MethodSummary,
    /// Algorithm 2's summary.
    pub numeric: MethodSummary,
}

impl Experiment41 {
    /// The summary of `method`.
    pub fn summary(&self, method: Method41) -> &MethodSummary {
        match method {
            Method41::Analytic => &self.analytic,
            Method41::Numeric => &self.numeric,
        }
    }

    /// `(t, q_joint)` of `method` over the path (`joint` 0-based; empty if out of range).
    pub fn joint_trajectory(&self, method: Method41, joint: usize) -> Vec<(f64, f64)> {
        if joint >= 7 {
            return Vec::new();
        }
        self.series(method, |m| m.q[joint])
    }

    /// `(t, position error m)` of `method`.
    pub fn position_errors(&self, method: Method41) -> Vec<(f64, f64)> {
        self.series(method, |m| m.position_error_m)
    }

    /// `(t, orientation error rad)` of `method`.
    pub fn orientation_errors(&self, method: Method41) -> Vec<(f64, f64)> {
        self.series(method, |m| m.orientation_error_rad)
    }

    /// `(t, solve time us)` of `method`.
    pub fn solve_times(&self, method: Method41) -> Vec<(f64, f64)> {
        self.series(method, |m| m.solve_us)
    }

    fn series(&self, method: Method41, f: impl Fn(&MethodPoint) -> f64) -> Vec<(f64, f64)> {
        self.points.iter().map(|p| (p.t, f(p.of(method)))).collect()
    }
}

/// Runs experiment 4.1 (see the module documentation). Never panics: a point a method cannot
/// solve is recorded with `ok = false` (and the method's next point starts from its last
/// solution).
pub fn experiment_4_1(config: &Experiment41Config) -> Experiment41 {
    let ik = AnalyticIk::jaco2();
    let start_pose = Jaco2.fk(&config.start);
    let repeats = config.timing_repeats.max(1);
    let (mut prev_a, mut prev_n) = (config.start, config.start);
    let mut points = Vec::with_capacity(config.points);
    for k in 0..config.points {
        let t = config.time(k);
        let target = config.target(&start_pose, t);
        let analytic = timed(repeats, &target, &mut prev_a, |prev| {
            ik.search(&target, Some(prev), &config.cost, &config.search)
        });
        let numeric = timed(repeats, &target, &mut prev_n, |prev| {
            solve_numeric(&Jaco2, &target, prev, &config.numeric)
        });
        points.push(Point41 {
            t,
            target,
            analytic,
            numeric,
        });
    }
    let summary = |method: Method41| {
        let results: Vec<&MethodPoint> = points.iter().map(|p| p.of(method)).collect();
        MethodSummary::of(&config.start, &results)
    };
    Experiment41 {
        analytic: summary(Method41::Analytic),
        numeric: summary(Method41::Numeric),
        config: config.clone(),
        start_pose,
        points,
    }
}

/// Solves `repeats` times from `previous` (timing each), records the first result, and moves
/// `previous` to the solution when there is one.
fn timed(
    repeats: usize,
    target: &Pose<f64>,
    previous: &mut [f64; 7],
    solve: impl Fn(&[f64; 7]) -> Result<IkSolution<7>, IkError<7>>,
) -> MethodPoint {
    let mut times = Vec::with_capacity(repeats);
    let mut result = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let r = solve(previous);
        times.push(start.elapsed().as_secs_f64() * 1e6);
        result.get_or_insert(r);
    }
    times.sort_by(f64::total_cmp);
    let solve_us = times.get(times.len() / 2).copied().unwrap_or(0.0);
    let (ok, q, iterations, error) = match result {
        Some(Ok(s)) => (true, s.q, s.iterations, None),
        Some(Err(e)) => {
            let (q, iterations) = e.closest().map_or((*previous, 0), |c| (c.q, c.iterations));
            (false, q, iterations, Some(e))
        }
        None => (false, *previous, 0, None),
    };
    if ok {
        *previous = q;
    }
    let (position_error_m, orientation_error_rad) = pose_residuals(target, &Jaco2.fk(&q));
    MethodPoint {
        ok,
        q,
        position_error_m,
        orientation_error_rad,
        solve_us,
        iterations,
        error,
    }
}
