//! The resolved-rate path follower: one control cycle at a time, a strategy turns the desired
//! end motion into joint rates, which are integrated over the control period.
//!
//! Each cycle at time `t_k = k dt`, state `(q_k, s_k)`:
//! 1. `fk` and `J` at `q_k`, `J = L Q`, `sigma_min`, `det(J J^T)`;
//! 2. the path point at `s_k` (`s_k = t_k` for the time-driven strategies) and the pose error
//!    `e = [p_d - p; log(R_d R^T)]`;
//! 3. the reference twist: open loop `x' = x_d'(s_k)` (the paper's equations, the default) or
//!    closed loop `x' = x_d'(s_k) + K e` ([`Feedback::ClosedLoop`]);
//! 4. the strategy's rates (`dq`, and for `consistent` also `ds/dt`); the time-driven
//!    strategies scale `dq` uniformly (same direction) so that no joint exceeds its speed
//!    limit, if limits are configured; `consistent` bounds its `b` instead;
//! 5. `q_{k+1} = q_k + dq dt` (explicit Euler), clamped to the joint limits if enabled;
//!    `consistent` also moves `s_{k+1} = s_k + ds dt`, never past the end of the current
//!    segment, and halves the step while its predicted error against the path point at
//!    `s_{k+1}` exceeds the step tolerance and the current error.
//!
//! Every cycle is logged as a [`Sample`] of the state at `t_k` with the rates applied over
//! `[t_k, t_k + dt]`. Nothing allocates per cycle (the log is reserved up front).

use super::JacobianDerivatives;
use super::path::{LinePath, PathPoint};
use super::sigma::{Lq, SigmaMin};
use super::strategy::{self, RateError, Strategy};
use crate::pose::Pose;
use crate::pose_error::{Mat3, norm3, pose_error};
use crate::table::JointLimits;

/// Error feedback of the reference twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Feedback {
    /// `x' = x_d'`: joint rates from the desired end velocity only (the paper's equations).
    /// Errors are never corrected; they stay as large as the strategy leaves them.
    OpenLoop,
    /// `x' = x_d' + gain * e`, `e = [p_d - p; log(R_d R^T)]`: position and orientation errors
    /// decay with time constant `1/gain` where the strategy tracks exactly (`gain` in 1/s;
    /// `gain * dt < 2` for stability; 10 is a good value at `dt = 0.01`). For `consistent`
    /// the gain is per unit of path parameter: `de/ds = -gain e`, so the correction slows
    /// down with the path near a singularity.
    ClosedLoop {
        /// `K`, 1/s.
        gain: f64,
    },
}

/// When a path's segment ends for the singularity-consistent method (time-driven strategies
/// reach every segment end at its nominal time either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Turns {
    /// A segment ends where the path parameter reaches its end.
    AtParameter,
    /// A segment also ends at its nominal end time: at `t = T_k` the path is cut at the
    /// current `s` and the next segment starts there (the paper's experiment 4.2: the turn is
    /// tied to time because the top of the path is outside the workspace).
    AtTime,
}

/// Settings of the follower.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerConfig<const N: usize> {
    /// Control period, seconds (default 0.01).
    pub dt: f64,
    /// Open loop (default) or closed loop.
    pub feedback: Feedback,
    /// Joint-speed limits, rad/s (`None`, the default: unlimited, as in the paper's simulations).
    pub speed_limits: Option<[f64; N]>,
    /// Clamp the joints to the arm's position limits (default `true`).
    pub joint_limits: bool,
    /// Stop after this much time, seconds; `None` (default): twice the path's duration.
    pub time_budget: Option<f64>,
    /// A joint speed above this (rad/s) is flagged as a blow-up in the log (default 10).
    pub blow_up_speed: f64,
    /// Turn rule for `consistent` (default [`Turns::AtParameter`]).
    pub turns: Turns,
}

impl<const N: usize> Default for FollowerConfig<N> {
    fn default() -> Self {
        FollowerConfig {
            dt: 0.01,
            feedback: Feedback::OpenLoop,
            speed_limits: None,
            joint_limits: true,
            time_budget: None,
            blow_up_speed: 10.0,
            turns: Turns::AtParameter,
        }
    }
}

