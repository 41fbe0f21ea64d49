//! What a plan returns: up to 8 branches in a fixed array, each with its label and flags.

use core::f64::consts::{PI, TAU};

use crate::subproblem::wrap_angle;
use crate::table::JointLimits;

/// The most solutions a plan returns (both classes: `2 x 2 x 2`).
pub const MAX_SOLUTIONS: usize = 8;

/// Which root of a two-root subproblem a branch took: the first (`Plus`: `phi + psi` of SP3
/// and SP4, `gamma > 0` of SP2) or the second. A double root is `Plus`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sign {
    /// The first root.
    Plus,
    /// The second root.
    Minus,
}

impl Sign {
    pub(super) fn of_index(i: usize) -> Sign {
        if i == 0 { Sign::Plus } else { Sign::Minus }
    }

    fn symbol(self) -> char {
        match self {
            Sign::Plus => '+',
            Sign::Minus => '-',
        }
    }
}

/// The branch of a solution: the root taken by each of the three two-root steps of the plan.
///
/// Spherical wrist: `shoulder` is the root of the step giving joints 1, 2 (SP2, or SP4 for
/// joint 1 when axes 2, 3 are parallel), `elbow` the SP3 root of joint 3, `wrist` the SP2 root
/// of joints 4, 5. Three parallel axes: `shoulder` the SP4 root of joint 1, `wrist` the SP4
/// root of joint 5, `elbow` the SP3 root of joint 3. (For a 7R arm, joints of the six left.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Branch {
    /// Shoulder root.
    pub shoulder: Sign,
    /// Elbow root.
    pub elbow: Sign,
    /// Wrist root.
    pub wrist: Sign,
}

impl core::fmt::Display for Branch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "shoulder{} elbow{} wrist{}",
            self.shoulder.symbol(),
            self.elbow.symbol(),
            self.wrist.symbol()
        )
    }
}

impl Branch {
    /// `0..8`: bit 2 elbow, bit 1 shoulder, bit 0 wrist (`1` = `Minus`): the order in which
    /// the plan returns them.
    #[inline]
    pub fn index(self) -> usize {
        let b = |s: Sign, bit: usize| if s == Sign::Minus { bit } else { 0 };
        b(self.elbow, 4) | b(self.shoulder, 2) | b(self.wrist, 1)
    }
}

/// Every branch, as a mask of [`Plan::solve_branches`](super::Plan::solve_branches)
/// (bit `Branch::index`: bit 2 elbow, bit 1 shoulder, bit 0 wrist, `1` for `Minus`).
pub(crate) const ALL_BRANCHES: u8 = 0xff;

impl Sign {
    /// The branches (as a mask, see [`ALL_BRANCHES`]) whose shoulder root is `self`.
    pub(super) fn shoulders(self) -> u8 {
        if self == Sign::Plus { 0x33 } else { 0xcc }
    }

    /// The branches whose elbow root is `self`.
    pub(super) fn elbows(self) -> u8 {
        if self == Sign::Plus { 0x0f } else { 0xf0 }
    }

    /// The branches whose wrist root is `self`.
    pub(super) fn wrists(self) -> u8 {
        if self == Sign::Plus { 0x55 } else { 0xaa }
    }
}

/// A set of joints (0-based indices of the arm's own joints, up to 16).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Joints(u16);

impl Joints {
    /// No joint.
    pub const EMPTY: Joints = Joints(0);

    /// The set of `joints` (indices of 16 and more are ignored).
    pub fn of(joints: &[usize]) -> Joints {
        joints.iter().fold(Joints::EMPTY, |s, &j| s.with(j))
    }

    /// This set and `joint`.
    pub fn with(self, joint: usize) -> Joints {
        if joint < 16 {
            Joints(self.0 | (1 << joint))
        } else {
            self
        }
    }

    /// Whether `joint` is in the set.
    pub fn contains(self, joint: usize) -> bool {
        joint < 16 && self.0 & (1 << joint) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The joints, ascending.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..16).filter(move |&j| self.contains(j))
    }

    /// Joint indices moved through `map` (index in `self` -> index in the result).
    pub(super) fn renumber(self, map: &[usize]) -> Joints {
        if self.is_empty() {
            // The common case: nothing to move.
            return self;
        }
        self.iter()
            .filter_map(|j| map.get(j).copied())
            .fold(Joints::EMPTY, Joints::with)
    }
}

