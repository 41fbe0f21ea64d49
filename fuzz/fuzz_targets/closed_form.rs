//! The closed-form plans on arbitrary targets, free values, seeds and tables: never a panic,
//! every joint value finite, never more than 8 solutions, and every solution flagged exact
//! reaches its target (checked independently by the arm's generated forward kinematics).
//! Tables: arbitrary text through the parser, the exact structure detection, the plan shape
//! and the idealisation, which must answer (a shape or a reason) without panicking.
#![no_main]

use dh_codegen::geometry::{PlanSource, Structure, Tolerance};
use generated_kin::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};
use generated_kin::closed_form::{Class, IkSolutions, Plan, PlanShape, Position};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{ArmTable, Kinematics, Pose};
use libfuzzer_sys::fuzz_target;

fn floats(data: &[u8]) -> Vec<f64> {
    data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect()
}

/// The plans' own tolerance is 1e-9 on the class check; a pose they call exact is within
/// rounding of the subproblems, far below this.
const REACH: f64 = 1e-7;

fn check<const N: usize>(kin: &impl Kinematics<N>, target: &Pose<f64>, solutions: &IkSolutions<N>) {
    assert!(solutions.len() <= 8);
    for s in solutions {
        assert!(s.q.iter().all(|x| x.is_finite()), "non-finite solution {:?}", s.q);
        if s.exact {
            let (p, o) = pose_residuals(target, &kin.fk(&s.q));
            let scale = 1.0 + target.translation.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(p <= REACH * scale && o <= REACH, "exact solution {:?} off by {p:e} m, {o:e} rad", s.q);
        }
    }
}

fn run<K: Kinematics<N>, const N: usize>(kin: K, table: &ArmTable<N>, shape: PlanShape, v: &[f64]) {
    let Ok(plan) = Plan::from_table(table, shape) else {
        panic!("the bundled arm's plan does not build");
    };
    // A target from joint values (reachable) or from raw numbers (anything, even not a rotation).
    let target = if v[0].is_finite() && v[0] > 0.0 {
        let q: [f64; N] = core::array::from_fn(|k| v[1 + k] % 10.0);
        kin.fk(&q)
    } else {
        Pose::from_euler_xyz([v[1], v[2], v[3]], [v[4], v[5], v[6]])
    };
    let free = shape.free_joint.map(|_| v[8]);
    let seed: [f64; N] = core::array::from_fn(|k| v[9 + k]);
    for seed in [None, Some(&seed)] {
        if let Ok(solutions) = plan.solve(&target, free, seed) {
            check(&kin, &target, &solutions);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode >= 128 {
        // A table as text.
        if let Ok(text) = std::str::from_utf8(rest)
            && let Ok(table) = dh_codegen::parse::parse_text(text)
        {
            let structure = Structure::of_table(&table);
            let _ = structure.plan_shape();
            let _ = structure.to_string();
            let _ = PlanSource::of_table(&table, Tolerance::default());
        }
        return;
    }
    let v = floats(rest);
    if v.len() < 16 {
        return;
    }
    let wrist = |free_joint, reversed| PlanShape {
        class: Class::SphericalWrist { position: Position::TwoIntersecting },
        reversed,
        free_joint,
    };
    match mode % 5 {
        0 => run(Puma560, &Puma560::TABLE, wrist(None, false), &v),
        1 => run(
            Ur5,
            &Ur5::TABLE,
            PlanShape { class: Class::ThreeParallel, reversed: false, free_joint: None },
            &v,
        ),
        2 => run(Jaco2, &Jaco2::TABLE, wrist(Some(2), false), &v),
        3 => run(Iiwa14, &Iiwa14::TABLE, wrist(Some(2), false), &v),
        _ => run(Panda, &Panda::TABLE, wrist(Some(6), true), &v),
    }
});
