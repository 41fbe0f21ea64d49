//! The derivation as a report: what [`crate::compile`] found about a table's singularities,
//! in readable form ([`Report`]'s `Display`, used by `dhkin derive`) and as plain data (its
//! fields, which a caller turns into JSON). Formatting only: everything reported, down to why
//! a minor vanishes, is derived in [`crate::derive::singular`].
//!
//! Joints and columns are numbered from 1 here, as in the paper (the analysis counts from 0);
//! frames keep their numbers (0 = base, `i` = after row `i` of a table, after joint `i`'s motion
//! for a general chain).

use std::fmt;

use crate::derive::singular::{Analysis, Minor, Vanishing};
use crate::lower::OpCounts;
use crate::pipeline::Compiled;
use crate::urdf::Snapped;

/// The derivation of one table's singularity analysis.
#[derive(Debug, Clone)]
pub struct Report {
    /// The arm's name.
    pub arm: String,
    /// The number of joints.
    pub dof: usize,
    /// `"standard"` or `"modified"` for a D-H table; `None` for a general joint chain.
    pub convention: Option<&'static str>,
    /// Whether the exact analysis ran (`false`: its arithmetic overflowed, and only
    /// `det(J J^T)` was derived, numerically).
    pub analysed: bool,
    /// The wrist analysis, for arms with a spherical wrist.
    pub wrist: Option<WristReport>,
    /// The distinct factors of the minors and determinants (`F1`, `F2`, ...).
    pub factors: Vec<FactorEntry>,
    /// The conditions under which the end Jacobian loses rank, sorted by class.
    pub conditions: Vec<ConditionEntry>,
    /// The conditions under which `J11` loses rank (position singularities): indices into
    /// [`Report::factors`], all zero.
    pub position_conditions: Vec<Vec<usize>>,
    /// The symbolic constants (lengths, sines and cosines of non-exact twists) and their values.
    pub lengths: Vec<(String, f64)>,
    /// Operation counts of the emitted `singularity(q)` (factors, minors, `det(J22)` and
    /// `det(J J^T)`; only `det(J J^T)` for an arm without a spherical wrist).
    pub singularity_counts: OpCounts,
    /// The values of a URDF that snapping changed ([`Compiled::snapped`]; empty for a table).
    pub snapped: Vec<Snapped>,
}

/// The wrist-centre analysis.
#[derive(Debug, Clone)]
pub struct WristReport {
    /// The frame whose origin is the wrist centre.
    pub centre_frame: usize,
    /// The frame the blocks are expressed in.
    pub frame: usize,
    /// The number of arm joints (the columns of `J11`): `dof - 3`.
    pub arm_joints: usize,
    /// The 3x3 minors of `J11` (`M1`, `M2`, ...).
    pub minors: Vec<MinorEntry>,
    /// `det(J22)`, factored.
    pub det_j22: String,
    /// The factors of `det(J22)` (indices into [`Report::factors`]).
    pub det_j22_factors: Vec<usize>,
    /// The maximal (6x6) minors of `Jw` (`W1`, `W2`, ...).
    pub full_minors: Vec<MinorEntry>,
}

impl WristReport {
    /// Every minor of `J11` identically zero: the position block is rank-deficient everywhere.
    pub fn position_structurally_singular(&self) -> bool {
        self.minors.iter().all(|m| m.identically_zero.is_some())
    }

    /// Every maximal minor of `Jw` identically zero: the end Jacobian is rank-deficient in
    /// every configuration.
    pub fn structurally_singular(&self) -> bool {
        self.full_minors
            .iter()
            .all(|m| m.identically_zero.is_some())
    }
}

/// One irreducible factor.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorEntry {
    /// `F1`, `F2`, ... in the order of the generated `SINGULARITY.factors`.
    pub name: String,
    /// Readable form in `s_i`, `c_i` and the lengths.
    pub text: String,
    /// The joints (1-based) it depends on.
    pub joints: Vec<usize>,
    /// Whether it is a product of constants (it never vanishes).
    pub constant: bool,
    /// An upper bound of its absolute value (its values are divided by it for distances).
    pub bound: f64,
}

