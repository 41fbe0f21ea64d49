//! Numerical inverse kinematics for any arm through [`Kinematics`]: the paper's Algorithm 2
//! (pseudo-inverse Newton steps with a null-space term) and a damped Levenberg-Marquardt
//! solver with random restarts.
//!
//! Both iterate on the pose error `e = [p_t - p(q); log(R_t R(q)^T)]` (world coordinates, see
//! [`pose_error`]), which the geometric Jacobian maps to first
//! order: `e ~ J dq`. All linear algebra is on fixed-size nalgebra matrices
//! (`SMatrix<f64, 6, N>`, `Matrix6`): nothing is allocated, in the loop or outside it.
//!
//! Joint handling, both solvers: after each step a joint with limits is moved to its in-limit
//! representative modulo 2 pi, or clamped onto the nearer limit (around the circle) when it has
//! none; a joint without limits is left unwrapped during the iteration and reported as the
//! representative nearest the seed.

use nalgebra::{Cholesky, Matrix6, SMatrix, SVector, Vector6};

use super::error::IkError;
use super::options::{LmOptions, NullSpace, NumericOptions, Tolerance, positive};
use super::report::IkSolution;
use super::{check_seed, project_into_limits, validate_target, wrap_angle};
use crate::kinematics::Kinematics;
use crate::pose::{Jacobian, Pose};
use crate::pose_error::{error_norms, pose_error, pose_residuals};
use crate::rng::XorShift;
use crate::table::JointLimits;

/// The Jacobian as a nalgebra matrix.
#[inline]
fn to_matrix<const N: usize>(j: &Jacobian<f64, N>) -> SMatrix<f64, 6, N> {
    SMatrix::<f64, 6, N>::from_fn(|r, c| j[r][c])
}

/// Sum of squares.
#[inline]
fn squared(e: &[f64; 6]) -> f64 {
    e.iter().map(|x| x * x).sum()
}

/// Whether a pose error meets the tolerance.
#[inline]
fn converged(e: &[f64; 6], tolerance: &Tolerance) -> bool {
    let (p, o) = error_norms(e);
    p <= tolerance.position_m && o <= tolerance.orientation_rad
}

/// The solution value at `q`: joints without limits moved to the representative nearest
/// `seed`, residuals recomputed when that moved anything (rounding of `sin(x + 2 pi k)`).
fn finish<K: Kinematics<N>, const N: usize>(
    kin: &K,
    target: &Pose<f64>,
    q: &[f64; N],
    e: &[f64; 6],
    seed: &[f64; N],
    limits: &[Option<JointLimits>; N],
) -> IkSolution<N> {
    let mut out = *q;
    let mut moved = false;
    for i in 0..N {
        if limits[i].is_none() {
            let r = seed[i] + wrap_angle(q[i] - seed[i]);
            moved |= r != q[i];
            out[i] = r;
        }
    }
    let (mut position_error_m, mut orientation_error_rad) = error_norms(e);
    if moved {
        let (p, o) = pose_residuals(target, &kin.fk(&out));
        if p.max(o) <= position_error_m.max(orientation_error_rad) + 1e-15 {
            position_error_m = p;
            orientation_error_rad = o;
        } else {
            out = *q;
        }
    }
    IkSolution {
        q: out,
        position_error_m,
        orientation_error_rad,
        iterations: 0,
        restarts: 0,
        singular_steps: 0,
        branch: None,
    }
}

/// `sqrt(det(J J^T))` at `q` (0 when `J J^T` is not positive definite).
fn manipulability<K: Kinematics<N>, const N: usize>(kin: &K, q: &[f64; N]) -> f64 {
    let j = to_matrix(&kin.jacobian(q));
    match Cholesky::new(j * j.transpose()) {
        Some(ch) => ch.determinant().max(0.0).sqrt(),
        None => 0.0,
    }
}

