//! The closed-form IK plan of an arm, as `ik --method analytic`, `bench --ik-input` and `derive`
//! use it: the compiler's exact structure detection decides the shape
//! ([`Structure::plan_shape`]), and the runtime's interpreted [`Plan`] solves it.

use dh_codegen::DhTable;
use dh_codegen::geometry::Structure;
use generated_kin::ArmTable;
use generated_kin::closed_form::{Plan, PlanShape};

/// The plan's shape for `table`, or why there is none (the structure's reason).
pub fn shape(table: &DhTable) -> Result<PlanShape, String> {
    Structure::of_table(table).plan_shape()
}

/// The interpreted plan of an arm: the shape of `dh` (its parsed table), checked numerically
/// on `table` (the same arm's runtime table). The error says why there is no plan: no shape
/// found (the structure's reason), or the shape refused by the runtime's check.
pub fn of<const N: usize>(dh: &DhTable, table: &ArmTable<N>) -> Result<Plan<N>, String> {
    checked(table, shape(dh)?)
}

/// The plan of `shape` on `table`, or why the runtime's numeric check refuses it.
pub fn checked<const N: usize>(table: &ArmTable<N>, shape: PlanShape) -> Result<Plan<N>, String> {
    Plan::from_table(table, shape)
        .map_err(|e| format!("the detected structure does not pass the plan's numeric check: {e}"))
}

/// Joint `k` (0-based) of the 6R that a plan of `shape` solves, for an arm of `dof` joints,
/// is the arm's joint `map[k]` (0-based): the free joint left out, the order reversed when
/// the shape is (as [`PlanShape`] defines it).
pub fn joint_map(shape: PlanShape, dof: usize) -> Vec<usize> {
    let mut map: Vec<usize> = (0..dof).filter(|&j| Some(j) != shape.free_joint).collect();
    if shape.reversed {
        map.reverse();
    }
    map
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arms::ArmName;
    use crate::table;
    use clap::ValueEnum;

    #[test]
    fn every_bundled_arm_has_a_plan() {
        for arm in ArmName::value_variants() {
            let dh = table::parse(arm.table_path(), arm.table_text());
            let shape = dh.as_ref().map_err(ToString::to_string).and_then(shape);
            assert!(shape.is_ok(), "{arm:?}: {shape:?}");
        }
    }

    #[test]
    fn the_map_leaves_out_the_free_joint_and_reverses() {
        use generated_kin::closed_form::{Class, Position};
        let shape = PlanShape {
            class: Class::SphericalWrist {
                position: Position::TwoIntersecting,
            },
            reversed: true,
            free_joint: Some(6),
        };
        assert_eq!(joint_map(shape, 7), vec![5, 4, 3, 2, 1, 0]);
        let shape = PlanShape {
            reversed: false,
            free_joint: Some(2),
            ..shape
        };
        assert_eq!(joint_map(shape, 7), vec![0, 1, 3, 4, 5, 6]);
    }
}
