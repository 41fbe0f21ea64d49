//! From the expression DAG to a scheduled straight-line program, with operation counts.
//!
//! A node gets its own `let` when it is used more than once (common-subexpression
//! elimination: hash-consing made every repeated subexpression one node), or when it is a
//! sine or cosine (emitted as one `sin_cos` pair per angle). Every other node is inlined into
//! its single user, so the program reads like hand-written arithmetic; a product that only
//! sums use is inlined into each of them, where it fuses into a multiply-add.
//!
//! The counts are of the operations emitted: a shared value once, a product fused into
//! several sums once for each.
//!
//! [`ArmPrograms::new`] lowers the four functions of one arm (`fk`, `jacobian`, `fk_jacobian`,
//! `singularity`) from one derivation; [`lower`] schedules any set of outputs of a graph.

use crate::derive::Derived;
use crate::derive::predicates::Predicates;
use crate::sym::{ExprId, Graph, Node};
use std::collections::BTreeMap;

// The runtime's own type (`dh-core`), emitted as each arm's `*_OPS`.
#[doc(inline)]
pub use dh_core::OpCounts;

/// A value an expression reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Operand {
    /// A named temporary, by its index in [`Program::names`].
    Var(usize),
    /// Joint variable `q[i]`.
    Input(u32),
    /// A constant.
    Const(f64),
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

/// An expression tree over operands (shared nodes are already temporaries).
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A leaf.
    Operand(Operand),
    /// `-x`.
    Neg(Box<Expr>),
    /// `x op y`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `sqrt(x)`.
    Sqrt(Box<Expr>),
    /// `a * b + c`, emitted as `mul_add` (one rounding where the target has FMA).
    MulAdd(Box<Expr>, Box<Expr>, Box<Expr>),
}

/// One statement of the program.
#[derive(Debug, Clone, PartialEq)]
pub enum Stmt {
    /// `let names[var] = expr;`
    Let {
        /// The temporary defined.
        var: usize,
        /// Its value.
        expr: Expr,
    },
    /// `let ([names[sin[0]], ..], [names[cos[0]], ..]) = sin_cos_array([args[0], ..]);`:
    /// the sines and cosines of several angles at once (one angle: a plain `sin_cos`). Either
    /// of a pair may be unused (`None`).
    SinCos {
        /// The sines' temporaries.
        sin: Vec<Option<usize>>,
        /// The cosines' temporaries.
        cos: Vec<Option<usize>>,
        /// The angles.
        args: Vec<Expr>,
    },
}

/// A straight-line program computing `outputs` from the inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Names of the temporaries: `s3`/`c3` for sine and cosine of joint 3's angle, `tK` else.
    pub names: Vec<String>,
    /// The statements, in dependency order.
    pub stmts: Vec<Stmt>,
    /// The outputs, in the order asked for.
    pub outputs: Vec<Expr>,
    /// What it costs.
    pub counts: OpCounts,
}

/// The four programs of an arm.
#[derive(Debug, Clone)]
pub struct ArmPrograms {
    /// `fk`: 12 outputs, the rotation row-major then the translation.
    pub fk: Program,
    /// `jacobian`: `6 * dof` outputs, row-major.
    pub jacobian: Program,
    /// `fk_jacobian`: the outputs of `fk` followed by those of `jacobian`, sharing work.
    pub fk_jacobian: Program,
    /// `singularity`: the factors, the minors of `J11`, `det(J22)` and `det(J J^T)`.
    pub singularity: Program,
    /// How many factors and minors `singularity` returns.
    pub factor_count: usize,
    /// How many minors of `J11` `singularity` returns.
    pub minor_count: usize,
}

/// The operation counts of an arm's four programs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ArmCounts {
    /// Of `fk`.
    pub fk: OpCounts,
    /// Of `jacobian`.
    pub jacobian: OpCounts,
    /// Of `fk_jacobian`.
    pub fk_jacobian: OpCounts,
    /// Of `singularity`.
    pub singularity: OpCounts,
}

