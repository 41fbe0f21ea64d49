use super::*;
use crate::parse::parse_text;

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
