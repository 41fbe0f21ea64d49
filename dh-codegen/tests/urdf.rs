//! The URDF front end on real robot descriptions (`tests/urdf/`, sources and licenses in each
//! file's header): every file parses and lowers; the lowered chain's forward kinematics
//! against an independent product of the file's literal values, and against the
//! manufacturers' D-H parameters (UR5, Panda) up to stated base and tool transforms; the
//! snapping bound; every error with its line and column.
#![allow(clippy::expect_used, reason = "tests fail loudly")]
#![allow(
    clippy::approx_constant,
    reason = "the files' own literal values (1.57079632679, 3.14159265359), on purpose"
)]

use dh_codegen::geometry::{GeometryError, JointModel};
use dh_codegen::joints::{Axis, JointChain, OpKind};
use dh_codegen::model::JointKind;
use dh_codegen::urdf::{Snap, Urdf, UrdfChain, UrdfError, UrdfErrorKind};
use dh_core::rng::XorShift;
use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

const UR5: &str = include_str!("urdf/ur5_robot.urdf");
const PANDA: &str = include_str!("urdf/panda.urdf");
const KINOVA: &str = include_str!("urdf/kinova_j2s6s200.urdf");
const PR2: &str = include_str!("urdf/pr2.urdf");
const XARM7: &str = include_str!("urdf/xarm7.urdf");

fn parse(text: &str) -> Urdf {
    Urdf::parse(text).unwrap_or_else(|e| panic!("{e}"))
}

fn chain(text: &str, base: Option<&str>, tip: Option<&str>, snap: Snap) -> UrdfChain {
    parse(text)
        .chain(base, tip, snap)
        .unwrap_or_else(|e| panic!("{e}"))
}

// ---------------------------------------------------------------------------------------------
// A numeric evaluator of a JointChain (nothing in dh-codegen evaluates inexact angles).

fn unit(axis: Axis) -> Unit<Vector3<f64>> {
    match axis {
        Axis::X => Vector3::x_axis(),
        Axis::Y => Vector3::y_axis(),
        Axis::Z => Vector3::z_axis(),
    }
}

fn ops_iso(ops: &[dh_codegen::joints::Op]) -> Isometry3<f64> {
    ops.iter().fold(Isometry3::identity(), |t, op| {
        t * match op.kind {
            OpKind::Rot(a, v) => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&unit(a), v.value),
            ),
            OpKind::Shift(a, v) => {
                let mut t = Vector3::zeros();
                t[a.index()] = v.value;
                Isometry3::from_parts(Translation3::from(t), UnitQuaternion::identity())
            }
            OpKind::Trans(t) => Isometry3::translation(t[0].value, t[1].value, t[2].value),
        }
    })
}

/// `base_T_tool` of the lowered chain at `q`.
fn fk(chain: &JointChain, q: &[f64]) -> Isometry3<f64> {
    assert_eq!(q.len(), chain.dof());
    assert!(
        chain.base.is_identity(),
        "a URDF chain starts at its base link"
    );
    let mut t = Isometry3::identity();
    for (joint, &qi) in chain.joints.iter().zip(q) {
        let x = if joint.reversed { -qi } else { qi } + joint.offset.value;
        t *= ops_iso(&joint.fixed);
        t *= match joint.kind {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&unit(joint.axis), x),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(unit(joint.axis).into_inner() * x),
                UnitQuaternion::identity(),
            ),
        };
    }
    t * ops_iso(&chain.tool)
}

// ---------------------------------------------------------------------------------------------
// The independent reference: the file's literal values, typed in here, multiplied as 4x4
// matrices with nalgebra's own roll-pitch-yaw.

#[derive(Clone, Copy)]
enum Motion {
    Fixed,
    Revolute([f64; 3]),
    Prismatic([f64; 3]),
}

#[derive(Clone, Copy)]
struct Lit {
    name: &'static str,
    xyz: [f64; 3],
    rpy: [f64; 3],
    motion: Motion,
}

const fn rev(name: &'static str, xyz: [f64; 3], rpy: [f64; 3], axis: [f64; 3]) -> Lit {
    Lit {
        name,
        xyz,
        rpy,
        motion: Motion::Revolute(axis),
    }
}

const fn fixed(name: &'static str, xyz: [f64; 3], rpy: [f64; 3]) -> Lit {
    Lit {
        name,
        xyz,
        rpy,
        motion: Motion::Fixed,
    }
}

const fn pri(name: &'static str, xyz: [f64; 3], rpy: [f64; 3], axis: [f64; 3]) -> Lit {
    Lit {
        name,
        xyz,
        rpy,
        motion: Motion::Prismatic(axis),
    }
}

