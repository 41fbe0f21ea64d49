//! The command line's definition (clap derive). Scripts and benchmarks depend on these names:
//! change them only compatibly.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::arms::ArmName;

/// dhkin: a kinematics compiler for serial robot arms. Forward kinematics and Jacobians of
/// the bundled arms (generated code) or of any D-H table file, and the code generated for a
/// table.
///
/// `dhkin <COMMAND> --help` describes each command's input and output formats.
#[derive(Debug, Parser)]
#[command(name = "dhkin", version)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Forward kinematics: the base-to-tool pose (base and tool transforms included).
    #[command(after_long_help = FK_FORMATS)]
    Fk(EvalArgs),
    /// The 6xN geometric Jacobian of the tool origin in base coordinates,
    /// rows [v_x v_y v_z w_x w_y w_z].
    #[command(after_long_help = JACOBIAN_FORMATS)]
    Jacobian(EvalArgs),
    /// Print the Rust code that the `arm!` macro generates for a table, with operation counts.
    Emit(EmitArgs),
    /// Print the singularity analysis derived for a table: minors, factors, conditions.
    ///
    /// Whether the arm has a spherical wrist, the factored minors of the wrist-centre
    /// Jacobian, det(J22), the factors, the factor/minor table and the singular conditions with
    /// their classes.
    #[command(after_long_help = DERIVE_FORMATS)]
    Derive(DeriveArgs),
    /// The singularity report at configurations: factors, det(J J^T), classes near.
    ///
    /// Every factor's value, the minors, det(J22), det(J J^T), the smallest singular value of
    /// J (from an SVD, for comparison), the distance to each class and the classes near.
    #[command(after_long_help = SINGULARITY_FORMATS)]
    Singularity(SingularityArgs),
    /// Inverse kinematics: joint values that reach a tool pose (analytic or numerical).
    ///
    /// `--method analytic` is the paper's Algorithm 1 (the closed form searched over theta3,
    /// minimising the motion from the previous configuration), for arms with the JACO2's
    /// structure; `--method numeric` is Algorithm 2 (pseudo-inverse iteration) from the seed,
    /// falling back to damped Levenberg-Marquardt with random restarts when it does not
    /// converge, for every bundled arm and any table file (on the generic chain). A solution
    /// meets 1e-9 m and 1e-9 rad.
    #[command(after_long_help = IK_FORMATS)]
    Ik(IkArgs),
    /// The paper's experiments 4.1 (IK along a line) and 4.2 (singularity avoidance): PNG
    /// figures, summary.md and summary.json in the output folder.
    Reproduce(crate::reproduce::ReproduceArgs),
    /// Time the generated kinematics against the generic chain on the same inputs, in this
    /// process; one JSON object a line with --json (the peers harness reads it).
    Bench(crate::bench::BenchArgs),
}

const FK_FORMATS: &str = "\
Output:
  --deg/--rad: position, rotation rows and x-y-z Euler angles (R = Rx(a) Ry(b) Rz(c)), as text.
  --input: one line per configuration, 12 comma-separated numbers in full precision:
           R row-major, then p (metres).
  --json:  one object per configuration and line: position [3], rotation [3][3], euler_xyz [3].

Exit status: 0 on success, 2 for bad input (a bad line stops the run after the output of the
lines before it; stderr names the line), 1 for I/O errors.";

const JACOBIAN_FORMATS: &str = "\
Output:
  --deg/--rad: the 6 rows, as text.
  --input: one line per configuration, 6N comma-separated numbers in full precision, row-major.
  --json:  one object per configuration and line: rows [6][N].

Exit status: 0 on success, 2 for bad input (a bad line stops the run after the output of the
lines before it; stderr names the line), 1 for I/O errors.";

const IK_FORMATS: &str = "\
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

const DERIVE_FORMATS: &str = "\
The derivation runs at run time, as the `arm!` macro runs it at compile time, for a bundled
arm's table or any table file. Joints and columns are numbered from 1; frames from 0 (the base).