/// Why a follower could not be set up.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FollowerError {
    /// `dt` not finite and positive.
    BadPeriod(f64),
    /// A speed limit not finite and positive.
    BadSpeedLimit {
        /// Joint index.
        joint: usize,
    },
    /// A non-finite start configuration.
    BadStart {
        /// Joint index.
        joint: usize,
    },
    /// A strategy parameter out of range (non-finite or negative gain, eps or dq_max).
    BadParameter(&'static str),
    /// With joint limits enforced, a start value outside its joint's limits: the first
    /// cycle would jump into the limits at any speed.
    StartOutsideLimits {
        /// Joint index.
        joint: usize,
        /// The start value.
        value: f64,
        /// The joint's limits.
        lower: f64,
        /// The joint's limits.
        upper: f64,
    },
}

impl core::fmt::Display for FollowerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FollowerError::BadPeriod(dt) => {
                write!(f, "control period {dt} must be finite and positive")
            }
            FollowerError::BadSpeedLimit { joint } => {
                write!(
                    f,
                    "speed limit of joint {joint} must be finite and positive"
                )
            }
            FollowerError::BadStart { joint } => {
                write!(f, "start value of joint {joint} is not finite")
            }
            FollowerError::BadParameter(p) => write!(f, "parameter {p} is out of range"),
            FollowerError::StartOutsideLimits {
                joint,
                value,
                lower,
                upper,
            } => write!(
                f,
                "start value {value} of joint {joint} is outside its limits [{lower}, {upper}]"
            ),
        }
    }
}

impl std::error::Error for FollowerError {}

/// What happened in one cycle besides the rates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Events {
    /// The rates were scaled down to respect the joint-speed limits (time-driven strategies).
    pub speed_scaled: bool,
    /// A joint was clamped at a position limit.
    pub joint_limited: bool,
    /// Some joint speed exceeded [`FollowerConfig::blow_up_speed`].
    pub blow_up: bool,
    /// Step halvings of `consistent`'s step control.
    pub halvings: u32,
}

/// One control cycle's log entry: the state at `t` and the rates applied over `[t, t + dt]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time, seconds.
    pub t: f64,
    /// Path parameter (nominal time), seconds.
    pub s: f64,
    /// Joint values, radians.
    pub q: [f64; N],
    /// Joint rates applied, rad/s (zero in the final entry).
    pub dq: [f64; N],
    /// End position, metres.
    pub position: [f64; 3],
    /// End orientation, x-y-z Euler angles (`R = Rx(a) Ry(b) Rz(c)`), radians.
    pub euler_xyz: [f64; 3],
    /// The path point at `s`, metres.
    pub target_position: [f64; 3],
    /// The path orientation at `s`, x-y-z Euler angles, radians.
    pub target_euler_xyz: [f64; 3],
    /// `p_d - p`, metres (world frame).
    pub position_error: [f64; 3],
    /// `log(R_d R^T)`, radians (world-frame rotation vector).
    pub orientation_error: [f64; 3],
    /// `sigma_min(J)`.
    pub sigma_min: f64,
    /// `det(J J^T)`.
    pub det_jjt: f64,
    /// `lambda^2` applied (`dls`), 0 otherwise.
    pub damping: f64,
    /// End linear speed `|J_v dq|`, m/s.
    pub end_speed: f64,
    /// `ds/dt` applied (1 for the time-driven strategies).
    pub path_rate: f64,
    /// `consistent`: the effective `b` (halvings included); `None` for the others.
    pub b: Option<f64>,
    /// Flags.
    pub events: Events,
}

impl<const N: usize> Sample<N> {
    /// `|p_d - p|`, metres.
    pub fn position_error_norm(&self) -> f64 {
        norm3(&self.position_error)
    }

    /// `|log(R_d R^T)|`, radians.
    pub fn orientation_error_norm(&self) -> f64 {
        norm3(&self.orientation_error)
    }

    /// `max_i |dq_i|`, rad/s, and the joint.
    pub fn peak_joint_speed(&self) -> (f64, usize) {
        let mut best = (0.0, 0);
        for (i, v) in self.dq.iter().enumerate() {
            if v.abs() > best.0 || v.is_nan() {
                best = (v.abs(), i);
            }
        }
        best
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The path parameter reached the end of the path at time `t`.
    Completed {
        /// Seconds.
        t: f64,
    },
    /// The time budget ran out at `t` with the path parameter at `s`.
    TimeBudget {
        /// Seconds.
        t: f64,
        /// Path parameter reached.
        s: f64,
    },
    /// The strategy could not give rates at `t` (e.g. `none` at a singular `J J^T`).
    Failed {
        /// Seconds.
        t: f64,
        /// Why.
        error: RateError,
    },
    /// The rates were not finite at `t`.
    NonFinite {
        /// Seconds.
        t: f64,
    },
}

impl Outcome {
    /// When the run ended, seconds.
    pub fn time(&self) -> f64 {
        match *self {
            Outcome::Completed { t }
            | Outcome::TimeBudget { t, .. }
            | Outcome::Failed { t, .. }
            | Outcome::NonFinite { t } => t,
        }
    }

