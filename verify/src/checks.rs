//! The property checks of an arm known only at run time (any joint count, a table read by the
//! CLI), as [`check`] runs them on a [`Subject`]: the generic chain against the D-H product of
//! its table (or, for a chain no table wrote, against its joints' product written out), central
//! differences and dual numbers; the derived singularity predicates against the SVD;
//! the closed-form IK round trip where the arm has a plan. Each property gives an [`Outcome`]:
//! how many cases it ran, whether all passed, the worst value and, on failure, the
//! configuration that gave it. `dhkin verify` prints them.
//!
//! Configurations are drawn (reproducibly, from a seed) uniformly within the limits (joints
//! without limits over `[-pi, pi]`, prismatic ones over `[-0.5, 0.5]` m), at the limits (every
//! limited joint at one of its bounds), and near the derived singular set (each condition
//! driven to zero by Gauss-Newton on its factors, then moved by up to `1e-3`).

use generated_kin::chain::matrix_to_pose;
use generated_kin::pose_error::pose_residuals;
use generated_kin::rng::XorShift;
use generated_kin::{
    Convention, DynChain, JointKind, Link, Pose, SingularityInfo, SingularityReport,
};
use nalgebra::{DMatrix, DVector};

use crate::numeric::{
    central_columns, dh_product, dual_columns, joint_product, nan_pose, orthonormality_error,
};

/// The D-H table an arm's chain was lowered from, as the checks hold the chain to it.
#[derive(Debug, Clone, PartialEq)]
pub struct DhRows {
    /// The convention of `links`.
    pub convention: Convention,
    /// The rows, base to tool.
    pub links: Vec<Link>,
    /// The table's base transform.
    pub base: Pose<f64>,
    /// The table's tool transform (from its last row's frame).
    pub tool: Pose<f64>,
}

/// An arm to check: its generic chain, and what was derived or generated for it.
pub trait Subject {
    /// The generic chain (the kinematics the checks hold to their references).
    fn chain(&self) -> &DynChain;
    /// The D-H table the chain came from, if it came from one: the chain's FK is then held to
    /// the D-H product (`fk_equals_dh_product`), else to its joints' product written out
    /// (`fk_equals_joint_product`).
    fn dh_rows(&self) -> Option<&DhRows> {
        None
    }
    /// The generated code's pose and Jacobian (row-major 6xN) at `q`, for a bundled arm;
    /// `None` for a table, which has none.
    fn generated(&self, _q: &[f64]) -> Option<(Pose<f64>, Vec<f64>)> {
        None
    }
    /// The derived singularity analysis, when the arm has one.
    fn singularity_info(&self) -> Option<&SingularityInfo>;
    /// The derived factors' values at `q` into `values` and their gradients by the joints into
    /// `gradients` (row-major, one row a factor); `false` when unavailable.
    fn factors(&self, q: &[f64], values: &mut [f64], gradients: &mut [f64]) -> bool;
    /// The derived `det(J J^T)` (`det(J^T J)` for fewer than six joints) at `q`.
    fn det_jjt(&self, q: &[f64]) -> Option<f64>;
    /// Every exact closed-form IK solution of `target` (the free joint of a 7R plan taken
    /// from `reference`), each with its distance to `reference` (angles modulo `2 pi`); `None`
    /// when the arm has no plan, `Some(Err(..))` when the solver refused the target.
    fn ik(&self, target: &Pose<f64>, reference: &[f64])
    -> Option<Result<Vec<IkCandidate>, String>>;
}

/// One solution of [`Subject::ik`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkCandidate {
    /// The joint values.
    pub q: Vec<f64>,
    /// Its distance to the reference configuration.
    pub distance: f64,
}

/// The result of one property.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The property's name (snake case, stable: scripts read it).
    pub property: &'static str,
    /// How many configurations it was checked at.
    pub cases: usize,
    /// Whether every case passed.
    pub passed: bool,
    /// The worst value seen: the largest error, or for a lower bound
    /// (`full_rank_away_from_conditions`) the smallest value. NaN when a case gave NaN.
    pub worst: f64,
    /// The configuration of the worst case, when the property failed.
    pub counterexample: Option<Vec<f64>>,
}

/// What a property's values must satisfy.
#[derive(Debug, Clone, Copy)]
enum Bound {
    AtMost(f64),
    AtLeast(f64),
}

/// The running result of one property.
#[derive(Debug)]
struct Tally {
    property: &'static str,
    bound: Bound,
    cases: usize,
    worst: f64,
    worst_q: Vec<f64>,
}

impl Tally {
    fn new(property: &'static str, bound: Bound) -> Tally {
        Tally {
            property,
            bound,
            cases: 0,
            worst: f64::NAN,
            worst_q: Vec::new(),
        }
    }