/// The null-space vector `phi` at `q`.
fn null_space_phi<K: Kinematics<N>, const N: usize>(
    kin: &K,
    q: &[f64; N],
    limits: &[Option<JointLimits>; N],
    objective: &NullSpace,
) -> Option<SVector<f64, N>> {
    match *objective {
        NullSpace::None => None,
        NullSpace::JointLimits { gain } => Some(SVector::<f64, N>::from_fn(|i, _| {
            limits[i].map_or(0.0, |l| {
                let range = l.upper - l.lower;
                if range > 0.0 {
                    // -gain * d/dq ((q - mid) / range)^2
                    -gain * 2.0 * (q[i] - 0.5 * (l.lower + l.upper)) / (range * range)
                } else {
                    0.0
                }
            })
        })),
        NullSpace::Manipulability { gain, step } => {
            let mut phi = SVector::<f64, N>::zeros();
            for i in 0..N {
                let (mut qp, mut qm) = (*q, *q);
                qp[i] += step;
                qm[i] -= step;
                phi[i] =
                    gain * (manipulability(kin, &qp) - manipulability(kin, &qm)) / (2.0 * step);
            }
            Some(phi)
        }
    }
}

/// Algorithm 2: `q <- q + step (J^+ e + (I - J^+ J) phi)`, `J^+ = J^T (J J^T)^-1`, from
/// `seed`, until the residuals meet `options.tolerance`.
///
/// `J J^T` is factorised by Cholesky (6x6, no SVD); when the factorisation fails or its
/// smallest pivot is below `options.singular_pivot`, the step is the damped
/// `J^T (J J^T + mu I)^-1 e` (`mu = options.singular_damping`) and the solution's
/// `singular_steps` counts it. The step is scaled down so that no joint moves more than
/// `options.max_joint_step`, then joints are wrapped / clamped (module documentation).
///
/// Errors: the target's ([`validate_target`]); a non-finite seed; a non-positive parameter
/// ([`IkError::InvalidParameter`]); [`IkError::NotConverged`] with the best iterate when
/// `options.max_iterations` steps do not reach the tolerance (a pose out of reach ends here).
pub fn solve_numeric<K: Kinematics<N>, const N: usize>(
    kin: &K,
    target: &Pose<f64>,
    seed: &[f64; N],
    options: &NumericOptions,
) -> Result<IkSolution<N>, IkError<N>> {
    let target = validate_target::<N>(target)?;
    check_seed(seed)?;
    options.tolerance.check()?;
    positive("step", options.step)?;
    positive("max_joint_step", options.max_joint_step)?;
    positive("singular_pivot", options.singular_pivot)?;
    positive("singular_damping", options.singular_damping)?;
    positive("null_space_fade", options.null_space_fade)?;
    match options.null_space {
        NullSpace::None => {}
        NullSpace::JointLimits { gain } => {
            if !gain.is_finite() {
                return Err(IkError::InvalidParameter {
                    name: "null_space.gain",
                    value: gain,
                });
            }
        }
        NullSpace::Manipulability { gain, step } => {
            if !gain.is_finite() {
                return Err(IkError::InvalidParameter {
                    name: "null_space.gain",
                    value: gain,
                });
            }
            positive("null_space.step", step)?;
        }
    }

    let limits = kin.limits();
    let mut q: [f64; N] = core::array::from_fn(|i| project_into_limits(seed[i], limits[i]));
    let mut best: Option<(f64, IkSolution<N>)> = None;
    let mut singular_steps = 0;
    let mut iterations = 0;
    loop {
        let (pose, jac) = kin.fk_jacobian(&q);
        let e = pose_error(&target, &pose);
        if converged(&e, &options.tolerance) {
            let mut sol = finish(kin, &target, &q, &e, seed, &limits);
            if sol.within(&options.tolerance) {
                sol.iterations = iterations;
                sol.singular_steps = singular_steps;
                return Ok(sol);
            }
        }
        let err2 = squared(&e);
        if best.as_ref().is_none_or(|(b, _)| err2 < *b) {
            let mut sol = finish(kin, &target, &q, &e, seed, &limits);
            sol.iterations = iterations;
            sol.singular_steps = singular_steps;
            best = Some((err2, sol));
        }
        if iterations >= options.max_iterations {
            break;
        }
        iterations += 1;

        // A joint on its limit that the step would push further out is locked: its column is
        // removed and the step recomputed, so the other joints take over (else the projection
        // undoes that joint's share every iteration and the iteration stalls).
        let mut j = to_matrix(&jac);
        let mut dq = None;
        // Each pass locks at least one more joint, so N + 1 passes end unlocked.
        for _ in 0..=N {
            let Some((step, singular)) =
                pseudo_inverse_step(kin, &q, &j, &e, err2, &limits, options)
            else {
                break;
            };
            if !lock_joints_pushing_out(&q, &step, &limits, &mut j) {
                singular_steps += usize::from(singular);
                dq = Some(step);
                break;
            }
        }
        let Some(mut dq) = dq else { break };
        dq *= options.step;
        let largest = dq.amax();
        if !largest.is_finite() {
            break;
        }
        if largest > options.max_joint_step {
            dq *= options.max_joint_step / largest;
        }
        for i in 0..N {
            q[i] = project_into_limits(q[i] + dq[i], limits[i]);
        }
    }
    Err(IkError::NotConverged {
        closest: best.map(|(_, s)| s),
        iterations,
    })
}

