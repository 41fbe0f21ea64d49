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
use dh_codegen::DhTable;
use generated_kin::ik::{
    AnalyticIk, Cost, IkError, IkSolution, LmOptions, NumericOptions, SearchOptions, solve_lm,
    solve_numeric, validate_target,
};
use generated_kin::{ArmTable, Chain, JointKind, Kinematics, Pose};
use serde_json::json;

use crate::arms::ArmName;
use crate::batch;
use crate::error::Error;
use crate::source::{Arm, ArmSource};
use crate::table;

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
numeric chain; --method analytic needs a 7-joint table of the JACO2's structure).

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

Exit status: 0 when every pose was solved, 3 when some pose was not (every line is still
written: look for `fail` / \"ok\":false), 2 for bad input (a pose line that is not 6 or 12
finite numbers, a rotation that is not one, a wrong --seed-deg, --method analytic for an arm
the analytic solver does not support; a bad line stops the run after the output of the lines
before it; stderr names the line), 1 for I/O errors.";

/// How `ik` solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IkMethod {
    /// Algorithm 1: the closed form, searched over theta3 (JACO2-type arms).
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
}
/// The exit status when some pose was not solved (every result line is still written).
pub const EXIT_NOT_SOLVED: u8 = 3;

/// Runs `ik` with `args`, writing to `out`: exit status 0 when every pose was solved,
/// [`EXIT_NOT_SOLVED`] otherwise.
pub fn run(args: &IkArgs, out: &mut impl Write) -> Result<ExitCode, Error> {
    match args.arm.resolve()? {
        Arm::Bundled(arm) => run_bundled(arm, args, out),
        Arm::Table(path) => run_table(&table::load(path)?, &path.display().to_string(), args, out),
    }
}

/// `ik --arm NAME` for each bundled arm ([`generated_kin::bundled_arms!`]): its generated code,
/// from the JACO2's home configuration for the JACO2 and the middle of the limits otherwise.
macro_rules! ik_bundled {
    ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
        fn run_bundled(arm: ArmName, args: &IkArgs, out: &mut impl Write) -> Result<ExitCode, Error> {
            let seed = if arm == ArmName::Jaco2 { Seed::Jaco2Home } else { Seed::Middle };
            match arm {
                $(ArmName::$arm => ik_methods!($dof, $arm, $name, seed, args, out),)*
            }
        }
    };
}

/// Both methods on the bundled arm `$arm` with `$dof` joints.
macro_rules! ik_methods {
    ($dof:tt, $arm:ident, $name:literal, $seed:ident, $args:ident, $out:ident) => {{
        let table = &generated_kin::arms::$arm::TABLE;
        match $args.method {
            IkMethod::Analytic => ik_analytic!($dof, $arm, $name, table, $seed, $args, $out),
            IkMethod::Numeric => run_with(
                &Numeric(generated_kin::arms::$arm),
                table,
                $seed,
                $args,
                $out,
            ),
        }
    }};
}

/// Algorithm 1 on the bundled arm `$arm`: it needs 7 joints, an error for any other `$dof`.
macro_rules! ik_analytic {
    (7, $arm:ident, $name:literal, $table:ident, $seed:ident, $args:ident, $out:ident) => {{
        let solver = Analytic(analytic($name, generated_kin::arms::$arm, $table)?);
        run_with(&solver, $table, $seed, $args, $out)
    }};
    ($dof:tt, $arm:ident, $name:literal, $table:ident, $seed:ident, $args:ident, $out:ident) => {
        Err(not_seven_joints($name, $dof))
    };
}

generated_kin::bundled_arms!(ik_bundled);

