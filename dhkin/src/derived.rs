//! An arm described at run time (a table file, or any source's general chain) with its
//! singularity analysis derived at run time: the generic chain for the kinematics, and the
//! predicates the `arm!` macro would emit for it (the compiled `singularity` program,
//! interpreted), with the class distances from the factors' exact gradients. What `dhkin
//! singularity --table` and `dhkin verify --table` evaluate, so a table file gets the same
//! report as a bundled arm.

use dh_codegen::Program;
use dh_codegen::derive::singular::{Analysis, Class, FactorGradients};
use generated_kin::singularity::{ConditionInfo, FactorInfo, MinorInfo};
use generated_kin::{DynChain, Pose, SingularClass, SingularityInfo, SingularityReport};

use crate::arms::{Model, Predicates};
use crate::error::Error;
use crate::source::Description;
use verify::checks::DhRows;

/// An arm's generic chain with its derived predicates.
#[derive(Debug)]
pub struct DerivedTable {
    chain: DynChain,
    /// The D-H rows of a table source.
    rows: Option<DhRows>,
    info: &'static SingularityInfo,
    /// The emitted `singularity` program: factors, minors, `det(J22)`, `det(J J^T)`.
    program: Program,
    /// The factors with their gradients, for the distances; `None` without conditions.
    gradients: Option<FactorGradients>,
}

impl DerivedTable {
    /// Compiles the arm (as `arm!` does) and builds its chain; its origin names it in errors.
    pub fn new(description: &Description) -> Result<DerivedTable, Error> {
        let origin = &description.origin;
        let chain = description.dyn_chain()?;
        let compiled = description.compile();
        let analysis = compiled.analysis.as_ref();
        let gradients = match analysis {
            Some(a) if !a.conditions.is_empty() => a.factor_gradients().map_err(|e| {
                Error::input(format!(
                    "{origin}: the factors' gradients overflowed the exact arithmetic ({e:?})"
                ))
            })?,
            _ => None,
        };
        // One arm a run, as `table::to_arm_chain` leaks its names.
        let info: &'static SingularityInfo = Box::leak(Box::new(info(analysis)));
        Ok(DerivedTable {
            chain,
            rows: description.dh_rows(),
            info,
            program: compiled.programs.singularity,
            gradients,
        })
    }

    /// The chain (the kinematics of the arm).
    pub fn chain(&self) -> &DynChain {
        &self.chain
    }

    /// The D-H rows, when the arm is a table.
    pub fn dh_rows(&self) -> Option<&DhRows> {
        self.rows.as_ref()
    }

    /// The derived factors' values at `q` into `values` and their gradients into `gradients`
    /// (row-major, a row a factor); `false` for wrong lengths or an arm without conditions.
    pub fn factors(&self, q: &[f64], values: &mut [f64], gradients: &mut [f64]) -> bool {
        self.gradients
            .as_ref()
            .and_then(|g| g.eval(q, values, gradients))
            .is_some()
    }

    /// The derived `det(J J^T)` (`det(J^T J)` for fewer than six joints) at `q`; `None` for a
    /// `q` of another length.
    pub fn det_jjt(&self, q: &[f64]) -> Option<f64> {
        if q.len() != Model::dof(self) {
            return None;
        }
        self.program.eval(q).last().copied()
    }
}

/// The runtime form of the analysis, as the emitter writes it into an arm's `SINGULARITY`.
fn info(analysis: Option<&Analysis>) -> SingularityInfo {
    let Some((a, w)) = analysis.and_then(|a| a.wrist.as_ref().map(|w| (a, w))) else {
        return SingularityInfo {
            spherical_wrist: false,
            structurally_singular: false,
            wrist_centre_frame: None,
            factors: &[],
            minors: &[],
            det_j22: "1",
            conditions: &[],
        };
    };
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    let factors: Vec<FactorInfo> = a
        .factors
        .iter()
        .map(|f| FactorInfo {
            text: leak(f.text.clone()),
            bound: f.bound,
            constant: f.is_constant(),
        })
        .collect();
    let minors: Vec<MinorInfo> = w
        .minors
        .iter()
        .map(|m| MinorInfo {
            columns: Vec::leak(m.columns.clone()),
            text: leak(a.factored_text(&m.value)),
        })
        .collect();
    let conditions: Vec<ConditionInfo> = a
        .conditions
        .iter()
        .map(|c| ConditionInfo {
            factors: Vec::leak(c.factors.clone()),
            class: match c.class {
                Class::Boundary => SingularClass::Boundary,
                Class::Internal => SingularClass::Internal,
                Class::Wrist => SingularClass::Wrist,
            },
        })
        .collect();
    SingularityInfo {
        spherical_wrist: true,
        structurally_singular: w.structurally_singular(),
        wrist_centre_frame: Some(w.centre_frame),
        factors: Vec::leak(factors),
        minors: Vec::leak(minors),
        det_j22: leak(a.factored_text(&w.det_j22)),
        conditions: Vec::leak(conditions),
    }
}

