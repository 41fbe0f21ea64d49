//! Nearly decomposable arms: a calibrated description moves axes by 1e-4 to 1e-2 from the
//! ideal geometry, so exact detection finds no class. Within a tolerance, the arm is replaced
//! by its idealisation (angles snapped to the nearest multiple of pi/12, lengths near zero set
//! to zero), whose class gives the plan; the runtime then polishes every branch on the real
//! arm (`generated_kin::closed_form::NearPlan`) and keeps only the verified ones.
//!
//! Snapping happens where source numbers become exact numbers (here, a D-H table's values; a
//! URDF's origins will go through the same [`snap_angle`] and [`snap_length`]), so structure
//! detection itself stays exact and works on axes and points only.

use super::structure::Structure;
use crate::joints::{JointChain, OpKind};
use crate::model::{DhTable, Elementary, JointKind, Transform, Value};
use core::f64::consts::PI;
use dh_core::ik::PlanShape;

/// How far a value may move when it is idealised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Lengths with `|x|` at most this become 0, metres.
    pub metres: f64,
    /// Angles within this of a multiple of pi/12 become it, radians.
    pub radians: f64,
}

impl Default for Tolerance {
    /// `1e-3` m and `1e-3` rad: calibration offsets are 1e-4 to 1e-2, and real offsets of a
    /// link (centimetres and more) stay.
    fn default() -> Tolerance {
        Tolerance {
            metres: 1e-3,
            radians: 1e-3,
        }
    }
}

/// One value the idealisation changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapped {
    /// Which value (`alpha of j5`, `tool factor 2 (trans) y`).
    pub what: String,
    /// The table's value.
    pub from: f64,
    /// The idealised value.
    pub to: f64,
}

/// The angle `k pi / 12` nearest `x` as `Value::pi_fraction(k, 12)`, when within `tolerance`
/// and `x` is not already exact.
pub fn snap_angle(x: Value, tolerance: f64) -> Option<Value> {
    if x.pi_multiple.is_some() || !x.value.is_finite() {
        return None;
    }
    let k = (x.value * 12.0 / PI).round();
    let ideal = Value::pi_fraction(k as i64, 12);
    ((x.value - ideal.value).abs() <= tolerance).then_some(ideal)
}

/// Zero, when `|x|` is at most `tolerance` and not already zero.
pub fn snap_length(x: Value, tolerance: f64) -> Option<Value> {
    (!x.is_zero() && x.value.abs() <= tolerance).then_some(Value::ZERO)
}

/// Snaps values within `tolerance` and records each change.
struct Snapper {
    tolerance: Tolerance,
    snapped: Vec<Snapped>,
}

impl Snapper {
    fn snap(&mut self, v: &mut Value, what: String, angle: bool) {
        let new = if angle {
            snap_angle(*v, self.tolerance.radians)
        } else {
            snap_length(*v, self.tolerance.metres)
        };
        if let Some(new) = new {
            self.snapped.push(Snapped {
                what,
                from: v.value,
                to: new.value,
            });
            *v = new;
        }
    }

    /// A base or tool transform's factors.
    fn transform(&mut self, which: &str, transform: &mut Transform) {
        for (i, factor) in transform.factors.iter_mut().enumerate() {
            let what = |kind: &str| format!("{which} factor {} ({kind})", i + 1);
            match factor {
                Elementary::RotX(v) => self.snap(v, what("rot_x"), true),
                Elementary::RotY(v) => self.snap(v, what("rot_y"), true),
                Elementary::RotZ(v) => self.snap(v, what("rot_z"), true),
                Elementary::Trans(xyz) => {
                    for (v, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
                        self.snap(v, format!("{} {axis}", what("trans")), false);
                    }
                }
            }
        }
    }
}

/// The idealised table and what changed (empty when nothing was within the tolerance).
pub fn idealise(table: &DhTable, tolerance: Tolerance) -> (DhTable, Vec<Snapped>) {
    let mut ideal = table.clone();
    let mut s = Snapper {
        tolerance,
        snapped: Vec::new(),
    };
    for joint in &mut ideal.joints {
        let name = joint.name.clone();
        s.snap(&mut joint.alpha, format!("alpha of {name}"), true);
        s.snap(&mut joint.theta, format!("theta of {name}"), true);
        s.snap(&mut joint.a, format!("a of {name}"), false);
        s.snap(&mut joint.d, format!("d of {name}"), false);
    }
    s.transform("base", &mut ideal.base);
    s.transform("tool", &mut ideal.tool);
    (ideal, s.snapped)
}

