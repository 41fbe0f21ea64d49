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

/// `det(J J^T)` of an analysis at `q`, from its factors' values and its maximal minors.
fn det_jjt(a: &Analysis, q: &[f64]) -> f64 {
    let g = a
        .factor_gradients()
        .expect("no overflow")
        .expect("every variable has a value");
    let (mut values, mut grad) = (vec![0.0; g.len()], vec![0.0; g.len() * q.len()]);
    g.eval(q, &mut values, &mut grad).expect("lengths fit");
    let w = a.wrist.as_ref().expect("a spherical wrist");
    w.full_minors
        .iter()
        .map(|m| {
            let v = m
                .value
                .factors
                .iter()
                .fold(m.value.constant.to_f64(), |acc, &(i, e)| {
                    acc * values[i].powi(e as i32)
                });
            v * v
        })
        .sum()
}

/// The general naming (joint by joint, frames after the motions) of a lowered table derives
/// the same analysis as the D-H naming: the same classes of conditions, the same wrist centre
/// (frame `i` after row `i` is frame `i + 1` after joint `i + 1`'s motion for a standard
/// table), and the same `det(J J^T)`.
#[test]
fn a_lowered_table_analysed_as_a_general_chain_gives_the_same_analysis() {
    let tables = [
        include_str!("../../../../generated-kin/arms/jaco2.dh"),
        include_str!("../../../../generated-kin/arms/puma560.dh"),
        include_str!("../../../../generated-kin/arms/iiwa14.dh"),
        "arm Mixed {
            convention: modified,
            joints: {
                j1: revolute { alpha: 0, a: 0, d: 0.3, theta: q + 0.4 },
                j2: revolute { alpha: -pi/2, a: 0.1, d: 0, theta: -q - pi/2 },
                j3: prismatic { alpha: 1.2, a: 0.05, d: q + 0.2, theta: 0.3 },
                j4: revolute { alpha: 0, a: 0, d: 0.25, theta: q },
                j5: revolute { alpha: -pi/2, a: 0, d: 0, theta: q + 1.0 },
                j6: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            },
        }",
    ];
    for text in tables {
        let table = parse_text(text).expect("table parses");
        let dh = analyse(&table).expect("analysis");
        let chain = crate::joints::JointChain::from_dh(&table);
        let general = analyse_chain(&chain).expect("analysis");
        let classes = |a: &Analysis| {
            let mut c: Vec<Class> = a.conditions.iter().map(|c| c.class).collect();
            c.sort();
            c
        };
        assert_eq!(classes(&dh), classes(&general), "{}", table.name);
        assert_eq!(dh.factors.len(), general.factors.len(), "{}", table.name);
        let (wd, wg) = (dh.wrist.as_ref(), general.wrist.as_ref());
        let shift = usize::from(table.convention == crate::model::Convention::Standard);
        assert_eq!(
            wd.map(|w| w.centre_frame + shift),
            wg.map(|w| w.centre_frame),
            "{}",
            table.name
        );
        let mut rng = dh_core::rng::XorShift::new(7);
        for _ in 0..20 {
            let q: Vec<f64> = (0..table.dof()).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let (a, b) = (det_jjt(&dh, &q), det_jjt(&general, &q));
            assert!(
                (a - b).abs() <= 1e-12 * a.abs().max(1e-6),
                "{}: {a} vs {b} at {q:?}",
                table.name
            );
        }
    }
}
