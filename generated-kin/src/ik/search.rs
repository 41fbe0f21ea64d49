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
//!    every layer so far is kept (see the bound below for the order of the samples).
//!    If no sample of layer 0 is feasible (the feasible theta3 set is narrower than the
//!    grid), layer 0 is repeated with `2n, 4n, ...` samples, `options.densify` times at most;
//!    then layers of `n` samples shrink around the sample whose closest candidate is least
//!    infeasible (joints outside their limits by the least, or the least clamping), as the
//!    refinement of step 4 shrinks around the best, until a sample is feasible or the interval
//!    is narrower than `epsilon` (a joint near a limit can leave a feasible sliver of theta3 of
//!    0.01 rad); with [`BranchPolicy::Previous`] the remaining branches are tried next. Still
//!    nothing, but some branch reached the pose just outside the limits (the feasible set is a
//!    point, several joints on their limits): Algorithm 2 from each branch's least infeasible
//!    candidate, at most 8 steps each, least infeasible first; the first result within the
//!    tolerance, the limits and the interval is the solution. Else `NoSolutionInLimits` (some
//!    branch reached the pose outside the limits) or `Unreachable`, each with the closest
//!    candidate.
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
//! Skipping by a bound (exact): a cost may give a lower bound from theta3 alone
//! ([`SearchCost::lower_bound`]; the motion cost does, from joint 3's term). Each layer visits
//! its samples outwards from the one with the least bound and skips a sample whose bound exceeds
//! the best cost so far: none of its branches could have replaced the best, so the result is
//! the one of evaluating every sample, visited in the same order. The samples nearest the
//! previous theta3 come first, which skips most of layer 0 and of the first refinement layers.
//! Ties (equal costs) go to the first sample visited.
//!
//! With `n = 10` and `epsilon = 1e-6` rad (the defaults) the whole circle takes 1 + 10
//! refinement layers, at most 110 samples. When the best sample of a layer has both
//! neighbours in that layer, those neighbours are the next layer's end points `t* +- d` and are
//! not evaluated again (typically 92-108 samples in all, counted in `iterations` whether the
//! bound skipped them or not).
//!
//! Limitations (it is greedy): a minimum narrower than the coarse grid spacing, or in a feasible
//! island the coarse layer misses, can be missed.

use core::f64::consts::{PI, TAU};

use super::analytic::{AnalyticIk, Candidate};
use super::error::IkError;
use super::numeric::solve_numeric;
use super::options::{BranchPolicy, NumericOptions, SearchOptions, Tolerance, positive};
use super::report::{Branch, IkSolution};
use super::{angle_in_limits, check_seed, validate_target, wrap_angle};
use crate::closed_form::PreparedTarget;
use crate::kinematics::Kinematics;
use crate::manipulability;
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

    /// A lower bound of [`cost`](SearchCost::cost) over all configurations whose joints with
    /// bit `i` set in `known` equal `q[i]` (the other entries of `q` are to be ignored). It must
    /// never exceed the cost as computed in floating point: Algorithm 1 skips a sample whose
    /// bound exceeds the best cost so far. The default, `-inf`, never skips.
    fn lower_bound<K: Kinematics<7>>(
        &self,
        _context: &CostContext<'_, K>,
        _q: &[f64; 7],
        _known: u8,
    ) -> f64 {
        f64::NEG_INFINITY
    }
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
    /// A manipulability cost of the candidate's Jacobian (far from singularities is lower):
    /// the same costs the avoidance's `redundancy` strategy follows.
    Manipulability(manipulability::Cost),
}

impl Default for Cost {
    /// The motion cost with unit weights.
    fn default() -> Self {
        Cost::Motion { weights: [1.0; 7] }
    }
}

