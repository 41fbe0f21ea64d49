//! The compiler on a general joint chain that no D-H table writes (`general_chain/arm.rs`:
//! translations in x, y and z, rotations about x and y, joints about x, y and z, a slide along
//! x, a reversed joint, a spherical wrist): its programs against the runtime's general chain
//! built independently from the same data, its derived `det(J J^T)` against the numeric
//! determinant, its derived conditions against the rank of the Jacobian; and its emitted code
//! (`general_chain/emitted.rs`, an arm with only a `CHAIN`) through `verify::suite!` and
//! `verify::same_arm`.
#![allow(clippy::expect_used, reason = "tests fail loudly")]

#[path = "general_chain/arm.rs"]
mod arm;

#[allow(dead_code, reason = "the emitted items the tests do not use")]
mod emitted {
    include!("general_chain/emitted.rs");
}

use emitted::General7;
use generated_kin::dual::Dual;
use generated_kin::rng::XorShift;
use generated_kin::{Chain, DynChain, Kinematics, Pose};
use nalgebra::DMatrix;

verify::suite!(General7);

/// Random configurations: revolute joints over `[-pi, pi]`, the slide within its limits.
fn configurations(count: usize, seed: u64) -> Vec<[f64; 7]> {
    let mut rng = XorShift::new(seed);
    (0..count)
        .map(|_| {
            let mut q = rng.uniform_array::<7>(-core::f64::consts::PI, core::f64::consts::PI);
            q[2] = rng.uniform(0.0, 0.4);
            q
        })
        .collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0, |worst: f64, (x, y)| worst.max((x - y).abs()))
}

/// The Jacobian row-major, as the programs give it.
fn rows(j: &[[f64; 7]; 6]) -> Vec<f64> {
    j.iter().flatten().copied().collect()
}

#[test]
fn the_programs_equal_the_runtime_chain_built_from_the_same_data() {
    let compiled = dh_codegen::compile_chain(&arm::chain());
    let chain = Chain::from_chain(&arm::runtime());
    let p = &compiled.programs;
    for q in configurations(200, 1) {
        let (pose, jac) = chain.fk_jacobian(&q);
        let fk = p.fk.eval(&q);
        assert!(max_diff(&fk, &pose.to_row_major()) < 1e-12, "fk at {q:?}");
        let jacobian = p.jacobian.eval(&q);
        assert!(
            max_diff(&jacobian, &rows(&jac)) < 1e-12,
            "jacobian at {q:?}"
        );
        let both = p.fk_jacobian.eval(&q);
        assert!(max_diff(&both[..12], &fk) < 1e-14 && max_diff(&both[12..], &jacobian) < 1e-14);
    }
    // The emitted constant holds the same chain as the one composed here.
    let (emitted, here) = (General7::CHAIN, arm::runtime());
    for (a, b) in emitted.joints.iter().zip(&here.joints) {
        assert!(max_diff(&a.fixed.to_row_major(), &b.fixed.to_row_major()) < 1e-15);
        assert_eq!(
            (a.kind, a.axis, a.reversed, a.limits),
            (b.kind, b.axis, b.reversed, b.limits)
        );
        assert!((a.offset - b.offset).abs() < 1e-15);
    }
    assert_eq!((emitted.base, emitted.tool), (here.base, here.tool));
}

/// `det(J J^T)` of the runtime chain's Jacobian (LU).
fn numeric_det_jjt(chain: &Chain<7>, q: &[f64; 7]) -> f64 {
    let j = chain.jacobian(q);
    let m = DMatrix::from_fn(6, 7, |r, c| j[r][c]);
    (&m * m.transpose()).determinant()
}

fn sigma_min(chain: &Chain<7>, q: &[f64; 7]) -> f64 {
    let j = chain.jacobian(q);
    DMatrix::from_fn(6, 7, |r, c| j[r][c])
        .svd(false, false)
        .singular_values
        .min()
}

