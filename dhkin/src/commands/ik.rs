//! `dhkin ik`: inverse kinematics of a bundled arm or a table file for one pose (`--pose`) or a path of them
//! (`--input`, each line seeded by the previous solution).
//!
//! A pose is 6 numbers (`x,y,z,a,b,c`: metres and x-y-z Euler radians, `R = Rx(a) Ry(b) Rz(c)`)
//! or 12 (`x,y,z,r00,..,r22`: the rotation row-major). A line that is neither, or whose
//! rotation is not one, is bad input (exit 2); a pose the solver cannot reach is a result
//! (`ok = false` with the closest candidate), and the run ends with exit status 3.

use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, ValueEnum};
use generated_kin::closed_form::{self, IkSolutions};
use generated_kin::ik::{
    AnalyticIk, Cost, IkError, IkSolution, LmOptions, NumericOptions, SearchOptions, Tolerance,
    solve_lm, solve_numeric, validate_target,
};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{ArmChain, Chain, JointKind, Kinematics, Pose};
use serde_json::json;

use crate::arms::ArmName;
use crate::batch;
use crate::error::Error;
use crate::plan::{self, ArmPlan};
use crate::source::{Arm, ArmSource, Description};

/// The long help of the command: formats and exit status.
pub const IK_FORMATS: &str = "\
Poses (--pose, and each line of --input), comma-separated, decided by the count:
   6 numbers: x,y,z,a,b,c        position (metres) and x-y-z Euler angles (radians),
                                 R = Rx(a) Ry(b) Rz(c) (as `fk` prints them);
  12 numbers: x,y,z,r00,..,r22   position, then the rotation matrix row-major (orthonormal with
                                 det +1 within 1e-6; projected onto the nearest rotation).
  The pose is world_T_tool, base and tool transforms included, as `fk` returns it (`fk --json`
  gives position and euler_xyz; note that `fk --input` lines put R first, then p).

Arm: --arm NAME (the generated code) or --table FILE (any table, up to 12 joints, on the generic
numeric chain).

--method analytic: the closed-form plan that the compiler's exact structure detection finds for
the arm (`dhkin derive` prints it), interpreted, for every bundled arm and every table that has
one (an arm without one is bad input, with the reason). A 6-joint arm: the branch nearest the
previous configuration. A 7-joint arm: --free VALUE fixes the plan's free joint (the redundancy
parameter, radians, taken modulo 2 pi into its limits) and solves the six others; without
--free, Algorithm 1 (the closed form searched over theta3, minimising the motion from the
previous configuration) for arms of the JACO2's structure; another 7-joint arm needs --free.
--all (analytic only): every branch, not only one (see Output). A 7-joint arm without --free
gives every branch at the free joint's value that Algorithm 1 chose.

Seed: --seed-deg (one value per joint, degrees), else the JACO2's home configuration
(283.24,162.71,0,43.58,265.23,257.52,288.14 deg), for other arms the middle of each joint's
limits (0 without limits). With --input the poses form a path: each line starts from the
previous line's solution (after a failed line: the last solution found, or the seed).

Output, one line per pose:
  text:   `ok` or `fail`, then key=value fields: q (radians, full precision, comma-separated;
          for `fail` the closest candidate found, or `none`), position_error_m,
          orientation_error_rad, solver, iterations, branch (analytic only), solve_us and, for
          `fail`, error=<message> (the rest of the line).
  --json: one object a line: ok (bool), q (array, radians; the closest candidate when not ok,
          null if none), position_error_m, orientation_error_rad (of q; null without q), error
          (message; only when not ok), solver (\"analytic\", \"numeric\" or \"lm\": which one
          produced q), iterations (theta3 samples for analytic, iterations for numeric/lm,
          summed over the fallback), restarts, branch (\"shoulder+ elbow- wrist+\" or null),
          solve_us (wall time of the solve, microseconds).

  --all:  text: a line `ok solutions=K` (`fail solutions=0 error=<message>` when no branch
          reaches the pose), then one line per solution, indented by two spaces: q=<radians>
          branch=shoulder+,elbow-,wrist+ exact=true position_error_m=.. orientation_error_rad=..
          --json: one object a line: ok (bool: some branch reaches the pose), solutions
          ([{q, branch, exact, position_error_m, orientation_error_rad}]: the branches the plan
          solved exactly, within the joint limits, nearest the previous configuration first;
          empty, with ok false, for a pose out of reach), error (null, or why not ok).
          The next pose starts from the first solution.
  Residuals are recomputed from q by the arm's forward kinematics (the generated code for
  --arm, the generic chain for --table); ok needs both within 1e-9.
