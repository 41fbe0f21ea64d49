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
use crate::model::{DhTable, Elementary, Value};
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

/// The idealised table and what changed (empty when nothing was within the tolerance).
pub fn idealise(table: &DhTable, tolerance: Tolerance) -> (DhTable, Vec<Snapped>) {
    let mut ideal = table.clone();
    let mut snapped = Vec::new();
    let mut snap = |v: &mut Value, what: String, angle: bool| {
        let new = if angle {
            snap_angle(*v, tolerance.radians)
        } else {
            snap_length(*v, tolerance.metres)
        };
        if let Some(new) = new {
            snapped.push(Snapped {
                what,
                from: v.value,
                to: new.value,
            });
            *v = new;
        }
    };
    for joint in &mut ideal.joints {
        let name = joint.name.clone();
        snap(&mut joint.alpha, format!("alpha of {name}"), true);
        snap(&mut joint.theta, format!("theta of {name}"), true);
        snap(&mut joint.a, format!("a of {name}"), false);
        snap(&mut joint.d, format!("d of {name}"), false);
    }
    for (which, transform) in [("base", &mut ideal.base), ("tool", &mut ideal.tool)] {
        for (i, factor) in transform.factors.iter_mut().enumerate() {
            let what = |kind: &str| format!("{which} factor {} ({kind})", i + 1);
            match factor {
                Elementary::RotX(v) => snap(v, what("rot_x"), true),
                Elementary::RotY(v) => snap(v, what("rot_y"), true),
                Elementary::RotZ(v) => snap(v, what("rot_z"), true),
                Elementary::Trans(xyz) => {
                    for (v, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
                        snap(v, format!("{} {axis}", what("trans")), false);
                    }
                }
            }
        }
    }
    (ideal, snapped)
}

/// The plan of a table: its own when it has one, else that of its idealisation within
/// `tolerance` (with the values changed), else why neither has one.
#[derive(Debug, Clone)]
pub enum PlanSource {
    /// The table's own exact structure has a plan.
    Exact(PlanShape),
    /// Only the idealised table has one: solve it, then polish on the real table.
    Ideal {
        /// The idealised table the plan is built from.
        table: DhTable,
        /// Its shape.
        shape: PlanShape,
        /// What the idealisation changed.
        snapped: Vec<Snapped>,
    },
    /// No plan: the exact structure's reason (and the idealisation's, when it changed
    /// something).
    None(String),
}

impl PlanSource {
    /// The plan of `table`, idealised within `tolerance` if it needs to be.
    pub fn of_table(table: &DhTable, tolerance: Tolerance) -> PlanSource {
        let exact = match Structure::of_table(table).plan_shape() {
            Ok(shape) => return PlanSource::Exact(shape),
            Err(why) => why,
        };
        let (ideal, snapped) = idealise(table, tolerance);
        if snapped.is_empty() {
            return PlanSource::None(exact);
        }
        match Structure::of_table(&ideal).plan_shape() {
            Ok(shape) => PlanSource::Ideal {
                table: ideal,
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
