//! The plan of a 6R arm with a spherical wrist: the wrist centre from the target, joints 1-3
//! placing it (SP3 + SP2, or SP4 + SP3 + SP1), then the wrist's orientation (SP2 + SP1).
//!
//! The subproblems' angles stay `(sin, cos)` pairs ([`Turn`]) wherever a later step rotates by
//! them: no `sin_cos` runs on the common path, and each joint's `atan2` only once, for the
//! output. The parts of the subproblems that depend on the arm alone (the elbow's SP3, the
//! axes of both SP2, the wrist's SP1 point) are prepared with the plan ([`Parts`]), and each
//! joint is mapped into its limits once, where it is known.

use super::arm::PoeArm;
use super::class::Position;
use super::class::WRIST_TOLERANCE;
use super::linalg::{Axis, add, cross, dot, mul_vec, neg, norm, sc, sub};
use super::solution::{Branch, Joints, Sign, Singularity, double_root, mapped, seed_of};
use super::target::{Displacement, Raw};
#[cfg(feature = "std")]
use crate::subproblem::lanes::{L, LANES};
use crate::subproblem::{
    EXACT_TOLERANCE, FixedFirst, FixedSp2, FixedSp3, FixedSp4, Solutions, Sp2Point, Turn, Vec3,
    rotate, sp1, sp1_turn,
};

#[cfg(feature = "std")]
mod lanes;

/// The points the plan needs (see `Geometry::SphericalWrist`).
pub(super) struct Points {
    pub position: Position,
    pub centre: Vec3,
    pub shoulder: Vec3,
    pub across6: Vec3,
}

/// The subproblems' parts that depend on the arm alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Parts {
    /// The 6R's axes, classified (rotations about coordinate axes are cheaper).
    axes: [Axis; 6],
    /// SP3 of the elbow: about axis 3, the centre's offset from its point at `q = 0`, and
    /// (axes 1, 2 meeting) the shoulder's or (axes 2, 3 parallel) axis 2's point's offset.
    elbow: FixedSp3,
    /// The centre's offset from axis 3's point.
    centre3: Vec3,
    /// Axes 1, 2 meeting: SP2 of joints 1, 2. Axes 2, 3 parallel: SP4 of joint 1 (height
    /// along axis 2) and the height of the centre.
    shoulder: FixedSp2,
    height: FixedSp4,
    centre_height: f64,
    /// SP2 of joints 4, 5 with its second point (axis 6), SP1 of joint 6 (about axis 6, from
    /// `across6`).
    wrist: FixedSp2,
    axis6: Sp2Point,
    six: FixedFirst,
}

macro_rules! parts {
    ($arm:expr, $points:expr, $sp3:path, $first:path, $second:ident) => {{
        let (arm, points) = ($arm, $points);
        let (h, p) = (&arm.axes, &arm.points);
        let centre3 = sub(&points.centre, &p[2]);
        let elbow_from = match points.position {
            Position::TwoIntersecting => sub(&points.shoulder, &p[2]),
            Position::TwoParallel => sub(&p[1], &p[2]),
        };
        let wrist = FixedSp2::new(&h[3], &h[4]);
        Parts {
            axes: [
                Axis::new(&h[0]),
                Axis::new(&h[1]),
                Axis::new(&h[2]),
                Axis::new(&h[3]),
                Axis::new(&h[4]),
                Axis::new(&h[5]),
            ],
            elbow: $sp3(&h[2], &centre3, &elbow_from),
            centre3,
            shoulder: FixedSp2::new(&h[0], &h[1]),
            height: FixedSp4::new(&h[1], &h[0]),
            centre_height: dot(&h[1], &sub(&points.centre, &p[0])),
            wrist,
            axis6: wrist.$second(&h[5]),
            six: $first(&h[5], &points.across6),
        }
    }};
}

impl Parts {
    /// The parts of `arm` (a 6R plan's, at compile time).
    pub(super) const fn new(arm: &PoeArm<6>, points: &Points) -> Parts {
        parts!(arm, points, FixedSp3::new, FixedFirst::new, second_const)
    }

    /// [`Parts::new`] at run time (a 7R plan's, per free value): the same values.
    pub(super) fn new_runtime(arm: &PoeArm<6>, points: &Points) -> Parts {
        parts!(
            arm,
            points,
            FixedSp3::new_runtime,
            FixedFirst::new_runtime,
            second
        )
    }
}

