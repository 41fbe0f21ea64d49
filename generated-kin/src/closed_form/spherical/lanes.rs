//! One branch of the spherical wrist's plan (axes 1, 2 meeting) at several values of a 7R's
//! free joint at once (Algorithm 1's samples), one a lane. Each lane runs the operations of the one-branch code
//! (`intersecting` and `wrist`) in the same order, so its joints are that code's bit for bit;
//! a lane outside the common case (a subproblem degenerate, least-squares or far from unit
//! scale) is flagged, and its caller solves it by the one-branch code.

use super::{EXACT_TOLERANCE, Parts, Prepared, WRIST_TOLERANCE};
use crate::closed_form::linalg::Axis;
use crate::subproblem::lanes::{L, LANES, V3, bools, splat3};

/// What the lanes take: each lane's SP2 point `R_f (E_3 c0 - s)` and `(sin, cos)` of the
/// elbow angle, the free joint's axis and each lane's `(sin, cos)` of its value (a 7R), and
/// each lane's shoulder and wrist root (`1`: the first, `-1`: the second).
pub(crate) struct Input {
    pub v: V3,
    pub sc3: (L, L),
    pub free: Option<(Axis, (L, L))>,
    pub shoulder: L,
    pub wrist: L,
}

/// Each lane's joints 1, 2, 4, 5, 6 (of the 6R, unmapped), whether its subproblems were exact
/// (the elbow's apart), and whether it is outside the common case (its joints then mean
/// nothing).
pub(crate) struct Output {
    pub q: [[f64; LANES]; 5],
    pub exact: [bool; LANES],
    pub other: [bool; LANES],
}

#[inline(always)]
fn neg((s, c): (L, L)) -> (L, L) {
    (-s, c)
}

/// The lanes of `input` for the pose `prepared`.
#[inline(always)]
pub(crate) fn solve(parts: &Parts, prepared: &Prepared, input: &Input) -> Output {
    let axes = &parts.axes;
    // SP2 of joints 1, 2 (`intersecting`).
    let shoulder = parts.shoulder.solve_lanes(
        &prepared.x_parts.splat(),
        &parts.shoulder.second_lanes(&input.v),
        EXACT_TOLERANCE,
        input.shoulder,
    );
    let (a1, a2) = (shoulder.t1.angle(), shoulder.t2.angle());
    let (sc1, normal1) = shoulder.t1.sin_cos();
    let (sc2, normal2) = shoulder.t2.sin_cos();
    // The wrist (`wrist`): R_w v = R(h3, -q3) [R(h_f, -v)] R(h2, -q2) R(h1, -q1) R_G v, with
    // `(sin, cos)` of -q1 being t1's (q1 = -angle(t1)).
    let turn = |v: &V3| {
        let v = axes[1].rotate_lanes(neg(sc2), &axes[0].rotate_lanes(sc1, v));
        let v = match &input.free {
            Some((axis, sc)) => axis.rotate_lanes(neg(*sc), &v),
            None => v,
        };
        axes[2].rotate_lanes(neg(input.sc3), &v)
    };
    let target6 = turn(&splat3(&prepared.goal6));
    let target_across = turn(&splat3(&prepared.goal_across));
    let wrist = parts.wrist.solve_lanes(
        &parts.wrist.first_lanes(&target6),
        &parts.axis6.splat(),
        WRIST_TOLERANCE,
        input.wrist,
    );
    let (a4, a5) = (wrist.t1.angle(), wrist.t2.angle());
    let (back4, normal4) = wrist.t1.sin_cos();
    let (sc5, normal5) = wrist.t2.sin_cos();
    let back = axes[4].rotate_lanes(neg(sc5), &axes[3].rotate_lanes(back4, &target_across));
    let (t6, exact6, other6) = parts.six.sp1_lanes(&back, WRIST_TOLERANCE);
    let a6 = t6.angle();
    let q = [-a1, a2, -a4, a5, a6];
    let finite = q[0].is_finite()
        & q[1].is_finite()
        & q[2].is_finite()
        & q[3].is_finite()
        & q[4].is_finite();
    let other =
        shoulder.other | wrist.other | other6 | !(normal1 & normal2 & normal4 & normal5 & finite);
    Output {
        q: q.map(L::to_array),
        exact: bools(shoulder.exact & wrist.exact & exact6),
        other: bools(other),
    }
}
