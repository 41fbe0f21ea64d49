//! `dhkin singularity`: the singularity report at one configuration (`--deg`, `--rad`) or a
//! stream of them (`--input`): the emitted predicates (factors, minors, `det(J22)`,
//! `det(J J^T)`), the classes near, and the smallest singular value of the Jacobian from an SVD
//! for comparison.

use std::io::{self, Write};

use clap::Args;

use generated_kin::{SingularClass, SingularityInfo, SingularityReport};
use nalgebra::DMatrix;
use serde_json::{Map, Value, json};

use crate::arms::{Model, Predicates};
use crate::error::Error;
use crate::output::{self, Format};
use crate::source::{ArmSource, JointSource};

/// The long help of the command: formats and exit status.
pub const SINGULARITY_FORMATS: &str = "\
With --table FILE the table's singularity analysis is derived at run time, as the `arm!` macro
derives it for a bundled arm (the same factors, minors, det(J22), conditions and classes; the
Jacobian from the generic chain), so the report is the one a bundled arm gets.

Output:
  --deg/--rad: the report, as text: det(J J^T), sigma_min, det(J22), the minors of J11, every
           factor's value (and |f|/bound, as the distances use it), the distance to each class
           and the classes within the threshold.
  --input: one line per configuration, comma-separated, full precision:
           det_jjt, sigma_min, det_j22, the minors M1.. of J11, the factors F1.. (in the order
           of `dhkin derive`), distance_boundary, distance_internal, distance_wrist (`inf` for a
           class the arm has no condition of), then the classes within the threshold, nearest
           first, separated by `;` (an empty last field when none).
           Without derived predicates (an arm without a spherical wrist):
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

/// Runs `singularity` with `args`, writing to `out`.
pub fn run(args: &SingularityArgs, out: &mut impl Write) -> Result<(), Error> {
    let threshold = args.threshold;
    if !(threshold.is_finite() && threshold >= 0.0) {
        return Err(Error::input(format!(
            "--threshold: {threshold} is not a finite number >= 0"
        )));
    }
    let model = args.arm.derived_model()?;
    let mut eval = Evaluator {
        model: model.as_ref(),
        info: model.singularity_info(),
        threshold,
        jacobian: Vec::new(),
        predicates: Predicates::default(),
    };
    args.joints
        .for_each(model.as_ref(), args.json, |format, q| {
            eval.write(out, format, q)
        })
}

/// Computes and writes one report at a time, reusing its buffers.
struct Evaluator<'a> {
    model: &'a dyn Model,
    /// The derived analysis (generated arms).
    info: Option<&'static SingularityInfo>,
    threshold: f64,
    /// The Jacobian's entries, row-major.
    jacobian: Vec<f64>,
    /// The emitted predicates' values.
    predicates: Predicates,
}

/// One configuration's numbers.
struct Values {
    det_jjt: f64,
    sigma_min: f64,
    /// The class distances, for arms with derived predicates.
    report: Option<SingularityReport>,
}

