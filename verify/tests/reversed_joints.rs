//! Reversed joints (`theta: -q + offset`, `d: -q + offset`): an arm with some joints reversed is
//! the same arm as its twin without, at the configuration with those joints negated. Checked
//! for the emitted `fk` and `jacobian` (columns of reversed joints negated), the generic chain,
//! the derived singularity predicate and the closed-form plan.

// A test's unwrap is its assertion.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use dh_codegen::geometry::Structure;
use generated_kin::closed_form::Plan;
use generated_kin::{Chain, Kinematics};
use proptest::prelude::*;
use verify::strategies::{any_config, cases};

/// The PUMA 560 with joints 2, 4 and 6 turning the other way, joints 4 and 6 offset.
const REVERSED: &str = include_str!("../arms/puma560_reversed.dh");

generated_kin::arm!(file = "arms/puma560_reversed.dh");

generated_kin::arm! {
    arm PumaForward {
        convention: standard,
        joints: {
            j1: revolute { alpha: pi/2,  a: 0,      d: 0,       theta: q },
            j2: revolute { alpha: 0,     a: 0.4318, d: 0,       theta: q },
            j3: revolute { alpha: -pi/2, a: 0.0203, d: 0.15005, theta: q },
            j4: revolute { alpha: pi/2,  a: 0,      d: 0.4318,  theta: q + pi/2 },
            j5: revolute { alpha: -pi/2, a: 0,      d: 0,       theta: q },
            j6: revolute { alpha: 0,     a: 0,      d: 0,       theta: q + pi/6 },
        },
    }
}

// A modified-D-H arm with a reversed prismatic joint, and its twin.
generated_kin::arm! {
    arm SlideReversed {
        convention: modified,
        joints: {
            j1: revolute  { alpha: 0,     a: 0,   d: 0.2,     theta: -q },
            j2: prismatic { alpha: -pi/2, a: 0.1, d: 0.3 - q, theta: 0 },
            j3: revolute  { alpha: pi/2,  a: 0,   d: 0.05,    theta: q },
        },
        tool: trans(0, 0, 0.1),
    }
}

generated_kin::arm! {
    arm SlideForward {
        convention: modified,
        joints: {
            j1: revolute  { alpha: 0,     a: 0,   d: 0.2,     theta: q },
            j2: prismatic { alpha: -pi/2, a: 0.1, d: q + 0.3, theta: 0 },
            j3: revolute  { alpha: pi/2,  a: 0,   d: 0.05,    theta: q },
        },
        tool: trans(0, 0, 0.1),
    }
}

/// `q` with the entries of `reversed` negated.
fn flip<const N: usize>(q: &[f64; N], reversed: &[usize]) -> [f64; N] {
    let mut out = *q;
    for &j in reversed {
        out[j] = -out[j];
    }
    out
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

fn check_twins<const N: usize>(
    q: &[f64; N],
    reversed: &[usize],
    arm: &impl Kinematics<N>,
    twin: &impl Kinematics<N>,
    chain: &impl Kinematics<N>,
) -> Result<(), TestCaseError> {
    let q2 = flip(q, reversed);
    let (p, j) = arm.fk_jacobian(q);
    let (p2, j2) = twin.fk_jacobian(&q2);
    prop_assert!(
        close(&p.to_row_major(), &p2.to_row_major(), 1e-14),
        "{p:?} vs {p2:?}"
    );
    for col in 0..N {
        let sign = if reversed.contains(&col) { -1.0 } else { 1.0 };
        for row in 0..6 {
            prop_assert!(
                (j[row][col] - sign * j2[row][col]).abs() <= 1e-14,
                "J[{row}][{col}]"
            );
        }
    }
    let (pc, jc) = chain.fk_jacobian(q);
    prop_assert!(close(&p.to_row_major(), &pc.to_row_major(), 1e-12));
    prop_assert!(close(jc.as_flattened(), j.as_flattened(), 1e-12));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn a_reversed_arm_is_its_twin_at_negated_joints(q in any_config::<6>()) {
        check_twins(&q, &[1, 3, 5], &PumaReversed, &PumaForward, &Chain::new(&PumaReversed::TABLE))?;
        let det = PumaReversed::det_jjt(&q);
        let twin = PumaForward::det_jjt(&flip(&q, &[1, 3, 5]));
        prop_assert!((det - twin).abs() <= 1e-12 * (1.0 + twin.abs()), "{det} vs {twin}");
    }

    #[test]
    fn a_reversed_slide_is_its_twin_at_negated_joints(q in any_config::<3>()) {
        check_twins(&q, &[0, 1], &SlideReversed, &SlideForward, &Chain::new(&SlideReversed::TABLE))?;
    }

    /// The structure is that of the twin, and the plan solves the reversed arm.
    #[test]
    fn the_plan_solves_a_reversed_arm(q in any_config::<6>()) {
        let table = dh_codegen::parse::parse_text(REVERSED).unwrap();
        assert!(table.joints[1].reversed && !table.joints[0].reversed);
        let shape = Structure::of_table(&table).plan_shape().unwrap();
        let plan = Plan::from_table(&PumaReversed::TABLE, shape).unwrap();
        let target = PumaReversed::fk(&q);
        let solutions = plan.solve(&target, None, None).unwrap();
        prop_assert!(!solutions.is_empty());
        for s in &solutions {
            let (p, o) = generated_kin::pose_error::pose_residuals(&target, &PumaReversed::fk(&s.q));
            prop_assert!(p <= 1e-9 && o <= 1e-9, "{:?}: {p:e} m, {o:e} rad", s.q);
        }
    }
}