impl Model for DerivedTable {
    fn name(&self) -> &str {
        Model::name(&self.chain)
    }

    fn dof(&self) -> usize {
        Model::dof(&self.chain)
    }

    fn prismatic(&self, i: usize) -> bool {
        Model::prismatic(&self.chain, i)
    }

    fn fk(&self, q: &[f64]) -> Result<Pose<f64>, Error> {
        Model::fk(&self.chain, q)
    }

    fn jacobian_into(&self, q: &[f64], out: &mut Vec<f64>) -> Result<(), Error> {
        Model::jacobian_into(&self.chain, q, out)
    }

    fn singularity_info(&self) -> Option<&'static SingularityInfo> {
        Some(self.info)
    }

    fn predicates(&self, q: &[f64], out: &mut Predicates) -> Result<bool, Error> {
        let n = Model::dof(self);
        if q.len() != n {
            return Err(Error::input(format!(
                "expected {n} joint values, got {}",
                q.len()
            )));
        }
        // The program's outputs: factors, minors, det(J22), det(J J^T) (`Predicates::outputs`).
        let values = self.program.eval(q);
        let (f, m) = (self.info.factors.len(), self.info.minors.len());
        if values.len() != f + m + 2 {
            return Err(Error::input(format!(
                "{}: the derived predicates have {} outputs, expected {}",
                Model::name(self),
                values.len(),
                f + m + 2
            )));
        }
        out.factors.clear();
        out.factors.extend(&values[..f]);
        out.minors.clear();
        out.minors.extend(&values[f..f + m]);
        out.det_j22 = values[f + m];
        out.det_jjt = values[f + m + 1];
        out.report = match &self.gradients {
            Some(g) => {
                let (mut at, mut gradient) = (vec![0.0; g.len()], vec![0.0; g.len() * n]);
                g.eval(q, &mut at, &mut gradient).ok_or_else(|| {
                    Error::input(format!(
                        "{}: cannot evaluate the factors",
                        Model::name(self)
                    ))
                })?;
                Some(SingularityReport::from_gradients(
                    self.info,
                    |i| Some((*at.get(i)?, gradient.get(i * n..(i + 1) * n)?)),
                    out.det_jjt,
                ))
            }
            None => Some(SingularityReport::from_gradients(
                self.info,
                |_| None,
                out.det_jjt,
            )),
        };
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arms::ArmName;

    /// The bundled arms' derived tables give what their generated code gives.
    #[test]
    fn derived_tables_match_the_generated_predicates() {
        for arm in [ArmName::Puma560, ArmName::Jaco2, ArmName::Panda] {
            let parsed = crate::table::parse(arm.table_path(), arm.table_text());
            let derived = parsed.and_then(|t| {
                DerivedTable::new(&Description::of_table(arm.table_path().to_owned(), t))
            });
            let derived = match derived {
                Ok(d) => d,
                Err(e) => panic!("{arm:?}: {e}"),
            };
            let generated = arm.model();
            assert_eq!(derived.singularity_info(), generated.singularity_info());
            let q: Vec<f64> = (0..generated.dof()).map(|i| 0.4 - 0.3 * i as f64).collect();
            let (mut a, mut b) = (Predicates::default(), Predicates::default());
            let got = (
                derived.predicates(&q, &mut a).ok(),
                generated.predicates(&q, &mut b).ok(),
            );
            assert_eq!(got, (Some(true), Some(true)), "{arm:?}");
            let close = |x: &[f64], y: &[f64]| {
                x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .all(|(x, y)| (x - y).abs() <= 1e-12 * x.abs().max(1.0))
            };
            assert!(close(&a.factors, &b.factors), "{arm:?}: {a:?} vs {b:?}");
            assert!(close(&a.minors, &b.minors), "{arm:?}: {a:?} vs {b:?}");
            assert!(close(&[a.det_j22, a.det_jjt], &[b.det_j22, b.det_jjt]));
            let (ra, rb) = (a.report.map(|r| r.distance), b.report.map(|r| r.distance));
            match (ra, rb) {
                (Some(x), Some(y)) => {
                    for (x, y) in x.iter().zip(&y) {
                        assert!(
                            x == y || (x - y).abs() <= 1e-9,
                            "{arm:?}: distances {ra:?} vs {rb:?}"
                        );
                    }
                }
                other => panic!("{arm:?}: {other:?}"),
            }
        }
    }
}
