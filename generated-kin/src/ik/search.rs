//! Algorithm 1: the coarse-to-fine greedy search over theta3 of the analytic solution.
//!
//! The paper's pseudocode is loose; this is the algorithm as implemented:
//!
//! 1. Validate the target and compute what does not depend on theta3 (wrist centre, elbow
//!    angle). If the elbow cannot reach (no theta4 for any theta3), stop: `Unreachable`.
//! 2. The interval `[a, b]`: `options.theta3_interval`, or the whole circle
//!    `[t - pi, t + pi)` centred on the previous configuration's theta3 `t` (0 without one),
//!    sampled periodically (`n` points `2 pi / n` apart) and never clipped.
//! 3. Layer 0: `n` samples. At each sample theta3 the closed form gives up to 8 branches
//!    ([`BranchPolicy`] says which are computed); a branch is *feasible* if it is geometrically
//!    possible (no clamped square root) and every joint has a representative in its limits.
//!    Each feasible branch is scored by the cost; the best (lowest cost, first on ties) over
//!    every layer so far is kept.
//!    If no sample of layer 0 is feasible (the feasible theta3 set is narrower than the
//!    grid), layer 0 is repeated with `2n, 4n, ...` samples, `options.densify` times at most;
//!    with [`BranchPolicy::Previous`] the remaining branches are tried next. Still nothing:
//!    `NoSolutionInLimits` (some branch reached the pose outside the limits) or `Unreachable`,
//!    each with the closest candidate.
//! 4. Refinement: with spacing `d` of the last layer, the next interval is
//!    `[t* - d, t* + d]` around the best sample so far `t*` (clipped to `[a, b]` unless
//!    periodic), sampled at `n` points (`d <- 2d / (n - 1)`), until the interval is narrower than
//!    `epsilon`. Because the best so far is carried over, a refinement layer with no feasible
//!    sample (the feasible region narrower than the new grid) simply shrinks around the same
//!    best again: the result never gets worse than the coarse layers' and stays feasible.
//!    With [`BranchPolicy::Refine`] (the default) the refinement layers only compute the best
//!    sample's branch: the refined solution cannot jump branch, and each layer costs one
//!    closed form a sample instead of eight.
//! 5. The winner is verified by forward kinematics against `options.tolerance` (`Ok`), or
//!    reported `Unreachable` with it as the closest candidate.
//!
//! With `n = 10` and `epsilon = 1e-6` rad (the defaults) the whole circle takes 1 + 10
//! refinement layers, at most 110 samples. When the best sample of a layer has both
//! neighbours in that layer, those neighbours are the next layer's end points `t* +- d` and are
//! not evaluated again (typically 92-108 samples in all).
//!
//! Limitations (it is greedy): a minimum narrower than the coarse grid spacing, or in a feasible
//! island the coarse layer misses, can be missed.

use core::f64::consts::{PI, TAU};

use nalgebra::{Cholesky, Matrix6, SMatrix, SymmetricEigen};

use super::analytic::{AnalyticIk, Candidate, Fallback};
use super::error::IkError;
use super::options::{BranchPolicy, SearchOptions, positive};
use super::report::{Branch, IkSolution};
use super::{angle_in_limits, check_seed, wrap_angle};
use crate::kinematics::Kinematics;
use crate::pose::Pose;
use crate::table::JointLimits;

/// What a cost sees besides the candidate configuration.
#[derive(Debug)]
pub struct CostContext<'a, K> {
    /// The arm (for Jacobian-based costs).
    pub kinematics: &'a K,
    /// The previous configuration, each limited joint mapped to its in-limit representative
    /// where it has one.
    pub previous: Option<&'a [f64; 7]>,
    /// The joint limits.
    pub limits: &'a [Option<JointLimits>; 7],
}

