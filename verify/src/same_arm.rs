//! Whether two descriptions of a serial arm (D-H tables or any general chains, through their
//! generic chains) are the same arm: equal joint counts and kinds, and forward kinematics equal up to constant base
//! and tool transforms and a per-joint sign and offset,
//! `fk_against(sign * q + offset) = base * fk_source(q) * tool`. [`compare`] fits the base,
//! the tool and the offsets by damped least squares over sampled configurations, then checks
//! every sample.
//!
//! An offset of the first joint is indistinguishable from a base rotation about (or a
//! translation along) its axis, and one of the last joint from a tool motion, so those two
//! offsets are fixed at 0 and the base and tool take them. Joint signs are read from the angles
//! between consecutive axes where those tell (`cos alpha != 0`), and tried both ways otherwise.

use generated_kin::chain::{matrix_to_pose, pose_to_matrix};
use generated_kin::pose_error::{pose_error, pose_residuals, rotation_exp, rotation_log};
use generated_kin::rng::XorShift;
use generated_kin::{DynChain, JointKind, Pose};
use nalgebra::{DMatrix, DVector, Matrix4, Vector3};

/// The tolerance of [`compare`]: metres and radians, every sample.
pub const SAME_ARM_TOLERANCE: f64 = 1e-9;

/// How joint `i` of the source maps to joint `i` of the other arm: `q' = sign * q + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMap {
    /// `1` or `-1`.
    pub sign: f64,
    /// Radians (prismatic joints: metres).
    pub offset: f64,
}

/// A joint axis in the other arm's base frame: a point on it and its unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// A point on the axis, metres.
    pub point: [f64; 3],
    /// The unit direction (times the joint's sign, for the source).
    pub direction: [f64; 3],
}

/// The first joint whose axes differ after the fit, at the source's zero configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisMismatch {
    /// The joint (0-based).
    pub joint: usize,
    /// The source's axis, moved by the fitted base.
    pub source: Axis,
    /// The other arm's axis, at the mapped configuration.
    pub against: Axis,
}

/// What [`compare`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Whether the two describe the same arm (every sample within [`SAME_ARM_TOLERANCE`]).
    pub same_arm: bool,
    /// The fitted `base` (`None` when the joints do not correspond at all).
    pub base: Option<Pose<f64>>,
    /// The fitted `tool`.
    pub tool: Option<Pose<f64>>,
    /// The largest position error over the samples, metres (NaN without a fit).
    pub max_position_error_m: f64,
    /// The largest orientation error over the samples, radians (NaN without a fit).
    pub max_orientation_error_rad: f64,
    /// Per joint, how it maps (empty without a fit).
    pub joint_map: Vec<JointMap>,
    /// The first joint whose axes differ, when they are not the same arm.
    pub first_different_joint: Option<AxisMismatch>,
    /// Why they cannot be the same arm before any fit (joint counts or kinds differ).
    pub reason: Option<String>,
}