/// Joints 1-3 of one branch, with its flags, before the wrist.
#[derive(Clone, Copy)]
struct Arm3 {
    q: [f64; 3],
    /// `(sin, cos)` of each of `q`.
    sc: [(f64, f64); 3],
    /// `Raw::miss`.
    miss: f64,
    shoulder: Sign,
    elbow: Sign,
    exact: bool,
    singular: Singularity,
    /// The branches asked for with these shoulder and elbow roots (a mask of
    /// `Plan::solve_branches`, never empty).
    branches: u8,
}

/// The branches of `mask` at root `i` of a two-root step whose branches `of` selects: `Some`
/// when only one of the two roots is asked for (the other is not computed).
pub(super) fn only_root(mask: u8, of: fn(Sign) -> u8) -> Option<usize> {
    match (mask & of(Sign::Plus) != 0, mask & of(Sign::Minus) != 0) {
        (true, false) => Some(0),
        (false, true) => Some(1),
        _ => None,
    }
}

/// The angles and `(sin, cos)` of up to two roots whose branches `of` selects from `mask`
/// (the roots not asked for are left at 0): both by two-lane forms when both are asked for.
#[inline(always)]
pub(super) fn angles_sin_cos(
    roots: &[Turn],
    mask: u8,
    of: fn(Sign) -> u8,
) -> ([f64; 2], [(f64, f64); 2]) {
    match (roots, only_root(mask, of)) {
        (&[t0, t1], None) => (Turn::angles(t0, t1), Turn::sin_cos_pair(t0, t1)),
        _ => {
            let mut angles = [0.0; 2];
            let mut scs = [(0.0, 1.0); 2];
            for (i, t) in roots.iter().enumerate().take(2) {
                if mask & of(Sign::of_index(i)) != 0 {
                    angles[i] = t.angle();
                    scs[i] = t.sin_cos();
                }
            }
            (angles, scs)
        }
    }
}

/// A 7R plan's free joint where its motion fixes the meeting point of axes 1 and 2 (its axis
/// passes through it) and it comes between joints 2 and 3 of the 6R: its axis and the
/// `(sin, cos)` of its value. The 6R is then solved unmoved, the free joint's rotation applied
/// where it acts: `|E_3 c0 - s|` does not depend on it (the elbow is solved once a pose), the
/// SP2 of joints 1, 2 meets `R_f (E_3 c0 - s)`, and the wrist is `(R_1 R_2 R_f R_3)^T R_G`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Free {
    pub axis: Axis,
    pub sc: (f64, f64),
}

/// What a pose gives before the free joint's value (axes 1, 2 meeting): the wrist centre's
/// offset from the shoulder and its SP2 parts, the elbow's roots (angles and `(sin, cos)`),
/// each root's `E_3 c0 - s`, and the wrist's goals `R_G h6`, `R_G x6`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Prepared {
    x: Vec3,
    /// `Raw::miss` of every branch.
    miss: f64,
    x_parts: Sp2Point,
    elbows: Solutions<Turn, 2>,
    q3s: [f64; 2],
    sc3s: [(f64, f64); 2],
    v0s: [Vec3; 2],
    goal6: Vec3,
    goal_across: Vec3,
}

/// [`Prepared`] of the displacement `g` (axes 1, 2 meeting).
#[inline(always)]
pub(super) fn prepare(
    arm: &PoeArm<6>,
    points: &Points,
    parts: &Parts,
    g: &Displacement,
) -> Prepared {
    let p = &arm.points;
    let s = &points.shoulder;
    let x = sub(&g.apply(&points.centre), s);
    let distance = norm(&x);
    let elbows = parts.elbow.solve(distance, EXACT_TOLERANCE);
    let (q3s, sc3s) = angles_sin_cos(elbows.as_slice(), 0xff, Sign::elbows);
    let v0 = |sc3| sub(&add(&parts.axes[2].rotate(sc3, &parts.centre3), &p[2]), s);
    Prepared {
        x,
        miss: if elbows.is_exact() {
            0.0
        } else {
            parts.elbow.miss(distance)
        },
        // SP2's first point is the same for both elbow roots (and every free value).
        x_parts: parts.shoulder.first_with_norm(&x, distance),
        elbows,
        q3s,
        sc3s,
        v0s: [v0(sc3s[0]), v0(sc3s[1])],
        goal6: mul_vec(&g.rotation, &arm.axes[5]),
        goal_across: mul_vec(&g.rotation, &points.across6),
    }
}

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
    if points.position == Position::TwoIntersecting {
        let prepared = prepare(arm, points, parts, g);
        return solve_prepared(arm, parts, &prepared, None, seed, mask, emit);
    }
    let c = g.apply(&points.centre);
    let mut first = [None; 4];
    parallel(arm, parts, &c, seed, mask, &mut first);
    let goal6 = mul_vec(&g.rotation, &arm.axes[5]);
    let goal_across = mul_vec(&g.rotation, &points.across6);
    for a in first.iter().flatten() {
        // Branches with joints 1-3 outside the limits are dropped before their wrist.
        let Some(q) = mapped(&arm.limits, seed, 0, &a.q) else {
            continue;
        };
        wrist(arm, parts, &goal6, &goal_across, None, a, &q, seed, emit);
    }
}

