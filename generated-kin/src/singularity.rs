//! Singularity predicates derived by the compiler, and their classification at run time.
//!
//! The macro factors the minors of the wrist-centre Jacobian into irreducible factors and finds
//! the combinations of factors (conditions) under which the end Jacobian loses rank. Emitted
//! code evaluates the factors (straight-line, generic over the scalar); this module turns
//! their values into distances to each class of singularity.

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
    pub const ALL: [SingularClass; 3] = [SingularClass::Boundary, SingularClass::Internal, SingularClass::Wrist];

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
    /// The frame whose origin is the wrist centre, for wrist arms.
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

/// Distance of a configuration to each class, from the factor values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// Per class (in [`SingularClass::ALL`] order): the smallest, over the class's conditions,
    /// of the largest normalised factor `|f| / bound` of the condition; in `[0, 1]`, and
    /// `f64::INFINITY` for a class without conditions. Zero means exactly singular.
    pub distance: [f64; 3],
    /// `det(J J^T)`.
    pub det_jjt: f64,
}

/// The default threshold on [`SingularityReport::distance`] for reporting a class: chosen
/// so that configurations outside the paper's singular region (`sigma_min >= 0.1`) are
/// reported near no class (checked by a property test in `verify`).
pub const DEFAULT_CLASS_THRESHOLD: f64 = 0.02;

impl SingularityReport {
    /// The report for factor values `factors` of an arm described by `info`.
    pub fn new(info: &SingularityInfo, factors: &[f64], det_jjt: f64) -> SingularityReport {
        let mut distance = [f64::INFINITY; 3];
        for c in info.conditions {
            let mut worst: f64 = 0.0;
            for &i in c.factors {
                let (v, b) = (factors.get(i).copied().unwrap_or(f64::NAN), info.factors.get(i).map_or(1.0, |f| f.bound));
                worst = worst.max((v / b).abs());
            }
            let slot = &mut distance[c.class as usize];
            *slot = slot.min(worst);
        }
        SingularityReport { distance, det_jjt }
    }

    /// The classes within `threshold`, nearest first.
    pub fn near(&self, threshold: f64) -> impl Iterator<Item = SingularClass> + '_ {
        let mut order = SingularClass::ALL;
        order.sort_by(|a, b| self.distance[*a as usize].total_cmp(&self.distance[*b as usize]));
        order.into_iter().filter(move |c| self.distance[*c as usize] < threshold)
    }

    /// The nearest class and its distance, if the arm has any conditions.
    pub fn nearest(&self) -> Option<(SingularClass, f64)> {
        SingularClass::ALL
            .into_iter()
            .map(|c| (c, self.distance[c as usize]))
            .filter(|(_, d)| d.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Arms with derived singularity predicates (every generated arm).
pub trait Singularities<const N: usize> {
    /// What the macro derived.
    fn singularity_info(&self) -> &'static SingularityInfo;
    /// Writes the factor values at `q` into `factors` (length `info.factors.len()`; extra
    /// entries are left alone) and returns the class distances and `det(J J^T)`.
    fn singularity_report(&self, q: &[f64; N], factors: &mut [f64]) -> SingularityReport;
}
