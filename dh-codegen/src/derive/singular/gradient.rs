//! The analysis's factors as functions of the joint values, with their exact gradients: what an
//! emitted arm's `singularity_report` gets from dual numbers through its predicates, for a table
//! or chain analysed at run time (the CLI's `--table`), where no code is compiled.

use super::{Analysis, JointMotion};
use crate::model::JointKind;
use crate::poly::{Poly, PolyResult, VarId};

/// The factors of an [`Analysis`] and their partial derivatives, ready to evaluate at joint
/// values ([`FactorGradients::eval`]).
#[derive(Debug, Clone)]
pub struct FactorGradients {
    /// How each joint's value enters the variables.
    joints: Vec<JointInput>,
    /// Each symbolic constant with its value.
    constants: Vec<(VarId, f64)>,
    /// How many variables the polynomials index.
    var_count: usize,
    /// Per factor: the factor and, per joint, its partial derivatives by that joint's
    /// variables (`d/ds`, `d/dc` of a revolute joint; `d/dd` of a prismatic one).
    factors: Vec<(Poly, Vec<Vec<Poly>>)>,
}

/// A joint's variables: `[s, c]` of `theta = ±q + offset` (revolute) or `[d]`,
/// `d = ±q + offset` (prismatic).
#[derive(Debug, Clone)]
struct JointInput {
    motion: JointMotion,
    vars: Vec<VarId>,
}

impl Analysis {
    /// The factors of this analysis as functions of the joint values (each joint's sign and
    /// offset as the analysed chain has them), with their gradients. `None` when a variable
    /// has no value; an `Err` when differentiating overflowed the exact arithmetic.
    pub fn factor_gradients(&self) -> PolyResult<Option<FactorGradients>> {
        let symbols = &self.symbols;
        let joints: Vec<JointInput> = symbols
            .motions
            .iter()
            .zip(&symbols.joint_vars)
            .map(|(&motion, vars)| JointInput {
                motion,
                vars: vars.clone(),
            })
            .collect();
        let var_count = symbols.vars.len();
        let covered =
            |v: VarId| symbols.joint_of(v).is_some() || symbols.constant_value(v).is_some();
        if joints.len() != symbols.joint_vars.len()
            || joints.iter().any(|j| {
                j.vars.len()
                    != match j.motion.kind {
                        JointKind::Revolute => 2,
                        JointKind::Prismatic => 1,
                    }
            })
            || self
                .factors
                .iter()
                .any(|f| f.poly.variables().iter().any(|&v| !covered(v)))
        {
            return Ok(None);
        }
        let mut factors = Vec::with_capacity(self.factors.len());
        for f in &self.factors {
            let mut partials = Vec::with_capacity(joints.len());
            for joint in &joints {
                let by_var: PolyResult<Vec<Poly>> =
                    joint.vars.iter().map(|&v| f.poly.derivative(v)).collect();
                partials.push(by_var?);
            }
            factors.push((f.poly.clone(), partials));
        }
        Ok(Some(FactorGradients {
            joints,
            constants: symbols.constants.clone(),
            var_count,
            factors,
        }))
    }
}

impl FactorGradients {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The number of factors.
    pub fn len(&self) -> usize {
        self.factors.len()
    }

    /// Whether there are no factors (an arm without a spherical wrist).
    pub fn is_empty(&self) -> bool {
        self.factors.is_empty()
    }

    /// Writes each factor's value at `q` into `values` and its gradient by the joints into
    /// `gradients` (row `i` = factor `i`, row-major, `dof` columns). `None`, with nothing
    /// written, when `q` or the buffers have the wrong length.
    pub fn eval(&self, q: &[f64], values: &mut [f64], gradients: &mut [f64]) -> Option<()> {
        let n = self.joints.len();
        if q.len() != n || values.len() != self.factors.len() || gradients.len() != n * values.len()
        {
            return None;
        }
        let mut point = vec![f64::NAN; self.var_count];
        for &(v, x) in &self.constants {
            point[v.index()] = x;
        }
        for (joint, &qi) in self.joints.iter().zip(q) {
            match (joint.motion.kind, joint.vars.as_slice()) {
                (JointKind::Revolute, &[s, c]) => {
                    let (sv, cv) = joint.motion.at(qi).sin_cos();
                    point[s.index()] = sv;
                    point[c.index()] = cv;
                }
                (JointKind::Prismatic, &[d]) => point[d.index()] = joint.motion.at(qi),
                _ => return None,
            }
        }
        let at = |p: &Poly| p.eval_with(|v| point[v.index()]);
        for (i, (f, partials)) in self.factors.iter().enumerate() {
            values[i] = at(f);
            for (k, (joint, by_var)) in self.joints.iter().zip(partials).enumerate() {
                // d/dq of f(s, c) with s = sin(theta), c = cos(theta), theta = ±q + offset:
                // ±(f_s c - f_c s).
                let by_angle = match (joint.motion.kind, by_var.as_slice(), joint.vars.as_slice()) {
                    (JointKind::Revolute, [ds, dc], &[s, c]) => {
                        at(ds) * point[c.index()] - at(dc) * point[s.index()]
                    }
                    (_, [dd], _) => at(dd),
                    _ => return None,
                };
                gradients[i * n + k] = joint.motion.sign() * by_angle;
            }
        }
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::analyse;
    use crate::parse::parse_text;

    #[test]
    fn gradients_match_central_differences_with_offsets_and_a_prismatic_joint() {
        let text = "arm Offsets {
            convention: modified,
            joints: {
                j1: revolute { alpha: 0, a: 0, d: 0.3, theta: q + 0.4 },
                j2: revolute { alpha: -pi/2, a: 0.1, d: 0, theta: -q - pi/2 },
                j3: prismatic { alpha: pi/2, a: 0.05, d: q + 0.2, theta: 0 },
                j4: revolute { alpha: 0, a: 0, d: 0.25, theta: q },
                j5: revolute { alpha: -pi/2, a: 0, d: 0, theta: q + 1.0 },
                j6: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
            },
        }";
        let table = parse_text(text).expect("table parses");
        let analysis = analyse(&table).expect("analysis");
        let g = analysis
            .factor_gradients()
            .expect("no overflow")
            .expect("every variable has a value");
        assert!(!g.is_empty());
        let (n, f) = (g.dof(), g.len());
        let q = [0.3, -0.7, 0.15, 1.1, 0.4, -0.2];
        let (mut values, mut grad) = (vec![0.0; f], vec![0.0; f * n]);
        g.eval(&q, &mut values, &mut grad).expect("lengths fit");
        let h = 1e-6;
        for k in 0..n {
            let (mut up, mut down) = (q, q);
            up[k] += h;
            down[k] -= h;
            let (mut vu, mut vd, mut scratch) = (vec![0.0; f], vec![0.0; f], vec![0.0; f * n]);
            g.eval(&up, &mut vu, &mut scratch).expect("lengths fit");
            g.eval(&down, &mut vd, &mut scratch).expect("lengths fit");
            for i in 0..f {
                let numeric = (vu[i] - vd[i]) / (2.0 * h);
                assert!(
                    (numeric - grad[i * n + k]).abs() < 1e-7,
                    "factor {i}, joint {k}: {numeric} vs {}",
                    grad[i * n + k]
                );
            }
        }
        assert!(g.eval(&q[..5], &mut values, &mut grad).is_none());
    }
}