/// Compares `source` with `against` on `samples` configurations (at least 12) drawn from
/// `seed`.
pub fn compare(source: &DynChain, against: &DynChain, samples: usize, seed: u64) -> Comparison {
    let n = source.dof();
    let unfit = |reason: String| Comparison {
        same_arm: false,
        base: None,
        tool: None,
        max_position_error_m: f64::NAN,
        max_orientation_error_rad: f64::NAN,
        joint_map: Vec::new(),
        first_different_joint: None,
        reason: Some(reason),
    };
    if against.dof() != n {
        return unfit(format!("{n} joints against {}", against.dof()));
    }
    let kinds = |c: &DynChain| c.joints().iter().map(|j| j.kind).collect::<Vec<_>>();
    if let Some(j) = (0..n).find(|&j| kinds(source)[j] != kinds(against)[j]) {
        return unfit(format!(
            "joint {} is {:?} in one and {:?} in the other",
            j + 1,
            kinds(source)[j],
            kinds(against)[j]
        ));
    }
    let mut rng = XorShift::new(seed);
    let configs: Vec<Vec<f64>> = (0..samples.max(12))
        .map(|_| {
            (0..n)
                .map(|j| match source.joints()[j].kind {
                    JointKind::Revolute => rng.uniform(-3.0, 3.0),
                    JointKind::Prismatic => rng.uniform(-0.5, 0.5),
                })
                .collect()
        })
        .collect();
    let fitting = &configs[..12];
    // Every sign vector gets its coarse offsets; fewer sign flips first (a table rarely
    // reverses a joint, and a flipped description can fit as well: the PUMA with base and
    // joint 1 turned over), then by the measure blind to base and tool; up to four are fitted
    // in full, until one fits, then up to four more of the rest by that measure alone (two
    // reversed joints come after every single one).
    let mut starts: Vec<(f64, Vec<f64>, Vec<f64>)> = sign_candidates(source, against)
        .into_iter()
        .map(|signs| {
            let (cost, offsets) = coarse_offsets(source, against, &signs, fitting);
            (cost, signs, offsets)
        })
        .collect();
    let flips = |signs: &[f64]| signs.iter().filter(|&&s| s < 0.0).count();
    starts.sort_by(|a, b| {
        (flips(&a.1), a.0)
            .partial_cmp(&(flips(&b.1), b.0))
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    let mut rest = starts.split_off(starts.len().min(4));
    rest.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(core::cmp::Ordering::Equal));
    starts.extend(rest.into_iter().take(4));
    let mut best: Option<Fit> = None;
    for (_, signs, offsets) in starts {
        let fit = Fit::new(source, against, signs, offsets, fitting);
        let done = fit.cost < 1e-24;
        if best.as_ref().is_none_or(|b| fit.cost < b.cost) {
            best = Some(fit);
        }
        if done {
            break;
        }
    }
    let Some(fit) = best else {
        return unfit("no sign assignment to try".to_owned());
    };
    let (mut dp, mut dr) = (0.0f64, 0.0f64);
    for q in &configs {
        let (p, r) = fit.errors(source, against, q);
        // A NaN (a configuration a chain refused) fails the comparison.
        dp = if p.is_nan() { f64::NAN } else { dp.max(p) };
        dr = if r.is_nan() { f64::NAN } else { dr.max(r) };
    }
    let same_arm = dp <= SAME_ARM_TOLERANCE && dr <= SAME_ARM_TOLERANCE;
    Comparison {
        same_arm,
        base: Some(fit.base),
        tool: Some(fit.tool),
        max_position_error_m: dp,
        max_orientation_error_rad: dr,
        joint_map: fit
            .signs
            .iter()
            .zip(&fit.offsets)
            .map(|(&sign, &offset)| JointMap { sign, offset })
            .collect(),
        first_different_joint: if same_arm {
            None
        } else {
            fit.first_mismatch(source, against)
        },
        reason: None,
    }
}

/// The sign vectors to try: consecutive axes at a fixed angle `alpha` with `cos alpha != 0`
/// tell whether the two joints' signs agree; the others, and the first joint's sign, are tried
/// both ways (at most 64 candidates, all-positive first).
fn sign_candidates(source: &DynChain, against: &DynChain) -> Vec<Vec<f64>> {
    let n = source.dof();
    // The directions the joints turn about: a reversed joint (`-q`) turns about `-z`.
    let directions = |c: &DynChain| -> Vec<Vector3<f64>> {
        match c.frames(&vec![0.0; n]) {
            Ok(f) => (0..n)
                .map(|j| {
                    let turn = c.joints().get(j).map_or(1.0, |joint| joint.sign());
                    f.joint_axis(j).map_or(Vector3::zeros(), |(_, d)| d * turn)
                })
                .collect(),
            Err(_) => vec![Vector3::zeros(); n],
        }
    };
    let (a, b) = (directions(source), directions(against));
    // relation[j]: Some(+1/-1) when the signs of joints j and j + 1 must agree/differ.
    let relation: Vec<Option<f64>> = (0..n.saturating_sub(1))
        .map(|j| {
            let (da, db) = (a[j].dot(&a[j + 1]), b[j].dot(&b[j + 1]));
            (da.abs() > 1e-6 && db.abs() > 1e-6).then(|| (da * db).signum())
        })
        .collect();
    let free: Vec<usize> = (0..relation.len())
        .filter(|&j| relation[j].is_none())
        .collect();
    let choices = 1usize << (1 + free.len()).min(6);
    (0..choices)
        .map(|bits| {
            let mut signs = vec![if bits & 1 == 0 { 1.0 } else { -1.0 }; 1];
            for j in 0..relation.len() {
                let flip = match relation[j] {
                    Some(r) => r,
                    None => {
                        let k = free.iter().position(|&f| f == j).unwrap_or(0) + 1;
                        if k < 6 && bits >> k & 1 == 1 {
                            -1.0
                        } else {
                            1.0
                        }
                    }
                };
                signs.push(signs[j] * flip);
            }
            signs
        })
        .collect()
}

/// A fit for one sign vector.
#[derive(Debug, Clone)]
struct Fit {
    signs: Vec<f64>,
    offsets: Vec<f64>,
    base: Pose<f64>,
    tool: Pose<f64>,
    /// The sum of squared residuals over the fitting samples.
    cost: f64,
}

/// The joints whose offsets are fitted: all but the first and the last (the base and tool
/// take theirs).
fn interior(n: usize) -> std::ops::Range<usize> {
    1..n.saturating_sub(1).max(1)
}

impl Fit {
    /// The fit from the coarse `offsets`: the base that makes the zero configurations agree,
    /// then damped Gauss-Newton (Levenberg-Marquardt) on base, tool and offsets together.
    fn new(
        source: &DynChain,
        against: &DynChain,
        signs: Vec<f64>,
        offsets: Vec<f64>,
        configs: &[Vec<f64>],
    ) -> Fit {
        let n = source.dof();
        let mapped = map(&signs, &offsets, &vec![0.0; n]);
        let base = match (against.fk(&mapped), source.fk(&vec![0.0; n])) {
            (Ok(b), Ok(a)) => compose(&b, &inverse(&a)),
            _ => Pose::identity(),
        };
        let mut fit = Fit {
            signs,
            offsets,
            base,
            tool: Pose::identity(),
            cost: f64::INFINITY,
        };
        fit.cost = fit.residuals(source, against, configs).norm_squared();
        fit.refine(source, against, configs);
        fit
    }

    /// The residuals: each sample's pose error (position, rotation vector).
    fn residuals(
        &self,
        source: &DynChain,
        against: &DynChain,
        configs: &[Vec<f64>],
    ) -> DVector<f64> {
        let mut r = DVector::zeros(6 * configs.len());
        for (k, q) in configs.iter().enumerate() {
            let e = match (
                against.fk(&map(&self.signs, &self.offsets, q)),
                source.fk(q),
            ) {
                (Ok(b), Ok(a)) => pose_error(&b, &compose(&compose(&self.base, &a), &self.tool)),
                _ => [f64::NAN; 6],
            };
            for (i, x) in e.into_iter().enumerate() {
                r[6 * k + i] = x;
            }
        }
        r
    }

    /// This fit moved by `z`: base and tool by rotation vectors and translations (12), then the
    /// interior offsets.
    fn moved(&self, z: &DVector<f64>) -> Fit {
        let turn = |p: &Pose<f64>, at: usize, left: bool| {
            let w = [z[at], z[at + 1], z[at + 2]];
            let d = Pose {
                rotation: rotation_exp(&w),
                translation: [z[at + 3], z[at + 4], z[at + 5]],
            };
            if left { compose(&d, p) } else { compose(p, &d) }
        };
        let mut fit = self.clone();
        fit.base = turn(&self.base, 0, true);
        fit.tool = turn(&self.tool, 6, false);
        for (k, j) in interior(self.offsets.len()).enumerate() {
            if let Some(o) = fit.offsets.get_mut(j) {
                *o += z[12 + k];
            }
        }
        fit
    }

    /// Levenberg-Marquardt with forward-difference derivatives (the residuals themselves are
    /// exact, so the fit still converges to them).
    fn refine(&mut self, source: &DynChain, against: &DynChain, configs: &[Vec<f64>]) {
        let m = 12 + interior(self.offsets.len()).len();
        let mut lambda = 1e-3;
        let mut r = self.residuals(source, against, configs);
        let mut stalled = 0;
        for _ in 0..200 {
            if self.cost < 1e-28 || !self.cost.is_finite() || stalled >= 3 {
                return;
            }
            let h = 1e-8;
            let mut jac = DMatrix::zeros(r.len(), m);
            for p in 0..m {
                let mut z = DVector::zeros(m);
                z[p] = h;
                let up = self.moved(&z).residuals(source, against, configs);
                jac.set_column(p, &((up - &r) / h));
            }
            let jtj = jac.transpose() * &jac;
            let g = jac.transpose() * &r;
            let mut improved = false;
            for _ in 0..10 {
                let mut a = jtj.clone();
                for i in 0..m {
                    a[(i, i)] += lambda * (1.0 + jtj[(i, i)]);
                }
                let Some(step) = a.lu().solve(&(-&g)) else {
                    lambda *= 10.0;
                    continue;
                };
                let trial = self.moved(&step);
                let tr = trial.residuals(source, against, configs);
                let cost = tr.norm_squared();
                if cost < self.cost {
                    // Converged to a misfit (another arm): stop when progress stalls.
                    stalled = if cost > self.cost * (1.0 - 1e-9) {
                        stalled + 1
                    } else {
                        0
                    };
                    *self = Fit { cost, ..trial };
                    r = tr;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                return;
            }
        }
    }

    /// `(position m, orientation rad)` errors at `q`.
    fn errors(&self, source: &DynChain, against: &DynChain, q: &[f64]) -> (f64, f64) {
        match (
            against.fk(&map(&self.signs, &self.offsets, q)),
            source.fk(q),
        ) {
            (Ok(b), Ok(a)) => pose_residuals(&b, &compose(&compose(&self.base, &a), &self.tool)),
            _ => (f64::NAN, f64::NAN),
        }
    }

    /// The first joint whose axis lines differ at the source's zero configuration: by more
    /// than 1e-6 (m or rad) and more than a quarter of the largest difference (the fit spreads
    /// a wrong length over every joint a little).
    fn first_mismatch(&self, source: &DynChain, against: &DynChain) -> Option<AxisMismatch> {
        let n = source.dof();
        let zero = vec![0.0; n];
        let (fa, fb) = (
            source.frames(&zero).ok()?,
            against
                .frames(&map(&self.signs, &self.offsets, &zero))
                .ok()?,
        );
        let base = pose_to_matrix(&self.base);
        let (rot, t) = (base.fixed_view::<3, 3>(0, 0), base.fixed_view::<3, 1>(0, 3));
        let axes: Vec<(AxisMismatch, f64)> = (0..n)
            .filter_map(|j| {
                let (pa, da) = fa.joint_axis(j)?;
                let (pb, db) = fb.joint_axis(j)?;
                let (pa, da) = (rot * pa + t, rot * da * self.signs[j]);
                let difference = (da - db).norm().max((pb - pa).cross(&da).norm());
                let mismatch = AxisMismatch {
                    joint: j,
                    source: Axis {
                        point: pa.into(),
                        direction: da.into(),
                    },
                    against: Axis {
                        point: pb.into(),
                        direction: db.into(),
                    },
                };
                Some((mismatch, difference))
            })
            .collect();
        let largest = axes.iter().map(|a| a.1).fold(0.0, f64::max);
        axes.into_iter()
            .find(|a| a.1 > 1e-6 && a.1 > 0.25 * largest)
            .map(|a| a.0)
    }
}

/// Offsets by a coarse search on quarter turns (two sweeps over the interior revolute joints)
/// of [`invariant_cost`]; returns the cost reached with them.
fn coarse_offsets(
    source: &DynChain,
    against: &DynChain,
    signs: &[f64],
    configs: &[Vec<f64>],
) -> (f64, Vec<f64>) {
    let n = source.dof();
    let mut offsets = vec![0.0; n];
    let mut cost = invariant_cost(source, against, signs, &offsets, configs);
    for _sweep in 0..2 {
        for j in interior(n) {
            if source.joints()[j].kind != JointKind::Revolute {
                continue;
            }
            for k in 0..4 {
                let mut trial = offsets.clone();
                trial[j] = k as f64 * core::f64::consts::FRAC_PI_2;
                let c = invariant_cost(source, against, signs, &trial, configs);
                if c < cost {
                    (cost, offsets) = (c, trial);
                }
            }
        }
    }
    (cost, offsets)
}

/// `sign * q + offset`, entry by entry.
fn map(signs: &[f64], offsets: &[f64], q: &[f64]) -> Vec<f64> {
    q.iter()
        .zip(signs.iter().zip(offsets))
        .map(|(x, (s, o))| s * x + o)
        .collect()
}

fn compose(a: &Pose<f64>, b: &Pose<f64>) -> Pose<f64> {
    a.compose(b)
}

fn inverse(p: &Pose<f64>) -> Pose<f64> {
    matrix_to_pose(
        &pose_to_matrix(p)
            .try_inverse()
            .unwrap_or_else(|| Matrix4::from_element(f64::NAN)),
    )
}

/// A measure of how far the two arms' relative motions differ, blind to the base and tool:
/// `against(q_k)^-1 against(q_0)` is `source(q_k)^-1 source(q_0)` conjugated by the tool, so
/// their rotation angles and translations along the rotation axis agree for the same arm.
fn invariant_cost(
    source: &DynChain,
    against: &DynChain,
    signs: &[f64],
    offsets: &[f64],
    configs: &[Vec<f64>],
) -> f64 {
    let relative = |c: &DynChain, q0: &[f64], q: &[f64]| -> Option<(f64, f64)> {
        let m = compose(&inverse(&c.fk(q).ok()?), &c.fk(q0).ok()?);
        let w = rotation_log(&m.rotation);
        let theta = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let p = m.translation;
        let along = if theta > 1e-9 {
            ((p[0] * w[0] + p[1] * w[1] + p[2] * w[2]) / theta).abs()
        } else {
            (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
        };
        Some((theta, along))
    };
    let Some(q0) = configs.first() else {
        return f64::INFINITY;
    };
    configs[1..]
        .iter()
        .map(|q| {
            let a = relative(source, q0, q);
            let b = relative(against, &map(signs, offsets, q0), &map(signs, offsets, q));
            match (a, b) {
                (Some(a), Some(b)) => (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2),
                _ => f64::INFINITY,
            }
        })
        .sum()
}
