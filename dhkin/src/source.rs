//! Where a command's arm and joint values come from (`--arm NAME | --table FILE`, `--deg | --rad
//! | --input FILE`): the shared argument groups and their one resolution.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use clap::Args;
use dh_codegen::joints::JointChain;
use dh_codegen::{Compiled, DhTable};
use generated_kin::{ArmChain, DynChain};
use verify::checks::DhRows;

use crate::arms::{ArmName, Model};
use crate::batch;
use crate::derived::DerivedTable;
use crate::error::Error;
use crate::output::Format;
use crate::table;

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

/// The arm that `--arm NAME | --table FILE` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arm<'a> {
    /// A bundled arm: its generated code.
    Bundled(ArmName),
    /// A table file: the generic chain (or the table's derivation).
    Table(&'a Path),
}

impl ArmSource {
    /// Which arm was given: the one place that reads `--arm` and `--table` (clap makes them
    /// exclusive and one of them required; the error covers a caller that built the
    /// arguments itself).
    pub fn resolve(&self) -> Result<Arm<'_>, Error> {
        match (self.arm, &self.table) {
            (Some(arm), _) => Ok(Arm::Bundled(arm)),
            (None, Some(path)) => Ok(Arm::Table(path)),
            (None, None) => Err(Error::input("give an arm: --arm NAME or --table FILE")),
        }
    }

    /// The arm's generated code, or the generic chain of the table file.
    pub fn model(&self) -> Result<Box<dyn Model>, Error> {
        Ok(match self.resolve()? {
            Arm::Bundled(arm) => arm.model(),
            Arm::Table(_) => Box::new(self.description()?.dyn_chain()?),
        })
    }

    /// The arm's generated code, or the table file's generic chain with its singularity
    /// analysis derived at run time (as `arm!` would derive it): for the commands that report
    /// the predicates.
    pub fn derived_model(&self) -> Result<Box<dyn Model>, Error> {
        Ok(match self.resolve()? {
            Arm::Bundled(arm) => arm.model(),
            Arm::Table(_) => Box::new(DerivedTable::new(&self.description()?)?),
        })
    }

    /// The arm's description (a bundled arm's table text, or the file), parsed and lowered,
    /// with its origin (a path) for messages and headers.
    pub fn description(&self) -> Result<Description, Error> {
        let (origin, text): (String, Cow<'static, str>) = match self.resolve()? {
            Arm::Bundled(arm) => (arm.table_path().to_owned(), Cow::Borrowed(arm.table_text())),
            Arm::Table(path) => (path.display().to_string(), Cow::Owned(table::read(path)?)),
        };
        let table = table::parse(&origin, &text)?;
        Ok(Description::of_table(origin, table))
    }
}

/// An arm's description as every command takes it: the general joint chain of its source
/// (what the compiler derives, analyses and emits, and the run-time chain runs) and, when the
/// source is a D-H table, the table (its analysis names its constants and frames the D-H way,
/// `derive` and `emit` print its convention, `verify` holds the chain to its D-H product).
/// Another source (a URDF) is another way to build one, with `table: None`.
#[derive(Debug, Clone)]
pub struct Description {
    /// Where it came from (a path), for messages and headers.
    pub origin: String,
    /// The general joint chain.
    pub chain: JointChain,
    /// The D-H table, when the source is one.
    pub table: Option<DhTable>,
}

impl Description {
    /// The description of a parsed table.
    pub fn of_table(origin: String, table: DhTable) -> Description {
        Description {
            origin,
            chain: JointChain::from_dh(&table),
            table: Some(table),
        }
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Derived, analysed and lowered, as `arm!` compiles it.
    pub fn compile(&self) -> Compiled {
        match &self.table {
            Some(table) => dh_codegen::compile(table),
            None => dh_codegen::compile_chain(&self.chain),
        }
    }

    /// The run-time generic chain (an input error naming the origin if it refuses an entry).
    pub fn dyn_chain(&self) -> Result<DynChain, Error> {
        table::to_chain(&self.chain).map_err(|e| Error::input(format!("{}: {e}", self.origin)))
    }

    /// The runtime's general chain for `N` joints (an input error for another joint count).
    pub fn arm_chain<const N: usize>(&self) -> Result<ArmChain<N>, Error> {
        table::to_arm_chain(&self.chain, &self.origin)
    }

    /// The D-H rows of a table source.
    pub fn dh_rows(&self) -> Option<DhRows> {
        self.table.as_ref().map(table::dh_rows)
    }
}

impl JointSource {
    /// Calls `write(format, q)` for each configuration, `q` in radians (prismatic joints of
    /// `model`: metres): the one of `--deg` or `--rad` (as text, or JSON with `json`; an error
    /// names the flag), or every line of `--input` (as CSV, or JSON), streamed.
    pub fn for_each(
        &self,
        model: &dyn Model,
        json: bool,
        mut write: impl FnMut(Format, &[f64]) -> Result<(), Error>,
    ) -> Result<(), Error> {
        if let Some((flag, q)) = self.single(model)? {
            let format = if json { Format::Json } else { Format::Text };
            return write(format, &q).map_err(|e| e.context(flag));
        }
        let input = self.batch_input()?;
        let format = if json { Format::Json } else { Format::Csv };
        batch::for_each_line(input, |q| write(format, q))?;
        Ok(())
    }

    /// The configuration given by `--deg` or `--rad`, in radians (prismatic joints of `model`:
    /// metres, as given), with its flag; `None` for `--input`.
    fn single(&self, model: &dyn Model) -> Result<Option<(&'static str, Vec<f64>)>, Error> {
        let (flag, list, degrees) = match (&self.deg, &self.rad) {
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

    /// The opened `--input`.
    fn batch_input(&self) -> Result<batch::Input, Error> {
        match &self.input {
            Some(path) => batch::open(path),
            None => Err(Error::input(
                "give joint values: --deg, --rad or --input FILE",
            )),
        }
    }
}
