//! From the register graph to a scheduled straight-line program, with operation counts: the
//! same scheme as the scalar [`crate::lower`] (a value used twice gets a `let`, a product used
//! once is fused into the sum that uses it), plus the two statements registers need: one
//! sin/cos pass for every angle register, and transposes that define their rows together.

use super::{LaneAngle, LaneGraph, LaneId, LaneNode};
use crate::lower::BinOp;
use dh_core::lanes::{WIDTH, group_count, group_start};
use std::collections::BTreeMap;

/// A register expression (shared values are already temporaries).
#[derive(Debug, Clone, PartialEq)]
pub enum LaneExpr {
    /// A named temporary, by its index in [`LaneProgram::names`].
    Var(usize),
    /// Constant lanes.
    Const([f64; 4]),
    /// Group `g`'s joint variables: lane `l` is `q[group_start(g) + l]` (0 past the last joint).
    Load(usize),
    /// `q[i]` in every lane.
    Splat(usize),
    /// Lane `l` of the operand in every lane.
    Lane(Box<LaneExpr>, u8),
    /// `-x`.
    Neg(Box<LaneExpr>),
    /// `x op y`.
    Bin(BinOp, Box<LaneExpr>, Box<LaneExpr>),
    /// `a * b + c`, one fused instruction (`a` and `c` may be negations, which the instruction
    /// absorbs).
    MulAdd(Box<LaneExpr>, Box<LaneExpr>, Box<LaneExpr>),
    /// Lane `l` from the second operand where bit `l` of the mask is set.
    Blend(u8, Box<LaneExpr>, Box<LaneExpr>),
}

/// One statement.
#[derive(Debug, Clone, PartialEq)]
pub enum LaneStmt {
    /// `let ([sin..], [cos..]) = sin_cos([args..])`: one pass of the 4-lane sin/cos kernel
    /// over every angle register.
    SinCos {
        /// The sine registers' temporaries (`None`: unused).
        sin: Vec<Option<usize>>,
        /// The cosine registers' temporaries.
        cos: Vec<Option<usize>>,
        /// The angle registers.
        args: Vec<LaneExpr>,
    },
    /// `let names[var] = expr;`
    Let {
        /// The temporary defined.
        var: usize,
        /// Its value.
        expr: LaneExpr,
    },
    /// `let [rows..] = transpose3(inputs..)`: rows 0, 1, 2 of the transpose of 4 registers.
    Transpose {
        /// The rows' temporaries (`None`: unused).
        rows: [Option<usize>; 3],
        /// The registers transposed.
        inputs: [LaneExpr; 4],
    },
}

/// What a lane program costs, in register operations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LaneCounts {
    /// Additions and subtractions.
    pub add: u32,
    /// Multiplications.
    pub mul: u32,
    /// Fused multiply-adds (each also counted in `add` and `mul`).
    pub fma: u32,
    /// Negations (a sign flip of the register).
    pub neg: u32,
    /// Lane permutes, unpacks and blends, transposes included (a transpose of 4 registers
    /// into 3 rows is 7).
    pub shuffle: u32,
    /// Loads of joint variables (4-lane loads and broadcasts).
    pub load: u32,
    /// Registers through the sin/cos kernel.
    pub sin_cos: u32,
    /// Registers written to the result: the pose's three rows (after its transpose, counted
    /// in `shuffle`), the Jacobian's six rows of every group.
    pub stores: u32,
}

impl LaneCounts {
    /// Arithmetic instructions: each fused multiply-add is one.
    pub const fn arithmetic(&self) -> u32 {
        self.add + self.mul + self.neg - self.fma
    }
}

/// A straight-line program over registers.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneProgram {
    /// Number of joints.
    pub dof: usize,
    /// Per group, what its angle register's lanes are.
    pub angles: Vec<[LaneAngle; WIDTH]>,
    /// Names of the temporaries.
    pub names: Vec<String>,
    /// The statements, in dependency order.
    pub stmts: Vec<LaneStmt>,
    /// The outputs, in the order asked for.
    pub outputs: Vec<LaneExpr>,
    /// What it costs (the output stores not included).
    pub counts: LaneCounts,
}

/// Schedules the part of `g` that `outputs` need (each difference in one orientation only:
/// [`LaneGraph::one_sign_per_difference`]).
pub fn lower(g: &LaneGraph, outputs: &[LaneId]) -> LaneProgram {
    let (canonical, outputs) = g.one_sign_per_difference(outputs);
    schedule(&canonical, &outputs)
}

