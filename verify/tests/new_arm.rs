//! Adding an arm: a table file in this crate (not in generated-kin) and one macro line give a
//! working type; and an inline table does too.

use generated_kin::{Chain, Kinematics};
use proptest::prelude::*;
use verify::numeric::central_jacobian;
use verify::strategies::{any_config, cases};

generated_kin::arm!(file = "arms/scara.dh");

generated_kin::arm! {
    arm Planar2 {
        convention: modified,
        joints: {
            j1: revolute { alpha: 0, a: 0,   d: 0, theta: q },
            j2: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
        },
        tool: trans(0.5, 0, 0),
    }
}

#[test]
fn planar_arm_has_its_closed_form() {
    let q = [0.4, -1.1];
    let p = Planar2::fk(&q).translation;
    let want = [
        0.4f64.cos() + 0.5 * (0.4f64 - 1.1).cos(),
        0.4f64.sin() + 0.5 * (0.4f64 - 1.1).sin(),
        0.0,
    ];
    for k in 0..3 {
        assert!((p[k] - want[k]).abs() < 1e-15);
    }
    assert_eq!(Planar2::DOF, 2);
    assert_eq!(Planar2.name(), "Planar2");
}

#[test]
fn scara_table_is_read_from_its_file() {
    assert_eq!(
        Scara::TABLE.joint_names,
        ["shoulder", "elbow", "quill", "wrist"]
    );
    let quill = Scara::TABLE.limits[2].map(|l| (l.lower, l.upper));
    assert_eq!(quill, Some((0.0, 0.2)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn scara_matches_the_generic_chain_and_differences(q in any_config::<4>()) {
        let chain = Chain::new(&Scara::TABLE);
        let (p, j) = Scara::fk_jacobian(&q);
        let (pr, jr) = chain.fk_jacobian(&q);
        for (a, b) in p.to_row_major().iter().zip(pr.to_row_major().iter()) {
            prop_assert!((a - b).abs() < 1e-12);
        }
        let numeric = central_jacobian(Scara::fk, &q, 1e-6);
        for r in 0..6 {
            for c in 0..4 {
                prop_assert!((j[r][c] - jr[r][c]).abs() < 1e-12);
                prop_assert!((j[r][c] - numeric[r][c]).abs() < 1e-6);
            }
        }
    }
}