/// A cost Algorithm 1 minimises over theta3 and the branches. Lower is better; NaN counts as
/// `+inf`.
pub trait SearchCost {
    /// The cost of the feasible configuration `q` (joints within their limits).
    fn cost<K: Kinematics<7>>(&self, context: &CostContext<'_, K>, q: &[f64; 7]) -> f64;
}

/// The costs of the paper (Algorithm 1 and Section 3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cost {
    /// `sum_i weights_i (q_i - q_i^prev)^2`: the motion from the previous configuration.
    /// Differences of joints without limits (or with limits spanning 2 pi or more) are taken
    /// modulo 2 pi (in `(-pi, pi]`); a joint with narrower limits cannot turn through the
    /// excluded arc, so its difference is the plain one between in-limit representatives,
    /// which is the travel the joint really makes. Without a previous configuration the cost
    /// is 0 everywhere and the first feasible sample wins.
    Motion {
        /// The weights `lambda_i`.
        weights: [f64; 7],
    },
    /// `1 / det(J J^T)`: far from singularities (manipulability `sqrt(det)` large).
    InverseManipulability,
    /// `1 / sigma_min^2`, `sigma_min` the smallest singular value of `J`.
    InverseSigmaMinSquared,
    /// `sigma_max / sigma_min`, the condition number: minimising it maximises the inverse
    /// condition number `sigma_min / sigma_max`.
    InverseConditionNumber,
}

impl Default for Cost {
    /// The motion cost with unit weights.
    fn default() -> Self {
        Cost::Motion { weights: [1.0; 7] }
    }
}

/// `J J^T` of a 6x7 Jacobian.
fn jjt<K: Kinematics<7>>(kin: &K, q: &[f64; 7]) -> Matrix6<f64> {
    let j = kin.jacobian(q);
    let jm = SMatrix::<f64, 6, 7>::from_fn(|r, c| j[r][c]);
    jm * jm.transpose()
}

/// Eigenvalues of `J J^T` (the squared singular values of `J`), smallest and largest.
fn sigma2_range<K: Kinematics<7>>(kin: &K, q: &[f64; 7]) -> Option<(f64, f64)> {
    let eig = SymmetricEigen::try_new(jjt(kin, q), 1e-15, 500)?;
    let v = eig.eigenvalues;
    Some((v.min().max(0.0), v.max()))
}

impl SearchCost for Cost {
    fn cost<K: Kinematics<7>>(&self, ctx: &CostContext<'_, K>, q: &[f64; 7]) -> f64 {
        match self {
            Cost::Motion { weights } => {
                let Some(prev) = ctx.previous else { return 0.0 };
                let mut sum = 0.0;
                for i in 0..7 {
                    let d = q[i] - prev[i];
                    let d = match ctx.limits[i] {
                        Some(l) if l.upper - l.lower < TAU => d,
                        _ => wrap_angle(d),
                    };
                    sum += weights[i] * d * d;
                }
                sum
            }
            Cost::InverseManipulability => match Cholesky::new(jjt(ctx.kinematics, q)) {
                Some(ch) => {
                    let det = ch.determinant();
                    if det > 0.0 { 1.0 / det } else { f64::INFINITY }
                }
                None => f64::INFINITY,
            },
            Cost::InverseSigmaMinSquared => match sigma2_range(ctx.kinematics, q) {
                Some((lo, _)) if lo > 0.0 => 1.0 / lo,
                _ => f64::INFINITY,
            },
            Cost::InverseConditionNumber => match sigma2_range(ctx.kinematics, q) {
                Some((lo, hi)) if lo > 0.0 => (hi / lo).sqrt(),
                _ => f64::INFINITY,
            },
        }
    }
}

/// The best feasible sample so far.
#[derive(Debug, Clone, Copy)]
struct Best {
    cost: f64,
    theta3: f64,
    q: [f64; 7],
    branch: Branch,
}

/// The least bad infeasible candidate (for the error's `closest`).
#[derive(Debug, Clone, Copy)]
struct Closest {
    score: f64,
    candidate: Candidate,
    /// Reached the pose, but outside the limits.
    in_reach: bool,
}

/// State of one search.
struct Search<'a, K, C> {
    ik: &'a AnalyticIk<K>,
    cost: &'a C,
    prepared: super::analytic::Prepared,
    previous: Option<&'a [f64; 7]>,
    previous_mapped: Option<[f64; 7]>,
    fallback: Fallback,
    best: Option<Best>,
    closest: Option<Closest>,
    samples: usize,
    /// Whether the last layer improved the best at a sample with both neighbours evaluated.
    interior_best: bool,
    buf: [Candidate; 8],
}

