//! The property suite of one generated arm, as a library: [`suite!`](macro@crate::suite) expands to a
//! test module whose properties call the functions here. Each returns a proptest failure that
//! names the property and the configuration (proptest then shrinks it and prints the smallest
//! failing one).
//!
//! ```
//! generated_kin::arm!(file = "arms/scara.dh");        // relative to the crate's Cargo.toml
//! verify::suite!(Scara);                              // every property, default case counts
//! verify::suite!(Scara, module = scara_quick, cases = 16, skip = [f32_agrees_with_f64]);
//! # fn main() {}
//! ```
//!
//! Properties (the names `skip` takes): [`PROPERTIES`].

pub use generated_kin::closed_form::Plan;
use generated_kin::closed_form::{Class, PlanShape, PoeArm, Position, distance};
use generated_kin::dual::Dual;
use generated_kin::pose_error::pose_residuals;
use generated_kin::{
    ArmChain, Chain, GeneratedArm, JointLimits, Kinematics, Singularities, SingularityInfo,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::numeric::{central_jacobian, orthonormality_error};
use crate::strategies::{any_config, config_in_limits};

/// Every property of the suite, by the name of its test.
pub const PROPERTIES: [&str; 11] = [
    "fk_and_jacobian_equal_the_generic_chain",
    "lane_and_scalar_forms_agree",
    "jacobian_equals_central_differences",
    "jacobian_equals_dual_numbers",
    "fk_jacobian_equals_fk_and_jacobian",
    "rotation_is_orthonormal",
    "f32_agrees_with_f64",
    "det_jjt_equals_numeric_determinant",
    "each_condition_loses_rank",
    "full_rank_away_from_conditions",
    "ik_round_trip",
];

/// Configurations the kinematic properties run on: anywhere (`|q| <= 4 pi`) or within the
/// limits (an arm's `CHAIN.limits()`), with joints pushed to their limits
/// ([`config_in_limits`]).
pub fn configurations<const N: usize>(
    limits: [Option<JointLimits>; N],
) -> impl Strategy<Value = [f64; N]> + use<N> {
    prop_oneof![any_config::<N>(), config_in_limits::<N>(limits)]
}

fn max_abs_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter().zip(b).fold(0.0, |worst: f64, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() { f64::NAN } else { worst.max(d) }
    })
}

/// Fails with `property: message at q` unless `ok`.
fn require<const N: usize>(
    ok: bool,
    property: &str,
    q: &[f64; N],
    message: impl FnOnce() -> String,
) -> Result<(), TestCaseError> {
    if ok {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{property}: {} at q = {q:?}",
            message()
        )))
    }
}

/// `fk` and `jacobian` equal the generic chain of the arm's general chain (its `CHAIN`) to
/// 1e-12.
pub fn fk_and_jacobian_equal_the_generic_chain<A: GeneratedArm<N>, const N: usize>(
    arm: &A,
    chain: &ArmChain<N>,
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let chain = Chain::from_chain(chain);
    let name = "fk_and_jacobian_equal_the_generic_chain";
    let err = max_abs_diff(&arm.fk(q).to_row_major(), &chain.fk(q).to_row_major());
    require(err < 1e-12, name, q, || format!("fk differs by {err:e}"))?;
    let err = max_abs_diff(
        arm.jacobian(q).iter().flatten(),
        chain.jacobian(q).iter().flatten(),
    );
    require(err < 1e-12, name, q, || {
        format!("jacobian differs by {err:e}")
    })
}