impl ArmPrograms {
    /// Lowers the functions of `derived` and the `predicates` built in its graph.
    pub fn new(derived: &Derived, predicates: &Predicates) -> ArmPrograms {
        let (fk_out, jac_out) = (derived.fk_outputs(), derived.jacobian_outputs());
        let both: Vec<_> = fk_out.iter().chain(&jac_out).copied().collect();
        ArmPrograms {
            fk: lower(&derived.graph, &fk_out),
            jacobian: lower(&derived.graph, &jac_out),
            fk_jacobian: lower(&derived.graph, &both),
            singularity: lower(&derived.graph, &predicates.outputs()),
            factor_count: predicates.factors.len(),
            minor_count: predicates.minors.len(),
        }
    }

    /// What each of the four programs costs.
    pub fn counts(&self) -> ArmCounts {
        ArmCounts {
            fk: self.fk.counts,
            jacobian: self.jacobian.counts,
            fk_jacobian: self.fk_jacobian.counts,
            singularity: self.singularity.counts,
        }
    }
}

/// Schedules the part of `g` that `outputs` need (each difference in one orientation only:
/// [`Graph::one_sign_per_difference`]).
pub fn lower(g: &Graph, outputs: &[ExprId]) -> Program {
    let (canonical, outputs) = g.one_sign_per_difference(outputs);
    schedule(&canonical, &outputs)
}

fn schedule(g: &Graph, outputs: &[ExprId]) -> Program {
    let n = g.len();
    // Reachability and use counts, walking parents before children (reverse index order).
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

    let mut counts = OpCounts::default();
    let mut angles: BTreeMap<ExprId, (Option<ExprId>, Option<ExprId>)> = BTreeMap::new();
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        match *node {
            Node::Sin(a) => angles.entry(a).or_default().0 = Some(ExprId(i as u32)),
            Node::Cos(a) => angles.entry(a).or_default().1 = Some(ExprId(i as u32)),
            _ => {}
        }
    }
    counts.sin_cos = angles.len() as u32;

    let shared = shared_nodes(g, &live, &uses);
    let mut lowering = Lowering {
        g,
        uses: uses.clone(),
        shared,
        var_of: vec![None; n],
        names: Vec::new(),
        stmts: Vec::new(),
    };
    let mut temps = 0usize;
    let mut emitted = std::collections::BTreeSet::new();
    // Angles that depend on the inputs alone (a joint variable plus a constant, as D-H angles
    // are) are computed together at the top, in one batched call.
    let batch: Vec<ExprId> = angles
        .keys()
        .copied()
        .filter(|&a| angle_suffix(g, a).is_some())
        .collect();
    if !batch.is_empty() {
        let mut stmt = (Vec::new(), Vec::new(), Vec::new());
        for &a in &batch {
            emitted.insert(a);
            let (sin, cos) = angles.get(&a).copied().unwrap_or_default();
            let suffix = angle_suffix(g, a).unwrap_or_default();
            stmt.0
                .push(sin.map(|s| lowering.define(s, format!("s{suffix}"))));
            stmt.1
                .push(cos.map(|c| lowering.define(c, format!("c{suffix}"))));
            stmt.2.push(lowering.expr(a));
        }
        lowering.stmts.push(Stmt::SinCos {
            sin: stmt.0,
            cos: stmt.1,
            args: stmt.2,
        });
    }
    for (i, node) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        match *node {
            Node::Sin(a) | Node::Cos(a) => {
                // One pair per angle, emitted where the first of the two is needed.
                if !emitted.insert(a) {
                    continue;
                }
                let (sin, cos) = angles.get(&a).copied().unwrap_or_default();
                temps += 1;
                let suffix = format!("a{temps}");
                let sin = sin.map(|s| lowering.define(s, format!("s{suffix}")));
                let cos = cos.map(|c| lowering.define(c, format!("c{suffix}")));
                let arg = lowering.expr(a);
                lowering.stmts.push(Stmt::SinCos {
                    sin: vec![sin],
                    cos: vec![cos],
                    args: vec![arg],
                });
            }
            Node::Const(_) | Node::Input(_) => {}
            _ if lowering.shared[i] => {
                let expr = lowering.inline(ExprId(i as u32));
                temps += 1;
                let var = lowering.define(ExprId(i as u32), format!("t{temps}"));
                lowering.stmts.push(Stmt::Let { var, expr });
            }
            _ => {}
        }
    }
    let outputs: Vec<Expr> = outputs.iter().map(|&o| lowering.expr(o)).collect();
    for stmt in &lowering.stmts {
        match stmt {
            Stmt::Let { expr, .. } => expr.count(&mut counts),
            Stmt::SinCos { args, .. } => args.iter().for_each(|a| a.count(&mut counts)),
        }
    }
    outputs.iter().for_each(|e| e.count(&mut counts));
    Program {
        names: lowering.names,
        stmts: lowering.stmts,
        outputs,
        counts,
    }
}