impl<K: Kinematics<7>, C: SearchCost> Search<'_, K, C> {
    /// Evaluates `count` samples `start + k * step` with the branches of `mask`.
    /// With `skip_ends`, the two end points are not evaluated (they were in the previous
    /// layer). Sets `interior_best` to whether this layer improved the best at a sample whose
    /// two neighbours at `+-step` were evaluated too.
    fn layer(
        &mut self,
        start: f64,
        step: f64,
        count: usize,
        mask: u8,
        skip_ends: bool,
        periodic: bool,
    ) {
        self.interior_best = false;
        let ctx = CostContext {
            kinematics: self.ik.kinematics(),
            previous: self.previous_mapped.as_ref(),
            limits: self.ik.limits(),
        };
        // sin/cos along the grid by rotation (one sin_cos a layer); the drift over a layer
        // (~k ulp) is far below the verification tolerance of the final solution.
        let (mut s3, mut c3) = (start + self.ik.offset3()).sin_cos();
        let (sd, cd) = step.sin_cos();
        for k in 0..count {
            let theta3 = start + step * k as f64;
            if k > 0 {
                (s3, c3) = (s3 * cd + c3 * sd, c3 * cd - s3 * sd);
            }
            if skip_ends && (k == 0 || k + 1 == count) {
                continue;
            }
            let n = self.ik.candidates(
                &self.prepared,
                theta3,
                (s3, c3),
                mask,
                &self.fallback,
                // Before anything is feasible the infeasible candidates are needed for the
                // error's closest candidate; afterwards they are skipped early.
                self.best.is_some(),
                &mut self.buf,
            );
            self.samples += 1;
            for c in self.buf.iter().take(n) {
                let q = if c.exact {
                    self.ik.joints_in_limits(c, self.previous)
                } else {
                    None
                };
                let Some(q) = q else {
                    if self.best.is_none() {
                        track_closest(self.ik, &mut self.closest, c, self.previous);
                    }
                    continue;
                };
                let mut cost = self.cost.cost(&ctx, &q);
                if cost.is_nan() {
                    cost = f64::INFINITY;
                }
                if self.best.as_ref().is_none_or(|b| cost < b.cost) {
                    self.best = Some(Best {
                        cost,
                        theta3,
                        q,
                        branch: c.branch,
                    });
                    self.interior_best = periodic || (k > 0 && k + 1 < count);
                }
            }
        }
    }

    /// Layer 0 over `[lo, hi]`, densified while nothing is feasible. Returns the spacing of
    /// the last grid.
    fn coarse(
        &mut self,
        lo: f64,
        hi: f64,
        periodic: bool,
        n: usize,
        densify: u32,
        mask: u8,
    ) -> f64 {
        let mut count = n;
        let mut spacing = 0.0;
        for _ in 0..=densify {
            spacing = if periodic {
                (hi - lo) / count as f64
            } else {
                (hi - lo) / (count - 1) as f64
            };
            self.layer(lo, spacing, count, mask, false, periodic);
            if self.best.is_some() {
                break;
            }
            count = count.saturating_mul(2);
        }
        spacing
    }
}

fn track_closest<K: Kinematics<7>>(
    ik: &AnalyticIk<K>,
    closest: &mut Option<Closest>,
    c: &Candidate,
    previous: Option<&[f64; 7]>,
) {
    let (score, in_reach) = if c.exact {
        (ik.joints_ignoring_limits(c, previous).1, true)
    } else {
        (1e6 + c.deficit, false)
    };
    if closest.as_ref().is_none_or(|b| score < b.score) {
        *closest = Some(Closest {
            score,
            candidate: *c,
            in_reach,
        });
    }
}

