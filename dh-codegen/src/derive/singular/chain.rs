//! The chain in exact polynomials: link transforms in `s_i`, `c_i` and symbolic lengths, and
//! the frames of the chain expressed in any one of its frames.

use crate::model::{Convention, DhTable, JointKind, Value};
use crate::poly::{Poly, PolyResult, Rational, VarId, VarSet};

/// A rigid transform with polynomial entries.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PFrame {
    pub r: [[Poly; 3]; 3],
    pub p: [Poly; 3],
}

impl PFrame {
    pub fn identity() -> PFrame {
        let (o, l) = (Poly::zero(), Poly::one());
        PFrame {
            r: [
                [l.clone(), o.clone(), o.clone()],
                [o.clone(), l.clone(), o.clone()],
                [o.clone(), o.clone(), l],
            ],
            p: [Poly::zero(), Poly::zero(), Poly::zero()],
        }
    }

    /// `self * other`, trig-reduced.
    pub fn compose(&self, other: &PFrame, vars: &VarSet) -> PolyResult<PFrame> {
        let mut out = PFrame::identity();
        for i in 0..3 {
            for j in 0..3 {
                let mut acc = Poly::zero();
                for k in 0..3 {
                    acc = acc.checked_add(&self.r[i][k].checked_mul(&other.r[k][j])?)?;
                }
                out.r[i][j] = acc.trig_reduce(vars)?;
            }
            let mut acc = self.p[i].clone();
            for k in 0..3 {
                acc = acc.checked_add(&self.r[i][k].checked_mul(&other.p[k])?)?;
            }
            out.p[i] = acc.trig_reduce(vars)?;
        }
        Ok(out)
    }

    /// The inverse `[R^T, -R^T p]`.
    pub fn inverse(&self, vars: &VarSet) -> PolyResult<PFrame> {
        let mut out = PFrame::identity();
        for i in 0..3 {
            for j in 0..3 {
                out.r[i][j] = self.r[j][i].clone();
            }
        }
        for i in 0..3 {
            let mut acc = Poly::zero();
            for k in 0..3 {
                acc = acc.checked_sub(&self.r[k][i].checked_mul(&self.p[k])?)?;
            }
            out.p[i] = acc.trig_reduce(vars)?;
        }
        Ok(out)
    }

    /// Column `c` of the rotation.
    pub fn axis(&self, c: usize) -> [Poly; 3] {
        [
            self.r[0][c].clone(),
            self.r[1][c].clone(),
            self.r[2][c].clone(),
        ]
    }
}

/// The symbols of a table: the variables and the numeric value of each symbolic constant.
#[derive(Debug, Clone)]
pub(crate) struct Symbols {
    pub vars: VarSet,
    /// Each symbolic constant (link length, non-exact twist) with its value.
    pub constants: Vec<(VarId, f64)>,
    /// For each joint, the variable(s) its motion enters through.
    pub joint_vars: Vec<Vec<VarId>>,
}

impl Symbols {
    /// The value of a constant symbol, if it is one.
    pub fn constant_value(&self, v: VarId) -> Option<f64> {
        self.constants
            .iter()
            .find(|(c, _)| *c == v)
            .map(|&(_, x)| x)
    }

    /// The joint (0-based) whose motion a variable belongs to, if any.
    pub fn joint_of(&self, v: VarId) -> Option<usize> {
        self.joint_vars.iter().position(|vs| vs.contains(&v))
    }
}

