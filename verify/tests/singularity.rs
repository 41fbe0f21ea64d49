//! The derived singularity predicates against independent numerics: minors and determinants
//! of blocks built from the generic chain's frames, SVD rank at configurations constructed to
//! satisfy each derived condition, and the class threshold against the smallest singular value.
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use generated_kin::arms::{Jaco2, Panda, Puma560};
use generated_kin::chain::{Frames, JointFrame};
use generated_kin::singularity::DEFAULT_CLASS_THRESHOLD;
use generated_kin::{Chain, Kinematics, SingularClass, Singularities};
use nalgebra::{DMatrix, Matrix3, Vector3};
use proptest::prelude::*;
use verify::Dual;
use verify::strategies::{any_config, cases};

fn sigma_min(j: &[[f64; 7]; 6]) -> f64 {
    let m = DMatrix::from_fn(6, 7, |r, c| j[r][c]);
    m.svd(false, false).singular_values.min()
}

/// The point nearest the JACO2's last three axes (least squares): its wrist centre (the arm
/// has a spherical wrist), found from the generic chain's frames without the analysis's frame
/// numbering.
fn jaco2_wrist_centre(frames: &Frames<[JointFrame; 7]>) -> Vector3<f64> {
    let (mut a, mut b) = (Matrix3::zeros(), Vector3::zeros());
    for j in 4..7 {
        let (o, z) = frames.joint_axis(j).expect("axis");
        // The projection off the axis: |P (w - o)|^2 is the squared distance to it.
        let p = Matrix3::identity() - z * z.transpose();
        a += p;
        b += p * o;
    }
    a.lu()
        .solve(&b)
        .expect("three axes that are not all parallel")
}

/// `J11` of the JACO2 numerically: the wrist centre's linear velocity for joints 1..4,
/// from the generic chain's frames.
fn jaco2_j11(q: &[f64; 7]) -> [Vector3<f64>; 4] {
    let chain = Chain::new(&Jaco2::TABLE);
    let frames = chain.frames(q);
    let w = jaco2_wrist_centre(&frames);
    core::array::from_fn(|j| {
        let (o, z) = frames.joint_axis(j).expect("axis");
        z.cross(&(w - o))
    })
}

fn jaco2_j22(q: &[f64; 7]) -> Matrix3<f64> {
    let frames = Chain::new(&Jaco2::TABLE).frames(q);
    let z = |j: usize| frames.joint_axis(j).expect("axis").1;
    Matrix3::from_columns(&[z(4), z(5), z(6)])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn minors_and_determinants_match_the_numeric_blocks(q in any_config::<7>()) {
        let v = Jaco2::singularity(&q);
        let j11 = jaco2_j11(&q);
        // Each factored minor equals the numeric 3x3 minor of its columns.
        for (info, &value) in Jaco2::SINGULARITY.minors.iter().zip(&v.minors) {
            let c = info.columns;
            let numeric = Matrix3::from_columns(&[j11[c[0]], j11[c[1]], j11[c[2]]]).determinant();
            prop_assert!((value - numeric).abs() < 1e-12, "minor {c:?}: {value} vs {numeric}");
        }
        // Cauchy-Binet: det(J11 J11^T) = sum of the squared minors.
        let m = nalgebra::Matrix3x4::from_columns(&j11);
        let g = m * m.transpose();
        let gram = g.determinant();
        let sum: f64 = v.minors.iter().map(|x| x * x).sum();
        // Relative 1e-10, with an absolute floor for the rounding of the numeric 3x3 Gram
        // determinant, which scales with the cube of its entries.
        let floor = 1e-15 * g.trace().powi(3);
        prop_assert!((gram - sum).abs() <= 1e-10 * gram.abs().max(sum) + floor, "{gram} vs {sum}");
        // The wrist factor.
        let j22 = jaco2_j22(&q).determinant();
        prop_assert!((v.det_j22 - j22).abs() < 1e-12, "det J22 {} vs {j22}", v.det_j22);
        // det(J J^T) of the end Jacobian.
        let j = Jaco2::jacobian(&q);
        let jm = DMatrix::from_fn(6, 7, |r, c| j[r][c]);
        let det = (&jm * jm.transpose()).determinant();
        // The numeric reference itself loses accuracy near singularities: an absolute floor.
        prop_assert!((v.det_jjt - det).abs() <= 1e-9 * det.abs() + 1e-13, "det JJ^T {} vs {det}", v.det_jjt);
    }

    #[test]
    fn det_jjt_matches_for_every_arm(q in any_config::<7>()) {
        let (det, jac) = (Panda::singularity(&q).det_jjt, Panda::jacobian(&q));
        let jm = DMatrix::from_fn(6, 7, |r, c| jac[r][c]);
        let want = (&jm * jm.transpose()).determinant();
        prop_assert!((det - want).abs() <= 1e-9 * want.abs() + 1e-13, "{det} vs {want}");
        let q6 = [q[0], q[1], q[2], q[3], q[4], q[5]];
        let v = Puma560::singularity(&q6);
        let j = Puma560::jacobian(&q6);
        let jm = DMatrix::from_fn(6, 6, |r, c| j[r][c]);
        let want = jm.determinant().powi(2);
        prop_assert!((v.det_jjt - want).abs() <= 1e-9 * want.abs() + 1e-13, "{} vs {want}", v.det_jjt);
    }

    #[test]
    fn each_condition_makes_the_jacobian_singular(q0 in any_config::<7>(), which in 0usize..64) {
        let conditions = Jaco2::SINGULARITY.conditions;
        let condition = &conditions[which % conditions.len()];
        let q = solve_condition(q0, condition.factors);
        prop_assume!(q.is_some(), "Newton did not converge from this start");
        let q = q.expect("checked");
        let v = Jaco2::singularity(&q);
        for &f in condition.factors {
            prop_assert!(v.factors[f].abs() < 1e-12, "factor {} = {}", Jaco2::SINGULARITY.factors[f].text, v.factors[f]);
        }
        let s = sigma_min(&Jaco2::jacobian(&q));
        prop_assert!(s < 1e-9, "{:?} condition {:?}: sigma_min {s:e} at {q:?}", condition.class, condition.factors);
        // The report names the class at distance 0.
        let report = Jaco2.singularity_report(&q, &mut [0.0; 16]);
        prop_assert!(report.distance[condition.class as usize] < 1e-9, "{:?}", report.distance);
    }

    #[test]
    fn away_from_every_condition_the_rank_is_full(q in any_config::<7>()) {
        let report = Jaco2.singularity_report(&q, &mut [0.0; 16]);
        let s = sigma_min(&Jaco2::jacobian(&q));
        if report.near(1e-3).next().is_none() {
            prop_assert!(s > 1e-6, "no condition within 1e-3 but sigma_min {s:e}");
        }
        // Outside the paper's singular region, no class is reported at the default threshold.
        if s >= 0.1 {
            let near: Vec<_> = report.near(DEFAULT_CLASS_THRESHOLD).collect();
            prop_assert!(near.is_empty(), "sigma_min {s} but near {near:?} ({:?})", report.distance);
        }
    }
}