Exit status: 0 when every pose was solved, 3 when some pose was not (every line is still
written: look for `fail` / \"ok\":false), 2 for bad input (a pose line that is not 6 or 12
finite numbers, a rotation that is not one, a wrong --seed-deg, --method analytic for an arm
without a closed-form plan, a missing, extra or non-finite --free, --all or --free with --method
numeric; a bad line stops the run after the output of the lines
before it; stderr names the line), 1 for I/O errors.";

/// How `ik` solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IkMethod {
    /// The closed-form plan of the arm's structure (7 joints: at `--free`, or Algorithm 1's
    /// search over the plan's free joint).
    Analytic,
    /// Algorithm 2 from the seed, then Levenberg-Marquardt with random restarts (every arm).
    Numeric,
}

/// Where the target poses come from.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct PoseSource {
    /// One pose: `x,y,z,a,b,c` (metres, x-y-z Euler radians) or `x,y,z,r00,..,r22`.
    #[arg(long, value_name = "x,y,z,..", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Batch input (`-`: standard input): one pose a line, in either format; blank lines and
    /// lines starting with `#` are skipped. Each line is seeded by the previous solution.
    ///
    /// Whitespace around fields is allowed, Windows (CRLF) line endings too, and the last line
    /// needs no newline. Every field must be a finite number. Streamed: each output line is
    /// written as it is computed; a bad line stops the run with an error naming its number.
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
}

/// Arguments of `ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// The arm: a bundled one (its generated code) or a table file (the generic chain).
    #[command(flatten)]
    pub arm: ArmSource,
    /// The solver.
    #[arg(long, value_enum)]
    pub method: IkMethod,
    #[command(flatten)]
    pub pose: PoseSource,
    /// The starting configuration, degrees, one value per joint (default: see below).
    #[arg(long, value_name = "a,b,c..", allow_hyphen_values = true)]
    pub seed_deg: Option<String>,
    /// JSON output: one object per pose, one a line.
    #[arg(long)]
    pub json: bool,
    /// Every branch (`--method analytic`), not only the one nearest the previous configuration.
    #[arg(long)]
    pub all: bool,
    /// The value of a 7-joint arm's free joint (radians; `--method analytic`): the closed-form
    /// plan at this value instead of Algorithm 1's search.
    #[arg(long, value_name = "VALUE", allow_hyphen_values = true)]
    pub free: Option<f64>,
}
/// The exit status when some pose was not solved (every result line is still written).
pub const EXIT_NOT_SOLVED: u8 = 3;

/// Runs `ik` with `args`, writing to `out`: exit status 0 when every pose was solved,
/// [`EXIT_NOT_SOLVED`] otherwise.
pub fn run(args: &IkArgs, out: &mut impl Write) -> Result<ExitCode, Error> {
    if args.method == IkMethod::Numeric && (args.all || args.free.is_some()) {
        return Err(Error::input(
            "--all and --free apply to --method analytic (the closed-form plan)",
        ));
    }
    if let Some(value) = args.free.filter(|v| !v.is_finite()) {
        return Err(Error::input(format!("--free: `{value}` is not finite")));
    }
    let description = args.arm.description()?;
    match args.arm.resolve()? {
        Arm::Bundled(arm) => run_bundled(arm, &description, args, out),
        Arm::Table(_) | Arm::Urdf(_) => run_table(&description, args, out),
    }
}

/// `ik --arm NAME` for each bundled arm ([`generated_kin::bundled_arms!`]): its generated code,
/// from the JACO2's home configuration for the JACO2 and the middle of the limits otherwise.
macro_rules! ik_bundled {
    ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
        fn run_bundled(
            arm: ArmName,
            description: &Description,
            args: &IkArgs,
            out: &mut impl Write,
        ) -> Result<ExitCode, Error> {
            let seed = if arm == ArmName::Jaco2 { Seed::Jaco2Home } else { Seed::Middle };
            match arm {
                $(ArmName::$arm => {
                    let kin = generated_kin::arms::$arm;
                    let chain = &generated_kin::arms::$arm::CHAIN;
                    match args.method {
                        IkMethod::Numeric => run_with(&Numeric(kin), chain, seed, args, out),
                        IkMethod::Analytic => {
                            let arm = ArmSolve { name: $name, kin, chain, description, seed };
                            search_then!($dof, arm, args, out)
                        }
                    }
                })*
            }
        }
    };
}

