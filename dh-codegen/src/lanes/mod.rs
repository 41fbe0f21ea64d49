//! The lane form: the kinematics over 3-vectors held in 4-lane registers, for the `f64` code of
//! targets with AVX2 and FMA.
//!
//! The scalar form ([`crate::lower`]) computes every component of every frame axis on its
//! own: a joint's rotation is 12 scalar operations. Here a 3-vector (an axis, a point, a lever)
//! is one register `(x, y, z, 0)` and a scalar (a joint's sine, a length) is broadcast to every
//! lane, so the same rotation is 4 register operations (`c u + s v`, `c v - s u`, each a multiply
//! and a fused multiply-add). The chain is walked by the same code as the scalar form
//! (`derive::walk`), only in this [`LaneGraph`] instead of the scalar graph.
//!
//! The Jacobian is not computed column by column. The joints are taken 4 at a time
//! ([`dh_core::lanes::group_start`]); the 4 axes and the 4 levers of a group are transposed, so
//! that a register holds one component of 4 joints (`(z_x of joints 0..3)`), and then the 4 cross
//! products `z_i x (p - o_i)` are 6 register operations in all, and the rows they make are rows of
//! the row-major Jacobian as it is returned: the transposed axes are its angular rows, the
//! cross products its linear rows, each stored as one register. Prismatic joints' lanes are
//! blended in (`v = z`, `w = 0`). The pose leaves through one transpose of the tool frame's axes
//! and its origin.
//!
//! Joint angles are loaded 4 at a time from `q` (the same groups), their sines and cosines
//! computed in one pass of [`generated_kin::trig`]'s 4-lane kernel, and each broadcast to a
//! register by one lane permute where it is used.
//!
//! [`LaneProgram`] is the lowered form (statements, outputs, [`LaneCounts`]); `emit` turns it
//! into calls of `generated_kin::lanes`.
//!
//! [`generated_kin::trig`]: https://docs.rs/generated-kin/latest/generated_kin/trig/index.html

mod lower;
#[cfg(test)]
mod tests;

use crate::derive::{Algebra, walk};
use crate::joints::JointChain;
use crate::model::JointKind;
use dh_core::lanes::{WIDTH, group_count, group_start};
use std::collections::HashMap;

pub use lower::{LaneCounts, LaneExpr, LaneProgram, LaneStmt, lower};

/// The index of a register value in its [`LaneGraph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LaneId(pub u32);

impl LaneId {
    /// The position of the node in [`LaneGraph::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One register value. Operands are always older nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LaneNode {
    /// Constant lanes, by their bits (`-0.0` normalised to `0.0`).
    Const([u64; 4]),
    /// `q[i]` in every lane.
    Splat(u32),
    /// The sines of group `g`'s angles, lane by lane ([`LaneGraph::angle`] says of what).
    Sin(u32),
    /// The cosines of group `g`'s angles.
    Cos(u32),
    /// Lane `l` of `x` in every lane.
    Lane(LaneId, u8),
    /// `-x`.
    Neg(LaneId),
    /// `x + y` (operands sorted).
    Add(LaneId, LaneId),
    /// `x - y`.
    Sub(LaneId, LaneId),
    /// `x * y` (operands sorted).
    Mul(LaneId, LaneId),
    /// Row `r` of the transpose of four registers: `(a_r, b_r, c_r, d_r)`.
    Row(u8, [LaneId; 4]),
    /// Lane `l` from `y` where bit `l` of the mask is set, else from `x`.
    Blend(u8, LaneId, LaneId),
}

impl LaneNode {
    /// The operands, in order.
    pub fn operands(&self) -> Vec<LaneId> {
        match *self {
            LaneNode::Const(_) | LaneNode::Splat(_) | LaneNode::Sin(_) | LaneNode::Cos(_) => vec![],
            LaneNode::Lane(x, _) | LaneNode::Neg(x) => vec![x],
            LaneNode::Add(x, y)
            | LaneNode::Sub(x, y)
            | LaneNode::Mul(x, y)
            | LaneNode::Blend(_, x, y) => vec![x, y],
            LaneNode::Row(_, v) => v.to_vec(),
        }
    }
}

