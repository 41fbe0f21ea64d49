//! The derivation checked numerically against a plain 4x4 D-H product, and the Jacobian
//! against central differences of the derived forward kinematics.

use super::*;
use crate::lower::lower;
use crate::model::{Convention, Elementary, Joint, Transform};
use crate::sym::eval;
use proc_macro2::Span;

fn joint(kind: JointKind, alpha: Value, a: f64, d: f64, theta: f64) -> Joint {
    Joint {
        name: "j".into(),
        kind,
        alpha,
        a: Value::number(a),
        d: Value::number(d),
        theta: Value::number(theta),
        reversed: false,
        limits: None,
        span: Span::call_site(),
    }
}

fn jaco2() -> DhTable {
    let ds = [-0.2755, 0.0, -0.41, -0.0098, -0.3111, 0.0, -0.2638];
    let mut joints: Vec<Joint> = ds
        .iter()
        .map(|&d| joint(JointKind::Revolute, Value::pi_fraction(1, 2), 0.0, d, 0.0))
        .collect();
    joints[6].alpha = Value::pi_fraction(1, 1);
    DhTable {
        name: "Jaco2".into(),
        name_span: Span::call_site(),
        convention: Convention::Standard,
        joints,
        base: Transform {
            factors: vec![Elementary::RotY(Value::pi_fraction(1, 1))],
        },
        tool: Transform {
            factors: vec![Elementary::RotZ(Value::pi_fraction(1, 2))],
        },
    }
}

/// A deliberately general table: offsets, a prismatic joint, odd twists, base and tool with
/// translations, in both conventions.
fn mixed(convention: Convention) -> DhTable {
    let mut j = vec![
        joint(JointKind::Revolute, Value::number(0.3), 0.1, 0.2, 0.25),
        joint(
            JointKind::Prismatic,
            Value::pi_fraction(-1, 2),
            0.05,
            0.1,
            0.4,
        ),
        joint(JointKind::Revolute, Value::number(1.1), -0.2, 0.0, 0.0),
        joint(
            JointKind::Revolute,
            Value::pi_fraction(1, 2),
            0.0,
            0.15,
            0.0,
        ),
    ];
    j[3].theta = Value::pi_fraction(1, 2);
    DhTable {
        name: "Mixed".into(),
        name_span: Span::call_site(),
        convention,
        joints: j,
        base: Transform {
            factors: vec![
                Elementary::Trans([Value::number(0.1), Value::number(-0.2), Value::number(0.3)]),
                Elementary::RotX(Value::number(0.7)),
            ],
        },
        tool: Transform {
            factors: vec![
                Elementary::RotY(Value::number(-0.4)),
                Elementary::Trans([Value::number(0.0), Value::number(0.05), Value::number(0.12)]),
            ],
        },
    }
}

type M4 = [[f64; 4]; 4];

fn mul4(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn rx(t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, -s, 0.0],
        [0.0, s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}
fn rz(t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    [
        [c, -s, 0.0, 0.0],
        [s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}
fn tr(x: f64, y: f64, z: f64) -> M4 {
    [
        [1.0, 0.0, 0.0, x],
        [0.0, 1.0, 0.0, y],
        [0.0, 0.0, 1.0, z],
        [0.0, 0.0, 0.0, 1.0],
    ]
}
fn from_transform(t: &Transform) -> M4 {
    let (r, p) = t.matrix();
    let mut m = tr(p[0], p[1], p[2]);
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[i][j];
        }
    }
    m
}

/// The textbook product, independent of the derivation's frame walk.
fn reference_fk(table: &DhTable, q: &[f64]) -> M4 {
    let mut m = from_transform(&table.base);
    for (j, &qi) in table.joints.iter().zip(q) {
        let (theta, d) = match j.kind {
            JointKind::Revolute => (j.theta.value + qi, j.d.value),
            JointKind::Prismatic => (j.theta.value, j.d.value + qi),
        };
        let link = match table.convention {
            Convention::Standard => mul4(
                &mul4(&rz(theta), &tr(0.0, 0.0, d)),
                &mul4(&tr(j.a.value, 0.0, 0.0), &rx(j.alpha.value)),
            ),
            Convention::Modified => mul4(
                &mul4(&rx(j.alpha.value), &tr(j.a.value, 0.0, 0.0)),
                &mul4(&rz(theta), &tr(0.0, 0.0, d)),
            ),
        };
        m = mul4(&m, &link);
    }
    mul4(&m, &from_transform(&table.tool))
}

fn configs(n: usize, count: usize) -> Vec<Vec<f64>> {
    let mut state = 0x9e3779b97f4a7c15u64;
    (0..count)
        .map(|_| {
            (0..n)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0
                })
                .collect()
        })
        .collect()
}

fn fk_values(d: &Derived, q: &[f64]) -> Vec<f64> {
    let v = eval(&d.graph, q);
    d.fk_outputs().iter().map(|o| v[o.index()]).collect()
}