/// The branches of a [`Prepared`] pose (axes 1, 2 meeting), with the free joint of a 7R
/// plan where [`Free`] applies.
#[allow(
    clippy::too_many_arguments,
    reason = "the solve's inputs, passed through from the plan"
)]
#[inline(always)]
pub(super) fn solve_prepared(
    arm: &PoeArm<6>,
    parts: &Parts,
    prepared: &Prepared,
    free: Option<Free>,
    seed: Option<&[f64; 6]>,
    mask: u8,
    emit: &mut impl FnMut(Raw),
) {
    let mut first = [None; 4];
    intersecting(arm, parts, prepared, free, seed, mask, &mut first);
    for a in first.iter().flatten() {
        // Branches with joints 1-3 outside the limits are dropped before their wrist.
        let Some(q) = mapped(&arm.limits, seed, 0, &a.q) else {
            continue;
        };
        let (goal6, goal_across) = (&prepared.goal6, &prepared.goal_across);
        wrist(arm, parts, goal6, goal_across, free, a, &q, seed, emit);
    }
}

/// One branch at four values of a [`Free`] joint (about `axis`, each lane's `(sin, cos)` in
/// `sc`; the first `count` used), in four lanes ([`lanes::solve`]): lane `i`'s solution, if
/// the branch has one there, goes to `emit(i, ..)` exactly as [`solve_prepared`] would give it
/// for that branch alone. Returns the lanes outside the lanes' common case, whose solution the
/// caller takes from [`solve_prepared`].
#[allow(
    clippy::too_many_arguments,
    reason = "the solve's inputs, passed through from the plan"
)]
#[cfg(feature = "std")]
#[inline(always)]
pub(super) fn branch_lanes(
    arm: &PoeArm<6>,
    parts: &Parts,
    prepared: &Prepared,
    axis: Axis,
    sc: &[(f64, f64); 4],
    count: usize,
    branch: Branch,
    seed: Option<&[f64; 6]>,
    mut emit: impl FnMut(usize, Raw),
) -> [bool; 4] {
    let e = usize::from(branch.elbow == Sign::Minus);
    let Some(v0) = prepared.v0s.get(e).filter(|_| e < prepared.elbows.len()) else {
        // No such elbow root: the branch has no solution at any value.
        return [false; 4];
    };
    let v: [Vec3; 4] = core::array::from_fn(|i| axis.rotate(sc[i], v0));
    let sign = |s: Sign| L::splat(if s == Sign::Plus { 1.0 } else { -1.0 });
    let (s3, c3) = prepared.sc3s[e];
    let elbows = &prepared.elbows;
    let mut singular = Singularity::default();
    if double_root(elbows.len(), elbows.is_exact(), elbows.is_degenerate()) {
        singular.double_root = singular.double_root.with(2);
    }
    let mut other = [false; 4];
    let count = count.min(4);
    for group in (0..count).step_by(LANES) {
        let lane = |f: &dyn Fn(usize) -> f64| {
            L::from(core::array::from_fn::<f64, LANES, _>(|l| {
                f((group + l).min(3))
            }))
        };
        let out = lanes::solve(
            parts,
            prepared,
            &lanes::Input {
                v: core::array::from_fn(|j| lane(&|i| v[i][j])),
                sc3: (L::splat(s3), L::splat(c3)),
                free: Some((axis, (lane(&|i| sc[i].0), lane(&|i| sc[i].1)))),
                shoulder: sign(branch.shoulder),
                wrist: sign(branch.wrist),
            },
        );
        for l in 0..LANES {
            let i = group + l;
            if i >= count {
                break;
            }
            if out.other[l] {
                other[i] = true;
                continue;
            }
            let [q1, q2, q4, q5, q6] = out.q.map(|lane| lane[l]);
            let Some([m1, m2, m3]) = mapped(&arm.limits, seed, 0, &[q1, q2, prepared.q3s[e]])
            else {
                continue;
            };
            let Some([m4, m5, m6]) = mapped(&arm.limits, seed, 3, &[q4, q5, q6]) else {
                continue;
            };
            emit(
                i,
                Raw {
                    q: [m1, m2, m3, m4, m5, m6],
                    branch,
                    exact: elbows.is_exact() && out.exact[l],
                    singular,
                    miss: prepared.miss,
                },
            );
        }
    }
    other
}