    /// Whether the path was completed.
    pub fn completed(&self) -> bool {
        matches!(self, Outcome::Completed { .. })
    }

    /// `"completed"`, `"time_budget"`, `"failed"` or `"non_finite"`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed { .. } => "completed",
            Outcome::TimeBudget { .. } => "time_budget",
            Outcome::Failed { .. } => "failed",
            Outcome::NonFinite { .. } => "non_finite",
        }
    }
}

/// A finished run: every cycle's sample, then a final sample of the end state.
#[derive(Debug, Clone, PartialEq)]
pub struct Run<const N: usize> {
    /// The strategy.
    pub strategy: Strategy,
    /// The settings.
    pub config: FollowerConfig<N>,
    /// One sample per control cycle, in time order; the last is the end state (zero rates).
    pub samples: Vec<Sample<N>>,
    /// How it ended.
    pub outcome: Outcome,
    /// The path as followed (with time-tied cuts applied).
    pub path: LinePath,
}

impl<const N: usize> Run<N> {
    /// The samples at multiples of `period` (e.g. 0.1 s for the paper's plots), plus the
    /// final one.
    pub fn every(&self, period: f64) -> impl Iterator<Item = &Sample<N>> + '_ {
        let stride = (period / self.config.dt).round().max(1.0) as usize;
        let last = self.samples.len().saturating_sub(1);
        self.samples
            .iter()
            .enumerate()
            .filter(move |(i, _)| i % stride == 0 || *i == last)
            .map(|(_, s)| s)
    }
}

/// The resolved-rate loop over a path (see the module docs).
#[derive(Debug, Clone)]
pub struct Follower<'a, A, const N: usize> {
    arm: &'a A,
    strategy: Strategy,
    config: FollowerConfig<N>,
    path: LinePath,
    limits: [Option<JointLimits>; N],
    /// Nominal end times of the original segments (for [`Turns::AtTime`]).
    turn_times: Vec<f64>,
    budget: f64,
    k: u64,
    s: f64,
    q: [f64; N],
    u_prev: Option<[f64; 6]>,
    done: Option<Outcome>,
}

/// Everything computed at the current state.
struct State<const N: usize> {
    t: f64,
    pose: Pose<f64>,
    jac: crate::pose::Jacobian<f64, N>,
    lq: Lq<N>,
    sigma: SigmaMin,
    point: PathPoint,
    ep: [f64; 3],
    eo: [f64; 3],
}

/// The pose error `(p_d - p, log(R_d R^T))` of `pose` against the path point, world frame:
/// [`pose_error`] with the point as the target, split into position and orientation.
fn point_error(point: &PathPoint, pose: &Pose<f64>) -> ([f64; 3], [f64; 3]) {
    let target = Pose {
        rotation: point.rotation,
        translation: point.position,
    };
    let e = pose_error(&target, pose);
    ([e[0], e[1], e[2]], [e[3], e[4], e[5]])
}

fn euler_of(r: &Mat3) -> [f64; 3] {
    Pose {
        rotation: *r,
        translation: [0.0; 3],
    }
    .euler_xyz()
}