/// One minor of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct MinorEntry {
    /// `M1`.. for `J11`, `W1`.. for `Jw`.
    pub name: String,
    /// Its columns (joints, 1-based).
    pub columns: Vec<usize>,
    /// Its factored form (`0` when identically zero).
    pub text: String,
    /// Its factors (indices into [`Report::factors`]), constants included.
    pub factors: Vec<usize>,
    /// Why it vanishes for every configuration, if it does.
    pub identically_zero: Option<String>,
}

/// One condition: all its factors zero.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConditionEntry {
    /// Indices into [`Report::factors`].
    pub factors: Vec<usize>,
    /// `"boundary"`, `"internal"` or `"wrist"`.
    pub class: &'static str,
}

impl Report {
    /// The report on `compiled`'s singularity analysis.
    pub fn new(compiled: &Compiled) -> Report {
        let chain = &compiled.chain;
        let mut report = Report {
            arm: chain.name.clone(),
            dof: chain.dof(),
            convention: compiled.table.as_ref().map(|t| t.convention.name()),
            analysed: compiled.analysis.is_some(),
            wrist: None,
            factors: Vec::new(),
            conditions: Vec::new(),
            position_conditions: Vec::new(),
            lengths: Vec::new(),
            singularity_counts: compiled.programs.singularity.counts,
            snapped: compiled.snapped.clone(),
        };
        let Some(a) = &compiled.analysis else {
            return report;
        };
        report.lengths = a
            .symbols
            .constants
            .iter()
            .map(|&(v, x)| (a.vars().name(v).unwrap_or("?").to_owned(), x))
            .collect();
        let Some(w) = &a.wrist else {
            return report;
        };
        report.factors = a
            .factors
            .iter()
            .enumerate()
            .map(|(i, f)| FactorEntry {
                name: format!("F{}", i + 1),
                text: f.text.clone(),
                joints: f.joints.iter().map(|j| j + 1).collect(),
                constant: f.is_constant(),
                bound: f.bound,
            })
            .collect();
        let minors: Vec<MinorEntry> = w
            .minors
            .iter()
            .enumerate()
            .map(|(i, m)| minor_entry(a, format!("M{}", i + 1), m))
            .collect();
        let full_minors = w
            .full_minors
            .iter()
            .enumerate()
            .map(|(i, m)| minor_entry(a, format!("W{}", i + 1), m))
            .collect();
        let mut conditions: Vec<ConditionEntry> = a
            .conditions
            .iter()
            .map(|c| ConditionEntry {
                factors: c.factors.clone(),
                class: c.class.name(),
            })
            .collect();
        let rank = |name: &str| match name {
            "boundary" => 0,
            "internal" => 1,
            _ => 2,
        };
        conditions.sort_by_key(|c| rank(c.class));
        report.conditions = conditions;
        report.position_conditions = a.position_conditions.clone();
        report.wrist = Some(WristReport {
            centre_frame: w.centre_frame,
            frame: w.frame,
            arm_joints: report.dof - 3,
            minors,
            det_j22: a.factored_text(&w.det_j22),
            det_j22_factors: w.det_j22.factors.iter().map(|&(i, _)| i).collect(),
            full_minors,
        });
        report
    }
}

fn minor_entry(a: &Analysis, name: String, minor: &Minor) -> MinorEntry {
    MinorEntry {
        name,
        columns: minor.columns.iter().map(|c| c + 1).collect(),
        text: a.factored_text(&minor.value),
        factors: minor.value.factors.iter().map(|&(i, _)| i).collect(),
        identically_zero: minor
            .vanishing
            .map(|why| vanishing_text(why, &minor.columns)),
    }
}