/// `ik --table FILE`: the solvers on the generic chain of the table (`origin` names it).
fn run_table(
    table: &DhTable,
    origin: &str,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let dof = table.joints.len();
    if args.method == IkMethod::Analytic {
        if dof != 7 {
            return Err(not_seven_joints(&table.name, dof));
        }
        let table = table::to_arm_table::<7>(table, origin)?;
        let solver = Analytic(analytic(table.name, Chain::new(&table), &table)?);
        return run_with(&solver, &table, Seed::Middle, args, out);
    }
    // Const generics: one monomorphisation per joint count, up to 12.
    macro_rules! numeric {
        ($($n:literal)*) => {
            match dof {
                $($n => {
                    let table = table::to_arm_table::<$n>(table, origin)?;
                    run_with(&Numeric(Chain::new(&table)), &table, Seed::Middle, args, out)
                })*
                _ => Err(Error::input(format!(
                    "{origin}: `dhkin ik --table` takes arms of 1 to 12 joints; this one has \
                     {dof} (in Rust code, `Chain<N>` takes any N)"
                ))),
            }
        };
    }
    numeric!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// The analytic solver of a 7-joint arm, or the input error saying why it does not apply.
fn analytic<K: Kinematics<7>>(
    name: &str,
    kin: K,
    table: &ArmTable<7>,
) -> Result<AnalyticIk<K>, Error> {
    AnalyticIk::new(kin, table).map_err(|e| match e {
        IkError::UnsupportedArm { reason } => unsupported(name, reason),
        other => unsupported(name, &other.to_string()),
    })
}

fn unsupported(name: &str, reason: &str) -> Error {
    Error::input(format!(
        "--method analytic does not apply to {name}: {reason}; it needs a JACO2-type arm \
         (7 revolute joints, spherical shoulder, an elbow with an offset, spherical wrist). \
         Use --method numeric"
    ))
}

/// Why `--method analytic` does not apply to an arm of `dof` joints other than 7.
fn not_seven_joints(name: &str, dof: usize) -> Error {
    unsupported(
        name,
        &format!(
            "it has {dof} joints (the solver is for 7-joint arms with theta3 as the redundancy)"
        ),
    )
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
    fn config<const N: usize>(self, table: &ArmTable<N>) -> [f64; N] {
        match self {
            Seed::Jaco2Home if N == 7 => {
                let home = generated_kin::arms::jaco2_home();
                std::array::from_fn(|i| home[i])
            }
            _ => table
                .limits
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
                solver: "analytic",
                iterations: s.iterations,
                solve_us,
            },
            Err(e) => Outcome {
                ok: false,
                candidate: e.closest().copied(),
                error: Some(reason(&e)),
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

/// Solves every pose of `args` with `solver`, each from the previous solution.
fn run_with<S: Solver<N>, const N: usize>(
    solver: &S,
    table: &ArmTable<N>,
    seed: Seed,
    args: &IkArgs,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let mut previous = match &args.seed_deg {
        Some(text) => seed_from_degrees(text, table)?,
        None => seed.config(table),
    };
    let mut failed = 0u64;
    let mut one = |values: &[f64]| -> Result<(), Error> {
        let target = parse_pose(values)?;
        let outcome = solver.solve(&target, &previous);
        match (outcome.ok, &outcome.candidate) {
            (true, Some(s)) => previous = s.q,
            _ => failed += 1,
        }
        write_outcome(out, args.json, &outcome).map_err(Error::stdout)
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

/// `--seed-deg`: `N` values in degrees (prismatic joints of `table`: metres), in radians.
fn seed_from_degrees<const N: usize>(text: &str, table: &ArmTable<N>) -> Result<[f64; N], Error> {
    let values = batch::parse_list("--seed-deg", text)?;
    let seed: [f64; N] = values.as_slice().try_into().map_err(|_| {
        Error::input(format!(
            "--seed-deg: expected {N} joint values, got {}",
            values.len()
        ))
    })?;
    Ok(std::array::from_fn(|i| match table.links[i].kind {
        JointKind::Prismatic => seed[i],
        JointKind::Revolute => seed[i].to_radians(),
    }))
}

/// A pose from 6 numbers (`x,y,z,a,b,c`, x-y-z Euler) or 12 (`x,y,z,r00,..,r22`), checked:
/// the rotation must be one within the library's tolerance.
fn parse_pose(values: &[f64]) -> Result<Pose<f64>, Error> {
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
            "branch": c.and_then(|c| c.branch).map(|b| b.to_string()),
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
            for (i, q) in c.q.iter().enumerate() {
                if i > 0 {
                    out.write_all(b",")?;
                }
                write!(out, "{q}")?;
            }
            write!(
                out,
                " position_error_m={:e} orientation_error_rad={:e}",
                c.position_error_m, c.orientation_error_rad
            )?;
        }
        None => write!(out, "none")?,
    }
    write!(out, " solver={} iterations={}", o.solver, o.iterations)?;
    if let Some(b) = c.and_then(|c| c.branch) {
        write!(out, " branch={}", b.to_string().replace(' ', ","))?;
    }
    write!(out, " solve_us={:.1}", o.solve_us)?;
    if let Some(error) = &o.error {
        write!(out, " error={error}")?;
    }
    out.write_all(b"\n")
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
        let home = Seed::Jaco2Home.config(&Jaco2::TABLE);
        assert!((home[0] - 283.24f64.to_radians()).abs() < 1e-15);
        let panda = Seed::Middle.config(&Panda::TABLE);
        assert!((panda[3] - 0.5 * (-3.0718 - 0.0698)).abs() < 1e-12);
        assert!(matches!(
            seed_from_degrees("1,2,3", &Puma560::TABLE),
            Err(Error::Input(_))
        ));
    }
}