/// How a solution is singular, if it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Singularity {
    /// Joints of which only a combination is determined (PUMA at `s5 = 0`: joints 4 and 6
    /// turn about one line, so only `q4 + q6` is; UR wrist: joint 6 and the parallel
    /// joints). The first of them took its value from the seed (0 without one); the others
    /// are consistent with it. Empty when no joint is free.
    pub coupled: Joints,
    /// Joints at a double root: two branches meet here (the elbow stretched, the wrist centre
    /// at the boundary of the workspace), and one solution stands for both.
    pub double_root: Joints,
}

impl Singularity {
    /// Whether the solution is singular in either way.
    pub fn is_singular(&self) -> bool {
        !self.coupled.is_empty() || !self.double_root.is_empty()
    }
}

/// One solution of a closed-form plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// Joint values, radians, each the representative modulo `2 pi` within its limits (for
    /// limits spanning `2 pi` or more, the one nearest the seed; without limits, the one
    /// nearest the seed, or in `(-pi, pi]` without a seed).
    pub q: [f64; N],
    /// The roots taken.
    pub branch: Branch,
    /// Every subproblem of the branch was solved exactly; false for the least-squares
    /// candidates of an unreachable pose.
    pub exact: bool,
    /// Whether (and how) the configuration is singular.
    pub singular: Singularity,
}

/// Up to [`MAX_SOLUTIONS`] solutions in a fixed array (no heap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolutions<const N: usize> {
    items: [IkSolution<N>; MAX_SOLUTIONS],
    len: usize,
}

impl<const N: usize> Default for IkSolutions<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> IkSolutions<N> {
    /// No solutions.
    pub fn new() -> Self {
        IkSolutions {
            items: [IkSolution {
                q: [0.0; N],
                branch: Branch {
                    shoulder: Sign::Plus,
                    elbow: Sign::Plus,
                    wrist: Sign::Plus,
                },
                exact: false,
                singular: Singularity::default(),
            }; MAX_SOLUTIONS],
            len: 0,
        }
    }

    /// Adds a solution; ignored when full (a plan never exceeds the capacity).
    pub(super) fn push(&mut self, s: IkSolution<N>) {
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = s;
            self.len += 1;
        }
    }

    /// The solutions.
    pub fn as_slice(&self) -> &[IkSolution<N>] {
        self.items.get(..self.len).unwrap_or(&[])
    }

    /// How many there are.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions, by reference.
    pub fn iter(&self) -> core::slice::Iter<'_, IkSolution<N>> {
        self.as_slice().iter()
    }

    /// Whether any solution is exact.
    pub fn any_exact(&self) -> bool {
        self.iter().any(|s| s.exact)
    }

    /// Sorts the solutions by [`distance`] from `seed`, nearest first (exact ones before
    /// least-squares candidates).
    pub fn sort_by_distance(&mut self, seed: &[f64; N]) {
        let len = self.len;
        if let Some(items) = self.items.get_mut(..len) {
            items.sort_unstable_by(|a, b| {
                (!a.exact, distance(&a.q, seed))
                    .partial_cmp(&(!b.exact, distance(&b.q, seed)))
                    .unwrap_or(core::cmp::Ordering::Equal)
            });
        }
    }

    /// The exact solution nearest `seed` (by [`distance`]), else the nearest candidate.
    pub fn nearest(&self, seed: &[f64; N]) -> Option<&IkSolution<N>> {
        let key = |s: &IkSolution<N>| (!s.exact, distance(&s.q, seed));
        self.iter().min_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(core::cmp::Ordering::Equal)
        })
    }
}

impl<'a, const N: usize> IntoIterator for &'a IkSolutions<N> {
    type Item = &'a IkSolution<N>;
    type IntoIter = core::slice::Iter<'a, IkSolution<N>>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// The distance of two configurations with angles compared modulo `2 pi`: the Euclidean norm
/// of the joint differences, each wrapped into `(-pi, pi]`.
pub fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| {
            let d = wrap_angle(x - y);
            d * d
        })
        .sum();
    crate::math::sqrt(sum)
}

