//! `dhkin derive`: the singularity analysis the compiler derives for a table, as readable text
//! ([`dh_codegen::report::Report`]'s `Display`) or one JSON object.

use std::io::Write;

use clap::Args;

use dh_codegen::OpCounts;
use dh_codegen::report::{MinorEntry, Report};
use serde_json::{Map, Value, json};

use crate::error::Error;
use crate::source::ArmSource;

/// The long help of the command: formats and exit status.
pub const DERIVE_FORMATS: &str = "\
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

/// Arguments of `derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    /// JSON output: one object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `derive` with `args`, writing to `out`.
pub fn run(args: &DeriveArgs, out: &mut impl Write) -> Result<(), Error> {
    let (_, table) = args.arm.table()?;
    let report = Report::new(&dh_codegen::compile(&table));
    if args.json {
        serde_json::to_writer(&mut *out, &to_json(&report)).map_err(|e| Error::stdout(e.into()))?;
        out.write_all(b"\n").map_err(Error::stdout)
    } else {
        write!(out, "{report}").map_err(Error::stdout)
    }
}

/// The report as one JSON object (joints and columns 1-based, as in the text).
pub fn to_json(r: &Report) -> Value {
    let w = r.wrist.as_ref();
    let minors = |list: Option<&Vec<MinorEntry>>| -> Vec<Value> {
        list.map(|l| l.iter().map(minor_json).collect())
            .unwrap_or_default()
    };
    let factors: Vec<Value> = r
        .factors
        .iter()
        .enumerate()
        .map(|(i, f)| {
            // The minors (and det(J22)) the factor divides: its row of the factor/minor table.
            let mut divides: Vec<&str> = Vec::new();
            if let Some(w) = w {
                divides.extend(
                    w.minors
                        .iter()
                        .filter(|m| m.factors.contains(&i))
                        .map(|m| m.name.as_str()),
                );
                if w.det_j22_factors.contains(&i) {
                    divides.push("det_j22");
                }
                divides.extend(
                    w.full_minors
                        .iter()
                        .filter(|m| m.factors.contains(&i))
                        .map(|m| m.name.as_str()),
                );
            }
            json!({
                "name": f.name,
                "text": f.text,
                "joints": f.joints,
                "constant": f.constant,
                "bound": f.bound,
                "divides": divides,
            })
        })
        .collect();
    let conditions: Vec<Value> = r
        .conditions
        .iter()
        .map(|c| {
            json!({
                "factors": r.condition_texts(&c.factors),
                "class": c.class,
            })
        })
        .collect();
    let position: Vec<Value> = r
        .position_conditions
        .iter()
        .map(|c| json!({ "factors": r.condition_texts(c) }))
        .collect();
    let lengths: Map<String, Value> = r
        .lengths
        .iter()
        .map(|(name, v)| (name.clone(), json!(v)))
        .collect();
    let form = if w.is_some() {
        "the sum of the squared maximal minors of Jw (full_minors)"
    } else {
        "straight-line code: the sum of the squared maximal minors of J"
    };
    json!({
        "arm": r.arm,
        "dof": r.dof,
        "convention": r.convention,
        "analysed": r.analysed,
        "spherical_wrist": w.is_some(),
        "structurally_singular": w.is_some_and(|w| w.structurally_singular()),
        "wrist_centre_frame": w.map(|w| w.centre_frame),
        "frame": w.map(|w| w.frame),
        "factors": factors,
        "minors": minors(w.map(|w| &w.minors)),
        "det_j22": w.map(|w| w.det_j22.as_str()),
        "full_minors": minors(w.map(|w| &w.full_minors)),
        "det_jjt": {
            "name": r.gram_name(),
            "form": form,
            "counts": counts_json(&r.singularity_counts),
        },
        "conditions": conditions,
        "position_conditions": position,
        "lengths": lengths,
    })
}

fn minor_json(m: &MinorEntry) -> Value {
    json!({
        "name": m.name,
        "columns": m.columns,
        "text": m.text,
        "identically_zero": m.identically_zero.is_some(),
        "reason": m.identically_zero,
    })
}

fn counts_json(c: &OpCounts) -> Value {
    json!({
        "add": c.add,
        "mul": c.mul,
        "div": c.div,
        "neg": c.neg,
        "arithmetic": c.arithmetic(),
        "sin_cos": c.sin_cos,
        "sqrt": c.sqrt,
    })
}
