//! Singularity predicates derived by the compiler, and their classification at run time.
//!
//! The macro factors the minors of the wrist-centre Jacobian into irreducible factors and finds
//! the combinations of factors (conditions) under which the end Jacobian loses rank. Emitted
//! code evaluates the factors (straight-line, generic over the scalar); this module turns
//! their values and gradients into distances to each class of singularity.

use crate::dual::Dual;

/// The classes of singular configurations, as the paper sorts them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SingularClass {
    /// External: the workspace boundary (the JACO2's elbow stretched, `s4 = 0`).
    Boundary,
    /// Internal: shoulder-elbow combinations inside the workspace.
    Internal,
    /// Wrist: conditions involving the wrist factor `det(J22)` (`s6` for the JACO2).
    Wrist,
}

impl SingularClass {
    /// All classes, in the order of [`SingularityReport::distance`].
    pub const ALL: [SingularClass; 3] = [
        SingularClass::Boundary,
        SingularClass::Internal,
        SingularClass::Wrist,
    ];

    /// `"boundary"`, `"internal"` or `"wrist"`.
    pub const fn name(self) -> &'static str {
        match self {
            SingularClass::Boundary => "boundary",
            SingularClass::Internal => "internal",
            SingularClass::Wrist => "wrist",
        }
    }
}

/// One irreducible factor of the derived determinants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorInfo {
    /// Readable form in `s_i = sin(theta_i)`, `c_i = cos(theta_i)` and the table's lengths.
    pub text: &'static str,
    /// An upper bound of `|factor|` over all configurations; values are divided by it.
    pub bound: f64,
    /// Whether it is a product of constants only (it never vanishes).
    pub constant: bool,
}

/// A condition: all its factors zero makes the end Jacobian rank-deficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConditionInfo {
    /// Indices into [`SingularityInfo::factors`].
    pub factors: &'static [usize],
    /// Its class.
    pub class: SingularClass,
}

/// A minor of `J11` (a 3x3 minor of the wrist centre's linear block).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MinorInfo {
    /// Its columns (joints, 0-based).
    pub columns: &'static [usize],
    /// Its factored form.
    pub text: &'static str,
}

/// What the macro derived about an arm's singularities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityInfo {
    /// Whether the last three axes meet in one point (a spherical wrist); without one, only
    /// `det(J J^T)` is derived.
    pub spherical_wrist: bool,
    /// Whether every maximal minor of the wrist-centre Jacobian is identically zero (decided on
    /// the exact polynomials, for wrist arms): the end Jacobian is rank-deficient in every
    /// configuration, so no condition is needed to name it (a degenerate table).
    pub structurally_singular: bool,
    /// The frame of the analysis whose origin is the wrist centre, for wrist arms: for an arm
    /// from a D-H table the D-H frame (0 the base, `i` after row `i`); for a general chain the
    /// frame after joint `i`'s motion, as [`Frames::frame`](crate::chain::Frames::frame)
    /// numbers them (which for a standard D-H table is the D-H frame `i - 1` turned by joint
    /// `i`, with the same origin when joint `i` is revolute).
    pub wrist_centre_frame: Option<usize>,
    /// The distinct factors of the minors and determinants.
    pub factors: &'static [FactorInfo],
    /// The minors of `J11`.
    pub minors: &'static [MinorInfo],
    /// `det(J22)`, factored.
    pub det_j22: &'static str,
    /// The conditions, with their classes.
    pub conditions: &'static [ConditionInfo],
}

/// The values the emitted `singularity(q)` computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityValues<T, const F: usize, const M: usize> {
    /// Each factor's value, in the order of [`SingularityInfo::factors`].
    pub factors: [T; F],
    /// Each minor of `J11`, in the order of [`SingularityInfo::minors`].
    pub minors: [T; M],
    /// `det(J22)`, the wrist factor (1 for arms without a spherical wrist).
    pub det_j22: T,
    /// `det(J J^T)` of the end Jacobian for arms with six joints or more, `det(J^T J)` for
    /// fewer: the manipulability squared.
    pub det_jjt: T,
}

/// Distance of a configuration to each class of singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// Per class (in [`SingularClass::ALL`] order): an estimate of how far the joints must
    /// move (radians, metres for prismatic joints) to reach the nearest condition of the class,
    /// `f64::INFINITY` for a class without conditions. For a condition with factors `f` and
    /// their gradients `G` (rows, by dual numbers through the emitted predicates) it is the
    /// length of the minimum-norm Gauss-Newton step onto `f = 0`, `sqrt(f^T (G G^T)^-1 f)`:
    /// first-order exact, zero exactly on the condition.
    pub distance: [f64; 3],
    /// Per class, the number of factors of its nearest condition (`usize::MAX` for none).
    pub codimension: [usize; 3],
    /// `det(J J^T)`.
    pub det_jjt: f64,
}

/// The default threshold on [`SingularityReport::distance`] for reporting a class: 0.1 rad of
/// joint motion. Configurations outside the paper's singular region (`sigma_min >= 0.1`) are
/// reported near no class: over 200,000 random JACO2 configurations the smallest class
/// distance among them was 0.33 rad (`verify/tests/singularity.rs`, `calibrate_...`), and a
/// property test checks it.
pub const DEFAULT_CLASS_THRESHOLD: f64 = 0.1;