/// The motion cost summed over the joints in `known` (bit `i`: joint `i`). With every joint
/// it is the cost; with fewer it is a lower bound that holds in floating point too, provided
/// the weights are not negative: each term is non-negative and computed as in the full sum, the
/// terms are added in the same order, and rounded addition is monotone, so leaving terms out
/// never increases the sum.
fn motion<K>(weights: &[f64; 7], ctx: &CostContext<'_, K>, q: &[f64; 7], known: u8) -> f64 {
    let Some(prev) = ctx.previous else { return 0.0 };
    let mut sum = 0.0;
    // The joints of `known` in ascending order (one for the bound, all seven for the cost).
    let mut rest = known & 0x7f;
    while rest != 0 {
        let i = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        let d = q[i] - prev[i];
        let d = match ctx.limits[i] {
            Some(l) if l.upper - l.lower < TAU => d,
            _ => wrap_angle(d),
        };
        sum += weights[i] * d * d;
    }
    sum
}

impl SearchCost for Cost {
    fn lower_bound<K: Kinematics<7>>(
        &self,
        ctx: &CostContext<'_, K>,
        q: &[f64; 7],
        known: u8,
    ) -> f64 {
        match self {
            Cost::Motion { weights } if weights.iter().all(|w| *w >= 0.0) => {
                motion(weights, ctx, q, known)
            }
            _ => f64::NEG_INFINITY,
        }
    }

    fn cost<K: Kinematics<7>>(&self, ctx: &CostContext<'_, K>, q: &[f64; 7]) -> f64 {
        match self {
            Cost::Motion { weights } => motion(weights, ctx, q, 0x7f),
            Cost::Manipulability(m) => m.value(&ctx.kinematics.jacobian(q)),
        }
    }
}

/// A layer's samples in visiting order: outwards from `next` (offsets 0, 1, -1, 2, -2, ...),
/// wrapping around when periodic, else leaving out the indices outside `0..count`.
struct Visits {
    next: usize,
    count: usize,
    periodic: bool,
    offset: isize,
    visited: usize,
}

impl Iterator for Visits {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        while self.visited < self.count {
            let index = self.next as isize + self.offset;
            self.offset = if self.offset > 0 {
                -self.offset
            } else {
                1 - self.offset
            };
            let k = if self.periodic {
                index.rem_euclid(self.count as isize) as usize
            } else if (0..self.count as isize).contains(&index) {
                index as usize
            } else {
                continue;
            };
            self.visited += 1;
            return Some(k);
        }
        None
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
    /// The theta3 sample it came from.
    theta3: f64,
    candidate: Candidate,
    /// Reached the pose, but outside the limits.
    in_reach: bool,
}

/// State of one search.
struct Search<'a, K, C> {
    ik: &'a AnalyticIk<K>,
    cost: &'a C,
    /// The validated target, and as the plan prepares it for its samples.
    target: Pose<f64>,
    prepared: PreparedTarget<'a, 7>,
    previous: Option<&'a [f64; 7]>,
    previous_mapped: Option<[f64; 7]>,
    best: Option<Best>,
    /// Per branch (by [`Branch::index`]).
    closest: [Option<Closest>; 8],
    /// Samples visited (the solution's `iterations`), skipped by the bound or not.
    samples: usize,
    /// Samples whose closed form was computed.
    evaluated: usize,
    /// Whether the last layer improved the best at a sample with both neighbours evaluated.
    interior_best: bool,
    /// The tolerance a candidate the plan flags inexact must meet to count as feasible.
    tolerance: Tolerance,
    /// Whether samples are skipped by the cost's lower bound (off only to test that skipping
    /// changes nothing).
    use_bound: bool,
    buf: [Candidate; 8],
}