impl<'a, A: JacobianDerivatives<N>, const N: usize> Follower<'a, A, N> {
    /// A follower of `path` from `q0` with `strategy`.
    ///
    /// Errors: a bad period, speed limit, start value or strategy parameter.
    pub fn new(
        arm: &'a A,
        path: LinePath,
        q0: [f64; N],
        strategy: Strategy,
        config: FollowerConfig<N>,
    ) -> Result<Self, FollowerError> {
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return Err(FollowerError::BadPeriod(config.dt));
        }
        if let Some(lim) = &config.speed_limits
            && let Some(joint) = lim.iter().position(|l| !(l.is_finite() && *l > 0.0))
        {
            return Err(FollowerError::BadSpeedLimit { joint });
        }
        if let Some(joint) = q0.iter().position(|x| !x.is_finite()) {
            return Err(FollowerError::BadStart { joint });
        }
        let limits = arm.limits();
        if config.joint_limits {
            for (joint, (l, &value)) in limits.iter().zip(&q0).enumerate() {
                if let Some(l) = l
                    && !l.contains(value)
                {
                    return Err(FollowerError::StartOutsideLimits {
                        joint,
                        value,
                        lower: l.lower,
                        upper: l.upper,
                    });
                }
            }
        }
        check_parameters(&strategy, &config)?;
        let turn_times = (0..path.segments().len())
            .filter_map(|k| path.segment_range(k).map(|r| r.1))
            .collect();
        let budget = match config.time_budget {
            Some(b) if b.is_finite() && b >= 0.0 => b,
            Some(_) => return Err(FollowerError::BadParameter("time_budget")),
            None => 2.0 * path.duration(),
        };
        Ok(Follower {
            arm,
            strategy,
            config,
            limits,
            path,
            turn_times,
            budget,
            k: 0,
            s: 0.0,
            q: q0,
            u_prev: None,
            done: None,
        })
    }

    /// The current time, seconds.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.config.dt
    }

    /// The current joint values.
    pub fn q(&self) -> &[f64; N] {
        &self.q
    }

    /// The current path parameter.
    pub fn s(&self) -> f64 {
        self.s
    }

    /// The path (with any time-tied cuts applied so far).
    pub fn path(&self) -> &LinePath {
        &self.path
    }

    fn consistent(&self) -> bool {
        matches!(self.strategy, Strategy::Consistent(_))
    }

    /// Evaluates the current state.
    fn state(&mut self) -> State<N> {
        let t = self.time();
        if !self.consistent() {
            self.s = t;
        } else if self.config.turns == Turns::AtTime {
            // Cut the current segment if its nominal end time has passed.
            // The last segment is never cut: the path's end is where the parameter gets to.
            let k = self.path.segment_at(self.s);
            if let Some(&tk) = self.turn_times.get(k)
                && k + 1 < self.turn_times.len()
                && t >= tk - 1e-9 * self.config.dt
            {
                self.path.cut(k, self.s);
            }
        }
        let (pose, jac) = self.arm.fk_jacobian(&self.q);
        let lq = Lq::new(&jac);
        let sigma = lq.sigma_min(self.u_prev.as_ref());
        self.u_prev = Some(sigma.u);
        let point = self.path.sample(self.s);
        let (ep, eo) = point_error(&point, &pose);
        State {
            t,
            pose,
            jac,
            lq,
            sigma,
            point,
            ep,
            eo,
        }
    }

    fn sample(
        &self,
        st: &State<N>,
        dq: [f64; N],
        damping: f64,
        path_rate: f64,
        b: Option<f64>,
        events: Events,
    ) -> Sample<N> {
        let v = strategy::j_mul(&st.jac, &dq);
        Sample {
            t: st.t,
            s: self.s,
            q: self.q,
            dq,
            position: st.pose.translation,
            euler_xyz: st.pose.euler_xyz(),
            target_position: st.point.position,
            target_euler_xyz: euler_of(&st.point.rotation),
            position_error: st.ep,
            orientation_error: st.eo,
            sigma_min: st.sigma.sigma,
            det_jjt: st.lq.det_jjt(),
            damping,
            end_speed: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
            path_rate,
            b,
            events,
        }
    }

    /// `q + dq h` clamped to the limits (if enabled); whether a joint was clamped.
    fn integrate(&self, dq: &[f64; N], h: f64) -> ([f64; N], bool) {
        let mut q = core::array::from_fn(|i| self.q[i] + dq[i] * h);
        let mut clamped = false;
        if self.config.joint_limits {
            for (qi, lim) in q.iter_mut().zip(&self.limits) {
                if let Some(l) = lim
                    && !l.contains(*qi)
                {
                    *qi = qi.clamp(l.lower, l.upper);
                    clamped = true;
                }
            }
        }
        (q, clamped)
    }

    /// The reference twist at the current state.
    fn reference(&self, st: &State<N>) -> [f64; 6] {
        let mut x = st.point.twist();
        if let Feedback::ClosedLoop { gain } = self.config.feedback {
            for i in 0..3 {
                x[i] += gain * st.ep[i];
                x[i + 3] += gain * st.eo[i];
            }
        }
        x
    }

    /// One control cycle. Returns the sample of the current state (with the rates applied)
    /// and, once the run is over, its outcome (the sample is then the end state, zero rates);
    /// calls after the end return the end state again.
    pub fn step(&mut self) -> (Sample<N>, Option<Outcome>) {
        let st = self.state();
        let zero = [0.0; N];
        let finish = |this: &mut Self, st: &State<N>, outcome: Outcome| {
            this.done = Some(outcome);
            let rate = if this.consistent() { 0.0 } else { 1.0 };
            (
                this.sample(st, zero, 0.0, rate, None, Events::default()),
                Some(outcome),
            )
        };
        if let Some(outcome) = self.done {
            return finish(self, &st, outcome);
        }
        let dt = self.config.dt;
        let duration = self.path.duration();
        // Ends: the path's end, then the time budget.
        let at_end = if self.consistent() {
            self.s >= duration - 1e-12 * duration.max(1.0)
        } else {
            st.t >= duration - 0.5 * dt
        };
        if at_end {
            return finish(self, &st, Outcome::Completed { t: st.t });
        }
        if st.t >= self.budget - 0.5 * dt {
            return finish(self, &st, Outcome::TimeBudget { t: st.t, s: self.s });
        }
        let x = self.reference(&st);
        match self.strategy {
            Strategy::Consistent(params) => self.consistent_step(&st, &params, &x),
            _ => {
                let rates = match self.time_driven_rates(&st, &x) {
                    Ok(r) => r,
                    Err(error) => return finish(self, &st, Outcome::Failed { t: st.t, error }),
                };
                let mut dq = rates.dq;
                if !dq.iter().all(|v| v.is_finite()) {
                    return finish(self, &st, Outcome::NonFinite { t: st.t });
                }
                let mut events = Events::default();
                if let Some(lim) = &self.config.speed_limits {
                    let ratio = dq
                        .iter()
                        .zip(lim)
                        .map(|(v, l)| v.abs() / l)
                        .fold(0.0, f64::max);
                    if ratio > 1.0 {
                        dq = dq.map(|v| v / ratio);
                        events.speed_scaled = true;
                    }
                }
                let (q_new, clamped) = self.integrate(&dq, dt);
                events.joint_limited = clamped;
                let applied: [f64; N] = core::array::from_fn(|i| (q_new[i] - self.q[i]) / dt);
                events.blow_up = applied.iter().any(|v| v.abs() > self.config.blow_up_speed);
                let sample = self.sample(&st, applied, rates.damping, 1.0, None, events);
                self.q = q_new;
                self.k += 1;
                (sample, None)
            }
        }
    }

    fn time_driven_rates(
        &self,
        st: &State<N>,
        x: &[f64; 6],
    ) -> Result<strategy::Rates<N>, RateError> {
        match self.strategy {
            Strategy::PseudoInverse => Ok(strategy::Rates {
                dq: st.lq.pinv(x)?,
                damping: 0.0,
            }),
            Strategy::Dls(p) => {
                let damping = p.damping(st.sigma.sigma);
                Ok(strategy::Rates {
                    dq: strategy::dls_rates(&st.jac, &st.lq, damping, x)?,
                    damping,
                })
            }
            Strategy::Redundancy(p) => {
                let (_, dj) = self.arm.jacobian_derivatives(&self.q);
                Ok(strategy::Rates {
                    dq: strategy::redundancy_rates(&p, &st.jac, &dj, &st.lq, &st.sigma, x)?,
                    damping: 0.0,
                })
            }
            // Not time-driven; handled by `consistent_step`.
            Strategy::Consistent(_) => Ok(strategy::Rates {
                dq: [0.0; N],
                damping: 0.0,
            }),
        }
    }

    fn consistent_step(
        &mut self,
        st: &State<N>,
        params: &strategy::Consistent,
        x: &[f64; 6],
    ) -> (Sample<N>, Option<Outcome>) {
        let dt = self.config.dt;
        let r = strategy::consistent_rates(
            params,
            &st.jac,
            &st.lq,
            x,
            self.config.speed_limits.as_ref(),
        );
        if !(r.dq.iter().all(|v| v.is_finite()) && r.ds.is_finite()) {
            self.done = Some(Outcome::NonFinite { t: st.t });
            let sample = self.sample(st, [0.0; N], 0.0, 0.0, None, Events::default());
            return (sample, self.done);
        }
        // Never past the end of the current segment.
        let seg_end = self
            .path
            .segment_range(st.point.segment)
            .map_or(self.path.duration(), |r| r.1);
        let mut h = 1.0f64;
        if r.ds * dt > seg_end - self.s && r.ds > 0.0 {
            h = ((seg_end - self.s) / (r.ds * dt)).clamp(0.0, 1.0);
        }
        let control = params.step_control;
        let scale = control.map_or(0.0, |c| c.length_scale);
        let measure = |ep: &[f64; 3], eo: &[f64; 3]| norm3(ep) + scale * norm3(eo);
        let e0 = measure(&st.ep, &st.eo);
        let tw = st.point.twist();
        let speed = norm3(&[tw[0], tw[1], tw[2]]) + scale * norm3(&[tw[3], tw[4], tw[5]]);
        let gain = match self.config.feedback {
            Feedback::OpenLoop => 0.0,
            Feedback::ClosedLoop { gain } => gain,
        };
        let mut events = Events::default();
        let (q_new, s_new, clamped) = loop {
            let (q_new, clamped) = self.integrate(&r.dq, h * dt);
            let ds_step = h * r.ds * dt;
            let s_new = if ds_step >= seg_end - self.s && h < 1.0 {
                seg_end
            } else {
                self.s + ds_step
            };
            let Some(c) = control else {
                break (q_new, s_new, clamped);
            };
            if events.halvings >= c.max_halvings {
                break (q_new, s_new, clamped);
            }
            let pose = self.arm.fk(&q_new);
            let point = self.path.sample(s_new);
            let (ep, eo) = point_error(&point, &pose);
            let predicted = e0 * (1.0 - gain * ds_step).max(0.0);
            let allowed = c.tolerance.max(predicted + c.growth * speed * ds_step);
            if measure(&ep, &eo) <= allowed {
                break (q_new, s_new, clamped);
            }
            h *= 0.5;
            events.halvings += 1;
        };
        events.joint_limited = clamped;
        let applied: [f64; N] = core::array::from_fn(|i| (q_new[i] - self.q[i]) / dt);
        events.blow_up = applied.iter().any(|v| v.abs() > self.config.blow_up_speed);
        let rate = (s_new - self.s) / dt;
        let sample = self.sample(st, applied, 0.0, rate, Some(r.b * h), events);
        self.q = q_new;
        self.s = s_new;
        self.k += 1;
        (sample, None)
    }

    /// Runs to the end (path completed, time budget, or failure) and returns the log.
    pub fn run(mut self) -> Run<N> {
        let cycles = (self.budget / self.config.dt).ceil();
        let capacity = if cycles.is_finite() && cycles < 1e7 {
            cycles as usize + 2
        } else {
            0
        };
        let mut samples = Vec::with_capacity(capacity);
        loop {
            let (sample, outcome) = self.step();
            samples.push(sample);
            if let Some(outcome) = outcome {
                return Run {
                    strategy: self.strategy,
                    config: self.config,
                    samples,
                    outcome,
                    path: self.path,
                };
            }
        }
    }
}

