//! The classes a plan solves, the numeric check that an arm fits its class, and the points
//! each class's plan precomputes.

use super::arm::{PoeArm, distance_to_line};
use super::linalg::{Mat3, add, cross, dot, mul_vec, norm, perpendicular, scale, sub};
use super::{parallel, spherical};
use crate::subproblem::Vec3;

/// How far (metres, and sine of angles) the data may be from the class's exact relations.
pub const GEOMETRY_TOLERANCE: f64 = 1e-9;

/// The relative tolerance of the orientation subproblems (their vectors are unit, so it is
/// in radians): they act on the rotation left by the joints solved before them, which carry
/// about `1e-12` of rounding, so the subproblems' default `1e-12` would take a singular wrist
/// (only within that rounding of `s5 = 0`) for an unreachable one.
pub const WRIST_TOLERANCE: f64 = 1e-10;

/// The least distance (metres) or sine a relation that must not hold has to keep: below it
/// a subproblem of the plan would be ill-conditioned.
pub const NONDEGENERATE_MARGIN: f64 = 1e-6;

pub use dh_core::ik::{Class, PlanShape, Position};

/// Why an arm does not fit the class it was given (joints 1-based in the text, 0-based in
/// the fields; for a 7R arm, the arm's own numbering).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClassError {
    /// The arm data itself is unusable.
    Arm(super::ArmDataError),
    /// Two axes that must meet are this far apart (or parallel: `distance` infinite).
    AxesDoNotMeet {
        /// The two joints.
        axes: [usize; 2],
        /// The distance between the lines, metres.
        distance: f64,
    },
    /// The wrist axes meet pairwise, but in points this far apart.
    WristNotConcurrent {
        /// The distance of the two meeting points, metres.
        distance: f64,
    },
    /// Two axes that must be parallel make this sine.
    NotParallel {
        /// The two joints.
        axes: [usize; 2],
        /// `|h_i x h_j|`.
        sine: f64,
    },
    /// Two axes that must not be parallel (or one line) are.
    Parallel {
        /// The two joints.
        axes: [usize; 2],
    },
    /// A point the plan turns about an axis lies on it, so its subproblem has no isolated
    /// solution.
    PointOnAxis {
        /// Which point.
        point: &'static str,
        /// The axis.
        axis: usize,
    },
}

impl core::fmt::Display for ClassError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ClassError::Arm(e) => write!(f, "{e}"),
            ClassError::AxesDoNotMeet { axes, distance } => write!(
                f,
                "axes {} and {} must meet but are {distance:e} m apart (tolerance {GEOMETRY_TOLERANCE:e})",
                axes[0] + 1,
                axes[1] + 1
            ),
            ClassError::WristNotConcurrent { distance } => write!(
                f,
                "the wrist axes meet pairwise in points {distance:e} m apart, not in one point"
            ),
            ClassError::NotParallel { axes, sine } => write!(
                f,
                "axes {} and {} must be parallel but make an angle of sine {sine:e}",
                axes[0] + 1,
                axes[1] + 1
            ),
            ClassError::Parallel { axes } => write!(
                f,
                "axes {} and {} must not be parallel (or one line)",
                axes[0] + 1,
                axes[1] + 1
            ),
            ClassError::PointOnAxis { point, axis } => write!(
                f,
                "the {point} lies on axis {}, so that axis cannot move it",
                axis + 1
            ),
        }
    }
}

impl ClassError {
    /// The same error with joint indices moved through `map`.
    pub(super) fn renumber(self, map: &[usize; 6]) -> ClassError {
        let m = |j: usize| map.get(j).copied().unwrap_or(j);
        match self {
            ClassError::AxesDoNotMeet { axes, distance } => ClassError::AxesDoNotMeet {
                axes: axes.map(m),
                distance,
            },
            ClassError::NotParallel { axes, sine } => ClassError::NotParallel {
                axes: axes.map(m),
                sine,
            },
            ClassError::Parallel { axes } => ClassError::Parallel { axes: axes.map(m) },
            ClassError::PointOnAxis { point, axis } => ClassError::PointOnAxis {
                point,
                axis: m(axis),
            },
            other => other,
        }
    }
}

/// The closest points of two lines, `None` when they are parallel within the margin
/// (`|h x k|` compared squared: `const`, for [`Geometry::of`]).
const fn closest_points(p: &Vec3, h: &Vec3, q: &Vec3, k: &Vec3) -> Option<(Vec3, Vec3)> {
    let b = dot(h, k);
    let denominator = 1.0 - b * b;
    let hxk = cross(h, k);
    if dot(&hxk, &hxk) <= NONDEGENERATE_MARGIN * NONDEGENERATE_MARGIN {
        return None;
    }
    let w = sub(p, q);
    let (d, e) = (dot(h, &w), dot(k, &w));
    let s = (b * e - d) / denominator;
    let t = (e - b * d) / denominator;
    Some((add(p, &scale(h, s)), add(q, &scale(k, t))))
}

