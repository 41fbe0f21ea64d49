//! Structure detection: exact relations between joint axes, and the arm's IK class.
//!
//! Every test is an exact zero test in [`Exact`](super::Exact) arithmetic: two axes are parallel when
//! `h_i x h_j = 0`, two lines meet when they are not parallel and `(p_j - p_i) . (h_i x h_j) =
//! 0`, a point lies on an axis when `(x - p) x h = 0`. No tolerance anywhere: an arm whose
//! axes miss by 1e-4 m is, here, an arm whose axes do not meet.
//!
//! Relations are computed at `q = 0` and marked `always` when they hold for every value of the
//! joints between the two axes (the only ones an IK plan may use):
//! - consecutive axes: always (turning or sliding joint `i` carries axis `i + 1` rigidly, and
//!   turning about or sliding along axis `i` preserves every relation with axis `i`);
//! - parallel axes `i < j`: when every revolute axis between them is parallel to them too
//!   (necessary as well: turning about one axis keeps another's direction only if parallel);
//! - axes `i < j` meeting at `P`: when every revolute axis between them passes through `P` and
//!   every prismatic one slides parallel to axis `j` (then `P` never moves). This is
//!   sufficient; it misses only the exotic case of axis `i` being a ruling of the hyperboloid
//!   that axis `j` sweeps.

use super::GeometryError;
use super::chain::{JointModel, Motion, Poe, PoeAxis};
use super::exact::QResult;
use super::frame::{Vec3, cross, dot, is_zero3, sub3, to_f64_3};
use crate::joints::JointChain;
use crate::model::DhTable;
use core::fmt;
use dh_core::ik::{Class, PlanShape, Position};

/// How two joint axes lie at `q = 0`.
// Exact points are large (12 rationals); these are built a few dozen times per arm.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// The same line.
    Collinear,
    /// Distinct parallel lines.
    Parallel,
    /// Lines meeting in one point.
    Intersecting {
        /// The point, exact, in the world frame.
        point: Vec3,
    },
    /// Lines that neither meet nor are parallel.
    Skew,
    /// A pair with a prismatic joint: only the directions mean something.
    Directions {
        /// Whether the directions are parallel.
        parallel: bool,
    },
}

/// The relation of axes `i < j` (0-based).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPair {
    /// The first axis.
    pub i: usize,
    /// The second axis.
    pub j: usize,
    /// How they lie at `q = 0`.
    pub relation: Relation,
    /// Whether the directions are perpendicular at `q = 0`.
    pub perpendicular: bool,
    /// Whether the relation holds for every value of the joints between them (the module
    /// doc's rules; always true for consecutive axes).
    pub always: bool,
    /// The distance between the lines at `q = 0`, metres (display only).
    pub distance: f64,
}

/// How the three joints that place the wrist (or shoulder) centre are solved.
// Exact points are large (12 rationals); these are built a few dozen times per arm.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PositionSolve {
    /// The two axes next to the base (or tool) meet: SP3 for the third joint (the centre's
    /// distance from the meeting point), then SP2 for the two.
    TwoIntersecting {
        /// The two joints.
        axes: [usize; 2],
        /// Where they meet.
        point: Vec3,
    },
    /// The second and third axes are parallel: SP4 for the first joint (the centre's height
    /// along them), SP3 for the third, SP1 for the second.
    TwoParallel {
        /// The two parallel joints.
        axes: [usize; 2],
    },
    /// Neither: SP5 for the three joints (a quartic).
    General {
        /// The three joints.
        axes: [usize; 3],
    },
}

