//! The benchmark of any generated arm against its generic chain and its `k` chain, in one call
//! ([`compare`]), and the pieces it is made of (the JACO2's own benches use them too:
//! `benches/kinematics.rs` is [`bench_kinematics`], `benches/ik.rs` draws its poses with
//! [`crate::ik_cases::cases_of`]).
//!
//! Every piece checks before it times: [`crate::check_agreement`] (poses and Jacobians),
//! [`check_predicates`] (`det(J J^T)` of all three, the singularity report against the SVD) and
//! [`check_ik`] (the closed-form round trip, and every solution a numeric baseline claims).

use std::hint::black_box;
use std::time::{Duration, SystemTime};

use criterion::{Criterion, SamplingMode, Throughput};
use generated_kin::closed_form::{Plan, PoeArm};
use generated_kin::ik::{LmOptions, Tolerance, solve_lm};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{ArmChain, Chain, GeneratedArm, Jacobian, Kinematics, Singularities};
use k::InverseKinematicsSolver;
use k::nalgebra as kna;
use nalgebra::{DMatrix, SMatrix};

use crate::ik_cases::{Case, cases_of};
use crate::{
    KChain, N_INPUTS, benchmarking, check_agreement, criterion_home, inputs, labelled_ratio_table,
    pose_to_iso,
};

/// The functions of every group: the arm's generated code first (the reference of the ratios),
/// then the baselines.
pub const FUNCTIONS: [&str; 3] = ["generated", "generic_chain", "k_crate"];

/// The groups [`bench_kinematics`] registers (after the prefix).
pub const KINEMATICS_GROUPS: [&str; 3] = ["fk", "jacobian", "fk_jacobian"];

/// The groups [`bench_predicates`] registers (after the prefix).
pub const PREDICATE_GROUPS: [&str; 2] = ["det_jjt", "singularity"];

/// The group [`bench_ik`] registers (after the prefix).
pub const IK_GROUP: &str = "ik";

/// Relative tolerance of the `det(J J^T)` agreement (plus [`DET_ABS_TOL`]): the determinant of
/// a Gram matrix loses digits to cancellation near singular configurations.
pub const DET_REL_TOL: f64 = 1e-9;

/// Absolute part of the `det(J J^T)` tolerance.
pub const DET_ABS_TOL: f64 = 1e-13;

/// The smallest singular value of the Jacobian, generic chain against `k` chain: both SVDs of
/// Jacobians that agree to [`crate::JAC_TOL`].
pub const SIGMA_TOL: f64 = 1e-9;

/// The generic chain and the `k` chain of one table.
#[derive(Debug)]
pub struct Baselines<const M: usize> {
    /// [`Chain::from_chain`] of the arm.
    pub chain: Chain<M>,
    /// [`KChain::from_chain`] of the arm.
    pub k: KChain,
}

impl<const M: usize> Baselines<M> {
    /// Both baselines of `arm`.
    pub fn of(arm: &ArmChain<M>) -> Baselines<M> {
        Baselines {
            chain: Chain::from_chain(arm),
            k: KChain::from_chain(arm),
        }
    }
}

/// Times `f` on every input, one loop over all of them an iteration.
macro_rules! each {
    ($b:expr, $inputs:expr, |$x:ident| $body:expr) => {
        $b.iter(|| {
            for $x in black_box($inputs) {
                black_box($body);
            }
        })
    };
}

// ---------------------------------------------------------------------------------------------
// Forward kinematics and the Jacobian
// ---------------------------------------------------------------------------------------------

