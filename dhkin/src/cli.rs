//! The command line's definition (clap derive). Scripts and benchmarks depend on these names:
//! change them only compatibly.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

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
