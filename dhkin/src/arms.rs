//! Which arm a command runs: a bundled arm by name (its generated code), or any table file
//! (the generic chain), behind one object-safe [`Model`] interface.

use clap::ValueEnum;
use generated_kin::{
    ArmTable, DynChain, JointKind, Kinematics, Pose, Singularities, SingularityInfo,
};

use crate::error::Error;

/// What `fk` and `jacobian` need of an arm, for joint vectors of any length (checked).
pub trait Model {
    /// The arm's name, as its table writes it.
    fn name(&self) -> &str;
    /// The number of joints.
    fn dof(&self) -> usize;
    /// Whether joint `i` (0-based) is prismatic (its values are metres, not angles).
    fn prismatic(&self, i: usize) -> bool;
    /// The base-to-tool pose at `q` (radians / metres). Errors: wrong length of `q`.
    fn fk(&self, q: &[f64]) -> Result<Pose<f64>, Error>;
    /// Appends the 6xN Jacobian at `q`, row-major, to `out`. Errors: wrong length of `q`.
    fn jacobian_into(&self, q: &[f64], out: &mut Vec<f64>) -> Result<(), Error>;
    /// The derived singularity analysis (generated arms); `None` for the generic chain.
    fn singularity_info(&self) -> Option<&'static SingularityInfo>;
    /// The emitted singularity predicates at `q`, into `out`; `Ok(false)` (and `out` left
    /// alone) for the generic chain, which has none. Errors: wrong length of `q`.
    fn predicates(&self, q: &[f64], out: &mut Predicates) -> Result<bool, Error>;
}

/// The values of a generated arm's `singularity(q)`, as vectors (their lengths differ per arm).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Predicates {
    /// Each factor's value, in the order of `SingularityInfo::factors`.
    pub factors: Vec<f64>,
    /// Each minor of `J11`, in the order of `SingularityInfo::minors`.
    pub minors: Vec<f64>,
    /// `det(J22)` (1 without a spherical wrist).
    pub det_j22: f64,
    /// `det(J J^T)` (`det(J^T J)` for fewer than six joints).
    pub det_jjt: f64,
    /// The class distances, from the arm's `Singularities` implementation.
    pub report: Option<generated_kin::SingularityReport>,
}

/// What the adapter needs of a generated arm beyond the traits: its inherent items (the
/// emitted `singularity(q)`, the `TABLE`), behind a trait so the adapter stays generic;
/// implemented for each bundled arm by `bundled_arms!`.
pub trait BundledArm<const N: usize> {
    /// Writes the values of `singularity(q)` into `out` (its vectors cleared first).
    fn predicates(q: &[f64; N], out: &mut Predicates);
    /// The arm's table.
    fn table() -> &'static ArmTable<N>;
}

/// A generated arm (any `K: Kinematics<N>`) as a [`Model`]: the per-arm code, written once.
#[derive(Debug, Clone, Copy, Default)]
pub struct Generated<K, const N: usize>(pub K);

/// `q` as an array of `N` joint values.
fn joints<const N: usize>(q: &[f64]) -> Result<[f64; N], Error> {
    q.try_into()
        .map_err(|_| Error::input(format!("expected {N} joint values, got {}", q.len())))
}

impl<K, const N: usize> Model for Generated<K, N>
where
    K: Kinematics<N> + Singularities<N> + BundledArm<N>,
{
    fn name(&self) -> &str {
        self.0.name()
    }

    fn dof(&self) -> usize {
        N
    }

    fn prismatic(&self, i: usize) -> bool {
        K::table()
            .links
            .get(i)
            .is_some_and(|l| l.kind == JointKind::Prismatic)
    }

    fn fk(&self, q: &[f64]) -> Result<Pose<f64>, Error> {
        Ok(self.0.fk(&joints::<N>(q)?))
    }

    fn jacobian_into(&self, q: &[f64], out: &mut Vec<f64>) -> Result<(), Error> {
        let jac = self.0.jacobian(&joints::<N>(q)?);
        out.extend(jac.iter().flatten());
        Ok(())
    }

    fn singularity_info(&self) -> Option<&'static SingularityInfo> {
        Some(self.0.singularity_info())
    }

    fn predicates(&self, q: &[f64], out: &mut Predicates) -> Result<bool, Error> {
        let q = joints::<N>(q)?;
        K::predicates(&q, out);
        out.report = Some(self.0.singularity_report(&q, &mut out.factors));
        Ok(true)
    }
}

impl Model for DynChain {
    fn name(&self) -> &str {
        DynChain::name(self)
    }

    fn dof(&self) -> usize {
        DynChain::dof(self)
    }

