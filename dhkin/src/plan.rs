//! The closed-form IK plan of an arm, as `ik --method analytic`, `bench --ik-input` and `derive`
//! use it: the compiler's exact structure detection decides the shape
//! ([`Structure::plan_shape`](dh_codegen::geometry::Structure::plan_shape)), and the runtime's
//! interpreted [`Plan`] solves it. An arm whose
//! exact structure has no plan but lies within [`Tolerance::default`] (1e-3 m and rad) of one
//! that does (a calibrated description) gets the idealised arm's plan, polished on the real
//! arm ([`NearPlan`]).

use dh_codegen::geometry::{PlanSource, Snapped, Tolerance};
use dh_codegen::joints::JointChain;
use generated_kin::closed_form::{IkSolutions, NearPlan, Plan, PlanShape, PoeArm, SolveError};
use generated_kin::{ArmChain, Chain, Pose};

use crate::source::Description;
use crate::table;

/// A closed-form plan as the commands run it.
// One per command run: its size does not matter, so no box.
#[allow(clippy::large_enum_variant)]
pub enum ArmPlan<const N: usize> {
    /// The arm's own plan.
    Exact(Plan<N>),
    /// The plan of the arm's idealisation, polished on the arm (its generic chain).
    Near {
        /// The polished plan.
        plan: NearPlan<Chain<N>, N>,
        /// What the idealisation changed.
        snapped: Vec<Snapped>,
    },
}

impl<const N: usize> ArmPlan<N> {
    /// The plan's shape.
    pub fn shape(&self) -> PlanShape {
        match self {
            ArmPlan::Exact(p) => p.shape(),
            ArmPlan::Near { plan, .. } => plan.ideal().shape(),
        }
    }

    /// What the idealisation changed (empty for the arm's own plan).
    pub fn snapped(&self) -> &[Snapped] {
        match self {
            ArmPlan::Exact(_) => &[],
            ArmPlan::Near { snapped, .. } => snapped,
        }
    }

    /// The free joint (0-based) of a 7R plan.
    pub fn free_joint(&self) -> Option<usize> {
        self.shape().free_joint
    }

    /// Every branch of `target` ([`Plan::solve`], or [`NearPlan::solve`]).
    pub fn solve(
        &self,
        target: &Pose<f64>,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
    ) -> Result<IkSolutions<N>, SolveError> {
        match self {
            ArmPlan::Exact(p) => p.solve(target, free, seed),
            ArmPlan::Near { plan, .. } => plan.solve(target, free, seed),
        }
    }
}

/// The plan source of a description: a table's idealised as a table (its values named as the
/// table writes them), any other chain's as a chain.
fn source(description: &Description) -> PlanSource<JointChain> {
    let tolerance = Tolerance::default();
    match &description.table {
        Some(table) => match PlanSource::of_table(table, tolerance) {
            PlanSource::Exact(shape) => PlanSource::Exact(shape),
            PlanSource::Ideal {
                ideal,
                shape,
                snapped,
            } => PlanSource::Ideal {
                ideal: JointChain::from_dh(&ideal),
                shape,
                snapped,
            },
            PlanSource::None(why) => PlanSource::None(why),
        },
        None => PlanSource::of_chain(&description.chain, tolerance),
    }
}

/// The interpreted plan of an arm: the shape of its description or of its idealisation,
/// checked numerically on `chain` (the same arm's runtime chain). The error says why there is
/// no plan: no shape found (the structure's reason), or the shape refused by the runtime's
/// check.
pub fn of<const N: usize>(
    description: &Description,
    chain: &ArmChain<N>,
) -> Result<ArmPlan<N>, String> {
    match source(description) {
        PlanSource::Exact(shape) => checked(chain, shape).map(ArmPlan::Exact),
        PlanSource::Ideal {
            ideal,
            shape,
            snapped,
        } => {
            let ideal =
                table::to_arm_chain::<N>(&ideal, "the idealised arm").map_err(|e| e.to_string())?;
            let plan = NearPlan::new(&checked(&ideal, shape)?, Chain::from_chain(chain))
                .map_err(|e| e.to_string())?;
            Ok(ArmPlan::Near { plan, snapped })
        }
        PlanSource::None(why) => Err(why),
    }
}

/// The plan of `shape` on `chain`, or why the runtime's numeric check refuses it.
pub fn checked<const N: usize>(chain: &ArmChain<N>, shape: PlanShape) -> Result<Plan<N>, String> {
    PoeArm::from_chain(chain)
        .map_err(generated_kin::closed_form::ClassError::Arm)
        .and_then(|arm| Plan::new(arm, shape))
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
    use dh_codegen::geometry::Structure;

    #[test]
    fn every_bundled_arm_has_a_plan() {
        for arm in ArmName::value_variants() {
            let dh = table::parse(arm.table_path(), arm.table_text());
            let shape = dh
                .as_ref()
                .map_err(ToString::to_string)
                .and_then(|dh| Structure::of_table(dh).plan_shape());
            assert!(shape.is_ok(), "{arm:?}: {shape:?}");
        }
    }

    /// A description with only its chain (as a URDF's will be: the table dropped) derives,
    /// analyses and plans like its table: the same plan shape, the same classes, the same
    /// predicates' `det(J J^T)`, through the general-chain paths.
    #[test]
    fn a_chain_without_its_table_plans_and_derives_like_the_table() {
        use crate::arms::{Model, Predicates};
        use crate::derived::DerivedTable;
        use crate::source::Description;
        for arm in [ArmName::Puma560, ArmName::Jaco2] {
            let dh = table::parse(arm.table_path(), arm.table_text()).expect("parses");
            let with_table = Description::of_table(arm.table_path().to_owned(), dh);
            let chain_only = Description {
                table: None,
                ..with_table.clone()
            };
            let shape = |d: &Description| match arm {
                ArmName::Puma560 => d
                    .arm_chain::<6>()
                    .ok()
                    .and_then(|c| of(d, &c).ok())
                    .map(|p| p.shape()),
                _ => d
                    .arm_chain::<7>()
                    .ok()
                    .and_then(|c| of(d, &c).ok())
                    .map(|p| p.shape()),
            };
            assert!(shape(&with_table).is_some(), "{arm:?}");
            assert_eq!(shape(&with_table), shape(&chain_only), "{arm:?}");
            let (a, b) = (
                DerivedTable::new(&with_table).expect("derives"),
                DerivedTable::new(&chain_only).expect("derives"),
            );
            let classes = |m: &DerivedTable| {
                let info = m.singularity_info().expect("derived");
                let mut c: Vec<_> = info.conditions.iter().map(|c| c.class).collect();
                c.sort_by_key(|c| *c as usize);
                c
            };
            assert_eq!(classes(&a), classes(&b), "{arm:?}");
            assert!(b.dh_rows().is_none() && a.dh_rows().is_some());
            let q: Vec<f64> = (0..a.dof()).map(|i| 0.4 - 0.3 * i as f64).collect();
            let (mut pa, mut pb) = (Predicates::default(), Predicates::default());
            assert_eq!(a.predicates(&q, &mut pa).ok(), Some(true));
            assert_eq!(b.predicates(&q, &mut pb).ok(), Some(true));
            assert!(
                (pa.det_jjt - pb.det_jjt).abs() <= 1e-12 * pa.det_jjt.abs().max(1e-9),
                "{arm:?}: {} vs {}",
                pa.det_jjt,
                pb.det_jjt
            );
            let report = dh_codegen::report::Report::new(&chain_only.compile());
            assert_eq!(report.convention, None);
            assert!(report.to_string().contains("general joint chain"));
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
