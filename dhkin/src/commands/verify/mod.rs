//! `dhkin verify`: the run-time property checks of one arm ([`verify::checks`]), one line a
//! property, exit status 1 when any fails; with `--against FILE`, whether two descriptions are
//! the same arm ([`against`]).

mod against;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use dh_codegen::geometry::Structure;
use generated_kin::closed_form::{PlanShape, distance};
use generated_kin::{DynChain, Pose, SingularityInfo};
use verify::checks::{self, DhRows, IkCandidate, Outcome, Subject};

use crate::arms::Model;
use crate::derived::DerivedTable;
use crate::error::Error;
use crate::source::{Arm, ArmSource, Description};

/// The long help of the command: properties, formats and exit status.
pub const VERIFY_FORMATS: &str = "\
Checks what runs at run time for the arm: the generic D-H chain (fk and Jacobian) against the
D-H product composed from its definition, central differences and dual numbers; for --arm, the
generated code against the chain; the singularity predicates derived for the table (as the
`arm!` macro derives them) against the SVD and the LU determinant of the chain's Jacobian; and
the interpreted closed-form IK plan's round trip where the table has one. A --urdf source is
checked the same way on its chain (without the D-H product, which it has none of).

Configurations: uniform within the limits, at the limits, and on and near the derived singular
set (each condition driven to zero by Gauss-Newton), --cases of each kind, from a fixed seed.

Properties (worst: the largest error, unless said otherwise):
  fk_rotation_orthonormal              max |R R^T - I|, |det R - 1|            <= 1e-12
  fk_equals_dh_product                 fk against the composed D-H product    <= 1e-12
  jacobian_equals_central_differences  step 1e-6                               <= 1e-6
  jacobian_equals_dual_numbers         derivatives of the D-H product          <= 1e-12
  fk_jacobian_equals_fk_and_jacobian                                           <= 1e-12
  generated_equals_generic_chain       --arm only: generated fk and Jacobian   <= 1e-12
  det_jjt_equals_numeric_determinant   |derived - LU| / (|LU| + 1e-4)          <= 1e-9
  conditions_lose_rank                 sigma_min where a condition holds       <= 1e-9
  class_distance_zero_on_conditions    the nearest class's distance there     <= 1e-9
  full_rank_away_from_conditions       worst: the smallest sigma_min with no
                                       condition within 0.1                    >= 1e-6
  ik_solutions_reach_the_pose          pose error (m, rad) of every solution   <= 1e-9
  ik_recovers_the_configuration        distance of the nearest solution        <= 1e-6
                                       (both where sigma_min >= 1e-3)
The condition properties need a spherical wrist, the IK ones a closed-form plan; properties
that do not apply are left out (the text output says why for the IK).

