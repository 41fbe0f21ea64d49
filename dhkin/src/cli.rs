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