/// Drives the condition's factors to zero by Gauss-Newton from `q0` (minimum-norm steps,
/// derivatives by dual numbers through the generated predicates).
fn solve_condition(mut q: [f64; 7], factors: &[usize]) -> Option<[f64; 7]> {
    for _ in 0..100 {
        let v = Jaco2::singularity(&Dual::<7>::seed(&q));
        let f: Vec<f64> = factors.iter().map(|&i| v.factors[i].re).collect();
        if f.iter().all(|x| x.abs() < 1e-14) {
            return Some(q);
        }
        let jac = DMatrix::from_fn(factors.len(), 7, |r, c| v.factors[factors[r]].eps[c]);
        let rhs = nalgebra::DVector::from_vec(f);
        let step = jac.svd(true, true).solve(&rhs, 1e-12).ok()?;
        for k in 0..7 {
            q[k] -= step[k];
        }
    }
    None
}

#[test]
fn wrist_detection() {
    // The analysis is a compile-time constant; read through black_box so the checks stay
    // ordinary runtime assertions.
    let (jaco2, puma, panda) = std::hint::black_box((
        &Jaco2::SINGULARITY,
        &Puma560::SINGULARITY,
        &Panda::SINGULARITY,
    ));
    assert!(jaco2.spherical_wrist);
    assert_eq!(jaco2.minors.len(), 4);
    assert!(puma.spherical_wrist);
    assert_eq!(puma.minors.len(), 1, "PUMA's J11 is 3x3: a single minor");
    assert!(!panda.spherical_wrist, "the Panda's last axes do not meet");
    assert!(panda.conditions.is_empty() && panda.factors.is_empty());
}

#[test]
fn jaco2_classes_are_the_papers() {
    let info = &Jaco2::SINGULARITY;
    let text = |c: &generated_kin::singularity::ConditionInfo| -> Vec<&str> {
        c.factors.iter().map(|&i| info.factors[i].text).collect()
    };
    // The elbow stretched, s4 = 0, alone: the boundary (external) singularity.
    let boundary: Vec<_> = info
        .conditions
        .iter()
        .filter(|c| c.class == SingularClass::Boundary)
        .collect();
    assert_eq!(boundary.len(), 1);
    assert_eq!(text(boundary[0]), ["s4"]);
    // The wrist factor is s6; every wrist condition involves it, and s6 alone is not singular
    // for the redundant arm.
    assert_eq!(info.det_j22, "s6");
    for c in info
        .conditions
        .iter()
        .filter(|c| c.class == SingularClass::Wrist)
    {
        assert!(
            text(c).contains(&"s6") && c.factors.len() > 1,
            "{:?}",
            text(c)
        );
    }
    assert!(
        info.conditions
            .iter()
            .any(|c| c.class == SingularClass::Internal)
    );
    let s6 = info
        .factors
        .iter()
        .position(|f| f.text == "s6")
        .expect("s6 is a factor");
    let q = [0.3, 1.2, -0.7, 2.0, 0.4, 0.0, 0.9]; // s6 = 0 only
    let v = Jaco2::singularity(&q);
    assert_eq!(v.factors[s6], 0.0);
    assert!(
        sigma_min(&Jaco2::jacobian(&q)) > 1e-3,
        "s6 = 0 alone keeps full rank"
    );
    let mut factors = vec![0.0; info.factors.len()];
    let report = Jaco2.singularity_report(&q, &mut factors);
    assert!(
        report
            .near(DEFAULT_CLASS_THRESHOLD)
            .all(|c| c != SingularClass::Wrist)
    );
    let _ = Jaco2.name();
}