/// `--method analytic` on `$arm` (an [`ArmSolve`] with `$dof` joints): with Algorithm 1 for
/// 7 joints when the arm admits it, otherwise the plan alone.
macro_rules! search_then {
    (7, $arm:ident, $args:ident, $out:ident) => {{
        let search = algorithm1($arm.kin.clone(), $arm.description, $arm.chain);
        match &search {
            Ok(s) => run_analytic(&$arm, Ok(s), $args, $out),
            Err(why) => run_analytic(&$arm, Err(why.clone()), $args, $out),
        }
    }};
    ($dof:tt, $arm:ident, $args:ident, $out:ident) => {
        run_analytic(
            &$arm,
            Err(format!("it has {} joints, not 7", $dof)),
            $args,
            $out,
        )
    };
}

generated_kin::bundled_arms!(ik_bundled);

/// `ik --table FILE`: the solvers on the generic chain of the arm.
fn run_table(
    description: &Description,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let (dof, origin) = (description.dof(), &description.origin);
    // Const generics: one monomorphisation per joint count, up to 12.
    macro_rules! each_dof {
        ($($n:tt)*) => {
            match dof {
                $($n => {
                    let chain = description.arm_chain::<$n>()?;
                    let kin = Chain::from_chain(&chain);
                    match args.method {
                        IkMethod::Numeric => {
                            run_with(&Numeric(kin), &chain, Seed::Middle, args, out)
                        }
                        IkMethod::Analytic => {
                            let arm = ArmSolve {
                                name: chain.name,
                                kin,
                                chain: &chain,
                                description,
                                seed: Seed::Middle,
                            };
                            search_then!($n, arm, args, out)
                        }
                    }
                })*
                _ => Err(Error::input(format!(
                    "{origin}: `dhkin ik --table` takes arms of 1 to 12 joints; this one has \
                     {dof} (in Rust code, `Chain<N>` takes any N)"
                ))),
            }
        };
    }
    each_dof!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// What `--method analytic` needs of an arm: its kinematics (to verify), its runtime chain,
/// its description (for the structure) and the default seed.
struct ArmSolve<'a, K, const N: usize> {
    /// As messages name it (the `--arm` name, or the table's).
    name: &'a str,
    kin: K,
    chain: &'a ArmChain<N>,
    description: &'a Description,
    seed: Seed,
}

/// `--method analytic`: the closed-form plan of the arm (at `--free` for 7 joints), or,
/// for 7 joints without `--free`, Algorithm 1 (`search`; its error says why it does not apply).
fn run_analytic<K: Kinematics<N>, const N: usize>(
    arm: &ArmSolve<'_, K, N>,
    search: Result<&dyn Solver<N>, String>,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let name = arm.name;
    let plan = plan::of(arm.description, arm.chain);
    if N == 7 && args.free.is_none() {
        let search = search.map_err(|why| match &plan {
            Ok(p) => Error::input(format!(
                "--method analytic does not apply to {name} without --free: Algorithm 1 (the \
                 search over the free joint) does not apply ({why}); give the value of its \
                 free joint, joint {}, with --free VALUE (radians) to solve its closed-form plan",
                p.free_joint().map_or(0, |j| j + 1)
            )),
            Err(reason) => no_plan(name, reason),
        })?;
        if !args.all {
            return run_with(search, arm.chain, arm.seed, args, out);
        }
        let plan = plan.map_err(|reason| no_plan(name, &reason))?;
        let solver = Branches {
            plan,
            kin: &arm.kin,
            free: Free::Searched(search),
        };
        return run_all(&solver, arm.chain, arm.seed, args, out);
    }
    let plan = plan.map_err(|reason| no_plan(name, &reason))?;
    let free = match (plan.free_joint(), args.free) {
        (Some(j), Some(v)) => {
            if closed_form::angle_in_limits(v, arm.chain.joints[j].limits, None).is_none() {
                return Err(Error::input(format!(
                    "--free: {v} rad has no representative modulo 2 pi within the limits of \
                     joint {} of {name}",
                    j + 1
                )));
            }
            Free::Given(v)
        }
        (None, None) => Free::None,
        (None, Some(_)) => {
            return Err(Error::input(format!(
                "--free: {name} has no free joint (its plan solves all {N} joints)"
            )));
        }
        (Some(j), None) => {
            // Only for arms of more than 7 joints, which have no plan; said anyway.
            return Err(Error::input(format!(
                "--method analytic for {name} needs --free VALUE, the value of joint {}",
                j + 1
            )));
        }
    };
    let solver = Branches {
        plan,
        kin: &arm.kin,
        free,
    };
    if args.all {
        run_all(&solver, arm.chain, arm.seed, args, out)
    } else {
        run_with(&solver, arm.chain, arm.seed, args, out)
    }
}