/// Axes 1, 2 meet at `s`: `|E_3 c0 - s| = |c - s|` (SP3, joint 3, in [`prepare`]), then
/// `R(h1, -q1) (c - s) = R(h2, q2) R_f (E_3 c0 - s)` (SP2, joints 1 and 2; `R_f` the free
/// joint's rotation, identity for a 6R).
#[inline(always)]
fn intersecting(
    arm: &PoeArm<6>,
    parts: &Parts,
    prepared: &Prepared,
    free: Option<Free>,
    seed: Option<&[f64; 6]>,
    mask: u8,
    out: &mut [Option<Arm3>; 4],
) {
    let h = &arm.axes;
    let Prepared {
        x,
        x_parts,
        elbows,
        q3s,
        sc3s,
        v0s,
        ..
    } = prepared;
    let elbow_root = double_root(elbows.len(), elbows.is_exact(), elbows.is_degenerate());
    let mut n = 0;
    for i3 in 0..elbows.len() {
        let mask = mask & Sign::of_index(i3).elbows();
        if mask == 0 {
            continue;
        }
        let (q3, sc3) = (q3s[i3], sc3s[i3]);
        let v = match free {
            Some(f) => f.axis.rotate(f.sc, &v0s[i3]),
            None => v0s[i3],
        };
        let pairs = parts.shoulder.solve(
            x_parts,
            &parts.shoulder.second(&v),
            EXACT_TOLERANCE,
            only_root(mask, Sign::shoulders),
        );
        let mut singular = Singularity::default();
        if elbow_root {
            singular.double_root = singular.double_root.with(2);
        }
        if pairs.is_degenerate() {
            // The centre on axis 1 (joint 1 free) or on axis 2 (joint 2 free): the free one
            // from the seed, the other by SP1.
            let (q1, q2, free) = if norm(&cross(&h[0], x)) <= norm(&cross(&h[1], &v)) {
                let q1 = seed_of(seed, 0);
                let q2 = sp1(&h[1], &v, &rotate(&h[0], -q1, x));
                (q1, q2.first().unwrap_or(0.0), 0)
            } else {
                let q2 = seed_of(seed, 1);
                let t1 = sp1(&h[0], x, &rotate(&h[1], q2, &v));
                (-t1.first().unwrap_or(0.0), q2, 1)
            };
            singular.coupled = Joints::of(&[free]);
            if mask & Sign::Plus.shoulders() == 0 {
                continue;
            }
            if let Some(slot) = out.get_mut(n) {
                *slot = Some(Arm3 {
                    q: [q1, q2, q3],
                    sc: [sc(q1), sc(q2), sc3],
                    miss: prepared.miss,
                    shoulder: Sign::Plus,
                    elbow: Sign::of_index(i3),
                    exact: elbows.is_exact() && pairs.is_exact(),
                    singular,
                    branches: mask & Sign::Plus.shoulders(),
                });
                n += 1;
            }
            continue;
        }
        if double_root(pairs.len(), pairs.is_exact(), false) {
            singular.double_root = singular.double_root.with(0).with(1);
        }
        for (i12, &[t1, t2]) in pairs.as_slice().iter().enumerate() {
            if mask & Sign::of_index(i12).shoulders() == 0 {
                continue;
            }
            if let Some(slot) = out.get_mut(n) {
                let [a1, a2] = Turn::angles(t1, t2);
                let [sc1, sc2] = Turn::sin_cos_pair(t1, t2);
                *slot = Some(Arm3 {
                    q: [-a1, a2, q3],
                    sc: [neg(sc1), sc2, sc3],
                    miss: prepared.miss,
                    shoulder: Sign::of_index(i12),
                    elbow: Sign::of_index(i3),
                    exact: elbows.is_exact() && pairs.is_exact(),
                    singular,
                    branches: mask & Sign::of_index(i12).shoulders(),
                });
                n += 1;
            }
        }
    }
}