/// The closed-form IK class of the (reduced) 6R arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkClass {
    /// The last three axes meet in one point for every configuration (PUMA 560, KUKA KR):
    /// position of the centre by `position`, orientation by SP2 then SP1. Up to 8 solutions.
    SphericalWrist {
        /// The three wrist joints.
        wrist: [usize; 3],
        /// The wrist centre at `q = 0`.
        centre: Vec3,
        /// How the other three joints place the centre.
        position: PositionSolve,
    },
    /// The first three axes meet in one point: the spherical wrist of the reversed chain.
    SphericalShoulder {
        /// The three shoulder joints.
        shoulder: [usize; 3],
        /// The shoulder centre.
        centre: Vec3,
        /// How the last three joints place the centre, seen from the tool.
        position: PositionSolve,
    },
    /// Three consecutive axes parallel for every configuration (the UR family): SP4 for the
    /// joint before them, the two others, then a planar 3R (SP3, SP1, the known sum).
    ThreeParallel {
        /// The three parallel joints.
        parallel: [usize; 3],
        /// The two end axes that meet (UR: 5 and 6), with the point, when they do.
        intersecting: Option<([usize; 2], Vec3)>,
    },
    /// No class found; [`Structure::reason`] says what was looked for.
    None,
}

/// The detected structure of an arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// The arm's name.
    pub arm: String,
    /// The joints' names.
    pub names: Vec<String>,
    /// The exact axes, `None` when the exact model could not be built.
    pub poe: Option<Poe>,
    /// Every pair of axes.
    pub pairs: Vec<AxisPair>,
    /// Consecutive triples whose axes meet in one point for every configuration, with it.
    pub concurrent: Vec<([usize; 3], Vec3)>,
    /// Consecutive triples of axes parallel for every configuration.
    pub parallel: Vec<[usize; 3]>,
    /// The IK class of the arm, or of the 6R left when `free_joint` is fixed.
    pub class: IkClass,
    /// The 7R arm's redundancy parameter (0-based), fixed by the caller.
    pub free_joint: Option<usize>,
    /// For a 7R arm: every joint whose fixing leaves a class, with that class.
    pub free_candidates: Vec<(usize, IkClass)>,
    /// In words: what was found, or what was looked for and not found.
    pub reason: String,
}

impl Structure {
    /// The structure of a D-H table. Never fails: a table without an exact model (an angle
    /// that is not a multiple of pi/12, exact arithmetic overflowing) has class `None` and
    /// the reason.
    pub fn of_table(table: &DhTable) -> Structure {
        Structure::of_chain(&JointChain::from_dh(table))
    }

    /// The structure of a general joint chain, as [`Structure::of_table`] of a table's.
    pub fn of_chain(chain: &JointChain) -> Structure {
        match JointModel::from_chain(chain) {
            Ok(model) => Structure::of_model(&model),
            Err(e) => Structure::inexact(
                &chain.name,
                chain.joints.iter().map(|j| j.name.clone()).collect(),
                &e,
            ),
        }
    }

    /// The structure of a joint model.
    pub fn of_model(model: &JointModel) -> Structure {
        let names: Vec<String> = model.joints.iter().map(|j| j.name.clone()).collect();
        match model
            .poe()
            .and_then(|poe| detect(&model.name, names.clone(), poe))
        {
            Ok(s) => s,
            Err(e) => Structure::inexact(&model.name, names, &e),
        }
    }

    fn inexact(arm: &str, names: Vec<String>, e: &GeometryError) -> Structure {
        Structure {
            arm: arm.to_owned(),
            names,
            poe: None,
            pairs: Vec::new(),
            concurrent: Vec::new(),
            parallel: Vec::new(),
            class: IkClass::None,
            free_joint: None,
            free_candidates: Vec::new(),
            reason: format!("no exact model, so no structure can be decided: {e}"),
        }
    }
}