/// Checks the strategy's and the feedback's parameters.
fn check_parameters<const N: usize>(
    strategy: &Strategy,
    config: &FollowerConfig<N>,
) -> Result<(), FollowerError> {
    let ok = |x: f64| x.is_finite() && x >= 0.0;
    if let Feedback::ClosedLoop { gain } = config.feedback
        && !ok(gain)
    {
        return Err(FollowerError::BadParameter("gain"));
    }
    if config.blow_up_speed.is_nan() || config.blow_up_speed <= 0.0 {
        return Err(FollowerError::BadParameter("blow_up_speed"));
    }
    match strategy {
        Strategy::PseudoInverse => Ok(()),
        Strategy::Dls(p) if ok(p.eps) && p.eps > 0.0 && ok(p.lambda_max_sq) => Ok(()),
        Strategy::Dls(_) => Err(FollowerError::BadParameter("dls eps / lambda_max_sq")),
        Strategy::Redundancy(p) if p.alpha.is_finite() => Ok(()),
        Strategy::Redundancy(_) => Err(FollowerError::BadParameter("redundancy alpha")),
        Strategy::Consistent(p)
            if ok(p.dq_max)
                && p.dq_max > 0.0
                && p.step_control
                    .is_none_or(|c| ok(c.tolerance) && ok(c.growth) && ok(c.length_scale)) =>
        {
            Ok(())
        }
        Strategy::Consistent(_) => Err(FollowerError::BadParameter(
            "consistent dq_max / tolerances",
        )),
    }
}