/// The `f64` functions of [`Kinematics`] (the lane form, where the build targets AVX2 and FMA)
/// equal the generic entry points in `f64` (the scalar form) to 1e-15 times the largest entry
/// (at least 1): `fk`, `jacobian` and `fk_jacobian`. (In a build without AVX2 both are the
/// scalar form, and equal.)
pub fn lane_and_scalar_forms_agree<A: GeneratedArm<N>, const N: usize>(
    arm: &A,
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let name = "lane_and_scalar_forms_agree";
    let (pose, jac) = (A::fk_in(q).to_row_major(), A::jacobian_in(q));
    let (both_pose, both_jac) = arm.fk_jacobian(q);
    let errors = [
        ("fk", max_abs_diff(&arm.fk(q).to_row_major(), &pose)),
        (
            "jacobian",
            max_abs_diff(arm.jacobian(q).iter().flatten(), jac.iter().flatten()),
        ),
        (
            "fk_jacobian's pose",
            max_abs_diff(&both_pose.to_row_major(), &pose),
        ),
        (
            "fk_jacobian's jacobian",
            max_abs_diff(both_jac.iter().flatten(), jac.iter().flatten()),
        ),
    ];
    // Both forms round differently (other products fused, other sums first): a few ulps of
    // the largest entry, so the bound grows with the arm's reach past 1 m.
    let scale = pose
        .iter()
        .chain(jac.iter().flatten())
        .fold(1.0f64, |m, v| m.max(v.abs()));
    let tolerance = 1e-15 * scale;
    for (what, err) in errors {
        require(err <= tolerance, name, q, || {
            format!("{what} differs by {err:e} (tolerance {tolerance:e})")
        })?;
    }
    Ok(())
}

/// The Jacobian equals central differences of `fk` (step 1e-6) to 1e-6.
pub fn jacobian_equals_central_differences<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let numeric = central_jacobian(A::fk_in::<f64>, q, 1e-6);
    let err = max_abs_diff(A::jacobian_in(q).iter().flatten(), numeric.iter().flatten());
    require(err < 1e-6, "jacobian_equals_central_differences", q, || {
        format!("differs by {err:e}")
    })
}

/// The Jacobian equals the derivatives of `fk` in dual numbers to 1e-12.
pub fn jacobian_equals_dual_numbers<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let pose = A::fk_in(&Dual::<N>::seed(q));
    let r = pose.rotation.map(|row| row.map(|x| x.re));
    let jac = A::jacobian_in(q);
    let mut err: f64 = 0.0;
    for i in 0..N {
        let dp = pose.translation.map(|x| x.eps[i]);
        let dr = pose.rotation.map(|row| row.map(|x| x.eps[i]));
        // Angular velocity: the axial vector of dR R^T.
        let w = |a: usize, b: usize| (0..3).map(|k| dr[a][k] * r[b][k]).sum::<f64>();
        let col = [dp[0], dp[1], dp[2], w(2, 1), w(0, 2), w(1, 0)];
        for row in 0..6 {
            err = err.max((jac[row][i] - col[row]).abs());
        }
    }
    require(err < 1e-12, "jacobian_equals_dual_numbers", q, || {
        format!("differs by {err:e}")
    })
}

/// `fk_jacobian` equals `fk` and `jacobian` to 1e-14 (equal to rounding: a product shared in
/// one function and not the other may round differently where the target fuses multiply-adds).
pub fn fk_jacobian_equals_fk_and_jacobian<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let (pose, jac) = A::fk_jacobian_in(q);
    let err = max_abs_diff(&pose.to_row_major(), &A::fk_in(q).to_row_major()).max(max_abs_diff(
        jac.iter().flatten(),
        A::jacobian_in(q).iter().flatten(),
    ));
    require(err < 1e-14, "fk_jacobian_equals_fk_and_jacobian", q, || {
        format!("differs by {err:e}")
    })
}

/// The rotation of `fk` is orthonormal with determinant 1, to 1e-13.
pub fn rotation_is_orthonormal<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let err = orthonormality_error(&A::fk_in(q).rotation);
    require(err < 1e-13, "rotation_is_orthonormal", q, || {
        format!("R R^T - I or det R - 1: {err:e}")
    })
}