/// The link transforms `A_1 .. A_N` of `table` as polynomial frames.
pub(crate) fn links(table: &DhTable) -> PolyResult<(Symbols, Vec<PFrame>)> {
    let mut syms = Symbols {
        vars: VarSet::new(),
        constants: Vec::new(),
        joint_vars: Vec::new(),
    };
    let mut out = Vec::with_capacity(table.dof());
    for (k, joint) in table.joints.iter().enumerate() {
        let i = k + 1;
        // Row i of a modified table holds alpha_{i-1} and a_{i-1}.
        let prev = match table.convention {
            Convention::Standard => i,
            Convention::Modified => i - 1,
        };
        let (sa, ca) = trig_const(&mut syms, joint.alpha, &format!("alpha{prev}"))?;
        let a = length(&mut syms, joint.a, &format!("a{prev}"))?;
        let (st, ct, d) = match joint.kind {
            JointKind::Revolute => {
                // The D-H angle theta_i = q_i + offset: s_i, c_i are its sine and cosine.
                let (s, c) = syms.vars.sin_cos(i)?;
                syms.joint_vars.push(vec![s, c]);
                (
                    Poly::var(s),
                    Poly::var(c),
                    length(&mut syms, joint.d, &format!("d{i}"))?,
                )
            }
            JointKind::Prismatic => {
                let d = syms.vars.other(&format!("dq{i}"))?;
                syms.joint_vars.push(vec![d]);
                let (s, c) = trig_const(&mut syms, joint.theta, &format!("theta{i}"))?;
                (s, c, Poly::var(d))
            }
        };
        let vars = &syms.vars;
        let m = |x: &Poly, y: &Poly| x.checked_mul(y);
        let frame = match table.convention {
            // Rz(theta) Tz(d) Tx(a) Rx(alpha)
            Convention::Standard => PFrame {
                r: [
                    [ct.clone(), -m(&st, &ca)?, m(&st, &sa)?],
                    [st.clone(), m(&ct, &ca)?, -m(&ct, &sa)?],
                    [Poly::zero(), sa.clone(), ca.clone()],
                ],
                p: [m(&a, &ct)?, m(&a, &st)?, d],
            },
            // Rx(alpha) Tx(a) Rz(theta) Tz(d)
            Convention::Modified => PFrame {
                r: [
                    [ct.clone(), -st.clone(), Poly::zero()],
                    [m(&ca, &st)?, m(&ca, &ct)?, -sa.clone()],
                    [m(&sa, &st)?, m(&sa, &ct)?, ca.clone()],
                ],
                p: [a, -m(&sa, &d)?, m(&ca, &d)?],
            },
        };
        let reduce = |f: PFrame| -> PolyResult<PFrame> {
            let mut f = f;
            for row in f.r.iter_mut() {
                for x in row.iter_mut() {
                    *x = x.trig_reduce(vars)?;
                }
            }
            for x in f.p.iter_mut() {
                *x = x.trig_reduce(vars)?;
            }
            Ok(f)
        };
        out.push(reduce(frame)?);
    }
    Ok((syms, out))
}

/// `T_k^-1 T_j` for every `j = 0..=N`: the frames of the chain in frame `k`'s coordinates.
pub(crate) fn frames_in(links: &[PFrame], k: usize, vars: &VarSet) -> PolyResult<Vec<PFrame>> {
    let n = links.len();
    let mut frames = vec![PFrame::identity(); n + 1];
    for j in k + 1..=n {
        frames[j] = frames[j - 1].compose(&links[j - 1], vars)?;
    }
    for j in (0..k).rev() {
        frames[j] = frames[j + 1].compose(&links[j].inverse(vars)?, vars)?;
    }
    Ok(frames)
}

/// A length: exact zero, or a symbol standing for its value.
fn length(syms: &mut Symbols, v: Value, name: &str) -> PolyResult<Poly> {
    if v.is_zero() {
        return Ok(Poly::zero());
    }
    let id = syms.vars.length(name)?;
    syms.constants.push((id, v.value));
    Ok(Poly::var(id))
}

/// `(sin, cos)` of a fixed angle: exact for multiples of pi/2, symbols otherwise.
fn trig_const(syms: &mut Symbols, v: Value, name: &str) -> PolyResult<(Poly, Poly)> {
    if v.quarter_turns().is_some() {
        let (s, c) = v.sin_cos();
        let exact = |x: f64| Poly::constant(Rational::from(x as i64));
        return Ok((exact(s), exact(c)));
    }
    let s = syms.vars.other(&format!("s_{name}"))?;
    let c = syms.vars.other(&format!("c_{name}"))?;
    let (sv, cv) = v.value.sin_cos();
    syms.constants.push((s, sv));
    syms.constants.push((c, cv));
    Ok((Poly::var(s), Poly::var(c)))
}