/// The meeting point of axes `i` and `j`: the midpoint of the closest points (axis `i`'s
/// point when they are parallel).
const fn meeting_point(arm: &PoeArm<6>, i: usize, j: usize) -> Vec3 {
    match closest_points(&arm.points[i], &arm.axes[i], &arm.points[j], &arm.axes[j]) {
        Some((a, b)) => scale(&add(&a, &b), 0.5),
        None => arm.points[i],
    }
}

/// [`meeting_point`] and the distance between the lines; distance infinite when parallel.
fn meeting(arm: &PoeArm<6>, i: usize, j: usize) -> (Vec3, f64) {
    match closest_points(&arm.points[i], &arm.axes[i], &arm.points[j], &arm.axes[j]) {
        Some((a, b)) => (meeting_point(arm, i, j), norm(&sub(&a, &b))),
        None => (arm.points[i], f64::INFINITY),
    }
}

/// `1` when axis `j` points along `h`, `-1` when against it.
const fn sign_along(h: &Vec3, arm: &PoeArm<6>, j: usize) -> f64 {
    if dot(h, &arm.axes[j]) >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// The point where axes `i` and `j` meet, or the error.
fn must_meet(arm: &PoeArm<6>, i: usize, j: usize) -> Result<Vec3, ClassError> {
    let (point, distance) = meeting(arm, i, j);
    if distance.is_nan() || distance > GEOMETRY_TOLERANCE {
        return Err(ClassError::AxesDoNotMeet {
            axes: [i, j],
            distance,
        });
    }
    Ok(point)
}

fn must_be_parallel(arm: &PoeArm<6>, i: usize, j: usize) -> Result<(), ClassError> {
    let sine = norm(&cross(&arm.axes[i], &arm.axes[j]));
    if sine.is_nan() || sine > GEOMETRY_TOLERANCE {
        return Err(ClassError::NotParallel { axes: [i, j], sine });
    }
    Ok(())
}

fn must_not_be_parallel(arm: &PoeArm<6>, i: usize, j: usize) -> Result<(), ClassError> {
    let sine = norm(&cross(&arm.axes[i], &arm.axes[j]));
    if sine.is_nan() || sine <= NONDEGENERATE_MARGIN {
        return Err(ClassError::Parallel { axes: [i, j] });
    }
    Ok(())
}

fn must_be_off_axis(
    arm: &PoeArm<6>,
    x: &Vec3,
    axis: usize,
    point: &'static str,
) -> Result<(), ClassError> {
    let distance = distance_to_line(x, &arm.points[axis], &arm.axes[axis]);
    if distance.is_nan() || distance <= NONDEGENERATE_MARGIN {
        return Err(ClassError::PointOnAxis { point, axis });
    }
    Ok(())
}

/// The points and directions a class's plan uses, computed from the arm (the vectors across
/// an axis are not normalised: see [`perpendicular`]), and the parts of its subproblems that
/// depend on the arm alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Geometry {
    /// Spherical wrist: the centre at `q = 0`, a vector across axis 6, and for
    /// [`Position::TwoIntersecting`] the meeting point of axes 1, 2.
    SphericalWrist {
        position: Position,
        centre: Vec3,
        shoulder: Vec3,
        across6: Vec3,
        parts: spherical::Parts,
    },
    /// Three parallel axes: the meeting point of axes 5, 6, the direction `h` of the parallel
    /// axes (axis 2's), the signs of axes 3 and 4 along it, and a vector across `h`.
    ThreeParallel {
        wrist: Vec3,
        sign3: f64,
        sign4: f64,
        across: Vec3,
        parts: parallel::Parts,
    },
}

/// `Geometry::of` with the parts' constructors (`const`, or the run-time ones).
macro_rules! geometry_of {
    ($arm:expr, $class:expr, $spherical:path, $parallel:path) => {{
        let (arm, class) = ($arm, $class);
        match class {
            Class::SphericalWrist { position } => {
                let points = spherical::Points {
                    position,
                    centre: meeting_point(arm, 3, 4),
                    shoulder: meeting_point(arm, 0, 1),
                    across6: perpendicular(&arm.axes[5]),
                };
                Geometry::SphericalWrist {
                    position,
                    centre: points.centre,
                    shoulder: points.shoulder,
                    across6: points.across6,
                    parts: $spherical(arm, &points),
                }
            }
            Class::ThreeParallel => {
                let h = &arm.axes[1];
                let points = parallel::Points {
                    wrist: meeting_point(arm, 4, 5),
                    sign3: sign_along(h, arm, 2),
                    sign4: sign_along(h, arm, 3),
                    across: perpendicular(h),
                };
                Geometry::ThreeParallel {
                    wrist: points.wrist,
                    sign3: points.sign3,
                    sign4: points.sign4,
                    across: points.across,
                    parts: $parallel(arm, &points),
                }
            }
        }
    }};
}