impl Evaluator<'_> {
    /// Computes the report at `q`, then writes it (nothing is written for a bad `q`).
    fn write(&mut self, out: &mut impl Write, format: Format, q: &[f64]) -> Result<(), Error> {
        self.jacobian.clear();
        self.model.jacobian_into(q, &mut self.jacobian)?;
        let n = self.model.dof();
        let j = DMatrix::from_row_slice(6, n, &self.jacobian);
        let sigma_min = j.singular_values().min();
        let predicated = self.model.predicates(q, &mut self.predicates)?;
        let values = match (predicated, self.info) {
            (true, Some(info)) => Values {
                det_jjt: self.predicates.det_jjt,
                sigma_min,
                report: self
                    .predicates
                    .report
                    .filter(|_| !info.conditions.is_empty() || info.spherical_wrist),
            },
            _ => {
                // The generic chain: det(J J^T) (det(J^T J) for fewer than six joints) by LU.
                let det_jjt = if n >= 6 {
                    (&j * j.transpose()).determinant()
                } else {
                    (j.transpose() * &j).determinant()
                };
                Values {
                    det_jjt,
                    sigma_min,
                    report: None,
                }
            }
        };
        self.print(out, format, q, &values).map_err(Error::stdout)
    }

    /// The derived analysis, when this configuration's predicates were evaluated.
    fn analysis<'v>(
        &self,
        values: &'v Values,
    ) -> Option<(&'static SingularityInfo, &'v SingularityReport)> {
        self.info.zip(values.report.as_ref())
    }

    /// The classes within the threshold, nearest first.
    fn near(&self, values: &Values) -> Vec<SingularClass> {
        values
            .report
            .as_ref()
            .map(|r| r.near(self.threshold).collect())
            .unwrap_or_default()
    }

    fn print(&self, out: &mut impl Write, format: Format, q: &[f64], v: &Values) -> io::Result<()> {
        match format {
            Format::Text => self.text(out, q, v),
            Format::Csv => self.csv(out, v),
            Format::Json => {
                serde_json::to_writer(&mut *out, &self.json(v))?;
                out.write_all(b"\n")
            }
        }
    }

    fn text(&self, out: &mut impl Write, q: &[f64], v: &Values) -> io::Result<()> {
        let prismatic = (0..q.len()).any(|i| self.model.prismatic(i));
        output::heading(out, self.model.name(), q, prismatic)?;
        let gram = if self.model.dof() >= 6 {
            "det(J J^T)"
        } else {
            "det(J^T J)"
        };
        writeln!(
            out,
            "{gram:<16}{}   (the manipulability squared)",
            sci(v.det_jjt)
        )?;
        writeln!(
            out,
            "{:<16}{}   (the smallest singular value of J, from an SVD)",
            "sigma_min",
            sci(v.sigma_min)
        )?;
        let Some((info, report)) = self.analysis(v) else {
            return writeln!(out, "(no derived predicates: only these two)");
        };
        if !info.spherical_wrist {
            writeln!(
                out,
                "no spherical wrist: no factored minors or conditions, so no classes"
            )?;
            return Ok(());
        }
        let p = &self.predicates;
        writeln!(
            out,
            "{:<16}{}   (= {}, the wrist factor)",
            "det(J22)",
            sci(p.det_j22),
            info.det_j22
        )?;
        writeln!(out, "minors of J11")?;
        for (i, (m, value)) in info.minors.iter().zip(&p.minors).enumerate() {
            let cols: Vec<String> = m.columns.iter().map(|c| (c + 1).to_string()).collect();
            let label = format!("M{} (columns {})", i + 1, cols.join(","));
            let note = if m.text == "0" {
                "   (identically zero)"
            } else {
                ""
            };
            writeln!(out, "  {label:<22}{}{note}", sci(*value))?;
        }
        let width = info.factors.iter().map(|f| f.text.len()).max().unwrap_or(0);
        writeln!(
            out,
            "{:<w$}{:>14}{:>15}",
            "factors",
            "value",
            "|f|/bound",
            w = 2 + 4 + width + 2
        )?;
        for (i, (f, value)) in info.factors.iter().zip(&p.factors).enumerate() {
            let name = format!("F{}", i + 1);
            writeln!(
                out,
                "  {name:<4}{:<width$}  {}{:>15}",
                f.text,
                sci(*value),
                fixed((value / f.bound).abs())
            )?;
        }
        let distances: Vec<String> = SingularClass::ALL
            .iter()
            .map(|&class| {
                let d = report.distance[class as usize];
                let shown = if d.is_finite() {
                    fixed(d)
                } else {
                    "none".to_owned()
                };
                format!("{} {shown}", class.name())
            })
            .collect();
        writeln!(out, "{:<16}{}", "distance", distances.join("   "))?;
        let near: Vec<&str> = self.near(v).iter().map(|c| c.name()).collect();
        let near = if near.is_empty() {
            "none".to_owned()
        } else {
            near.join(", ")
        };
        writeln!(
            out,
            "{:<16}{near}   (distance below {})",
            "near", self.threshold
        )
    }

    fn csv(&self, out: &mut impl Write, v: &Values) -> io::Result<()> {
        write!(out, "{},{}", v.det_jjt, v.sigma_min)?;
        if let Some((info, report)) = self.analysis(v).filter(|(i, _)| i.spherical_wrist) {
            let p = &self.predicates;
            debug_assert_eq!(p.factors.len(), info.factors.len());
            write!(out, ",{}", p.det_j22)?;
            for x in p.minors.iter().chain(&p.factors).chain(&report.distance) {
                write!(out, ",{x}")?;
            }
            let near: Vec<&str> = self.near(v).iter().map(|c| c.name()).collect();
            write!(out, ",{}", near.join(";"))?;
        }
        out.write_all(b"\n")
    }

    fn json(&self, v: &Values) -> Value {
        let mut factors = Map::new();
        let mut minors = Vec::new();
        let mut distance = Map::new();
        let mut det_j22 = Value::Null;
        let mut nearest = Value::Null;
        for class in SingularClass::ALL {
            distance.insert(class.name().to_owned(), Value::Null);
        }
        if let Some((info, report)) = self.analysis(v) {
            let p = &self.predicates;
            for (f, value) in info.factors.iter().zip(&p.factors) {
                factors.insert(f.text.to_owned(), json!(value));
            }
            minors.extend(p.minors.iter().map(|m| json!(m)));
            if info.spherical_wrist {
                det_j22 = json!(p.det_j22);
            }
            for class in SingularClass::ALL {
                let d = report.distance[class as usize];
                if d.is_finite() {
                    distance.insert(class.name().to_owned(), json!(d));
                }
            }
            if let Some((class, d)) = report.nearest() {
                nearest = json!({ "class": class.name(), "distance": d });
            }
        }
        let classes: Vec<&str> = self.near(v).iter().map(|c| c.name()).collect();
        json!({
            "det_jjt": v.det_jjt,
            "sigma_min": v.sigma_min,
            "det_j22": det_j22,
            "minors": minors,
            "factors": factors,
            "distance": distance,
            "nearest": nearest,
            "classes": classes,
            "threshold": self.threshold,
        })
    }
}

/// Scientific notation, seven significant digits, in a column of 14.
fn sci(v: f64) -> String {
    format!("{v:>14.6e}")
}

/// Six decimals.
fn fixed(v: f64) -> String {
    format!("{v:.6}")
}