/// The frames of the joints (after their origin, before their motion) and the tool.
fn reference_frames(
    lits: &[Lit],
    q: &[f64],
) -> (Vec<nalgebra::Matrix4<f64>>, nalgebra::Matrix4<f64>) {
    let mut t = nalgebra::Matrix4::identity();
    let mut frames = Vec::new();
    let mut qs = q.iter();
    for lit in lits {
        let [r, p, y] = lit.rpy;
        let origin = Translation3::new(lit.xyz[0], lit.xyz[1], lit.xyz[2]).to_homogeneous()
            * Rotation3::from_euler_angles(r, p, y).to_homogeneous();
        t *= origin;
        frames.push(t);
        let motion = match lit.motion {
            Motion::Fixed => nalgebra::Matrix4::identity(),
            Motion::Revolute(a) => {
                let qi = *qs.next().expect("enough q");
                Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(a)), qi)
                    .to_homogeneous()
            }
            Motion::Prismatic(a) => {
                let qi = *qs.next().expect("enough q");
                Translation3::from(Vector3::from(a).normalize() * qi).to_homogeneous()
            }
        };
        t *= motion;
    }
    assert!(qs.next().is_none(), "q longer than the chain");
    (frames, t)
}

fn reference(lits: &[Lit], q: &[f64]) -> nalgebra::Matrix4<f64> {
    reference_frames(lits, q).1
}

fn max_diff(a: &nalgebra::Matrix4<f64>, b: &nalgebra::Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

fn random_q(rng: &mut XorShift, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-PI, PI)).collect()
}

const H: f64 = FRAC_PI_2;