/// Which live nodes get a temporary: those used twice or more, except products whose every
/// use is a sum that fuses it (each sum then computes the product inside its own fused
/// multiply-add: as many instructions as one product and a plain add per sum, and shorter
/// dependency chains).
fn shared_nodes(g: &Graph, live: &[bool], uses: &[u32]) -> Vec<bool> {
    let n = g.len();
    let mut fusing = vec![0u32; n];
    for (i, node) in g.nodes().iter().enumerate() {
        if let (true, Some(m)) = (live[i], fused_operand(g, *node, uses)) {
            fusing[m.index()] += 1;
        }
    }
    (0..n)
        .map(|i| {
            let fused_everywhere = matches!(g.nodes()[i], Node::Mul(..)) && fusing[i] == uses[i];
            live[i] && uses[i] >= 2 && !fused_everywhere
        })
        .collect()
}

/// The operand a sum fuses into a multiply-add: a product, the more used of two (a product
/// used once costs a multiply either way; one used by several sums is spared a temporary only
/// if every one of them fuses it).
pub(crate) fn fused_operand(g: &Graph, node: Node, uses: &[u32]) -> Option<ExprId> {
    let mul = |v: ExprId| matches!(g.node(v), Node::Mul(..));
    match node {
        Node::Add(x, y) | Node::Sub(x, y) => match (mul(x), mul(y)) {
            (true, true) if uses[y.index()] > uses[x.index()] => Some(y),
            (true, _) => Some(x),
            (false, true) => Some(y),
            _ => None,
        },
        _ => None,
    }
}

/// `"3"` for the angle of joint 3 (`q[2]`, or `q[2]` plus a constant offset).
fn angle_suffix(g: &Graph, a: ExprId) -> Option<String> {
    let input = |id: ExprId| match g.node(id) {
        Node::Input(i) => Some(i),
        _ => None,
    };
    match g.node(a) {
        Node::Input(i) => Some(format!("{}", i + 1)),
        Node::Add(x, y) => match (input(x), input(y), g.as_const(x), g.as_const(y)) {
            (Some(i), _, _, Some(_)) | (_, Some(i), Some(_), _) => Some(format!("{}", i + 1)),
            _ => None,
        },
        _ => None,
    }
}

/// The two factors of a product.
type Factors = (ExprId, ExprId);

struct Lowering<'g> {
    g: &'g Graph,
    /// How many users each node has.
    uses: Vec<u32>,
    /// Nodes that get a temporary (used twice or more); known before statements are built.
    shared: Vec<bool>,
    var_of: Vec<Option<usize>>,
    names: Vec<String>,
    stmts: Vec<Stmt>,
}