Output:
  text:   one line a property: PASS or FAIL, the name, the cases, the worst value, and for a
          failure the counterexample (the configuration of the worst case, radians / metres).
  --json: one object a line: {\"property\": \"...\", \"cases\": n, \"passed\": bool,
          \"worst\": x, \"counterexample\": [...] or null} (worst null if a case gave NaN).

With --against FILE (a .dh table, or a .urdf whose chain --against-base and --against-tip
choose as --base and --tip do, told by the extension): whether the two describe the
same arm: equal joint counts and kinds, and fk_against(sign * q + offset) = base * fk(q) * tool
for fitted constant base and tool transforms and per-joint signs and offsets (least squares on
12 configurations, then every one of max(--cases, 12) checked to 1e-9 m and rad). The first
joint's offset is the base's and the last joint's the tool's, so both are reported as 0.
  text:   same arm yes/no, the fitted `base:` and `tool:` as table expressions, the largest
          errors, the joint map (j2: q + 1.5707963267948966, j3: -q ...), and when they differ
          the first joint whose axes differ (both in the other arm's base frame).
  --json: one object: {\"same_arm\": bool, \"base\": [[4x4]], \"tool\": [[4x4]],
          \"max_position_error_m\": x, \"max_orientation_error_rad\": x, \"joint_map\":
          [{\"sign\": 1 or -1, \"offset\": x}, ..], \"first_different_joint\": null or
          {\"joint\": n, \"source_axis\": {\"point\", \"direction\"}, \"against_axis\": ..},
          \"reason\": null or why no fit was tried (joint counts or kinds differ)}.
  Exit status 0 for the same arm, 1 otherwise.

Exit status: 0 when every property passes, 1 when any fails (or for I/O errors), 2 for bad
input.";

/// Arguments of `verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    #[command(flatten)]
    pub arm: ArmSource,
    /// Configurations of each kind (uniform, at the limits, singular).
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub cases: usize,
    /// JSON output: one object a property, one a line.
    #[arg(long)]
    pub json: bool,
    /// Instead of the properties: whether this `.dh` table or `.urdf` (told by the extension)
    /// describes the same arm (up to base and tool transforms, joint signs and offsets), on
    /// --cases configurations.
    #[arg(long, value_name = "FILE")]
    pub against: Option<PathBuf>,
    /// The link the --against URDF's chain starts at (default: its root link).
    #[arg(long, value_name = "LINK", requires = "against")]
    pub against_base: Option<String>,
    /// The link the --against URDF's chain ends at (default: its single leaf below
    /// --against-base).
    #[arg(long, value_name = "LINK", requires = "against")]
    pub against_tip: Option<String>,
}

/// Runs `verify` with `args`, writing to `out`.
pub fn run(args: &VerifyArgs, out: &mut impl Write) -> Result<ExitCode, Error> {
    if args.cases == 0 {
        return Err(Error::input("--cases: give at least 1"));
    }
    let description = args.arm.description()?;
    if let Some(other) = &args.against {
        let other = against::description(
            other,
            args.against_base.as_deref(),
            args.against_tip.as_deref(),
        )?;
        return against::run(&description, &other, args.cases, args.json, out);
    }
    let generated = match args.arm.resolve()? {
        Arm::Bundled(arm) => Some(arm.model()),
        Arm::Table(_) | Arm::Urdf(_) => None,
    };
    let subject = Source::new(&description, generated)?;
    let no_plan = subject.plan.as_ref().err().map(String::as_str);
    let passed = report(&subject, no_plan, args.cases, args.json, out)?;
    Ok(if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Checks `subject` and writes one line a property (and, as text, why there is no IK round
/// trip); whether all passed.
fn report(
    subject: &dyn Subject,
    no_plan: Option<&str>,
    cases: usize,
    json: bool,
    out: &mut impl Write,
) -> Result<bool, Error> {
    // A fixed seed: runs are reproducible.
    let outcomes = checks::check(subject, cases, generated_kin::rng::DEFAULT_SEED);
    if !json {
        let chain = subject.chain();
        writeln!(out, "arm {} ({} joints)", chain.name(), chain.dof()).map_err(Error::stdout)?;
    }
    for o in &outcomes {
        let line = if json { json_line(o) } else { text_line(o) };
        writeln!(out, "{line}").map_err(Error::stdout)?;
    }
    if let (false, Some(why)) = (json, no_plan) {
        writeln!(out, "(no IK round trip: {why})").map_err(Error::stdout)?;
    }
    Ok(outcomes.iter().all(|o| o.passed))
}

/// One outcome as JSON, its keys in the documented order.
fn json_line(o: &Outcome) -> String {
    let number = |x: f64| serde_json::Value::from(x).to_string();
    let counterexample = match &o.counterexample {
        Some(q) => format!(
            "[{}]",
            q.iter().map(|&x| number(x)).collect::<Vec<_>>().join(",")
        ),
        None => "null".to_owned(),
    };
    format!(
        "{{\"property\":{},\"cases\":{},\"passed\":{},\"worst\":{},\"counterexample\":{}}}",
        serde_json::Value::from(o.property),
        o.cases,
        o.passed,
        number(o.worst),
        counterexample
    )
}

fn text_line(o: &Outcome) -> String {
    let verdict = if o.passed { "PASS" } else { "FAIL" };
    let mut line = format!(
        "{verdict} {:<38}{:>6} cases   worst {:.3e}",
        o.property, o.cases, o.worst
    );
    if let Some(q) = &o.counterexample {
        let q: Vec<String> = q.iter().map(|x| x.to_string()).collect();
        line.push_str(&format!("   at [{}]", q.join(", ")));
    }
    line
}

/// The closed-form solver of a plan, for any joint count.
type Solver = Box<dyn Fn(&Pose<f64>, &[f64]) -> Result<Vec<IkCandidate>, String>>;

/// The arm checked: its table's derived model, the generated code of a bundled arm, and the
/// interpreted IK plan (or why there is none).
struct Source {
    derived: DerivedTable,
    generated: Option<Box<dyn Model>>,
    plan: Result<Solver, String>,
}

impl Source {
    fn new(description: &Description, generated: Option<Box<dyn Model>>) -> Result<Source, Error> {
        Ok(Source {
            derived: DerivedTable::new(description)?,
            generated,
            plan: plan(description),
        })
    }
}

/// The arm's closed-form plan as [`Structure::plan_shape`] names it (6 or 7 joints).
fn plan(description: &Description) -> Result<Solver, String> {
    let shape = Structure::of_chain(&description.chain).plan_shape()?;
    match description.dof() {
        6 => solver::<6>(description, shape),
        7 => solver::<7>(description, shape),
        n => Err(format!(
            "closed-form plans take 6 or 7 joints, this arm has {n}"
        )),
    }
}

fn solver<const N: usize>(description: &Description, shape: PlanShape) -> Result<Solver, String> {
    let chain = description.arm_chain::<N>().map_err(|e| e.to_string())?;
    let plan = crate::plan::checked(&chain, shape)?;
    Ok(Box::new(move |target, reference| {
        let reference: &[f64; N] = reference
            .try_into()
            .map_err(|_| format!("expected {N} joint values"))?;
        let free = plan.free_joint().map(|j| reference[j]);
        let solutions = plan
            .solve(target, free, Some(reference))
            .map_err(|e| e.to_string())?;
        Ok(solutions
            .iter()
            .filter(|s| s.exact)
            .map(|s| IkCandidate {
                q: s.q.to_vec(),
                distance: distance(&s.q, reference),
            })
            .collect())
    }))
}

impl Subject for Source {
    fn chain(&self) -> &DynChain {
        self.derived.chain()
    }

    fn dh_rows(&self) -> Option<&DhRows> {
        self.derived.dh_rows()
    }

    fn generated(&self, q: &[f64]) -> Option<(Pose<f64>, Vec<f64>)> {
        let model = self.generated.as_ref()?;
        let pose = model.fk(q).ok()?;
        let mut jacobian = Vec::with_capacity(6 * q.len());
        model.jacobian_into(q, &mut jacobian).ok()?;
        Some((pose, jacobian))
    }

    fn singularity_info(&self) -> Option<&SingularityInfo> {
        self.derived.singularity_info()
    }

    fn factors(&self, q: &[f64], values: &mut [f64], gradients: &mut [f64]) -> bool {
        self.derived.factors(q, values, gradients)
    }

    fn det_jjt(&self, q: &[f64]) -> Option<f64> {
        self.derived.det_jjt(q)
    }

    fn ik(
        &self,
        target: &Pose<f64>,
        reference: &[f64],
    ) -> Option<Result<Vec<IkCandidate>, String>> {
        self.plan
            .as_ref()
            .ok()
            .map(|solve| solve(target, reference))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arms::ArmName;

    fn source(text: &str, generated: Option<Box<dyn Model>>) -> Source {
        let table = crate::table::parse("test.dh", text)
            .and_then(|t| Source::new(&Description::of_table("test.dh".to_owned(), t), generated));
        match table {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    }

    fn run_report(subject: &dyn Subject, json: bool) -> (bool, Vec<String>) {
        let mut out = Vec::new();
        let passed = report(subject, None, 8, json, &mut out);
        let text = String::from_utf8_lossy(&out).into_owned();
        match passed {
            Ok(p) => (p, text.lines().map(str::to_owned).collect()),
            Err(e) => panic!("{e}"),
        }
    }

    /// The PUMA 560's generated code checked against a chain with one wrong length: the
    /// property that compares them fails, with the worst configuration.
    #[test]
    fn a_broken_chain_fails_with_a_counterexample() {
        let text = ArmName::Puma560
            .table_text()
            .replace("a: 0.4318", "a: 0.4319");
        assert_ne!(text, ArmName::Puma560.table_text());
        let broken = source(&text, Some(ArmName::Puma560.model()));
        let (passed, lines) = run_report(&broken, true);
        assert!(!passed, "{lines:?}");
        let failed: Vec<serde_json::Value> = lines
            .iter()
            .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
            .filter(|v| v["passed"] == false)
            .collect();
        assert_eq!(failed.len(), 1, "{lines:?}");
        assert_eq!(failed[0]["property"], "generated_equals_generic_chain");
        assert!(
            failed[0]["worst"].as_f64().is_some_and(|w| w > 1e-5),
            "{failed:?}"
        );
        let q = failed[0]["counterexample"].as_array().map(Vec::len);
        assert_eq!(q, Some(6), "{failed:?}");
        // The same table on its own is consistent: every property passes.
        let (passed, lines) = run_report(&source(&text, None), false);
        assert!(passed, "{lines:?}");
        assert!(
            lines.iter().skip(1).all(|l| l.starts_with("PASS")),
            "{lines:?}"
        );
    }

    /// A subject whose derived `det(J J^T)` is off by one part in a million.
    struct Perturbed(Source);

    impl Subject for Perturbed {
        fn chain(&self) -> &DynChain {
            self.0.chain()
        }
        fn singularity_info(&self) -> Option<&SingularityInfo> {
            self.0.singularity_info()
        }
        fn factors(&self, q: &[f64], values: &mut [f64], gradients: &mut [f64]) -> bool {
            self.0.factors(q, values, gradients)
        }
        fn det_jjt(&self, q: &[f64]) -> Option<f64> {
            self.0.det_jjt(q).map(|d| d * (1.0 + 1e-6))
        }
        fn ik(
            &self,
            target: &Pose<f64>,
            reference: &[f64],
        ) -> Option<Result<Vec<IkCandidate>, String>> {
            self.0.ik(target, reference)
        }
    }

    #[test]
    fn a_perturbed_predicate_fails() {
        let perturbed = Perturbed(source(ArmName::Puma560.table_text(), None));
        let (passed, lines) = run_report(&perturbed, false);
        assert!(!passed, "{lines:?}");
        let failed: Vec<&String> = lines.iter().filter(|l| l.starts_with("FAIL")).collect();
        assert_eq!(failed.len(), 1, "{lines:?}");
        assert!(
            failed[0].contains("det_jjt_equals_numeric_determinant") && failed[0].contains(" at ["),
            "{failed:?}"
        );
    }
}
