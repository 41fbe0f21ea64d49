//! The validated D-H table: owned values in metres and radians, each item with the span of the
//! tokens it came from so later stages can still point at the user's text.

use crate::poly::gcd_u128;
use proc_macro2::Span;

// The runtime's own types (`dh-core`): the model and the emitted `ArmTable` share them.
#[doc(inline)]
pub use dh_core::{Convention, JointKind};

/// A number from the table. Angles that are rational multiples of pi keep that form exactly,
/// so `cos(pi/2)` folds to an exact 0 instead of `6.1e-17`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    /// The value, rounded to f64.
    pub value: f64,
    /// `Some((p, q))` when the value is exactly `p/q * pi` (`q > 0`, reduced); zero is `(0, 1)`.
    pub pi_multiple: Option<(i64, i64)>,
}

impl Value {
    /// An exact zero.
    pub const ZERO: Value = Value {
        value: 0.0,
        pi_multiple: Some((0, 1)),
    };

    /// A plain number, with no exact form (unless it is zero).
    pub fn number(value: f64) -> Value {
        if value == 0.0 {
            Value::ZERO
        } else {
            Value {
                value,
                pi_multiple: None,
            }
        }
    }

    /// Exactly `p/q * pi`.
    pub fn pi_fraction(p: i64, q: i64) -> Value {
        let g = gcd_u128(p.unsigned_abs().into(), q.unsigned_abs().into()).max(1) as i64;
        let (mut p, mut q) = (p / g, q / g);
        if q < 0 {
            p = -p;
            q = -q;
        }
        Value {
            value: p as f64 * core::f64::consts::PI / q as f64,
            pi_multiple: Some((p, q)),
        }
    }

    /// Whether the value is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.value == 0.0
    }

    /// `(sin, cos)`, exact when the value is a multiple of pi/2.
    pub fn sin_cos(&self) -> (f64, f64) {
        match self.quarter_turns() {
            Some(k) => match k.rem_euclid(4) {
                0 => (0.0, 1.0),
                1 => (1.0, 0.0),
                2 => (0.0, -1.0),
                _ => (-1.0, 0.0),
            },
            None => self.value.sin_cos(),
        }
    }

    /// `Some(k)` when the value is exactly `k * pi/2`.
    pub fn quarter_turns(&self) -> Option<i64> {
        match self.pi_multiple {
            Some((p, 1)) => p.checked_mul(2),
            Some((p, 2)) => Some(p),
            _ => None,
        }
    }
}

/// Position limits of a joint, converted to radians (revolute) or metres (prismatic).
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound, `>= lower`.
    pub upper: f64,
    /// The span of the limits in the table.
    pub span: Span,
}

/// One row of the table.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The joint's name (unique in the table).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Twist (radians).
    pub alpha: Value,
    /// Length (metres).
    pub a: Value,
    /// Offset along z (metres); for a prismatic joint, the offset added to `q`.
    pub d: Value,
    /// Angle about z (radians); for a revolute joint, the offset added to `q`.
    pub theta: Value,
    /// Whether the joint variable enters negated (`theta: -q + offset`, `d: -q + offset`):
    /// the joint turns (or slides) the other way about (along) z.
    pub reversed: bool,
    /// Optional position limits.
    pub limits: Option<Limits>,
    /// The span of the joint's name.
    pub span: Span,
}

/// One elementary motion of a base or tool transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Elementary {
    /// Rotation about x by the angle.
    RotX(Value),
    /// Rotation about y by the angle.
    RotY(Value),
    /// Rotation about z by the angle.
    RotZ(Value),
    /// Translation by `[x, y, z]` metres.
    Trans([Value; 3]),
}

/// A fixed transform: the product of its elementary motions, left to right.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Transform {
    /// The factors, applied left to right (`T = E_0 E_1 ...`).
    pub factors: Vec<Elementary>,
}

impl Transform {
    /// Whether the transform is the identity by construction (no factors).
    pub fn is_identity(&self) -> bool {
        self.factors.is_empty()
    }

    /// The transform as a rotation (row-major) and translation, exact where the angles are
    /// multiples of pi/2.
    pub fn matrix(&self) -> ([[f64; 3]; 3], [f64; 3]) {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut p = [0.0; 3];
        for f in &self.factors {
            let (fr, fp) = f.matrix();
            // [r p] * [fr fp] = [r fr, r fp + p]
            let mut nr = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    nr[i][j] = r[i][0] * fr[0][j] + r[i][1] * fr[1][j] + r[i][2] * fr[2][j];
                }
                p[i] += r[i][0] * fp[0] + r[i][1] * fp[1] + r[i][2] * fp[2];
            }
            r = nr;
        }
        (r, p)
    }
}

impl Elementary {
    /// The motion as a rotation (row-major) and translation.
    pub fn matrix(&self) -> ([[f64; 3]; 3], [f64; 3]) {
        match *self {
            Elementary::RotX(v) => {
                let (s, c) = v.sin_cos();
                ([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]], [0.0; 3])
            }
            Elementary::RotY(v) => {
                let (s, c) = v.sin_cos();
                ([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]], [0.0; 3])
            }
            Elementary::RotZ(v) => {
                let (s, c) = v.sin_cos();
                ([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], [0.0; 3])
            }
            Elementary::Trans(t) => (
                [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                [t[0].value, t[1].value, t[2].value],
            ),
        }
    }
}

/// A validated D-H table.
#[derive(Debug, Clone)]
pub struct DhTable {
    /// The arm's name: a Rust identifier (the generated type is named after it).
    pub name: String,
    /// The span of the name.
    pub name_span: Span,
    /// The convention of the rows.
    pub convention: Convention,
    /// The rows, base to tool (at least one).
    pub joints: Vec<Joint>,
    /// World frame to the frame of the first row.
    pub base: Transform,
    /// Frame of the last row to the tool frame.
    pub tool: Transform,
}

impl DhTable {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}
