//! `dhkin fk` and `dhkin jacobian`: one configuration (`--deg`, `--rad`) or a stream of them
//! (`--input`), on a bundled arm or a table file.

use std::io::{self, Write};

use generated_kin::Pose;

use crate::arms::{self, Model};
use crate::batch;
use crate::cli::{EvalArgs, JointSource};
use crate::error::Error;
use crate::output::{self, Format};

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
    let model = arms::load(args.arm.arm, args.arm.table.as_deref())?;
    let mut eval = Evaluator {
        model: model.as_ref(),
        quantity,
        scratch: Vec::new(),
    };
    if let Some((flag, q)) = single(&args.joints, model.as_ref())? {
        let format = if args.json {
            Format::Json
        } else {
            Format::Text
        };
        return eval.write(out, format, &q).map_err(|e| e.context(flag));
    }
    let input = batch_input(&args.joints)?;
    let format = if args.json { Format::Json } else { Format::Csv };
    batch::for_each_line(input, |q| eval.write(out, format, q))?;
    Ok(())
}

/// The configuration given by `--deg` or `--rad`, in radians (prismatic joints of `model`:
/// metres, as given), with its flag; `None` for `--input`.
pub fn single(
    joints: &JointSource,
    model: &dyn Model,
) -> Result<Option<(&'static str, Vec<f64>)>, Error> {
    let (flag, list, degrees) = match (&joints.deg, &joints.rad) {
        (Some(deg), _) => ("--deg", deg, true),
        (None, Some(rad)) => ("--rad", rad, false),
        (None, None) => return Ok(None),
    };
    let mut q = batch::parse_list(flag, list)?;
    if degrees {
        for (i, v) in q.iter_mut().enumerate() {
            if !model.prismatic(i) {
                *v = v.to_radians();
            }
        }
    }
    Ok(Some((flag, q)))
}

/// The opened `--input` of `joints`.
pub fn batch_input(joints: &JointSource) -> Result<batch::Input, Error> {
    match &joints.input {
        Some(path) => batch::open(path),
        None => Err(Error::input(
            "give joint values: --deg, --rad or --input FILE",
        )),
    }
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