/// The f32 instantiation agrees with f64 at the same (f32-rounded) configuration to 1e-4.
pub fn f32_agrees_with_f64<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let q32 = q.map(|x| x as f32);
    let q64 = q32.map(f64::from);
    let (p32, j32) = A::fk_jacobian_in(&q32);
    let (p64, j64) = A::fk_jacobian_in(&q64);
    let a: Vec<f64> = p32.to_row_major().iter().map(|&x| f64::from(x)).collect();
    let b: Vec<f64> = j32.iter().flatten().map(|&x| f64::from(x)).collect();
    let err = max_abs_diff(&a, &p64.to_row_major()).max(max_abs_diff(&b, j64.iter().flatten()));
    require(err < 1e-4, "f32_agrees_with_f64", &q64, || {
        format!("differs by {err:e}")
    })
}

/// The singular values of the arm's Jacobian at `q`.
fn sigma_min<A: GeneratedArm<N>, const N: usize>(q: &[f64; N]) -> (f64, DMatrix<f64>) {
    let j = A::jacobian_in(q);
    let m = DMatrix::from_fn(6, N, |r, c| j[r][c]);
    (m.clone().svd(false, false).singular_values.min(), m)
}

/// The derived `det(J J^T)` (`det(J^T J)` below six joints) equals nalgebra's LU determinant
/// of the Jacobian's Gram matrix to 1e-9 relative (1e-13 absolute).
pub fn det_jjt_equals_numeric_determinant<A: GeneratedArm<N>, const N: usize>(
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let (_, j) = sigma_min::<A, N>(q);
    let want = if N >= 6 {
        (&j * j.transpose()).determinant()
    } else {
        (j.transpose() * &j).determinant()
    };
    let det = A::det_jjt_in(q);
    require(
        (det - want).abs() <= 1e-9 * want.abs() + 1e-13,
        "det_jjt_equals_numeric_determinant",
        q,
        || format!("{det:e} against {want:e}"),
    )
}

/// Drives the factors `which` to zero by Gauss-Newton from `q` (minimum-norm steps; `factors`
/// gives their values and gradients, dual numbers through the emitted predicates).
pub fn solve_condition<const N: usize>(
    factors: impl Fn(&[f64; N]) -> Vec<Dual<N>>,
    which: &[usize],
    mut q: [f64; N],
) -> Option<[f64; N]> {
    for _ in 0..100 {
        let v = factors(&q);
        let f: Vec<f64> = which
            .iter()
            .map(|&i| v.get(i).map_or(f64::NAN, |d| d.re))
            .collect();
        if f.iter().all(|x| x.abs() < 1e-14) {
            return Some(q);
        }
        if f.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let jac = DMatrix::from_fn(which.len(), N, |r, c| v[which[r]].eps[c]);
        let step = jac
            .svd(true, true)
            .solve(&DVector::from_vec(f), 1e-12)
            .ok()?;
        for k in 0..N {
            q[k] -= step[k];
        }
    }
    None
}

/// On each derived condition (driven to zero from `q0`, condition `which` modulo their
/// count), the Jacobian loses rank (`sigma_min < 1e-9`) and the report puts the condition's
/// class at distance below 1e-9. `Ok` when the arm has no conditions; a start from which
/// Gauss-Newton does not converge is rejected (proptest draws another).
pub fn each_condition_loses_rank<A, const N: usize>(
    arm: &A,
    factors: impl Fn(&[f64; N]) -> Vec<Dual<N>>,
    q0: [f64; N],
    which: usize,
) -> Result<(), TestCaseError>
where
    A: GeneratedArm<N> + Singularities<N>,
{
    let info: &SingularityInfo = arm.singularity_info();
    let Some(condition) = info.conditions.get(which % info.conditions.len().max(1)) else {
        return Ok(());
    };
    let Some(q) = solve_condition(&factors, condition.factors, q0) else {
        return Err(TestCaseError::reject(
            "Gauss-Newton did not converge from this start",
        ));
    };
    let (s, _) = sigma_min::<A, N>(&q);
    let name = "each_condition_loses_rank";
    require(s < 1e-9, name, &q, || {
        format!(
            "{:?} condition {:?}: sigma_min {s:e}",
            condition.class, condition.factors
        )
    })?;
    let report = arm.singularity_report(&q, &mut vec![0.0; info.factors.len()]);
    let d = report.distance[condition.class as usize];
    require(d < 1e-9, name, &q, || {
        format!("the {} class is at distance {d:e}", condition.class.name())
    })
}