/// Axes 2, 3 parallel: the centre's height along them is kept by joints 2 and 3, so
/// `h2 . (E_1^{-1} c) = h2 . c0` (SP4, joint 1); then `|E_3 c0 - p2| = |E_1^{-1} c - p2|`
/// (SP3, joint 3) and SP1 for joint 2.
#[inline(always)]
fn parallel(
    arm: &PoeArm<6>,
    parts: &Parts,
    c: &Vec3,
    seed: Option<&[f64; 6]>,
    mask: u8,
    out: &mut [Option<Arm3>; 4],
) {
    let (h, p) = (&arm.axes, &arm.points);
    let c1 = sub(c, &p[0]);
    let shoulders = parts
        .height
        .solve(&c1, parts.centre_height, EXACT_TOLERANCE);
    let mut n = 0;
    let mut singular1 = Singularity::default();
    let mut roots = [Turn::new(1.0, 0.0); 2];
    let count = if shoulders.is_degenerate() {
        // The centre on axis 1: joint 1 free.
        singular1.coupled = Joints::of(&[0]);
        let (s, c) = sc(-seed_of(seed, 0));
        roots[0] = Turn::new(c, s);
        1
    } else {
        if double_root(shoulders.len(), shoulders.is_exact(), false) {
            singular1.double_root = singular1.double_root.with(0);
        }
        for (r, &t) in roots.iter_mut().zip(shoulders.as_slice()) {
            *r = t;
        }
        shoulders.len()
    };
    for (i1, &t1) in roots.iter().take(count).enumerate() {
        let mask = mask & Sign::of_index(i1).shoulders();
        if mask == 0 {
            continue;
        }
        let (q1, sc_t1) = (-t1.angle(), t1.sin_cos());
        let y = add(&parts.axes[0].rotate(sc_t1, &c1), &p[0]);
        let y2 = sub(&y, &p[1]);
        let distance = norm(&y2);
        let elbows = parts.elbow.solve(distance, EXACT_TOLERANCE);
        let mut singular = singular1;
        if double_root(elbows.len(), elbows.is_exact(), elbows.is_degenerate()) {
            singular.double_root = singular.double_root.with(2);
        }
        for (i3, &e3) in elbows.as_slice().iter().enumerate() {
            if mask & Sign::of_index(i3).elbows() == 0 {
                continue;
            }
            let sc3 = e3.sin_cos();
            let v = sub(
                &add(&parts.axes[2].rotate(sc3, &parts.centre3), &p[2]),
                &p[1],
            );
            let q2 = sp1_turn(&h[1], &v, &y2, EXACT_TOLERANCE);
            let t2 = q2.first().unwrap_or(Turn::new(1.0, 0.0));
            if let Some(slot) = out.get_mut(n) {
                *slot = Some(Arm3 {
                    q: [q1, t2.angle(), e3.angle()],
                    sc: [neg(sc_t1), t2.sin_cos(), sc3],
                    miss: if elbows.is_exact() {
                        0.0
                    } else {
                        parts.elbow.miss(distance)
                    },
                    shoulder: Sign::of_index(i1),
                    elbow: Sign::of_index(i3),
                    exact: shoulders.is_exact() && elbows.is_exact() && q2.is_exact(),
                    singular,
                    branches: mask & Sign::of_index(i3).elbows(),
                });
                n += 1;
            }
        }
    }
}