/// The UR5's `base_link` to `tool0`, as ur5_robot.urdf writes it.
const UR5_LITS: [Lit; 7] = [
    rev(
        "shoulder_pan_joint",
        [0.0, 0.0, 0.089159],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "shoulder_lift_joint",
        [0.0, 0.13585, 0.0],
        [0.0, 1.57079632679, 0.0],
        [0.0, 1.0, 0.0],
    ),
    rev(
        "elbow_joint",
        [0.0, -0.1197, 0.425],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ),
    rev(
        "wrist_1_joint",
        [0.0, 0.0, 0.39225],
        [0.0, 1.57079632679, 0.0],
        [0.0, 1.0, 0.0],
    ),
    rev(
        "wrist_2_joint",
        [0.0, 0.093, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "wrist_3_joint",
        [0.0, 0.0, 0.09465],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ),
    fixed(
        "wrist_3_link-tool0_fixed_joint",
        [0.0, 0.0823, 0.0],
        [-1.57079632679, 0.0, 0.0],
    ),
];

/// The Panda's `panda_link0` to `panda_hand`.
const PANDA_LITS: [Lit; 9] = [
    rev(
        "panda_joint1",
        [0.0, 0.0, 0.333],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint2",
        [0.0, 0.0, 0.0],
        [-1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint3",
        [0.0, -0.316, 0.0],
        [1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint4",
        [0.0825, 0.0, 0.0],
        [1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint5",
        [-0.0825, 0.384, 0.0],
        [-1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint6",
        [0.0, 0.0, 0.0],
        [1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "panda_joint7",
        [0.088, 0.0, 0.0],
        [1.57079632679, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    fixed("panda_joint8", [0.0, 0.0, 0.107], [0.0, 0.0, 0.0]),
    fixed(
        "panda_hand_joint",
        [0.0, 0.0, 0.0],
        [0.0, 0.0, -0.785398163397],
    ),
];

/// The JACO2 (j2s6s200) from its root `base` to `j2s6s200_end_effector`.
const KINOVA_LITS: [Lit; 8] = [
    fixed(
        "jaco_mounting_block_to_j2s6s200_link_base",
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.57079632679],
    ),
    rev(
        "j2s6s200_joint_1",
        [0.0, 0.0, 0.15675],
        [0.0, 3.14159265359, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "j2s6s200_joint_2",
        [0.0, 0.0016, -0.11875],
        [-1.57079632679, 0.0, 3.14159265359],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "j2s6s200_joint_3",
        [0.0, -0.410, 0.0],
        [0.0, 3.14159265359, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "j2s6s200_joint_4",
        [0.0, 0.2073, -0.0114],
        [-1.57079632679, 0.0, 3.14159265359],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "j2s6s200_joint_5",
        [0.0, 0.0, -0.10375],
        [1.57079632679, 0.0, 3.14159265359],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "j2s6s200_joint_6",
        [0.0, 0.10375, 0.0],
        [-1.57079632679, 0.0, 3.14159265359],
        [0.0, 0.0, 1.0],
    ),
    fixed(
        "j2s6s200_joint_end_effector",
        [0.0, 0.0, -0.1600],
        [3.14159265359, 1.57079632679, 0.0],
    ),
];

/// The PR2's `base_link` to `r_gripper_palm_link`: torso lift and right arm.
const PR2_LITS: [Lit; 11] = [
    pri(
        "torso_lift_joint",
        [-0.05, 0.0, 0.739675],
        [0.0; 3],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "r_shoulder_pan_joint",
        [0.0, -0.188, 0.0],
        [0.0; 3],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "r_shoulder_lift_joint",
        [0.1, 0.0, 0.0],
        [0.0; 3],
        [0.0, 1.0, 0.0],
    ),
    rev(
        "r_upper_arm_roll_joint",
        [0.0, 0.0, 0.0],
        [0.0; 3],
        [1.0, 0.0, 0.0],
    ),
    fixed("r_upper_arm_joint", [0.0; 3], [0.0; 3]),
    rev(
        "r_elbow_flex_joint",
        [0.4, 0.0, 0.0],
        [0.0; 3],
        [0.0, 1.0, 0.0],
    ),
    rev("r_forearm_roll_joint", [0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]),
    fixed("r_forearm_joint", [0.0; 3], [0.0; 3]),
    rev(
        "r_wrist_flex_joint",
        [0.321, 0.0, 0.0],
        [0.0; 3],
        [0.0, 1.0, 0.0],
    ),
    rev("r_wrist_roll_joint", [0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]),
    fixed("r_gripper_palm_joint", [0.0; 3], [0.0; 3]),
];

/// The xArm 7's `world` to `link_eef`.
const XARM7_LITS: [Lit; 9] = [
    fixed("world_joint", [0.0; 3], [0.0; 3]),
    rev("joint1", [0.0, 0.0, 0.267], [0.0; 3], [0.0, 0.0, 1.0]),
    rev("joint2", [0.0; 3], [-1.5708, 0.0, 0.0], [0.0, 0.0, 1.0]),
    rev(
        "joint3",
        [0.0, -0.293, 0.0],
        [1.5708, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "joint4",
        [0.0525, 0.0, 0.0],
        [1.5708, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev(
        "joint5",
        [0.0775, -0.3425, 0.0],
        [1.5708, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    rev("joint6", [0.0; 3], [1.5708, 0.0, 0.0], [0.0, 0.0, 1.0]),
    rev(
        "joint7",
        [0.076, 0.097, 0.0],
        [-1.5708, 0.0, 0.0],
        [0.0, 0.0, 1.0],
    ),
    fixed("joint_eef", [0.0; 3], [0.0; 3]),
];

struct Case {
    file: &'static str,
    text: &'static str,
    base: Option<&'static str>,
    tip: Option<&'static str>,
    lits: &'static [Lit],
}

const CASES: [Case; 5] = [
    Case {
        file: "ur5_robot.urdf",
        text: UR5,
        base: Some("base_link"),
        tip: Some("tool0"),
        lits: &UR5_LITS,
    },
    Case {
        file: "panda.urdf",
        text: PANDA,
        base: None,
        tip: Some("panda_hand"),
        lits: &PANDA_LITS,
    },
    Case {
        file: "kinova_j2s6s200.urdf",
        text: KINOVA,
        base: None,
        tip: Some("j2s6s200_end_effector"),
        lits: &KINOVA_LITS,
    },
    Case {
        file: "pr2.urdf",
        text: PR2,
        base: Some("base_link"),
        tip: Some("r_gripper_palm_link"),
        lits: &PR2_LITS,
    },
    Case {
        file: "xarm7.urdf",
        text: XARM7,
        base: None,
        tip: None,
        lits: &XARM7_LITS,
    },
];

fn dof(lits: &[Lit]) -> usize {
    lits.iter()
        .filter(|l| !matches!(l.motion, Motion::Fixed))
        .count()
}

#[test]
fn the_roll_pitch_yaw_convention_is_urdfs() {
    // URDF: rpy are rotations about the fixed x, y, z axes, in that order: R = Rz(y) Ry(p) Rx(r).
    let (r, p, y) = (0.3, -1.1, 2.0);
    let explicit = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
    let nalgebra_rpy = Rotation3::from_euler_angles(r, p, y);
    assert!((explicit.matrix() - nalgebra_rpy.matrix()).abs().max() < 1e-15);
    let text = format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
           <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
             <origin xyz="0.1 -0.2 0.3" rpy="{r} {p} {y}"/><axis xyz="0 0 1"/></joint></robot>"#
    );
    let lowered = chain(&text, None, None, Snap::Off);
    let lits = [rev("j", [0.1, -0.2, 0.3], [r, p, y], [0.0, 0.0, 1.0])];
    for q in [0.0, 0.7] {
        let d = max_diff(
            &fk(&lowered.chain, &[q]).to_homogeneous(),
            &reference(&lits, &[q]),
        );
        assert!(d < 1e-15, "{d}");
    }
    // The child frame's x axis at q = 0 is the first column of Rz(y) Ry(p) Rx(r):
    // (cos y cos p, sin y cos p, -sin p).
    let x = fk(&lowered.chain, &[0.0]).rotation * Vector3::x();
    let want = Vector3::new(y.cos() * p.cos(), y.sin() * p.cos(), -p.sin());
    assert!((x - want).norm() < 1e-15);
}

#[test]
fn real_files_parse_and_lower() {
    for case in &CASES {
        for snap in [Snap::default(), Snap::Off] {
            let c = chain(case.text, case.base, case.tip, snap);
            assert_eq!(c.chain.dof(), dof(case.lits), "{}", case.file);
        }
    }
    let ur5 = chain(UR5, Some("base_link"), Some("tool0"), Snap::default());
    let names: Vec<&str> = ur5.chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    let elbow = ur5.chain.joints[2].limits.expect("revolute with <limit>");
    assert_eq!((elbow.lower, elbow.upper), (-3.14159265359, 3.14159265359));
    assert_eq!(ur5.chain.joints[1].axis, Axis::Y);
    // The defaults: the root, and the single leaf of a chain.
    let xarm = chain(XARM7, None, None, Snap::default());
    assert_eq!(
        (xarm.base.as_str(), xarm.tip.as_str()),
        ("world", "link_eef")
    );
    // Continuous joints have no limits, even with a <limit lower upper> (the JACO2's).
    let kinova = chain(KINOVA, None, Some("j2s6s200_end_effector"), Snap::default());
    assert!(kinova.chain.joints[0].limits.is_none());
    assert_eq!(
        kinova.chain.joints[1].limits.map(|l| l.lower),
        Some(0.820304748437)
    );
    // The PR2's torso slides.
    let pr2 = chain(
        PR2,
        Some("base_link"),
        Some("r_gripper_palm_link"),
        Snap::default(),
    );
    assert_eq!(pr2.chain.joints[0].kind, JointKind::Prismatic);
    assert_eq!(
        pr2.chain.joints[0].limits.map(|l| (l.lower, l.upper)),
        Some((0.0, 0.31))
    );
    assert_eq!(parse(PR2).root(), "base_footprint");
}

#[test]
fn literal_fk_matches_the_independent_product() {
    let mut rng = XorShift::new(14);
    for case in &CASES {
        let c = chain(case.text, case.base, case.tip, Snap::Off);
        assert!(c.snapped.is_empty());
        for _ in 0..50 {
            let q = random_q(&mut rng, c.chain.dof());
            let d = max_diff(
                &fk(&c.chain, &q).to_homogeneous(),
                &reference(case.lits, &q),
            );
            assert!(d < 1e-13, "{}: {d:e} at {q:?}", case.file);
        }
    }
}

/// The first-order bound of the module docs: `Σ c |δ| L` in position, `Σ c |δ|` in
/// orientation, `c` = 1 for an rpy angle and 2 for an axis component, `L` the distance from
/// the snapped value's joint frame to the tool point.
fn snapping_bound(case: &Case, snapped: &UrdfChain, q: &[f64]) -> (f64, f64) {
    let (frames, tool) = reference_frames(case.lits, q);
    let tool_p = tool.fixed_view::<3, 1>(0, 3).into_owned();
    let (mut position, mut angle) = (0.0, 0.0);
    for s in &snapped.snapped {
        let i = case
            .lits
            .iter()
            .position(|l| l.name == s.joint)
            .expect("a chain joint");
        let c = if s.element == "axis xyz" { 2.0 } else { 1.0 };
        let lever = (tool_p - frames[i].fixed_view::<3, 1>(0, 3)).norm();
        position += c * s.change.abs() * lever;
        angle += c * s.change.abs();
    }
    (position, angle)
}

#[test]
fn snapping_moves_the_tool_by_at_most_the_change_times_the_lever_arm() {
    let mut rng = XorShift::new(1414);
    for case in CASES
        .iter()
        .filter(|c| c.file == "xarm7.urdf" || c.file == "ur5_robot.urdf")
    {
        let literal = chain(case.text, case.base, case.tip, Snap::Off);
        let snapped = chain(case.text, case.base, case.tip, Snap::default());
        assert!(!snapped.snapped.is_empty());
        let mut tightest = 0.0f64;
        for _ in 0..50 {
            let q = random_q(&mut rng, literal.chain.dof());
            let (a, b) = (fk(&literal.chain, &q), fk(&snapped.chain, &q));
            let dp = (a.translation.vector - b.translation.vector).norm();
            let da = a.rotation.angle_to(&b.rotation);
            let (bound_p, bound_a) = snapping_bound(case, &snapped, &q);
            // Second-order terms (|δ|² L) and rounding are far below the slack.
            assert!(
                dp <= bound_p * 1.001 + 1e-14,
                "{}: {dp:e} > {bound_p:e}",
                case.file
            );
            assert!(
                da <= bound_a * 1.001 + 1e-14,
                "{}: {da:e} > {bound_a:e}",
                case.file
            );
            tightest = tightest.max(dp / bound_p);
        }
        // The bound is not vacuous: the snapped FK moves by a fair part of it (xArm 7: up to
        // 5e-6 m of a 7e-6 m bound).
        assert!(tightest > 0.2, "{}: {tightest}", case.file);
    }
}

/// Standard D-H: `Rz(theta) Tz(d) Tx(a) Rx(alpha)` per row.
fn dh_standard(alpha: &[f64], a: &[f64], d: &[f64], q: &[f64]) -> nalgebra::Matrix4<f64> {
    let mut t = nalgebra::Matrix4::identity();
    for i in 0..q.len() {
        t *= Rotation3::from_axis_angle(&Vector3::z_axis(), q[i]).to_homogeneous()
            * Translation3::new(a[i], 0.0, d[i]).to_homogeneous()
            * Rotation3::from_axis_angle(&Vector3::x_axis(), alpha[i]).to_homogeneous();
    }
    t
}

/// Modified (Craig) D-H: `Rx(alpha) Tx(a) Rz(theta) Tz(d)` per row.
fn dh_modified(alpha: &[f64], a: &[f64], d: &[f64], q: &[f64]) -> nalgebra::Matrix4<f64> {
    let mut t = nalgebra::Matrix4::identity();
    for i in 0..q.len() {
        t *= Rotation3::from_axis_angle(&Vector3::x_axis(), alpha[i]).to_homogeneous()
            * Translation3::new(a[i], 0.0, 0.0).to_homogeneous()
            * Rotation3::from_axis_angle(&Vector3::z_axis(), q[i]).to_homogeneous()
            * Translation3::new(0.0, 0.0, d[i]).to_homogeneous();
    }
    t
}

fn rot_z(angle: f64) -> nalgebra::Matrix4<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), angle).to_homogeneous()
}

/// UR5: `base_link_T_tool0(q) = Rz(pi) · DH(q)` with Universal Robots' standard D-H
/// parameters and the same joint values: the D-H base frame is the URDF's `base` link
/// (`base_link` turned by pi about z, the file's `base_link-base_fixed_joint`), and `tool0` is
/// the D-H frame of joint 6 (tool transform the identity).
#[test]
fn ur5_matches_universal_robots_dh_parameters() {
    let alpha = [H, 0.0, 0.0, H, -H, 0.0];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let base = rot_z(PI);
    let snapped = chain(UR5, Some("base_link"), Some("tool0"), Snap::default());
    let literal = chain(UR5, Some("base_link"), Some("tool0"), Snap::Off);
    // The fitted tool transform: the identity.
    let q0 = [0.0; 6];
    let tool = (base * dh_standard(&alpha, &a, &d, &q0))
        .try_inverse()
        .expect("rigid")
        * fk(&snapped.chain, &q0).to_homogeneous();
    assert!(
        max_diff(&tool, &nalgebra::Matrix4::identity()) < 1e-15,
        "{tool}"
    );
    let mut rng = XorShift::new(5);
    for _ in 0..100 {
        let q = random_q(&mut rng, 6);
        let want = base * dh_standard(&alpha, &a, &d, &q);
        let exact = max_diff(&fk(&snapped.chain, &q).to_homogeneous(), &want);
        assert!(exact < 1e-12, "snapped: {exact:e}");
        // The literal file (pi/2 as 1.57079632679, 5e-12 short) within its snapping bound.
        let lit = max_diff(&fk(&literal.chain, &q).to_homogeneous(), &want);
        assert!(lit < 1e-10, "literal: {lit:e}");
    }
}

/// Panda: `panda_link0_T_panda_link8(q) = DH(q) · Tz(0.107)` with Franka's modified D-H
/// parameters: base transform the identity, the flange (`panda_link8`) 0.107 m along z7;
/// `panda_hand` is the flange turned by -pi/4 about z.
#[test]
fn panda_matches_frankas_modified_dh_parameters() {
    let alpha = [0.0, -H, H, H, -H, H, H];
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let flange = Translation3::new(0.0, 0.0, 0.107).to_homogeneous();
    let to_flange = chain(PANDA, None, Some("panda_link8"), Snap::default());
    let to_hand = chain(PANDA, None, Some("panda_hand"), Snap::default());
    let mut rng = XorShift::new(7);
    for _ in 0..100 {
        let q = random_q(&mut rng, 7);
        let want = dh_modified(&alpha, &a, &d, &q) * flange;
        let got = fk(&to_flange.chain, &q).to_homogeneous();
        assert!(max_diff(&got, &want) < 1e-12, "{:e}", max_diff(&got, &want));
        let hand = fk(&to_hand.chain, &q).to_homogeneous();
        assert!(max_diff(&hand, &(want * rot_z(-PI / 4.0))) < 1e-12);
    }
}

#[test]
fn snapped_chains_are_exact_for_the_geometry() {
    // Snapped: every angle a multiple of pi/12, so the exact joint model builds, and its own
    // numeric FK agrees with the lowered chain.
    let mut rng = XorShift::new(11);
    for case in &CASES {
        let c = chain(case.text, case.base, case.tip, Snap::default());
        let model =
            JointModel::from_chain(&c.chain).unwrap_or_else(|e| panic!("{}: {e}", case.file));
        let q = random_q(&mut rng, c.chain.dof());
        let (r, p) = model.fk_f64(&q).expect("right length");
        let want = fk(&c.chain, &q);
        let got = Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_matrix(&nalgebra::Matrix3::from_row_slice(&r.concat())),
        );
        assert!(
            max_diff(&got.to_homogeneous(), &want.to_homogeneous()) < 1e-12,
            "{}",
            case.file
        );
    }
    // Literal: 1.57079632679 is no multiple of pi/12, and the geometry says which value.
    let literal = chain(UR5, Some("base_link"), Some("tool0"), Snap::Off);
    match JointModel::from_chain(&literal.chain) {
        Err(GeometryError::InexactAngle { what, value }) => {
            assert_eq!(
                (what.as_str(), value),
                ("origin pitch of shoulder_lift_joint", 1.57079632679)
            );
        }
        other => panic!("{other:?}"),
    }
}

/// The 1-based line and column (characters) of the first `needle` in `text`.
fn locate(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} in the text"));
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[test]
fn snapped_values_are_listed_where_they_are_written() {
    let c = chain(XARM7, None, None, Snap::default());
    // joint2..joint7 write roll = +-1.5708: six values, each 3.67e-6 rad from +-pi/2.
    assert_eq!(c.snapped.len(), 6);
    let first = &c.snapped[0];
    assert_eq!(
        (first.joint.as_str(), first.element, first.component),
        ("joint2", "origin rpy", "roll")
    );
    assert_eq!(first.literal, -1.5708);
    assert_eq!(first.snapped.pi_multiple, Some((-1, 2)));
    assert!((first.change - (1.5708 - H)).abs() < 1e-15);
    let (line, column) = locate(XARM7, r#"<origin rpy="-1.5708 0 0" xyz="0 0 0"/>"#);
    assert_eq!(
        (first.line, first.column),
        (line, column + r#"<origin rpy=""#.len())
    );
    assert_eq!(
        first.to_string(),
        format!(
            "{line}:{}: origin rpy roll of joint `joint2`: -1.5708 -> -pi/2 (change +3.67e-6)",
            first.column
        )
    );
    for s in &c.snapped {
        assert!((s.change.abs() - 3.67e-6).abs() < 1e-8, "{s}");
    }
    // The Panda's hand: -0.785398163397 is -pi/4; the UR5's 1.57079632679 is pi/2 (5e-12).
    let panda = chain(PANDA, None, Some("panda_hand"), Snap::default());
    let hand = panda.snapped.last().expect("snapped");
    assert_eq!(
        (hand.joint.as_str(), hand.component),
        ("panda_hand_joint", "yaw")
    );
    assert_eq!(hand.snapped.pi_multiple, Some((-1, 4)));
    // A tighter tolerance leaves 1.5708 alone but still snaps the 11-digit values.
    assert!(
        chain(XARM7, None, None, Snap::Tolerance(1e-9))
            .snapped
            .is_empty()
    );
    assert_eq!(
        chain(UR5, Some("base_link"), Some("tool0"), Snap::Tolerance(1e-9))
            .snapped
            .len(),
        3
    );
}

#[test]
fn calibration_offsets_are_not_snapped() {
    // The UR5 with a calibrated shoulder (4e-4 rad off pi/2), as a calibrated file writes it.
    let calibrated = UR5.replacen(
        r#"rpy="0.0 1.57079632679 0.0""#,
        r#"rpy="0.0 1.5712 0.0""#,
        1,
    );
    let c = chain(
        &calibrated,
        Some("base_link"),
        Some("tool0"),
        Snap::default(),
    );
    assert!(
        c.snapped.iter().all(|s| s.joint != "shoulder_lift_joint"),
        "{:?}",
        c.snapped
    );
    let mut lits = UR5_LITS;
    lits[1].rpy[1] = 1.5712;
    let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
    let (a, b) = (fk(&c.chain, &q).to_homogeneous(), reference(&lits, &q));
    // Only the tool0 roll and wrist_1 pitch were snapped (5e-12 each).
    assert!(max_diff(&a, &b) < 1e-10, "{:e}", max_diff(&a, &b));
}

/// One revolute joint `a -> b` with the given `<axis>` and origin.
fn one_joint(axis: &str, rpy: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.1 0.2 0.3" rpy="{rpy}"/>{axis}<limit lower="-1" upper="1"/></joint></robot>"#
    )
}

#[test]
fn any_axis_lowers_to_the_same_motion() {
    let cases: [(&str, [f64; 3]); 8] = [
        (r#"<axis xyz="0 1 1"/>"#, [0.0, 1.0, 1.0]),
        (r#"<axis xyz="1 0 -1"/>"#, [1.0, 0.0, -1.0]),
        (r#"<axis xyz="1 2 3"/>"#, [1.0, 2.0, 3.0]),
        (r#"<axis xyz="-1 -1 0"/>"#, [-1.0, -1.0, 0.0]),
        (r#"<axis xyz="0 0 -2.5"/>"#, [0.0, 0.0, -1.0]),
        (r#"<axis xyz="1e-300 0 0"/>"#, [1.0, 0.0, 0.0]),
        (r#"<axis xyz="1e300 1e300 0"/>"#, [1.0, 1.0, 0.0]),
        // No <axis>: URDF's default, x.
        ("", [1.0, 0.0, 0.0]),
    ];
    for (axis, direction) in cases {
        let text = one_joint(axis, "0.3 0.2 0.1");
        let lits = [rev("j", [0.1, 0.2, 0.3], [0.3, 0.2, 0.1], direction)];
        for snap in [Snap::default(), Snap::Off] {
            let c = chain(&text, None, None, snap);
            for q in [-0.9, 0.0, 0.4] {
                let d = max_diff(
                    &fk(&c.chain, &[q]).to_homogeneous(),
                    &reference(&lits, &[q]),
                );
                assert!(d < 1e-15, "{axis}: {d:e}");
            }
            // The child frame is the file's: the ops after the motion undo the axis frame.
            assert_eq!(c.chain.joints[0].limits.map(|l| l.upper), Some(1.0));
        }
    }
    let reversed = chain(
        &one_joint(r#"<axis xyz="0 0 -2.5"/>"#, "0 0 0"),
        None,
        None,
        Snap::Off,
    );
    let j = &reversed.chain.joints[0];
    assert_eq!((j.axis, j.reversed), (Axis::Z, true));
    assert!(reversed.chain.tool.is_empty());
    // Near a frame axis: snapped within the tolerance, kept (as a general axis) without it.
    let near = one_joint(r#"<axis xyz="4e-6 0 -1"/>"#, "0 0 0");
    let c = chain(&near, None, None, Snap::default());
    let j = &c.chain.joints[0];
    assert_eq!(
        (j.axis, j.reversed, j.fixed.len()),
        (Axis::Z, true, 1),
        "only the translation"
    );
    let components: Vec<(&str, f64)> = c
        .snapped
        .iter()
        .map(|s| (s.component, s.snapped.value))
        .collect();
    assert_eq!(components, [("x", 0.0), ("z", -1.0)]);
    let literal = chain(&near, None, None, Snap::Off);
    assert!(literal.chain.tool.len() == 1 && literal.chain.joints[0].fixed.len() == 2);
}

fn parse_error(text: &str) -> UrdfError {
    match Urdf::parse(text) {
        Ok(_) => panic!("parsed:\n{text}"),
        Err(e) => e,
    }
}

fn chain_error(text: &str, base: Option<&str>, tip: Option<&str>) -> UrdfError {
    match parse(text).chain(base, tip, Snap::default()) {
        Ok(_) => panic!("lowered:\n{text}"),
        Err(e) => e,
    }
}

fn at(e: &UrdfError) -> (usize, usize) {
    (e.line, e.column)
}

/// Two links `a -> b` by joint `j` of `kind`, with `extra` inside the joint (line 4).
fn two(kind: &str, extra: &str) -> String {
    format!(
        "<robot name=\"r\">\n  <link name=\"a\"/> <link name=\"b\"/>\n  <joint name=\"j\" type=\"{kind}\">\n    <parent link=\"a\"/> <child link=\"b\"/>\n    {extra}\n  </joint>\n</robot>\n"
    )
}

#[test]
fn xml_and_number_errors_point_at_the_text() {
    let e = parse_error("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
    assert!(
        matches!(&e.kind, UrdfErrorKind::Xml(m) if m.contains("robot")),
        "{e}"
    );
    assert_eq!(at(&e), (3, 1), "{e}");
    assert!(
        !e.to_string().contains(" at 3:"),
        "the position is said once: {e}"
    );
    let e = parse_error("<?xml version=\"1.0\"?>\n<robt name=\"r\"/>");
    assert_eq!(
        (at(&e), e.to_string()),
        (
            (2, 1),
            "2:1: the root element is <robt>, not <robot>".to_owned()
        )
    );
    let e = parse_error(&two("fixed", "<origin xyz=\"0 inf 0\"/>"));
    assert_eq!(at(&e), (5, 20));
    assert_eq!(
        e.to_string(),
        "5:20: origin xyz: `inf` is not a finite number"
    );
    let e = parse_error(&two("fixed", "<origin xyz=\"0 0 1e999\"/>"));
    assert!(
        matches!(e.kind, UrdfErrorKind::NonFinite { .. }) && at(&e) == (5, 22),
        "{e}"
    );
    let e = parse_error(&two("fixed", "<origin rpy=\"0  ab 0\"/>"));
    assert_eq!(e.to_string(), "5:21: origin rpy: `ab` is not a number");
    let e = parse_error(&two("revolute", "<axis xyz=\"${d1} 0 1\"/>"));
    assert_eq!(at(&e), (5, 16));
    assert!(
        e.to_string()
            .ends_with("(a xacro expression: expand the file with xacro first)"),
        "{e}"
    );
    let e = parse_error(&two("fixed", "<origin xyz=\"0 0\"/>"));
    assert_eq!(
        e.to_string(),
        "5:18: origin xyz needs 3 numbers separated by spaces, found 2"
    );
    let e = parse_error(&two("revolute", "<limit lower=\"-1 1\"/>"));
    assert!(
        matches!(
            e.kind,
            UrdfErrorKind::WrongCount {
                expected: 1,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = parse_error(&two("hinge", ""));
    assert_eq!(
        e.to_string(),
        "3:25: joint `j` has type `hinge`; URDF joints are revolute, continuous, prismatic, fixed, floating or planar"
    );
    let e = parse_error("<robot>\n  <link/>\n</robot>");
    assert_eq!(e.to_string(), "2:3: <link> has no `name` attribute");
    let e = parse_error(
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"fixed\"><child link=\"a\"/></joint>\n</robot>",
    );
    assert_eq!(e.to_string(), "3:3: joint `j` has no <parent link=...>");
}

#[test]
fn tree_errors_point_at_the_element() {
    let robot = |body: &str| format!("<robot name=\"r\">\n{body}</robot>\n");
    let e = parse_error(&robot(""));
    assert_eq!(e.to_string(), "1:1: the robot has no <link>");
    let e = parse_error(&robot("  <link name=\"a\"/>\n  <link name=\"a\"/>\n"));
    assert_eq!(e.to_string(), "3:3: a second link named `a`");
    let e =
        parse_error(&two("fixed", "").replace("<child link=\"b\"/>", "<child link=\"nowhere\"/>"));
    assert_eq!(
        e.to_string(),
        "4:24: joint `j` names link `nowhere`, which the robot does not have"
    );
    let e = parse_error(&robot(
        "  <link name=\"a\"/> <link name=\"b\"/> <link name=\"c\"/>\n  \
         <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"j2\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n",
    ));
    assert_eq!(at(&e), (4, 51));
    assert_eq!(
        e.kind,
        UrdfErrorKind::TwoParents {
            link: "b".into(),
            first: "j1".into(),
            second: "j2".into()
        }
    );
    let e = parse_error(&robot(
        "  <link name=\"r\"/> <link name=\"a\"/> <link name=\"b\"/>\n  \
         <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n",
    ));
    assert_eq!(
        e.to_string(),
        "4:3: the joints form a cycle through link `a` (closed by joint `j2`); a URDF is a tree"
    );
    let e = parse_error(&robot("  <link name=\"a\"/>\n  <link name=\"b\"/>\n"));
    assert_eq!(
        e.to_string(),
        "3:3: several links have no parent joint (`a`, `b`); a URDF has one root"
    );
    let e = parse_error(&robot(
        "  <link name=\"a\"/> <link name=\"b\"/>\n  \
         <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
         <joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n",
    ));
    assert_eq!(e.to_string(), "4:3: a second joint named `j`");
}

#[test]
fn chain_errors_point_at_the_element() {
    let e = chain_error(&two("revolute", "<mimic joint=\"other\"/>"), None, None);
    assert_eq!(
        e.to_string(),
        "5:5: joint `j` on the chain mimics another joint; a chain joint must have its own variable"
    );
    let e = chain_error(&two("floating", ""), None, None);
    assert_eq!(at(&e), (3, 3));
    assert_eq!(
        e.kind,
        UrdfErrorKind::UnsupportedJoint {
            joint: "j".into(),
            kind: "floating"
        }
    );
    let e = chain_error(&two("planar", ""), None, None);
    assert!(
        matches!(
            e.kind,
            UrdfErrorKind::UnsupportedJoint { kind: "planar", .. }
        ) && at(&e) == (3, 3)
    );
    let e = chain_error(&two("prismatic", "<axis xyz=\"0 0.0 0\"/>"), None, None);
    assert_eq!(e.to_string(), "5:5: joint `j` has a zero axis");
    let e = chain_error(
        &two("revolute", "<limit lower=\"1\" upper=\"-1\"/>"),
        None,
        None,
    );
    assert_eq!(
        e.to_string(),
        "5:5: joint `j` has limit lower = 1 above upper = -1"
    );
    let e = chain_error(&two("fixed", ""), None, None);
    assert_eq!(
        e.to_string(),
        "2:20: no revolute, continuous or prismatic joint between `a` and `b`"
    );
    let e = chain_error(&two("revolute", ""), Some("b"), Some("a"));
    assert_eq!(
        e.to_string(),
        "2:3: the tip `a` is not below the base `b` in the link tree"
    );
    let e = chain_error(&two("revolute", ""), Some("base_link"), None);
    assert_eq!(
        e.to_string(),
        "1:1: the base `base_link` is not a link of the robot"
    );
    let e = chain_error(&two("revolute", ""), None, Some("tool0"));
    assert_eq!(
        e.kind,
        UrdfErrorKind::UnknownLink {
            role: "tip",
            name: "tool0".into()
        }
    );
    let e = parse(&two("revolute", ""))
        .chain(None, None, Snap::Tolerance(-1.0))
        .expect_err("an error");
    assert_eq!(
        e.to_string(),
        "1:1: snap tolerance -1 must be a number from 0 to pi/24 (use off for none)"
    );
    // Off the chain, the same joints are not looked at.
    let gripper = two("revolute", "<axis xyz=\"0 0 1\"/>").replace(
        "</robot>",
        "  <link name=\"f\"/>\n  <joint name=\"m\" type=\"planar\"><parent link=\"a\"/><child link=\"f\"/><axis xyz=\"0 0 0\"/><mimic joint=\"j\"/></joint>\n</robot>",
    );
    assert_eq!(
        chain(&gripper, None, Some("b"), Snap::default())
            .chain
            .dof(),
        1
    );
}

#[test]
fn real_files_report_their_trees() {
    // The Panda ends in two fingers; the right one mimics the left.
    let e = chain_error(PANDA, None, None);
    assert_eq!(at(&e), locate(PANDA, r#"<link name="panda_link0">"#));
    assert_eq!(
        e.kind,
        UrdfErrorKind::SeveralLeaves {
            base: "panda_link0".into(),
            leaves: vec!["panda_leftfinger".into(), "panda_rightfinger".into()],
        }
    );
    let e = chain_error(PANDA, None, Some("panda_rightfinger"));
    assert_eq!(
        at(&e),
        locate(PANDA, r#"<mimic joint="panda_finger_joint1" />"#)
    );
    assert_eq!(
        e.kind,
        UrdfErrorKind::Mimic {
            joint: "panda_finger_joint2".into()
        }
    );
    // The left finger slides: arm plus finger is an 8-joint chain.
    assert_eq!(
        chain(PANDA, None, Some("panda_leftfinger"), Snap::default())
            .chain
            .dof(),
        8
    );
    let e = chain_error(PR2, Some("base_link"), Some("r_gripper_r_finger_link"));
    assert_eq!(
        at(&e),
        locate(
            PR2,
            r#"<mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>"#
        )
    );
    // The UR5 file's tree: `world` holds `base_link`, which holds `base` (UR's base frame).
    let ur5 = parse(UR5);
    assert_eq!((ur5.name(), ur5.root()), ("ur5", "world"));
    assert_eq!(ur5.leaves(), ["ee_link", "base", "tool0"]);
    let e = chain_error(UR5, Some("base"), Some("tool0"));
    assert!(
        matches!(e.kind, UrdfErrorKind::TipNotBelowBase { .. }),
        "{e}"
    );
    assert_eq!(at(&e), locate(UR5, r#"<link name="tool0">"#));
}
