//! Well-formed but degenerate tables: the macro accepts them, the generated code is total, and
//! the derived `det(J J^T)` says what the arm is (singular everywhere).

use proptest::prelude::*;
use verify::numeric::central_jacobian;
use verify::strategies::{any_config, cases};

generated_kin::arm! {
    // Every length zero: the tool never leaves the base's origin.
    arm AllZero {
        convention: standard,
        joints: {
            j1: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j2: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j3: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j4: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j5: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            j6: revolute { alpha: 0,    a: 0, d: 0, theta: q },
        },
    }
}

generated_kin::arm! {
    // Joint 2 turns about the same axis as joint 1 (alpha = 0, a = 0): two equal columns, so
    // the six joints span five directions at most.
    arm RepeatedAxis {
        convention: standard,
        joints: {
            j1: revolute { alpha: 0,    a: 0,   d: 0.1, theta: q },
            j2: revolute { alpha: pi/2, a: 0,   d: 0.2, theta: q },
            j3: revolute { alpha: 0,    a: 0.4, d: 0,   theta: q },
            j4: revolute { alpha: pi/2, a: 0,   d: 0,   theta: q },
            j5: revolute { alpha: -pi/2, a: 0,  d: 0.3, theta: q },
            j6: revolute { alpha: 0,    a: 0,   d: 0.1, theta: q },
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn all_zero_lengths(q in any_config::<6>()) {
        let (pose, jac) = AllZero::fk_jacobian(&q);
        prop_assert_eq!(pose.translation, [0.0; 3]);
        for row in &jac[..3] {
            prop_assert!(row.iter().all(|&v| v == 0.0), "linear rows vanish");
        }
        prop_assert!(AllZero::det_jjt(&q).abs() < 1e-24);
        let numeric = central_jacobian(AllZero::fk, &q, 1e-6);
        for r in 0..6 {
            for c in 0..6 {
                prop_assert!((jac[r][c] - numeric[r][c]).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn repeated_axis(q in any_config::<6>()) {
        let jac = RepeatedAxis::jacobian(&q);
        for row in &jac {
            prop_assert!((row[0] - row[1]).abs() < 1e-15, "joints 1 and 2 share their axis");
        }
        prop_assert!(RepeatedAxis::det_jjt(&q).abs() < 1e-20, "{}", RepeatedAxis::det_jjt(&q));
        prop_assert!(RepeatedAxis::fk(&q).to_row_major().iter().all(|x| x.is_finite()));
    }
}

#[test]
fn the_analysis_says_the_zero_length_arm_is_singular_everywhere() {
    // Every axis passes through the origin, which is therefore a wrist centre; every maximal
    // minor of the wrist-centre Jacobian is identically zero, and the analysis says so instead
    // of listing conditions.
    let (zero, jaco2) = std::hint::black_box((
        &AllZero::SINGULARITY,
        &generated_kin::arms::Jaco2::SINGULARITY,
    ));
    assert!(zero.spherical_wrist);
    assert!(zero.structurally_singular);
    assert!(zero.conditions.is_empty());
    assert!(
        !jaco2.structurally_singular,
        "a real arm is singular only on its conditions"
    );
}