/// What lane `l` of a group's angle register is: `q + offset`, or `offset - q` (`reversed`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LaneAngle {
    /// `offset - q` instead of `q + offset`.
    pub reversed: bool,
    /// The constant added.
    pub offset: f64,
}

/// A hash-consed arena of register values, built through simplifying constructors (as the
/// scalar [`Graph`](crate::sym::Graph) is): constants fold, `0 x` and `1 x` vanish, negations
/// move into sums, where fused multiply-adds absorb them.
#[derive(Debug, Clone, Default)]
pub struct LaneGraph {
    nodes: Vec<LaneNode>,
    memo: HashMap<LaneNode, LaneId>,
    dof: usize,
    /// Per group, what each lane's angle is.
    angles: Vec<[LaneAngle; WIDTH]>,
    /// `-(a - b)` stays a negation (for [`LaneGraph::one_sign_per_difference`]).
    keep_differences: bool,
}

impl LaneGraph {
    /// An empty graph for an arm of `dof` joints.
    pub fn new(dof: usize) -> Self {
        LaneGraph {
            dof,
            angles: vec![[LaneAngle::default(); WIDTH]; group_count(dof)],
            ..Self::default()
        }
    }

    /// All nodes, operands before their users.
    pub fn nodes(&self) -> &[LaneNode] {
        &self.nodes
    }

