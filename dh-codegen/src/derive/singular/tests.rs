use super::*;
use crate::parse::parse_text;

fn table(name: &str) -> DhTable {
    let path = format!(
        "{}/../generated-kin/arms/{name}.dh",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).expect("bundled table");
    parse_text(&text).expect("bundled table parses")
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
    let a = analyse(&table("jaco2")).expect("analysis");
    eprintln!("took {:?}", t.elapsed());
    print(&a);
    assert!(a.wrist.is_some());
}

#[test]
fn puma_and_panda() {
    let a = analyse(&table("puma560")).expect("analysis");
    print(&a);
    assert!(a.wrist.is_some());
    let a = analyse(&table("panda")).expect("analysis");
    assert!(a.wrist.is_none());
}

#[test]
fn every_vanishing_minor_says_why() {
    // Three parallel shoulder axes, then an offset joint 4 whose axis passes through the
    // wrist centre, then a spherical wrist.
    let text = "arm Planar {
        convention: standard,
        joints: {
            j1: revolute { alpha: 0, a: 0.3, d: 0, theta: q },
            j2: revolute { alpha: 0, a: 0.3, d: 0, theta: q },
            j3: revolute { alpha: 0, a: 0.2, d: 0, theta: q },
            j4: revolute { alpha: pi/2, a: 0, d: 0.1, theta: q },
            j5: revolute { alpha: -pi/2, a: 0, d: 0, theta: q },
            j6: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j7: revolute { alpha: 0, a: 0, d: 0.1, theta: q },
        },
    }";
    let a = analyse(&parse_text(text).expect("table parses")).expect("analysis");
    let w = a.wrist.as_ref().expect("a spherical wrist");
    let why: Vec<_> = w.minors.iter().map(|m| m.vanishing).collect();
    assert_eq!(
        why,
        [
            Some(Vanishing::ParallelAxes),
            Some(Vanishing::CentreOnAxis(3)),
            Some(Vanishing::CentreOnAxis(3)),
            Some(Vanishing::CentreOnAxis(3)),
        ]
    );
    // W4..W7 hold the three wrist columns: each is M_k * det(J22).
    let full: Vec<_> = w.full_minors.iter().map(|m| m.vanishing).collect();
    assert_eq!(full[..3], [Some(Vanishing::DependentColumns); 3]);
    assert_eq!(
        full[3..],
        (0..4)
            .map(|k| Some(Vanishing::ArmMinorTimesWrist(k)))
            .collect::<Vec<_>>()
    );

    // A JACO2-like arm: the shoulder axes meet in one point, which takes W4 (columns
    // 1,2,3,5,6,7) with it.
    let text = "arm Shoulder {
        convention: standard,
        joints: {
            j1: revolute { alpha: -pi/2, a: 0, d: 0.3, theta: q },
            j2: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j3: revolute { alpha: -pi/2, a: 0, d: 0.4, theta: q },
            j4: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j5: revolute { alpha: -pi/2, a: 0, d: 0.3, theta: q },
            j6: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j7: revolute { alpha: 0, a: 0, d: 0.1, theta: q },
        },
    }";
    let a = analyse(&parse_text(text).expect("table parses")).expect("analysis");
    let w = a.wrist.as_ref().expect("a spherical wrist");
    assert_eq!(w.minors[0].vanishing, Some(Vanishing::AxesMeet));
    assert!(w.minors[1..].iter().all(|m| m.vanishing.is_none()));
    let full: Vec<_> = w.full_minors.iter().map(|m| m.vanishing).collect();
    let mut expected = [None; 7];
    expected[3] = Some(Vanishing::ArmMinorTimesWrist(0));
    assert_eq!(full, expected);
}
