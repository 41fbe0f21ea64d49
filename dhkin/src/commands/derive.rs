//! `dhkin derive`: the singularity analysis the compiler derives for a table, as readable text
//! ([`dh_codegen::report::Report`]'s `Display`) or one JSON object.

use std::io::Write;

use clap::Args;

use dh_codegen::OpCounts;
use dh_codegen::geometry::{Snapped, Tolerance};
use dh_codegen::report::{MinorEntry, Report};
use generated_kin::closed_form::{Class, PlanShape, Position};
use serde_json::{Map, Value, json};

use crate::error::Error;
use crate::plan;
use crate::source::{ArmSource, Description};

/// The long help of the command: formats and exit status.
pub const DERIVE_FORMATS: &str = "\
The derivation runs at run time, as the `arm!` macro runs it at compile time, for a bundled
arm's table, any table file or a URDF's chain (--urdf). Joints and columns are numbered from 1; frames from 0 (the base).

Output:
  text:   for a URDF, first every value snapping changed (`line:col: origin rpy roll of joint
          `j`: 1.5708 -> pi/2 (change -3.67e-6)`; none with --snap off); then whether the
          arm has a spherical wrist (the wrist-centre frame and the frame the blocks
          are expressed in), the lengths' values, the factored minors M1.. of J11 (those that
          vanish identically, and why), det(J11 J11^T) as the sum of their squares, det(J22),
          the maximal minors W1.. of Jw (det(J J^T) = det(Jw Jw^T) = their sum of squares), the
          factors F1.., the factor/minor table, the position conditions (J11 loses rank) and the
          singular conditions with their classes (boundary, internal, wrist). Without a
          spherical wrist: only det(J J^T), emitted as straight-line code, with its cost.
          Then the closed-form IK plan (what `ik --method analytic` solves): its class, the
          free joint of a 7-joint arm, whether the chain is solved reversed (from the tool),
          the subproblems in order with the joints each gives; or, without a plan, what was
          looked for and why it was not found.
  --json: one object: arm, dof, snapped [{joint, element (\"origin rpy\" or \"axis xyz\"),
          component (roll/pitch/yaw or x/y/z), line, column, literal (the file's value),
          snapped (the exact value it became), exact (it as text: \"pi/2\"), change
          (snapped - literal)}] (empty for a table), spherical_wrist, wrist_centre_frame, frame (null without a
          wrist), factors [{name, text, joints, constant, bound}], minors and full_minors
          [{name, columns, text, identically_zero, reason}], det_j22, det_jjt (its form and
          operation counts), conditions [{factors (texts), class}], position_conditions
          [{factors}], lengths {name: value}, ik: the plan, {class (\"spherical wrist\" or
          \"three parallel axes\"), position (spherical wrist: \"two intersecting\" or \"two
          parallel\", else null), reversed (bool), free_joint (1-based, null for 6 joints),
          steps [{subproblem (\"SP1\"..\"SP4\", or \"sum\": the last of joints whose sum is
          known), joints (1-based, the arm's numbering), gives (text)}], reason (the
          structure, in words)}; without a plan {class: null, reason (what was looked for
          and why it was not found)}.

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
    let description = args.arm.description()?;
    let report = Report::new(&description.compile());
    let ik = IkPlan::of(&description);
    if args.json {
        let mut value = to_json(&report);
        if let Some(map) = value.as_object_mut() {
            map.insert("ik".to_owned(), ik.json());
        }
        serde_json::to_writer(&mut *out, &value).map_err(|e| Error::stdout(e.into()))?;
        out.write_all(b"\n").map_err(Error::stdout)
    } else {
        write!(out, "{report}").map_err(Error::stdout)?;
        write!(out, "\n\n{}", ik.text()).map_err(Error::stdout)
    }
}

/// The closed-form IK plan of a table as `derive` reports it.
struct IkPlan {
    /// The plan's shape, or why there is none.
    shape: Result<PlanShape, String>,
    /// What the idealisation changed when the plan is the idealised arm's (else empty).
    snapped: Vec<Snapped>,
    /// The structure in words (what was found).
    reason: String,
    /// Joints of the arm.
    dof: usize,
}

/// One step of a plan: the subproblem, the joints it gives (positions 1-6 in the 6R solved)
/// and what it solves for (axes named by their place in that 6R, which the text maps to the
/// arm's joints).
#[derive(Clone, Copy)]
struct Step {
    subproblem: &'static str,
    joints: &'static [usize],
    gives: &'static str,
}

/// The steps of each class, in the order the plan runs them (`generated_kin::closed_form`).
fn steps(class: Class) -> &'static [Step] {
    const fn step(subproblem: &'static str, joints: &'static [usize], gives: &'static str) -> Step {
        Step {
            subproblem,
            joints,
            gives,
        }
    }
    const ORIENTATION: [Step; 2] = [
        step(
            "SP2",
            &[4, 5],
            "the wrist's first two joints: the rotation left",
        ),
        step("SP1", &[6], "the last joint: the rotation left"),
    ];
    const INTERSECTING: [Step; 4] = [
        step(
            "SP3",
            &[3],
            "the wrist centre's distance from the point where the first two axes meet",
        ),
        step("SP2", &[1, 2], "the wrist centre turned onto its target"),
        ORIENTATION[0],
        ORIENTATION[1],
    ];
    const PARALLEL: [Step; 5] = [
        step(
            "SP4",
            &[1],
            "the wrist centre's height along the parallel second and third axes",
        ),
        step(
            "SP3",
            &[3],
            "the wrist centre's distance from the second axis",
        ),
        step("SP1", &[2], "the wrist centre turned onto its target"),
        ORIENTATION[0],
        ORIENTATION[1],
    ];
    const THREE_PARALLEL: [Step; 7] = [
        step(
            "SP4",
            &[1],
            "the height, along the parallel axes, of the point where the last two axes meet",
        ),
        step(
            "SP4",
            &[5],
            "the direction of the parallel axes seen from the tool",
        ),
        step("SP1", &[6], "the rotation left about the last axis"),
        step("SP1", &[2, 3, 4], "the sum of the parallel joints"),
        step("SP3", &[3], "the planar 3R's elbow"),
        step("SP1", &[2], "the planar 3R's first joint"),
        step("sum", &[4], "the last parallel joint, from the known sum"),
    ];
    match class {
        Class::SphericalWrist {
            position: Position::TwoIntersecting,
        } => &INTERSECTING,
        Class::SphericalWrist {
            position: Position::TwoParallel,
        } => &PARALLEL,
        Class::ThreeParallel => &THREE_PARALLEL,
    }
}

/// What the structure detection looks for, in words (the text without a plan).
const LOOKED_FOR: &str = "a 6R arm with a spherical wrist (three consecutive axes meeting in \
    one point for every configuration, its centre placed by two meeting or two parallel axes) \
    or with three consecutive parallel axes whose end axes meet, on the chain or on the reversed \
    chain; for a 7R arm, the same after fixing one joint, each tried in turn";

impl IkPlan {
    /// The plan of the arm: the structure's shape, checked numerically by the runtime's plan
    /// as `ik --method analytic` builds it.
    fn of(description: &Description) -> IkPlan {
        let structure = dh_codegen::geometry::Structure::of_chain(&description.chain);
        let dof = description.dof();
        fn check<const N: usize>(
            description: &Description,
        ) -> Result<(PlanShape, Vec<Snapped>), String> {
            let arm = description.arm_chain::<N>().map_err(|e| e.to_string())?;
            plan::of(description, &arm).map(|p| (p.shape(), p.snapped().to_vec()))
        }
        let found = match dof {
            6 => check::<6>(description),
            7 => check::<7>(description),
            n => Err(format!("{n} joints: plans are for 6R and 7R arms")),
        };
        let (shape, snapped) = match found {
            Ok((shape, snapped)) => (Ok(shape), snapped),
            Err(why) => (Err(why), Vec::new()),
        };
        IkPlan {
            shape,
            snapped,
            reason: structure.reason,
            dof,
        }
    }

    /// The steps with the arm's joint numbers (1-based).
    fn arm_steps(&self, shape: PlanShape) -> Vec<(&'static Step, Vec<usize>)> {
        let map = plan::joint_map(shape, self.dof);
        steps(shape.class)
            .iter()
            .map(|s| {
                let joints = s
                    .joints
                    .iter()
                    .map(|&k| map.get(k - 1).map_or(k, |j| j + 1))
                    .collect();
                (s, joints)
            })
            .collect()
    }

    /// The `ik` key of the JSON output.
    fn json(&self) -> Value {
        let shape = match &self.shape {
            Ok(shape) => *shape,
            Err(why) => return json!({ "class": null, "reason": why }),
        };
        let position = match shape.class {
            Class::SphericalWrist {
                position: Position::TwoIntersecting,
            } => Some("two intersecting"),
            Class::SphericalWrist {
                position: Position::TwoParallel,
            } => Some("two parallel"),
            Class::ThreeParallel => None,
        };
        let steps: Vec<Value> = self
            .arm_steps(shape)
            .iter()
            .map(|(s, joints)| {
                json!({ "subproblem": s.subproblem, "joints": joints, "gives": s.gives })
            })
            .collect();
        let idealised = (!self.snapped.is_empty()).then(|| {
            self.snapped
                .iter()
                .map(|v| json!({ "value": v.what, "from": v.from, "to": v.to }))
                .collect::<Vec<_>>()
        });
        json!({
            "class": shape.class.name(),
            "position": position,
            "reversed": shape.reversed,
            "free_joint": shape.free_joint.map(|j| j + 1),
            "steps": steps,
            "idealised": idealised,
            "reason": self.reason,
        })
    }

    /// The text section.
    fn text(&self) -> String {
        use std::fmt::Write as _;
        let shape = match &self.shape {
            Ok(shape) => *shape,
            Err(why) => {
                return format!(
                    "Closed-form IK: no decomposition, so no plan (`ik --method numeric` solves \
                     this arm).\n  Looked for: {LOOKED_FOR}.\n  Not found: {why}\n"
                );
            }
        };
        let mut s = String::from("Closed-form IK plan (`ik --method analytic`):\n");
        let _ = writeln!(s, "  class: {}", shape.class.name());
        let _ = match shape.free_joint {
            Some(j) => writeln!(
                s,
                "  free joint: {} (the redundancy parameter: its value is given, `ik --free \
                 VALUE`; the other six are solved)",
                j + 1
            ),
            None => writeln!(s, "  free joint: none"),
        };
        let map = plan::joint_map(shape, self.dof);
        let order: Vec<String> = map.iter().map(|j| (j + 1).to_string()).collect();
        let _ = if shape.reversed {
            writeln!(
                s,
                "  reversed: yes (solved from the tool towards the base, the target inverted: \
                 the 6R's joints 1-6 are joints {})",
                order.join(", ")
            )
        } else {
            writeln!(
                s,
                "  reversed: no (joints 1-6 of the 6R are joints {})",
                order.join(", ")
            )
        };
        let _ = writeln!(s, "  steps, in order (joints numbered as the arm's):");
        for (i, (step, joints)) in self.arm_steps(shape).iter().enumerate() {
            let list: Vec<String> = joints.iter().map(ToString::to_string).collect();
            let what = if joints.len() > 1 && step.subproblem == "SP1" {
                "the sum of joints"
            } else if joints.len() > 1 {
                "joints"
            } else {
                "joint"
            };
            let _ = writeln!(
                s,
                "    {}. {} gives {what} {}: {}",
                i + 1,
                step.subproblem,
                list.join(", "),
                step.gives
            );
        }
        let _ = writeln!(s, "  structure: {}", self.reason);
        if !self.snapped.is_empty() {
            let _ = writeln!(
                s,
                "  idealised: the exact structure has no plan, but the arm is within {} m and {} \
                 rad of one that has: the plan solves the idealised arm, and every branch is \
                 polished by Newton steps on this arm and kept only when it reaches the pose \
                 within {:e} m and rad. Values changed:",
                Tolerance::default().metres,
                Tolerance::default().radians,
                generated_kin::closed_form::POLISH_TOLERANCE
            );
            for v in &self.snapped {
                let _ = writeln!(s, "    {}: {} -> {}", v.what, v.from, v.to);
            }
        }
        s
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
    let snapped: Vec<Value> = r
        .snapped
        .iter()
        .map(|s| {
            json!({
                "joint": s.joint,
                "element": s.element,
                "component": s.component,
                "line": s.line,
                "column": s.column,
                "literal": s.literal,
                "snapped": s.snapped.value,
                "exact": s.snapped_text(),
                "change": s.change,
            })
        })
        .collect();
    let form = if w.is_some() {
        "the sum of the squared maximal minors of Jw (full_minors)"
    } else {
        "straight-line code: the sum of the squared maximal minors of J"
    };
    json!({
        "arm": r.arm,
        "dof": r.dof,
        "snapped": snapped,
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
