//! Closed-form IK of an arm near a decomposable one (a calibrated description): the plan of
//! the idealised arm gives every branch, a few Newton steps on the real arm's kinematics
//! polish each, and only branches verified on the real arm are returned.

use super::class::ClassError;
use super::plan::{Plan, SolveError};
use super::solution::{IkSolution, IkSolutions, angle_in_limits, distance};
use crate::kinematics::Kinematics;
use crate::pose::Pose;
use crate::pose_error::{error_norms, pose_error};
use nalgebra::{SMatrix, SVector};

/// What a polished branch must reach on the real arm, metres and radians.
pub const POLISH_TOLERANCE: f64 = 1e-9;

/// The most Newton steps per branch: from a calibration-sized offset (1e-2) the error falls
/// quadratically, below [`POLISH_TOLERANCE`] in three or four.
pub const POLISH_STEPS: usize = 10;

/// How far (radians, along a unit joint-space direction) the starts beside a least-squares
/// candidate lie: the real branches that meet there are about `sqrt(offset / length)` apart,
/// some 0.01 to 0.1 rad for calibration offsets.
pub const BESIDE_STEP: f64 = 0.1;

/// The closed-form plan of an idealised arm, polished on the real one (`real`, e.g. the generic
/// chain of the calibrated table).
#[derive(Debug, Clone)]
pub struct NearPlan<K, const N: usize> {
    ideal: Plan<N>,
    real: K,
}

impl<K: Kinematics<N>, const N: usize> NearPlan<K, N> {
    /// The idealised arm's plan and the real arm. The ideal plan is used without its joint
    /// limits (a branch at a limit may be just outside it on the ideal arm); the real arm's
    /// limits apply after polishing.
    pub fn new(ideal: &Plan<N>, real: K) -> Result<NearPlan<K, N>, ClassError> {
        let mut arm = *ideal.arm();
        arm.limits = [None; N];
        Ok(NearPlan {
            ideal: Plan::new(arm, ideal.shape())?,
            real,
        })
    }

    /// The idealised arm's plan (without limits).
    pub fn ideal(&self) -> &Plan<N> {
        &self.ideal
    }

    /// The real arm.
    pub fn real(&self) -> &K {
        &self.real
    }

    /// Every branch of `target` on the real arm, as [`Plan::solve`] gives it for the ideal one
    /// but each polished and kept only when it reaches `target` within [`POLISH_TOLERANCE`]
    /// by the real arm's `fk`, inside the real arm's limits (so every solution is exact; an
    /// unreachable pose gives none). Two branches that converge to one solution give it once.
    pub fn solve(
        &self,
        target: &Pose<f64>,
        free: Option<f64>,
        seed: Option<&[f64; N]>,
    ) -> Result<IkSolutions<N>, SolveError> {
        let candidates = self.ideal.solve(target, free, seed)?;
        let limits = self.real.limits();
        let free_joint = self.ideal.free_joint();
        let mut out = IkSolutions::new();
        for candidate in &candidates {
            // A least-squares candidate of the ideal arm (the real arm reaches a little
            // further) sits where two real branches meet, a stationary point that Newton cannot
            // leave: start also on both sides of it, along the Jacobian's weakest direction.
            let starts = if candidate.exact {
                [Some(candidate.q), None, None]
            } else {
                let [a, b] = self.beside(&candidate.q, free_joint);
                [Some(candidate.q), a, b]
            };
            for start in starts.into_iter().flatten() {
                let Some(q) = self.polish(target, start, free_joint) else {
                    continue;
                };
                let mut inside = [0.0; N];
                let mut ok = true;
                for (j, slot) in inside.iter_mut().enumerate() {
                    match angle_in_limits(q[j], limits[j], Some(candidate.q[j])) {
                        Some(v) => *slot = v,
                        None => ok = false,
                    }
                }
                if !ok || out.iter().any(|s| distance(&s.q, &inside) <= 1e-7) {
                    continue;
                }
                out.push(IkSolution {
                    q: inside,
                    exact: true,
                    ..*candidate
                });
            }
        }
        Ok(out)
    }

    /// The six moving joints (all but the free one), or `None` unless there are six.
    fn moving(free: Option<usize>) -> Option<[usize; 6]> {
        let mut moving = [0; 6];
        let mut count = 0;
        for j in (0..N).filter(|&j| Some(j) != free) {
            *moving.get_mut(count)? = j;
            count += 1;
        }
        (count == 6).then_some(moving)
    }

    /// `q` moved by [`BESIDE_STEP`] both ways along the moving joints' direction that the
    /// Jacobian at `q` moves least (its smallest singular value's).
    fn beside(&self, q: &[f64; N], free: Option<usize>) -> [Option<[f64; N]>; 2] {
        let Some(moving) = Self::moving(free) else {
            return [None, None];
        };
        let jacobian = self.real.jacobian(q);
        let j6 = SMatrix::<f64, 6, 6>::from_fn(|r, c| jacobian[r][moving[c]]);
        let svd = j6.svd(false, true);
        let weakest = svd.singular_values.argmin().0;
        let Some(v_t) = svd.v_t else {
            return [None, None];
        };
        let side = |sign: f64| {
            let mut out = *q;
            for (c, &j) in moving.iter().enumerate() {
                out[j] += sign * BESIDE_STEP * v_t[(weakest, c)];
            }
            out.iter().all(|x| x.is_finite()).then_some(out)
        };
        [side(1.0), side(-1.0)]
    }

    /// Newton on the joints other than the free one, from `q`: the best configuration within
    /// [`POLISH_TOLERANCE`] it reaches, `None` if it gets there in no step.
    fn polish(&self, target: &Pose<f64>, mut q: [f64; N], free: Option<usize>) -> Option<[f64; N]> {
        // The square system of the six moving joints (a 6R, or a 7R with one fixed).
        let moving = Self::moving(free)?;
        let mut reached: Option<([f64; N], f64)> = None;
        for _ in 0..=POLISH_STEPS {
            let (pose, jacobian) = self.real.fk_jacobian(&q);
            let e = pose_error(target, &pose);
            let (position, orientation) = error_norms(&e);
            let error = position.max(orientation);
            if !error.is_finite() {
                break;
            }
            // Within the tolerance, go on while the error still falls: near a singular
            // configuration a pose error of 1e-9 leaves the joints 1e-7 off, which one or two
            // more steps remove.
            match reached {
                Some((_, best)) if error >= best * 0.5 => break,
                _ if error <= POLISH_TOLERANCE => reached = Some((q, error)),
                _ => {}
            }
            if error <= POLISH_TOLERANCE * 1e-4 {
                break;
            }
            let j6 = SMatrix::<f64, 6, 6>::from_fn(|r, c| jacobian[r][moving[c]]);
            let Some(step) = j6.lu().solve(&SVector::<f64, 6>::from_row_slice(&e)) else {
                break;
            };
            for (c, &j) in moving.iter().enumerate() {
                q[j] += step[c];
            }
        }
        reached.map(|(q, _)| q)
    }
}