impl<K: Kinematics<7>, C: SearchCost> Search<'_, K, C> {
    /// Evaluates `count` samples `start + k * step` with the branches of `mask`.
    /// With `skip_ends`, the two end points are not evaluated (they were in the previous
    /// layer). Sets `interior_best` to whether this layer improved the best at a sample whose
    /// two neighbours at `+-step` were evaluated too.
    ///
    /// The samples are visited outwards from the one with the least lower bound of the cost
    /// given theta3 alone ([`SearchCost::lower_bound`]; for the motion cost, the sample nearest
    /// the previous theta3), and a sample whose bound exceeds the best cost so far is skipped:
    /// none of its branches could replace the best. Near-optimal samples come first, so with
    /// the motion cost most of layer 0 and of the first refinement layers is skipped.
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
        let free = self.ik.free_joint();
        let theta3_at = |k: usize| start + step * k as f64;
        let bound_at = |k: usize| {
            // As `joints_in_limits` maps it, so that the bound's term is the cost's.
            match self.ik.joint_in_limits(free, theta3_at(k), self.previous) {
                Some(q3) => {
                    let mut q = [0.0; 7];
                    q[free] = q3;
                    self.cost.lower_bound(&ctx, &q, 1 << free)
                }
                None => f64::NEG_INFINITY,
            }
        };
        // The bounds of up to BOUNDS samples are kept (the defaults' layers have 10).
        const BOUNDS: usize = 32;
        let mut bounds = [f64::NEG_INFINITY; BOUNDS];
        let mut first = (0, f64::INFINITY);
        for k in 0..count {
            let b = bound_at(k);
            if let Some(slot) = bounds.get_mut(k) {
                *slot = b;
            }
            if k == 0 || b < first.1 {
                first = (k, b);
            }
        }
        let mut visits = Visits {
            next: first.0,
            count,
            periodic,
            offset: 0,
            visited: 0,
        };
        // With one branch asked for (the refinement), up to four samples are solved together
        // (`AnalyticIk::branch_candidates`): the next ones in visiting order that the bound
        // does not skip with the best so far. Their candidates are then taken in that order,
        // each sample skipped if the best has meanwhile improved past its bound: the order and
        // every decision are those of one sample at a time (a sample skipped here would have
        // been skipped there, since the best only improves), some samples' closed form
        // computed in vain.
        let one_branch =
            (mask.count_ones() == 1).then(|| Branch::ALL[mask.trailing_zeros() as usize]);
        let width = if one_branch.is_some() { 4 } else { 1 };
        loop {
            let mut chunk = [(0usize, 0.0f64); 4];
            let mut n = 0;
            while n < width {
                let Some(k) = visits.next() else {
                    break;
                };
                if skip_ends && (k == 0 || k + 1 == count) {
                    continue;
                }
                let bound = bounds.get(k).copied().unwrap_or_else(|| bound_at(k));
                self.samples += 1;
                if self.use_bound && self.best.as_ref().is_some_and(|b| bound > b.cost) {
                    continue;
                }
                chunk[n] = (k, bound);
                n += 1;
            }
            if n == 0 {
                break;
            }
            let mut lanes = [None; 4];
            if let Some(branch) = one_branch {
                let values = chunk.map(|(k, _)| theta3_at(k));
                // The target, previous and values were checked: nothing to refuse.
                if self
                    .ik
                    .branch_candidates(
                        &self.prepared,
                        &values,
                        n,
                        self.previous,
                        branch,
                        &mut lanes,
                    )
                    .is_err()
                {
                    lanes = [None; 4];
                }
            }
            self.evaluated += n;
            for (j, &(k, bound)) in chunk.iter().enumerate().take(n) {
                if j > 0 && self.use_bound && self.best.as_ref().is_some_and(|b| bound > b.cost) {
                    continue;
                }
                let theta3 = theta3_at(k);
                let found = match one_branch {
                    Some(_) => {
                        let found = lanes[j].is_some();
                        if let Some(c) = lanes[j] {
                            self.buf[0] = c;
                        }
                        usize::from(found)
                    }
                    // The target, previous and value were checked: nothing to refuse.
                    None => self
                        .ik
                        .candidates(&self.prepared, theta3, self.previous, mask, &mut self.buf)
                        .unwrap_or(0),
                };
                for c in self.buf.iter().take(found) {
                    // Once a sample is feasible, inexact candidates are skipped unverified (an
                    // `fk` each would dominate the search's time); before, they are verified,
                    // as `solve_all` does, and otherwise tracked for the error's closest
                    // candidate.
                    let q = if c.exact || self.best.is_none() {
                        self.ik
                            .feasible(&self.target, c, self.previous, &self.tolerance)
                    } else {
                        None
                    };
                    let Some(q) = q else {
                        if self.best.is_none() {
                            let slot = &mut self.closest[c.branch.index()];
                            track_closest(self.ik, &self.target, slot, c, theta3, self.previous);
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
    }

    /// Layer 0 over `[lo, hi]`, densified while nothing is feasible, then (still nothing)
    /// refined around the least infeasible sample. Returns the spacing of the last grid.
    #[allow(
        clippy::too_many_arguments,
        reason = "the search's parameters, as `run` has them"
    )]
    fn coarse(
        &mut self,
        lo: f64,
        hi: f64,
        periodic: bool,
        n: usize,
        densify: u32,
        epsilon: f64,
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
                return spacing;
            }
            count = count.saturating_mul(2);
        }
        // The feasible set, if any, is narrower than the densest grid (a joint near a limit
        // leaves a sliver of theta3). The closest candidate's score (how far its joints lie
        // outside their limits, or how far the closed form had to clamp) is continuous in
        // theta3 and zero on the feasible set: shrink around its least value as the refinement
        // layers shrink around the best, until a sample is feasible.
        while self.best.is_none() && 2.0 * spacing >= epsilon {
            let Some(c) = self.closest() else {
                break;
            };
            let (mut a, mut b) = (c.theta3 - spacing, c.theta3 + spacing);
            if !periodic {
                a = a.max(lo);
                b = b.min(hi);
            }
            spacing = (b - a) / (n - 1) as f64;
            self.layer(a, spacing, n, mask, false, false);
        }
        spacing
    }
}