impl Structure {
    /// The runtime plan that solves this class (`generated_kin::closed_form`), or why none
    /// does: the classes whose joints sit where the plans expect them (joints numbered in the
    /// 6R left after fixing the free joint), directly or in the reversed chain. The quartic
    /// variants (SP5, SP6) have no plan yet.
    pub fn plan_shape(&self) -> Result<PlanShape, String> {
        let n = self.names.len();
        // The 6R's joints in chain order, in the arm's numbering.
        let k: Vec<usize> = (0..n).filter(|&j| Some(j) != self.free_joint).collect();
        let at = |positions: &[usize]| -> Vec<usize> { positions.iter().map(|&i| k[i]).collect() };
        let shape = |class, reversed| PlanShape {
            class,
            reversed,
            free_joint: self.free_joint,
        };
        let position = |p: &PositionSolve, reversed: bool| -> Result<Position, String> {
            let (meet, parallel) = if reversed {
                (at(&[5, 4]), at(&[4, 3]))
            } else {
                (at(&[0, 1]), at(&[1, 2]))
            };
            match p {
                PositionSolve::TwoIntersecting { axes, .. } if axes[..] == meet[..] => {
                    Ok(Position::TwoIntersecting)
                }
                PositionSolve::TwoParallel { axes, .. } if axes[..] == parallel[..] => {
                    Ok(Position::TwoParallel)
                }
                PositionSolve::General { .. } => Err(
                    "the centre's position needs SP5 (a quartic), which has no plan yet".to_owned(),
                ),
                _ => Err("the position joints are not where the plans expect them".to_owned()),
            }
        };
        if k.len() != 6 {
            return Err(self.reason.clone());
        }
        match &self.class {
            IkClass::SphericalWrist {
                wrist, position: p, ..
            } if wrist[..] == at(&[3, 4, 5])[..] => Ok(shape(
                Class::SphericalWrist {
                    position: position(p, false)?,
                },
                false,
            )),
            IkClass::SphericalShoulder {
                shoulder,
                position: p,
                ..
            } if shoulder[..] == at(&[0, 1, 2])[..] => Ok(shape(
                Class::SphericalWrist {
                    position: position(p, true)?,
                },
                true,
            )),
            IkClass::ThreeParallel {
                parallel,
                intersecting: Some((ends, _)),
            } => {
                if parallel[..] == at(&[1, 2, 3])[..] && ends[..] == at(&[4, 5])[..] {
                    Ok(shape(Class::ThreeParallel, false))
                } else if parallel[..] == at(&[2, 3, 4])[..] && ends[..] == at(&[0, 1])[..] {
                    Ok(shape(Class::ThreeParallel, true))
                } else {
                    Err("the parallel axes are not where the plans expect them".to_owned())
                }
            }
            IkClass::ThreeParallel {
                intersecting: None, ..
            } => Err(
                "no end axes meet: the plan would need SP6 (a quartic), which has no plan yet"
                    .to_owned(),
            ),
            IkClass::None => Err(self.reason.clone()),
            _ => Err("the class's joints are not where the plans expect them".to_owned()),
        }
    }
}

/// The exact tests on one arm's axes.
struct Axes<'a> {
    axes: &'a [PoeAxis],
}

