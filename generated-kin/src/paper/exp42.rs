//! The paper's experiment 4.2 on the JACO2: from the home configuration the end moves along
//! +z at 0.1 m/s for 7.5 s, then along -z for 7.5 s (the turn tied to time: the top of the
//! path lies outside the workspace), orientation held, control cycle 0.01 s; every strategy
//! is run and summarised.

use crate::arms::{Jaco2, jaco2_home};
use crate::avoid::follower::{
    Feedback, Follower, FollowerConfig, FollowerError, Outcome, Run, Turns,
};
use crate::avoid::path::{LinePath, PathError, Segment};
use crate::avoid::strategy::Strategy;
use crate::singularity::SingularClass;

/// Kinova's joint-speed limits of the JACO2, rad/s: 36 deg/s for joints 1-4, 48 deg/s for
/// joints 5-7 (the paper's simulations do not use them).
pub const KINOVA_SPEED_LIMITS: [f64; 7] = {
    let a = 36.0 * core::f64::consts::PI / 180.0;
    let b = 48.0 * core::f64::consts::PI / 180.0;
    [a, a, a, a, b, b, b]
};

/// The nearest singular class of a JACO2 configuration, from the compiler's derived
/// predicates: the class whose conditions' factors are closest to zero
/// ([`crate::SingularityReport::nearest`]).
pub fn singular_class(q: &[f64; 7]) -> Option<SingularClass> {
    use crate::Singularities;
    let mut factors = [0.0; 16];
    Jaco2
        .singularity_report(q, &mut factors)
        .nearest()
        .map(|(c, _)| c)
}

/// Settings of experiment 4.2 (defaults: the paper's).
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment42Config {
    /// Start configuration, radians (default: [`jaco2_home`]).
    pub home: [f64; 7],
    /// End speed, m/s (default 0.1).
    pub speed: f64,
    /// Duration of each leg (up, then down), seconds (default 7.5).
    pub leg_duration: f64,
    /// Control period, seconds (default 0.01).
    pub dt: f64,
    /// Open loop (default, the paper's) or closed loop.
    pub feedback: Feedback,
    /// Joint-speed limits, rad/s (default `None`, as the paper's simulations; Kinova's are
    /// [`KINOVA_SPEED_LIMITS`]).
    pub speed_limits: Option<[f64; 7]>,
    /// Clamp to the joint limits (default `true`).
    pub joint_limits: bool,
    /// The singular region is `sigma_min < eps` (default 0.1).
    pub eps: f64,
    /// Time budget, seconds (default 30: twice the nominal duration).
    pub time_budget: f64,
    /// The strategies, in order (default: [`Strategy::all_default`]).
    pub strategies: Vec<Strategy>,
}

impl Default for Experiment42Config {
    fn default() -> Self {
        Experiment42Config {
            home: jaco2_home(),
            speed: 0.1,
            leg_duration: 7.5,
            dt: 0.01,
            feedback: Feedback::OpenLoop,
            speed_limits: None,
            joint_limits: true,
            eps: 0.1,
            time_budget: 30.0,
            strategies: Strategy::all_default().to_vec(),
        }
    }
}

/// One strategy's row of the summary table (`summary.json`'s `experiment_4_2` entries).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// `"none"`, `"dls"`, `"redundancy"` or `"consistent"`.
    pub strategy: &'static str,
    /// First time `sigma_min < eps`, seconds; `None` if never.
    pub singular_entry_s: Option<f64>,
    /// The nearest class ([`singular_class`]) at the configuration of smallest `sigma_min`;
    /// `None` if the region was never entered.
    pub singular_class: Option<SingularClass>,
    /// Smallest `sigma_min` over the run, and when.
    pub min_sigma_min: f64,
    /// Time of [`Summary::min_sigma_min`], seconds.
    pub min_sigma_t_s: f64,
    /// `max_t max_i |dq_i|`, rad/s.
    pub peak_joint_speed_rad_s: f64,
    /// The joint (0-based) and time of the peak.
    pub peak_joint: usize,
    /// Time of the peak, seconds.
    pub peak_joint_speed_t_s: f64,
    /// Largest `|p_d - p|` against the path point at the current path parameter, metres.
    pub max_position_error_m: f64,
    /// Largest `|log(R_d R^T)|`, radians.
    pub max_orientation_error_rad: f64,
    /// The path parameter reached the end within the time budget.
    pub completed: bool,
    /// When the run ended (at completion if completed), seconds.
    pub duration_s: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// The path parameter reached at the end of the run, seconds.
    pub final_path_parameter_s: f64,
    /// The path's nominal duration (after time-tied cuts), seconds.
    pub path_duration_s: f64,
    /// Cycles flagged as blow-ups (a joint above the follower's `blow_up_speed`).
    pub blow_up_cycles: usize,
    /// The first of them, seconds; `None` if none.
    pub first_blow_up_s: Option<f64>,
    /// Cycles with joints clamped at a position limit.
    pub joint_limit_cycles: usize,
    /// Cycles scaled down by the speed limits.
    pub speed_limited_cycles: usize,
    /// The joint-speed limits used, rad/s (`None`: none).
    pub speed_limits_rad_s: Option<Vec<f64>>,
    /// The feedback used.
    pub feedback: Feedback,
    /// Whether joint position limits were enforced.
    pub joint_limits: bool,
}