/// docs/jaco2-singularities.md: the paper's Table 3 prints the internal condition with
/// `d4 s3 + d5 s3 s4`; configurations that satisfy it together with `s2 = 0` keep full rank,
/// while the derived pair (`s2 = 0`, `c3 d5 s4 + d4 s3 = 0`) is singular.
#[test]
fn the_papers_table_3_expression_is_not_a_singularity() {
    let (d4, d5) = (Jaco2::TABLE.links[3].d, Jaco2::TABLE.links[4].d);
    let q4 = (-d4 / d5).asin(); // d4 + d5 s4 = 0, so d4 s3 + d5 s3 s4 = 0 for every q3
    for q3 in [0.3, 1.1, -2.0] {
        let q = [0.4, std::f64::consts::PI, q3, q4, 0.5, 1.2, 0.2];
        let printed = d4 * q3.sin() + d5 * q3.sin() * q4.sin();
        assert!(printed.abs() < 1e-15);
        // Near the boundary (|s4| = 0.03) but not on any condition: small, not zero.
        let s = sigma_min(&Jaco2::jacobian(&q));
        assert!(s > 1e-5, "q3 = {q3}: sigma_min {s:e}");
    }
    // The derived condition: s2 = 0 and c3 d5 s4 + d4 s3 = 0.
    let q3 = 0.7f64;
    let q4 = (-d4 * q3.sin() / (d5 * q3.cos())).asin();
    let q = [0.4, std::f64::consts::PI, q3, q4, 0.5, 1.2, 0.2];
    assert!(sigma_min(&Jaco2::jacobian(&q)) < 1e-9);
}

/// How the default threshold was chosen: over many random configurations, the smallest class
/// distance among those outside the paper's singular region (`sigma_min >= 0.1`). Run with
/// `cargo test --release -p verify --test singularity calibrate -- --ignored --nocapture`.
#[test]
#[ignore = "calibration report, not a check"]
fn calibrate_the_class_threshold() {
    let mut state = 0x1234_5678_9abc_def1u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * std::f64::consts::PI
    };
    let (mut min_outside, mut flagged_inside, mut inside) = (f64::INFINITY, 0usize, 0usize);
    for _ in 0..200_000 {
        let q: [f64; 7] = core::array::from_fn(|_| next());
        let s = sigma_min(&Jaco2::jacobian(&q));
        let d = Jaco2
            .singularity_report(&q, &mut [0.0; 16])
            .nearest()
            .map_or(f64::INFINITY, |x| x.1);
        if s >= 0.1 {
            min_outside = min_outside.min(d);
        } else {
            inside += 1;
            flagged_inside += usize::from(d < DEFAULT_CLASS_THRESHOLD);
        }
    }
    eprintln!("smallest class distance with sigma_min >= 0.1: {min_outside}");
    eprintln!(
        "sigma_min < 0.1: {inside} configurations, {flagged_inside} near a class at {DEFAULT_CLASS_THRESHOLD}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// The paper's eq. 9: `Je = [[I, U], [0, I]] Jw` with `U = -[p_tool - w]x`, and the upper
    /// right block of `Jw` (the wrist joints' effect on the wrist centre) is zero.
    #[test]
    fn end_jacobian_from_the_wrist_centre_jacobian(q in any_config::<7>()) {
        let frames = Chain::new(&Jaco2::TABLE).frames(&q);
        let w = jaco2_wrist_centre(&frames);
        // The analysis names it: D-H frame 5 (after row 5), where joint 6 turns.
        let centre = Jaco2::SINGULARITY.wrist_centre_frame.expect("wrist");
        let (o6, _) = frames.joint_axis(centre).expect("axis");
        prop_assert!((o6 - w).norm() < 1e-12, "{o6} vs {w}");
        let p = Jaco2::fk(&q).translation;
        let r = Vector3::new(p[0], p[1], p[2]) - w;
        let je = Jaco2::jacobian(&q);
        for j in 0..7 {
            let (o, z) = frames.joint_axis(j).expect("axis");
            let v_w = z.cross(&(w - o));
            if j >= 4 {
                prop_assert!(v_w.norm() < 1e-12, "J12 column {j} = {v_w}");
            }
            // v_tool = v_w + U w with U = -[r]x: -(r x z) = z x r.
            let v = v_w + z.cross(&r);
            for k in 0..3 {
                prop_assert!((je[k][j] - v[k]).abs() < 1e-12);
                prop_assert!((je[3 + k][j] - z[k]).abs() < 1e-12);
            }
        }
    }
}
