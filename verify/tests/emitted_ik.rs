//! The closed-form IK that `arm!` emits (`IK_SHAPE`, `POE`, `IK_PLAN`, `ik`) for every bundled
//! arm: its shape is the one the compiler's structure detection gives, its constant plan
//! equals the interpreted `Plan::from_table(&Arm::TABLE, shape)` (data within rounding), and
//! both solve alike: the same branches with the same flags, joint values within 1e-9 rad,
//! every exact solution reaching the pose by the generated `fk` within 1e-9 m and rad.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use dh_codegen::geometry::Structure;
use dh_codegen::parse::parse_text;
use generated_kin::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};
use generated_kin::closed_form::{IkSolutions, Plan, PlanShape, SolveError};
use generated_kin::rng::XorShift;
use generated_kin::{ArmTable, Pose};

const CONFIGS: usize = 400;

fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Position (m) and orientation (rad, from the skew part, small angles) errors.
fn pose_error(a: &Pose<f64>, b: &Pose<f64>) -> (f64, f64) {
    let dp = max_gap(&a.translation, &b.translation);
    let dr = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| (a.rotation[i][j] - b.rotation[i][j]).abs())
        .fold(0.0, f64::max);
    (dp, dr)
}

struct Arm<const N: usize> {
    text: &'static str,
    table: ArmTable<N>,
    shape: Option<PlanShape>,
    plan: Plan<N>,
    fk: fn(&[f64; N]) -> Pose<f64>,
    ik: fn(&Pose<f64>, Option<f64>) -> Result<IkSolutions<N>, SolveError>,
}

fn check<const N: usize>(arm: Arm<N>) {
    let name = arm.table.name;
    let detected = Structure::of_table(&parse_text(arm.text).unwrap())
        .plan_shape()
        .unwrap();
    assert_eq!(arm.shape, Some(detected), "{name}: IK_SHAPE");
    assert_eq!(arm.plan.shape(), detected, "{name}: IK_PLAN's shape");
    let interpreted = Plan::from_table(&arm.table, detected).unwrap();
    // The emitted data (the exact geometry rounded once) and the generic chain's frames.
    let (e, i) = (arm.plan.arm(), interpreted.arm());
    let mut data_gap: f64 = 0.0;
    for j in 0..N {
        data_gap = data_gap
            .max(max_gap(&e.axes[j], &i.axes[j]))
            .max(max_gap(&e.points[j], &i.points[j]));
    }
    let (dp, dr) = pose_error(&e.tool, &i.tool);
    data_gap = data_gap.max(dp).max(dr);
    assert!(
        data_gap <= 1e-14,
        "{name}: emitted data differ by {data_gap:e}"
    );
    assert_eq!(e.limits, i.limits, "{name}: limits");
    let mut rng = XorShift::new(0x5eed ^ N as u64);
    let mut solved = 0;
    for _ in 0..CONFIGS {
        let q: [f64; N] = std::array::from_fn(|j| match arm.table.limits[j] {
            Some(l) => rng.uniform(l.lower, l.upper),
            None => rng.uniform(-3.1, 3.1),
        });
        let target = (arm.fk)(&q);
        let free = detected.free_joint.map(|j| q[j]);
        let ours = (arm.ik)(&target, free).unwrap();
        let plan = arm.plan.solve(&target, free, None).unwrap();
        assert_eq!(ours, plan, "{name}: ik is IK_PLAN.solve");
        let theirs = interpreted.solve(&target, free, None).unwrap();
        assert_eq!(ours.len(), theirs.len(), "{name}: q = {q:?}");
        for (a, b) in ours.iter().zip(&theirs) {
            assert_eq!(
                (a.branch, a.exact, a.singular),
                (b.branch, b.exact, b.singular),
                "{name}"
            );
            let gap = max_gap(&a.q, &b.q);
            assert!(gap <= 1e-9, "{name}: {:?} vs {:?} ({gap:e})", a.q, b.q);
            if a.exact {
                let (dp, dr) = pose_error(&(arm.fk)(&a.q), &target);
                assert!(dp <= 1e-9 && dr <= 1e-9, "{name}: misses by {dp:e}, {dr:e}");
            }
        }
        solved += usize::from(!ours.is_empty());
    }
    assert!(
        solved == CONFIGS,
        "{name}: {solved} of {CONFIGS} poses solved"
    );
}

#[test]
fn emitted_plans_equal_the_interpreted_ones_and_solve_alike() {
    check(Arm {
        text: Puma560::TABLE_TEXT,
        table: Puma560::TABLE,
        shape: Puma560::IK_SHAPE,
        plan: Puma560::IK_PLAN,
        fk: Puma560::fk,
        ik: |t, _| Puma560::ik(t, None),
    });
    check(Arm {
        text: Ur5::TABLE_TEXT,
        table: Ur5::TABLE,
        shape: Ur5::IK_SHAPE,
        plan: Ur5::IK_PLAN,
        fk: Ur5::fk,
        ik: |t, _| Ur5::ik(t, None),
    });
    check(Arm {
        text: Iiwa14::TABLE_TEXT,
        table: Iiwa14::TABLE,
        shape: Iiwa14::IK_SHAPE,
        plan: Iiwa14::IK_PLAN,
        fk: Iiwa14::fk,
        ik: |t, free| Iiwa14::ik(t, free.unwrap(), None),
    });
    check(Arm {
        text: Jaco2::TABLE_TEXT,
        table: Jaco2::TABLE,
        shape: Jaco2::IK_SHAPE,
        plan: Jaco2::IK_PLAN,
        fk: Jaco2::fk,
        ik: |t, free| Jaco2::ik(t, free.unwrap(), None),
    });
    check(Arm {
        text: Panda::TABLE_TEXT,
        table: Panda::TABLE,
        shape: Panda::IK_SHAPE,
        plan: Panda::IK_PLAN,
        fk: Panda::fk,
        ik: |t, free| Panda::ik(t, free.unwrap(), None),
    });
}

/// A 7R arm's `ik` takes the free joint's value; errors are values, never panics.
#[test]
fn emitted_ik_errors_are_values() {
    let bad = Pose {
        rotation: [[f64::NAN; 3]; 3],
        translation: [0.0; 3],
    };
    assert_eq!(Ur5::ik(&bad, None), Err(SolveError::NonFiniteTarget));
    let target = Jaco2::fk(&[0.1; 7]);
    assert!(matches!(
        Jaco2::ik(&target, f64::NAN, None),
        Err(SolveError::FixedOutsideLimits { joint: 2, .. })
    ));
}

/// An arm without a plan (here a 6R whose wrist axes do not meet, as the UR5's but with a
/// wrist offset `a5`) gets no `ik`, `IK_SHAPE = None` and a doc line with the reason.
#[test]
fn an_arm_without_a_plan_gets_no_ik_and_says_why() {
    let text = Ur5::TABLE_TEXT.replace("a: 0,        d: 0.09465", "a: 0.03,     d: 0.09465");
    assert_ne!(text, Ur5::TABLE_TEXT, "the edit applies");
    let table = parse_text(&text).unwrap();
    let reason = Structure::of_table(&table).plan_shape().unwrap_err();
    let source = dh_codegen::compile(&table).source().unwrap();
    assert!(!source.contains("pub fn ik("), "{source}");
    assert!(source.contains("IK_SHAPE"), "{source}");
    assert!(source.contains("Closed-form IK: none"), "{source}");
    let first_words: String = reason.chars().take(30).collect();
    assert!(source.contains(&first_words), "{reason} not in the docs");
}
