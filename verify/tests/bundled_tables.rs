//! The bundled tables through the compiler's public API: what the parser reads from them, the
//! singularity analysis and the report. (dh-codegen's own tests use tables of their own; the
//! bundled ones live in `generated-kin/arms/`, which this crate may read.)

use dh_codegen::derive::singular::{Analysis, analyse};
use dh_codegen::model::{Convention, DhTable, Elementary, JointKind, Value};
use dh_codegen::parse::parse_text;
use dh_codegen::report::Report;
use generated_kin::arms::{Jaco2, Panda, Puma560};
use std::f64::consts::PI;

/// A bundled table's text (`TABLE_TEXT` of its arm), parsed.
fn table(text: &str) -> DhTable {
    parse_text(text).unwrap_or_else(|e| panic!("a bundled table does not parse:\n{e}"))
}

fn report(text: &str) -> Report {
    Report::new(&dh_codegen::compile(&table(text)))
}

fn pi(p: i64, q: i64) -> Value {
    Value::pi_fraction(p, q)
}

#[test]
fn jaco2() {
    let t = table(Jaco2::TABLE_TEXT);
    assert_eq!(t.name, "Jaco2");
    assert_eq!(t.convention, Convention::Standard);
    assert_eq!(t.dof(), 7);
    let names: Vec<&str> = t.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2", "j3", "j4", "j5", "j6", "j7"]);
    for j in &t.joints[..6] {
        assert_eq!(j.alpha.pi_multiple, Some((1, 2)), "{}", j.name);
        assert_eq!(j.alpha, pi(1, 2));
    }
    assert_eq!(t.joints[6].alpha.pi_multiple, Some((1, 1)));
    let d: Vec<f64> = t.joints.iter().map(|j| j.d.value).collect();
    assert_eq!(d, [-0.2755, 0.0, -0.41, -0.0098, -0.3111, 0.0, -0.2638]);
    for j in &t.joints {
        assert_eq!(j.kind, JointKind::Revolute);
        assert_eq!(j.a, Value::ZERO);
        assert_eq!(j.theta, Value::ZERO, "theta: q has a zero offset");
        assert_eq!(j.d.pi_multiple.is_some(), j.d.value == 0.0);
    }
    let lim = |i: usize| t.joints[i].limits.map(|l| (l.lower, l.upper));
    assert_eq!(lim(0), None);
    assert_eq!(lim(1).map(|l| l.0), Some(49.0 * PI / 180.0));
    // Degrees go through the exact form (295/180 = 59/36), so compare within an ulp or two.
    let deg = |d: f64| d * PI / 180.0;
    for (i, lo, hi) in [(1, 49.0, 311.0), (3, 32.0, 328.0), (5, 65.0, 295.0)] {
        let (l, u) = lim(i).unwrap_or((f64::NAN, f64::NAN));
        assert!(
            (l - deg(lo)).abs() < 1e-15 && (u - deg(hi)).abs() < 1e-15,
            "{i}: {l} {u}"
        );
        assert_eq!(u, Value::pi_fraction(hi as i64, 180).value);
    }
    assert_eq!(lim(2), None);
    assert_eq!(t.base.factors, [Elementary::RotY(pi(1, 1))]);
    assert_eq!(t.tool.factors, [Elementary::RotZ(pi(1, 2))]);
}

#[test]
fn panda() {
    let t = table(Panda::TABLE_TEXT);
    assert_eq!(t.name, "Panda");
    assert_eq!(t.convention, Convention::Modified);
    assert_eq!(t.dof(), 7);
    assert!(t.base.is_identity());
    assert_eq!(
        t.tool.factors,
        [Elementary::Trans([
            Value::ZERO,
            Value::ZERO,
            Value::number(0.107)
        ])]
    );
    assert_eq!(t.joints[1].alpha.pi_multiple, Some((-1, 2)));
    assert_eq!(t.joints[0].alpha, Value::ZERO);
    assert_eq!(t.joints[3].a.value, 0.0825);
    assert_eq!(t.joints[3].a.pi_multiple, None);
    assert_eq!(t.joints[4].a.value, -0.0825);
    assert_eq!(t.joints[0].d.value, 0.333);
    let l = t.joints[3].limits.map(|l| (l.lower, l.upper));
    assert_eq!(l, Some((-3.0718, -0.0698)));
}

