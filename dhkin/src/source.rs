//! Where a command's arm and joint values come from (`--arm NAME | --table FILE | --urdf FILE
//! [--base LINK] [--tip LINK] [--snap TOL|off]`, `--deg | --rad | --input FILE`): the shared
//! argument groups and their one resolution.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use clap::Args;
use dh_codegen::joints::JointChain;
use dh_codegen::urdf::{Snap, Snapped, Urdf, UrdfError};
use dh_codegen::{Compiled, DhTable};
use generated_kin::{ArmChain, DynChain};
use verify::checks::DhRows;

use crate::arms::{ArmName, Model};
use crate::batch;
use crate::derived::DerivedTable;
use crate::error::Error;
use crate::output::Format;
use crate::table;

/// Which arm: a bundled one, a table file or a URDF's chain.
///
/// Exactly one of `--arm`, `--table`, `--urdf` (a group of those three alone: the URDF's
/// `--base`, `--tip` and `--snap` sit beside them; [`ArmSource::resolve`] refuses them without
/// `--urdf`).
#[derive(Debug, Args)]
#[group(skip)]
#[command(group = clap::ArgGroup::new("arm_source").required(true).args(["arm", "table", "urdf"]))]
pub struct ArmSource {
    /// A bundled arm (fk/jacobian: its generated code).
    #[arg(long, value_name = "NAME", value_enum)]
    pub arm: Option<ArmName>,
    /// A D-H table file (fk/jacobian: run on the generic numeric chain).
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// A URDF file: the chain from --base to --tip, run on the generic numeric chain (as
    /// --table is).
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// The URDF link the chain starts at (default: the root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// The URDF link the chain ends at (default: the single leaf below --base; with several
    /// leaves the error lists them).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Snap the URDF's rpy angles to multiples of pi/12 and axis components to 0 or +-1 when
    /// within TOL radians (default 1e-5: catches 1.5708, no calibration offset); `off` keeps
    /// the file's literal values.
    #[arg(long, value_name = "TOL|off", value_parser = parse_snap)]
    pub snap: Option<Snap>,
}

