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
