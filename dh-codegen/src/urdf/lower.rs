//! Lowering a path of the link tree to the general joint model, snapping angles and axis
//! components on the way (see the module docs of [`crate::urdf`] for the rules and what they
//! cost in accuracy).

use super::error::{UrdfError, UrdfErrorKind};
use super::xml::{JointDef, JointType, Num, RobotDef};
use crate::geometry::ideal::snap_angle;
use crate::joints::{Axis, Joint, JointChain, Op, OpKind};
use crate::model::{JointKind, Limits, Transform, Value};
use core::fmt;
use proc_macro2::Span;

/// Whether and how far values are snapped to their exact forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Snap {
    /// Snap an rpy angle to the nearest multiple of pi/12, and a component of a unit axis to
    /// 0 or ±1, when within this many radians (from 0 to pi/24).
    Tolerance(f64),
    /// Keep the file's literal values.
    Off,
}

impl Snap {
    /// The default tolerance, radians: catches `1.5708` (3.7e-6 from pi/2) and `3.14159`
    /// (2.7e-6 from pi), and no calibration offset (1e-4 and more).
    pub const DEFAULT_TOLERANCE: f64 = 1e-5;
}

impl Default for Snap {
    /// [`Snap::Tolerance`] of [`Snap::DEFAULT_TOLERANCE`].
    fn default() -> Snap {
        Snap::Tolerance(Snap::DEFAULT_TOLERANCE)
    }
}

/// One value that snapping changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapped {
    /// The joint whose element it is.
    pub joint: String,
    /// `"origin rpy"` or `"axis xyz"`.
    pub element: &'static str,
    /// `"roll"`, `"pitch"`, `"yaw"`, or `"x"`, `"y"`, `"z"`.
    pub component: &'static str,
    /// Line of the number in the file, from 1.
    pub line: usize,
    /// Column (characters) of the number, from 1.
    pub column: usize,
    /// The value the file means: the angle as written, or the axis component once the
    /// written axis is normalised (the written one for a unit axis).
    pub literal: f64,
    /// The exact value it became.
    pub snapped: Value,
    /// `snapped - literal` (radians for an angle; for an axis component, about the angle the
    /// axis turned).
    pub change: f64,
}

impl Snapped {
    /// The exact value it became, as text: `pi/2`, `-3*pi/4`, `0`, `1`.
    pub fn snapped_text(&self) -> String {
        exact_text(&self.snapped)
    }
}

impl fmt::Display for Snapped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: {} {} of joint `{}`: {} -> {} (change {:+.2e})",
            self.line,
            self.column,
            self.element,
            self.component,
            self.joint,
            self.literal,
            exact_text(&self.snapped),
            self.change
        )
    }
}

/// An exact value as text: `pi/2`, `-3*pi/4`, `0`, `1`.
fn exact_text(v: &Value) -> String {
    match v.pi_multiple {
        Some((0, _)) => "0".to_owned(),
        Some((p, q)) => {
            let sign = if p < 0 { "-" } else { "" };
            let times = match p.unsigned_abs() {
                1 => String::new(),
                n => format!("{n}*"),
            };
            let over = if q == 1 {
                String::new()
            } else {
                format!("/{q}")
            };
            format!("{sign}{times}pi{over}")
        }
        None => v.value.to_string(),
    }
}

/// The snapping tolerance, checked: `None` for [`Snap::Off`].
pub(crate) fn tolerance(snap: Snap) -> Result<Option<f64>, UrdfErrorKind> {
    match snap {
        Snap::Off => Ok(None),
        Snap::Tolerance(t) if (0.0..=core::f64::consts::PI / 24.0).contains(&t) => Ok(Some(t)),
        Snap::Tolerance(t) => Err(UrdfErrorKind::InvalidSnap { tolerance: t }),
    }
}

