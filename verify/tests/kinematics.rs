//! The generated kinematics of every bundled arm against independent numerics (`verify::suite!`:
//! the generic D-H chain, central differences, dual numbers, its own f32 instantiation, the
//! predicates against the SVD, the closed-form IK round trip), and facts about single arms.

use generated_kin::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};

// The property suite of each bundled arm: the same `verify::suite!` a user's crate writes.
verify::suite!(Jaco2, module = jaco2, cases = 128);
verify::suite!(Puma560, module = puma560, cases = 128);
verify::suite!(Panda, module = panda, cases = 128);
verify::suite!(Ur5, module = ur5, cases = 128);
verify::suite!(Iiwa14, module = iiwa14, cases = 128);

#[test]
fn jaco2_home_pose_is_the_papers() {
    let q = [283.24f64, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(f64::to_radians);
    let pose = Jaco2::fk(&q);
    let round4 = |x: f64| (x * 1e4).round() / 1e4;
    assert_eq!(pose.translation.map(round4), [0.2113, -0.2656, 0.5065]);
    assert_eq!(pose.euler_xyz().map(round4), [1.6477, 1.1081, 0.1282]);
}

#[test]
fn jaco2_costs_no_more_than_casadi() {
    // CasADi's generated FK+Jacobian for the same arm: 305 arithmetic operations, 7 sin/cos.
    let ops = std::hint::black_box(Jaco2::FK_JACOBIAN_OPS);
    assert!(ops.arithmetic() <= 305, "{ops:?}");
    assert!(ops.sin_cos <= 7);
}

#[test]
fn tables_are_exact_where_written_exactly() {
    // alpha = pi/2 is kept exact through the derivation: the tool point lies on joint 7's axis,
    // and its column of the Jacobian is exactly zero for every q.
    let j = Jaco2::jacobian(&[0.3, 1.9, -0.4, 2.2, 0.1, 2.0, 0.5]);
    assert_eq!([j[0][6], j[1][6], j[2][6]], [0.0; 3]);
}