/// Algorithm 1 on a 7-joint arm (the search over its plan's free joint), or why it does not
/// apply: no plan, or only an idealised one (which the search does not polish).
fn algorithm1<K: Kinematics<7>>(
    kin: K,
    description: &Description,
    chain: &ArmChain<7>,
) -> Result<Analytic<K>, String> {
    match plan::of(description, chain)? {
        ArmPlan::Exact(plan) => {
            AnalyticIk::with_plan(kin, plan)
                .map(Analytic)
                .map_err(|e| match e {
                    IkError::UnsupportedArm { reason } => reason.to_owned(),
                    other => other.to_string(),
                })
        }
        ArmPlan::Near { .. } => Err(
            "the arm's plan is that of its idealisation, which the search does not polish"
                .to_owned(),
        ),
    }
}

/// Why `--method analytic` does not apply to an arm without a closed-form plan.
fn no_plan(name: &str, reason: &str) -> Error {
    Error::input(format!(
        "--method analytic does not apply to {name}: it has no closed-form plan: {reason}. \
         Use --method numeric"
    ))
}

/// The start of the path without `--seed-deg`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seed {
    /// The JACO2's home configuration.
    Jaco2Home,
    /// The middle of each joint's limits (0 for a joint without).
    Middle,
}

impl Seed {
    fn config<const N: usize>(self, chain: &ArmChain<N>) -> [f64; N] {
        match self {
            Seed::Jaco2Home if N == 7 => {
                let home = generated_kin::arms::jaco2_home();
                std::array::from_fn(|i| home[i])
            }
            _ => chain
                .limits()
                .map(|l| l.map_or(0.0, |l| 0.5 * (l.lower + l.upper))),
        }
    }
}

/// What one solve gives, as reported.
struct Outcome<const N: usize> {
    /// Whether `candidate` is a solution (within the tolerance, within the limits).
    ok: bool,
    /// The solution, or the closest candidate when not ok (if any).
    candidate: Option<IkSolution<N>>,
    /// Why not, when not ok.
    error: Option<String>,
    /// The branch of an analytic candidate (`shoulder+ elbow- wrist+`).
    branch: Option<String>,
    /// Which solver produced `candidate`: `analytic`, `numeric` or `lm`.
    solver: &'static str,
    /// Work done: theta3 samples (analytic), iterations (numeric, summed over the fallback).
    iterations: usize,
    /// Wall time of the whole solve, microseconds.
    solve_us: f64,
}

/// A solver from a previous configuration (the seed, then the previous solution).
trait Solver<const N: usize> {
    fn solve(&self, target: &Pose<f64>, previous: &[f64; N]) -> Outcome<N>;
}

/// Algorithm 1 with the default motion cost and search options.
struct Analytic<K>(AnalyticIk<K>);

impl<K: Kinematics<7>> Solver<7> for Analytic<K> {
    fn solve(&self, target: &Pose<f64>, previous: &[f64; 7]) -> Outcome<7> {
        let start = Instant::now();
        let result = self.0.search(
            target,
            Some(previous),
            &Cost::default(),
            &SearchOptions::default(),
        );
        let solve_us = micros(start);
        match result {
            Ok(s) => Outcome {
                ok: true,
                candidate: Some(s),
                error: None,
                branch: s.branch.map(|b| b.to_string()),
                solver: "analytic",
                iterations: s.iterations,
                solve_us,
            },
            Err(e) => Outcome {
                ok: false,
                candidate: e.closest().copied(),
                error: Some(reason(&e)),
                branch: e.closest().and_then(|c| c.branch).map(|b| b.to_string()),
                solver: "analytic",
                iterations: e.closest().map_or(0, |c| c.iterations),
                solve_us,
            },
        }
    }
}