fn schedule(g: &LaneGraph, outputs: &[LaneId]) -> LaneProgram {
    let n = g.nodes().len();
    let mut live = vec![false; n];
    let mut uses = vec![0u32; n];
    for &o in outputs {
        live[o.index()] = true;
        uses[o.index()] += 1;
    }
    for i in (0..n).rev() {
        if live[i] {
            for c in g.nodes()[i].operands() {
                live[c.index()] = true;
                uses[c.index()] += 1;
            }
        }
    }

    let mut counts = LaneCounts::default();
    // The transposes: per set of inputs, which of its rows are live.
    let mut transposes: BTreeMap<[LaneId; 4], [Option<LaneId>; 3]> = BTreeMap::new();
    let mut groups = vec![false; group_count(g.dof())];
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        match *node {
            LaneNode::Sin(k) | LaneNode::Cos(k) => groups[k as usize] = true,
            LaneNode::Row(r, v) => {
                transposes.entry(v).or_default()[r as usize] = Some(LaneId(i as u32));
            }
            _ => {}
        }
    }
    for rows in transposes.values() {
        // Unpacks of the low lanes serve rows 0 and 2, of the high lanes row 1; then one
        // 128-bit permute per row.
        let low = u32::from(rows[0].is_some() || rows[2].is_some());
        let high = u32::from(rows[1].is_some());
        counts.shuffle += 2 * (low + high) + rows.iter().flatten().count() as u32;
    }

    let mut l = Lowering {
        g,
        uses: uses.clone(),
        shared: shared_nodes(g, &live, &uses),
        var_of: vec![None; n],
        names: Vec::new(),
        stmts: Vec::new(),
    };
    let live_groups: Vec<usize> = (0..groups.len()).filter(|&k| groups[k]).collect();
    if !live_groups.is_empty() {
        let (mut sin, mut cos, mut args) = (Vec::new(), Vec::new(), Vec::new());
        for &k in &live_groups {
            let def = |l: &mut Lowering<'_>, node: LaneNode, name: String| {
                let id = g.nodes().iter().position(|m| *m == node)?;
                live[id].then(|| l.define(LaneId(id as u32), name))
            };
            sin.push(def(&mut l, LaneNode::Sin(k as u32), format!("sv{k}")));
            cos.push(def(&mut l, LaneNode::Cos(k as u32), format!("cv{k}")));
            args.push(angle_register(g, k));
        }
        counts.sin_cos = live_groups.len() as u32;
        l.stmts.push(LaneStmt::SinCos { sin, cos, args });
    }
    let mut temps = 0usize;
    let mut transposed = 0usize;
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] || l.var_of[i].is_some() {
            continue;
        }
        let id = LaneId(i as u32);
        match *node {
            LaneNode::Row(_, v) => {
                let rows = transposes.get(&v).copied().unwrap_or_default();
                let names = ["x", "y", "z"];
                let rows = [0, 1, 2].map(|r| {
                    rows[r].map(|row| l.define(row, format!("a{transposed}{}", names[r])))
                });
                transposed += 1;
                let inputs = v.map(|x| l.expr(x));
                l.stmts.push(LaneStmt::Transpose { rows, inputs });
            }
            LaneNode::Const(_) | LaneNode::Sin(_) | LaneNode::Cos(_) => {}
            _ if l.shared[i] => {
                let expr = l.inline(id);
                let name = match *node {
                    LaneNode::Lane(x, lane) => match g.node(x) {
                        LaneNode::Sin(k) => format!("s{}", joint_of(g, k, lane) + 1),
                        LaneNode::Cos(k) => format!("c{}", joint_of(g, k, lane) + 1),
                        _ => {
                            temps += 1;
                            format!("t{temps}")
                        }
                    },
                    LaneNode::Splat(j) => format!("q{}", j + 1),
                    _ => {
                        temps += 1;
                        format!("t{temps}")
                    }
                };
                let var = l.define(id, name);
                l.stmts.push(LaneStmt::Let { var, expr });
            }
            _ => {}
        }
    }
    let outputs: Vec<LaneExpr> = outputs.iter().map(|&o| l.expr(o)).collect();
    for stmt in &l.stmts {
        match stmt {
            LaneStmt::Let { expr, .. } => expr.count(&mut counts),
            LaneStmt::SinCos { args, .. } => args.iter().for_each(|a| a.count(&mut counts)),
            LaneStmt::Transpose { inputs, .. } => inputs.iter().for_each(|a| a.count(&mut counts)),
        }
    }
    outputs.iter().for_each(|e| e.count(&mut counts));
    LaneProgram {
        dof: g.dof(),
        angles: (0..group_count(g.dof()))
            .map(|k| [0, 1, 2, 3].map(|lane| g.angle(k, lane)))
            .collect(),
        names: l.names,
        stmts: l.stmts,
        outputs,
        counts,
    }
}

