//! The geometry on the bundled arms, a UR5, a KUKA iiwa14, a modified-D-H table, tables with
//! pi/12 angles, and arms without a class; exact results checked against a plain numeric
//! evaluation of the D-H chain.

use super::structure::class_name;
use super::*;
use crate::model::{Convention, DhTable};
use crate::parse::parse_text;

const JACO2: &str = "arm Jaco2 {
    convention: standard,
    base: rot_y(pi),
    tool: rot_z(pi/2),
    joints: {
        j1: revolute { alpha: pi/2, a: 0, d: -0.2755, theta: q },
        j2: revolute { alpha: pi/2, a: 0, d: 0,       theta: q, limits: [49, 311] deg },
        j3: revolute { alpha: pi/2, a: 0, d: -0.41,   theta: q },
        j4: revolute { alpha: pi/2, a: 0, d: -0.0098, theta: q, limits: [32, 328] deg },
        j5: revolute { alpha: pi/2, a: 0, d: -0.3111, theta: q },
        j6: revolute { alpha: pi/2, a: 0, d: 0,       theta: q, limits: [65, 295] deg },
        j7: revolute { alpha: pi,   a: 0, d: -0.2638, theta: q },
    },
}";

const PUMA560: &str = "arm Puma560 {
    convention: standard,
    joints: {
        j1: revolute { alpha: pi/2,  a: 0,      d: 0,       theta: q },
        j2: revolute { alpha: 0,     a: 0.4318, d: 0,       theta: q },
        j3: revolute { alpha: -pi/2, a: 0.0203, d: 0.15005, theta: q },
        j4: revolute { alpha: pi/2,  a: 0,      d: 0.4318,  theta: q },
        j5: revolute { alpha: -pi/2, a: 0,      d: D5,      theta: q },
        j6: revolute { alpha: 0,     a: 0,      d: 0,       theta: q },
    },
}";

const PANDA: &str = "arm Panda {
    convention: modified,
    tool: trans(0, 0, 0.107),
    joints: {
        j1: revolute { alpha: 0,     a: 0,       d: 0.333, theta: q },
        j2: revolute { alpha: -pi/2, a: 0,       d: 0,     theta: q },
        j3: revolute { alpha: pi/2,  a: 0,       d: 0.316, theta: q },
        j4: revolute { alpha: pi/2,  a: 0.0825,  d: 0,     theta: q },
        j5: revolute { alpha: -pi/2, a: -0.0825, d: 0.384, theta: q },
        j6: revolute { alpha: pi/2,  a: 0,       d: 0,     theta: q },
        j7: revolute { alpha: pi/2,  a: 0.088,   d: 0,     theta: q },
    },
}";

const UR5: &str = "arm Ur5 {
    convention: standard,
    joints: {
        j1: revolute { alpha: pi/2,  a: 0,        d: 0.089159, theta: q },
        j2: revolute { alpha: ALPHA2, a: -0.425,  d: 0,        theta: q },
        j3: revolute { alpha: 0,     a: -0.39225, d: 0,        theta: q },
        j4: revolute { alpha: pi/2,  a: 0,        d: 0.10915,  theta: q },
        j5: revolute { alpha: -pi/2, a: 0,        d: 0.09465,  theta: q },
        j6: revolute { alpha: 0,     a: 0,        d: 0.0823,   theta: q },
    },
}";

const IIWA14: &str = "arm Iiwa14 {
    convention: standard,
    joints: {
        j1: revolute { alpha: -pi/2, a: 0, d: 0.36,  theta: q },
        j2: revolute { alpha: pi/2,  a: 0, d: 0,     theta: q },
        j3: revolute { alpha: pi/2,  a: 0, d: 0.42,  theta: q },
        j4: revolute { alpha: -pi/2, a: 0, d: 0,     theta: q },
        j5: revolute { alpha: -pi/2, a: 0, d: 0.4,   theta: q },
        j6: revolute { alpha: pi/2,  a: 0, d: 0,     theta: q },
        j7: revolute { alpha: 0,     a: 0, d: 0.126, theta: q },
    },
}";