    fn prismatic(&self, i: usize) -> bool {
        self.joints()
            .get(i)
            .is_some_and(|j| j.kind == JointKind::Prismatic)
    }

    fn fk(&self, q: &[f64]) -> Result<Pose<f64>, Error> {
        DynChain::fk(self, q).map_err(|e| Error::input(e.to_string()))
    }

    fn jacobian_into(&self, q: &[f64], out: &mut Vec<f64>) -> Result<(), Error> {
        let jac = DynChain::jacobian(self, q).map_err(|e| Error::input(e.to_string()))?;
        for row in jac.row_iter() {
            out.extend(row.iter());
        }
        Ok(())
    }

    fn singularity_info(&self) -> Option<&'static SingularityInfo> {
        None
    }

    fn predicates(&self, q: &[f64], _out: &mut Predicates) -> Result<bool, Error> {
        if q.len() == DynChain::dof(self) {
            Ok(false)
        } else {
            Err(Error::input(format!(
                "expected {} joint values, got {}",
                DynChain::dof(self),
                q.len()
            )))
        }
    }
}

/// Generates, from the list of bundled arms ([`generated_kin::bundled_arms!`]), the
/// [`BundledArm`] implementations and [`ArmName`] with its matches.
macro_rules! arm_names {
    ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
        $(
            impl BundledArm<{ generated_kin::arms::$arm::DOF }> for generated_kin::arms::$arm {
                fn table() -> &'static ArmTable<{ generated_kin::arms::$arm::DOF }> {
                    &generated_kin::arms::$arm::TABLE
                }

                fn predicates(q: &[f64; generated_kin::arms::$arm::DOF], out: &mut Predicates) {
                    let v = generated_kin::arms::$arm::singularity(q);
                    out.factors.clear();
                    out.factors.extend(v.factors);
                    out.minors.clear();
                    out.minors.extend(v.minors);
                    out.det_j22 = v.det_j22;
                    out.det_jjt = v.det_jjt;
                }
            }
        )*

        /// A bundled arm, as named on the command line.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, ValueEnum)]
        pub enum ArmName {
            $(
                #[doc = concat!("`", $file, "`")]
                #[value(name = $name)]
                $arm,
            )*
        }

        impl ArmName {
            /// The generated code of the arm.
            pub fn model(self) -> Box<dyn Model> {
                match self {
                    $(ArmName::$arm => Box::new(Generated::<
                        generated_kin::arms::$arm,
                        { generated_kin::arms::$arm::DOF },
                    >(generated_kin::arms::$arm)),)*
                }
            }

            /// The text of the arm's table (carried in the binary, so `--arm` works from any
            /// directory).
            pub fn table_text(self) -> &'static str {
                match self {
                    $(ArmName::$arm => generated_kin::arms::$arm::TABLE_TEXT,)*
                }
            }

            /// The table's path in `generated-kin` (`arms/NAME.dh`), for messages and headers.
            pub fn table_path(self) -> &'static str {
                match self {
                    $(ArmName::$arm => generated_kin::arms::$arm::TABLE_FILE,)*
                }
            }
        }
    };
}

generated_kin::bundled_arms!(arm_names);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table;

    #[test]
    fn bundled_tables_parse_and_match_the_generated_arms() {
        for arm in ArmName::value_variants() {
            let table = table::parse(arm.table_path(), arm.table_text());
            let chain = table.and_then(|t| {
                table::to_chain(&dh_codegen::joints::JointChain::from_dh(&t))
                    .map_err(|e| Error::input(e.to_string()))
            });
            let chain = match chain {
                Ok(chain) => chain,
                Err(e) => panic!("{arm:?}: {e}"),
            };
            let model = arm.model();
            assert_eq!(Model::name(&chain), model.name());
            assert_eq!(Model::dof(&chain), model.dof());
            let q: Vec<f64> = (0..model.dof()).map(|i| 0.3 + 0.7 * i as f64).collect();
            let (a, b) = (model.fk(&q), Model::fk(&chain, &q));
            let (a, b) = (a.map(|p| p.to_row_major()), b.map(|p| p.to_row_major()));
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    for (x, y) in a.iter().zip(&b) {
                        assert!((x - y).abs() < 1e-12, "{arm:?}: {a:?} vs {b:?}");
                    }
                }
                other => panic!("{arm:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn wrong_joint_count_is_an_input_error() {
        let model = ArmName::Jaco2.model();
        let message = model.fk(&[0.0; 6]).err().map(|e| e.to_string());
        assert_eq!(message.as_deref(), Some("expected 7 joint values, got 6"));
        let mut out = Vec::new();
        assert!(model.jacobian_into(&[0.0; 8], &mut out).is_err());
    }
}