/// The groups `{prefix}fk`, `{prefix}jacobian` and `{prefix}fk_jacobian`, each with the
/// [`FUNCTIONS`] on `qs`: the generated `A`, the generic `chain`, the `k` chain `kc` (its
/// cheapest way to each: `update_transforms` for the pose, `k::jacobian` for the Jacobian, and
/// for both `k::jacobian`, which fills the transform cache, then the tool node's cached pose).
/// Check them first ([`check_agreement`]).
pub fn bench_kinematics<A: GeneratedArm<M>, const M: usize>(
    c: &mut Criterion,
    prefix: &str,
    qs: &[[f64; M]],
    chain: &Chain<M>,
    kc: &KChain,
) {
    let mut g = c.benchmark_group(format!("{prefix}fk"));
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| each!(b, qs, |q| A::fk_in(q)));
    g.bench_function("generic_chain", |b| each!(b, qs, |q| chain.fk(q)));
    g.bench_function("k_crate", |b| {
        each!(b, qs, |q| {
            kc.chain.set_joint_positions_unchecked(q);
            kc.chain.update_transforms().last().copied()
        })
    });
    g.finish();

    let mut g = c.benchmark_group(format!("{prefix}jacobian"));
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| each!(b, qs, |q| A::jacobian_in(q)));
    g.bench_function("generic_chain", |b| each!(b, qs, |q| chain.jacobian(q)));
    // k::jacobian calls update_transforms (and end_transform) itself.
    g.bench_function("k_crate", |b| {
        each!(b, qs, |q| {
            kc.chain.set_joint_positions_unchecked(q);
            k::jacobian(&kc.chain)
        })
    });
    g.finish();

    let mut g = c.benchmark_group(format!("{prefix}fk_jacobian"));
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| each!(b, qs, |q| A::fk_jacobian_in(q)));
    g.bench_function("generic_chain", |b| each!(b, qs, |q| chain.fk_jacobian(q)));
    g.bench_function("k_crate", |b| {
        each!(b, qs, |q| {
            kc.chain.set_joint_positions_unchecked(q);
            (k::jacobian(&kc.chain), kc.tool.world_transform())
        })
    });
    g.finish();
}

// ---------------------------------------------------------------------------------------------
// The singularity predicates
// ---------------------------------------------------------------------------------------------

/// `det(J J^T)` (`det(J^T J)` below six joints) of a Jacobian by nalgebra's LU: what a user of
/// the generic chain computes (on the stack from six joints on; below, the `M x M` Gram matrix
/// is a heap matrix, as nalgebra's determinant of a generic size needs).
pub fn gram_det<const M: usize>(j: &Jacobian<f64, M>) -> f64 {
    if M >= 6 {
        let m = SMatrix::<f64, 6, M>::from_fn(|r, c| j[r][c]);
        (m * m.transpose()).determinant()
    } else {
        let m = DMatrix::from_fn(6, M, |r, c| j[r][c]);
        (m.transpose() * m).determinant()
    }
}

/// The smallest singular value of a Jacobian by nalgebra's SVD (the textbook singularity
/// measure; a heap matrix, as nalgebra's SVD of a generic size needs).
pub fn sigma_min<const M: usize>(j: &Jacobian<f64, M>) -> f64 {
    DMatrix::from_fn(6, M, |r, c| j[r][c])
        .singular_values()
        .min()
}

/// [`gram_det`] of a `k` Jacobian, in the `k` crate's nalgebra.
fn k_gram_det(j: &kna::DMatrix<f64>) -> f64 {
    if j.ncols() >= 6 {
        (j * j.transpose()).determinant()
    } else {
        (j.transpose() * j).determinant()
    }
}

/// [`sigma_min`] of a `k` Jacobian, in the `k` crate's nalgebra.
fn k_sigma_min(j: &kna::DMatrix<f64>) -> f64 {
    j.singular_values().min()
}

/// The largest disagreements found by [`check_predicates`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PredicateAgreement {
    /// Inputs checked.
    pub inputs: usize,
    /// Largest `|det - generated det| / (|generated det| + DET_ABS_TOL / DET_REL_TOL)`, generic
    /// chain.
    pub det_chain: f64,
    /// The same, `k` chain.
    pub det_k: f64,
    /// Largest `|sigma_min|` difference, generic chain against `k` chain.
    pub sigma: f64,
    /// Inputs near a derived condition (class distance below 1e-3), where full rank is not
    /// asked.
    pub near_conditions: usize,
}

impl std::fmt::Display for PredicateAgreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} inputs: max relative |det_jjt diff| generic_chain {:.1e}, k_crate {:.1e} (tol \
             {DET_REL_TOL:.0e}); max |sigma_min diff| generic_chain vs k_crate {:.1e} (tol \
             {SIGMA_TOL:.0e}); full rank wherever no condition is within 1e-3 ({} inputs near \
             one)",
            self.inputs, self.det_chain, self.det_k, self.sigma, self.near_conditions
        )
    }
}