/// Lowers the joints `path` (base to tip) of `robot`: fixed joints fold into the next moving
/// joint's constant motions (or the tool), each moving joint becomes a [`Joint`].
pub(crate) fn lower(
    robot: &RobotDef,
    path: &[usize],
    tolerance: Option<f64>,
) -> Result<(JointChain, Vec<Snapped>), UrdfError> {
    let mut lowering = Lowering {
        tolerance,
        snapped: Vec::new(),
    };
    let mut joints = Vec::new();
    // Constant motions waiting for the next moving joint (or the tool).
    let mut pending: Vec<Op> = Vec::new();
    for &j in path {
        let def = &robot.joints[j];
        let kind = match def.kind {
            JointType::Floating | JointType::Planar => {
                return Err(def.pos.error(UrdfErrorKind::UnsupportedJoint {
                    joint: def.name.clone(),
                    kind: if def.kind == JointType::Floating {
                        "floating"
                    } else {
                        "planar"
                    },
                }));
            }
            JointType::Fixed => None,
            JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
            JointType::Prismatic => Some(JointKind::Prismatic),
        };
        if let (Some(_), Some(mimic)) = (kind, def.mimic) {
            return Err(mimic.error(UrdfErrorKind::Mimic {
                joint: def.name.clone(),
            }));
        }
        lowering.origin(def, &mut pending);
        let Some(kind) = kind else { continue };
        let (axis, reversed, before, after) = lowering.axis(def)?;
        pending.extend(before);
        let limits = match (def.kind, &def.limit) {
            (JointType::Revolute | JointType::Prismatic, Some(l)) => {
                if l.lower > l.upper {
                    return Err(l.pos.error(UrdfErrorKind::LimitsOrder {
                        joint: def.name.clone(),
                        lower: l.lower,
                        upper: l.upper,
                    }));
                }
                Some(Limits {
                    lower: l.lower,
                    upper: l.upper,
                    span: Span::call_site(),
                })
            }
            // Continuous joints have no position limits (their `<limit>` gives only effort
            // and velocity).
            _ => None,
        };
        joints.push(Joint {
            name: def.name.clone(),
            kind,
            fixed: core::mem::replace(&mut pending, after),
            axis,
            reversed,
            // URDF has no joint offset: a joint's zero is its child frame at the origin.
            offset: Value::ZERO,
            offset_what: format!("offset of {}", def.name),
            limits,
            span: Span::call_site(),
        });
    }
    let chain = JointChain {
        name: robot.name.clone(),
        base: Transform::default(),
        joints,
        tool: pending,
    };
    Ok((chain, lowering.snapped))
}

struct Lowering {
    tolerance: Option<f64>,
    snapped: Vec<Snapped>,
}

impl Lowering {
    /// `<origin xyz rpy>` as constant motions: `Trans(xyz)` then `Rz(yaw) Ry(pitch) Rx(roll)`
    /// (URDF's fixed-axis roll, pitch, yaw about x, y, z), exact zeros left out.
    fn origin(&mut self, def: &JointDef, out: &mut Vec<Op>) {
        let name = &def.name;
        let xyz = def.xyz.map(|n| Value::number(n.value));
        let nonzero: Vec<usize> = (0..3).filter(|&i| !xyz[i].is_zero()).collect();
        let what = format!("origin xyz of {name}");
        match nonzero.as_slice() {
            [] => {}
            &[i] => out.push(Op {
                kind: OpKind::Shift(AXES[i], xyz[i]),
                what,
            }),
            _ => out.push(Op {
                kind: OpKind::Trans(xyz),
                what,
            }),
        }
        // Snapped (and listed) in the file's order, applied yaw first.
        let angles = [(0, "roll"), (1, "pitch"), (2, "yaw")]
            .map(|(i, component)| (i, component, self.angle(def, def.rpy[i], component)));
        for &(i, component, angle) in angles.iter().rev() {
            if !angle.is_zero() {
                out.push(Op {
                    kind: OpKind::Rot(AXES[i], angle),
                    what: format!("origin {component} of {name}"),
                });
            }
        }
    }

    fn angle(&mut self, def: &JointDef, n: Num, component: &'static str) -> Value {
        let literal = Value::number(n.value);
        match self.tolerance.and_then(|t| snap_angle(literal, t)) {
            Some(exact) => {
                self.record(def, "origin rpy", component, n, exact);
                exact
            }
            None => literal,
        }
    }

    fn record(
        &mut self,
        def: &JointDef,
        element: &'static str,
        component: &'static str,
        n: Num,
        to: Value,
    ) {
        self.snapped.push(Snapped {
            joint: def.name.clone(),
            element,
            component,
            line: n.pos.line,
            column: n.pos.column,
            literal: n.value,
            snapped: to,
            change: to.value - n.value,
        });
    }