/// One Algorithm 2 step `J^+ e + (I - J^+ J) phi` (not yet scaled), with `J J^T` damped by
/// `singular_damping` when a pivot of its Cholesky factor falls below `singular_pivot` (then the
/// flag is set); `None` if even the damped matrix does not factor.
fn pseudo_inverse_step<K: Kinematics<N>, const N: usize>(
    kin: &K,
    q: &[f64; N],
    j: &SMatrix<f64, 6, N>,
    e: &[f64; 6],
    err2: f64,
    limits: &[Option<JointLimits>; N],
    options: &NumericOptions,
) -> Option<(SVector<f64, N>, bool)> {
    let jjt: Matrix6<f64> = j * j.transpose();
    let (chol, singular) = match Cholesky::new(jjt) {
        Some(ch)
            if (0..6).all(|i| {
                let l = ch.l_dirty()[(i, i)];
                l * l >= options.singular_pivot
            }) =>
        {
            (ch, false)
        }
        _ => (
            Cholesky::new(jjt + Matrix6::identity() * options.singular_damping)?,
            true,
        ),
    };
    let ev = Vector6::from(*e);
    let mut dq: SVector<f64, N> = j.transpose() * chol.solve(&ev);
    if let Some(mut phi) = null_space_phi(kin, q, limits, &options.null_space) {
        // Locked joints (zero columns) stay out of the null-space motion too.
        for i in 0..N {
            if j.column(i).iter().all(|&v| v == 0.0) {
                phi[i] = 0.0;
            }
        }
        let phi = phi * (err2.sqrt() / options.null_space_fade).min(1.0);
        // (I - J^+ J) phi = phi - J^T (J J^T)^-1 (J phi).
        dq += phi - j.transpose() * chol.solve(&(j * phi));
    }
    Some((dq, singular))
}

/// Zeroes the columns of `j` whose joints sit on a limit that `step` would push further out
/// (and that are not zero already); whether it zeroed any. Both solvers then recompute their
/// step without those joints: else the projection into the limits undoes the locked joints'
/// share of every step, and the iteration stalls against the limit.
fn lock_joints_pushing_out<const N: usize>(
    q: &[f64; N],
    step: &SVector<f64, N>,
    limits: &[Option<JointLimits>; N],
    j: &mut SMatrix<f64, 6, N>,
) -> bool {
    let mut locked = false;
    for i in 0..N {
        if pushes_out(q[i], step[i], limits[i]) && j.column(i).iter().any(|&v| v != 0.0) {
            j.column_mut(i).fill(0.0);
            locked = true;
        }
    }
    locked
}

