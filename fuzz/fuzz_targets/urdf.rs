//! The URDF reader and lowering on arbitrary text (seeded with the real descriptions of
//! `dh-codegen/tests/urdf/`): parsing, chain selection, lowering and snapping never panic, and
//! every error and snapped value formats.
#![no_main]

use dh_codegen::geometry::JointModel;
use dh_codegen::urdf::{Snap, Urdf};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let urdf = match Urdf::parse(text) {
        Ok(urdf) => urdf,
        Err(e) => {
            assert!(e.line >= 1 && e.column >= 1, "{e}");
            let _ = e.to_string();
            return;
        }
    };
    let root = urdf.root().to_owned();
    // The default tip, and each leaf (bounded: a fuzzed tree may have thousands).
    let tips: Vec<Option<String>> = std::iter::once(None)
        .chain(urdf.leaves().into_iter().take(4).map(|l| Some(l.to_owned())))
        .collect();
    for tip in &tips {
        for snap in [Snap::default(), Snap::Off, Snap::Tolerance(0.1)] {
            match urdf.chain(Some(&root), tip.as_deref(), snap) {
                Ok(arm) => {
                    assert!(arm.chain.dof() >= 1);
                    for s in &arm.snapped {
                        assert!(s.change.is_finite() && s.change.abs() <= 0.1, "{s}");
                        let _ = s.to_string();
                    }
                    for joint in &arm.chain.joints {
                        if let Some(l) = joint.limits {
                            assert!(l.lower <= l.upper);
                        }
                    }
                    // The exact geometry takes any lowered chain (or says why not).
                    if arm.chain.dof() <= 8 {
                        let _ = JointModel::from_chain(&arm.chain);
                    }
                }
                Err(e) => {
                    let _ = e.to_string();
                }
            }
        }
    }
});
