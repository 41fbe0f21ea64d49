//! The plan of a 6R arm with three parallel axes (2, 3, 4) and axes 5, 6 meeting (the UR
//! family): SP4 for joint 1, SP4 for joint 5, SP1 for joint 6, SP1 for the sum of joints 2-4,
//! then the planar 3R: SP3 for joint 3, SP1 for joint 2, joint 4 from the sum.
//!
//! As in the spherical wrist's plan, later steps rotate by the subproblems' `(sin, cos)`
//! pairs ([`Turn`]); the angles are taken once, for the output and joint 4's sum. The parts of
//! the subproblems that depend on the arm alone are prepared with the plan ([`Parts`]).

use super::arm::PoeArm;
use super::class::WRIST_TOLERANCE;
use super::linalg::{Axis, Mat3, add, dot, mul_t_vec, mul_vec, neg, norm, sc, sub};
use super::solution::{Branch, Joints, Sign, Singularity, double_root, mapped, seed_of};
use super::spherical::angles_sin_cos;
use super::target::{Displacement, Raw};
use crate::subproblem::{
    EXACT_TOLERANCE, FixedFirst, FixedSp3, FixedSp4, FixedSp4Point, Turn, Vec3, sp1_turn,
    wrap_angle,
};

/// The points the plan needs (see `Geometry::ThreeParallel`).
pub(super) struct Points {
    pub wrist: Vec3,
    pub sign3: f64,
    pub sign4: f64,
    pub across: Vec3,
}

/// The subproblems' parts that depend on the arm alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Parts {
    /// The 6R's axes, classified (rotations about coordinate axes are cheaper).
    axes: [Axis; 6],
    /// SP4 of joint 1 (heights along the parallel axes) and the wrist point's height.
    shoulder: FixedSp4,
    wrist_height: f64,
    /// SP4 of joint 5: axis 6's height along the parallel axes.
    wrist: FixedSp4Point,
    /// SP1 of the sum of joints 2-4, from the vector across the parallel axes.
    sum: FixedFirst,
    /// SP3 of joint 3: axis 4's point about axis 3, at its distance from axis 2's point.
    elbow: FixedSp3,
    /// `p4 - p3`, `w0 - p4`.
    p4_3: Vec3,
    w0_4: Vec3,
}

macro_rules! parts {
    ($arm:expr, $points:expr, $sp3:path, $first:path, $point:ident) => {{
        let (arm, points) = ($arm, $points);
        let (h, p) = (&arm.axes, &arm.points);
        let dir = &h[1];
        let p4_3 = sub(&p[3], &p[2]);
        Parts {
            axes: [
                Axis::new(&h[0]),
                Axis::new(&h[1]),
                Axis::new(&h[2]),
                Axis::new(&h[3]),
                Axis::new(&h[4]),
                Axis::new(&h[5]),
            ],
            shoulder: FixedSp4::new(dir, &h[0]),
            wrist_height: dot(dir, &sub(&points.wrist, &p[0])),
            wrist: FixedSp4::new(dir, &h[4]).$point(&h[5]),
            sum: $first(dir, &points.across),
            elbow: $sp3(&h[2], &p4_3, &sub(&p[1], &p[2])),
            p4_3,
            w0_4: sub(&points.wrist, &p[3]),
        }
    }};
}

impl Parts {
    /// The parts of `arm` (a 6R plan's, at compile time).
    pub(super) const fn new(arm: &PoeArm<6>, points: &Points) -> Parts {
        parts!(arm, points, FixedSp3::new, FixedFirst::new, with_point)
    }

    /// [`Parts::new`] at run time (a 7R plan's, per free value): the same values.
    pub(super) fn new_runtime(arm: &PoeArm<6>, points: &Points) -> Parts {
        parts!(
            arm,
            points,
            FixedSp3::new_runtime,
            FixedFirst::new_runtime,
            with_point_runtime
        )
    }
}