/// Checks, on every input, that the generated `det(J J^T)` equals [`gram_det`] of the generic
/// chain's and of the `k` chain's Jacobians (to [`DET_REL_TOL`] relative plus [`DET_ABS_TOL`]),
/// that the singularity report's `det(J J^T)` is the same, that both SVDs give the same
/// `sigma_min` ([`SIGMA_TOL`]), and that the Jacobian has full rank wherever the report puts no
/// derived condition within 1e-3 (`verify::suite::full_rank_away_from_conditions`). `Err`
/// names the arm, the property, the input and the configuration.
pub fn check_predicates<A, const M: usize>(
    qs: &[[f64; M]],
    chain: &Chain<M>,
    kc: &KChain,
) -> Result<PredicateAgreement, String>
where
    A: GeneratedArm<M> + Singularities<M> + Default,
{
    let arm = A::default();
    let name = A::CHAIN.name;
    let mut factors = vec![0.0; arm.singularity_info().factors.len()];
    let mut a = PredicateAgreement {
        inputs: qs.len(),
        ..PredicateAgreement::default()
    };
    for (i, q) in qs.iter().enumerate() {
        let fail = |what: String| Err(format!("{name}: {what} at input {i}, q = {q:?}"));
        let det = A::det_jjt_in::<f64>(q);
        let scale = det.abs() + DET_ABS_TOL / DET_REL_TOL;
        let k_j = {
            kc.chain.set_joint_positions_unchecked(q);
            k::jacobian(&kc.chain)
        };
        let report = arm.singularity_report(q, &mut factors);
        for (what, other) in [
            ("generic_chain det_jjt", gram_det(&chain.jacobian(q))),
            ("k_crate det_jjt", k_gram_det(&k_j)),
            ("singularity_report det_jjt", report.det_jjt),
        ] {
            let d = (other - det).abs() / scale;
            if d.is_nan() || d > DET_REL_TOL {
                return fail(format!(
                    "{what} {other:e} differs from generated det_jjt {det:e} by {d:.3e} \
                     relative (tol {DET_REL_TOL:.0e})"
                ));
            }
            match what {
                "generic_chain det_jjt" => a.det_chain = a.det_chain.max(d),
                "k_crate det_jjt" => a.det_k = a.det_k.max(d),
                _ => {}
            }
        }
        let (s_chain, s_k) = (sigma_min(&chain.jacobian(q)), k_sigma_min(&k_j));
        let d = (s_chain - s_k).abs();
        if d.is_nan() || d > SIGMA_TOL {
            return fail(format!(
                "sigma_min: generic_chain {s_chain:e}, k_crate {s_k:e} (tol {SIGMA_TOL:.0e})"
            ));
        }
        a.sigma = a.sigma.max(d);
        if report.near(1e-3).next().is_some() {
            a.near_conditions += 1;
        }
        verify::suite::full_rank_away_from_conditions(&arm, q)
            .map_err(|e| format!("{name}: {e} (input {i})"))?;
    }
    Ok(a)
}

/// The groups `{prefix}det_jjt` and `{prefix}singularity` on `qs`. `det_jjt`: the generated
/// `det(J J^T)` from the derived predicates, against the generic chain's and the `k` chain's
/// Jacobian followed by [`gram_det`]. `singularity`: the generated
/// [`Singularities::singularity_report`] (every factor with its gradient in dual numbers, the
/// class distances and `det(J J^T)`), against each baseline's Jacobian followed by nalgebra's
/// SVD ([`sigma_min`], the textbook way to tell how near singular). Check them first
/// ([`check_predicates`]).
pub fn bench_predicates<A, const M: usize>(
    c: &mut Criterion,
    prefix: &str,
    qs: &[[f64; M]],
    chain: &Chain<M>,
    kc: &KChain,
) where
    A: GeneratedArm<M> + Singularities<M> + Default,
{
    let arm = A::default();
    let mut g = c.benchmark_group(format!("{prefix}det_jjt"));
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| each!(b, qs, |q| A::det_jjt_in::<f64>(q)));
    g.bench_function("generic_chain", |b| {
        each!(b, qs, |q| gram_det(&chain.jacobian(q)))
    });
    g.bench_function("k_crate", |b| {
        each!(b, qs, |q| {
            kc.chain.set_joint_positions_unchecked(q);
            k_gram_det(&k::jacobian(&kc.chain))
        })
    });
    g.finish();

    // The factor values are written into a buffer allocated once, outside the timing.
    let mut factors = vec![0.0; arm.singularity_info().factors.len()];
    let mut g = c.benchmark_group(format!("{prefix}singularity"));
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| {
        each!(b, qs, |q| arm.singularity_report(q, &mut factors))
    });
    g.bench_function("generic_chain", |b| {
        each!(b, qs, |q| sigma_min(&chain.jacobian(q)))
    });
    g.bench_function("k_crate", |b| {
        each!(b, qs, |q| {
            kc.chain.set_joint_positions_unchecked(q);
            k_sigma_min(&k::jacobian(&kc.chain))
        })
    });
    g.finish();
}