/// Algorithm 2 from the previous configuration; Levenberg-Marquardt with random restarts from
/// the same configuration when it does not converge.
struct Numeric<K>(K);

impl<K: Kinematics<N>, const N: usize> Solver<N> for Numeric<K> {
    fn solve(&self, target: &Pose<f64>, previous: &[f64; N]) -> Outcome<N> {
        let start = Instant::now();
        let first = solve_numeric(&self.0, target, previous, &NumericOptions::default());
        let (n1, closest1) = match first {
            Ok(s) => {
                return Outcome {
                    ok: true,
                    candidate: Some(s),
                    error: None,
                    branch: None,
                    solver: "numeric",
                    iterations: s.iterations,
                    solve_us: micros(start),
                };
            }
            Err(IkError::NotConverged {
                iterations,
                closest,
            }) => (iterations, closest),
            Err(e) => {
                return Outcome {
                    ok: false,
                    candidate: e.closest().copied(),
                    error: Some(reason(&e)),
                    branch: None,
                    solver: "numeric",
                    iterations: 0,
                    solve_us: micros(start),
                };
            }
        };
        let lm_options = LmOptions::default();
        let second = solve_lm(&self.0, target, previous, &lm_options);
        let solve_us = micros(start);
        match second {
            Ok(s) => Outcome {
                ok: true,
                candidate: Some(s),
                error: None,
                branch: None,
                solver: "lm",
                iterations: n1 + s.iterations,
                solve_us,
            },
            Err(e) => {
                let n2 = match &e {
                    IkError::NotConverged { iterations, .. } => *iterations,
                    _ => 0,
                };
                let closest2 = e.closest().copied();
                // The better of the two closest candidates.
                let score = |c: &IkSolution<N>| c.position_error_m + c.orientation_error_rad;
                let (candidate, solver) = match (closest1, closest2) {
                    (Some(a), Some(b)) if score(&a) < score(&b) => (Some(a), "numeric"),
                    (a, None) => (a, "numeric"),
                    (_, b) => (b, "lm"),
                };
                Outcome {
                    ok: false,
                    candidate,
                    error: Some(format!(
                        "not converged: Algorithm 2 after {n1} iterations, then \
                         Levenberg-Marquardt ({} random restarts) after {n2} iterations",
                        lm_options.max_restarts
                    )),
                    branch: None,
                    solver,
                    iterations: n1 + n2,
                    solve_us,
                }
            }
        }
    }
}

fn micros(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e6
}

/// The error's message without the closest candidate (which the output shows as `q`).
fn reason<const N: usize>(e: &IkError<N>) -> String {
    let bare = match e {
        IkError::Unreachable { .. } => IkError::Unreachable { closest: None },
        IkError::NoSolutionInLimits { .. } => IkError::NoSolutionInLimits { closest: None },
        IkError::NotConverged { iterations, .. } => IkError::NotConverged {
            closest: None,
            iterations: *iterations,
        },
        other => other.clone(),
    };
    bare.to_string()
}

/// The closed-form plan as a [`Solver`]: every branch by [`ArmPlan::solve`], verified by the
/// arm's forward kinematics.
struct Branches<'a, K, const N: usize> {
    plan: ArmPlan<N>,
    kin: &'a K,
    free: Free<'a, N>,
}

/// Where a plan's free joint value comes from.
enum Free<'a, const N: usize> {
    /// A 6-joint plan: none.
    None,
    /// `--free VALUE`.
    Given(f64),
    /// The value Algorithm 1 chose for the pose (7 joints without `--free`).
    Searched(&'a dyn Solver<N>),
}

/// One verified branch of a plan.
struct Verified<const N: usize> {
    solution: closed_form::IkSolution<N>,
    position_error_m: f64,
    orientation_error_rad: f64,
}

impl<const N: usize> Verified<N> {
    fn within(&self, tolerance: &Tolerance) -> bool {
        self.position_error_m <= tolerance.position_m
            && self.orientation_error_rad <= tolerance.orientation_rad
    }

    /// As the `ik` module's solution type (one closed-form solve: one iteration).
    fn report(&self) -> IkSolution<N> {
        IkSolution {
            q: self.solution.q,
            position_error_m: self.position_error_m,
            orientation_error_rad: self.orientation_error_rad,
            iterations: 1,
            restarts: 0,
            singular_steps: 0,
            branch: None,
        }
    }
}

