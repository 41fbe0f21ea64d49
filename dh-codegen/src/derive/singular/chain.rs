//! The chain in exact polynomials: the general joint chain ([`JointChain`]) walked motion by
//! motion into link transforms in `s_i`, `c_i` (of the joint angles) and symbolic constants,
//! and the frames of the chain expressed in any one of its frames.
//!
//! A constant that is not exact (a length other than zero, an angle that is not a multiple of
//! pi/2) becomes a symbol standing for its value, so the factors read like a paper's (`d3`,
//! `a2`, `s_alpha1`). How the symbols are named, in which order they are interned (which is
//! the monomial order, so it decides the normal forms and the printed text), and which frames
//! the analysis numbers is the [`Naming`]: a D-H table keeps the names and frames of the D-H
//! literature (frame `i` after row `i`), any other chain is named joint by joint (frame `k`
//! after joint `k`'s motion).

use crate::joints::{Axis, DhField, DhTag, DhTags, JointChain, Op, OpKind};
use crate::model::{Convention, JointKind, Value};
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

/// The symbols of a chain: the variables, the numeric value of each symbolic constant, and how
/// each joint's value enters its variables.
#[derive(Debug, Clone)]
pub(crate) struct Symbols {
    pub vars: VarSet,
    /// Each symbolic constant (link length, non-exact angle's sine or cosine) with its value.
    pub constants: Vec<(VarId, f64)>,
    /// For each joint, the variable(s) its motion enters through: `[s, c]` of the joint angle
    /// `theta = ±q + offset` (revolute) or `[d]`, `d = ±q + offset` (prismatic).
    pub joint_vars: Vec<Vec<VarId>>,
    /// For each joint, how its value `q` gives that angle or length.
    pub motions: Vec<JointMotion>,
}

/// How a joint's value enters its variables: `±q + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointMotion {
    pub kind: JointKind,
    /// `q` enters negated.
    pub reversed: bool,
    /// Radians or metres.
    pub offset: f64,
}

impl JointMotion {
    /// The joint angle (or length) at `q`.
    pub fn at(&self, q: f64) -> f64 {
        self.sign() * q + self.offset
    }

    /// `d(angle)/dq`: `-1` for a reversed joint.
    pub fn sign(&self) -> f64 {
        if self.reversed { -1.0 } else { 1.0 }
    }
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

/// How the analysis names a chain's symbols and numbers its frames.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Naming<'a> {
    /// A lowered D-H table: `alpha{i}`, `a{i}`, `d{i}`, `theta{i}` (row `i`; modified tables
    /// hold `alpha_{i-1}` and `a_{i-1}` in row `i`), interned row by row (`alpha`, `a`, the
    /// joint variables, then `d` or `theta`); frame `i` is the D-H frame after row `i`.
    Dh(&'a DhTags),
    /// Any chain: joint `k`'s (1-based) constant motions give `x{k}`, `y{k}`, `z{k}` (lengths
    /// along those axes) and `rx{k}`, `ry{k}`, `rz{k}` (angles), interned in chain order;
    /// frame `k` is joint `k`'s frame after its motion.
    General,
}

/// The chain as the analysis sees it: exact link transforms between its frames, and where
/// each joint's axis is read.
#[derive(Debug, Clone)]
pub(crate) struct PolyChain {
    pub symbols: Symbols,
    /// `links[f]`: frame `f` to frame `f + 1` (frame 0: the chain's start, base excluded).
    pub links: Vec<PFrame>,
    /// Per joint, base to tool.
    pub joints: Vec<JointAt>,
}

/// Where a joint's axis is: the column `axis` of a frame, through its origin.
#[derive(Debug, Clone)]
pub(crate) struct JointAt {
    pub kind: JointKind,
    pub axis: usize,
    pub at: AxisAt,
}

/// The frame that holds a joint's axis.
#[derive(Debug, Clone)]
pub(crate) enum AxisAt {
    /// Frame `f` itself (right before or after the motion, which moves neither the axis nor,
    /// turning, the origin; a slide moves the origin along the axis, which stays a point on it).
    Frame(usize),
    /// Frame `f` moved by these constant motions (boxed: a frame is 12 polynomials, and most
    /// joints have none).
    After(usize, Box<PFrame>),
}

impl PolyChain {
    /// The axis of joint `j` in the given frames (from [`frames_in`]): `(direction, a point on
    /// it)`.
    pub fn axis(
        &self,
        frames: &[PFrame],
        j: usize,
        vars: &VarSet,
    ) -> PolyResult<([Poly; 3], [Poly; 3])> {
        let joint = &self.joints[j];
        let moved;
        let f = match &joint.at {
            AxisAt::Frame(f) => &frames[*f],
            AxisAt::After(f, pre) => {
                moved = frames[*f].compose(pre, vars)?;
                &moved
            }
        };
        Ok((f.axis(joint.axis), f.p.clone()))
    }
}

/// One step of the walk: a constant motion (of joint `joint`'s fixed list, 0-based, or of
/// the tool when `joint` is the joint count) or a joint's motion.
#[derive(Debug, Clone, Copy)]
enum Step<'a> {
    Constant {
        op: &'a Op,
        joint: usize,
        tag: Option<DhTag>,
    },
    Motion(usize),
}

