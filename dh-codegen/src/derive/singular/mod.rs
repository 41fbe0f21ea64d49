//! Singularity analysis derived symbolically: spherical-wrist detection, the blocks of the
//! wrist-centre Jacobian, their minors and determinants factored into irreducible factors in
//! `s_i`, `c_i` and the symbolic link lengths, and the conditions (combinations of factors)
//! under which the arm loses rank, each named by class.
//!
//! Everything here is exact ([`crate::poly`]); lengths stay symbols (`d3`, `a2`) so the factors
//! read like a paper's, and numbers are substituted only at emission.

mod chain;
mod conditions;
mod gradient;
mod vanishing;
mod vector;
mod wrist;

pub(crate) use wrist::subsets;

pub(crate) use chain::{JointMotion, Symbols};
pub use conditions::{Class, Condition};
pub use gradient::FactorGradients;

use crate::joints::{JointChain, lower_dh};
use crate::model::DhTable;
use crate::poly::{Factorization, Poly, PolyResult, Rational, VarId, factor};
use std::collections::BTreeSet;

/// One irreducible factor of the derived determinants.
#[derive(Debug, Clone)]
pub struct Factor {
    /// The factor, normalised (coprime integer coefficients, positive leading coefficient).
    pub poly: Poly,
    /// Readable form, e.g. `d4*s3 + c3*d5*s4`.
    pub text: String,
    /// The joints (0-based) whose variables it contains; empty for a constant (a length).
    pub joints: BTreeSet<usize>,
    /// An upper bound of `|factor|` over all configurations (`sum |coef| * prod |constant|`,
    /// as `|s|, |c| <= 1`), used to normalise its value into `[0, 1]`.
    pub bound: f64,
}

impl Factor {
    /// Whether the factor is a product of constants only, so it never vanishes.
    pub fn is_constant(&self) -> bool {
        self.joints.is_empty()
    }
}

/// A determinant as `constant * product(factor^multiplicity)` over [`Analysis::factors`].
#[derive(Debug, Clone, PartialEq)]
pub struct Factored {
    /// The numeric constant (with the sign).
    pub constant: Rational,
    /// Indices into [`Analysis::factors`] with multiplicities.
    pub factors: Vec<(usize, u32)>,
}

/// A minor of a block: its columns (0-based joints) and its factored value.
#[derive(Debug, Clone, PartialEq)]
pub struct Minor {
    /// The columns of the block it keeps (joint indices, 0-based).
    pub columns: Vec<usize>,
    /// Its value.
    pub value: Factored,
    /// Why it vanishes for every configuration: `Some` exactly when it is identically zero.
    pub vanishing: Option<Vanishing>,
}

/// Why a minor is identically zero, as far as the geometry of its axes tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vanishing {
    /// The wrist centre lies on the axis of this joint (0-based), so its column of `J11` is
    /// zero.
    CentreOnAxis(usize),
    /// The axes of the minor's joints are parallel.
    ParallelAxes,
    /// The axes of the minor's joints meet in one point.
    AxesMeet,
    /// The axes of the minor's joints meet pairwise and their directions are coplanar.
    AxesMeetCoplanar,
    /// A maximal minor of `Jw` holding all three wrist columns: it is this minor of `J11`
    /// (an index into [`Wrist::minors`]) times `det(J22)`, and that minor is identically zero.
    ArmMinorTimesWrist(usize),
    /// The columns are linearly dependent; no simpler cause was found.
    DependentColumns,
}

/// The wrist-centre analysis of an arm whose last three axes meet in one point.
#[derive(Debug, Clone)]
pub struct Wrist {
    /// The frame whose origin is the wrist centre: 0 = the chain's start (after the base
    /// transform), `i` = after D-H row `i` for a table ([`analyse`]), after joint `i`'s
    /// motion for a general chain ([`analyse_chain`]).
    pub centre_frame: usize,
    /// The frame the blocks are expressed in (the one that makes them simplest).
    pub frame: usize,
    /// `J11`: linear velocity of the wrist centre for joints `1..N-3`, columns, frame `frame`.
    pub j11: Vec<[Poly; 3]>,
    /// `J21`: the axes of joints `1..N-3`.
    pub j21: Vec<[Poly; 3]>,
    /// `J22`: the axes of the three wrist joints (the upper-right block `J12` is zero).
    pub j22: [[Poly; 3]; 3],
    /// The 3x3 minors of `J11` (for N = 7: columns {1,2,3}, {1,2,4}, {1,3,4}, {2,3,4}).
    pub minors: Vec<Minor>,
    /// `det(J22)`, the wrist factor.
    pub det_j22: Factored,
    /// The maximal (6x6) minors of `Jw`: `det(Jw Jw^T) = sum of their squares`, and
    /// `det(J J^T) = det(Jw Jw^T)` since `Je = [[I, U], [0, I]] Jw` is a unimodular change.
    pub full_minors: Vec<Minor>,
}