// ---------------------------------------------------------------------------------------------
// The closed-form IK
// ---------------------------------------------------------------------------------------------

/// The `k` crate's Jacobian IK as the IK baseline runs it: full steps (multiplier 1, Newton's
/// iteration, its fastest near a solution), the tolerance of the generic chain's
/// Levenberg-Marquardt ([`Tolerance::default`], 1e-9 m and rad), at most 100 steps.
pub fn k_ik_solver() -> k::JacobianIkSolver<f64> {
    let t = Tolerance::default();
    k::JacobianIkSolver::new(t.position_m, t.orientation_rad, 1.0, 100)
}

/// The closed-form IK benchmark of one arm: its plan (the shape of its emitted `ik`,
/// [`GeneratedArm::IK_SHAPE`], on its table: the data differ from the emitted `IK_PLAN`'s,
/// built from the exact geometry, by rounding only, and the solve is the same code) and the
/// poses.
#[derive(Debug)]
pub struct IkInputs<const M: usize> {
    /// The plan.
    pub plan: Plan<M>,
    /// The poses: `fk` of random in-limit configurations, with a start 0.01 rad per joint away
    /// ([`cases_of`]).
    pub cases: Vec<Case<M>>,
    /// The targets as the `k` crate takes them.
    pub k_targets: Vec<kna::Isometry3<f64>>,
}

impl<const M: usize> IkInputs<M> {
    /// The plan and `n` poses of `A`; `None` for an arm without an emitted `ik`.
    pub fn of<A: GeneratedArm<M> + Default>(n: usize) -> Option<IkInputs<M>> {
        let plan = Plan::new(PoeArm::from_chain(&A::CHAIN).ok()?, A::IK_SHAPE?).ok()?;
        let cases = cases_of(&A::default(), n);
        let k_targets = cases.iter().map(|c| pose_to_iso(&c.target)).collect();
        Some(IkInputs {
            plan,
            cases,
            k_targets,
        })
    }

    /// The value of the plan's free joint for `case` (its own configuration's), if any.
    fn free(&self, case: &Case<M>) -> Option<f64> {
        self.plan.free_joint().map(|j| case.q[j])
    }
}

/// What [`check_ik`] found.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IkAgreement {
    /// Poses checked.
    pub poses: usize,
    /// Closed-form solutions per pose (every branch within the limits).
    pub solutions_per_pose: f64,
    /// Poses the generic chain's Levenberg-Marquardt solved.
    pub lm_solved: usize,
    /// Poses the `k` crate's solver solved.
    pub k_solved: usize,
    /// The largest residual (metres or radians, by the generated `fk`) of a numeric solution.
    pub worst_numeric_residual: f64,
}

impl std::fmt::Display for IkAgreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} poses: closed form {:.2} solutions per pose, every exact one reaching the pose \
             and one of them the configuration (verify's ik_round_trip); solved from the start \
             0.01 rad away: generic_chain (Levenberg-Marquardt) {}, k_crate {}, every solution \
             within {:.1e} by the generated fk",
            self.poses,
            self.solutions_per_pose,
            self.lm_solved,
            self.k_solved,
            self.worst_numeric_residual
        )
    }
}