    fn record(&mut self, q: &[f64], value: f64) {
        self.cases += 1;
        // A NaN is the worst value there is, and stays.
        let worse = self.cases == 1
            || (!self.worst.is_nan()
                && (value.is_nan()
                    || match self.bound {
                        Bound::AtMost(_) => value > self.worst,
                        Bound::AtLeast(_) => value < self.worst,
                    }));
        if worse {
            self.worst = value;
            self.worst_q = q.to_vec();
        }
    }

    fn outcome(self) -> Outcome {
        let passed = self.cases == 0
            || match self.bound {
                Bound::AtMost(tol) => self.worst <= tol,
                Bound::AtLeast(tol) => self.worst >= tol,
            };
        Outcome {
            property: self.property,
            cases: self.cases,
            passed,
            worst: if self.cases == 0 { 0.0 } else { self.worst },
            counterexample: (!passed).then_some(self.worst_q),
        }
    }
}

/// Runs every property that applies to `subject` on about `cases` configurations each (drawn
/// from `seed`). Properties without a case to check (an arm without derived conditions, without
/// an IK plan) are left out.
pub fn check(subject: &dyn Subject, cases: usize, seed: u64) -> Vec<Outcome> {
    let chain = subject.chain();
    let mut rng = XorShift::new(seed);
    let singular = singular_configurations(subject, cases, &mut rng);
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(3 * cases);
    for _ in 0..cases {
        configs.push(uniform(chain, &mut rng));
        configs.push(at_limits(chain, &mut rng));
    }
    for q in &singular {
        configs.push(q.iter().map(|x| x + rng.uniform(-1e-3, 1e-3)).collect());
    }
    let mut out = kinematics(subject, &configs);
    out.extend(predicates(subject, &configs, &singular));
    out.extend(ik_round_trip(
        subject,
        &configs[..configs.len().min(2 * cases)],
    ));
    out
}

/// The largest absolute difference of two sequences (NaN if either holds one).
fn max_diff<'a>(a: impl IntoIterator<Item = &'a f64>, b: impl IntoIterator<Item = &'a f64>) -> f64 {
    a.into_iter().zip(b).fold(0.0, |worst: f64, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() || worst.is_nan() {
            f64::NAN
        } else {
            worst.max(d)
        }
    })
}

/// The chain's Jacobian as columns.
fn chain_columns(chain: &DynChain, q: &[f64]) -> Option<Vec<[f64; 6]>> {
    let j = chain.jacobian(q).ok()?;
    Some(
        (0..q.len())
            .map(|c| core::array::from_fn(|r| j[(r, c)]))
            .collect(),
    )
}

fn columns_diff(a: &[[f64; 6]], b: &[[f64; 6]]) -> f64 {
    if a.len() != b.len() {
        return f64::NAN;
    }
    max_diff(a.iter().flatten(), b.iter().flatten())
}

/// The generic chain against its references, and the generated code against the chain.
fn kinematics(subject: &dyn Subject, configs: &[Vec<f64>]) -> Vec<Outcome> {
    let chain = subject.chain();
    let (base, tool) = (matrix_to_pose(chain.base()), matrix_to_pose(chain.tool()));
    let rows = subject.dh_rows();
    // The independent product, in any scalar: the table's D-H rows, or the joints' definition.
    fn reference<T: generated_kin::Scalar>(
        chain: &DynChain,
        rows: Option<&DhRows>,
        (base, tool): (&Pose<f64>, &Pose<f64>),
        q: &[T],
    ) -> Option<Pose<T>> {
        match rows {
            Some(r) => dh_product(r.convention, &r.links, &r.base, &r.tool, q),
            None => joint_product(chain.joints(), base, tool, q),
        }
    }
    let product_name = match rows {
        Some(_) => "fk_equals_dh_product",
        None => "fk_equals_joint_product",
    };
    let mut orthonormal = Tally::new("fk_rotation_orthonormal", Bound::AtMost(1e-12));
    let mut product = Tally::new(product_name, Bound::AtMost(1e-12));
    let mut central = Tally::new("jacobian_equals_central_differences", Bound::AtMost(1e-6));
    let mut duals = Tally::new("jacobian_equals_dual_numbers", Bound::AtMost(1e-12));
    let mut both = Tally::new("fk_jacobian_equals_fk_and_jacobian", Bound::AtMost(1e-12));
    let mut generated = Tally::new("generated_equals_generic_chain", Bound::AtMost(1e-12));
    for q in configs {
        let (Ok(pose), Some(columns)) = (chain.fk(q), chain_columns(chain, q)) else {
            orthonormal.record(q, f64::NAN);
            continue;
        };
        orthonormal.record(q, orthonormality_error(&pose.rotation));
        let want = reference(chain, rows, (&base, &tool), q).map(|p| p.to_row_major());
        product.record(
            q,
            want.map_or(f64::NAN, |w| max_diff(&pose.to_row_major(), &w)),
        );
        let numeric = central_columns(|q| chain.fk(q).unwrap_or_else(|_| nan_pose()), q, 1e-6);
        central.record(q, columns_diff(&columns, &numeric));
        let exact = dual_columns(
            |q| reference(chain, rows, (&base, &tool), q).unwrap_or_else(nan_pose),
            q,
        );
        duals.record(q, columns_diff(&columns, &exact));
        let err = match chain.fk_jacobian(q) {
            Ok((p, j)) => max_diff(&p.to_row_major(), &pose.to_row_major()).max(max_diff(
                j.iter(),
                chain.jacobian(q).ok().iter().flat_map(|m| m.iter()),
            )),
            Err(_) => f64::NAN,
        };
        both.record(q, err);
        if let Some((p, j)) = subject.generated(q) {
            // The generated Jacobian is row-major, the columns joint by joint.
            let rows: Vec<f64> = (0..6)
                .flat_map(|r| columns.iter().map(move |c| c[r]))
                .collect();
            let err = max_diff(&p.to_row_major(), &pose.to_row_major()).max(max_diff(&j, &rows));
            generated.record(q, err);
        }
    }
    let mut out: Vec<Outcome> = [orthonormal, product, central, duals, both]
        .into_iter()
        .map(Tally::outcome)
        .collect();
    if generated.cases > 0 {
        out.push(generated.outcome());
    }
    out
}