/// Whether joint value `x`, on (within 1e-12 rad of) a limit of a joint with limits narrower
/// than a turn, would be moved further out by `dx`.
fn pushes_out(x: f64, dx: f64, limits: Option<JointLimits>) -> bool {
    let Some(l) = limits else { return false };
    if l.upper - l.lower >= core::f64::consts::TAU {
        return false;
    }
    (x <= l.lower + 1e-12 && dx < 0.0) || (x >= l.upper - 1e-12 && dx > 0.0)
}

/// The generator of the restarts for `seed` ([`LmOptions::rng_seed`]): the seed mixed with a
/// constant and made odd (never zero), as the restarts have always been drawn, so that
/// solutions do not change with the generator's home.
pub(super) fn restart_rng(seed: u64) -> XorShift {
    XorShift::new(seed ^ 0x2545_F491_4F6C_DD1D | 1)
}

/// Damped Levenberg-Marquardt from `seed`, then from up to `options.max_restarts` random
/// configurations (uniform within the limits, joints without limits in `[-pi, pi]`, drawn from
/// a deterministic generator seeded by `options.rng_seed`).
///
/// Each iteration solves `(J J^T + lambda I) y = e` by Cholesky and tries `dq = J^T y`
/// (equal to `(J^T J + lambda I)^-1 J^T e`), projected into the limits; a joint on a limit that
/// the step would push further out is locked for that step (its column zeroed, the step
/// recomputed), as in [`solve_numeric`]. A step that lowers
/// `|e|^2` is accepted and `lambda` multiplied by `max(1/3, 1 - (2 r - 1)^3)`, `r` the ratio of
/// actual to predicted reduction; a rejected step multiplies `lambda` by `nu` (2, doubling on
/// each consecutive rejection). `lambda` starts at `options.initial_damping` times the largest
/// diagonal entry of `J J^T`. An attempt ends at the tolerance (success), after
/// `options.max_iterations` trial steps, when `lambda` exceeds `options.max_damping`, or after
/// 10 accepted steps in a row each gaining less than `options.stall_ratio`.
///
/// The solution's `iterations` counts the trial steps of all attempts, `restarts` the random
/// restarts used.
///
/// Errors: as [`solve_numeric`]; [`IkError::NotConverged`] with the best iterate of all
/// attempts.
pub fn solve_lm<K: Kinematics<N>, const N: usize>(
    kin: &K,
    target: &Pose<f64>,
    seed: &[f64; N],
    options: &LmOptions,
) -> Result<IkSolution<N>, IkError<N>> {
    let target = validate_target::<N>(target)?;
    check_seed(seed)?;
    options.tolerance.check()?;
    positive("initial_damping", options.initial_damping)?;
    positive("min_damping", options.min_damping)?;
    positive("max_damping", options.max_damping)?;
    if !(options.stall_ratio.is_finite() && options.stall_ratio >= 0.0) {
        return Err(IkError::InvalidParameter {
            name: "stall_ratio",
            value: options.stall_ratio,
        });
    }

    let limits = kin.limits();
    let mut rng = restart_rng(options.rng_seed);
    let mut best: Option<(f64, IkSolution<N>)> = None;
    let mut iterations = 0;
    for attempt in 0..=options.max_restarts {
        let mut q: [f64; N] = if attempt == 0 {
            core::array::from_fn(|i| project_into_limits(seed[i], limits[i]))
        } else {
            core::array::from_fn(|i| match limits[i] {
                Some(l) => rng.uniform(l.lower, l.upper),
                None => rng.uniform(-core::f64::consts::PI, core::f64::consts::PI),
            })
        };
        let (pose, jac) = kin.fk_jacobian(&q);
        let mut e = pose_error(&target, &pose);
        let mut err2 = squared(&e);
        let mut j = to_matrix(&jac);
        let mut jjt: Matrix6<f64> = j * j.transpose();
        let mut lambda = (options.initial_damping * jjt.diagonal().max())
            .clamp(options.min_damping, options.max_damping);
        let mut nu = 2.0;
        let mut stalls = 0;
        let mut steps = 0;
        loop {
            if converged(&e, &options.tolerance) {
                let mut sol = finish(kin, &target, &q, &e, seed, &limits);
                if sol.within(&options.tolerance) {
                    sol.iterations = iterations;
                    sol.restarts = attempt;
                    return Ok(sol);
                }
            }
            if steps >= options.max_iterations {
                break;
            }
            steps += 1;
            iterations += 1;
            // Joints on a limit that the step pushes out are locked, as in Algorithm 2: `jl` is
            // `J` with their columns zeroed, and the step and its predicted gain are `jl`'s.
            let ev = Vector6::from(e);
            let mut jl = j;
            let mut jjt_l = jjt;
            let mut dq = None;
            for _ in 0..=N {
                let Some(chol) = Cholesky::new(jjt_l + Matrix6::identity() * lambda) else {
                    break;
                };
                let step: SVector<f64, N> = jl.transpose() * chol.solve(&ev);
                if !lock_joints_pushing_out(&q, &step, &limits, &mut jl) {
                    dq = Some(step);
                    break;
                }
                jjt_l = jl * jl.transpose();
            }
            let Some(dq) = dq.filter(|dq| dq.amax().is_finite()) else {
                break;
            };
            let q_new: [f64; N] =
                core::array::from_fn(|i| project_into_limits(q[i] + dq[i], limits[i]));
            let (pose_new, jac_new) = kin.fk_jacobian(&q_new);
            let e_new = pose_error(&target, &pose_new);
            let err2_new = squared(&e_new);
            if err2_new < err2 {
                // Gain ratio: actual over predicted reduction of |e|^2 (model e - J dq).
                let predicted = err2 - (ev - jl * dq).norm_squared();
                let r = if predicted > 0.0 {
                    (err2 - err2_new) / predicted
                } else {
                    1.0
                };
                lambda = (lambda * (1.0f64 / 3.0).max(1.0 - (2.0 * r - 1.0).powi(3)))
                    .max(options.min_damping);
                nu = 2.0;
                if err2 - err2_new < options.stall_ratio * err2 {
                    stalls += 1;
                } else {
                    stalls = 0;
                }
                q = q_new;
                e = e_new;
                err2 = err2_new;
                j = to_matrix(&jac_new);
                jjt = j * j.transpose();
                if stalls >= 10 && !converged(&e, &options.tolerance) {
                    break;
                }
            } else {
                lambda *= nu;
                nu *= 2.0;
                if lambda > options.max_damping {
                    break;
                }
            }
        }
        if best.as_ref().is_none_or(|(b, _)| err2 < *b) {
            let mut sol = finish(kin, &target, &q, &e, seed, &limits);
            sol.restarts = attempt;
            best = Some((err2, sol));
        }
    }
    Err(IkError::NotConverged {
        closest: best.map(|(_, mut s)| {
            s.iterations = iterations;
            s
        }),
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arms::Jaco2;

    /// Targets whose configuration has joint 4 on its lower limit (32 deg), from seeds up to
    /// 0.05 rad away: without locking the joint the iteration stalled against the limit (each
    /// of these was `NotConverged` before).
    #[test]
    fn algorithm2_locks_a_joint_that_pushes_against_its_limit() {
        let cases: [([f64; 7], [f64; 7]); 3] = [
            (
                [
                    1.8302423234361056,
                    0.8552113470227672,
                    5.466868698822709,
                    0.5585054050933453,
                    1.469258372520006,
                    5.0576096105394726,
                    -2.4113062040501956,
                ],
                [
                    1.8783677795389873,
                    0.8372141659571601,
                    5.437502968671923,
                    0.5662683334670956,
                    1.4246374639233605,
                    5.010014043363962,
                    -2.4339669610201446,
                ],
            ),
            (
                [
                    4.854715109412404,
                    5.427973926630457,
                    -1.7890194128651924,
                    0.5585054495524043,
                    -3.303188148858465,
                    4.036908034900392,
                    -5.505463413950495,
                ],
                [
                    4.83827311311119,
                    5.441090343723734,
                    -1.7796470207660804,
                    0.5993585709398147,
                    -3.3014259186789414,
                    4.082855972226441,
                    -5.4962805265101995,
                ],
            ),
            (
                [
                    1.2853989029463762,
                    0.8552113399509489,
                    -5.474516763300917,
                    0.558505426763426,
                    -0.012116617619627235,
                    1.1344640640132395,
                    3.2514579381082322,
                ],
                [
                    1.243964648292634,
                    0.8805672962358894,
                    -5.472405276327854,
                    0.5660573201917267,
                    -0.008375629674419838,
                    1.103767086911468,
                    3.2787827881857035,
                ],
            ),
        ];
        let options = NumericOptions::default();
        for (q, seed) in cases {
            let target = Jaco2.fk(&q);
            match solve_numeric(&Jaco2, &target, &seed, &options) {
                Ok(s) => {
                    let (p, o) = pose_residuals(&target, &Jaco2.fk(&s.q));
                    assert!(p <= 1e-9 && o <= 1e-9, "{p:e} m {o:e} rad");
                }
                Err(e) => panic!("from {seed:?}: {e:?}"),
            }
        }
        assert!(pushes_out(
            0.5,
            -1e-3,
            Some(JointLimits {
                lower: 0.5,
                upper: 1.0
            })
        ));
        assert!(!pushes_out(
            0.5,
            1e-3,
            Some(JointLimits {
                lower: 0.5,
                upper: 1.0
            })
        ));
        assert!(!pushes_out(
            0.7,
            -1e-3,
            Some(JointLimits {
                lower: 0.5,
                upper: 1.0
            })
        ));
        assert!(!pushes_out(0.5, -1e-3, None));
    }

    /// Targets with joint 2 or joint 6 on a limit, from random seeds: before LM locked such
    /// joints, each was `NotConverged` after all 21 attempts (136 of 5,000 targets drawn with
    /// about one joint in four within 1e-6 of a limit failed so; now 2 of 50,000).
    #[test]
    fn lm_locks_joints_that_push_against_their_limits() {
        let cases: [([f64; 7], [f64; 7]); 3] = [
            (
                [
                    -6.282999659719582,
                    0.8552121610506194,
                    6.28299986267118,
                    4.547040684178234,
                    -6.282999651226116,
                    4.524306525306697,
                    -6.2829990912683416,
                ],
                [
                    1.1761277404947243,
                    2.8470355315206954,
                    3.307913176626342,
                    2.2602500219482855,
                    2.343250491641535,
                    4.799157503891567,
                    2.785703357239991,
                ],
            ),
            (
                [
                    -2.386602877068798,
                    0.8552117754412795,
                    3.214902669715042,
                    1.2657268056269761,
                    1.3014790499710243,
                    5.087211445561433,
                    4.492105285721398,
                ],
                [
                    -6.234786660814311,
                    3.5306282159222486,
                    3.3781034520852886,
                    2.592237618584026,
                    -1.8301781962186805,
                    1.540314967251388,
                    1.9909925692290225,
                ],
            ),
            (
                [
                    -0.6649845143038906,
                    4.511927730089459,
                    0.4664061446400458,
                    1.8841960518232939,
                    3.077408011061787,
                    1.1344640743068861,
                    3.596094361758717,
                ],
                [
                    0.14655665951610253,
                    1.149336921044777,
                    -0.5564769510751306,
                    2.415320206453816,
                    0.6122879362417191,
                    4.204071721015885,
                    -2.6736046305228167,
                ],
            ),
        ];
        for (q, seed) in cases {
            let target = Jaco2.fk(&q);
            match solve_lm(&Jaco2, &target, &seed, &LmOptions::default()) {
                Ok(s) => {
                    let (p, o) = pose_residuals(&target, &Jaco2.fk(&s.q));
                    assert!(p <= 1e-9 && o <= 1e-9, "{p:e} m {o:e} rad");
                }
                Err(e) => panic!("from {seed:?}: {e:?}"),
            }
        }
    }
}