/// A PUMA-like arm in modified (Craig) D-H, with offsets on theta and a base and tool.
const PUMA_MODIFIED: &str = "arm PumaCraig {
    convention: modified,
    base: trans(0, 0, 0.6604) * rot_z(pi/2),
    tool: trans(0, 0, 0.05625),
    joints: {
        j1: revolute { alpha: 0,     a: 0,      d: 0,       theta: q },
        j2: revolute { alpha: -pi/2, a: 0,      d: 0,       theta: q - pi/2 },
        j3: revolute { alpha: 0,     a: 0.4318, d: 0.1501,  theta: q },
        j4: revolute { alpha: -pi/2, a: 0.0203, d: 0.4331,  theta: q + pi },
        j5: revolute { alpha: pi/2,  a: 0,      d: 0,       theta: q },
        j6: revolute { alpha: -pi/2, a: 0,      d: 0,       theta: q },
    },
}";

/// Twists and offsets in multiples of pi/12 (√2 and √3 in the coordinates), with a prismatic
/// joint and a length that cancels across rows.
const TWELFTHS: &str = "arm Twelfths {
    convention: standard,
    base: rot_x(pi/12) * trans(0.1, -0.2, 0.3),
    tool: rot_y(-pi/6) * trans(0, 0, 0.05),
    joints: {
        j1: revolute  { alpha: pi/12,   a: 0.1,  d: 0.2,     theta: q + pi/4 },
        j2: revolute  { alpha: -pi/4,   a: 0.05, d: -0.1,    theta: q },
        j3: prismatic { alpha: 5*pi/12, a: 0,    d: q + 0.3, theta: pi/3 },
        j4: revolute  { alpha: 2*pi/3,  a: -0.05, d: 0,      theta: q - 7*pi/12 },
        j5: revolute  { alpha: pi/6,    a: 0.02, d: 0.01,    theta: q },
    },
}";

fn table(src: &str) -> DhTable {
    parse_text(src).unwrap_or_else(|e| panic!("table parses: {e}"))
}

fn puma(d5: &str) -> DhTable {
    table(&PUMA560.replace("D5", d5))
}

fn ur5(alpha2: &str) -> DhTable {
    table(&UR5.replace("ALPHA2", alpha2))
}

type M = ([[f64; 3]; 3], [f64; 3]);

fn mul(a: &M, b: &M) -> M {
    let mut r = [[0.0; 3]; 3];
    let mut p = a.1;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a.0[i][k] * b.0[k][j]).sum();
        }
        p[i] += (0..3).map(|k| a.0[i][k] * b.1[k]).sum::<f64>();
    }
    (r, p)
}

/// The D-H frames `world_T_i` (`i = 0..=n`, frame 0 after the base), then the tool, in plain
/// `f64`, straight from the table's definitions (no code shared with the geometry).
fn dh_frames(t: &DhTable, q: &[f64]) -> (Vec<M>, M) {
    let rz = |x: f64| {
        let (s, c) = x.sin_cos();
        ([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], [0.0; 3])
    };
    let rx = |x: f64| {
        let (s, c) = x.sin_cos();
        ([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]], [0.0; 3])
    };
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let tz = |x: f64| (id, [0.0, 0.0, x]);
    let tx = |x: f64| (id, [x, 0.0, 0.0]);
    let mut frames = vec![t.base.matrix()];
    for (j, &qi) in t.joints.iter().zip(q) {
        let (theta, d) = match j.kind {
            crate::model::JointKind::Revolute => (j.theta.value + qi, j.d.value),
            crate::model::JointKind::Prismatic => (j.theta.value, j.d.value + qi),
        };
        let (alpha, a) = (j.alpha.value, j.a.value);
        let link = match t.convention {
            Convention::Standard => mul(&mul(&mul(&rz(theta), &tz(d)), &tx(a)), &rx(alpha)),
            Convention::Modified => mul(&mul(&mul(&rx(alpha), &tx(a)), &rz(theta)), &tz(d)),
        };
        let last = *frames.last().expect("base frame");
        frames.push(mul(&last, &link));
    }
    let tool = mul(frames.last().expect("frames"), &t.tool.matrix());
    (frames, tool)
}

