//! `dhkin fk` and `dhkin jacobian`: one configuration (`--deg`, `--rad`) or a stream of them
//! (`--input`), on a bundled arm or a table file.

use std::io::{self, Write};

use clap::Args;

use generated_kin::Pose;

use crate::arms::Model;
use crate::error::Error;
use crate::output::{self, Format};
use crate::source::{ArmSource, JointSource};

/// The long help of the command: formats and exit status.
pub const FK_FORMATS: &str = "\
Output:
  --deg/--rad: position, rotation rows and x-y-z Euler angles (R = Rx(a) Ry(b) Rz(c)), as text.
  --input: one line per configuration, 12 comma-separated numbers in full precision:
           R row-major, then p (metres).
  --json:  one object per configuration and line: position [3], rotation [3][3], euler_xyz [3].

Exit status: 0 on success, 2 for bad input (a bad line stops the run after the output of the
lines before it; stderr names the line), 1 for I/O errors.";

/// The long help of the command: formats and exit status.
pub const JACOBIAN_FORMATS: &str = "\
Output:
  --deg/--rad: the 6 rows, as text.
  --input: one line per configuration, 6N comma-separated numbers in full precision, row-major.
  --json:  one object per configuration and line: rows [6][N].

Exit status: 0 on success, 2 for bad input (a bad line stops the run after the output of the
lines before it; stderr names the line), 1 for I/O errors.";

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

/// What to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The base-to-tool pose.
    Fk,
    /// The geometric Jacobian.
    Jacobian,
}

/// Runs `fk` or `jacobian` with `args`, writing to `out`.
pub fn run(quantity: Quantity, args: &EvalArgs, out: &mut impl Write) -> Result<(), Error> {
    let model = args.arm.model()?;
    let mut eval = Evaluator {
        model: model.as_ref(),
        quantity,
        scratch: Vec::new(),
    };
    args.joints
        .for_each(model.as_ref(), args.json, |format, q| {
            eval.write(out, format, q)
        })
}

/// Computes and writes one result at a time, reusing its buffer.
struct Evaluator<'a> {
    model: &'a dyn Model,
    quantity: Quantity,
    /// The Jacobian's entries, row-major.
    scratch: Vec<f64>,
}

impl Evaluator<'_> {
    /// Computes the result at `q`, then writes it (nothing is written for a bad `q`).
    fn write(&mut self, out: &mut impl Write, format: Format, q: &[f64]) -> Result<(), Error> {
        let pose = match self.quantity {
            Quantity::Fk => Some(self.model.fk(q)?),
            Quantity::Jacobian => {
                self.scratch.clear();
                self.model.jacobian_into(q, &mut self.scratch)?;
                None
            }
        };
        self.print(out, format, q, pose.as_ref())
            .map_err(Error::stdout)
    }

    /// Writes the pose, if given, else the Jacobian in `scratch`.
    fn print(
        &self,
        out: &mut impl Write,
        format: Format,
        q: &[f64],
        pose: Option<&Pose<f64>>,
    ) -> io::Result<()> {
        if format == Format::Text {
            let prismatic = (0..q.len()).any(|i| self.model.prismatic(i));
            output::heading(out, self.model.name(), q, prismatic)?;
        }
        match pose {
            Some(pose) => output::fk(out, format, pose),
            None => output::jacobian(out, format, &self.scratch, self.model.dof()),
        }
    }
}