/// The singular values of the chain's Jacobian at `q`, smallest first; `None` if refused.
fn singular_values(chain: &DynChain, q: &[f64]) -> Option<(f64, DMatrix<f64>)> {
    let j = chain.jacobian(q).ok()?;
    let m = DMatrix::from_iterator(6, q.len(), j.iter().copied());
    Some((m.clone().svd(false, false).singular_values.min(), m))
}

/// The class distances at `q` from the subject's factors.
fn report(subject: &dyn Subject, info: &SingularityInfo, q: &[f64]) -> Option<SingularityReport> {
    let (n, f) = (q.len(), info.factors.len());
    let (mut values, mut gradients) = (vec![0.0; f], vec![0.0; f * n]);
    subject.factors(q, &mut values, &mut gradients).then(|| {
        SingularityReport::from_gradients(
            info,
            |i| Some((*values.get(i)?, gradients.get(i * n..(i + 1) * n)?)),
            subject.det_jjt(q).unwrap_or(f64::NAN),
        )
    })
}

/// The derived predicates against the SVD and the LU determinant of the chain's Jacobian.
fn predicates(subject: &dyn Subject, configs: &[Vec<f64>], singular: &[Vec<f64>]) -> Vec<Outcome> {
    let chain = subject.chain();
    let mut out = Vec::new();
    let mut det = Tally::new("det_jjt_equals_numeric_determinant", Bound::AtMost(1e-9));
    for q in configs {
        let Some(derived) = subject.det_jjt(q) else {
            continue;
        };
        let want = singular_values(chain, q).map(|(_, j)| {
            if q.len() >= 6 {
                (&j * j.transpose()).determinant()
            } else {
                (j.transpose() * &j).determinant()
            }
        });
        // Relative, with an absolute floor for configurations where both are ~0.
        det.record(
            q,
            want.map_or(f64::NAN, |w| (derived - w).abs() / (w.abs() + 1e-4)),
        );
    }
    if det.cases > 0 {
        out.push(det.outcome());
    }
    let Some(info) = subject
        .singularity_info()
        .filter(|i| !i.conditions.is_empty())
    else {
        return out;
    };
    let mut rank = Tally::new("conditions_lose_rank", Bound::AtMost(1e-9));
    let mut zero = Tally::new("class_distance_zero_on_conditions", Bound::AtMost(1e-9));
    for q in singular {
        rank.record(q, singular_values(chain, q).map_or(f64::NAN, |(s, _)| s));
        let distance = report(subject, info, q)
            .map(|r| r.distance.into_iter().fold(f64::INFINITY, f64::min))
            .unwrap_or(f64::NAN);
        zero.record(q, distance);
    }
    let mut full = Tally::new("full_rank_away_from_conditions", Bound::AtLeast(1e-6));
    // The suite's premise (`suite::full_rank_away_from_conditions`): every class farther than
    // 0.1, since several close conditions multiply their effect on sigma_min.
    for q in configs {
        let Some(r) = report(subject, info, q) else {
            full.record(q, f64::NAN);
            continue;
        };
        if r.near(0.1).next().is_none() {
            full.record(q, singular_values(chain, q).map_or(f64::NAN, |(s, _)| s));
        }
    }
    out.extend([rank.outcome(), zero.outcome(), full.outcome()]);
    out
}