/// Which live nodes get a temporary: those used twice or more, except products that only
/// fusing sums use (as in the scalar [`crate::lower`]).
fn shared_nodes(g: &LaneGraph, live: &[bool], uses: &[u32]) -> Vec<bool> {
    let n = g.nodes().len();
    let is_mul = |id: LaneId| matches!(g.node(id), LaneNode::Mul(..));
    let mut fusing = vec![0u32; n];
    for (i, node) in g.nodes().iter().enumerate() {
        if let (true, Some(m)) = (live[i], fused_operand(g, *node, uses)) {
            fusing[m.index()] += 1;
        }
    }
    (0..n)
        .map(|i| {
            let fused_everywhere = is_mul(LaneId(i as u32)) && fusing[i] == uses[i];
            live[i] && uses[i] >= 2 && !fused_everywhere
        })
        .collect()
}

/// The operand a sum fuses into a fused multiply-add: a product, the more used of two (as
/// [`crate::lower`] chooses).
fn fused_operand(g: &LaneGraph, node: LaneNode, uses: &[u32]) -> Option<LaneId> {
    let mul = |v: LaneId| matches!(g.node(v), LaneNode::Mul(..));
    match node {
        LaneNode::Add(x, y) | LaneNode::Sub(x, y) => match (mul(x), mul(y)) {
            (true, true) if uses[y.index()] > uses[x.index()] => Some(y),
            (true, _) => Some(x),
            (false, true) => Some(y),
            _ => None,
        },
        _ => None,
    }
}

/// The joint in lane `lane` of group `group`.
fn joint_of(g: &LaneGraph, group: u32, lane: u8) -> usize {
    group_start(group as usize, g.dof()) + lane as usize
}

/// Group `k`'s angles: its joint variables, negated in the lanes of reversed joints, plus the
/// lanes' constant offsets (`offset - q` is formed as `-1 q + offset`, exact as one rounding).
fn angle_register(g: &LaneGraph, k: usize) -> LaneExpr {
    let lanes = [0, 1, 2, 3].map(|lane| g.angle(k, lane));
    let signs = lanes.map(|a| if a.reversed { -1.0 } else { 1.0 });
    let offsets = lanes.map(|a| a.offset);
    let load = LaneExpr::Load(k);
    match (
        signs.iter().all(|&s| s == 1.0),
        offsets.iter().all(|&o| o == 0.0),
    ) {
        (true, true) => load,
        (true, false) => LaneExpr::Bin(
            BinOp::Add,
            Box::new(load),
            Box::new(LaneExpr::Const(offsets)),
        ),
        (false, _) => LaneExpr::MulAdd(
            Box::new(LaneExpr::Const(signs)),
            Box::new(load),
            Box::new(LaneExpr::Const(offsets)),
        ),
    }
}

/// The two factors of a product.
type Factors = (LaneId, LaneId);

struct Lowering<'g> {
    g: &'g LaneGraph,
    /// How many users each node has.
    uses: Vec<u32>,
    shared: Vec<bool>,
    var_of: Vec<Option<usize>>,
    names: Vec<String>,
    stmts: Vec<LaneStmt>,
}

