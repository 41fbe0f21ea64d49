//! Same structure from either source (issue 14, item 4): arms written by `arm!(urdf = ...)` from
//! real robot descriptions against the bundled D-H arms of the same robots. The UR5's
//! `base_link -> tool0` is `Rz(pi) · DH_std(q)` (UR's `base_link` is turned half a turn about
//! z from the D-H base; `tool0` is the D-H frame 6); the Panda's `panda_link0 -> panda_link8` is
//! the bundled `Panda` itself (its tool `Tz(0.107)` is the flange joint). Checked: FK and
//! Jacobian to 1e-12 up to that base transform (the world Jacobian rotated by it), operation
//! counts within 15% both ways, the same singularity analysis, the same closed-form IK class.
//! And `verify::suite!` on every URDF arm, the Kinova and the xArm 7 too.

// A test's unwrap is its assertion.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use dh_codegen::urdf::{Snap, Urdf};
use generated_kin::arms::{Panda, Ur5};
use generated_kin::rng::XorShift;
use generated_kin::{Jacobian, OpCounts, Pose, Singularities};

generated_kin::arm!(
    urdf = "../dh-codegen/tests/urdf/ur5_robot.urdf",
    base = "base_link",
    tip = "tool0",
    name = Ur5Urdf
);
generated_kin::arm!(
    urdf = "../dh-codegen/tests/urdf/panda.urdf",
    base = "panda_link0",
    tip = "panda_link8",
    name = PandaUrdf
);
generated_kin::arm!(
    urdf = "../dh-codegen/tests/urdf/kinova_j2s6s200.urdf",
    tip = "j2s6s200_end_effector",
    name = KinovaUrdf
);
generated_kin::arm!(
    urdf = "../dh-codegen/tests/urdf/xarm7.urdf",
    name = Xarm7Urdf
);

verify::suite!(Ur5Urdf, module = ur5_suite);
verify::suite!(PandaUrdf, module = panda_suite);
verify::suite!(KinovaUrdf, module = kinova_suite);
verify::suite!(Xarm7Urdf, module = xarm7_suite);

const TOL: f64 = 1e-12;

/// `Rz(pi)`: the UR5 URDF's `base_link` in the D-H base frame.
const RZ_PI: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]];

fn rotate(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
}

/// `base · pose` for a pure rotation `base`.
fn rotated_pose(base: &[[f64; 3]; 3], p: &Pose<f64>) -> Pose<f64> {
    Pose {
        rotation: core::array::from_fn(|i| {
            core::array::from_fn(|j| (0..3).map(|k| base[i][k] * p.rotation[k][j]).sum())
        }),
        translation: rotate(base, p.translation),
    }
}

/// The world Jacobian seen from a base turned by `base`: both halves of each column rotated.
fn rotated_jacobian<const N: usize>(
    base: &[[f64; 3]; 3],
    j: &Jacobian<f64, N>,
) -> Jacobian<f64, N> {
    let mut out = *j;
    for c in 0..N {
        let v = rotate(base, [j[0][c], j[1][c], j[2][c]]);
        let w = rotate(base, [j[3][c], j[4][c], j[5][c]]);
        for r in 0..3 {
            out[r][c] = v[r];
            out[r + 3][c] = w[r];
        }
    }
    out
}