impl<K: Kinematics<N>, const N: usize> Branches<'_, K, N> {
    /// Every branch within the limits of `target` (validated: rotation projected), sorted
    /// nearest `previous` first, with residuals by the arm's `fk`; or why none was solved (the
    /// search's outcome when it failed, a solve error).
    fn branches(
        &self,
        target: &Pose<f64>,
        previous: &[f64; N],
    ) -> Result<(IkSolutions<N>, Vec<Verified<N>>), Box<Outcome<N>>> {
        let start = Instant::now();
        let fail = |error: String| {
            Box::new(Outcome {
                ok: false,
                candidate: None,
                error: Some(error),
                branch: None,
                solver: "analytic",
                iterations: 0,
                solve_us: micros(start),
            })
        };
        let target = validate_target::<N>(target).map_err(|e| fail(e.to_string()))?;
        let free = match &self.free {
            Free::None => None,
            Free::Given(v) => Some(*v),
            Free::Searched(search) => {
                let found = search.solve(&target, previous);
                match (&found.candidate, self.plan.free_joint()) {
                    (Some(c), Some(j)) if found.ok => c.q.get(j).copied(),
                    _ => return Err(Box::new(found)),
                }
            }
        };
        let mut solutions = self
            .plan
            .solve(&target, free, Some(previous))
            .map_err(|e| fail(e.to_string()))?;
        solutions.sort_by_distance(previous);
        let verified = solutions
            .iter()
            .map(|s| {
                let (position_error_m, orientation_error_rad) =
                    pose_residuals(&target, &self.kin.fk(&s.q));
                Verified {
                    solution: *s,
                    position_error_m,
                    orientation_error_rad,
                }
            })
            .collect();
        Ok((solutions, verified))
    }
}

impl<K: Kinematics<N>, const N: usize> Solver<N> for Branches<'_, K, N> {
    /// The exact branch nearest `previous` when it reaches the pose; else the nearest
    /// least-squares candidate as a failure.
    fn solve(&self, target: &Pose<f64>, previous: &[f64; N]) -> Outcome<N> {
        let start = Instant::now();
        let (_, verified) = match self.branches(target, previous) {
            Ok(found) => found,
            Err(outcome) => return *outcome,
        };
        let solve_us = micros(start);
        // Sorted: exact ones first, nearest first.
        let Some(best) = verified.first() else {
            return Outcome {
                ok: false,
                candidate: None,
                error: Some("no branch within the joint limits".to_owned()),
                branch: None,
                solver: "analytic",
                iterations: 1,
                solve_us,
            };
        };
        let ok = best.solution.exact && best.within(&Tolerance::default());
        let error = match (best.solution.exact, ok) {
            (_, true) => None,
            (false, _) => Some(
                "the pose is out of reach: no branch within the joint limits reaches it (q: \
                 the nearest least-squares candidate)"
                    .to_owned(),
            ),
            (true, false) => Some(format!(
                "the closed form's solution misses the pose by more than {:e} m or {:e} rad",
                Tolerance::default().position_m,
                Tolerance::default().orientation_rad
            )),
        };
        Outcome {
            ok,
            candidate: Some(best.report()),
            error,
            branch: Some(best.solution.branch.to_string()),
            solver: "analytic",
            iterations: 1,
            solve_us,
        }
    }
}

/// Solves every pose of `args` with `solver`, each from the previous solution.
fn run_with<S: Solver<N> + ?Sized, const N: usize>(
    solver: &S,
    chain: &ArmChain<N>,
    seed: Seed,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    run_poses(chain, seed, args, out, |target, previous, out| {
        let outcome = solver.solve(target, previous);
        write_outcome(out, args.json, &outcome).map_err(Error::stdout)?;
        Ok(match (outcome.ok, &outcome.candidate) {
            (true, Some(s)) => Some(s.q),
            _ => None,
        })
    })
}