impl Lowering<'_> {
    fn define(&mut self, id: LaneId, name: String) -> usize {
        self.names.push(name);
        let var = self.names.len() - 1;
        self.var_of[id.index()] = Some(var);
        var
    }

    /// The operands of `id` if it is a product that will be inlined, so that its user can
    /// fuse it.
    fn inlined_mul(&self, id: LaneId) -> Option<(LaneId, LaneId)> {
        match self.g.node(id) {
            LaneNode::Mul(p, q)
                if self.var_of[id.index()].is_none() && !self.shared[id.index()] =>
            {
                Some((p, q))
            }
            _ => None,
        }
    }

    /// Which of a sum's operands fuses (at most one), with its factors: [`fused_operand`]'s
    /// choice where that product is inlined, else the other one if it is.
    fn fusion(&self, x: LaneId, y: LaneId) -> (Option<Factors>, Option<Factors>) {
        let (mx, my) = (self.inlined_mul(x), self.inlined_mul(y));
        let prefer_y = match (self.g.node(x), self.g.node(y)) {
            (LaneNode::Mul(..), LaneNode::Mul(..)) => self.uses[y.index()] > self.uses[x.index()],
            _ => false,
        };
        match (mx, my) {
            (Some(_), Some(p)) if prefer_y => (None, Some(p)),
            (Some(p), _) => (Some(p), None),
            (None, p) => (None, p),
        }
    }

    fn expr(&self, id: LaneId) -> LaneExpr {
        match self.var_of[id.index()] {
            Some(v) => LaneExpr::Var(v),
            None => self.inline(id),
        }
    }

    fn inline(&self, id: LaneId) -> LaneExpr {
        let b = |x: LaneId| Box::new(self.expr(x));
        let neg = |e: Box<LaneExpr>| Box::new(LaneExpr::Neg(e));
        match self.g.node(id) {
            LaneNode::Const(bits) => LaneExpr::Const(bits.map(f64::from_bits)),
            LaneNode::Splat(j) => LaneExpr::Splat(j as usize),
            LaneNode::Lane(x, l) => LaneExpr::Lane(b(x), l),
            LaneNode::Neg(x) => negated(self.expr(x)),
            LaneNode::Add(x, y) => match self.fusion(x, y) {
                (Some((p, q)), _) => LaneExpr::MulAdd(b(p), b(q), b(y)),
                (None, Some((p, q))) => LaneExpr::MulAdd(b(p), b(q), b(x)),
                _ => LaneExpr::Bin(BinOp::Add, b(x), b(y)),
            },
            LaneNode::Sub(x, y) => match self.fusion(x, y) {
                (Some((p, q)), _) => LaneExpr::MulAdd(b(p), b(q), neg(b(y))),
                (None, Some((p, q))) => LaneExpr::MulAdd(neg(b(p)), b(q), b(x)),
                _ => LaneExpr::Bin(BinOp::Sub, b(x), b(y)),
            },
            LaneNode::Mul(x, y) => LaneExpr::Bin(BinOp::Mul, b(x), b(y)),
            LaneNode::Blend(m, x, y) => LaneExpr::Blend(m, b(x), b(y)),
            // Sines, cosines and rows always have temporaries (the statements above); an
            // unscheduled one would be a bug of `lower`, read as zero rather than panicked on.
            LaneNode::Sin(_) | LaneNode::Cos(_) | LaneNode::Row(..) => LaneExpr::Const([0.0; 4]),
        }
    }
}

/// `-e`, absorbed where it costs nothing: into a fused multiply-add (`-(a b + c) = (-a) b +
/// (-c)`, one instruction in any of its sign variants), a negation, or a constant factor.
fn negated(e: LaneExpr) -> LaneExpr {
    let flip = |x: Box<LaneExpr>| match *x {
        LaneExpr::Neg(y) => y,
        y => Box::new(LaneExpr::Neg(Box::new(y))),
    };
    match e {
        LaneExpr::Neg(x) => *x,
        LaneExpr::MulAdd(a, b, c) => LaneExpr::MulAdd(flip(a), b, flip(c)),
        LaneExpr::Bin(BinOp::Mul, a, b) => match (*a, *b) {
            (LaneExpr::Const(c), b) => LaneExpr::Bin(
                BinOp::Mul,
                Box::new(LaneExpr::Const(c.map(|v| -v))),
                Box::new(b),
            ),
            (a, LaneExpr::Const(c)) => LaneExpr::Bin(
                BinOp::Mul,
                Box::new(a),
                Box::new(LaneExpr::Const(c.map(|v| -v))),
            ),
            (a, b) => LaneExpr::Neg(Box::new(LaneExpr::Bin(
                BinOp::Mul,
                Box::new(a),
                Box::new(b),
            ))),
        },
        e => LaneExpr::Neg(Box::new(e)),
    }
}

impl LaneExpr {
    /// Adds the operations the expression performs to `counts` (a fused multiply-add is an
    /// add, a multiply and one `fma`; the negations of its factor or addend are part of it).
    fn count(&self, counts: &mut LaneCounts) {
        match self {
            LaneExpr::Var(_) | LaneExpr::Const(_) => {}
            LaneExpr::Load(_) | LaneExpr::Splat(_) => counts.load += 1,
            LaneExpr::Lane(x, _) => {
                counts.shuffle += 1;
                x.count(counts);
            }
            LaneExpr::Neg(x) => {
                counts.neg += 1;
                x.count(counts);
            }
            LaneExpr::Bin(op, x, y) => {
                match op {
                    BinOp::Mul => counts.mul += 1,
                    _ => counts.add += 1,
                }
                x.count(counts);
                y.count(counts);
            }
            LaneExpr::Blend(_, x, y) => {
                counts.shuffle += 1;
                x.count(counts);
                y.count(counts);
            }
            LaneExpr::MulAdd(a, b, c) => {
                counts.add += 1;
                counts.mul += 1;
                counts.fma += 1;
                for e in [a, b, c] {
                    match &**e {
                        LaneExpr::Neg(x) => x.count(counts),
                        e => e.count(counts),
                    }
                }
            }
        }
    }
}