impl Geometry {
    /// The plan's points and parts, without the checks. `const`: an emitted arm's plan is
    /// built at compile time ([`super::Plan::exact`]).
    pub(super) const fn of(arm: &PoeArm<6>, class: Class) -> Geometry {
        geometry_of!(arm, class, spherical::Parts::new, parallel::Parts::new)
    }

    /// [`Geometry::of`] at run time (a 7R plan's, per free value).
    pub(super) fn of_runtime(arm: &PoeArm<6>, class: Class) -> Geometry {
        geometry_of!(
            arm,
            class,
            spherical::Parts::new_runtime,
            parallel::Parts::new_runtime
        )
    }

    /// The geometry of `arm`, the 6R of this geometry's after the motion `x -> r x + t` of its
    /// joints `split..` (a 7R's free joint, see `Plan::solve`): a point of axes all moved is
    /// moved, of axes all before `split` kept (the parts recomputed); [`Geometry::of_runtime`]
    /// when a point's axes lie both sides.
    pub(super) fn moved(&self, split: usize, r: &Mat3, t: &Vec3, arm: &PoeArm<6>) -> Geometry {
        let point = |x: &Vec3, first: usize, last: usize| {
            if split <= first {
                Some(add(&mul_vec(r, x), t))
            } else if split > last {
                Some(*x)
            } else {
                None
            }
        };
        let direction = |x: &Vec3, axis: usize| if split <= axis { mul_vec(r, x) } else { *x };
        let moved = match *self {
            Geometry::SphericalWrist {
                position,
                centre,
                shoulder,
                across6,
                ..
            } => (|| {
                let points = spherical::Points {
                    position,
                    centre: point(&centre, 3, 4)?,
                    shoulder: point(&shoulder, 0, 1)?,
                    across6: direction(&across6, 5),
                };
                Some(Geometry::SphericalWrist {
                    position,
                    centre: points.centre,
                    shoulder: points.shoulder,
                    across6: points.across6,
                    parts: spherical::Parts::new_runtime(arm, &points),
                })
            })(),
            Geometry::ThreeParallel {
                wrist,
                sign3,
                sign4,
                across,
                ..
            } => (|| {
                let points = parallel::Points {
                    wrist: point(&wrist, 4, 5)?,
                    // Parallel axes stay parallel, so their relative signs do not change.
                    sign3,
                    sign4,
                    across: direction(&across, 1),
                };
                Some(Geometry::ThreeParallel {
                    wrist: points.wrist,
                    sign3,
                    sign4,
                    across: points.across,
                    parts: parallel::Parts::new_runtime(arm, &points),
                })
            })(),
        };
        moved.unwrap_or_else(|| {
            let class = match *self {
                Geometry::SphericalWrist { position, .. } => Class::SphericalWrist { position },
                Geometry::ThreeParallel { .. } => Class::ThreeParallel,
            };
            Geometry::of_runtime(arm, class)
        })
    }

    /// Checks that `arm` fits `class` within [`GEOMETRY_TOLERANCE`] and that no subproblem of
    /// the plan is degenerate for every pose, then computes the points.
    pub(super) fn checked(arm: &PoeArm<6>, class: Class) -> Result<Geometry, ClassError> {
        match class {
            Class::SphericalWrist { position } => {
                must_not_be_parallel(arm, 3, 4)?;
                must_not_be_parallel(arm, 4, 5)?;
                let c45 = must_meet(arm, 3, 4)?;
                let c56 = must_meet(arm, 4, 5)?;
                let distance = norm(&sub(&c45, &c56));
                if distance.is_nan() || distance > GEOMETRY_TOLERANCE {
                    return Err(ClassError::WristNotConcurrent { distance });
                }
                match position {
                    Position::TwoIntersecting => {
                        must_not_be_parallel(arm, 0, 1)?;
                        let shoulder = must_meet(arm, 0, 1)?;
                        must_be_off_axis(arm, &c45, 2, "wrist centre")?;
                        must_be_off_axis(arm, &shoulder, 2, "meeting point of axes 1 and 2")?;
                    }
                    Position::TwoParallel => {
                        must_be_parallel(arm, 1, 2)?;
                        must_not_be_parallel(arm, 0, 1)?;
                        must_be_off_axis(arm, &c45, 2, "wrist centre")?;
                        must_be_off_axis(arm, &arm.points[1], 2, "axis 2")?;
                    }
                }
            }
            Class::ThreeParallel => {
                must_be_parallel(arm, 1, 2)?;
                must_be_parallel(arm, 1, 3)?;
                must_not_be_parallel(arm, 0, 1)?;
                must_not_be_parallel(arm, 4, 1)?;
                must_not_be_parallel(arm, 4, 5)?;
                must_meet(arm, 4, 5)?;
                must_be_off_axis(arm, &arm.points[3], 2, "axis 4")?;
                must_be_off_axis(arm, &arm.points[1], 2, "axis 2")?;
            }
        }
        Ok(Geometry::of(arm, class))
    }
}