#[test]
fn the_derived_det_jjt_is_the_numeric_determinant() {
    let compiled = dh_codegen::compile_chain(&arm::chain());
    let analysis = compiled.analysis.as_ref().expect("the exact analysis ran");
    assert!(
        analysis.wrist.is_some(),
        "the wrist is found on the general chain"
    );
    let chain = Chain::from_chain(&arm::runtime());
    for q in configurations(200, 2) {
        let derived = *compiled
            .programs
            .singularity
            .eval(&q)
            .last()
            .expect("outputs");
        let want = numeric_det_jjt(&chain, &q);
        assert!(
            (derived - want).abs() <= 1e-9 * want.abs() + 1e-13,
            "{derived:e} against {want:e} at {q:?}"
        );
    }
}

#[test]
fn each_derived_condition_driven_to_zero_loses_rank() {
    let compiled = dh_codegen::compile_chain(&arm::chain());
    let analysis = compiled.analysis.as_ref().expect("the exact analysis ran");
    assert!(
        !analysis.conditions.is_empty(),
        "the analysis finds conditions"
    );
    let gradients = analysis
        .factor_gradients()
        .expect("no overflow")
        .expect("every variable has a value");
    // The factors' values and gradients from the analysis itself, as dual numbers.
    let factors = |q: &[f64; 7]| -> Vec<Dual<7>> {
        let n = gradients.len();
        let (mut values, mut grad) = (vec![0.0; n], vec![0.0; n * 7]);
        gradients
            .eval(q, &mut values, &mut grad)
            .expect("lengths fit");
        (0..n)
            .map(|i| Dual {
                re: values[i],
                eps: std::array::from_fn(|k| grad[i * 7 + k]),
            })
            .collect()
    };
    let chain = Chain::from_chain(&arm::runtime());
    for condition in &analysis.conditions {
        let mut reached = 0;
        for start in configurations(10, 3) {
            let Some(q) = verify::suite::solve_condition(factors, &condition.factors, start) else {
                continue;
            };
            reached += 1;
            let s = sigma_min(&chain, &q);
            assert!(s < 1e-9, "{condition:?} at {q:?}: sigma_min {s:e}");
        }
        assert!(reached > 0, "{condition:?}: no start converged");
    }
    // Away from every condition, full rank.
    for q in configurations(50, 4) {
        let values = factors(&q);
        let near = analysis.conditions.iter().any(|c| {
            c.factors
                .iter()
                .all(|&i| values[i].re.abs() <= 1e-3 * analysis.factors[i].bound)
        });
        if !near {
            assert!(sigma_min(&chain, &q) > 1e-6, "full rank at {q:?}");
        }
    }
}

/// `verify::same_arm` on general joints (the arm's first four: about z, about y reversed,
/// along x, about x; four, to keep the fit's search short), moved by a base and a tool.
#[test]
fn same_arm_recognises_general_joints_moved_and_rejects_a_changed_length() {
    let arm = arm::runtime();
    let first = |base: Pose<f64>, joints: &[generated_kin::ChainJoint], tool: Pose<f64>| {
        DynChain::from_joints("first four".into(), joints.to_vec(), base, tool)
            .expect("a finite chain")
    };
    let joints = &arm.joints[..4];
    let tool = Pose::from_euler_xyz([0.0, 0.0, 0.0], [0.1, 0.0, 0.05]);
    let source = first(arm.base, joints, tool);
    let moved_base = Pose::from_euler_xyz([0.3, -0.2, 1.0], [0.5, 0.1, -0.2]).compose(&arm.base);
    let moved_tool = tool.compose(&Pose::from_euler_xyz([0.0, 0.4, 0.0], [0.0, 0.0, 0.05]));
    let against = first(moved_base, joints, moved_tool);
    let same = verify::same_arm::compare(&source, &against, 12, 9);
    assert!(same.same_arm, "{same:?}");
    // 1 cm across the slide's axis (along it the slide's offset would take it).
    let mut changed = joints.to_vec();
    changed[3].fixed.translation[2] += 0.01;
    let against = first(moved_base, &changed, moved_tool);
    let different = verify::same_arm::compare(&source, &against, 12, 9);
    assert!(!different.same_arm, "{different:?}");
}
