//! `dhkin`: the command line of the dhkin kinematics compiler.
//!
//! `dhkin fk|jacobian --arm NAME|--table FILE --deg ..|--rad ..|--input FILE [--json]` and
//! `dhkin emit --arm NAME|--table FILE [--counts]`,
//! `dhkin derive --arm NAME|--table FILE [--json]`,
//! `dhkin singularity --arm NAME|--table FILE --deg ..|--rad ..|--input FILE [--threshold X]
//! [--json]` and
//! `dhkin ik --arm NAME --method analytic|numeric --pose ..|--input FILE [--seed-deg ..]
//! [--all] [--free VALUE] [--json]`,
//! `dhkin reproduce [--out DIR]` (the main job) and
//! `dhkin bench [--input FILE | --ik-input FILE [--free VALUE]] [--reps N] [--json] [--quick]`
//! and `dhkin verify --arm NAME|--table FILE [--cases N] [--against FILE [--against-base L]
//! [--against-tip L]] [--json]`, each command that takes `--table FILE` also taking `--urdf
//! FILE [--base LINK] [--tip LINK] [--snap TOL|off]`; see `dhkin help`.

mod arms;
mod batch;
mod cli;
mod commands;
mod derived;
mod error;
mod figures;
mod output;
mod plan;
mod source;
mod table;

use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::commands::eval::Quantity;
use crate::commands::{bench, derive, emit, eval, ik, reproduce, singularity, verify};
use crate::error::Error;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
    let result = run(&cli.command, &mut out);
    // Flush what was computed before reporting an error, so it is not lost.
    let flushed = out.flush().map_err(Error::stdout);
    match result.and_then(|code| flushed.map(|()| code)) {
        Ok(code) => code,
        // The reader went away (`dhkin ... | head`): nothing to report.
        Err(e) if e.is_broken_pipe() => ExitCode::SUCCESS,
        Err(e) => {
            for line in e.to_string().lines() {
                eprintln!("error: {line}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}

fn run(command: &Command, out: &mut impl Write) -> Result<ExitCode, Error> {
    let done = match command {
        Command::Fk(args) => eval::run(Quantity::Fk, args, out),
        Command::Jacobian(args) => eval::run(Quantity::Jacobian, args, out),
        Command::Emit(args) => emit::run(args, out),
        Command::Derive(args) => derive::run(args, out),
        Command::Singularity(args) => singularity::run(args, out),
        // `ik` chooses its own status (3 when a pose was not solved).
        Command::Ik(args) => return ik::run(args, out),
        Command::Reproduce(args) => reproduce::run(args, out),
        Command::Bench(args) => bench::run(args, out),
        // `verify` exits 1 when a property fails.
        Command::Verify(args) => return verify::run(args, out),
    };
    done.map(|()| ExitCode::SUCCESS)
}