/// With no derived condition within 0.1, the Jacobian has full rank (`sigma_min > 1e-6`).
pub fn full_rank_away_from_conditions<A, const N: usize>(
    arm: &A,
    q: &[f64; N],
) -> Result<(), TestCaseError>
where
    A: GeneratedArm<N> + Singularities<N>,
{
    let info = arm.singularity_info();
    if info.conditions.is_empty() {
        return Ok(());
    }
    // sigma_min shrinks like the product of the distances when several conditions are close
    // at once (a CI run found the PUMA at wrist 0.007, boundary 0.012, internal 0.06: sigma_min
    // 1.2e-7), so "away" means every class farther than 0.1.
    let report = arm.singularity_report(q, &mut vec![0.0; info.factors.len()]);
    if report.near(0.1).next().is_some() {
        return Ok(());
    }
    let (s, _) = sigma_min::<A, N>(q);
    require(s > 1e-6, "full_rank_away_from_conditions", q, || {
        format!("no condition within 0.1 but sigma_min {s:e}")
    })
}

/// The closed-form plan of the arm's general chain (its `CHAIN`), if one fits: every shape the
/// interpreter serves (each class, forwards and reversed, each free joint of a 7R arm) tried
/// numerically ([`Plan::new`] checks the axis data against the shape).
pub fn plan<const N: usize>(chain: &ArmChain<N>) -> Option<Plan<N>> {
    let arm = PoeArm::from_chain(chain).ok()?;
    let classes = [
        Class::SphericalWrist {
            position: Position::TwoIntersecting,
        },
        Class::SphericalWrist {
            position: Position::TwoParallel,
        },
        Class::ThreeParallel,
    ];
    let free: Vec<Option<usize>> = match N {
        6 => vec![None],
        7 => (0..7).map(Some).collect(),
        _ => return None,
    };
    for class in classes {
        for reversed in [false, true] {
            for &free_joint in &free {
                let shape = PlanShape {
                    class,
                    reversed,
                    free_joint,
                };
                if let Ok(plan) = Plan::new(arm, shape) {
                    return Some(plan);
                }
            }
        }
    }
    None
}

/// The smallest singular value of the Jacobian below which the IK round trip is not asked of
/// a configuration: near a singularity the plans snap to it (the UR5 at `q5 = 1e-6` returns
/// `q5 = 0`, flagged inexact, 1e-6 rad off), and the solutions there are a continuum.
pub const IK_SIGMA_MIN: f64 = 1e-3;

/// Every exact closed-form solution of `fk(q)` reaches it (1e-9 m and rad) and one of them is
/// `q` modulo `2 pi` (1e-6), for `q` within the limits and at least [`IK_SIGMA_MIN`] from
/// singular; `Ok` without a plan.
pub fn ik_round_trip<A: GeneratedArm<N>, const N: usize>(
    arm: &A,
    plan: Option<&Plan<N>>,
    q: &[f64; N],
) -> Result<(), TestCaseError> {
    let Some(plan) = plan else {
        return Ok(());
    };
    if sigma_min::<A, N>(q).0 < IK_SIGMA_MIN {
        return Ok(());
    }
    let target = arm.fk(q);
    let free = plan.free_joint().map(|j| q[j]);
    let name = "ik_round_trip";
    let solutions = plan
        .solve(&target, free, Some(q))
        .map_err(|e| TestCaseError::fail(format!("{name}: {e} at q = {q:?}")))?;
    let mut nearest = f64::INFINITY;
    for s in solutions.iter().filter(|s| s.exact) {
        let (dp, dr) = pose_residuals(&target, &arm.fk(&s.q));
        require(dp < 1e-9 && dr < 1e-9, name, q, || {
            format!("solution {:?} misses the pose by {dp:e} m, {dr:e} rad", s.q)
        })?;
        nearest = nearest.min(distance(&s.q, q));
    }
    require(nearest < 1e-6, name, q, || {
        format!("no solution within 1e-6 of q (nearest {nearest:e})")
    })
}