/// `--snap`'s value: `off` or a tolerance in radians (its range is checked by the lowering,
/// [`Urdf::chain`]).
pub fn parse_snap(text: &str) -> Result<Snap, String> {
    if text.eq_ignore_ascii_case("off") {
        return Ok(Snap::Off);
    }
    match text.trim().parse::<f64>() {
        Ok(t) => Ok(Snap::Tolerance(t)),
        Err(_) => Err(format!(
            "`{text}` is neither a tolerance in radians (such as 1e-9) nor `off`"
        )),
    }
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

/// The arm that `--arm NAME | --table FILE | --urdf FILE` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arm<'a> {
    /// A bundled arm: its generated code.
    Bundled(ArmName),
    /// A table file: the generic chain (or the table's derivation).
    Table(&'a Path),
    /// A URDF file's chain: the generic chain (or the chain's derivation), as for a table.
    Urdf(&'a Path),
}

impl ArmSource {
    /// Which arm was given: the one place that reads `--arm` and `--table` (clap makes them
    /// exclusive and one of them required; the error covers a caller that built the
    /// arguments itself).
    pub fn resolve(&self) -> Result<Arm<'_>, Error> {
        let urdf_only = [
            ("--base", self.base.is_some()),
            ("--tip", self.tip.is_some()),
            ("--snap", self.snap.is_some()),
        ];
        if let (None, Some((flag, _))) = (&self.urdf, urdf_only.iter().find(|(_, given)| *given)) {
            return Err(Error::input(format!(
                "{flag} chooses a URDF's chain: give it with --urdf FILE"
            )));
        }
        match (self.arm, &self.table, &self.urdf) {
            (Some(arm), _, _) => Ok(Arm::Bundled(arm)),
            (None, Some(path), _) => Ok(Arm::Table(path)),
            (None, None, Some(path)) => Ok(Arm::Urdf(path)),
            (None, None, None) => Err(Error::input(
                "give an arm: --arm NAME, --table FILE or --urdf FILE",
            )),
        }
    }

    /// The arm's generated code, or the generic chain of the table file.
    pub fn model(&self) -> Result<Box<dyn Model>, Error> {
        Ok(match self.resolve()? {
            Arm::Bundled(arm) => arm.model(),
            Arm::Table(_) | Arm::Urdf(_) => Box::new(self.description()?.dyn_chain()?),
        })
    }

    /// The arm's generated code, or the table file's generic chain with its singularity
    /// analysis derived at run time (as `arm!` would derive it): for the commands that report
    /// the predicates.
    pub fn derived_model(&self) -> Result<Box<dyn Model>, Error> {
        Ok(match self.resolve()? {
            Arm::Bundled(arm) => arm.model(),
            Arm::Table(_) | Arm::Urdf(_) => Box::new(DerivedTable::new(&self.description()?)?),
        })
    }

    /// The arm's description (a bundled arm's table text, or the file), parsed and lowered,
    /// with its origin (a path) for messages and headers.
    pub fn description(&self) -> Result<Description, Error> {
        let (origin, text): (String, Cow<'static, str>) = match self.resolve()? {
            Arm::Bundled(arm) => (arm.table_path().to_owned(), Cow::Borrowed(arm.table_text())),
            Arm::Table(path) => (path.display().to_string(), Cow::Owned(table::read(path)?)),
            Arm::Urdf(path) => {
                let snap = self.snap.unwrap_or_default();
                return Description::of_urdf(path, self.base.as_deref(), self.tip.as_deref(), snap);
            }
        };
        let table = table::parse(&origin, &text)?;
        Ok(Description::of_table(origin, table))
    }
}

/// An arm's description as every command takes it: the general joint chain of its source
/// (what the compiler derives, analyses and emits, and the run-time chain runs) and, when the
/// source is a D-H table, the table (its analysis names its constants and frames the D-H way,
/// `derive` and `emit` print its convention, `verify` holds the chain to its D-H product).
/// A URDF's chain is another way to build one, with `table: None` and the values snapping
/// changed.
#[derive(Debug, Clone)]
pub struct Description {
    /// Where it came from (a path), for messages and headers.
    pub origin: String,
    /// The general joint chain.
    pub chain: JointChain,
    /// The D-H table, when the source is one.
    pub table: Option<DhTable>,
    /// The values snapping changed, when the source is a URDF (else empty).
    pub snapped: Vec<Snapped>,
}

impl Description {
    /// The description of a parsed table.
    pub fn of_table(origin: String, table: DhTable) -> Description {
        Description {
            origin,
            chain: JointChain::from_dh(&table),
            table: Some(table),
            snapped: Vec::new(),
        }
    }

    /// The chain from `base` to `tip` (defaults: the root, the single leaf) of the URDF file
    /// at `path`, lowered with `snap`; errors are `path:line:col: message`.
    pub fn of_urdf(
        path: &Path,
        base: Option<&str>,
        tip: Option<&str>,
        snap: Snap,
    ) -> Result<Description, Error> {
        let origin = path.display().to_string();
        let at_file = |e: UrdfError| Error::input(format!("{origin}:{e}"));
        let urdf = Urdf::parse(&table::read(path)?).map_err(at_file)?;
        let lowered = urdf.chain(base, tip, snap).map_err(|e| match e.kind {
            // A flag's value, not a place in the file.
            dh_codegen::urdf::UrdfErrorKind::InvalidSnap { .. } => {
                Error::input(format!("--snap: {}", e.kind))
            }
            _ => at_file(e),
        })?;
        Ok(Description {
            origin,
            chain: lowered.chain,
            table: None,
            snapped: lowered.snapped,
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Derived, analysed and lowered, as `arm!` compiles it.
    pub fn compile(&self) -> Compiled {
        match &self.table {
            Some(table) => dh_codegen::compile(table),
            None => Compiled {
                snapped: self.snapped.clone(),
                ..dh_codegen::compile_chain(&self.chain)
            },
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