impl Summary {
    /// The summary of `run` with the singular region `sigma_min < eps` and the classifier
    /// `classify`.
    pub fn of<const N: usize>(
        run: &Run<N>,
        eps: f64,
        classify: impl Fn(&[f64; N]) -> Option<SingularClass>,
    ) -> Summary {
        let entry = run.samples.iter().find(|s| s.sigma_min < eps);
        let mut min_sigma = (f64::INFINITY, 0.0);
        let mut min_sigma_q = None;
        let mut peak = (0.0, 0, 0.0);
        let (mut max_p, mut max_o) = (0.0f64, 0.0f64);
        let (mut blow, mut lim, mut spd) = (0, 0, 0);
        for s in &run.samples {
            if s.sigma_min < min_sigma.0 {
                min_sigma = (s.sigma_min, s.t);
                min_sigma_q = Some(s.q);
            }
            let (v, j) = s.peak_joint_speed();
            if v > peak.0 || v.is_nan() {
                peak = (v, j, s.t);
            }
            max_p = max_p.max(s.position_error_norm());
            max_o = max_o.max(s.orientation_error_norm());
            blow += usize::from(s.events.blow_up);
            lim += usize::from(s.events.joint_limited);
            spd += usize::from(s.events.speed_scaled);
        }
        Summary {
            strategy: run.strategy.name(),
            singular_entry_s: entry.map(|s| s.t),
            // Classified where the arm comes closest to singular, not where it crosses eps:
            // the region sigma_min < eps is wide, and at its edge every class is far.
            singular_class: entry.and(min_sigma_q).and_then(|q| classify(&q)),
            min_sigma_min: min_sigma.0,
            min_sigma_t_s: min_sigma.1,
            peak_joint_speed_rad_s: peak.0,
            peak_joint: peak.1,
            peak_joint_speed_t_s: peak.2,
            max_position_error_m: max_p,
            max_orientation_error_rad: max_o,
            completed: run.outcome.completed(),
            duration_s: run.outcome.time(),
            outcome: run.outcome,
            final_path_parameter_s: run.samples.last().map_or(0.0, |s| s.s),
            path_duration_s: run.path.duration(),
            blow_up_cycles: blow,
            first_blow_up_s: run.samples.iter().find(|s| s.events.blow_up).map(|s| s.t),
            joint_limit_cycles: lim,
            speed_limited_cycles: spd,
            speed_limits_rad_s: run.config.speed_limits.map(|l| l.to_vec()),
            feedback: run.config.feedback,
            joint_limits: run.config.joint_limits,
        }
    }
}

/// One strategy's run and summary.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyRun {
    /// Every control cycle (subsample with [`Run::every`]).
    pub run: Run<7>,
    /// The summary row.
    pub summary: Summary,
}

/// The result of experiment 4.2.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment42 {
    /// The settings used.
    pub config: Experiment42Config,
    /// The path (before any time-tied cut).
    pub path: LinePath,
    /// One entry per strategy, in the order of the config.
    pub runs: Vec<StrategyRun>,
}

/// Why the experiment could not run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExperimentError {
    /// The path was refused.
    Path(PathError),
    /// A follower was refused.
    Follower(FollowerError),
}

impl core::fmt::Display for ExperimentError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ExperimentError::Path(e) => write!(f, "path: {e}"),
            ExperimentError::Follower(e) => write!(f, "follower: {e}"),
        }
    }
}

impl std::error::Error for ExperimentError {}

/// The path of experiment 4.2 from `start`: up at `speed` for `leg` seconds, then down.
pub fn experiment_path(
    start: &crate::Pose<f64>,
    speed: f64,
    leg: f64,
) -> Result<LinePath, PathError> {
    let seg = |vz: f64| Segment {
        velocity: [0.0, 0.0, vz],
        angular_velocity: [0.0; 3],
        duration: leg,
    };
    LinePath::new(start, vec![seg(speed), seg(-speed)])
}

/// Runs experiment 4.2 with every strategy of `config`.
///
/// Errors: a bad setting (non-positive speed, period or budget, a bad limit).
pub fn run_experiment_4_2(config: &Experiment42Config) -> Result<Experiment42, ExperimentError> {
    let arm = Jaco2;
    let start = Jaco2::fk(&config.home);
    let path = experiment_path(&start, config.speed, config.leg_duration)
        .map_err(ExperimentError::Path)?;
    let follower_config = FollowerConfig {
        dt: config.dt,
        feedback: config.feedback,
        speed_limits: config.speed_limits,
        joint_limits: config.joint_limits,
        time_budget: Some(config.time_budget),
        turns: Turns::AtTime,
        ..FollowerConfig::default()
    };
    let mut runs = Vec::with_capacity(config.strategies.len());
    for strategy in &config.strategies {
        let follower = Follower::new(&arm, path.clone(), config.home, *strategy, follower_config)
            .map_err(ExperimentError::Follower)?;
        let run = follower.run();
        let summary = Summary::of(&run, config.eps, singular_class);
        runs.push(StrategyRun { run, summary });
    }
    Ok(Experiment42 {
        config: config.clone(),
        path,
        runs,
    })
}