impl Axes<'_> {
    fn revolute(&self, i: usize) -> bool {
        self.axes[i].motion == Motion::Revolute
    }

    fn parallel(&self, i: usize, j: usize) -> QResult<bool> {
        Ok(is_zero3(&cross(&self.axes[i].h, &self.axes[j].h)?))
    }

    fn on_line(&self, x: &Vec3, i: usize) -> QResult<bool> {
        let a = &self.axes[i];
        Ok(is_zero3(&cross(&sub3(x, &a.p)?, &a.h)?))
    }

    /// The relation of the two lines at `q = 0`.
    fn relation(&self, i: usize, j: usize) -> QResult<Relation> {
        let (a, b) = (&self.axes[i], &self.axes[j]);
        if !self.revolute(i) || !self.revolute(j) {
            return Ok(Relation::Directions {
                parallel: self.parallel(i, j)?,
            });
        }
        let n = cross(&a.h, &b.h)?;
        let d = sub3(&b.p, &a.p)?;
        if is_zero3(&n) {
            return Ok(if is_zero3(&cross(&d, &a.h)?) {
                Relation::Collinear
            } else {
                Relation::Parallel
            });
        }
        if !dot(&d, &n)?.is_zero() {
            return Ok(Relation::Skew);
        }
        // p_i + t h_i on line j: t = ((p_j - p_i) x h_j) . n / |n|^2.
        let t = dot(&cross(&d, &b.h)?, &n)?.div(&dot(&n, &n)?)?;
        Ok(Relation::Intersecting {
            point: a.point_at(&t)?,
        })
    }

    /// Whether axes `i < j` are parallel for every value of the joints between them.
    fn always_parallel(&self, i: usize, j: usize) -> QResult<bool> {
        if !self.parallel(i, j)? {
            return Ok(false);
        }
        for m in i + 1..j {
            if self.revolute(m) && !self.parallel(m, j)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Why axes `i < j` do not meet at one fixed point for every configuration, or the point.
    fn always_meet(&self, i: usize, j: usize) -> QResult<Result<Vec3, String>> {
        let (lo, hi) = (i.min(j), i.max(j));
        // A relation across other joints is only that of q = 0.
        let at = if hi > lo + 1 { " at q = 0" } else { "" };
        let point = match self.relation(lo, hi)? {
            Relation::Intersecting { point } => point,
            Relation::Directions { .. } => {
                return Ok(Err(format!(
                    "{} is prismatic",
                    axis_name(if self.revolute(lo) { hi } else { lo })
                )));
            }
            Relation::Collinear => {
                return Ok(Err(format!("axes {} and {} coincide{at}", lo + 1, hi + 1)));
            }
            Relation::Parallel => {
                return Ok(Err(format!(
                    "axes {} and {} are parallel{at}",
                    lo + 1,
                    hi + 1
                )));
            }
            Relation::Skew => {
                return Ok(Err(format!(
                    "axes {} and {} do not meet{at} ({} m apart)",
                    lo + 1,
                    hi + 1,
                    num(self.distance(lo, hi)?)
                )));
            }
        };
        for m in lo + 1..hi {
            let keeps = if self.revolute(m) {
                self.on_line(&point, m)?
            } else {
                self.parallel(m, hi)?
            };
            if !keeps {
                return Ok(Err(format!(
                    "axes {} and {} meet at {} at q = 0, but joint {} between them moves that point",
                    lo + 1,
                    hi + 1,
                    point_text(&point),
                    m + 1
                )));
            }
        }
        Ok(Ok(point))
    }

    /// The three axes meeting in one point for every configuration, or why not.
    fn concurrent(&self, k: [usize; 3]) -> QResult<Result<Vec3, String>> {
        let p = match self.always_meet(k[0], k[1])? {
            Ok(p) => p,
            Err(why) => return Ok(Err(why)),
        };
        let q = match self.always_meet(k[1], k[2])? {
            Ok(q) => q,
            Err(why) => return Ok(Err(why)),
        };
        if p != q {
            return Ok(Err(format!(
                "axes {} and {} meet at {}, axes {} and {} at {} ({} m apart)",
                k[0] + 1,
                k[1] + 1,
                point_text(&p),
                k[1] + 1,
                k[2] + 1,
                point_text(&q),
                num(norm(&sub3(&p, &q)?))
            )));
        }
        Ok(Ok(p))
    }

    /// The three axes parallel for every configuration, or why not.
    fn all_parallel(&self, k: [usize; 3]) -> QResult<Result<(), String>> {
        for (a, b) in [(k[0], k[1]), (k[1], k[2])] {
            let (lo, hi) = (a.min(b), a.max(b));
            if !self.always_parallel(lo, hi)? {
                let only = if self.parallel(lo, hi)? {
                    " for every configuration (only at q = 0)"
                } else {
                    ""
                };
                return Ok(Err(format!(
                    "axes {} and {} are not parallel{only}",
                    a + 1,
                    b + 1
                )));
            }
        }
        Ok(Ok(()))
    }

    fn distance(&self, i: usize, j: usize) -> QResult<f64> {
        let (a, b) = (&self.axes[i], &self.axes[j]);
        let d = sub3(&b.p, &a.p)?;
        let n = cross(&a.h, &b.h)?;
        Ok(if is_zero3(&n) {
            norm(&cross(&d, &a.h)?)
        } else {
            dot(&d, &n)?.to_f64().abs() / norm(&n)
        })
    }

    /// How the joints `k` (from the centre's side outwards: `k[0]` next to the base, or to
    /// the tool for a shoulder) place the centre `c`.
    fn position(&self, k: [usize; 3], c: &Vec3) -> QResult<Option<(PositionSolve, u8)>> {
        if let Ok(point) = self.always_meet(k[0], k[1])?
            && !self.on_line(&point, k[2])?
            && !self.on_line(c, k[2])?
        {
            return Ok(Some((
                PositionSolve::TwoIntersecting {
                    axes: [k[0], k[1]],
                    point,
                },
                0,
            )));
        }
        let (lo, hi) = (k[1].min(k[2]), k[1].max(k[2]));
        if self.always_parallel(lo, hi)? && !self.parallel(k[0], k[1])? {
            return Ok(Some((PositionSolve::TwoParallel { axes: [k[1], k[2]] }, 0)));
        }
        // Three axes through one point (a spherical joint) keep the centre's distance from
        // it, three parallel ones keep its height: either way the centre cannot be placed.
        let sorted = {
            let mut s = k;
            s.sort_unstable();
            s
        };
        if self.concurrent(sorted)?.is_ok() || self.all_parallel(sorted)?.is_ok() {
            return Ok(None);
        }
        Ok(Some((PositionSolve::General { axes: k }, 1)))
    }

    /// The best class of the 6R made of joints `k` (in chain order) with its quality (0 best,
    /// subproblems of degree two only; 1 needs a quartic), or why none.
    fn classify(&self, k: [usize; 6]) -> QResult<Result<(IkClass, u8), String>> {
        let mut found: Vec<(IkClass, u8)> = Vec::new();
        let wrist = [k[3], k[4], k[5]];
        let wrist_why = match self.concurrent(wrist)? {
            Ok(centre) => match self.position([k[0], k[1], k[2]], &centre)? {
                Some((position, q)) => {
                    found.push((
                        IkClass::SphericalWrist {
                            wrist,
                            centre,
                            position,
                        },
                        q,
                    ));
                    String::new()
                }
                None => format!(
                    "they meet, but joints {} cannot move the wrist centre in all directions",
                    joints_text(&k[..3])
                ),
            },
            Err(why) => why,
        };
        let shoulder = [k[0], k[1], k[2]];
        let shoulder_why = match self.concurrent(shoulder)? {
            Ok(centre) => match self.position([k[5], k[4], k[3]], &centre)? {
                Some((position, q)) => {
                    found.push((
                        IkClass::SphericalShoulder {
                            shoulder,
                            centre,
                            position,
                        },
                        q,
                    ));
                    String::new()
                }
                None => format!(
                    "they meet, but joints {} cannot move the shoulder centre in all directions",
                    joints_text(&k[3..])
                ),
            },
            Err(why) => why,
        };
        let mut parallel_why = Vec::new();
        for (run, before, after, ends) in [
            ([k[1], k[2], k[3]], k[0], k[4], [k[4], k[5]]),
            ([k[2], k[3], k[4]], k[1], k[5], [k[0], k[1]]),
        ] {
            match self.all_parallel(run)? {
                Ok(()) if self.parallel(before, run[0])? || self.parallel(run[2], after)? => {
                    parallel_why.push(format!(
                        "axes {}, {}, {} are parallel but so is a neighbour",
                        run[0] + 1,
                        run[1] + 1,
                        run[2] + 1
                    ));
                }
                Ok(()) => {
                    let meet = self.always_meet(ends[0], ends[1])?.ok();
                    found.push((
                        IkClass::ThreeParallel {
                            parallel: run,
                            intersecting: meet.map(|p| (ends, p)),
                        },
                        u8::from(meet.is_none()),
                    ));
                }
                Err(why) => parallel_why.push(format!(
                    "axes {}, {}, {}: {why}",
                    run[0] + 1,
                    run[1] + 1,
                    run[2] + 1
                )),
            }
        }
        // The first of the best: wrist, then shoulder, then parallel axes.
        let best = found.iter().min_by_key(|(_, q)| *q).copied();
        Ok(best.ok_or_else(|| {
            format!(
                "no spherical wrist (axes {}, {}, {}: {wrist_why}), no spherical shoulder \
                 (axes {}, {}, {}: {shoulder_why}), no three parallel axes ({})",
                wrist[0] + 1,
                wrist[1] + 1,
                wrist[2] + 1,
                shoulder[0] + 1,
                shoulder[1] + 1,
                shoulder[2] + 1,
                parallel_why.join("; ")
            )
        }))
    }
}

/// The detection proper on exact axes.
fn detect(arm: &str, names: Vec<String>, poe: Poe) -> QResult<Structure> {
    let n = poe.axes.len();
    let axes = Axes { axes: &poe.axes };
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let relation = axes.relation(i, j)?;
            let always = match relation {
                _ if j == i + 1 => true,
                Relation::Collinear | Relation::Parallel => axes.always_parallel(i, j)?,
                Relation::Intersecting { .. } => axes.always_meet(i, j)?.is_ok(),
                Relation::Skew | Relation::Directions { .. } => false,
            };
            pairs.push(AxisPair {
                i,
                j,
                relation,
                perpendicular: dot(&poe.axes[i].h, &poe.axes[j].h)?.is_zero(),
                always,
                distance: axes.distance(i, j)?,
            });
        }
    }
    let mut concurrent = Vec::new();
    let mut parallel = Vec::new();
    for i in 0..n.saturating_sub(2) {
        let k = [i, i + 1, i + 2];
        if let Ok(p) = axes.concurrent(k)? {
            concurrent.push((k, p));
        }
        if axes.all_parallel(k)?.is_ok() {
            parallel.push(k);
        }
    }
    let mut structure = Structure {
        arm: arm.to_owned(),
        names,
        poe: None,
        pairs,
        concurrent,
        parallel,
        class: IkClass::None,
        free_joint: None,
        free_candidates: Vec::new(),
        reason: String::new(),
    };
    if let Some(m) = (0..n).find(|&m| !axes.revolute(m)) {
        structure.reason = format!(
            "joint {} ({}) is prismatic: the classes looked for are of revolute arms",
            m + 1,
            structure.names[m]
        );
    } else if n == 6 {
        let k = [0, 1, 2, 3, 4, 5];
        match axes.classify(k)? {
            Ok((class, _)) => {
                structure.class = class;
                structure.reason = class_text(&class);
            }
            Err(why) => structure.reason = format!("6R: {why}"),
        }
    } else if n == 7 {
        seven(&axes, &mut structure)?;
    } else {
        structure.reason = format!(
            "{n} joints: the classes looked for are of 6R arms, and of 7R arms with one joint fixed"
        );
    }
    structure.poe = Some(poe);
    Ok(structure)
}