fn check_fk(table: &DhTable) {
    let d = derive(table);
    for q in configs(table.dof(), 200) {
        let got = fk_values(&d, &q);
        let want = reference_fk(table, &q);
        for r in 0..3 {
            for c in 0..3 {
                assert!(
                    (got[3 * r + c] - want[r][c]).abs() < 1e-12,
                    "R[{r}][{c}] at {q:?}"
                );
            }
            assert!((got[9 + r] - want[r][3]).abs() < 1e-12, "p[{r}] at {q:?}");
        }
    }
}

fn check_jacobian(table: &DhTable) {
    let d = derive(table);
    let h = 1e-6;
    for q in configs(table.dof(), 100) {
        let v = eval(&d.graph, &q);
        let r0 = fk_values(&d, &q);
        for (i, col) in d.jacobian.iter().enumerate() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let (fp, fm) = (fk_values(&d, &qp), fk_values(&d, &qm));
            let dfk: Vec<f64> = fp
                .iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            // Linear velocity: dp/dq. Angular: the axial vector of dR R^T.
            let w =
                |a: usize, b: usize| (0..3).map(|k| dfk[3 * a + k] * r0[3 * b + k]).sum::<f64>();
            let numeric = [dfk[9], dfk[10], dfk[11], w(2, 1), w(0, 2), w(1, 0)];
            for row in 0..6 {
                let got = v[col[row].index()];
                assert!(
                    (got - numeric[row]).abs() < 1e-6,
                    "J[{row}][{i}] = {got}, numeric {}",
                    numeric[row]
                );
            }
        }
    }
}

#[test]
fn jaco2_fk_matches_the_textbook_product() {
    check_fk(&jaco2());
}

#[test]
fn mixed_tables_match_in_both_conventions() {
    check_fk(&mixed(Convention::Standard));
    check_fk(&mixed(Convention::Modified));
}

#[test]
fn jacobians_match_central_differences() {
    check_jacobian(&jaco2());
    check_jacobian(&mixed(Convention::Standard));
    check_jacobian(&mixed(Convention::Modified));
}

#[test]
fn jaco2_home_pose() {
    let d = derive(&jaco2());
    let q = [283.24f64, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(f64::to_radians);
    let fk = fk_values(&d, &q);
    let p = [fk[9], fk[10], fk[11]];
    let want = [0.2113, -0.2656, 0.5065];
    for k in 0..3 {
        assert!((p[k] - want[k]).abs() < 5e-5, "p = {p:?}");
    }
}

#[test]
fn structure_is_exploited() {
    let d = derive(&jaco2());
    // The tool point lies on joint 7's axis: its linear column folds to exact zeros.
    for row in 0..3 {
        assert!(d.graph.is_const(d.jacobian[6][row], 0.0));
    }
    // Exact twists: no sine or cosine of a constant survives, one sin_cos per joint.
    let p = lower(&d.graph, &d.fk_outputs());
    assert_eq!(p.counts.sin_cos, 7);
    assert_eq!(p.counts.div + p.counts.sqrt, 0);
}

#[test]
fn programs_evaluate_like_the_graph() {
    for table in [
        jaco2(),
        mixed(Convention::Standard),
        mixed(Convention::Modified),
    ] {
        let d = derive(&table);
        let outs: Vec<_> = d
            .fk_outputs()
            .into_iter()
            .chain(d.jacobian_outputs())
            .collect();
        let p = lower(&d.graph, &outs);
        for q in configs(table.dof(), 20) {
            let v = eval(&d.graph, &q);
            let got = p.eval(&q);
            for (o, g) in outs.iter().zip(&got) {
                assert_eq!(v[o.index()].to_bits(), g.to_bits());
            }
        }
    }
}

#[test]
fn operation_counts() {
    let d = derive(&jaco2());
    let fk = lower(&d.graph, &d.fk_outputs());
    let jac = lower(&d.graph, &d.jacobian_outputs());
    let outs: Vec<_> = d
        .fk_outputs()
        .into_iter()
        .chain(d.jacobian_outputs())
        .collect();
    let both = lower(&d.graph, &outs);
    eprintln!("jaco2 fk {:?} = {}", fk.counts, fk.counts.arithmetic());
    eprintln!(
        "jaco2 jacobian {:?} = {}",
        jac.counts,
        jac.counts.arithmetic()
    );
    eprintln!(
        "jaco2 fk_jacobian {:?} = {}",
        both.counts,
        both.counts.arithmetic()
    );
    // CasADi's generated code for the same arm: 305 arithmetic operations plus 7 sin/cos pairs.
    assert!(both.counts.arithmetic() <= 305);
    assert!(both.counts.arithmetic() <= fk.counts.arithmetic() + jac.counts.arithmetic());
}

#[test]
fn emitted_tokens_parse_as_rust() {
    let tokens = crate::compile(&jaco2()).tokens();
    let file: syn::File = syn::parse2(tokens).expect("emitted code parses");
    assert!(!file.items.is_empty());
    if std::env::var_os("DHKIN_PRINT_EMIT").is_some() {
        eprintln!("{}", prettyplease::unparse(&file));
    }
}