/// With `h` the parallel axes' direction, `w` the meeting point of axes 5, 6 (fixed by
/// joints 5, 6), `G = E_1 ... E_6`:
/// - joints 2-4 keep heights along `h`: `h . E_1^{-1} G w0 = h . w0` (SP4, joint 1);
/// - `M = R_1^T R_G = R(h, theta) R_5 R_6` with `theta` the (signed) sum of joints 2-4, so
///   `h . M h6 = h . R_5 h6` (SP4, joint 5) and `R_6^T R_5^T h = M^T h` (SP1, joint 6), and
///   `R(h, theta) = M R_6^T R_5^T` (SP1 on a vector across `h`);
/// - `E_2 E_3 p4 = E_1^{-1} G w0 - R(h, theta) (w0 - p4)`: its distance from axis 2's point
///   gives joint 3 (SP3), its direction joint 2 (SP1).
#[allow(
    clippy::too_many_arguments,
    reason = "the solve's inputs, passed through from the plan"
)]
#[inline(always)]
pub(super) fn solve(
    arm: &PoeArm<6>,
    points: &Points,
    parts: &Parts,
    g: &Displacement,
    seed: Option<&[f64; 6]>,
    mask: u8,
    emit: &mut impl FnMut(Raw),
) {
    let (h, p) = (&arm.axes, &arm.points);
    let axes = &parts.axes;
    let dir = &h[1];
    let w0 = &points.wrist;
    let w = g.apply(w0);
    let w1 = sub(&w, &p[0]);
    let shoulders = parts
        .shoulder
        .solve(&w1, parts.wrist_height, EXACT_TOLERANCE);
    let mut roots = [Turn::new(1.0, 0.0); 2];
    let mut base = Singularity::default();
    let count = if shoulders.is_degenerate() {
        // The wrist point on axis 1: joint 1 free (from the seed).
        base.coupled = Joints::of(&[0]);
        let (s, c) = sc(-seed_of(seed, 0));
        roots[0] = Turn::new(c, s);
        1
    } else {
        if double_root(shoulders.len(), shoulders.is_exact(), false) {
            base.double_root = base.double_root.with(0);
        }
        for (r, &t) in roots.iter_mut().zip(shoulders.as_slice()) {
            *r = t;
        }
        shoulders.len()
    };
    let (q1s, sc1s) = angles_sin_cos(roots.get(..count).unwrap_or(&[]), mask, Sign::shoulders);
    for i1 in 0..count {
        // A branch not asked for is dropped as soon as its root is known.
        let mask = mask & Sign::of_index(i1).shoulders();
        if mask == 0 {
            continue;
        }
        let (q1, sc_t1) = (-q1s[i1], sc1s[i1]);
        // A joint outside its limits drops the branch: skip what follows it.
        let Some([m1]) = mapped(&arm.limits, seed, 0, &[q1]) else {
            continue;
        };
        // M = R(h1, -q1) R_G, column by column (`(sin, cos)` of -q1 is t1's).
        let columns = [0, 1, 2].map(|j| {
            let c = [g.rotation[0][j], g.rotation[1][j], g.rotation[2][j]];
            axes[0].rotate(sc_t1, &c)
        });
        let m: Mat3 = core::array::from_fn(|i| columns.map(|c| c[i]));
        let wrists = parts
            .wrist
            .solve(dot(dir, &mul_vec(&m, &h[5])), WRIST_TOLERANCE);
        let mut singular1 = base;
        if double_root(wrists.len(), wrists.is_exact(), wrists.is_degenerate()) {
            singular1.double_root = singular1.double_root.with(4);
        }
        let y = add(&axes[0].rotate(sc_t1, &w1), &p[0]);
        let mt_dir = mul_t_vec(&m, dir);
        let (q5s, sc5s) = angles_sin_cos(wrists.as_slice(), mask, Sign::wrists);
        for i5 in 0..wrists.len() {
            let mask = mask & Sign::of_index(i5).wrists();
            if mask == 0 {
                continue;
            }
            let mut singular = singular1;
            let (q5, back5) = (q5s[i5], neg(sc5s[i5]));
            let Some([m5]) = mapped(&arm.limits, seed, 4, &[q5]) else {
                continue;
            };
            let lifted = axes[4].rotate(back5, dir);
            let sixes = sp1_turn(&h[5], &lifted, &mt_dir, WRIST_TOLERANCE);
            // `back6` is `(sin, cos)` of `-q6`; the sum of joints 2-4 from it, and the angles of
            // both by one two-lane atan2.
            let sum_of = |back6: (f64, f64)| {
                let u = axes[5].rotate(back6, &axes[4].rotate(back5, &points.across));
                parts.sum.sp1(&mul_vec(&m, &u), WRIST_TOLERANCE)
            };
            let (q6, sum, t_sum, theta) = if sixes.is_degenerate() {
                // Axis 6 parallel to the others (the wrist singularity): joint 6 and the sum
                // of joints 2-4 couple; joint 6 from the seed.
                singular.coupled = singular.coupled.with(5).with(1).with(2).with(3);
                let q6 = seed_of(seed, 5);
                let sum = sum_of(sc(-q6));
                let t_sum = sum.first().unwrap_or(Turn::new(1.0, 0.0));
                (q6, sum, t_sum, t_sum.angle())
            } else {
                // SP1 turns R_5^T h onto M^T h by -q6.
                let t6 = sixes.first().unwrap_or(Turn::new(1.0, 0.0));
                let sum = sum_of(t6.sin_cos());
                let t_sum = sum.first().unwrap_or(Turn::new(1.0, 0.0));
                let [a6, theta] = Turn::angles(t6, t_sum);
                (-a6, sum, t_sum, theta)
            };
            let Some([m6]) = mapped(&arm.limits, seed, 5, &[q6]) else {
                continue;
            };
            let z = sub(&y, &axes[1].rotate(t_sum.sin_cos(), &parts.w0_4));
            let z2 = sub(&z, &p[1]);
            let distance = norm(&z2);
            let elbows = parts.elbow.solve(distance, EXACT_TOLERANCE);
            let miss = if elbows.is_exact() {
                0.0
            } else {
                parts.elbow.miss(distance)
            };
            if double_root(elbows.len(), elbows.is_exact(), elbows.is_degenerate()) {
                singular.double_root = singular.double_root.with(2);
            }
            // Both elbow roots' joint 2 (SP1), then the angles of each pair by two-lane forms.
            let (q3s, sc3s) = angles_sin_cos(elbows.as_slice(), mask, Sign::elbows);
            let mut twos = [None, None];
            for (i3, slot) in twos.iter_mut().enumerate().take(elbows.len()) {
                if mask & Sign::of_index(i3).elbows() != 0 {
                    let v = sub(&add(&axes[2].rotate(sc3s[i3], &parts.p4_3), &p[2]), &p[1]);
                    *slot = Some(sp1_turn(dir, &v, &z2, EXACT_TOLERANCE));
                }
            }
            let q2s = match twos.map(|q2| q2.and_then(|q2| q2.first())) {
                [Some(t0), Some(t1)] => Turn::angles(t0, t1),
                [t0, t1] => [t0.map_or(0.0, Turn::angle), t1.map_or(0.0, Turn::angle)],
            };
            for (i3, q2) in twos.iter().enumerate() {
                let Some(q2) = q2 else {
                    continue;
                };
                let (q2v, q3) = (q2s[i3], q3s[i3]);
                let q4 = points.sign4 * wrap_angle(theta - q2v - points.sign3 * q3);
                let Some([m2, m3, m4]) = mapped(&arm.limits, seed, 1, &[q2v, q3, q4]) else {
                    continue;
                };
                let exact = shoulders.is_exact()
                    && wrists.is_exact()
                    && sixes.is_exact()
                    && sum.is_exact()
                    && elbows.is_exact()
                    && q2.is_exact();
                emit(Raw {
                    q: [m1, m2, m3, m4, m5, m6],
                    branch: Branch {
                        shoulder: Sign::of_index(i1),
                        elbow: Sign::of_index(i3),
                        wrist: Sign::of_index(i5),
                    },
                    exact,
                    singular,
                    miss,
                });
            }
        }
    }
}