/// The idealised chain and what changed, as [`idealise`] does a table's: every constant
/// motion's angle and lengths, each joint's offset (an angle or a length), the base factors,
/// named as the chain names them (`Op::what`, `Joint::offset_what`; a translation's component
/// with ` x`, ` y` or ` z`).
pub fn idealise_chain(chain: &JointChain, tolerance: Tolerance) -> (JointChain, Vec<Snapped>) {
    let mut ideal = chain.clone();
    let mut s = Snapper {
        tolerance,
        snapped: Vec::new(),
    };
    s.transform("base", &mut ideal.base);
    let ops = |s: &mut Snapper, ops: &mut [crate::joints::Op]| {
        for op in ops {
            let what = op.what.clone();
            match &mut op.kind {
                OpKind::Rot(_, v) => s.snap(v, what, true),
                OpKind::Shift(_, v) => s.snap(v, what, false),
                OpKind::Trans(xyz) => {
                    for (v, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
                        s.snap(v, format!("{what} {axis}"), false);
                    }
                }
            }
        }
    };
    for joint in &mut ideal.joints {
        ops(&mut s, &mut joint.fixed);
        let angle = joint.kind == JointKind::Revolute;
        s.snap(&mut joint.offset, joint.offset_what.clone(), angle);
    }
    ops(&mut s, &mut ideal.tool);
    (ideal, s.snapped)
}

/// The plan of an arm (`A`: a [`DhTable`] or a [`JointChain`]): its own when it has one, else
/// that of its idealisation within `tolerance` (with the values changed), else why neither has
/// one.
#[derive(Debug, Clone)]
pub enum PlanSource<A = DhTable> {
    /// The arm's own exact structure has a plan.
    Exact(PlanShape),
    /// Only the idealised arm has one: solve it, then polish on the real arm.
    Ideal {
        /// The idealised arm the plan is built from.
        ideal: A,
        /// Its shape.
        shape: PlanShape,
        /// What the idealisation changed.
        snapped: Vec<Snapped>,
    },
    /// No plan: the exact structure's reason (and the idealisation's, when it changed
    /// something).
    None(String),
}

impl PlanSource<DhTable> {
    /// The plan of `table`, idealised within `tolerance` if it needs to be.
    pub fn of_table(table: &DhTable, tolerance: Tolerance) -> PlanSource<DhTable> {
        PlanSource::of(table, tolerance, Structure::of_table, idealise)
    }
}

impl PlanSource<JointChain> {
    /// The plan of a general chain, idealised within `tolerance` if it needs to be.
    pub fn of_chain(chain: &JointChain, tolerance: Tolerance) -> PlanSource<JointChain> {
        PlanSource::of(chain, tolerance, Structure::of_chain, idealise_chain)
    }
}

impl<A> PlanSource<A> {
    fn of(
        arm: &A,
        tolerance: Tolerance,
        structure: fn(&A) -> Structure,
        idealise: fn(&A, Tolerance) -> (A, Vec<Snapped>),
    ) -> PlanSource<A> {
        let exact = match structure(arm).plan_shape() {
            Ok(shape) => return PlanSource::Exact(shape),
            Err(why) => why,
        };
        let (ideal, snapped) = idealise(arm, tolerance);
        if snapped.is_empty() {
            return PlanSource::None(exact);
        }
        match structure(&ideal).plan_shape() {
            Ok(shape) => PlanSource::Ideal {
                ideal,
                shape,
                snapped,
            },
            Err(why) => PlanSource::None(format!(
                "{exact}; idealised within {} m and {} rad ({} values snapped): {why}",
                tolerance.metres,
                tolerance.radians,
                snapped.len()
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The approximations of pi are the point: they are what URDF and calibrated files write.
    #[allow(clippy::approx_constant)]
    #[test]
    fn angles_snap_to_twelfths_of_pi_within_the_tolerance() {
        let s = |x: f64, tol: f64| snap_angle(Value::number(x), tol).map(|v| v.pi_multiple);
        assert_eq!(s(1.5708, 1e-3), Some(Some((1, 2))));
        assert_eq!(s(-3.14159, 1e-3), Some(Some((-1, 1))));
        assert_eq!(s(0.7854, 1e-3), Some(Some((1, 4))));
        assert_eq!(s(1.5708, 1e-6), None, "1.5708 is 3.7e-6 from pi/2");
        assert_eq!(s(0.3, 1e-3), None, "0.3 is 0.038 from pi/12");
        assert_eq!(s(2e-4, 1e-3), Some(Some((0, 1))));
        assert_eq!(
            snap_angle(Value::pi_fraction(1, 2), 1e-3),
            None,
            "already exact"
        );
        assert_eq!(s(f64::NAN, 1.0), None);
    }

    #[test]
    fn only_small_lengths_snap() {
        assert_eq!(snap_length(Value::number(3e-4), 1e-3), Some(Value::ZERO));
        assert_eq!(snap_length(Value::number(-1e-3), 1e-3), Some(Value::ZERO));
        assert_eq!(snap_length(Value::number(0.0823), 1e-3), None);
        assert_eq!(snap_length(Value::ZERO, 1e-3), None);
        assert_eq!(snap_length(Value::number(f64::NAN), 1e-3), None);
    }
}