fn close(a: &M, b: &M, what: &str) {
    for i in 0..3 {
        assert!(
            (a.1[i] - b.1[i]).abs() < 1e-12,
            "{what}: p {:?} vs {:?}",
            a.1,
            b.1
        );
        for j in 0..3 {
            assert!(
                (a.0[i][j] - b.0[i][j]).abs() < 1e-12,
                "{what}: R {:?} vs {:?}",
                a.0,
                b.0
            );
        }
    }
}

fn close3(a: [f64; 3], b: [f64; 3], what: &str) {
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < 1e-12, "{what}: {a:?} vs {b:?}");
    }
}

/// The exact POE at q = 0 against the D-H chain: the tool frame, each axis direction (z of
/// the joint's D-H frame) and point (that frame's origin); and the model's FK at a few
/// configurations.
fn check_against_dh(t: &DhTable) -> (JointModel, Poe) {
    let model = JointModel::from_dh(t).unwrap_or_else(|e| panic!("{}: {e}", t.name));
    let poe = model.poe().expect("no overflow");
    let n = t.dof();
    let (frames, tool) = dh_frames(t, &vec![0.0; n]);
    close(
        &poe.tool.to_f64(),
        &tool,
        &format!("{} tool at q = 0", t.name),
    );
    for (i, axis) in poe.axes.iter().enumerate() {
        // Standard: joint i turns about z_{i-1}; modified: about z_i.
        let f = match t.convention {
            Convention::Standard => &frames[i],
            Convention::Modified => &frames[i + 1],
        };
        let z = [f.0[0][2], f.0[1][2], f.0[2][2]];
        close3(
            frame::to_f64_3(&axis.h),
            z,
            &format!("{} h_{}", t.name, i + 1),
        );
        close3(
            frame::to_f64_3(&axis.p),
            f.1,
            &format!("{} p_{}", t.name, i + 1),
        );
    }
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    for _ in 0..5 {
        let q: Vec<f64> = (0..n)
            .map(|_| {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 6.0
            })
            .collect();
        let fk = model.fk_f64(&q).expect("length matches");
        close(&fk, &dh_frames(t, &q).1, &format!("{} fk at {q:?}", t.name));
    }
    (model, poe)
}

fn structure(t: &DhTable) -> Structure {
    let s = Structure::of_table(t);
    println!("{s}\n");
    s
}

#[test]
fn exact_poe_matches_the_numeric_chain() {
    for src in [JACO2, PANDA, IIWA14, PUMA_MODIFIED, TWELFTHS] {
        check_against_dh(&table(src));
    }
    check_against_dh(&puma("0"));
    check_against_dh(&ur5("0"));
}

#[test]
fn twelfths_keep_surds_exact() {
    let (_, poe) = check_against_dh(&table(TWELFTHS));
    // The axes are unit vectors exactly, with √2 and √3 in their coordinates.
    let mut surds = false;
    for a in &poe.axes {
        let n = frame::dot(&a.h, &a.h).expect("no overflow");
        assert_eq!(n, Exact::ONE, "|h|^2 = {n}");
        surds |=
            a.h.iter()
                .any(|x| x.coefficients()[1..].iter().any(|c| !c.is_zero()));
    }
    assert!(surds, "pi/12 twists should put surds into the axes");
}