/// The order in which the redundancy parameter is chosen, best first among the classes of
/// equal quality: keep joints 1 and 2, so the base subproblems stay in the base frame and the
/// free joint is the upper-arm rotation after them (the JACO2 paper's theta3, the iiwa's q3),
/// then the later joints in order, and the base joints last.
fn free_order(n: usize) -> impl Iterator<Item = usize> {
    (2..n).chain([1, 0])
}

fn seven(axes: &Axes<'_>, s: &mut Structure) -> QResult<()> {
    let mut best: Option<(usize, IkClass, u8)> = None;
    let mut missed = Vec::new();
    let first = free_order(7).next().unwrap_or(0);
    for free in free_order(7) {
        let mut k = [0; 6];
        for (slot, j) in k.iter_mut().zip((0..7).filter(|&j| j != free)) {
            *slot = j;
        }
        match axes.classify(k)? {
            Ok((class, quality)) => {
                s.free_candidates.push((free, class));
                if best.is_none_or(|(_, _, q)| quality < q) {
                    best = Some((free, class, quality));
                }
            }
            Err(why) => missed.push((free, why)),
        }
    }
    match best {
        Some((free, class, _)) => {
            s.class = class;
            s.free_joint = Some(free);
            // Why the preferred choice was not taken, when it was not.
            let passed = match missed.iter().find(|(j, _)| *j == first) {
                Some((_, why)) if free != first => format!(
                    " (joint {} was tried first: fixing it leaves {why})",
                    first + 1
                ),
                _ => String::new(),
            };
            s.reason = format!(
                "7R: joint {} ({}) is the redundancy parameter; the other six form a {}{passed}",
                free + 1,
                s.names[free],
                class_text(&class)
            );
        }
        None => {
            s.reason = format!(
                "7R: no joint whose fixing leaves a 6R class: {}",
                missed
                    .iter()
                    .map(|(j, why)| format!("fixing joint {}: {why}", j + 1))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
    }
    Ok(())
}

fn axis_name(i: usize) -> String {
    format!("joint {}", i + 1)
}

fn norm(v: &Vec3) -> f64 {
    to_f64_3(v).iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// A number for the text: 12 significant digits at most, no trailing noise.
fn num(x: f64) -> String {
    let r = (x * 1e12).round() / 1e12;
    let r = if r == 0.0 { 0.0 } else { r };
    format!("{r}")
}

fn point_text(p: &Vec3) -> String {
    let [x, y, z] = to_f64_3(p);
    format!("({}, {}, {})", num(x), num(y), num(z))
}

fn joints_text(k: &[usize]) -> String {
    let v: Vec<String> = k.iter().map(|j| (j + 1).to_string()).collect();
    match v.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

fn position_text(p: &PositionSolve) -> String {
    match p {
        PositionSolve::TwoIntersecting { axes, point } => format!(
            "axes {} meet at {}, so SP3 gives the third joint and SP2 these two",
            joints_text(axes),
            point_text(point)
        ),
        PositionSolve::TwoParallel { axes } => format!(
            "axes {} are parallel, so SP4 gives the first joint, SP3 and SP1 these two",
            joints_text(axes)
        ),
        PositionSolve::General { axes } => format!(
            "joints {} have no simpler structure: SP5 (a quartic) gives them",
            joints_text(axes)
        ),
    }
}

/// One sentence for a class.
fn class_text(c: &IkClass) -> String {
    match c {
        IkClass::SphericalWrist {
            wrist,
            centre,
            position,
        } => format!(
            "6R with a spherical wrist: axes {} meet at {} for every configuration; the \
             centre's position: {}; the orientation: SP2 for joints {}, SP1 for joint {}",
            joints_text(wrist),
            point_text(centre),
            position_text(position),
            joints_text(&wrist[..2]),
            wrist[2] + 1
        ),
        IkClass::SphericalShoulder {
            shoulder,
            centre,
            position,
        } => format!(
            "6R with a spherical shoulder (the reversed chain's spherical wrist): axes {} meet \
             at {} for every configuration; the centre's position seen from the tool: {}; the \
             orientation: SP2 for joints {}, SP1 for joint {}",
            joints_text(shoulder),
            point_text(centre),
            position_text(position),
            joints_text(&[shoulder[2], shoulder[1]]),
            shoulder[0] + 1
        ),
        IkClass::ThreeParallel {
            parallel,
            intersecting,
        } => {
            let ends = match intersecting {
                Some((k, p)) => format!(
                    "axes {} meet at {}, so SP4 gives the joint before the parallel ones",
                    joints_text(k),
                    point_text(p)
                ),
                None => "no end axes meet: SP6 (a quartic) couples the end joints".to_owned(),
            };
            format!(
                "6R with three parallel axes: axes {} are parallel for every configuration; \
                 {ends}; the parallel joints are a planar 3R (SP3, SP1 and their known sum)",
                joints_text(parallel)
            )
        }
        IkClass::None => "no class".to_owned(),
    }
}

fn vec_text(v: &Vec3) -> String {
    point_text(v)
}

impl fmt::Display for Structure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "structure of {}:", self.arm)?;
        let Some(poe) = &self.poe else {
            return write!(f, "  {}", self.reason);
        };
        writeln!(f, "  axes at q = 0 (world frame): direction h, point p")?;
        for (i, (a, name)) in poe.axes.iter().zip(&self.names).enumerate() {
            let kind = match a.motion {
                Motion::Revolute => "revolute",
                Motion::Prismatic => "prismatic",
            };
            writeln!(
                f,
                "    {} {name} ({kind}): h = {}, p = {}",
                i + 1,
                vec_text(&a.h),
                vec_text(&a.p)
            )?;
        }
        writeln!(
            f,
            "  pairs (consecutive, and others that hold for every q):"
        )?;
        for p in self.pairs.iter().filter(|p| p.j == p.i + 1 || p.always) {
            let rel = match p.relation {
                Relation::Collinear => "coincide".to_owned(),
                Relation::Parallel => format!("are parallel, {} m apart", num(p.distance)),
                Relation::Intersecting { point } => format!("meet at {}", point_text(&point)),
                Relation::Skew => format!("are skew, {} m apart", num(p.distance)),
                Relation::Directions { parallel: true } => "have parallel directions".to_owned(),
                Relation::Directions { parallel: false } => {
                    "have non-parallel directions".to_owned()
                }
            };
            let perp = if p.perpendicular {
                ", perpendicular"
            } else {
                ""
            };
            writeln!(f, "    {}-{} {rel}{perp}", p.i + 1, p.j + 1)?;
        }
        let triples: Vec<String> = self
            .concurrent
            .iter()
            .map(|(k, p)| format!("{} at {}", joints_text(k), point_text(p)))
            .collect();
        writeln!(
            f,
            "  three consecutive axes through one point: {}",
            if triples.is_empty() {
                "none".to_owned()
            } else {
                triples.join("; ")
            }
        )?;
        let runs: Vec<String> = self.parallel.iter().map(|k| joints_text(k)).collect();
        writeln!(
            f,
            "  three consecutive parallel axes: {}",
            if runs.is_empty() {
                "none".to_owned()
            } else {
                runs.join("; ")
            }
        )?;
        if !self.free_candidates.is_empty() {
            let c: Vec<String> = self
                .free_candidates
                .iter()
                .map(|(j, c)| format!("{} ({})", j + 1, class_name(c)))
                .collect();
            writeln!(
                f,
                "  joints whose fixing leaves a 6R class: {}",
                c.join(", ")
            )?;
        }
        write!(
            f,
            "  IK class: {}: {}",
            class_name(&self.class),
            self.reason
        )
    }
}

/// The class's short name.
pub fn class_name(c: &IkClass) -> &'static str {
    match c {
        IkClass::SphericalWrist { .. } => "spherical wrist",
        IkClass::SphericalShoulder { .. } => "spherical shoulder",
        IkClass::ThreeParallel { .. } => "three parallel axes",
        IkClass::None => "none",
    }
}