Output:
  text:   whether the arm has a spherical wrist (the wrist-centre frame and the frame the blocks
          are expressed in), the lengths' values, the factored minors M1.. of J11 (those that
          vanish identically, and why), det(J11 J11^T) as the sum of their squares, det(J22),
          the maximal minors W1.. of Jw (det(J J^T) = det(Jw Jw^T) = their sum of squares), the
          factors F1.., the factor/minor table, the position conditions (J11 loses rank) and the
          singular conditions with their classes (boundary, internal, wrist). Without a
          spherical wrist: only det(J J^T), emitted as straight-line code, with its cost.
  --json: one object: arm, dof, spherical_wrist, wrist_centre_frame, frame (null without a
          wrist), factors [{name, text, joints, constant, bound}], minors and full_minors
          [{name, columns, text, identically_zero, reason}], det_j22, det_jjt (its form and
          operation counts), conditions [{factors (texts), class}], position_conditions
          [{factors}], lengths {name: value}.

Exit status: 0 on success, 2 for a bad table, 1 for I/O errors.";

const SINGULARITY_FORMATS: &str = "\
With --table FILE (the generic chain, no derived predicates) only det_jjt and sigma_min are
computed: factors and minors are empty and no class is reported.

Output:
  --deg/--rad: the report, as text: det(J J^T), sigma_min, det(J22), the minors of J11, every
           factor's value (and |f|/bound, as the distances use it), the distance to each class
           and the classes within the threshold.
  --input: one line per configuration, comma-separated, full precision:
           det_jjt, sigma_min, det_j22, the minors M1.. of J11, the factors F1.. (in the order
           of `dhkin derive`), distance_boundary, distance_internal, distance_wrist (`inf` for a
           class the arm has no condition of), then the classes within the threshold, nearest
           first, separated by `;` (an empty last field when none).
           Without derived predicates (--table, or an arm without a spherical wrist):
           det_jjt, sigma_min only.
  --json:  one object per configuration and line: det_jjt, sigma_min, det_j22 (null without a
           spherical wrist), minors [..], factors {text: value}, distance {class: value or
           null}, classes [names within the threshold, nearest first], threshold.

det_jjt is det(J J^T) (det(J^T J) for fewer than six joints): the manipulability squared.
sigma_min is the smallest singular value of the 6xN Jacobian (nalgebra's SVD).
A class's distance is, over its conditions, the smallest of the largest normalised factor
|f| / bound of the condition: 0 is exactly singular.

Exit status: 0 on success, 2 for bad input (a bad line stops the run after the output of the
lines before it; stderr names the line), 1 for I/O errors.";

/// Which arm: a bundled one or a table file.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct ArmSource {
    /// A bundled arm (fk/jacobian: its generated code).
    #[arg(long, value_name = "NAME", value_enum)]
    pub arm: Option<ArmName>,
    /// A D-H table file (fk/jacobian: run on the generic numeric chain).
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
}

/// Where the joint values come from.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct JointSource {
    /// One configuration in degrees, comma-separated (prismatic joints: metres).
    #[arg(long, value_name = "a,b,c..", allow_hyphen_values = true)]
    pub deg: Option<String>,
    /// One configuration in radians, comma-separated (prismatic joints: metres).
    #[arg(long, value_name = "a,b,c..", allow_hyphen_values = true)]
    pub rad: Option<String>,
    /// Batch input (`-`: standard input): one configuration a line, comma-separated radians;
    /// blank lines and lines starting with `#` are skipped.
    ///
    /// Whitespace around fields is allowed, Windows (CRLF) line endings too, and the last line
    /// needs no newline. Every field must be a finite number. Streamed: each output line is
    /// written as it is computed; a bad line stops the run with an error naming its number.
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
}

/// Arguments of `fk` and `jacobian`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    #[command(flatten)]
    pub joints: JointSource,
    /// JSON output: one object per configuration, one a line.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `emit`.
#[derive(Debug, Args)]
pub struct EmitArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    /// Print only the table of operation counts.
    #[arg(long)]
    pub counts: bool,
}

/// Arguments of `derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    /// JSON output: one object.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `singularity`.
#[derive(Debug, Args)]
pub struct SingularityArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    #[command(flatten)]
    pub joints: JointSource,
    /// Report a class when its distance is below X.
    #[arg(
        long,
        value_name = "X",
        default_value_t = generated_kin::singularity::DEFAULT_CLASS_THRESHOLD
    )]
    pub threshold: f64,
    /// JSON output: one object per configuration, one a line.
    #[arg(long)]
    pub json: bool,
}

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