/// Slack (radians) by which an angle just outside a limit through rounding is still accepted
/// (and clamped onto it), as in `ik::LIMIT_SLACK`.
pub const LIMIT_SLACK: f64 = 1e-11;

/// The representative of `x` modulo `2 pi` for a joint with `limits` (see
/// [`IkSolution::q`]), `None` when none lies within them.
#[inline]
pub fn angle_in_limits(x: f64, limits: Option<JointLimits>, reference: Option<f64>) -> Option<f64> {
    // The common case inline (every joint of every branch comes here): an angle of the plan
    // already within limits that span less than a turn, or with no reference to prefer
    // another representative.
    if let Some(lim) = limits
        && lim.contains(x)
        && (reference.is_none() || lim.upper - lim.lower < TAU)
    {
        return Some(x);
    }
    // No limits and a reference: the representative nearest it, as `representative` gives
    // it (Algorithm 1 solves an unlimited plan with the previous configuration as the seed).
    if limits.is_none()
        && let Some(r) = reference
    {
        return Some(r + wrap_angle(x - r));
    }
    representative(x, limits, reference)
}

/// [`angle_in_limits`] past its common case.
fn representative(x: f64, limits: Option<JointLimits>, reference: Option<f64>) -> Option<f64> {
    let Some(lim) = limits else {
        if reference.is_none() && x > -PI && x <= PI {
            return Some(x);
        }
        return Some(match reference {
            Some(r) => r + wrap_angle(x - r),
            None => wrap_angle(x),
        });
    };
    let wide = lim.upper - lim.lower >= TAU;
    // The common case: an angle of the plan (in [-pi, pi]) already within the limits, and
    // no reference to prefer another representative.
    if lim.contains(x) && (!wide || reference.is_none()) {
        return Some(x);
    }
    if wide {
        let target = reference.unwrap_or_else(|| wrap_angle(x));
        let near = target + wrap_angle(x - target);
        let mut best: Option<f64> = None;
        for v in [near, near - TAU, near + TAU] {
            if lim.contains(v)
                && best
                    .is_none_or(|b| super::linalg::abs(v - target) < super::linalg::abs(b - target))
            {
                best = Some(v);
            }
        }
        return best.or_else(|| {
            let v = near.clamp(lim.lower, lim.upper);
            (super::linalg::abs(wrap_angle(v - x)) <= LIMIT_SLACK).then_some(v)
        });
    }
    // In (lower, lower + 2 pi]; a value a rounding below `lower` comes back as `lower`.
    let mut r = lim.lower + PI + wrap_angle(x - lim.lower - PI);
    if r - TAU >= lim.lower - LIMIT_SLACK {
        r -= TAU;
    }
    if r <= lim.upper {
        return Some(r.max(lim.lower));
    }
    if r - lim.upper <= LIMIT_SLACK {
        return Some(lim.upper);
    }
    None
}

/// Joints `first..` (as many as `values`) of a 6R branch mapped into their limits as the
/// output has them ([`angle_in_limits`], the seed's value the reference), or `None` when one
/// has no representative there: the plans map each joint where it is known, and drop the
/// branch (skipping the subproblems after it) as soon as one is outside.
#[inline(always)]
pub(super) fn mapped<const K: usize>(
    limits: &[Option<JointLimits>; 6],
    seed: Option<&[f64; 6]>,
    first: usize,
    values: &[f64; K],
) -> Option<[f64; K]> {
    let mut out = [0.0; K];
    for (k, (slot, &x)) in out.iter_mut().zip(values).enumerate() {
        let j = first + k;
        *slot = angle_in_limits(x, *limits.get(j)?, seed.map(|s| s[j]))?;
    }
    Some(out)
}

/// The seed's value of joint `j`, 0 without a seed: a free joint's value at a singular pose.
pub(super) fn seed_of(seed: Option<&[f64; 6]>, j: usize) -> f64 {
    seed.map_or(0.0, |s| s[j])
}

/// A two-root step's flag: one exact value that is not a free angle is a double root.
pub(super) fn double_root(len: usize, exact: bool, degenerate: bool) -> bool {
    len == 1 && exact && !degenerate
}