fn pose_gap(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    let rot = a.rotation.iter().flatten().zip(b.rotation.iter().flatten());
    let tr = a.translation.iter().zip(&b.translation);
    rot.chain(tr)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn jacobian_gap<const N: usize>(a: &Jacobian<f64, N>, b: &Jacobian<f64, N>) -> f64 {
    let (a, b) = (a.iter().flatten(), b.iter().flatten());
    a.zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn configurations<const N: usize>(seed: u64) -> Vec<[f64; N]> {
    let mut rng = XorShift::new(seed);
    let pi = core::f64::consts::PI;
    (0..500).map(|_| rng.uniform_array::<N>(-pi, pi)).collect()
}

fn total(c: &OpCounts) -> f64 {
    f64::from(c.add + c.mul + c.neg + c.div + c.sin_cos + c.sqrt)
}

/// Compiles both sources through the library and checks every function's operation count of
/// one within 15% of the other's, both ways.
fn counts_within_15_percent(table: &str, urdf: &str, base: &str, tip: &str) {
    let table = dh_codegen::parse::parse_text(table).unwrap();
    let dh = dh_codegen::compile(&table).counts();
    let text = std::fs::read_to_string(urdf).unwrap();
    let chain = Urdf::parse(&text)
        .and_then(|u| u.chain(Some(base), Some(tip), Snap::default()))
        .unwrap();
    let from_urdf = dh_codegen::compile_urdf(&chain).counts();
    let pairs = [
        ("fk", &dh.fk, &from_urdf.fk),
        ("jacobian", &dh.jacobian, &from_urdf.jacobian),
        ("fk_jacobian", &dh.fk_jacobian, &from_urdf.fk_jacobian),
    ];
    for (name, d, u) in pairs {
        let (d, u) = (total(d), total(u));
        eprintln!("{urdf} {name}: D-H {d} ops, URDF {u} ops");
        assert!(
            u <= 1.15 * d && d <= 1.15 * u,
            "{name}: D-H {d} ops, URDF {u} ops"
        );
    }
}

#[test]
fn ur5_from_its_urdf_is_the_bundled_ur5_turned_half_a_turn_about_z() {
    for q in configurations::<6>(14) {
        let fk = rotated_pose(&RZ_PI, &Ur5::fk(&q));
        assert!(pose_gap(&Ur5Urdf::fk(&q), &fk) < TOL, "fk at {q:?}");
        let jac = rotated_jacobian(&RZ_PI, &Ur5::jacobian(&q));
        assert!(
            jacobian_gap(&Ur5Urdf::jacobian(&q), &jac) < TOL,
            "jacobian at {q:?}"
        );
        let (p, j) = Ur5Urdf::fk_jacobian(&q);
        assert!(pose_gap(&p, &fk) < TOL && jacobian_gap(&j, &jac) < TOL);
    }
}

#[test]
fn panda_from_its_urdf_is_the_bundled_panda() {
    for q in configurations::<7>(15) {
        assert!(
            pose_gap(&PandaUrdf::fk(&q), &Panda::fk(&q)) < TOL,
            "fk at {q:?}"
        );
        let (a, b) = (PandaUrdf::jacobian(&q), Panda::jacobian(&q));
        assert!(jacobian_gap(&a, &b) < TOL, "jacobian at {q:?}");
    }
}

#[test]
fn operation_counts_are_within_15_percent_of_the_tables() {
    counts_within_15_percent(
        include_str!("../../generated-kin/arms/ur5.dh"),
        "../dh-codegen/tests/urdf/ur5_robot.urdf",
        "base_link",
        "tool0",
    );
    counts_within_15_percent(
        include_str!("../../generated-kin/arms/panda.dh"),
        "../dh-codegen/tests/urdf/panda.urdf",
        "panda_link0",
        "panda_link8",
    );
}

#[test]
fn the_same_closed_form_ik_class_from_either_source() {
    assert!(Ur5::IK_SHAPE.is_some());
    assert_eq!(Ur5Urdf::IK_SHAPE, Ur5::IK_SHAPE);
    assert_eq!(PandaUrdf::IK_SHAPE, Panda::IK_SHAPE);
}

/// Neither arm has a spherical wrist, so each analysis is `det(J J^T)` alone, with no factored
/// conditions: the factor and condition lists (which would name joints as `q1..qn` in both)
/// must match textually, and the derived `det(J J^T)` of both (invariant under the base
/// rotation) must agree, at random configurations and at the D-H arm's singular ones, where
/// both must vanish.
fn same_singularity_analysis<A, B, const N: usize>(
    a: &A,
    b: &B,
    det_a: fn(&[f64; N]) -> f64,
    det_b: fn(&[f64; N]) -> f64,
    singular: &[[f64; N]],
    seed: u64,
) where
    A: Singularities<N>,
    B: Singularities<N>,
{
    let (ia, ib) = (a.singularity_info(), b.singularity_info());
    assert_eq!(ia.spherical_wrist, ib.spherical_wrist);
    assert_eq!(ia.structurally_singular, ib.structurally_singular);
    assert_eq!(ia.factors, ib.factors);
    assert_eq!(
        format!("{:?}", ia.conditions),
        format!("{:?}", ib.conditions)
    );
    for q in configurations::<N>(seed) {
        let (x, y) = (det_a(&q), det_b(&q));
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-15,
            "det(JJ^T) {x} vs {y} at {q:?}"
        );
    }
    for q in singular {
        let (x, y) = (det_a(q), det_b(q));
        assert!(
            x.abs() < 1e-20 && y.abs() < 1e-20,
            "singular {q:?}: {x}, {y}"
        );
    }
}

#[test]
fn the_same_singularity_analysis_from_either_source() {
    // UR5: the wrist (q5 = 0: axes 4 and 6 parallel) and the elbow stretched (q3 = 0).
    let ur5_singular = [
        [0.3, -1.1, 0.7, 0.4, 0.0, 1.2],
        [0.3, -1.1, 0.0, 0.4, 0.9, 1.2],
    ];
    same_singularity_analysis(
        &Ur5Urdf,
        &Ur5,
        Ur5Urdf::det_jjt,
        Ur5::det_jjt,
        &ur5_singular,
        16,
    );
    // Panda: q2 = 0 (axes 1 and 3 in line) with q4 = 0, where the bundled arm's det(J J^T)
    // vanishes (found by evaluating it, not from a published list).
    let panda_singular = [[0.3, 0.0, 0.5, 0.0, 0.4, 1.0, 0.2]];
    same_singularity_analysis(
        &PandaUrdf,
        &Panda,
        PandaUrdf::det_jjt,
        Panda::det_jjt,
        &panda_singular,
        17,
    );
}