#[test]
fn puma560() {
    let t = table(Puma560::TABLE_TEXT);
    assert_eq!(t.name, "Puma560");
    assert_eq!(t.convention, Convention::Standard);
    assert_eq!(t.dof(), 6);
    assert!(t.base.is_identity() && t.tool.is_identity());
    assert_eq!(t.joints[1].a.value, 0.4318);
    assert_eq!(t.joints[2].d.value, 0.15005);
    assert_eq!(t.joints[2].alpha, pi(-1, 2));
    let l = t.joints[0].limits.map(|l| (l.lower, l.upper));
    assert_eq!(l, Some((-160.0 * PI / 180.0, 160.0 * PI / 180.0)));
}

fn print(a: &Analysis) {
    for (i, f) in a.factors.iter().enumerate() {
        eprintln!(
            "F{i}: {} (joints {:?}, bound {})",
            f.text, f.joints, f.bound
        );
    }
    if let Some(w) = &a.wrist {
        eprintln!(
            "centre frame {}, expressed in frame {}",
            w.centre_frame, w.frame
        );
        for m in &w.minors {
            eprintln!("minor {:?} = {}", m.columns, a.factored_text(&m.value));
        }
        eprintln!("det J22 = {}", a.factored_text(&w.det_j22));
        for m in &w.full_minors {
            eprintln!("6x6 {:?} = {}", m.columns, a.factored_text(&m.value));
        }
    }
    for c in &a.conditions {
        let names: Vec<_> = c
            .factors
            .iter()
            .map(|&i| a.factors[i].text.clone())
            .collect();
        eprintln!("{:?}: {}", c.class, names.join(" = 0, "));
    }
}

#[test]
fn jaco2_analysis() {
    let t = std::time::Instant::now();
    let a = analyse(&table(Jaco2::TABLE_TEXT)).expect("analysis");
    eprintln!("took {:?}", t.elapsed());
    print(&a);
    assert!(a.wrist.is_some());
}

#[test]
fn puma_and_panda() {
    let a = analyse(&table(Puma560::TABLE_TEXT)).expect("analysis");
    print(&a);
    assert!(a.wrist.is_some());
    let a = analyse(&table(Panda::TABLE_TEXT)).expect("analysis");
    assert!(a.wrist.is_none());
}

#[test]
fn jaco2_report() {
    let r = report(Jaco2::TABLE_TEXT);
    let w = r.wrist.as_ref().expect("a spherical wrist");
    assert_eq!(w.minors.len(), 4);
    let reason = w.minors[0].identically_zero.as_deref().unwrap_or_default();
    assert!(reason.contains("meet in one point"), "{reason}");
    assert!(w.minors[1..].iter().all(|m| m.identically_zero.is_none()));
    assert_eq!(w.det_j22, "s6");
    let text = r.to_string();
    assert!(text.contains("boundary  s4 = 0"), "{text}");
    assert!(text.contains("d3 = -0.41"), "{text}");
}

#[test]
fn panda_and_puma_reports() {
    let r = report(Panda::TABLE_TEXT);
    assert!(r.wrist.is_none() && r.analysed);
    assert!(r.to_string().contains("Spherical wrist: no"));
    let r = report(Puma560::TABLE_TEXT);
    let w = r.wrist.as_ref().expect("a spherical wrist");
    assert_eq!(w.minors.len(), 1);
    assert_eq!(w.full_minors.len(), 1);
}

/// The plan each bundled arm's detected structure maps to: the shape the runtime solves.
#[test]
fn plan_shapes_of_the_bundled_arms() {
    use dh_codegen::geometry::Structure;
    use generated_kin::arms::{Iiwa14, Ur5};
    use generated_kin::closed_form::{Class, PlanShape, Position};
    let shape = |text: &str| Structure::of_table(&table(text)).plan_shape();
    let wrist = |position| Class::SphericalWrist { position };
    let expect = [
        (
            Jaco2::TABLE_TEXT,
            wrist(Position::TwoIntersecting),
            false,
            Some(2),
        ),
        (
            Iiwa14::TABLE_TEXT,
            wrist(Position::TwoIntersecting),
            false,
            Some(2),
        ),
        (
            Panda::TABLE_TEXT,
            wrist(Position::TwoIntersecting),
            true,
            Some(6),
        ),
        (Ur5::TABLE_TEXT, Class::ThreeParallel, false, None),
    ];
    for (text, class, reversed, free_joint) in expect {
        assert_eq!(
            shape(text),
            Ok(PlanShape {
                class,
                reversed,
                free_joint
            }),
            "{}",
            table(text).name
        );
    }
    let puma = shape(Puma560::TABLE_TEXT).unwrap();
    assert!(matches!(puma.class, Class::SphericalWrist { .. }) && !puma.reversed);
    assert_eq!(puma.free_joint, None);
}