/// Joints (0-based) as `1, 2 and 3`.
fn joint_list(columns: &[usize]) -> String {
    let names: Vec<String> = columns.iter().map(|c| (c + 1).to_string()).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// Why the minor on `columns` (0-based joints) vanishes, as a sentence.
fn vanishing_text(why: Vanishing, columns: &[usize]) -> String {
    let axes = joint_list(columns);
    match why {
        Vanishing::CentreOnAxis(joint) => format!(
            "the wrist centre lies on the axis of joint {}, so its column is zero",
            joint + 1
        ),
        Vanishing::ParallelAxes => format!("the axes of joints {axes} are parallel"),
        Vanishing::AxesMeet => format!("the axes of joints {axes} meet in one point"),
        Vanishing::AxesMeetCoplanar => {
            format!("the axes of joints {axes} meet pairwise and their directions are coplanar")
        }
        Vanishing::ArmMinorTimesWrist(i) => {
            let m = format!("M{}", i + 1);
            format!("it is {m}*det(J22), and {m} is identically zero")
        }
        Vanishing::DependentColumns => {
            format!("the columns of joints {axes} are linearly dependent for every configuration")
        }
    }
}

impl Report {
    /// A condition as text: `s2 = 0, c3*d5*s4 + d4*s3 = 0`.
    pub fn condition_text(&self, factors: &[usize]) -> String {
        let parts: Vec<String> = self
            .condition_texts(factors)
            .into_iter()
            .map(|t| format!("{t} = 0"))
            .collect();
        parts.join(", ")
    }

    /// The texts of the factors with these indices (a condition's factors).
    pub fn condition_texts(&self, factors: &[usize]) -> Vec<String> {
        factors
            .iter()
            .map(|&i| {
                self.factors
                    .get(i)
                    .map_or_else(|| format!("F{}", i + 1), |f| f.text.clone())
            })
            .collect()
    }

    /// What `det(J J^T)` is called for this arm (`det(J^T J)` with fewer than six joints).
    pub fn gram_name(&self) -> &'static str {
        if self.dof >= 6 {
            "det(J J^T)"
        } else {
            "det(J^T J)"
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn counts_text(c: &OpCounts) -> String {
    format!(
        "{} arithmetic operations ({} add, {} mul, {} div, {} neg), {} sin_cos, {} sqrt",
        c.arithmetic(),
        c.add,
        c.mul,
        c.div,
        c.neg,
        c.sin_cos,
        c.sqrt
    )
}

/// A list of minor names as `M1^2 + M2^2 + ...`.
fn sum_of_squares<'a>(names: impl Iterator<Item = &'a MinorEntry>) -> String {
    let parts: Vec<String> = names.map(|m| format!("{}^2", m.name)).collect();
    if parts.is_empty() {
        "0".to_owned()
    } else {
        parts.join(" + ")
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let source = match self.convention {
            Some(convention) => format!("{convention} D-H"),
            None => "general joint chain".to_owned(),
        };
        writeln!(
            f,
            "{} ({} joints, {source}): singularity analysis derived by dhkin",
            self.arm, self.dof
        )?;
        writeln!(f)?;
        if !self.snapped.is_empty() {
            writeln!(
                f,
                "Snapped to their exact values ({}; file line:column):",
                self.snapped.len()
            )?;
            for s in &self.snapped {
                writeln!(f, "  {s}")?;
            }
            writeln!(f)?;
        }
        if !self.analysed {
            writeln!(
                f,
                "The exact analysis overflowed its arithmetic: no wrist blocks or factored conditions."
            )?;
            return self.write_gram_only(f);
        }
        if !self.lengths.is_empty() {
            writeln!(f, "Lengths (kept symbolic in the derivation, metres):")?;
            let items: Vec<String> = self
                .lengths
                .iter()
                .map(|(name, v)| format!("{name} = {v}"))
                .collect();
            for chunk in items.chunks(6) {
                writeln!(f, "  {}", chunk.join("   "))?;
            }
            writeln!(f)?;
        }
        let Some(w) = &self.wrist else {
            if self.dof < 6 {
                writeln!(
                    f,
                    "Spherical wrist: no (fewer than six joints: there is no 3x3 block J11)."
                )?;
            } else {
                writeln!(
                    f,
                    "Spherical wrist: no (the axes of joints {}, {} and {} do not meet in one point for every\nconfiguration, or their directions are dependent).",
                    self.dof - 2,
                    self.dof - 1,
                    self.dof
                )?;
            }
            writeln!(
                f,
                "No wrist-centre blocks, minors or factored conditions are derived for this arm."
            )?;
            return self.write_gram_only(f);
        };
        let n = self.dof;
        writeln!(
            f,
            "Spherical wrist: yes. The axes of joints {}, {} and {} meet in the origin of frame {} (the wrist",
            n - 2,
            n - 1,
            n,
            w.centre_frame
        )?;
        writeln!(f, "centre) for every configuration.")?;
        writeln!(
            f,
            "Wrist-centre Jacobian Jw = [[J11, 0], [J21, J22]], J11 3x{} and J22 3x3, expressed in frame {};",
            w.arm_joints, w.frame
        )?;
        writeln!(
            f,
            "the end Jacobian is Je = [[I, U], [0, I]] Jw (U from the wrist-to-tool offset), so\ndet(J J^T) = det(Jw Jw^T)."
        )?;
        writeln!(f)?;

        writeln!(f, "Minors of J11 (3x3; columns are joints):")?;
        write_minors(f, &w.minors)?;
        let nonzero: Vec<&MinorEntry> = w
            .minors
            .iter()
            .filter(|m| m.identically_zero.is_none())
            .collect();
        write!(
            f,
            "det(J11 J11^T) = {} (Cauchy-Binet: the sum of the squared minors)",
            sum_of_squares(w.minors.iter())
        )?;
        if nonzero.len() < w.minors.len() {
            let zero: Vec<&str> = w
                .minors
                .iter()
                .filter(|m| m.identically_zero.is_some())
                .map(|m| m.name.as_str())
                .collect();
            write!(
                f,
                "\n               = {} (as {} = 0)",
                sum_of_squares(nonzero.iter().copied()),
                zero.join(", ")
            )?;
        }
        writeln!(f)?;
        writeln!(f, "det(J22) = {} (the wrist factor)", w.det_j22)?;
        writeln!(f)?;

        writeln!(f, "Maximal (6x6) minors of Jw:")?;
        write_minors(f, &w.full_minors)?;
        writeln!(
            f,
            "det(J J^T) = det(Jw Jw^T) = {} (Cauchy-Binet)",
            sum_of_squares(w.full_minors.iter())
        )?;
        writeln!(f)?;

        writeln!(f, "Factors:")?;
        let width = self.factors.iter().map(|x| x.text.len()).max().unwrap_or(0);
        for (i, x) in self.factors.iter().enumerate() {
            let what = if x.constant {
                "constant".to_owned()
            } else {
                let joints: Vec<String> = x.joints.iter().map(ToString::to_string).collect();
                let label = if x.joints.len() == 1 {
                    "joint"
                } else {
                    "joints"
                };
                format!("{label} {}", joints.join(","))
            };
            let role = if w.det_j22_factors.contains(&i) {
                ", the wrist factor det(J22)"
            } else {
                ""
            };
            writeln!(f, "  {:<4}{:<width$}   {what}{role}", x.name, x.text)?;
        }
        writeln!(f)?;

        self.write_factor_table(f, w)?;
        writeln!(f)?;

        writeln!(
            f,
            "Position singularities (J11 loses rank: every minor of J11 zero; Table 3):"
        )?;
        if w.position_structurally_singular() {
            writeln!(
                f,
                "  every configuration: all minors of J11 are identically zero"
            )?;
        } else if self.position_conditions.is_empty() {
            writeln!(f, "  none")?;
        }
        for c in &self.position_conditions {
            writeln!(f, "  {}", self.condition_text(c))?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "Singular conditions (the end Jacobian loses rank: every maximal minor of Jw zero; Table 4):"
        )?;
        if w.structurally_singular() {
            writeln!(
                f,
                "  every configuration: all maximal minors of Jw are identically zero (the arm is\n  structurally singular)"
            )?;
        } else if self.conditions.is_empty() {
            writeln!(f, "  none")?;
        }
        for c in &self.conditions {
            writeln!(f, "  {:<10}{}", c.class, self.condition_text(&c.factors))?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "Emitted singularity(q): {} factor{}, {} minor{} of J11, det(J22) and det(J J^T), in",
            self.factors.len(),
            plural(self.factors.len()),
            w.minors.len(),
            plural(w.minors.len()),
        )?;
        writeln!(f, "{}.", counts_text(&self.singularity_counts))
    }
}

fn write_minors(f: &mut fmt::Formatter<'_>, minors: &[MinorEntry]) -> fmt::Result {
    let labels: Vec<String> = minors
        .iter()
        .map(|m| {
            let cols: Vec<String> = m.columns.iter().map(ToString::to_string).collect();
            format!("{} (columns {})", m.name, cols.join(","))
        })
        .collect();
    let width = labels.iter().map(String::len).max().unwrap_or(0);
    for (m, label) in minors.iter().zip(&labels) {
        match &m.identically_zero {
            Some(reason) => writeln!(f, "  {label:<width$} = 0, identically: {reason}")?,
            None => writeln!(f, "  {label:<width$} = {}", m.text)?,
        }
    }
    Ok(())
}

impl Report {
    /// `det(J J^T)` for an arm without symbolic wrist predicates.
    fn write_gram_only(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} (the manipulability squared) is emitted as straight-line code: the sum of the",
            self.gram_name()
        )?;
        writeln!(f, "squared maximal minors of J (Cauchy-Binet), in")?;
        writeln!(f, "{}.", counts_text(&self.singularity_counts))
    }

    /// The paper's Table 2: which (non-constant) factor divides which minor.
    fn write_factor_table(&self, f: &mut fmt::Formatter<'_>, w: &WristReport) -> fmt::Result {
        writeln!(
            f,
            "Which factor zeros which minor (x: a factor of it; 0: the minor is identically zero; Table 2):"
        )?;
        let columns: Vec<(&str, &[usize], bool)> = w
            .minors
            .iter()
            .map(|m| {
                (
                    m.name.as_str(),
                    m.factors.as_slice(),
                    m.identically_zero.is_some(),
                )
            })
            .chain(std::iter::once((
                "J22",
                w.det_j22_factors.as_slice(),
                false,
            )))
            .chain(w.full_minors.iter().map(|m| {
                (
                    m.name.as_str(),
                    m.factors.as_slice(),
                    m.identically_zero.is_some(),
                )
            }))
            .collect();
        let rows: Vec<(usize, &FactorEntry)> = self
            .factors
            .iter()
            .enumerate()
            .filter(|(_, x)| !x.constant)
            .collect();
        let width = rows.iter().map(|(_, x)| x.text.len()).max().unwrap_or(0) + 5;
        let mut head = format!("  {:<width$}", "");
        for (name, _, _) in &columns {
            head.push_str(&format!("{name:>4}"));
        }
        writeln!(f, "{}", head.trim_end())?;
        for (i, x) in rows {
            let mut line = format!("  {:<width$}", format!("{:<4}{}", x.name, x.text));
            for (_, factors, zero) in &columns {
                let mark = if *zero {
                    "0"
                } else if factors.contains(&i) {
                    "x"
                } else {
                    "."
                };
                line.push_str(&format!("{mark:>4}"));
            }
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}