    /// The node behind an id.
    pub fn node(&self, id: LaneId) -> LaneNode {
        self.nodes[id.index()]
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Lane `lane` of group `group`'s angle register.
    pub fn angle(&self, group: usize, lane: usize) -> LaneAngle {
        self.angles[group][lane]
    }

    /// The constant lanes of `id`, if it is a constant.
    pub fn as_const(&self, id: LaneId) -> Option<[f64; 4]> {
        match self.node(id) {
            LaneNode::Const(bits) => Some(bits.map(f64::from_bits)),
            _ => None,
        }
    }

    /// The value of every lane, if `id` is a constant with all lanes equal.
    fn as_splat(&self, id: LaneId) -> Option<f64> {
        self.as_const(id)
            .filter(|v| v.iter().all(|&x| x == v[0]))
            .map(|v| v[0])
    }

    fn is_zero(&self, id: LaneId) -> bool {
        self.as_splat(id) == Some(0.0)
    }

    fn intern(&mut self, node: LaneNode) -> LaneId {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = LaneId(self.nodes.len() as u32);
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    /// The constant register `v` (finite lanes).
    pub fn constant(&mut self, v: [f64; 4]) -> LaneId {
        debug_assert!(v.iter().all(|x| x.is_finite()), "non-finite constant {v:?}");
        self.intern(LaneNode::Const(
            v.map(|x| if x == 0.0 { 0.0f64 } else { x }.to_bits()),
        ))
    }

    /// `q[joint]` in every lane.
    pub fn splat(&mut self, joint: usize) -> LaneId {
        self.intern(LaneNode::Splat(joint as u32))
    }

    /// Lane `lane` of `x` in every lane.
    pub fn lane(&mut self, x: LaneId, lane: usize) -> LaneId {
        match self.node(x) {
            LaneNode::Const(_) => {
                let v = self.as_const(x).map_or(0.0, |v| v[lane]);
                self.constant([v; 4])
            }
            // Already the same in every lane.
            LaneNode::Lane(..) | LaneNode::Splat(_) => x,
            LaneNode::Neg(y) => {
                let l = self.lane(y, lane);
                self.neg(l)
            }
            _ => self.intern(LaneNode::Lane(x, lane as u8)),
        }
    }

    fn map2(&mut self, x: LaneId, y: LaneId, f: impl Fn(f64, f64) -> f64) -> Option<LaneId> {
        let (a, b) = (self.as_const(x)?, self.as_const(y)?);
        Some(self.constant([0, 1, 2, 3].map(|l| f(a[l], b[l]))))
    }

    /// `-x`.
    pub fn neg(&mut self, x: LaneId) -> LaneId {
        match self.node(x) {
            LaneNode::Const(_) => {
                let v = self.as_const(x).unwrap_or_default().map(|v| -v);
                self.constant(v)
            }
            LaneNode::Neg(y) => y,
            LaneNode::Sub(a, b) if !self.keep_differences => self.sub(b, a),
            _ => self.intern(LaneNode::Neg(x)),
        }
    }

    /// `x + y`.
    pub fn add(&mut self, x: LaneId, y: LaneId) -> LaneId {
        if let Some(c) = self.map2(x, y, |a, b| a + b) {
            return c;
        }
        if self.is_zero(x) {
            return y;
        }
        if self.is_zero(y) {
            return x;
        }
        match (self.node(x), self.node(y)) {
            (LaneNode::Neg(a), LaneNode::Neg(b)) => {
                let s = self.add(a, b);
                self.neg(s)
            }
            (LaneNode::Neg(a), _) => self.sub(y, a),
            (_, LaneNode::Neg(b)) => self.sub(x, b),
            _ => self.intern(LaneNode::Add(x.min(y), x.max(y))),
        }
    }

    /// `x - y`.
    pub fn sub(&mut self, x: LaneId, y: LaneId) -> LaneId {
        if x == y {
            return self.constant([0.0; 4]);
        }
        if let Some(c) = self.map2(x, y, |a, b| a - b) {
            return c;
        }
        if self.is_zero(y) {
            return x;
        }
        if self.is_zero(x) {
            return self.neg(y);
        }
        match (self.node(x), self.node(y)) {
            (_, LaneNode::Neg(b)) => self.add(x, b),
            (LaneNode::Neg(a), _) => {
                let s = self.add(a, y);
                self.neg(s)
            }
            _ => self.intern(LaneNode::Sub(x, y)),
        }
    }

    /// `x * y`.
    pub fn mul(&mut self, x: LaneId, y: LaneId) -> LaneId {
        if let Some(c) = self.map2(x, y, |a, b| a * b) {
            return c;
        }
        // The constant first, so the cases below see `c * e`.
        let (x, y) = if self.as_const(y).is_some() {
            (y, x)
        } else {
            (x, y)
        };
        match self.as_splat(x) {
            Some(0.0) => return self.constant([0.0; 4]),
            Some(1.0) => return y,
            Some(-1.0) => return self.neg(y),
            // Constants positive and the sign a negation, which sums and fused
            // multiply-adds absorb (as the scalar graph keeps them).
            Some(c) if c < 0.0 => {
                let k = self.constant([-c; 4]);
                let p = self.mul(k, y);
                return self.neg(p);
            }
            _ => {}
        }
        match (self.node(x), self.node(y)) {
            (LaneNode::Neg(a), LaneNode::Neg(b)) => self.mul(a, b),
            (LaneNode::Neg(a), _) => {
                let p = self.mul(a, y);
                self.neg(p)
            }
            (_, LaneNode::Neg(b)) => {
                let p = self.mul(x, b);
                self.neg(p)
            }
            // c1 * (c2 * e) = (c1 c2) * e, lane by lane as the scalar graph folds it.
            (LaneNode::Const(_), LaneNode::Mul(a, b)) if self.as_const(a).is_some() => {
                let c = self.map2(x, a, |u, v| u * v).unwrap_or(x);
                self.mul(c, b)
            }
            _ => self.intern(LaneNode::Mul(x.min(y), x.max(y))),
        }
    }

    /// Row `row` of the transpose of `v`: `(v[0][row], .., v[3][row])`.
    pub fn row(&mut self, row: usize, v: [LaneId; 4]) -> LaneId {
        let lanes: Option<Vec<[f64; 4]>> = v.iter().map(|&x| self.as_const(x)).collect();
        if let Some(c) = lanes {
            return self.constant([c[0][row], c[1][row], c[2][row], c[3][row]]);
        }
        // Negated registers (zeros are their own negation) give the negated row, which the
        // row's users absorb, instead of a sign flip per register.
        let negated = v.map(|x| match self.node(x) {
            LaneNode::Neg(y) => Some(y),
            _ if self.is_zero(x) => Some(x),
            _ => None,
        });
        if let [Some(a), Some(b), Some(c), Some(d)] = negated {
            let r = self.row(row, [a, b, c, d]);
            return self.neg(r);
        }
        self.intern(LaneNode::Row(row as u8, v))
    }

    /// Lane `l` from `y` where bit `l` of `mask` is set, else from `x`.
    pub fn blend(&mut self, mask: u8, x: LaneId, y: LaneId) -> LaneId {
        let mask = mask & 0xF;
        if mask == 0 || x == y {
            return x;
        }
        if mask == 0xF {
            return y;
        }
        match self.map2(x, y, |a, _| a) {
            Some(_) => {
                let (a, b) = (
                    self.as_const(x).unwrap_or_default(),
                    self.as_const(y).unwrap_or_default(),
                );
                let v = [0, 1, 2, 3].map(|l| if mask >> l & 1 == 1 { b[l] } else { a[l] });
                self.constant(v)
            }
            None => self.intern(LaneNode::Blend(mask, x, y)),
        }
    }

    /// The part of the graph `outputs` need, each difference in one orientation only (as
    /// [`Graph::one_sign_per_difference`](crate::sym::Graph::one_sign_per_difference)).
    pub fn one_sign_per_difference(&self, outputs: &[LaneId]) -> (LaneGraph, Vec<LaneId>) {
        let n = self.nodes.len();
        let mut live = vec![false; n];
        for &o in outputs {
            live[o.index()] = true;
        }
        for i in (0..n).rev() {
            if live[i] {
                for c in self.nodes[i].operands() {
                    live[c.index()] = true;
                }
            }
        }
        let mut out = LaneGraph {
            dof: self.dof,
            angles: self.angles.clone(),
            keep_differences: true,
            ..LaneGraph::default()
        };
        let mut map: Vec<LaneId> = Vec::with_capacity(n);
        for (i, &node) in self.nodes.iter().enumerate() {
            let m = |x: LaneId| map[x.index()];
            let new = if !live[i] {
                LaneId(0)
            } else {
                match node {
                    LaneNode::Const(bits) => out.constant(bits.map(f64::from_bits)),
                    LaneNode::Splat(j) => out.splat(j as usize),
                    LaneNode::Sin(_) | LaneNode::Cos(_) => out.intern(node),
                    LaneNode::Lane(x, l) => out.lane(m(x), l as usize),
                    LaneNode::Neg(x) => out.neg(m(x)),
                    LaneNode::Add(x, y) => out.add(m(x), m(y)),
                    LaneNode::Sub(x, y) => match self.memo.get(&LaneNode::Sub(y, x)) {
                        Some(&mirror) if live[mirror.index()] && mirror.index() < i => {
                            out.neg(m(mirror))
                        }
                        _ => out.sub(m(x), m(y)),
                    },
                    LaneNode::Mul(x, y) => out.mul(m(x), m(y)),
                    LaneNode::Row(r, v) => out.row(r as usize, v.map(m)),
                    LaneNode::Blend(mask, x, y) => out.blend(mask, m(x), m(y)),
                }
            };
            map.push(new);
        }
        let outputs = outputs.iter().map(|o| map[o.index()]).collect();
        (out, outputs)
    }

    /// The group and lane that hold joint `joint`'s angle: the first group it is in.
    pub fn group_of(&self, joint: usize) -> (usize, usize) {
        let g = (0..group_count(self.dof))
            .find(|&g| joint < group_start(g, self.dof) + WIDTH)
            .unwrap_or(0);
        (g, joint - group_start(g, self.dof))
    }
}

impl Algebra for LaneGraph {
    type S = LaneId;
    type V = LaneId;

    fn scalar(&mut self, v: f64) -> LaneId {
        self.constant([v; 4])
    }
    fn vector(&mut self, v: [f64; 3]) -> LaneId {
        self.constant([v[0], v[1], v[2], 0.0])
    }
    fn input(&mut self, joint: usize) -> LaneId {
        self.splat(joint)
    }
    fn neg(&mut self, x: LaneId) -> LaneId {
        LaneGraph::neg(self, x)
    }
    fn add(&mut self, x: LaneId, y: LaneId) -> LaneId {
        LaneGraph::add(self, x, y)
    }
    fn sub(&mut self, x: LaneId, y: LaneId) -> LaneId {
        LaneGraph::sub(self, x, y)
    }
    fn vadd(&mut self, u: LaneId, v: LaneId) -> LaneId {
        LaneGraph::add(self, u, v)
    }
    fn vneg(&mut self, v: LaneId) -> LaneId {
        LaneGraph::neg(self, v)
    }
    fn scale(&mut self, s: LaneId, v: LaneId) -> LaneId {
        self.mul(s, v)
    }
    fn rotate(&mut self, s: LaneId, c: LaneId, u: LaneId, v: LaneId) -> (LaneId, LaneId) {
        let (cu, sv) = (self.mul(c, u), self.mul(s, v));
        let nu = LaneGraph::add(self, cu, sv);
        let (cv, su) = (self.mul(c, v), self.mul(s, u));
        (nu, LaneGraph::sub(self, cv, su))
    }
    fn combine(&mut self, t: [LaneId; 3], e: [LaneId; 3]) -> LaneId {
        // Summed in the scalar form's order (`Graph::dot`), so both round alike.
        let mut acc = self.constant([0.0; 4]);
        for k in 0..3 {
            let p = self.mul(t[k], e[k]);
            acc = LaneGraph::add(self, acc, p);
        }
        acc
    }
    fn is_zero(&self, v: LaneId) -> bool {
        LaneGraph::is_zero(self, v)
    }
    fn sin_cos(&mut self, joint: usize, affine: Option<(bool, f64)>) -> (LaneId, LaneId) {
        let (g, l) = self.group_of(joint);
        if let Some((reversed, offset)) = affine {
            self.angles[g][l] = LaneAngle { reversed, offset };
        }
        let (s, c) = (
            self.intern(LaneNode::Sin(g as u32)),
            self.intern(LaneNode::Cos(g as u32)),
        );
        (self.lane(s, l), self.lane(c, l))
    }
}

/// The lane form of one chain, derived once: its graph and the values `fk` and `jacobian`
/// return.
#[derive(Debug, Clone)]
pub struct LaneDerived {
    /// The register values.
    pub graph: LaneGraph,
    /// `fk`: the tool frame's axes `x, y, z` and its origin, each `(x, y, z, 0)`.
    pub pose: [LaneId; 4],
    /// `jacobian`: per group, the six rows `v_x v_y v_z w_x w_y w_z` of its 4 joints.
    pub jacobian: Vec<[LaneId; 6]>,
}

impl LaneDerived {
    /// The registers `fk` returns.
    pub fn fk_outputs(&self) -> Vec<LaneId> {
        self.pose.to_vec()
    }

    /// The registers `jacobian` returns, row by row: rows `0..6`, each with its groups in order.
    pub fn jacobian_outputs(&self) -> Vec<LaneId> {
        (0..6)
            .flat_map(|r| self.jacobian.iter().map(move |g| g[r]))
            .collect()
    }
}

/// Derives the lane form of `chain`.
pub fn derive(chain: &JointChain) -> LaneDerived {
    let dof = chain.dof();
    let mut g = LaneGraph::new(dof);
    let w = walk(&mut g, chain);
    let [x, y, z] = w.tool;
    let p = LaneGraph::add(&mut g, w.origin, w.suffix[0]);
    let zero = g.constant([0.0; 4]);
    let mut jacobian = Vec::with_capacity(group_count(dof));
    for group in 0..group_count(dof) {
        let start = group_start(group, dof);
        let joints: [Option<usize>; 4] = [0, 1, 2, 3].map(|l| Some(start + l).filter(|&j| j < dof));
        let revolute =
            |j: Option<usize>| j.is_some_and(|j| chain.joints[j].kind == JointKind::Revolute);
        let axes = joints.map(|j| j.map_or(zero, |j| w.axes[j]));
        let levers = joints.map(|j| {
            j.filter(|&j| revolute(Some(j)))
                .map_or(zero, |j| w.suffix[w.marks[j]])
        });
        let zr: [LaneId; 3] = [0, 1, 2].map(|r| g.row(r, axes));
        let lr: [LaneId; 3] = [0, 1, 2].map(|r| g.row(r, levers));
        // (z x l)_r = z_{r+1} l_{r+2} - z_{r+2} l_{r+1}, as the scalar form's cross product.
        let v: [LaneId; 3] = [0, 1, 2].map(|r| {
            let (i, k) = ((r + 1) % 3, (r + 2) % 3);
            let a = g.mul(zr[i], lr[k]);
            let b = g.mul(zr[k], lr[i]);
            LaneGraph::sub(&mut g, a, b)
        });
        // Prismatic lanes: linear part z, angular part 0.
        let prismatic = (0..4).fold(0u8, |m, l| {
            let slides = joints[l].is_some() && !revolute(joints[l]);
            m | (u8::from(slides) << l)
        });
        let v = [0, 1, 2].map(|r| g.blend(prismatic, v[r], zr[r]));
        let wr = [0, 1, 2].map(|r| g.blend(prismatic, zr[r], zero));
        jacobian.push([v[0], v[1], v[2], wr[0], wr[1], wr[2]]);
    }
    LaneDerived {
        graph: g,
        pose: [x, y, z, p],
        jacobian,
    }
}

/// The three lane programs of an arm, derived from one walk of its chain.
#[derive(Debug, Clone)]
pub struct ArmLanes {
    /// `fk`: the pose.
    pub fk: LaneProgram,
    /// `jacobian`: `6 * groups` rows.
    pub jacobian: LaneProgram,
    /// `fk_jacobian`: the pose's 4 registers, then the Jacobian's rows.
    pub fk_jacobian: LaneProgram,
}

impl ArmLanes {
    /// Derives and lowers the lane form of `chain`.
    pub fn new(chain: &JointChain) -> ArmLanes {
        let d = derive(chain);
        let (fk, jac) = (d.fk_outputs(), d.jacobian_outputs());
        let both: Vec<LaneId> = fk.iter().chain(&jac).copied().collect();
        let mut lanes = ArmLanes {
            fk: lower(&d.graph, &fk),
            jacobian: lower(&d.graph, &jac),
            fk_jacobian: lower(&d.graph, &both),
        };
        // The output stage (`generated_kin::lanes::{pose, jacobian}`): the pose's transpose
        // and three rows, one register a row and group of the Jacobian.
        let rows = 6 * group_count(chain.dof()) as u32;
        for (p, pose, jacobian) in [
            (&mut lanes.fk, true, false),
            (&mut lanes.jacobian, false, true),
            (&mut lanes.fk_jacobian, true, true),
        ] {
            if pose {
                p.counts.shuffle += 7;
                p.counts.stores += 3;
            }
            if jacobian {
                p.counts.stores += rows;
            }
        }
        lanes
    }
}
