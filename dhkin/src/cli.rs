//! The command line's top level (clap derive): [`Cli`] and its [`Command`]s. Each command's
//! arguments and help texts live beside it in [`crate::commands`]. Scripts and benchmarks
//! depend on these names: change them only compatibly.

use clap::{Parser, Subcommand};

use crate::commands::bench::BenchArgs;
use crate::commands::derive::{DERIVE_FORMATS, DeriveArgs};
use crate::commands::emit::EmitArgs;
use crate::commands::eval::{EvalArgs, FK_FORMATS, JACOBIAN_FORMATS};
use crate::commands::ik::{IK_FORMATS, IkArgs};
use crate::commands::reproduce::ReproduceArgs;
use crate::commands::singularity::{SINGULARITY_FORMATS, SingularityArgs};
use crate::commands::verify::{VERIFY_FORMATS, VerifyArgs};

/// dhkin: a kinematics compiler for serial robot arms. Forward kinematics and Jacobians of
/// the bundled arms (generated code) or of any D-H table file or URDF chain, and the code
/// generated for them.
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
    /// `--method analytic` is the closed-form plan of the arm's structure (`derive` prints it),
    /// every branch with `--all`, for every bundled arm and table that has one; a 7-joint arm
    /// takes its free joint's value with `--free`, or runs the paper's Algorithm 1 (the closed
    /// form searched over theta3, minimising the motion from the previous configuration) when
    /// it has the JACO2's structure; `--method numeric` is Algorithm 2 (pseudo-inverse iteration) from the seed,
    /// falling back to damped Levenberg-Marquardt with random restarts when it does not
    /// converge, for every bundled arm and any table file (on the generic chain). A solution
    /// meets 1e-9 m and 1e-9 rad.
    #[command(after_long_help = IK_FORMATS)]
    Ik(IkArgs),
    /// The paper's experiments 4.1 (IK along a line) and 4.2 (singularity avoidance): PNG
    /// figures, summary.md and summary.json in the output folder.
    Reproduce(ReproduceArgs),
    /// Time the generated kinematics against the generic chain on the same inputs, in this
    /// process; one JSON object a line with --json (the peers harness reads it). With
    /// --ik-input: the closed-form IK's all-branch solve (metric `ik_all`).
    Bench(BenchArgs),
    /// Property-check an arm's run-time kinematics, predicates and IK: one line a property.
    ///
    /// The generic chain against the D-H product, central differences and dual numbers, the
    /// derived singularity predicates against the SVD, the closed-form IK round trip where the
    /// arm has a plan. Exit status 1 when any property fails.
    #[command(after_long_help = VERIFY_FORMATS)]
    Verify(VerifyArgs),
}