impl Lowering<'_> {
    /// The operands of `id` if it is a product that will be inlined (no temporary of its own),
    /// so its user can fuse it into a `mul_add`.
    fn inlined_mul(&self, id: ExprId) -> Option<(ExprId, ExprId)> {
        match self.g.node(id) {
            Node::Mul(p, q) if self.var_of[id.index()].is_none() && !self.shared[id.index()] => {
                Some((p, q))
            }
            _ => None,
        }
    }

    /// Which of a sum's operands `x`, `y` fuses (at most one, the other `None`), with its
    /// factors: [`fused_operand`]'s choice when that product is inlined, else the other one
    /// if it is an inlined product.
    fn fusion(&self, x: ExprId, y: ExprId) -> (Option<Factors>, Option<Factors>) {
        let (mx, my) = (self.inlined_mul(x), self.inlined_mul(y));
        let prefer_y = match (self.g.node(x), self.g.node(y)) {
            (Node::Mul(..), Node::Mul(..)) => self.uses[y.index()] > self.uses[x.index()],
            _ => false,
        };
        match (mx, my) {
            (Some(_), Some(p)) if prefer_y => (None, Some(p)),
            (Some(p), _) => (Some(p), None),
            (None, p) => (None, p),
        }
    }

    fn define(&mut self, id: ExprId, name: String) -> usize {
        self.names.push(name);
        let var = self.names.len() - 1;
        self.var_of[id.index()] = Some(var);
        var
    }

    /// The expression for `id`: its temporary if it has one, else the node inlined.
    fn expr(&self, id: ExprId) -> Expr {
        match self.var_of[id.index()] {
            Some(v) => Expr::Operand(Operand::Var(v)),
            None => self.inline(id),
        }
    }

    /// The node itself, its operands read through [`Lowering::expr`].
    fn inline(&self, id: ExprId) -> Expr {
        let b = |x: ExprId| Box::new(self.expr(x));
        match self.g.node(id) {
            Node::Const(bits) => Expr::Operand(Operand::Const(f64::from_bits(bits))),
            Node::Input(i) => Expr::Operand(Operand::Input(i)),
            Node::Neg(x) => negated(self.expr(x)),
            Node::Add(x, y) => match self.fusion(x, y) {
                (Some((p, q)), _) => Expr::MulAdd(b(p), b(q), b(y)),
                (None, Some((p, q))) => Expr::MulAdd(b(p), b(q), b(x)),
                _ => Expr::Bin(BinOp::Add, b(x), b(y)),
            },
            Node::Sub(x, y) => match self.fusion(x, y) {
                // x*y - c = mul_add(x, y, -c); c - x*y = mul_add(-x, y, c). The negations
                // are free: FMA instructions come in all four sign variants.
                (Some((p, q)), _) => Expr::MulAdd(b(p), b(q), Box::new(Expr::Neg(b(y)))),
                (None, Some((p, q))) => Expr::MulAdd(Box::new(Expr::Neg(b(p))), b(q), b(x)),
                _ => Expr::Bin(BinOp::Sub, b(x), b(y)),
            },
            Node::Mul(x, y) => Expr::Bin(BinOp::Mul, b(x), b(y)),
            Node::Div(x, y) => Expr::Bin(BinOp::Div, b(x), b(y)),
            Node::Sqrt(x) => Expr::Sqrt(b(x)),
            // Sines and cosines always have temporaries; reaching here means an unscheduled
            // pair, which `lower` never produces. Read it as the angle's temporary anyway.
            Node::Sin(x) | Node::Cos(x) => self.expr(x),
        }
    }
}

/// `-e`, absorbed where it costs nothing: into a multiply-add (`-(a b + c) = (-a) b + (-c)`,
/// one instruction in any of its sign variants), a negation, or a constant factor of a
/// product.
fn negated(e: Expr) -> Expr {
    let flip = |x: Box<Expr>| match *x {
        Expr::Neg(y) => y,
        y => Box::new(Expr::Neg(Box::new(y))),
    };
    match e {
        Expr::Neg(x) => *x,
        Expr::MulAdd(a, b, c) => Expr::MulAdd(flip(a), b, flip(c)),
        Expr::Bin(BinOp::Mul, a, b) => match (*a, *b) {
            (Expr::Operand(Operand::Const(c)), b) => Expr::Bin(
                BinOp::Mul,
                Box::new(Expr::Operand(Operand::Const(-c))),
                Box::new(b),
            ),
            (a, Expr::Operand(Operand::Const(c))) => Expr::Bin(
                BinOp::Mul,
                Box::new(a),
                Box::new(Expr::Operand(Operand::Const(-c))),
            ),
            (a, b) => Expr::Neg(Box::new(Expr::Bin(BinOp::Mul, Box::new(a), Box::new(b)))),
        },
        e => Expr::Neg(Box::new(e)),
    }
}

