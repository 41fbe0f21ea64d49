//! `dhkin verify SOURCE --against FILE`: whether two descriptions are the same arm
//! ([`verify::same_arm::compare`]), with the fitted base and tool as table expressions.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use dh_codegen::urdf::Snap;
use generated_kin::Pose;
use serde_json::{Value, json};
use verify::same_arm::{self, Axis, Comparison, JointMap};

use crate::error::Error;
use crate::source::Description;
use crate::table;

/// The description in the file `against`, told by its extension: a `.urdf`'s chain from
/// `base` to `tip` (defaults as for `--urdf`, snapped by default), any other file a D-H table
/// (which `base` and `tip` do not apply to).
pub fn description(
    against: &Path,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<Description, Error> {
    let extension = against.extension().and_then(|e| e.to_str()).unwrap_or("");
    if extension.eq_ignore_ascii_case("urdf") {
        return Description::of_urdf(against, base, tip, Snap::default());
    }
    if base.is_some() || tip.is_some() {
        return Err(Error::input(format!(
            "--against-base and --against-tip choose a URDF's chain; {} is a D-H table",
            against.display()
        )));
    }
    Ok(Description::of_table(
        against.display().to_string(),
        table::load(against)?,
    ))
}

/// Compares the source's description with `against`'s, on `samples` configurations, and
/// writes the verdict; exit 0 for the same arm, 1 otherwise.
pub fn run(
    source: &Description,
    against: &Description,
    samples: usize,
    json: bool,
    out: &mut impl Write,
) -> Result<ExitCode, Error> {
    let source = source.dyn_chain()?;
    let other = against.dyn_chain()?;
    let c = same_arm::compare(&source, &other, samples, generated_kin::rng::DEFAULT_SEED);
    let written = if json {
        serde_json::to_writer(&mut *out, &to_json(&c))
            .map_err(|e| Error::stdout(e.into()))
            .and_then(|()| out.write_all(b"\n").map_err(Error::stdout))
    } else {
        text(&c, samples.max(12), out).map_err(Error::stdout)
    };
    written?;
    Ok(if c.same_arm {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn text(c: &Comparison, samples: usize, out: &mut impl Write) -> std::io::Result<()> {
    let verdict = if c.same_arm { "yes" } else { "no" };
    writeln!(
        out,
        "same arm        {verdict}   (against = base * source * tool, joints mapped)"
    )?;
    if let Some(reason) = &c.reason {
        return writeln!(out, "why             {reason}");
    }
    if let (Some(base), Some(tool)) = (&c.base, &c.tool) {
        writeln!(out, "base: {},", expression(base))?;
        writeln!(out, "tool: {},", expression(tool))?;
    }
    writeln!(
        out,
        "largest error   {:.3e} m, {:.3e} rad   (over {samples} configurations)",
        c.max_position_error_m, c.max_orientation_error_rad
    )?;
    let map: Vec<String> = c
        .joint_map
        .iter()
        .enumerate()
        .map(|(j, m)| format!("j{}: {}", j + 1, joint_map_text(m)))
        .collect();
    writeln!(out, "joint map       {}", map.join(", "))?;
    if let Some(m) = &c.first_different_joint {
        writeln!(
            out,
            "first different joint {}: source axis {}, against axis {}",
            m.joint + 1,
            axis_text(&m.source),
            axis_text(&m.against)
        )?;
    }
    Ok(())
}

/// `q`, `-q`, `q + 0.5`, `-q - 1.2`.
fn joint_map_text(m: &JointMap) -> String {
    let q = if m.sign < 0.0 { "-q" } else { "q" };
    match clean(m.offset) {
        0.0 => q.to_owned(),
        o if o < 0.0 => format!("{q} - {}", -o),
        o => format!("{q} + {o}"),
    }
}

fn axis_text(a: &Axis) -> String {
    format!(
        "through [{}] along [{}]",
        a.point.map(|x| format!("{:.6}", clean(x))).join(", "),
        a.direction.map(|x| format!("{:.6}", clean(x))).join(", ")
    )
}

/// Rounding noise below 1e-12 printed as 0.
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 { 0.0 } else { x }
}

/// A transform as the table language writes one: `trans(x, y, z) * rot_z(a) * rot_y(b) *
/// rot_x(c)` (`R = Rz(a) Ry(b) Rx(c)`), the identity parts left out (`trans(0, 0, 0)` for the
/// identity).
pub fn expression(p: &Pose<f64>) -> String {
    let r = &p.rotation;
    let b = (-r[2][0]).clamp(-1.0, 1.0).asin();
    let (a, c) = if r[2][0].abs() < 1.0 - 1e-12 {
        (r[1][0].atan2(r[0][0]), r[2][1].atan2(r[2][2]))
    } else {
        // Gimbal lock: only a +- c is defined; put it all in a.
        ((-r[0][1]).atan2(r[1][1]), 0.0)
    };
    let t = p.translation.map(clean);
    let mut parts = Vec::new();
    if t != [0.0; 3] {
        parts.push(format!("trans({}, {}, {})", t[0], t[1], t[2]));
    }
    for (name, angle) in [("rot_z", a), ("rot_y", b), ("rot_x", c)] {
        let angle = clean(angle);
        if angle != 0.0 {
            parts.push(format!("{name}({angle})"));
        }
    }
    if parts.is_empty() {
        "trans(0, 0, 0)".to_owned()
    } else {
        parts.join(" * ")
    }
}

fn matrix(p: &Pose<f64>) -> Value {
    let (r, t) = (&p.rotation, &p.translation);
    json!([
        [r[0][0], r[0][1], r[0][2], t[0]],
        [r[1][0], r[1][1], r[1][2], t[1]],
        [r[2][0], r[2][1], r[2][2], t[2]],
        [0.0, 0.0, 0.0, 1.0],
    ])
}

fn to_json(c: &Comparison) -> Value {
    let axis = |a: &Axis| json!({ "point": a.point, "direction": a.direction });
    json!({
        "same_arm": c.same_arm,
        "base": c.base.as_ref().map(matrix),
        "tool": c.tool.as_ref().map(matrix),
        "max_position_error_m": c.max_position_error_m,
        "max_orientation_error_rad": c.max_orientation_error_rad,
        "joint_map": c
            .joint_map
            .iter()
            .map(|m| json!({ "sign": m.sign, "offset": m.offset }))
            .collect::<Vec<_>>(),
        "first_different_joint": c.first_different_joint.as_ref().map(|m| json!({
            "joint": m.joint + 1,
            "source_axis": axis(&m.source),
            "against_axis": axis(&m.against),
        })),
        "reason": c.reason,
    })
}