/// The wrist of one branch of joints 1-3 (`q123`: their values within the limits):
/// `R_w = (R_1 R_2 [R_f] R_3)^T R_G = R_4 R_5 R_6` (`R_f`: a [`Free`] joint's rotation); SP2 turns axis 6 onto `R_w h6` (joints 4, 5),
/// SP1 the rest about axis 6 (joint 6). `goal6` and `goal_across` are `R_G h6` and `R_G x6`
/// (`x6` across axis 6).
#[allow(
    clippy::too_many_arguments,
    reason = "one branch's state, passed through from the solve"
)]
#[inline(always)]
fn wrist(
    arm: &PoeArm<6>,
    parts: &Parts,
    goal6: &Vec3,
    goal_across: &Vec3,
    free: Option<Free>,
    a: &Arm3,
    q123: &[f64; 3],
    seed: Option<&[f64; 6]>,
    emit: &mut impl FnMut(Raw),
) {
    let h = &arm.axes;
    // R_w v = R(h3, -q3) [R(h_f, -v)] R(h2, -q2) R(h1, -q1) R_G v.
    let (s1, s2, s3) = (neg(a.sc[0]), neg(a.sc[1]), neg(a.sc[2]));
    let turn = |v: &Vec3| {
        let axes = &parts.axes;
        let v = axes[1].rotate(s2, &axes[0].rotate(s1, v));
        let v = match free {
            Some(f) => f.axis.rotate(neg(f.sc), &v),
            None => v,
        };
        axes[2].rotate(s3, &v)
    };
    let target6 = turn(goal6);
    let target_across = turn(goal_across);
    let pairs = parts.wrist.solve(
        &parts.wrist.first(&target6),
        &parts.axis6,
        WRIST_TOLERANCE,
        only_root(a.branches, Sign::wrists),
    );
    // One root's joints 4, 5 (`back4`, `back5`: `(sin, cos)` of `-q4`, `-q5`) within the
    // limits, and its joint 6's SP1: the angle's turn (none for an invalid input) and whether
    // it is exact.
    let half = |q4: f64, back4: (f64, f64), q5: f64, back5: (f64, f64)| {
        let [m4, m5] = mapped(&arm.limits, seed, 3, &[q4, q5])?;
        let back = parts.axes[4].rotate(back5, &parts.axes[3].rotate(back4, &target_across));
        let q6 = parts.six.sp1(&back, WRIST_TOLERANCE);
        Some(([m4, m5], q6.first(), q6.is_exact()))
    };
    let mut emit_root = |m45: [f64; 2], q6: f64, wrist: Sign, exact: bool, singular| {
        let Some([m6]) = mapped(&arm.limits, seed, 5, &[q6]) else {
            return;
        };
        emit(Raw {
            q: [q123[0], q123[1], q123[2], m45[0], m45[1], m6],
            branch: Branch {
                shoulder: a.shoulder,
                elbow: a.elbow,
                wrist,
            },
            exact,
            singular,
            miss: a.miss,
        });
    };
    if pairs.is_degenerate() {
        // Axis 6 turned onto axis 4 (s5 = 0 on a PUMA): only a combination of joints 4 and 6
        // is defined; joint 4 from the seed, joint 5 by SP1, joint 6 from the rest.
        if a.branches & Sign::Plus.wrists() == 0 {
            return;
        }
        let q4 = seed_of(seed, 3);
        let q5 = sp1_turn(
            &h[4],
            &h[5],
            &parts.axes[3].rotate(sc(-q4), &target6),
            WRIST_TOLERANCE,
        );
        let t5 = q5.first().unwrap_or(Turn::new(1.0, 0.0));
        let mut singular = a.singular;
        singular.coupled = singular.coupled.with(3).with(5);
        if let Some((m45, t6, exact6)) = half(q4, sc(-q4), t5.angle(), neg(t5.sin_cos())) {
            let exact = a.exact && pairs.is_exact() && q5.is_exact() && exact6;
            emit_root(
                m45,
                t6.map_or(0.0, Turn::angle),
                Sign::Plus,
                exact,
                singular,
            );
        }
        return;
    }
    let mut singular = a.singular;
    if double_root(pairs.len(), pairs.is_exact(), false) {
        singular.double_root = singular.double_root.with(3).with(4);
    }
    // Both roots' joints 4-5, then their joints 6 by one two-lane atan2.
    let mut roots = [None, None];
    for (i, (slot, &[t4, t5])) in roots.iter_mut().zip(pairs.as_slice()).enumerate() {
        // A wrist root not asked for: skipped before its angles.
        if a.branches & Sign::of_index(i).wrists() == 0 {
            continue;
        }
        let [a4, a5] = Turn::angles(t4, t5);
        let [sc4, sc5] = Turn::sin_cos_pair(t4, t5);
        *slot = half(-a4, sc4, a5, neg(sc5));
    }
    let q6s = match roots.map(|r| r.and_then(|(_, t6, _)| t6)) {
        [Some(t0), Some(t1)] => Turn::angles(t0, t1),
        [t0, t1] => [t0.map_or(0.0, Turn::angle), t1.map_or(0.0, Turn::angle)],
    };
    for (i, root) in roots.iter().enumerate() {
        if let Some((m45, _, exact6)) = root {
            let exact = a.exact && pairs.is_exact() && *exact6;
            emit_root(*m45, q6s[i], Sign::of_index(i), exact, singular);
        }
    }
}