/// `--all`: every branch of every pose of `args`, each pose from the first solution of the
/// previous one.
fn run_all<K: Kinematics<N>, const N: usize>(
    solver: &Branches<'_, K, N>,
    chain: &ArmChain<N>,
    seed: Seed,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let tolerance = Tolerance::default();
    run_poses(chain, seed, args, out, |target, previous, out| {
        let (solutions, error) = match solver.branches(target, previous) {
            Ok((_, verified)) => {
                let exact: Vec<Verified<N>> =
                    verified.into_iter().filter(|v| v.solution.exact).collect();
                let error = if exact.iter().any(|v| v.within(&tolerance)) {
                    None
                } else if exact.is_empty() {
                    Some(
                        "the pose is out of reach: no branch within the joint limits reaches it"
                            .to_owned(),
                    )
                } else {
                    Some(format!(
                        "no branch meets {:e} m and {:e} rad",
                        tolerance.position_m, tolerance.orientation_rad
                    ))
                };
                (exact, error)
            }
            Err(outcome) => (Vec::new(), outcome.error.clone()),
        };
        write_all(out, args.json, &solutions, error.as_deref()).map_err(Error::stdout)?;
        Ok(match (&error, solutions.first()) {
            (None, Some(first)) => Some(first.solution.q),
            _ => None,
        })
    })
}

/// Runs `solve(target, previous, out)` on every pose of `args` (`previous`: the seed, then the
/// configuration the last solved pose returned), counting the poses it did not solve.
fn run_poses<const N: usize, W: Write>(
    chain: &ArmChain<N>,
    seed: Seed,
    args: &IkArgs,
    out: &mut W,
    mut solve: impl FnMut(&Pose<f64>, &[f64; N], &mut W) -> Result<Option<[f64; N]>, Error>,
) -> Result<ExitCode, Error> {
    let mut previous = match &args.seed_deg {
        Some(text) => seed_from_degrees(text, chain)?,
        None => seed.config(chain),
    };
    let mut failed = 0u64;
    let mut one = |values: &[f64]| -> Result<(), Error> {
        let target = parse_pose(values)?;
        match solve(&target, &previous, out)? {
            Some(q) => previous = q,
            None => failed += 1,
        }
        Ok(())
    };
    match (&args.pose.pose, &args.pose.input) {
        (Some(text), _) => {
            let values = batch::parse_list("--pose", text)?;
            one(&values).map_err(|e| e.context("--pose"))?;
        }
        (None, Some(path)) => {
            batch::for_each_line(batch::open(path)?, one)?;
        }
        (None, None) => return Err(Error::input("give a pose: --pose or --input FILE")),
    }
    Ok(if failed > 0 {
        ExitCode::from(EXIT_NOT_SOLVED)
    } else {
        ExitCode::SUCCESS
    })
}

/// `--seed-deg`: `N` values in degrees (prismatic joints of `chain`: metres), in radians.
fn seed_from_degrees<const N: usize>(text: &str, chain: &ArmChain<N>) -> Result<[f64; N], Error> {
    let values = batch::parse_list("--seed-deg", text)?;
    let seed: [f64; N] = values.as_slice().try_into().map_err(|_| {
        Error::input(format!(
            "--seed-deg: expected {N} joint values, got {}",
            values.len()
        ))
    })?;
    Ok(std::array::from_fn(|i| match chain.joints[i].kind {
        JointKind::Prismatic => seed[i],
        JointKind::Revolute => seed[i].to_radians(),
    }))
}

/// A pose from 6 numbers (`x,y,z,a,b,c`, x-y-z Euler) or 12 (`x,y,z,r00,..,r22`), checked:
/// the rotation must be one within the library's tolerance.
pub(crate) fn parse_pose(values: &[f64]) -> Result<Pose<f64>, Error> {
    let pose = match *values {
        [x, y, z, a, b, c] => Pose::from_euler_xyz([a, b, c], [x, y, z]),
        [x, y, z, ref r @ ..] if r.len() == 9 => Pose {
            rotation: [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]],
            translation: [x, y, z],
        },
        _ => {
            return Err(Error::input(format!(
                "expected a pose of 6 numbers (x,y,z,a,b,c: metres, x-y-z Euler radians) or 12 \
                 (x,y,z, then the rotation row-major), got {}",
                values.len()
            )));
        }
    };
    // NaN cannot get here (the reader refuses it); a rotation that is not one can.
    validate_target::<1>(&pose).map_err(|e| Error::input(e.to_string()))?;
    Ok(pose)
}

