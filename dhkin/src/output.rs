//! Formatting of results: readable text (one configuration), comma-separated lines (batch)
//! and JSON objects (`--json`, one a line).
//!
//! Numbers of the batch and JSON formats are printed in full precision: Rust's `{}` of an
//! `f64` (and serde_json's) is the shortest text that reads back to the same value.

use std::io::{self, Write};

use generated_kin::Pose;
use serde_json::json;

/// How results are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Readable text with labels, six decimals.
    Text,
    /// One comma-separated line per result, full precision.
    Csv,
    /// One JSON object per line.
    Json,
}

/// The names of the Jacobian's rows.
const JACOBIAN_ROWS: [&str; 6] = ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"];

/// Writes the heading of a text result: the arm and the joint values (`prismatic`: the arm has
/// prismatic joints, whose values are metres).
pub fn heading(out: &mut impl Write, arm: &str, q: &[f64], prismatic: bool) -> io::Result<()> {
    writeln!(out, "{:<16}{arm} ({} joints)", "arm", q.len())?;
    let label = if prismatic { "q (rad, m)" } else { "q (rad)" };
    writeln!(out, "{label:<16}{}", fixed_row(q))
}

/// Writes a pose. CSV: `R` row-major, then `p` (12 numbers). JSON: `position`, `rotation`
/// (rows), `euler_xyz` (`R = Rx(a) Ry(b) Rz(c)`).
pub fn fk(out: &mut impl Write, format: Format, pose: &Pose<f64>) -> io::Result<()> {
    match format {
        Format::Text => {
            writeln!(
                out,
                "{:<16}{}",
                "position (m)",
                fixed_row(&pose.translation)
            )?;
            for (i, row) in pose.rotation.iter().enumerate() {
                let label = if i == 0 { "rotation" } else { "" };
                writeln!(out, "{label:<16}{}", fixed_row(row))?;
            }
            let euler = pose.euler_xyz();
            writeln!(out, "{:<16}{}", "euler_xyz (rad)", fixed_row(&euler))
        }
        Format::Csv => csv_line(out, &pose.to_row_major()),
        Format::Json => {
            let value = json!({
                "position": pose.translation,
                "rotation": pose.rotation,
                "euler_xyz": pose.euler_xyz(),
            });
            json_line(out, &value)
        }
    }
}

/// Writes a 6xN Jacobian given row-major in `entries` (`6 * dof` numbers). CSV: the entries
/// row-major. JSON: `rows`, six arrays of `dof` numbers.
pub fn jacobian(
    out: &mut impl Write,
    format: Format,
    entries: &[f64],
    dof: usize,
) -> io::Result<()> {
    let rows = entries.chunks(dof.max(1));
    match format {
        Format::Text => {
            writeln!(
                out,
                "jacobian (6x{dof}; rows v_x v_y v_z w_x w_y w_z, one column per joint)"
            )?;
            for (name, row) in JACOBIAN_ROWS.iter().zip(rows) {
                writeln!(out, "{name:<5}{}", fixed_row(row))?;
            }
            Ok(())
        }
        Format::Csv => csv_line(out, entries),
        Format::Json => {
            let rows: Vec<&[f64]> = rows.collect();
            json_line(out, &json!({ "rows": rows }))
        }
    }
}

/// Numbers at six decimals in columns of 12 (`-0.000000` shown as `0.000000`).
fn fixed_row(values: &[f64]) -> String {
    let mut s = String::new();
    for &v in values {
        let v = if v.abs() < 5e-7 { 0.0 } else { v };
        s.push_str(&format!("{v:>12.6}"));
    }
    s
}

/// `values` comma-separated, full precision, then a newline.
fn csv_line(out: &mut impl Write, values: &[f64]) -> io::Result<()> {
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{v}")?;
    }
    out.write_all(b"\n")
}

/// One JSON value on one line.
fn json_line(out: &mut impl Write, value: &serde_json::Value) -> io::Result<()> {
    serde_json::to_writer(&mut *out, value)?;
    out.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(f: impl FnOnce(&mut Vec<u8>) -> io::Result<()>) -> String {
        let mut out = Vec::new();
        assert!(f(&mut out).is_ok());
        String::from_utf8(out).unwrap_or_default()
    }

    #[test]
    fn csv_round_trips() {
        let values = [0.1 + 0.2, -1e-300, 1.0 / 3.0, 0.0];
        let line = text(|out| csv_line(out, &values));
        let back: Vec<f64> = line
            .trim_end()
            .split(',')
            .map(|f| f.parse().unwrap_or(f64::NAN))
            .collect();
        assert_eq!(back, values);
    }

    #[test]
    fn jacobian_json_has_six_rows() {
        let entries: Vec<f64> = (0..12).map(f64::from).collect();
        let line = text(|out| jacobian(out, Format::Json, &entries, 2));
        let value: serde_json::Value = serde_json::from_str(&line).unwrap_or_default();
        assert_eq!(value["rows"][5], json!([10.0, 11.0]));
    }

    #[test]
    fn text_hides_negative_zero() {
        assert_eq!(fixed_row(&[-1e-9, -0.5]), "    0.000000   -0.500000");
    }
}