    /// The joint's motion axis: a frame axis (negative: reversed) when the normalised and
    /// snapped `<axis>` is one, with no constant motions around it; otherwise `z`, with the
    /// rotation taking `z` to the axis before the motion and its inverse after it.
    fn axis(&mut self, def: &JointDef) -> Result<AxisFrame, UrdfError> {
        let scale = def.axis.iter().fold(0.0f64, |m, n| m.max(n.value.abs()));
        if scale == 0.0 {
            return Err(def.axis_pos.error(UrdfErrorKind::ZeroAxis {
                joint: def.name.clone(),
            }));
        }
        // Scaled first so that squaring cannot overflow or underflow.
        let scaled = def.axis.map(|n| n.value / scale);
        let norm = scaled.iter().map(|c| c * c).sum::<f64>().sqrt();
        let mut unit = scaled.map(|c| c / norm);
        if let Some(t) = self.tolerance {
            for i in 0..3 {
                if unit[i] != 0.0 && unit[i].abs() <= t {
                    self.record(
                        def,
                        "axis xyz",
                        XYZ[i],
                        Num {
                            value: unit[i],
                            pos: def.axis[i].pos,
                        },
                        Value::ZERO,
                    );
                    unit[i] = 0.0;
                }
            }
        }
        let nonzero: Vec<usize> = (0..3).filter(|&i| unit[i] != 0.0).collect();
        if let &[k] = nonzero.as_slice() {
            // A written coordinate axis normalises to exactly ±1; otherwise the other
            // components were snapped to zero, and this one snaps to ±1.
            if unit[k].abs() != 1.0 {
                let to = Value::number(unit[k].signum());
                self.record(
                    def,
                    "axis xyz",
                    XYZ[k],
                    Num {
                        value: unit[k],
                        pos: def.axis[k].pos,
                    },
                    to,
                );
            }
            return Ok((AXES[k], unit[k] < 0.0, Vec::new(), Vec::new()));
        }
        // Renormalised after snapping; the snapped components stay exactly zero.
        let norm = unit.iter().map(|c| c * c).sum::<f64>().sqrt();
        let [x, y, z] = unit.map(|c| c / norm);
        let op = |axis: Axis, angle: Value, what: &str| Op {
            kind: OpKind::Rot(axis, angle),
            what: format!("axis of {} ({what})", def.name),
        };
        let (to, back) = ("z to the axis", "the axis back to z");
        let (before, after) = if y == 0.0 {
            // Ry(t) z = (sin t, 0, cos t).
            let t = angle_of(x, z);
            (vec![op(Axis::Y, t, to)], vec![op(Axis::Y, neg(t), back)])
        } else if x == 0.0 {
            // Rx(t) z = (0, -sin t, cos t).
            let t = angle_of(-y, z);
            (vec![op(Axis::X, t, to)], vec![op(Axis::X, neg(t), back)])
        } else {
            // Rz(p) Ry(t) z = (sin t cos p, sin t sin p, cos t).
            let p = angle_of(y, x);
            let t = angle_of(x.hypot(y), z);
            (
                vec![op(Axis::Z, p, to), op(Axis::Y, t, to)],
                vec![op(Axis::Y, neg(t), back), op(Axis::Z, neg(p), back)],
            )
        };
        Ok((Axis::Z, false, before, after))
    }
}

/// A motion axis, whether it is reversed, and the constant motions before and after it.
type AxisFrame = (Axis, bool, Vec<Op>, Vec<Op>);

const AXES: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];
const XYZ: [&str; 3] = ["x", "y", "z"];

/// `atan2(s, c)`, exact where it is a multiple of pi/2 (one argument exactly zero).
fn angle_of(s: f64, c: f64) -> Value {
    match (s == 0.0, c == 0.0) {
        (true, _) if c < 0.0 => Value::pi_fraction(1, 1),
        (true, _) => Value::ZERO,
        (false, true) => Value::pi_fraction(if s > 0.0 { 1 } else { -1 }, 2),
        (false, false) => Value::number(s.atan2(c)),
    }
}

fn neg(v: Value) -> Value {
    match v.pi_multiple {
        Some((p, q)) => Value::pi_fraction(-p, q),
        None => Value::number(-v.value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values_print_with_pi() {
        let text = |p, q| exact_text(&Value::pi_fraction(p, q));
        assert_eq!(text(1, 2), "pi/2");
        assert_eq!(text(-3, 4), "-3*pi/4");
        assert_eq!(text(1, 1), "pi");
        assert_eq!(text(0, 1), "0");
        assert_eq!(exact_text(&Value::number(-1.0)), "-1");
    }

    #[test]
    fn angles_of_exact_directions_are_exact() {
        assert_eq!(angle_of(0.0, -1.0), Value::pi_fraction(1, 1));
        assert_eq!(angle_of(-2.0, 0.0), Value::pi_fraction(-1, 2));
        assert_eq!(angle_of(0.0, 1.0), Value::ZERO);
        assert_eq!(angle_of(1.0, 1.0).pi_multiple, None);
        assert_eq!(neg(Value::pi_fraction(1, 2)), Value::pi_fraction(-1, 2));
    }

    #[test]
    fn tolerance_is_checked() {
        assert_eq!(tolerance(Snap::Off), Ok(None));
        assert_eq!(tolerance(Snap::default()), Ok(Some(1e-5)));
        for bad in [-1e-9, f64::NAN, f64::INFINITY, 0.2] {
            assert!(tolerance(Snap::Tolerance(bad)).is_err(), "{bad}");
        }
    }
}