impl<K: Kinematics<7>> AnalyticIk<K> {
    /// Algorithm 1 (see the module documentation): the feasible configuration reaching
    /// `target` that minimises `cost` over theta3 and the branches, from the previous
    /// configuration `previous` (used by the motion cost, [`BranchPolicy::Previous`], the
    /// default theta3 interval, and to pick the representatives of joints without limits).
    ///
    /// The solution's `iterations` is the number of theta3 samples evaluated, `branch` the
    /// chosen branch.
    ///
    /// Errors: the target's ([`validate_target`](super::validate_target)); a non-finite
    /// `previous`; [`IkError::InvalidParameter`] for `samples < 4`, a non-positive `epsilon`
    /// or tolerance, or an interval that is not finite with `min <= max`;
    /// [`IkError::Unreachable`] / [`IkError::NoSolutionInLimits`] with the closest candidate.
    pub fn search<C: SearchCost>(
        &self,
        target: &Pose<f64>,
        previous: Option<&[f64; 7]>,
        cost: &C,
        options: &SearchOptions,
    ) -> Result<IkSolution<7>, IkError<7>> {
        if options.samples < 4 {
            return Err(IkError::InvalidParameter {
                name: "samples",
                value: options.samples as f64,
            });
        }
        positive("epsilon", options.epsilon)?;
        options.tolerance.check()?;
        if let Some(p) = previous {
            check_seed(p)?;
        }
        let (lo, hi, periodic) = match options.theta3_interval {
            None => {
                let c = previous.map_or(0.0, |p| p[2]);
                (c - PI, c + PI, true)
            }
            Some((a, b)) => {
                if !(a.is_finite() && b.is_finite() && a <= b) {
                    let value = if a.is_finite() { b } else { a };
                    return Err(IkError::InvalidParameter {
                        name: "theta3_interval",
                        value,
                    });
                }
                (a, b, false)
            }
        };
        let prepared = self.prepare(target)?;
        let limits = self.limits();
        let previous_mapped = previous.map(|p| {
            core::array::from_fn(|i| angle_in_limits(p[i], limits[i], None).unwrap_or(p[i]))
        });
        let mut s = Search {
            ik: self,
            cost,
            prepared,
            previous,
            previous_mapped,
            fallback: Fallback::new(previous.map(|p| self.theta_of(p)).as_ref()),
            best: None,
            closest: None,
            samples: 0,
            interior_best: false,
            buf: [Candidate::EMPTY; 8],
        };

        if !prepared.elbow_reaches {
            // No theta4 for any theta3: report the clamped closed form at one theta3.
            s.layer(previous.map_or(0.0, |p| p[2]), 0.0, 1, 0xff, false, false);
            return Err(s.failure());
        }

        let all = 0xffu8;
        let mut mask = match options.branch {
            BranchPolicy::All | BranchPolicy::Refine => all,
            BranchPolicy::Previous => previous.map_or(all, |p| 1 << self.branch_of(p).index()),
            BranchPolicy::Fixed(b) => 1 << b.index(),
        };
        let n = options.samples;
        let mut spacing = s.coarse(lo, hi, periodic, n, options.densify, mask);
        if s.best.is_none() && options.branch == BranchPolicy::Previous && mask != all {
            mask = all;
            spacing = s.coarse(lo, hi, periodic, n, options.densify, mask);
        }
        let Some(first) = s.best else {
            return Err(s.failure());
        };
        if options.branch != BranchPolicy::All {
            mask = 1 << first.branch.index();
        }

        // Refinement layers around the best so far.
        let mut layers = 0;
        while 2.0 * spacing >= options.epsilon && layers < 200 {
            let Some(best) = s.best else { break };
            let (mut a, mut b) = (best.theta3 - spacing, best.theta3 + spacing);
            if !periodic {
                a = a.max(lo);
                b = b.min(hi);
            }
            let step = (b - a) / (n - 1) as f64;
            // When the best sample is the previous layer's, with both neighbours in that layer,
            // the new end points t* +- d are those neighbours: not evaluated again.
            let skip_ends = s.interior_best;
            s.layer(a, step, n, mask, skip_ends, false);
            spacing = step;
            layers += 1;
        }

        let Some(best) = s.best else {
            return Err(s.failure());
        };
        let mut sol = self.evaluate(&s.prepared.target, best.q, Some(best.branch), s.samples);
        if sol.within(&options.tolerance) {
            Ok(sol)
        } else {
            sol.iterations = s.samples;
            Err(IkError::Unreachable { closest: Some(sol) })
        }
    }
}

impl<K: Kinematics<7>, C: SearchCost> Search<'_, K, C> {
    /// The error when no feasible sample was found.
    fn failure(&self) -> IkError<7> {
        let Some(c) = self.closest else {
            return IkError::Unreachable { closest: None };
        };
        let (q, _) = self.ik.joints_ignoring_limits(&c.candidate, self.previous);
        let sol = self.ik.evaluate(
            &self.prepared.target,
            q,
            Some(c.candidate.branch),
            self.samples,
        );
        if c.in_reach {
            IkError::NoSolutionInLimits { closest: Some(sol) }
        } else {
            IkError::Unreachable { closest: Some(sol) }
        }
    }
}
