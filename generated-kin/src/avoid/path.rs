//! Cartesian paths for the follower: sequences of straight segments, each with a constant
//! linear and angular velocity over a nominal duration.
//!
//! The path parameter `s` is *nominal time* in seconds: `s` runs over `[0, duration()]` and
//! `x_d(s)` is where the end should be `s` seconds into the motion at the nominal speed, so
//! `x_d'(s)` is the nominal end velocity. Time-driven strategies use `s = t`; the
//! singularity-consistent method moves `s` at its own rate `ds/dt` (1 at nominal speed).
//! Positions move along straight lines; orientations turn at a constant world-frame angular
//! velocity (zero: orientation held).

use crate::pose::Pose;
use crate::pose_error::{Mat3, mat_mul, mat_mul_transpose, norm3, rotation_exp, rotation_log};

/// One straight piece of a [`LinePath`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// End velocity along the segment, m/s (world frame).
    pub velocity: [f64; 3],
    /// Angular velocity of the end along the segment, rad/s (world frame); zero holds the
    /// orientation.
    pub angular_velocity: [f64; 3],
    /// Nominal duration, seconds (`> 0`).
    pub duration: f64,
}

/// Why a path was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum PathError {
    /// No segments.
    Empty,
    /// A segment's duration is not finite and positive, or a velocity entry not finite.
    BadSegment {
        /// Segment index.
        index: usize,
    },
    /// The speed of [`LinePath::through_points`] is not finite and positive.
    BadSpeed(f64),
    /// The start pose has a non-finite entry.
    BadStart,
}

impl core::fmt::Display for PathError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PathError::Empty => write!(f, "a path needs at least one segment"),
            PathError::BadSegment { index } => write!(
                f,
                "segment {index}: the duration must be finite and positive and the velocities finite"
            ),
            PathError::BadSpeed(v) => write!(f, "speed {v} must be finite and positive"),
            PathError::BadStart => write!(f, "the start pose has a non-finite entry"),
        }
    }
}

impl std::error::Error for PathError {}

/// The desired end state at one path parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Position, metres.
    pub position: [f64; 3],
    /// Orientation (rotation matrix, row-major).
    pub rotation: Mat3,
    /// `dp/ds`, m/s at nominal speed (zero past the end).
    pub velocity: [f64; 3],
    /// Angular velocity `w` with `dR/ds = [w]x R`, rad/s (zero past the end).
    pub angular_velocity: [f64; 3],
    /// The segment that holds the point.
    pub segment: usize,
}

impl PathPoint {
    /// `[velocity; angular_velocity]`: the 6-vector the Jacobian maps joint rates to.
    pub fn twist(&self) -> [f64; 6] {
        let (v, w) = (self.velocity, self.angular_velocity);
        [v[0], v[1], v[2], w[0], w[1], w[2]]
    }
}

/// A sequence of straight segments from a start pose (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct LinePath {
    segments: Vec<Segment>,
    /// Per segment: the path parameter where it starts, and the pose there.
    starts: Vec<(f64, [f64; 3], Mat3)>,
}

impl LinePath {
    /// The path from `start` through `segments`, in order.
    ///
    /// Errors: no segments, a non-positive or non-finite duration, a non-finite velocity or
    /// start pose.
    pub fn new(start: &Pose<f64>, segments: Vec<Segment>) -> Result<LinePath, PathError> {
        if segments.is_empty() {
            return Err(PathError::Empty);
        }
        if !start.to_row_major().iter().all(|x| x.is_finite()) {
            return Err(PathError::BadStart);
        }
        for (index, s) in segments.iter().enumerate() {
            let ok = s.duration.is_finite()
                && s.duration > 0.0
                && s.velocity
                    .iter()
                    .chain(&s.angular_velocity)
                    .all(|x| x.is_finite());
            if !ok {
                return Err(PathError::BadSegment { index });
            }
        }
        let mut path = LinePath {
            starts: vec![(0.0, start.translation, start.rotation); segments.len()],
            segments,
        };
        path.recompute_starts(0);
        Ok(path)
    }

    /// One straight segment from `start` at `velocity` (m/s) for `duration` seconds,
    /// orientation held.
    ///
    /// Errors: as [`LinePath::new`].
    pub fn line(
        start: &Pose<f64>,
        velocity: [f64; 3],
        duration: f64,
    ) -> Result<LinePath, PathError> {
        LinePath::new(
            start,
            vec![Segment {
                velocity,
                angular_velocity: [0.0; 3],
                duration,
            }],
        )
    }