/// A symbol a step needs, with its interning key.
struct Need {
    key: (usize, usize, usize),
    step: usize,
    what: Symbol,
}

enum Symbol {
    /// A length, by name, with its value; `slot` is the component of a `Trans`.
    Length {
        name: String,
        value: f64,
        slot: usize,
    },
    /// `(sin, cos)` of a constant angle, by stem.
    Angle { stem: String, value: f64 },
    /// A joint's variables.
    Joint(usize, JointKind),
}

/// The symbols a step's exact form took: per `Trans` component (or the one length), or the
/// pair of an angle or joint.
#[derive(Debug, Clone, Default)]
struct Interned {
    lengths: [Option<VarId>; 3],
    pair: Option<(VarId, VarId)>,
    length_var: Option<VarId>,
}

/// The polynomial chain of `chain`, with its symbols named and its frames numbered by `naming`.
pub(crate) fn poly_chain(chain: &JointChain, naming: Naming<'_>) -> PolyResult<PolyChain> {
    let n = chain.dof();
    let dh = match naming {
        Naming::Dh(tags) => Some(tags),
        Naming::General => None,
    };
    let tag = |joint: usize, i: usize| -> Option<DhTag> {
        let tags = dh?;
        match tags.joints.get(joint) {
            Some(t) => t.get(i).copied(),
            None => tags.tool.get(i).copied().flatten(),
        }
    };
    let mut steps: Vec<Step<'_>> = Vec::new();
    for (k, joint) in chain.joints.iter().enumerate() {
        for (i, op) in joint.fixed.iter().enumerate() {
            steps.push(Step::Constant {
                op,
                joint: k,
                tag: tag(k, i),
            });
        }
        steps.push(Step::Motion(k));
    }
    for (i, op) in chain.tool.iter().enumerate() {
        steps.push(Step::Constant {
            op,
            joint: n,
            tag: tag(n, i),
        });
    }
    // Frames: after each D-H row (its twist, the row's last motion), or after each motion.
    let marked = |step: &Step<'_>| match (dh, step) {
        (Some(t), Step::Constant { tag: Some(tag), .. }) => {
            t.convention == Convention::Standard && tag.field == DhField::Alpha
        }
        (Some(t), Step::Motion(_)) => t.convention == Convention::Modified,
        (None, Step::Motion(_)) => true,
        _ => false,
    };
    let marks: Vec<bool> = steps.iter().map(marked).collect();
    // Nothing past the last frame enters the analysis (the tool's transform does not change
    // the rank).
    let used = marks.iter().rposition(|&m| m).map_or(0, |i| i + 1);
    steps.truncate(used);

    // The symbols each step needs, interned in the naming's order.
    let mut needs: Vec<Need> = Vec::new();
    for (i, step) in steps.iter().enumerate() {
        let key = |rank: usize, slot: usize| match (dh, step) {
            (Some(_), Step::Constant { tag: Some(t), .. }) => (t.row, rank, slot),
            (Some(_), Step::Motion(k)) => (k + 1, 2, 0),
            _ => (i, 0, slot),
        };
        match *step {
            Step::Motion(k) => needs.push(Need {
                key: key(2, 0),
                step: i,
                what: Symbol::Joint(k, chain.joints[k].kind),
            }),
            Step::Constant { op, joint, tag } => {
                let (rank, name) = match (dh, tag, op.kind) {
                    (Some(t), Some(tag), _) => dh_name(t.convention, tag),
                    (_, _, OpKind::Rot(axis, _)) => (0, general_name(true, axis.index(), joint)),
                    (_, _, OpKind::Shift(axis, _)) => (0, general_name(false, axis.index(), joint)),
                    // Named per component below.
                    (_, _, OpKind::Trans(_)) => (0, String::new()),
                };
                match op.kind {
                    OpKind::Rot(_, v) if v.quarter_turns().is_none() => needs.push(Need {
                        key: key(rank, 0),
                        step: i,
                        what: Symbol::Angle {
                            stem: name,
                            value: v.value,
                        },
                    }),
                    OpKind::Shift(_, v) if !v.is_zero() => needs.push(Need {
                        key: key(rank, 0),
                        step: i,
                        what: Symbol::Length {
                            name,
                            value: v.value,
                            slot: 0,
                        },
                    }),
                    OpKind::Trans(t) => {
                        for (slot, v) in t.iter().enumerate() {
                            if !v.is_zero() {
                                needs.push(Need {
                                    key: key(rank, slot),
                                    step: i,
                                    what: Symbol::Length {
                                        name: general_name(false, slot, joint),
                                        value: v.value,
                                        slot,
                                    },
                                });
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    needs.sort_by_key(|need| need.key);

    let mut syms = Symbols {
        vars: VarSet::new(),
        constants: Vec::new(),
        joint_vars: vec![Vec::new(); n],
        motions: chain
            .joints
            .iter()
            .map(|j| JointMotion {
                kind: j.kind,
                reversed: j.reversed,
                offset: j.offset.value,
            })
            .collect(),
    };
    let mut interned: Vec<Interned> = vec![Interned::default(); steps.len()];
    for need in needs {
        let slot = &mut interned[need.step];
        match need.what {
            Symbol::Joint(k, JointKind::Revolute) => {
                // The joint angle theta_k = ±q_k + offset: s_k, c_k are its sine and cosine.
                let (s, c) = syms.vars.sin_cos(k + 1)?;
                syms.joint_vars[k] = vec![s, c];
                slot.pair = Some((s, c));
            }
            Symbol::Joint(k, JointKind::Prismatic) => {
                let d = syms
                    .vars
                    .other(&unique(&syms.vars, &format!("dq{}", k + 1)))?;
                syms.joint_vars[k] = vec![d];
                slot.length_var = Some(d);
            }
            Symbol::Length {
                name,
                value,
                slot: c,
            } => {
                let id = syms.vars.length(&unique(&syms.vars, &name))?;
                syms.constants.push((id, value));
                slot.lengths[c] = Some(id);
            }
            Symbol::Angle { stem, value } => {
                let stem = unique_stem(&syms.vars, &stem);
                let s = syms.vars.other(&format!("s_{stem}"))?;
                let c = syms.vars.other(&format!("c_{stem}"))?;
                let (sv, cv) = value.sin_cos();
                syms.constants.push((s, sv));
                syms.constants.push((c, cv));
                slot.pair = Some((s, c));
            }
        }
    }

    // The links: the steps between consecutive frames, composed.
    let vars = &syms.vars;
    let mut links = Vec::new();
    let mut current = PFrame::identity();
    let mut joints: Vec<JointAt> = Vec::with_capacity(n);
    // Whether a step came after the current link's frame (else `current` is the identity).
    let mut moved = false;
    for (i, step) in steps.iter().enumerate() {
        let elementary = match *step {
            Step::Constant { op, .. } => constant_frame(op, &interned[i])?,
            Step::Motion(k) => {
                let joint = &chain.joints[k];
                let frame = links.len();
                let at = if marks[i] {
                    // A frame right after the motion holds the axis (modified D-H, general).
                    AxisAt::Frame(frame + 1)
                } else if moved {
                    AxisAt::After(frame, Box::new(current.clone()))
                } else {
                    AxisAt::Frame(frame)
                };
                joints.push(JointAt {
                    kind: joint.kind,
                    axis: joint.axis.index(),
                    at,
                });
                motion_frame(joint.kind, joint.axis, &interned[i])
            }
        };
        current = current.compose(&elementary, vars)?;
        moved = true;
        if marks[i] {
            links.push(core::mem::replace(&mut current, PFrame::identity()));
            moved = false;
        }
    }
    Ok(PolyChain {
        symbols: syms,
        links,
        joints,
    })
}

/// The D-H name of a tagged constant and its rank within its row's symbols.
fn dh_name(convention: Convention, tag: DhTag) -> (usize, String) {
    // Row i of a modified table holds alpha_{i-1} and a_{i-1}.
    let prev = match convention {
        Convention::Standard => tag.row,
        Convention::Modified => tag.row - 1,
    };
    match tag.field {
        DhField::Alpha => (0, format!("alpha{prev}")),
        DhField::A => (1, format!("a{prev}")),
        DhField::D => (3, format!("d{}", tag.row)),
        DhField::Theta => (3, format!("theta{}", tag.row)),
    }
}

/// The general name of a constant of joint `joint` (0-based; the joint count for the tool):
/// `{a}{k}` for a length along axis `a` (0, 1, 2: x, y, z), `r{a}{k}` for an angle about it,
/// `k` the joint counted from 1.
fn general_name(angle: bool, axis: usize, joint: usize) -> String {
    let a = ["x", "y", "z"].get(axis).copied().unwrap_or("?");
    let r = if angle { "r" } else { "" };
    format!("{r}{a}{}", joint + 1)
}

/// `name`, or `name_2`, `name_3`, ... when taken: two constants of one joint (a URDF joint's
/// origin and a fixed joint folded into it) are different symbols.
fn unique(vars: &VarSet, name: &str) -> String {
    let mut candidate = name.to_owned();
    let mut k = 2;
    while vars.lookup(&candidate).is_some() {
        candidate = format!("{name}_{k}");
        k += 1;
    }
    candidate
}

/// [`unique`] for the stem of an angle's `s_` and `c_` symbols.
fn unique_stem(vars: &VarSet, stem: &str) -> String {
    let mut candidate = stem.to_owned();
    let mut k = 2;
    while vars.lookup(&format!("s_{candidate}")).is_some() {
        candidate = format!("{stem}_{k}");
        k += 1;
    }
    candidate
}

/// A rotation about a frame axis given its sine and cosine.
fn rotation(axis: Axis, s: Poly, c: Poly) -> PFrame {
    let (o, l) = (Poly::zero(), Poly::one());
    let (ns, s2) = (-&s, s.clone());
    let r = match axis {
        Axis::X => [
            [l.clone(), o.clone(), o.clone()],
            [o.clone(), c.clone(), ns],
            [o, s2, c],
        ],
        Axis::Y => [
            [c.clone(), o.clone(), s2],
            [o.clone(), l.clone(), o.clone()],
            [ns, o, c],
        ],
        Axis::Z => [
            [c.clone(), ns, o.clone()],
            [s2, c, o.clone()],
            [o.clone(), o, l],
        ],
    };
    PFrame {
        r,
        p: [Poly::zero(), Poly::zero(), Poly::zero()],
    }
}

/// A translation.
fn translation(p: [Poly; 3]) -> PFrame {
    PFrame {
        p,
        ..PFrame::identity()
    }
}

/// The exact frame of a constant motion, with the symbols interned for it.
fn constant_frame(op: &Op, interned: &Interned) -> PolyResult<PFrame> {
    let length = |v: &Value, id: Option<VarId>| match id {
        Some(id) if !v.is_zero() => Poly::var(id),
        _ => Poly::zero(),
    };
    Ok(match op.kind {
        OpKind::Rot(axis, v) => {
            let (s, c) = match (v.quarter_turns(), interned.pair) {
                (None, Some((s, c))) => (Poly::var(s), Poly::var(c)),
                _ => {
                    let (s, c) = v.sin_cos();
                    let exact = |x: f64| Poly::constant(Rational::from(x as i64));
                    (exact(s), exact(c))
                }
            };
            rotation(axis, s, c)
        }
        OpKind::Shift(axis, v) => {
            let mut p = [Poly::zero(), Poly::zero(), Poly::zero()];
            p[axis.index()] = length(&v, interned.lengths[0]);
            translation(p)
        }
        OpKind::Trans(t) => translation([
            length(&t[0], interned.lengths[0]),
            length(&t[1], interned.lengths[1]),
            length(&t[2], interned.lengths[2]),
        ]),
    })
}

/// The frame of a joint's motion in its variables.
fn motion_frame(kind: JointKind, axis: Axis, interned: &Interned) -> PFrame {
    match (kind, interned.pair, interned.length_var) {
        (JointKind::Revolute, Some((s, c)), _) => rotation(axis, Poly::var(s), Poly::var(c)),
        (JointKind::Prismatic, _, Some(d)) => {
            let mut p = [Poly::zero(), Poly::zero(), Poly::zero()];
            p[axis.index()] = Poly::var(d);
            translation(p)
        }
        // Every motion had its variables interned above.
        _ => PFrame::identity(),
    }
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
