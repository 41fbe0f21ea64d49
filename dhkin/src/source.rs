//! Where a command's arm and joint values come from (`--arm NAME | --table FILE`, `--deg | --rad
//! | --input FILE`): the shared argument groups and their one resolution.

use std::borrow::Cow;
use std::path::PathBuf;

use clap::Args;
use dh_codegen::DhTable;

use crate::arms::{ArmName, Model};
use crate::batch;
use crate::error::Error;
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

impl ArmSource {
    /// The arm of `--arm NAME` (generated code) or `--table FILE` (the generic chain).
    pub fn model(&self) -> Result<Box<dyn Model>, Error> {
        match (self.arm, &self.table) {
            (Some(arm), _) => Ok(arm.model()),
            (None, Some(path)) => Ok(Box::new(table::load_chain(path)?)),
            (None, None) => Err(Error::input("give an arm: --arm NAME or --table FILE")),
        }
    }

    /// The table of `--arm NAME` (its bundled text) or `--table FILE`, parsed, with its origin (a
    /// path) for messages and headers.
    pub fn table(&self) -> Result<(String, DhTable), Error> {
        let (origin, text): (String, Cow<'static, str>) = match (self.arm, &self.table) {
            (Some(arm), _) => (arm.table_path().to_owned(), Cow::Borrowed(arm.table_text())),
            (None, Some(path)) => (path.display().to_string(), Cow::Owned(table::read(path)?)),
            (None, None) => return Err(Error::input("give an arm: --arm NAME or --table FILE")),
        };
        let table = table::parse(&origin, &text)?;
        Ok((origin, table))
    }
}

impl JointSource {
    /// The configuration given by `--deg` or `--rad`, in radians (prismatic joints of `model`:
    /// metres, as given), with its flag; `None` for `--input`.
    pub fn single(&self, model: &dyn Model) -> Result<Option<(&'static str, Vec<f64>)>, Error> {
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
    pub fn batch_input(&self) -> Result<batch::Input, Error> {
        match &self.input {
            Some(path) => batch::open(path),
            None => Err(Error::input(
                "give joint values: --deg, --rad or --input FILE",
            )),
        }
    }
}
