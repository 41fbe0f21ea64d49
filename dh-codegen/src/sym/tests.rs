use super::*;

fn vars(g: &mut Graph) -> (ExprId, ExprId, ExprId) {
    (g.input(0), g.input(1), g.input(2))
}

#[test]
fn hash_consing_stores_each_subexpression_once() {
    let mut g = Graph::new();
    let (x, y, _) = vars(&mut g);
    let a = g.mul(x, y);
    let b = g.mul(y, x);
    assert_eq!(a, b, "multiplication commutes");
    let n = g.len();
    let s1 = g.add(a, x);
    let s2 = g.add(x, b);
    assert_eq!(s1, s2);
    assert_eq!(g.len(), n + 1);
}

#[test]
fn zeros_and_ones_propagate() {
    let mut g = Graph::new();
    let (x, y, _) = vars(&mut g);
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    assert_eq!(g.mul(x, zero), zero);
    assert_eq!(g.mul(one, x), x);
    assert_eq!(g.add(zero, y), y);
    assert_eq!(g.sub(y, zero), y);
    assert_eq!(g.sub(x, x), zero);
    let m1 = g.constant(-1.0);
    let nx = g.mul(m1, x);
    assert_eq!(g.node(nx), Node::Neg(x));
    assert_eq!(g.neg(nx), x);
    assert_eq!(g.div(x, one), x);
}

#[test]
fn constants_fold() {
    let mut g = Graph::new();
    let a = g.constant(2.0);
    let b = g.constant(3.5);
    let s = g.add(a, b);
    assert_eq!(g.as_const(s), Some(5.5));
    let p = g.mul(a, b);
    assert_eq!(g.as_const(p), Some(7.0));
    let x = g.input(0);
    let ax = g.mul(a, x);
    let bax = g.mul(b, ax);
    // 3.5 * (2 * x) = 7 * x, the same node as 7 * x built directly
    let sevenx = g.mul(p, x);
    assert_eq!(bax, sevenx);
    let negz = g.constant(-0.0);
    assert_eq!(g.as_const(negz).map(f64::to_bits), Some(0.0f64.to_bits()));
}

#[test]
fn negations_are_absorbed_by_sums() {
    let mut g = Graph::new();
    let (x, y, z) = vars(&mut g);
    let ny = g.neg(y);
    let s = g.add(x, ny);
    assert_eq!(g.node(s), Node::Sub(x, y));
    let nx = g.neg(x);
    let t = g.add(nx, ny);
    assert!(matches!(g.node(t), Node::Neg(_)));
    // -(x*y) * -z = (x*y)*z
    let xy = g.mul(x, y);
    let nxy = g.neg(xy);
    let nz = g.neg(z);
    let p = g.mul(nxy, nz);
    assert_eq!(p, g.mul(xy, z));
    // negative constants become negations of positive products
    let m2 = g.constant(-2.0);
    let q = g.mul(m2, x);
    assert!(matches!(g.node(q), Node::Neg(_)));
    let w = g.sub(z, q);
    assert!(matches!(g.node(w), Node::Add(..)));
}

#[test]
fn sin_and_cos_of_negation() {
    let mut g = Graph::new();
    let x = g.input(0);
    let nx = g.neg(x);
    let sx = g.sin(x);
    let s = g.sin(nx);
    assert_eq!(g.node(s), Node::Neg(sx));
    assert_eq!(g.cos(nx), g.cos(x));
}

#[test]
fn eval_matches_direct_arithmetic() {
    let mut g = Graph::new();
    let (x, y, z) = vars(&mut g);
    let sx = g.sin(x);
    let cy = g.cos(y);
    let p = g.mul(sx, cy);
    let q = g.sub(p, z);
    let r = g.div(q, y);
    let inputs = [0.3, -1.7, 2.5];
    let v = eval(&g, &inputs);
    let expected = ((0.3f64).sin() * (-1.7f64).cos() - 2.5) / -1.7;
    assert!((v[r.index()] - expected).abs() < 1e-15);
}

#[test]
fn infix_printing() {
    let mut g = Graph::new();
    let (x, y, z) = vars(&mut g);
    let s = g.add(x, y);
    let p = g.mul(s, z);
    assert_eq!(g.to_infix(p), "q3*(q1 + q2)");
    let d = g.sub(z, s);
    assert_eq!(g.to_infix(d), "q3 - (q1 + q2)");
}