impl Wrist {
    /// Whether every minor of `J11` is identically zero: the wrist centre cannot move in
    /// three directions in any configuration.
    pub fn position_structurally_singular(&self) -> bool {
        self.minors.iter().all(|m| m.value.constant.is_zero())
    }

    /// Whether every maximal minor of `Jw` is identically zero: the end Jacobian is
    /// rank-deficient in every configuration (a degenerate table, e.g. all lengths zero).
    pub fn structurally_singular(&self) -> bool {
        self.full_minors.iter().all(|m| m.value.constant.is_zero())
    }
}

/// Everything the singularity analysis derives for one table.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub(crate) symbols: Symbols,
    /// The distinct factors of every determinant below.
    pub factors: Vec<Factor>,
    /// The wrist analysis, for arms with a spherical wrist.
    pub wrist: Option<Wrist>,
    /// The conditions under which the end Jacobian loses rank, with their classes.
    pub conditions: Vec<Condition>,
    /// The conditions under which `J11` loses rank (position singularities).
    pub position_conditions: Vec<Vec<usize>>,
}

impl Analysis {
    /// The value of a symbolic constant (a length or a fixed twist's sine/cosine).
    pub fn constant_value(&self, v: VarId) -> Option<f64> {
        self.symbols.constant_value(v)
    }

    /// The variables' names, for printing polynomials.
    pub fn vars(&self) -> &crate::poly::VarSet {
        &self.symbols.vars
    }

    /// A factored value as readable text, e.g. `-d3*d5*s4*(d4*s3 + c3*d5*s4)`.
    pub fn factored_text(&self, f: &Factored) -> String {
        conditions::factored_text(self, f)
    }
}

/// Analyses `table`, with the D-H literature's names for its constants (`alpha2`, `d3`) and
/// its frames (frame `i` after row `i`). An `Err` means the exact arithmetic overflowed;
/// callers then go without symbolic predicates.
pub fn analyse(table: &DhTable) -> PolyResult<Analysis> {
    let (chain, tags) = lower_dh(table);
    analyse_with(&chain, chain::Naming::Dh(&tags))
}

/// Analyses a general joint chain (a URDF's, or any chain built directly): its constants are
/// named joint by joint (`x3`, `z3`, `rx3` for joint 3's constant lengths and angles) and its
/// frames are the joints' frames after their motions (frame `k` after joint `k`, 0 the chain's
/// start). The wrist centre is found among the origins of the last frames. An `Err` means the
/// exact arithmetic overflowed.
pub fn analyse_chain(chain: &JointChain) -> PolyResult<Analysis> {
    analyse_with(chain, chain::Naming::General)
}

fn analyse_with(chain: &JointChain, naming: chain::Naming<'_>) -> PolyResult<Analysis> {
    let poly = chain::poly_chain(chain, naming)?;
    let mut factors = Vec::new();
    let wrist = wrist::analyse(&poly, &mut factors)?;
    let symbols = poly.symbols;
    let (conditions, position_conditions) = match &wrist {
        Some(w) => conditions::derive(&symbols, &factors, w),
        None => (Vec::new(), Vec::new()),
    };
    Ok(Analysis {
        symbols,
        factors,
        wrist,
        conditions,
        position_conditions,
    })
}

/// Factors `p` and files its factors into `factors` (deduplicated), returning the indices.
pub(crate) fn file_factors(
    p: &Poly,
    symbols: &Symbols,
    factors: &mut Vec<Factor>,
) -> PolyResult<Factored> {
    let f: Factorization = factor(p, &symbols.vars)?;
    let mut out = Vec::with_capacity(f.factors.len());
    for (poly, mult) in f.factors {
        let idx = match factors.iter().position(|x| x.poly == poly) {
            Some(i) => i,
            None => {
                let joints = poly
                    .variables()
                    .iter()
                    .filter_map(|&v| symbols.joint_of(v))
                    .collect();
                let bound = poly
                    .terms()
                    .map(|(m, c)| {
                        m.exponents()
                            .map(|(v, e)| {
                                symbols
                                    .constant_value(v)
                                    .map_or(1.0, |x| x.abs().powi(e as i32))
                            })
                            .product::<f64>()
                            * c.to_f64().abs()
                    })
                    .sum();
                let text = poly.display(&symbols.vars).to_string();
                factors.push(Factor {
                    poly,
                    text,
                    joints,
                    bound,
                });
                factors.len() - 1
            }
        };
        out.push((idx, mult));
    }
    // An identically zero determinant has constant 0 and no factors: a structural rank loss.
    Ok(Factored {
        constant: f.constant,
        factors: out,
    })
}

#[cfg(test)]
mod tests;