fn track_closest<K: Kinematics<7>>(
    ik: &AnalyticIk<K>,
    target: &Pose<f64>,
    closest: &mut Option<Closest>,
    c: &Candidate,
    theta3: f64,
    previous: Option<&[f64; 7]>,
) {
    let (score, in_reach) = if c.exact {
        (ik.joints_ignoring_limits(c, previous).1, true)
    } else {
        // A least-squares candidate: how far it misses the pose.
        let (q, _) = ik.joints_ignoring_limits(c, previous);
        let s = ik.evaluate(target, q, None, 0);
        (1e6 + s.position_error_m + s.orientation_error_rad, false)
    };
    if closest.as_ref().is_none_or(|b| score < b.score) {
        *closest = Some(Closest {
            score,
            theta3,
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
    /// The solution's `iterations` is the number of theta3 samples visited (including those
    /// the cost's lower bound skipped), `branch` the
    /// chosen branch.
    ///
    /// Errors: the target's ([`validate_target`]); a non-finite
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
        self.search_with(target, previous, cost, options, true, &mut 0)
    }

    /// [`AnalyticIk::search`], skipping samples by the cost's lower bound or not; `evaluated`
    /// is set to how many samples had their closed form computed.
    fn search_with<C: SearchCost>(
        &self,
        target: &Pose<f64>,
        previous: Option<&[f64; 7]>,
        cost: &C,
        options: &SearchOptions,
        use_bound: bool,
        evaluated: &mut usize,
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
                let c = previous.map_or(0.0, |p| p[self.free_joint()]);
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
        let target = validate_target::<7>(target)?;
        let limits = self.limits();
        let previous_mapped = previous.map(|p| {
            core::array::from_fn(|i| angle_in_limits(p[i], limits[i], None).unwrap_or(p[i]))
        });
        let mut s = Search {
            ik: self,
            cost,
            target,
            prepared: self.prepare(&target),
            tolerance: options.tolerance,
            previous,
            previous_mapped,
            best: None,
            closest: [None; 8],
            samples: 0,
            evaluated: 0,
            interior_best: false,
            use_bound,
            buf: [Candidate::EMPTY; 8],
        };

        let result = s.run(lo, hi, periodic, options);
        *evaluated = s.evaluated;
        result
    }
}

impl<K: Kinematics<7>, C: SearchCost> Search<'_, K, C> {
    /// Steps 3 to 5 of the module documentation, on `[lo, hi]`.
    fn run(
        &mut self,
        lo: f64,
        hi: f64,
        periodic: bool,
        options: &SearchOptions,
    ) -> Result<IkSolution<7>, IkError<7>> {
        let previous = self.previous;

        let all = 0xffu8;
        let mut mask = match options.branch {
            BranchPolicy::All | BranchPolicy::Refine => all,
            BranchPolicy::Previous => previous.map_or(all, |p| 1 << self.ik.branch_of(p).index()),
            BranchPolicy::Fixed(b) => 1 << b.index(),
        };
        let n = options.samples;
        let mut spacing = self.coarse(lo, hi, periodic, n, options.densify, options.epsilon, mask);
        if self.best.is_none() && options.branch == BranchPolicy::Previous && mask != all {
            mask = all;
            spacing = self.coarse(lo, hi, periodic, n, options.densify, options.epsilon, mask);
        }
        let Some(first) = self.best else {
            return self
                .polish_closest(lo, hi, periodic, options)
                .ok_or_else(|| self.failure());
        };
        if options.branch != BranchPolicy::All {
            mask = 1 << first.branch.index();
        }

        // Refinement layers around the best so far.
        let mut layers = 0;
        while 2.0 * spacing >= options.epsilon && layers < 200 {
            let Some(best) = self.best else { break };
            let (mut a, mut b) = (best.theta3 - spacing, best.theta3 + spacing);
            if !periodic {
                a = a.max(lo);
                b = b.min(hi);
            }
            let step = (b - a) / (n - 1) as f64;
            // When the best sample is the previous layer's, with both neighbours in that layer,
            // the new end points t* +- d are those neighbours: not evaluated again.
            let skip_ends = self.interior_best;
            self.layer(a, step, n, mask, skip_ends, false);
            spacing = step;
            layers += 1;
        }

        let Some(best) = self.best else {
            return Err(self.failure());
        };
        let mut sol = self
            .ik
            .evaluate(&self.target, best.q, Some(best.branch), self.samples);
        if sol.within(&options.tolerance) {
            Ok(sol)
        } else {
            sol.iterations = self.samples;
            Err(IkError::Unreachable { closest: Some(sol) })
        }
    }

    /// No sample was feasible, but a branch reached the pose just outside the limits: the
    /// feasible theta3 set is narrower than every grid tried, down to a point where several
    /// joints sit on their limits. Algorithm 2 from a branch's closest candidate, moved into
    /// the limits, finds a point of it (joints on a limit are locked, so it stays in the
    /// limits); the branches are tried from the least infeasible on. A result is kept only if
    /// it meets the tolerance (by `fk`), lies in the limits and its theta3 in the
    /// interval, and on the branch a [`BranchPolicy::Fixed`] asks for; it is as good as any
    /// other point of a set that narrow.
    fn polish_closest(
        &self,
        lo: f64,
        hi: f64,
        periodic: bool,
        options: &SearchOptions,
    ) -> Option<IkSolution<7>> {
        // Each branch's least infeasible candidate that reached the pose, least first.
        let mut seeds: [Option<&Closest>; 8] =
            core::array::from_fn(|i| self.closest[i].as_ref().filter(|c| c.in_reach));
        seeds.sort_unstable_by(|a, b| match (a, b) {
            (Some(a), Some(b)) => a.score.total_cmp(&b.score),
            _ => a.is_none().cmp(&b.is_none()),
        });
        // From a seed this close Algorithm 2 converges in a few steps where it converges at
        // all; the budget bounds what a pose out of reach in the limits costs: up to 8 x 8
        // steps, measured 338 us per such pose against 310 us without the polishing (most of
        // it the densified grids).
        let numeric = NumericOptions {
            tolerance: options.tolerance,
            max_iterations: 8,
            ..NumericOptions::default()
        };
        let target = &self.target;
        let limits = self.ik.limits();
        seeds.iter().flatten().find_map(|c| {
            let (seed, _) = self.ik.joints_ignoring_limits(&c.candidate, self.previous);
            let found = solve_numeric(self.ik.kinematics(), target, &seed, &numeric).ok()?;
            let in_limits = (0..7).all(|i| limits[i].is_none_or(|l| l.contains(found.q[i])));
            let in_interval = periodic || (lo <= found.q[2] && found.q[2] <= hi);
            let branch = self.ik.branch_of(&found.q);
            let allowed = match options.branch {
                BranchPolicy::Fixed(b) => branch == b,
                _ => true,
            };
            let sol = self
                .ik
                .evaluate(target, found.q, Some(branch), self.samples);
            (in_limits && in_interval && allowed && sol.within(&options.tolerance)).then_some(sol)
        })
    }

    /// The least infeasible candidate of any branch.
    fn closest(&self) -> Option<&Closest> {
        self.closest
            .iter()
            .flatten()
            .min_by(|a, b| a.score.total_cmp(&b.score))
    }

    /// The error when no feasible sample was found.
    fn failure(&self) -> IkError<7> {
        let Some(c) = self.closest() else {
            return IkError::Unreachable { closest: None };
        };
        let (q, _) = self.ik.joints_ignoring_limits(&c.candidate, self.previous);
        let sol = self
            .ik
            .evaluate(&self.target, q, Some(c.candidate.branch), self.samples);
        if c.in_reach {
            IkError::NoSolutionInLimits { closest: Some(sol) }
        } else {
            IkError::Unreachable { closest: Some(sol) }
        }
    }
}

#[cfg(test)]
mod tests {
    // The restarts' seeding, so that the draws are the ones this test was measured with.
    use super::super::numeric::restart_rng;
    use super::*;
    use crate::arms::Jaco2;
    use crate::rng::XorShift;

    /// Skipping samples by the motion cost's lower bound must not change the result: same
    /// outcome, branch, theta3 and q as the search that evaluates every sample of the same
    /// grids (visited in the same order), on random poses from near and far previous
    /// configurations, with unit and uneven weights, the whole circle and an interval.
    #[test]
    fn bound_skips_nothing_that_matters() {
        let ik = AnalyticIk::jaco2();
        let limits = *ik.limits();
        let mut rng = restart_rng(7);
        let random_q = |rng: &mut XorShift| -> [f64; 7] {
            core::array::from_fn(|i| match limits[i] {
                Some(l) => rng.uniform(l.lower, l.upper),
                None => rng.uniform(-PI, PI),
            })
        };
        let costs = [
            Cost::default(),
            Cost::Motion {
                weights: [3.0, 2.0, 0.5, 1.0, 0.2, 0.1, 0.0],
            },
        ];
        let (mut skipped, mut all) = (0, 0);
        for trial in 0..300 {
            let q = random_q(&mut rng);
            let target = Jaco2.fk(&q);
            let previous: [f64; 7] = match trial % 3 {
                0 => core::array::from_fn(|i| q[i] + rng.uniform(-0.01, 0.01)),
                1 => core::array::from_fn(|i| q[i] + rng.uniform(-0.5, 0.5)),
                _ => random_q(&mut rng),
            };
            let options = SearchOptions {
                theta3_interval: (trial % 5 == 4).then_some((-1.0, 2.5)),
                ..SearchOptions::default()
            };
            let cost = &costs[trial % 2];
            let (mut n_fast, mut n_slow) = (0, 0);
            let fast = ik.search_with(&target, Some(&previous), cost, &options, true, &mut n_fast);
            let slow = ik.search_with(&target, Some(&previous), cost, &options, false, &mut n_slow);
            match (&fast, &slow) {
                (Ok(f), Ok(s)) => {
                    assert_eq!(f.branch, s.branch, "trial {trial}");
                    for i in 0..7 {
                        assert!(
                            (f.q[i] - s.q[i]).abs() <= 1e-12,
                            "trial {trial}: {f:?} {s:?}"
                        );
                    }
                    assert_eq!(f.iterations, s.iterations);
                    assert!(n_fast <= n_slow);
                    skipped += n_slow - n_fast;
                    all += n_slow;
                }
                (Err(f), Err(s)) => assert_eq!(
                    core::mem::discriminant(f),
                    core::mem::discriminant(s),
                    "trial {trial}"
                ),
                _ => panic!("trial {trial}: {fast:?} against {slow:?}"),
            }
        }
        // The bound does skip samples (13 % here, a third with the benchmark's inputs).
        assert!(skipped * 20 > all, "{skipped} of {all} samples skipped");
    }
}
