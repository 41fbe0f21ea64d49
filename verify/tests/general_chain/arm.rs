//! A 7-joint arm that no D-H table writes: translations in all three coordinates, rotations
//! about y and x (one of them not a multiple of pi/2), joints turning about x, y and z and
//! sliding along x, one reversed, offsets on the joint variables, and a spherical wrist whose
//! axes (x, then y, then z of their frames) meet in one point. It is written once, as data
//! ([`specs`]), and built from that data twice, independently: as the compiler's general joint
//! chain ([`chain`]) and, composing the same constants numerically here, as the runtime's
//! ([`runtime`]).

use dh_codegen::joints::{Axis, Joint, JointChain, Op, OpKind};
use dh_codegen::model::{Elementary, JointKind, Limits, Transform, Value};
use generated_kin::{ArmChain, ChainJoint, JointLimits, Pose};
use proc_macro2::Span;

/// One constant motion.
#[derive(Debug, Clone, Copy)]
pub enum Constant {
    /// About a frame axis, radians.
    Rot(Axis, Value),
    /// By `[x, y, z]`, metres.
    Trans([f64; 3]),
}

/// One joint: its constant motions, then its motion.
#[derive(Debug, Clone)]
pub struct Spec {
    pub name: &'static str,
    pub kind: JointKind,
    pub fixed: Vec<Constant>,
    pub axis: Axis,
    pub reversed: bool,
    pub offset: Value,
    pub limits: Option<(f64, f64)>,
}

/// The arm's name (the emitted type's).
pub const NAME: &str = "General7";

/// The base: a lift of 0.1 m.
pub const BASE: [f64; 3] = [0.0, 0.0, 0.1];

/// The tool, after the last joint.
pub const TOOL: [f64; 3] = [0.0, 0.0, 0.08];

/// The joints, base to tool.
pub fn specs() -> Vec<Spec> {
    use Axis::{X, Y, Z};
    use Constant::{Rot, Trans};
    let quarter = Value::pi_fraction(1, 2);
    let minus_quarter = Value::pi_fraction(-1, 2);
    let revolute = |name, fixed, axis| Spec {
        name,
        kind: JointKind::Revolute,
        fixed,
        axis,
        reversed: false,
        offset: Value::ZERO,
        limits: None,
    };
    vec![
        revolute("turn", vec![], Z),
        Spec {
            reversed: true,
            offset: Value::number(0.3),
            limits: Some((-2.0, 2.0)),
            ..revolute(
                "lift",
                vec![Trans([0.05, 0.0, 0.3]), Rot(X, Value::number(0.2))],
                Y,
            )
        },
        Spec {
            kind: JointKind::Prismatic,
            offset: Value::number(0.2),
            limits: Some((0.0, 0.4)),
            ..revolute("slide", vec![Rot(Y, quarter), Trans([0.0, 0.02, 0.1])], X)
        },
        revolute(
            "elbow",
            vec![Rot(Z, minus_quarter), Trans([0.25, 0.0, 0.03])],
            X,
        ),
        revolute("wrist1", vec![Trans([0.0, 0.1, 0.2]), Rot(Y, quarter)], X),
        revolute("wrist2", vec![Rot(X, quarter)], Y),
        Spec {
            offset: quarter,
            ..revolute("wrist3", vec![Rot(Y, minus_quarter)], Z)
        },
    ]
}

/// The compiler's general joint chain of the arm.
pub fn chain() -> JointChain {
    let op = |c: &Constant, what: String| Op {
        kind: match *c {
            Constant::Rot(axis, v) => OpKind::Rot(axis, v),
            Constant::Trans(t) => OpKind::Trans(t.map(Value::number)),
        },
        what,
    };
    let joints = specs()
        .iter()
        .map(|s| Joint {
            name: s.name.to_owned(),
            kind: s.kind,
            fixed: s
                .fixed
                .iter()
                .enumerate()
                .map(|(i, c)| op(c, format!("constant {} of {}", i + 1, s.name)))
                .collect(),
            axis: s.axis,
            reversed: s.reversed,
            offset: s.offset,
            offset_what: format!("offset of {}", s.name),
            limits: s.limits.map(|(lower, upper)| Limits {
                lower,
                upper,
                span: Span::call_site(),
            }),
            span: Span::call_site(),
        })
        .collect();
    JointChain {
        name: NAME.to_owned(),
        base: Transform {
            factors: vec![Elementary::Trans(BASE.map(Value::number))],
        },
        joints,
        tool: vec![op(&Constant::Trans(TOOL), "tool".to_owned())],
    }
}

fn translation(p: [f64; 3]) -> Pose<f64> {
    Pose {
        translation: p,
        ..Pose::identity()
    }
}

/// The rotation about a frame axis, from the angle's `f64` sine and cosine.
fn rotation(axis: Axis, angle: f64) -> Pose<f64> {
    let (s, c) = angle.sin_cos();
    let k = axis.index();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let mut p = Pose::identity();
    p.rotation[i][i] = c;
    p.rotation[i][j] = -s;
    p.rotation[j][i] = s;
    p.rotation[j][j] = c;
    p
}

/// The runtime's general chain of the arm, composed from [`specs`] here.
pub fn runtime() -> ArmChain<7> {
    let specs = specs();
    let joint = |s: &Spec| ChainJoint {
        kind: s.kind,
        fixed: s.fixed.iter().fold(Pose::identity(), |t, c| {
            t.compose(&match *c {
                Constant::Rot(axis, v) => rotation(axis, v.value),
                Constant::Trans(p) => translation(p),
            })
        }),
        axis: {
            let mut a = [0.0; 3];
            a[s.axis.index()] = 1.0;
            a
        },
        reversed: s.reversed,
        offset: s.offset.value,
        limits: s.limits.map(|(lower, upper)| JointLimits { lower, upper }),
    };
    ArmChain {
        name: NAME,
        joint_names: std::array::from_fn(|i| specs[i].name),
        base: translation(BASE),
        joints: std::array::from_fn(|i| joint(&specs[i])),
        tool: translation(TOOL),
    }
}