    /// Straight lines from `start`'s position through `points` in order at `speed` (m/s),
    /// orientation held. Repeated points are skipped.
    ///
    /// Errors: a bad speed, no segment left, a non-finite point or start.
    pub fn through_points(
        start: &Pose<f64>,
        points: &[[f64; 3]],
        speed: f64,
    ) -> Result<LinePath, PathError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(PathError::BadSpeed(speed));
        }
        let mut segments = Vec::with_capacity(points.len());
        let mut from = start.translation;
        for (index, p) in points.iter().enumerate() {
            let d = [p[0] - from[0], p[1] - from[1], p[2] - from[2]];
            let len = norm3(&d);
            if !len.is_finite() {
                return Err(PathError::BadSegment { index });
            }
            if len == 0.0 {
                continue;
            }
            segments.push(Segment {
                velocity: d.map(|x| x / len * speed),
                angular_velocity: [0.0; 3],
                duration: len / speed,
            });
            from = *p;
        }
        LinePath::new(start, segments)
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The nominal duration: the last value of the path parameter, seconds.
    pub fn duration(&self) -> f64 {
        match (self.starts.last(), self.segments.last()) {
            (Some(st), Some(seg)) => st.0 + seg.duration,
            _ => 0.0,
        }
    }

    /// The path parameter where segment `k` starts and ends (`None` past the last).
    pub fn segment_range(&self, k: usize) -> Option<(f64, f64)> {
        let st = self.starts.get(k)?;
        let seg = self.segments.get(k)?;
        Some((st.0, st.0 + seg.duration))
    }

    /// The segment holding `s` (a boundary belongs to the later segment; `s` is clamped).
    pub fn segment_at(&self, s: f64) -> usize {
        let last = self.segments.len().saturating_sub(1);
        self.starts
            .iter()
            .skip(1)
            .position(|st| s < st.0)
            .unwrap_or(last)
    }

    /// The desired end state at `s`, clamped to `[0, duration]`; past the end the velocities
    /// are zero.
    pub fn sample(&self, s: f64) -> PathPoint {
        let total = self.duration();
        let past_end = s.is_nan() || s >= total;
        let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, total) };
        let k = self.segment_at(s);
        let (Some(seg), Some(&(s0, p0, r0))) = (self.segments.get(k), self.starts.get(k)) else {
            // Unreachable (paths have at least one segment): a resting identity point.
            return PathPoint {
                position: [0.0; 3],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                velocity: [0.0; 3],
                angular_velocity: [0.0; 3],
                segment: 0,
            };
        };
        let tau = (s - s0).clamp(0.0, seg.duration);
        let position = core::array::from_fn(|i| p0[i] + seg.velocity[i] * tau);
        let rotation = if seg.angular_velocity == [0.0; 3] {
            r0
        } else {
            mat_mul(&rotation_exp(&seg.angular_velocity.map(|w| w * tau)), &r0)
        };
        let (velocity, angular_velocity) = if past_end {
            ([0.0; 3], [0.0; 3])
        } else {
            (seg.velocity, seg.angular_velocity)
        };
        PathPoint {
            position,
            rotation,
            velocity,
            angular_velocity,
            segment: k,
        }
    }

    /// Ends segment `k` at path parameter `s` (inside it) and re-aims segment `k + 1` from
    /// the pose there to its original end pose, at its original linear speed (a segment
    /// without linear motion, or already at its end point, keeps its duration); later segments are unchanged. So the path
    /// still reaches every later waypoint. Used for turns tied to time. No allocation. Does
    /// nothing if `s` is not strictly inside segment `k`.
    pub fn cut(&mut self, k: usize, s: f64) {
        let Some((s0, s1)) = self.segment_range(k) else {
            return;
        };
        if !(s > s0 && s < s1) {
            return;
        }
        // The original end pose of segment k + 1 (if any), before anything moves.
        let next_end = self.segment_range(k + 1).map(|(_, e)| {
            let p = self.sample(e);
            (p.position, p.rotation)
        });
        if let Some(seg) = self.segments.get_mut(k) {
            seg.duration = s - s0;
        }
        self.recompute_starts(k);
        if let (Some((p_end, r_end)), Some(&(_, p_c, r_c))) = (next_end, self.starts.get(k + 1)) {
            if let Some(seg) = self.segments.get_mut(k + 1) {
                let d = [p_end[0] - p_c[0], p_end[1] - p_c[1], p_end[2] - p_c[2]];
                let len = norm3(&d);
                let speed = norm3(&seg.velocity);
                if speed > 0.0 && len > 0.0 {
                    seg.duration = len / speed;
                    seg.velocity = d.map(|x| x / seg.duration);
                } else {
                    // Already at the end point (or no linear motion): rest, same duration.
                    seg.velocity = [0.0; 3];
                }
                let w = rotation_log(&mat_mul_transpose(&r_end, &r_c));
                seg.angular_velocity = w.map(|x| x / seg.duration);
            }
            self.recompute_starts(k + 1);
        }
    }

    /// Recomputes the start parameters and poses of segments after `from`.
    fn recompute_starts(&mut self, from: usize) {
        for k in from + 1..self.segments.len() {
            let (Some(&(s0, p0, r0)), Some(seg)) =
                (self.starts.get(k - 1), self.segments.get(k - 1))
            else {
                return;
            };
            let t = seg.duration;
            let p = core::array::from_fn(|i| p0[i] + seg.velocity[i] * t);
            let r = mat_mul(&rotation_exp(&seg.angular_velocity.map(|w| w * t)), &r0);
            if let Some(slot) = self.starts.get_mut(k) {
                *slot = (s0 + t, p, r);
            }
        }
    }
}