impl SingularityReport {
    /// The report from the factor values and their gradients (`factors[i].eps` is the
    /// gradient of factor `i` with respect to the joints), for an arm described by `info`.
    pub fn from_factors<const N: usize>(
        info: &SingularityInfo,
        factors: &[Dual<N>],
        det_jjt: f64,
    ) -> SingularityReport {
        SingularityReport::from_gradients(
            info,
            |i| factors.get(i).map(|f| (f.re, &f.eps[..])),
            det_jjt,
        )
    }

    /// The report from each factor's value and gradient by the joints, as `factor(i)` gives
    /// them (`None` for an index out of range: its conditions' distances are NaN): for arms whose
    /// joint count is known only at run time (a table analysed by the CLI), where the gradients
    /// come from the derivation instead of dual numbers.
    pub fn from_gradients<'g>(
        info: &SingularityInfo,
        factor: impl Fn(usize) -> Option<(f64, &'g [f64])>,
        det_jjt: f64,
    ) -> SingularityReport {
        let mut distance = [f64::INFINITY; 3];
        let mut codimension = [usize::MAX; 3];
        for c in info.conditions {
            let d = step_length(c.factors, &factor);
            let k = c.class as usize;
            if d < distance[k] {
                (distance[k], codimension[k]) = (d, c.factors.len());
            }
        }
        SingularityReport {
            distance,
            codimension,
            det_jjt,
        }
    }

    /// The classes within `threshold`, nearest first.
    pub fn near(&self, threshold: f64) -> impl Iterator<Item = SingularClass> + '_ {
        let mut order = SingularClass::ALL;
        order.sort_by(|a, b| self.distance[*a as usize].total_cmp(&self.distance[*b as usize]));
        order
            .into_iter()
            .filter(move |c| self.distance[*c as usize] < threshold)
    }

    /// The nearest class and its distance, if the arm has any conditions. Distances within 2%
    /// of each other are a tie, won by the condition with fewer factors: near the meeting of
    /// `{s4 = 0}` and `{s2 = 0, c3 d5 s4 + d4 s3 = 0}` (which at `q3 = 0` lies inside
    /// `s4 = 0`), the configuration is at the boundary.
    pub fn nearest(&self) -> Option<(SingularClass, f64)> {
        let best = SingularClass::ALL
            .into_iter()
            .map(|c| (c, self.distance[c as usize]))
            .filter(|(_, d)| d.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        SingularClass::ALL
            .into_iter()
            .filter(|&c| self.distance[c as usize] <= best.1 * 1.02)
            .min_by_key(|&c| (self.codimension[c as usize], c))
            .map(|c| (c, self.distance[c as usize]))
    }
}

/// `sqrt(f^T (G G^T)^-1 f)` over the factors `which` (at most a few: conditions are small),
/// with a tiny relative damping so a vanishing gradient cannot divide by zero; a condition
/// with more than three factors uses its three largest residuals.
fn step_length<'g>(which: &[usize], factor: &impl Fn(usize) -> Option<(f64, &'g [f64])>) -> f64 {
    let mut rows: [(f64, &[f64]); 3] = [(0.0, &[]); 3];
    let mut m = 0;
    for &i in which.iter().take(3) {
        match factor(i) {
            Some(f) => {
                rows[m] = f;
                m += 1;
            }
            None => return f64::NAN,
        }
    }
    // A = G G^T (m x m), b = f.
    let mut a = [[0.0f64; 3]; 3];
    let mut trace = 0.0;
    for r in 0..m {
        for c in 0..m {
            a[r][c] = rows[r].1.iter().zip(rows[c].1).map(|(x, y)| x * y).sum();
        }
        trace += a[r][r];
    }
    let mu = 1e-12 * trace.max(f64::MIN_POSITIVE);
    for (r, row) in a.iter_mut().enumerate().take(m) {
        row[r] += mu;
    }
    let b: [f64; 3] = core::array::from_fn(|r| if r < m { rows[r].0 } else { 0.0 });
    // Solve A x = b by Cholesky (A is symmetric positive definite after damping).
    let mut l = [[0.0f64; 3]; 3];
    for r in 0..m {
        for c in 0..=r {
            let s: f64 = a[r][c] - (0..c).map(|k| l[r][k] * l[c][k]).sum::<f64>();
            l[r][c] = if r == c {
                crate::scalar::Scalar::sqrt(s.max(mu))
            } else {
                s / l[c][c]
            };
        }
    }
    // |L^-1 b|^2 = b^T A^-1 b.
    let mut y = [0.0f64; 3];
    let mut norm2 = 0.0;
    for r in 0..m {
        y[r] = (b[r] - (0..r).map(|k| l[r][k] * y[k]).sum::<f64>()) / l[r][r];
        norm2 += y[r] * y[r];
    }
    crate::scalar::Scalar::sqrt(norm2)
}

/// Arms with derived singularity predicates (every generated arm).
pub trait Singularities<const N: usize> {
    /// What the macro derived.
    fn singularity_info(&self) -> &'static SingularityInfo;
    /// Writes the factor values at `q` into `factors` (length `info.factors.len()`; extra
    /// entries are left alone) and returns the class distances and `det(J J^T)`. Evaluates the
    /// predicates once in dual numbers, for the factors' gradients.
    fn singularity_report(&self, q: &[f64; N], factors: &mut [f64]) -> SingularityReport;
}