/// The closed-form IK round trip: every exact solution of `fk(q)` reaches it, and one of them
/// is `q` (modulo `2 pi`), at configurations at least [`crate::suite::IK_SIGMA_MIN`] from
/// singular.
fn ik_round_trip(subject: &dyn Subject, configs: &[Vec<f64>]) -> Vec<Outcome> {
    let chain = subject.chain();
    let mut reach = Tally::new("ik_solutions_reach_the_pose", Bound::AtMost(1e-9));
    let mut recover = Tally::new("ik_recovers_the_configuration", Bound::AtMost(1e-6));
    for q in configs {
        let Ok(target) = chain.fk(q) else {
            continue;
        };
        // Near a singularity the plans snap to it and the solutions are a continuum.
        if singular_values(chain, q).is_none_or(|(s, _)| s < crate::suite::IK_SIGMA_MIN) {
            continue;
        }
        let solutions = match subject.ik(&target, q) {
            None => return Vec::new(),
            Some(Ok(s)) => s,
            Some(Err(_)) => {
                reach.record(q, f64::NAN);
                continue;
            }
        };
        let err = solutions.iter().fold(0.0f64, |worst, s| {
            let (dp, dr) = chain
                .fk(&s.q)
                .map_or((f64::NAN, f64::NAN), |p| pose_residuals(&target, &p));
            worst.max(dp).max(dr)
        });
        reach.record(q, if solutions.is_empty() { f64::NAN } else { err });
        let nearest = solutions
            .iter()
            .map(|s| s.distance)
            .fold(f64::INFINITY, f64::min);
        recover.record(q, nearest);
    }
    [reach, recover]
        .into_iter()
        .filter(|t| t.cases > 0)
        .map(Tally::outcome)
        .collect()
}

/// A configuration uniformly within the limits.
fn uniform(chain: &DynChain, rng: &mut XorShift) -> Vec<f64> {
    (0..chain.dof())
        .map(|i| {
            let (lo, hi) = range(chain, i);
            rng.uniform(lo, hi)
        })
        .collect()
}

/// A configuration with every limited joint at one of its bounds (the others uniform).
fn at_limits(chain: &DynChain, rng: &mut XorShift) -> Vec<f64> {
    (0..chain.dof())
        .map(|i| match chain.limits()[i] {
            Some(l) if rng.next_f64() < 0.5 => l.lower,
            Some(l) => l.upper,
            None => {
                let (lo, hi) = range(chain, i);
                rng.uniform(lo, hi)
            }
        })
        .collect()
}

/// Joint `i`'s sampling range.
fn range(chain: &DynChain, i: usize) -> (f64, f64) {
    match (chain.limits()[i], chain.joints()[i].kind) {
        (Some(l), _) => (l.lower, l.upper),
        (None, JointKind::Revolute) => (-core::f64::consts::PI, core::f64::consts::PI),
        (None, JointKind::Prismatic) => (-0.5, 0.5),
    }
}

/// Up to `cases` configurations on the derived singular set: each condition in turn driven to
/// zero from a uniform start (starts that do not converge are dropped).
fn singular_configurations(
    subject: &dyn Subject,
    cases: usize,
    rng: &mut XorShift,
) -> Vec<Vec<f64>> {
    let Some(info) = subject
        .singularity_info()
        .filter(|i| !i.conditions.is_empty())
    else {
        return Vec::new();
    };
    let chain = subject.chain();
    (0..cases)
        .filter_map(|k| {
            let condition = &info.conditions[k % info.conditions.len()];
            let start = uniform(chain, rng);
            solve_condition(subject, info, condition.factors, start)
        })
        .collect()
}

/// Gauss-Newton with minimum-norm steps onto `factors = 0`, from `q`.
fn solve_condition(
    subject: &dyn Subject,
    info: &SingularityInfo,
    factors: &[usize],
    mut q: Vec<f64>,
) -> Option<Vec<f64>> {
    let (n, f) = (q.len(), info.factors.len());
    let (mut values, mut gradients) = (vec![0.0; f], vec![0.0; f * n]);
    for _ in 0..100 {
        if !subject.factors(&q, &mut values, &mut gradients) {
            return None;
        }
        let residual: Vec<f64> = factors.iter().map(|&i| values[i]).collect();
        let bounds = factors.iter().map(|&i| info.factors[i].bound);
        if residual
            .iter()
            .zip(bounds)
            .all(|(r, b)| r.abs() <= 1e-14 * b.max(1.0))
        {
            return Some(q);
        }
        let jac = DMatrix::from_fn(factors.len(), n, |r, c| gradients[factors[r] * n + c]);
        let step = jac
            .svd(true, true)
            .solve(&DVector::from_vec(residual), 1e-12)
            .ok()?;
        for (x, d) in q.iter_mut().zip(step.iter()) {
            *x -= d;
        }
        if q.iter().any(|x| !x.is_finite()) {
            return None;
        }
    }
    None
}