/// Writes one result line.
fn write_outcome<const N: usize>(
    out: &mut impl Write,
    json: bool,
    o: &Outcome<N>,
) -> io::Result<()> {
    let c = o.candidate.as_ref();
    if json {
        let mut value = json!({
            "ok": o.ok,
            "q": c.map(|c| c.q.to_vec()),
            "position_error_m": c.map(|c| c.position_error_m),
            "orientation_error_rad": c.map(|c| c.orientation_error_rad),
            "solver": o.solver,
            "iterations": o.iterations,
            "restarts": c.map_or(0, |c| c.restarts),
            "branch": o.branch,
            "solve_us": o.solve_us,
        });
        if let (Some(error), Some(map)) = (&o.error, value.as_object_mut()) {
            map.insert("error".to_owned(), json!(error));
        }
        serde_json::to_writer(&mut *out, &value)?;
        return out.write_all(b"\n");
    }
    write!(out, "{} q=", if o.ok { "ok" } else { "fail" })?;
    match c {
        Some(c) => {
            write_joints(out, &c.q)?;
            write!(
                out,
                " position_error_m={:e} orientation_error_rad={:e}",
                c.position_error_m, c.orientation_error_rad
            )?;
        }
        None => write!(out, "none")?,
    }
    write!(out, " solver={} iterations={}", o.solver, o.iterations)?;
    if let Some(b) = &o.branch {
        write!(out, " branch={}", b.replace(' ', ","))?;
    }
    write!(out, " solve_us={:.1}", o.solve_us)?;
    if let Some(error) = &o.error {
        write!(out, " error={error}")?;
    }
    out.write_all(b"\n")
}

/// Joint values, comma-separated.
fn write_joints(out: &mut impl Write, q: &[f64]) -> io::Result<()> {
    for (i, q) in q.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{q}")?;
    }
    Ok(())
}

/// Writes one `--all` result: the verified exact branches, and why the pose was not solved.
fn write_all<const N: usize>(
    out: &mut impl Write,
    json: bool,
    solutions: &[Verified<N>],
    error: Option<&str>,
) -> io::Result<()> {
    if json {
        let list: Vec<serde_json::Value> = solutions
            .iter()
            .map(|v| {
                json!({
                    "q": v.solution.q.to_vec(),
                    "branch": v.solution.branch.to_string(),
                    "exact": v.solution.exact,
                    "position_error_m": v.position_error_m,
                    "orientation_error_rad": v.orientation_error_rad,
                })
            })
            .collect();
        let value = json!({ "ok": error.is_none(), "solutions": list, "error": error });
        serde_json::to_writer(&mut *out, &value)?;
        return out.write_all(b"\n");
    }
    let status = if error.is_none() { "ok" } else { "fail" };
    write!(out, "{status} solutions={}", solutions.len())?;
    if let Some(error) = error {
        write!(out, " error={error}")?;
    }
    out.write_all(b"\n")?;
    for v in solutions {
        out.write_all(b"  q=")?;
        write_joints(out, &v.solution.q)?;
        writeln!(
            out,
            " branch={} exact={} position_error_m={:e} orientation_error_rad={:e}",
            v.solution.branch.to_string().replace(' ', ","),
            v.solution.exact,
            v.position_error_m,
            v.orientation_error_rad
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated_kin::arms::{Jaco2, Panda, Puma560};

    #[test]
    fn poses_of_both_formats_agree() {
        let e = Pose::from_euler_xyz([0.3, -0.2, 1.1], [0.1, 0.2, 0.3]);
        let mut twelve = vec![0.1, 0.2, 0.3];
        twelve.extend(e.rotation.iter().flatten());
        let a = parse_pose(&[0.1, 0.2, 0.3, 0.3, -0.2, 1.1]).map(|p| p.to_row_major());
        let b = parse_pose(&twelve).map(|p| p.to_row_major());
        assert!(a.is_ok() && a.ok() == b.ok());
    }

    #[test]
    fn bad_poses_are_input_errors() {
        let message = |v: &[f64]| {
            parse_pose(v)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(message(&[1.0; 7]).contains("got 7"));
        let mut skew = vec![0.0; 12];
        skew[3] = 1.0;
        skew[7] = 1.0;
        skew[11] = 2.0;
        assert!(
            message(&skew).contains("not orthonormal"),
            "{}",
            message(&skew)
        );
    }

    #[test]
    fn default_seeds() {
        let home = Seed::Jaco2Home.config(&Jaco2::CHAIN);
        assert!((home[0] - 283.24f64.to_radians()).abs() < 1e-15);
        let panda = Seed::Middle.config(&Panda::CHAIN);
        assert!((panda[3] - 0.5 * (-3.0718 - 0.0698)).abs() < 1e-12);
        assert!(matches!(
            seed_from_degrees("1,2,3", &Puma560::CHAIN),
            Err(Error::Input(_))
        ));
    }
}