#[test]
fn puma560_has_a_spherical_wrist() {
    let t = puma("0");
    let s = structure(&t);
    let IkClass::SphericalWrist {
        wrist,
        centre,
        position,
    } = s.class
    else {
        panic!("PUMA 560: {}", s.reason)
    };
    assert_eq!(wrist, [3, 4, 5]);
    assert!(
        matches!(
            position,
            PositionSolve::TwoIntersecting { axes: [0, 1], .. }
        ),
        "{position:?}"
    );
    // The wrist centre is the origin of D-H frame 4 (= 5).
    let (frames, _) = dh_frames(&t, &[0.0; 6]);
    close3(frame::to_f64_3(&centre), frames[4].1, "wrist centre");
    assert_eq!(s.free_joint, None);
    assert_eq!(s.concurrent.len(), 1, "{:?}", s.concurrent);
    // Axes 2 and 3 parallel, 1 and 2 meeting at the base origin, 4 and 6 coincide at q = 0
    // (not for every q).
    let pair = |i: usize, j: usize| {
        *s.pairs
            .iter()
            .find(|p| p.i == i && p.j == j)
            .expect("pair listed")
    };
    assert_eq!(pair(1, 2).relation, Relation::Parallel);
    assert!(
        matches!(pair(0, 1).relation, Relation::Intersecting { point } if frame::is_zero3(&point))
    );
    assert_eq!(pair(3, 5).relation, Relation::Collinear);
    assert!(!pair(3, 5).always, "4 and 6 coincide only at q5 = 0");
    assert!(!pair(3, 5).perpendicular);
}

#[test]
fn modified_puma_has_the_same_class() {
    let s = structure(&table(PUMA_MODIFIED));
    assert!(
        matches!(
            s.class,
            IkClass::SphericalWrist {
                wrist: [3, 4, 5],
                position: PositionSolve::TwoIntersecting { axes: [0, 1], .. },
                ..
            }
        ),
        "{}",
        s.reason
    );
}

#[test]
fn ur5_has_three_parallel_axes() {
    let s = structure(&ur5("0"));
    let IkClass::ThreeParallel {
        parallel,
        intersecting,
    } = s.class
    else {
        panic!("UR5: {}", s.reason)
    };
    assert_eq!(parallel, [1, 2, 3]);
    assert!(
        matches!(intersecting, Some(([4, 5], _))),
        "{intersecting:?}"
    );
    assert_eq!(s.parallel, vec![[1, 2, 3]]);
    assert!(s.concurrent.is_empty(), "UR5 has no spherical wrist");
}

/// With joint 3 fixed, a spherical wrist (joints 5, 6, 7) and the position from axes 1 and 2,
/// which meet: the class of the JACO2 and the iiwa14.
#[track_caller]
fn assert_wrist_after_fixing_joint_3(s: &Structure) {
    assert_eq!(s.free_joint, Some(2), "{}", s.reason);
    assert!(
        matches!(
            s.class,
            IkClass::SphericalWrist {
                wrist: [4, 5, 6],
                position: PositionSolve::TwoIntersecting { axes: [0, 1], .. },
                ..
            }
        ),
        "{:?}",
        s.class
    );
}

#[test]
fn iiwa14_fixes_q3() {
    let s = structure(&table(IIWA14));
    assert_wrist_after_fixing_joint_3(&s);
    // Shoulder, elbow and wrist: axes 1-2-3, 3-4-5 and 5-6-7 each meet in one point.
    let triples: Vec<[usize; 3]> = s.concurrent.iter().map(|(k, _)| *k).collect();
    assert_eq!(triples, vec![[0, 1, 2], [2, 3, 4], [4, 5, 6]]);
}

#[test]
fn jaco2_fixes_theta3() {
    let s = structure(&table(JACO2));
    assert_wrist_after_fixing_joint_3(&s);
    // Fixing the elbow (joint 4) or a wrist joint leaves no class.
    let candidates: Vec<usize> = s.free_candidates.iter().map(|(j, _)| *j).collect();
    assert!(!candidates.contains(&3), "{candidates:?}");
    assert!(
        candidates.contains(&0) && candidates.contains(&1),
        "{candidates:?}"
    );
}