impl LaneProgram {
    /// Evaluates the program lane by lane (an interpreter for tests, with `f64::sin_cos` and
    /// unfused multiply-adds, as [`crate::Program::eval`]): the output registers for `q`.
    pub fn eval(&self, q: &[f64]) -> Vec<[f64; 4]> {
        let mut vars = vec![[f64::NAN; 4]; self.names.len()];
        for stmt in &self.stmts {
            match stmt {
                LaneStmt::Let { var, expr } => vars[*var] = self.eval_expr(expr, &vars, q),
                LaneStmt::SinCos { sin, cos, args } => {
                    for ((s, c), arg) in sin.iter().zip(cos).zip(args) {
                        let x = self.eval_expr(arg, &vars, q);
                        let sc = x.map(f64::sin_cos);
                        if let Some(v) = s {
                            vars[*v] = sc.map(|p| p.0);
                        }
                        if let Some(v) = c {
                            vars[*v] = sc.map(|p| p.1);
                        }
                    }
                }
                LaneStmt::Transpose { rows, inputs } => {
                    let v = inputs.clone().map(|e| self.eval_expr(&e, &vars, q));
                    for (r, row) in rows.iter().enumerate() {
                        if let Some(var) = row {
                            vars[*var] = [v[0][r], v[1][r], v[2][r], v[3][r]];
                        }
                    }
                }
            }
        }
        self.outputs
            .iter()
            .map(|e| self.eval_expr(e, &vars, q))
            .collect()
    }

    fn eval_expr(&self, e: &LaneExpr, vars: &[[f64; 4]], q: &[f64]) -> [f64; 4] {
        let lanes = |f: &dyn Fn(usize) -> f64| [0, 1, 2, 3].map(f);
        let input = |i: usize| q.get(i).copied().unwrap_or(f64::NAN);
        match e {
            LaneExpr::Var(v) => vars[*v],
            LaneExpr::Const(c) => *c,
            LaneExpr::Load(k) => {
                let s = group_start(*k, self.dof);
                lanes(&|l| if s + l < self.dof { input(s + l) } else { 0.0 })
            }
            LaneExpr::Splat(j) => [input(*j); 4],
            LaneExpr::Lane(x, l) => [self.eval_expr(x, vars, q)[*l as usize]; 4],
            LaneExpr::Neg(x) => self.eval_expr(x, vars, q).map(|v| -v),
            LaneExpr::Bin(op, x, y) => {
                let (x, y) = (self.eval_expr(x, vars, q), self.eval_expr(y, vars, q));
                lanes(&|l| match op {
                    BinOp::Add => x[l] + y[l],
                    BinOp::Sub => x[l] - y[l],
                    BinOp::Mul => x[l] * y[l],
                    BinOp::Div => x[l] / y[l],
                })
            }
            LaneExpr::MulAdd(a, b, c) => {
                let (a, b, c) = (
                    self.eval_expr(a, vars, q),
                    self.eval_expr(b, vars, q),
                    self.eval_expr(c, vars, q),
                );
                lanes(&|l| a[l] * b[l] + c[l])
            }
            LaneExpr::Blend(m, x, y) => {
                let (x, y) = (self.eval_expr(x, vars, q), self.eval_expr(y, vars, q));
                lanes(&|l| if m >> l & 1 == 1 { y[l] } else { x[l] })
            }
        }
    }

    /// The outputs of an `fk` program as the pose's 12 numbers (rotation row-major, then the
    /// translation), from the 4 registers of the tool frame's axes and origin.
    pub fn pose_numbers(registers: &[[f64; 4]]) -> Vec<f64> {
        let mut out: Vec<f64> = (0..3)
            .flat_map(|r| (0..3).map(move |c| registers[c][r]))
            .collect();
        out.extend(&registers[3][..3]);
        out
    }

    /// The outputs of a `jacobian` program (rows, each with its groups) as the `6 x dof`
    /// numbers of the row-major Jacobian.
    pub fn jacobian_numbers(dof: usize, registers: &[[f64; 4]]) -> Vec<f64> {
        let groups = group_count(dof);
        let mut out = vec![0.0; 6 * dof];
        for r in 0..6 {
            for k in 0..groups {
                let s = group_start(k, dof);
                for l in 0..WIDTH.min(dof) {
                    out[r * dof + s + l] = registers[r * groups + k][l];
                }
            }
        }
        out
    }
}
