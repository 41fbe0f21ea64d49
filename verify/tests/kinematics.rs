//! The generated kinematics of every bundled arm against independent numerics: the generic
//! D-H chain, central differences, dual numbers, and its own f32 instantiation.

use generated_kin::arms::{Jaco2, Panda, Puma560};
use generated_kin::{Chain, Kinematics};
use proptest::prelude::*;
use verify::Dual;
use verify::numeric::{central_jacobian, orthonormality_error};
use verify::strategies::{any_config, cases, config_in_limits};

fn max_abs_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Stamps out the same properties for each bundled arm.
macro_rules! arm_properties {
    ($module:ident, $arm:ident, $n:literal) => {
        mod $module {
            use super::*;

            fn check_against_chain(q: &[f64; $n]) -> Result<(), TestCaseError> {
                let chain = Chain::new(&$arm::TABLE);
                let (generated, reference) = ($arm::fk(q), chain.fk(q));
                let err = max_abs_diff(generated.to_row_major().iter(), reference.to_row_major().iter());
                prop_assert!(err < 1e-12, "fk differs from the generic chain by {err:e} at {q:?}");
                let (jg, jr) = ($arm::jacobian(q), chain.jacobian(q));
                let err = max_abs_diff(jg.iter().flatten(), jr.iter().flatten());
                prop_assert!(err < 1e-12, "jacobian differs from the generic chain by {err:e}");
                Ok(())
            }

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(cases(128)))]

                #[test]
                fn fk_and_jacobian_equal_the_generic_chain(q in any_config::<$n>()) {
                    check_against_chain(&q)?;
                }

                #[test]
                fn fk_and_jacobian_equal_the_generic_chain_within_limits(
                    q in config_in_limits::<$n>($arm::TABLE.limits)
                ) {
                    check_against_chain(&q)?;
                }

                #[test]
                fn jacobian_equals_central_differences(q in any_config::<$n>()) {
                    let numeric = central_jacobian($arm::fk, &q, 1e-6);
                    let err = max_abs_diff($arm::jacobian(&q).iter().flatten(), numeric.iter().flatten());
                    prop_assert!(err < 1e-6, "jacobian vs central differences: {err:e}");
                }

                #[test]
                fn jacobian_equals_dual_number_derivatives(q in any_config::<$n>()) {
                    let pose = $arm::fk(&Dual::<$n>::seed(&q));
                    let r = pose.rotation.map(|row| row.map(|x| x.re));
                    let jac = $arm::jacobian(&q);
                    for i in 0..$n {
                        let dp = pose.translation.map(|x| x.eps[i]);
                        let dr = pose.rotation.map(|row| row.map(|x| x.eps[i]));
                        // Angular velocity: the axial vector of dR R^T.
                        let w = |a: usize, b: usize| (0..3).map(|k| dr[a][k] * r[b][k]).sum::<f64>();
                        let col = [dp[0], dp[1], dp[2], w(2, 1), w(0, 2), w(1, 0)];
                        for row in 0..6 {
                            let err = (jac[row][i] - col[row]).abs();
                            prop_assert!(err < 1e-12, "J[{row}][{i}] vs dual numbers: {err:e}");
                        }
                    }
                }

                #[test]
                fn fk_jacobian_equals_fk_and_jacobian(q in any_config::<$n>()) {
                    // Equal to rounding: where the target fuses multiply-adds, a product shared in
                    // one function and not in the other may round differently.
                    let (pose, jac) = $arm::fk_jacobian(&q);
                    let err = max_abs_diff(pose.to_row_major().iter(), $arm::fk(&q).to_row_major().iter());
                    prop_assert!(err < 1e-14, "fk_jacobian's pose vs fk: {err:e}");
                    let err = max_abs_diff(jac.iter().flatten(), $arm::jacobian(&q).iter().flatten());
                    prop_assert!(err < 1e-14, "fk_jacobian's jacobian vs jacobian: {err:e}");
                    let (tp, tj) = Kinematics::fk_jacobian(&$arm, &q);
                    prop_assert_eq!((tp, tj), (pose, jac));
                }

                #[test]
                fn f32_agrees_within_1e_4(q in any_config::<$n>()) {
                    let q32 = q.map(|x| x as f32);
                    // Compare at the same (f32-rounded) configuration.
                    let q64 = q32.map(f64::from);
                    let (p32, j32) = $arm::fk_jacobian(&q32);
                    let (p64, j64) = $arm::fk_jacobian(&q64);
                    let a: Vec<f64> = p32.to_row_major().iter().map(|&x| f64::from(x)).collect();
                    let err = max_abs_diff(a.iter(), p64.to_row_major().iter());
                    prop_assert!(err < 1e-4, "f32 fk differs by {err:e}");
                    let a: Vec<f64> = j32.iter().flatten().map(|&x| f64::from(x)).collect();
                    let err = max_abs_diff(a.iter(), j64.iter().flatten());
                    prop_assert!(err < 1e-4, "f32 jacobian differs by {err:e}");
                }

                #[test]
                fn rotation_is_orthonormal(q in any_config::<$n>()) {
                    let err = orthonormality_error(&$arm::fk(&q).rotation);
                    prop_assert!(err < 1e-13, "R R^T - I or det R - 1: {err:e}");
                }
            }
        }
    };
}

arm_properties!(jaco2, Jaco2, 7);
arm_properties!(puma560, Puma560, 6);
arm_properties!(panda, Panda, 7);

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