/// Checks the closed-form IK and the numeric baselines on every pose: every exact closed-form
/// solution reaches the pose and one of them is the pose's configuration
/// (`verify::suite::ik_round_trip`), and every solution the generic chain's
/// Levenberg-Marquardt or the `k` crate's solver returns from the start 0.01 rad away reaches
/// the pose by the generated `fk` within twice [`Tolerance::default`] (a numeric solver may
/// fail to converge: counted, not an error). `Err` names the arm, the property and the pose's
/// configuration.
pub fn check_ik<A: GeneratedArm<M> + Default, const M: usize>(
    ik: &IkInputs<M>,
    chain: &Chain<M>,
    kc: &KChain,
) -> Result<IkAgreement, String> {
    let arm = A::default();
    let name = A::CHAIN.name;
    let tol = Tolerance::default();
    let limit = 2.0 * tol.position_m.max(tol.orientation_rad);
    let solver = k_ik_solver();
    let mut a = IkAgreement {
        poses: ik.cases.len(),
        ..IkAgreement::default()
    };
    let mut solutions = 0usize;
    for (i, (case, k_target)) in ik.cases.iter().zip(&ik.k_targets).enumerate() {
        verify::suite::ik_round_trip(&arm, Some(&ik.plan), &case.q)
            .map_err(|e| format!("{name}: {e} (pose {i})"))?;
        solutions += ik
            .plan
            .solve(&case.target, ik.free(case), None)
            .map_or(0, |s| s.len());
        let mut reaches = |solver_name: &str, q: &[f64; M]| {
            let (dp, dr) = pose_residuals(&case.target, &A::fk_in(q));
            let r = dp.max(dr);
            a.worst_numeric_residual = a.worst_numeric_residual.max(r);
            if r <= limit {
                Ok(())
            } else {
                Err(format!(
                    "{name}: the {solver_name} IK's solution {q:?} misses the pose by {dp:e} m, \
                     {dr:e} rad (tol {limit:.0e}) at pose {i}, q = {:?}",
                    case.q
                ))
            }
        };
        if let Ok(s) = solve_lm(chain, &case.target, &case.previous, &LmOptions::default()) {
            reaches("generic_chain", &s.q)?;
            a.lm_solved += 1;
        }
        kc.chain.set_joint_positions_unchecked(&case.previous);
        if solver.solve(&kc.chain, k_target).is_ok() {
            let positions = kc.chain.joint_positions();
            let q: [f64; M] = std::array::from_fn(|j| positions.get(j).copied().unwrap_or(0.0));
            reaches("k_crate", &q)?;
            a.k_solved += 1;
        }
    }
    a.solutions_per_pose = solutions as f64 / ik.cases.len().max(1) as f64;
    Ok(a)
}

/// The group `{prefix}ik` over the poses of `ik`, ns per pose: `generated` is every branch of
/// the closed-form plan (`Plan::solve`, the solve the emitted `ik` runs; a 7R arm's free joint
/// at the pose's own value), `generic_chain` the generic chain's Levenberg-Marquardt
/// ([`solve_lm`], one solution) and `k_crate` the `k` crate's solver ([`k_ik_solver`]), both
/// from the start 0.01 rad per joint away. Flat sampling, 10 samples (an iteration is
/// milliseconds). Check them first ([`check_ik`]).
pub fn bench_ik<const M: usize>(
    c: &mut Criterion,
    prefix: &str,
    ik: &IkInputs<M>,
    chain: &Chain<M>,
    kc: &KChain,
) {
    let solver = k_ik_solver();
    let options = LmOptions::default();
    let mut g = c.benchmark_group(format!("{prefix}{IK_GROUP}"));
    g.throughput(Throughput::Elements(ik.cases.len() as u64));
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.bench_function("generated", |b| {
        each!(b, &ik.cases, |case| ik
            .plan
            .solve(&case.target, ik.free(case), None)
            .ok())
    });
    g.bench_function("generic_chain", |b| {
        each!(b, &ik.cases, |case| solve_lm(
            chain,
            &case.target,
            &case.previous,
            &options
        )
        .ok())
    });
    g.bench_function("k_crate", |b| {
        each!(b, ik.cases.iter().zip(&ik.k_targets), |pair| {
            let (case, target) = pair;
            kc.chain.set_joint_positions_unchecked(&case.previous);
            solver.solve(&kc.chain, target).is_ok()
        })
    });
    g.finish();
}

// ---------------------------------------------------------------------------------------------
// All of it
// ---------------------------------------------------------------------------------------------