impl Expr {
    /// How many `mul_add`s the expression holds.
    pub fn fma_count(&self) -> u32 {
        match self {
            Expr::Operand(_) => 0,
            Expr::Neg(x) | Expr::Sqrt(x) => x.fma_count(),
            Expr::Bin(_, x, y) => x.fma_count() + y.fma_count(),
            Expr::MulAdd(a, b, c) => 1 + a.fma_count() + b.fma_count() + c.fma_count(),
        }
    }

    /// Adds the operations the expression performs to `counts` (a `mul_add` is an add, a
    /// multiply and one `fma`; the negations of its factor or addend are part of it).
    fn count(&self, counts: &mut OpCounts) {
        match self {
            Expr::Operand(_) => {}
            Expr::Neg(x) => {
                counts.neg += 1;
                x.count(counts);
            }
            Expr::Sqrt(x) => {
                counts.sqrt += 1;
                x.count(counts);
            }
            Expr::Bin(op, x, y) => {
                match op {
                    BinOp::Add | BinOp::Sub => counts.add += 1,
                    BinOp::Mul => counts.mul += 1,
                    BinOp::Div => counts.div += 1,
                }
                x.count(counts);
                y.count(counts);
            }
            Expr::MulAdd(a, b, c) => {
                counts.add += 1;
                counts.mul += 1;
                counts.fma += 1;
                for e in [a, b, c] {
                    match &**e {
                        Expr::Neg(x) => x.count(counts),
                        e => e.count(counts),
                    }
                }
            }
        }
    }
}

impl Program {
    /// Evaluates the program (an interpreter for tests): the outputs for `inputs`.
    pub fn eval(&self, inputs: &[f64]) -> Vec<f64> {
        let mut vars = vec![f64::NAN; self.names.len()];
        for stmt in &self.stmts {
            match stmt {
                Stmt::Let { var, expr } => vars[*var] = eval_expr(expr, &vars, inputs),
                Stmt::SinCos { sin, cos, args } => {
                    for ((s, c), arg) in sin.iter().zip(cos).zip(args) {
                        let (sv, cv) = eval_expr(arg, &vars, inputs).sin_cos();
                        if let Some(v) = s {
                            vars[*v] = sv;
                        }
                        if let Some(v) = c {
                            vars[*v] = cv;
                        }
                    }
                }
            }
        }
        self.outputs
            .iter()
            .map(|e| eval_expr(e, &vars, inputs))
            .collect()
    }
}

fn eval_expr(e: &Expr, vars: &[f64], inputs: &[f64]) -> f64 {
    match e {
        Expr::Operand(Operand::Var(v)) => vars[*v],
        Expr::Operand(Operand::Input(i)) => inputs.get(*i as usize).copied().unwrap_or(f64::NAN),
        Expr::Operand(Operand::Const(c)) => *c,
        Expr::Neg(x) => -eval_expr(x, vars, inputs),
        Expr::Sqrt(x) => eval_expr(x, vars, inputs).sqrt(),
        // Unfused, as `Scalar::mul_add` is without a hardware FMA.
        Expr::MulAdd(a, b, c) => {
            eval_expr(a, vars, inputs) * eval_expr(b, vars, inputs) + eval_expr(c, vars, inputs)
        }
        Expr::Bin(op, x, y) => {
            let (x, y) = (eval_expr(x, vars, inputs), eval_expr(y, vars, inputs));
            match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                BinOp::Div => x / y,
            }
        }
    }
}