#[test]
fn panda_with_q7_fixed_has_a_spherical_shoulder() {
    let s = structure(&table(PANDA));
    // No spherical wrist: axes 6 and 7 are 0.088 m apart. The shoulder (1, 2, 3) is spherical,
    // and with q7 fixed axes 5 and 6 meet: SP3 for q4 (the distance shoulder to the 5-6
    // point), SP2 for q6, q5, then the shoulder's orientation (He and Liu's q7 parametrisation).
    assert_eq!(s.free_joint, Some(6), "{}", s.reason);
    assert!(
        matches!(
            s.class,
            IkClass::SphericalShoulder {
                shoulder: [0, 1, 2],
                position: PositionSolve::TwoIntersecting { axes: [5, 4], .. },
                ..
            }
        ),
        "{:?}",
        s.class
    );
    assert!(
        s.concurrent.iter().all(|(k, _)| *k == [0, 1, 2]),
        "{:?}",
        s.concurrent
    );
    let skew67 = s
        .pairs
        .iter()
        .find(|p| p.i == 5 && p.j == 6)
        .expect("pair 6-7");
    assert_eq!(skew67.relation, Relation::Skew);
    // What fixing q3 (the first choice) lacks, in words.
    assert!(
        s.reason.contains(
            "joint 3 was tried first: fixing it leaves no spherical wrist (axes 5, 6, 7: axes 6 \
             and 7 do not meet (0.088 m apart))"
        ),
        "{}",
        s.reason
    );
    assert!(
        s.reason.contains("axes 2 and 4 are parallel at q = 0"),
        "{}",
        s.reason
    );
    assert!((skew67.distance - 0.088).abs() < 1e-12);
}

#[test]
fn broken_wrist_has_no_class() {
    let s = structure(&puma("0.05"));
    assert_eq!(s.class, IkClass::None);
    assert!(s.reason.contains("no spherical wrist"), "{}", s.reason);
    assert!(s.reason.contains("0.05 m apart"), "{}", s.reason);
    assert_eq!(class_name(&s.class), "none");
}

#[test]
fn calibration_offsets_break_exactness() {
    // A length offset of 1e-4: the wrist axes miss by exactly that.
    let s = structure(&puma("0.0001"));
    assert_eq!(s.class, IkClass::None);
    assert!(s.reason.contains("0.0001 m apart"), "{}", s.reason);
    assert!(s.poe.is_some());
    // An angle offset of 1e-4 rad: no exact model at all, and the reason names the value.
    let s = structure(&ur5("1e-4"));
    assert_eq!(s.class, IkClass::None);
    assert!(s.poe.is_none());
    assert!(
        s.reason
            .contains("alpha of j2 = 0.0001 rad is not an exact multiple of pi/12"),
        "{}",
        s.reason
    );
    assert!(format!("{s}").contains("no exact model"));
}

#[test]
fn reversed_joint_is_a_negated_axis() {
    let model = JointModel::from_dh(&puma("0")).expect("exact");
    let mut reversed = model.clone();
    reversed.joints[2].axis = frame::unit(2, true);
    let q = [0.3, -0.7, 1.1, 0.2, -0.4, 0.9];
    let mut q_neg = q;
    q_neg[2] = -q[2];
    let a = model.fk_f64(&q).expect("6 joints");
    let b = reversed.fk_f64(&q_neg).expect("6 joints");
    close(&a, &b, "reversed joint 3");
    let h = reversed.poe().expect("exact").axes[2].h;
    let h0 = model.poe().expect("exact").axes[2].h;
    assert_eq!(h, h0.map(|x| x.neg()));
    // Reversal changes no relation: the structure is the same.
    assert_eq!(
        Structure::of_model(&reversed).class,
        Structure::of_model(&model).class
    );
}

#[test]
fn display_says_what_was_found() {
    let text = format!("{}", Structure::of_table(&table(JACO2)));
    assert!(
        text.contains("joint 3 (j3) is the redundancy parameter"),
        "{text}"
    );
    assert!(
        text.contains("three consecutive axes through one point"),
        "{text}"
    );
    let text = format!("{}", Structure::of_table(&ur5("0")));
    assert!(text.contains("axes 2, 3 and 4 are parallel"), "{text}");
}