/// Stops the run: a baseline disagrees with the generated code (`e` says where).
fn refuse<T>(e: String) -> T {
    panic!("refusing to time a wrong baseline: {e}")
}

/// Benchmarks the generated arm `A` against its generic chain and its `k` chain, on the same
/// inputs, in a user's criterion bench: `fk`, `jacobian`, `fk_jacobian` ([`bench_kinematics`]),
/// the predicates `det(J J^T)` and the singularity report ([`bench_predicates`]) on
/// [`N_INPUTS`] configurations uniform in `[-pi, pi]`, and, where the arm has an emitted `ik`
/// (a closed-form plan), its all-branch solve against numeric IK on the baselines
/// ([`bench_ik`]) on [`N_INPUTS`] poses of in-limit configurations. Groups are named
/// `<Arm>_fk`, `<Arm>_jacobian`, ... (`<Arm>` the table's name; `cargo bench -- <Arm>_fk` runs
/// one), functions [`FUNCTIONS`].
///
/// Before anything is timed, [`check_agreement`], [`check_predicates`] and [`check_ik`] run
/// on those inputs; a disagreement panics with the property, the input and the configuration,
/// so no figure of a wrong baseline is printed. They also run under `cargo test --benches`.
/// After the groups, when criterion measured (not `--list` or `--test`), the ratio table of
/// this run is printed, in the format of the JACO2's `cargo bench -p benches --bench
/// kinematics`.
///
/// The generic chain and the `k` chain are built from `A::CHAIN`
/// ([`GeneratedArm::CHAIN`]).
///
/// ```no_run
/// use benches::criterion::{Criterion, criterion_group, criterion_main};
///
/// generated_kin::arm! {
///     arm Planar3 {
///         convention: standard,
///         joints: {
///             j1: revolute { alpha: 0, a: 0.4, d: 0, theta: q },
///             j2: revolute { alpha: 0, a: 0.3, d: 0, theta: q },
///             j3: revolute { alpha: 0, a: 0.1, d: 0, theta: q },
///         },
///     }
/// }
///
/// fn compare(c: &mut Criterion) {
///     benches::compare::<Planar3, 3>(c);
/// }
///
/// criterion_group!(arm, compare);
/// criterion_main!(arm);
/// ```
///
/// # Panics
/// When the generated code and a baseline disagree (above).
pub fn compare<A, const M: usize>(c: &mut Criterion)
where
    A: GeneratedArm<M> + Singularities<M> + Default,
{
    // Estimates older than this are from another run and are not used for the ratios.
    let since = SystemTime::now() - Duration::from_secs(1);
    let name = A::CHAIN.name;
    let qs = inputs::<M>(N_INPUTS);
    let base = Baselines::of(&A::CHAIN);
    let (chain, kc) = (&base.chain, &base.k);
    let kinematics = check_agreement::<A, M>(&qs, chain, kc).unwrap_or_else(refuse);
    eprintln!("{name}: kinematics agree: {kinematics}");
    let predicates = check_predicates::<A, M>(&qs, chain, kc).unwrap_or_else(refuse);
    eprintln!("{name}: predicates agree: {predicates}");
    let ik = IkInputs::<M>::of::<A>(N_INPUTS);
    match &ik {
        Some(ik) => {
            let agreement = check_ik::<A, M>(ik, chain, kc).unwrap_or_else(refuse);
            eprintln!(
                "{name}: closed-form IK ({:?}) checked: {agreement}",
                ik.plan.shape()
            );
        }
        None => eprintln!("{name}: no closed-form IK (no emitted `ik`; not benchmarked)"),
    }

    let prefix = format!("{name}_");
    bench_kinematics::<A, M>(c, &prefix, &qs, chain, kc);
    bench_predicates::<A, M>(c, &prefix, &qs, chain, kc);
    if let Some(ik) = &ik {
        bench_ik(c, &prefix, ik, chain, kc);
    }

    if benchmarking() {
        let ids: Vec<(&str, String)> = KINEMATICS_GROUPS
            .iter()
            .chain(&PREDICATE_GROUPS)
            .chain(ik.as_ref().map(|_| &IK_GROUP))
            .map(|g| (*g, format!("{prefix}{g}")))
            .collect();
        let rows: Vec<(&str, &str)> = ids.iter().map(|(g, id)| (*g, id.as_str())).collect();
        println!(
            "\n{name} ({M} joints): the generated code against the generic chain and the k crate"
        );
        println!(
            "{}",
            labelled_ratio_table(&criterion_home(), &rows, &FUNCTIONS, N_INPUTS, since)
        );
        println!(
            "det_jjt: the generated det(J J^T) against each baseline's Jacobian and nalgebra's \
             determinant of J J^T; singularity: the generated singularity_report (factors, \
             class distances, det) against each baseline's Jacobian and nalgebra's SVD; ik \
             (per pose): every closed-form branch against one numeric solution from a start \
             0.01 rad away (generic_chain: Levenberg-Marquardt; k_crate: its Jacobian solver)"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated_kin::arms::{Jaco2, Puma560};

    generated_kin::arm! {
        arm Planar3 {
            convention: standard,
            joints: {
                j1: revolute { alpha: 0, a: 0.4, d: 0, theta: q },
                j2: revolute { alpha: 0, a: 0.3, d: 0, theta: q },
                j3: revolute { alpha: 0, a: 0.1, d: 0, theta: q },
            },
        }
    }

    fn checks_pass<A, const M: usize>(expect_plan: bool)
    where
        A: GeneratedArm<M> + Singularities<M> + Default,
    {
        let qs = inputs::<M>(50);
        let base = Baselines::of(&A::CHAIN);
        let k = check_agreement::<A, M>(&qs, &base.chain, &base.k);
        assert!(k.is_ok(), "{k:?}");
        let p = check_predicates::<A, M>(&qs, &base.chain, &base.k);
        assert!(p.is_ok(), "{p:?}");
        let ik = IkInputs::<M>::of::<A>(20);
        assert_eq!(ik.is_some(), expect_plan, "{}", A::CHAIN.name);
        if let Some(ik) = ik {
            let a = check_ik::<A, M>(&ik, &base.chain, &base.k).unwrap_or_else(|e| panic!("{e}"));
            assert!(a.solutions_per_pose >= 1.0, "{a}");
            // From 0.01 rad away both numeric solvers converge nearly always.
            assert!(a.lm_solved >= 18 && a.k_solved >= 18, "{a}");
        }
    }

    #[test]
    fn every_check_passes_on_arms_with_and_without_a_plan() {
        checks_pass::<Puma560, 6>(true);
        checks_pass::<Jaco2, 7>(true);
        // Three joints: det(J^T J), no plan.
        checks_pass::<Planar3, 3>(false);
    }

    /// A baseline built from a table with one wrong length is refused, naming the property, the
    /// input and the configuration.
    #[test]
    fn a_wrong_baseline_fails_loudly() {
        let qs = inputs::<6>(5);
        let mut wrong = Puma560::TABLE;
        wrong.links[1].a += 1e-3;
        let good = Baselines::of(&Puma560::CHAIN);
        let bad = Baselines::of(&wrong.chain());
        let e = check_agreement::<Puma560, 6>(&qs, &good.chain, &bad.k)
            .err()
            .unwrap_or_default();
        assert!(
            e.starts_with("Puma560 baseline disagrees: k_crate fk differs from generated fk")
                && e.contains("at input 0, q = ["),
            "{e}"
        );
        let e = check_predicates::<Puma560, 6>(&qs, &bad.chain, &good.k)
            .err()
            .unwrap_or_default();
        assert!(
            e.starts_with("Puma560: generic_chain det_jjt") && e.contains("at input 0, q = ["),
            "{e}"
        );
    }

    #[test]
    fn gram_det_below_and_above_six_joints() {
        // Planar3 at q = 0: J^T J of the planar Jacobian (rows v_y and w_z nonzero).
        let j = Planar3::jacobian(&[0.3, -0.4, 0.5]);
        let want = Planar3::det_jjt(&[0.3, -0.4, 0.5]);
        assert!((gram_det(&j) - want).abs() <= 1e-12 * want.abs().max(1.0));
        let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7];
        let want = Jaco2::det_jjt(&q);
        assert!((gram_det(&Jaco2::jacobian(&q)) - want).abs() <= 1e-9 * want.abs());
        assert!(sigma_min(&Jaco2::jacobian(&q)) > 0.0);
    }
}
