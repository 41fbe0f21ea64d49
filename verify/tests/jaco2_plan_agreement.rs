//! `ik::AnalyticIk::solve_all` (the JACO2's analytic IK, on the interpreted plan since the
//! analytic closed form was replaced) against `closed_form::Plan` (joint 3 free) called
//! directly, on many random configurations in the limits (fixed seed): at `theta3 = q3` the
//! same set of solutions, matched one to one under the same branch labels, to 1e-12 rad
//! (modulo 2 pi) wherever the theta3-fixed problem is well conditioned (smallest singular
//! value of its 6x6 Jacobian at least 1e-2), and within `1e-14 / sigma_min` closer to a
//! singularity. The plan's set: its exact solutions, and those it flags inexact that reach the
//! pose within 1e-9 by `fk` (which `AnalyticIk` keeps; see its module documentation).
//!
//! This test first compared the analytic closed form with the plan (commit fca2124),
//! release build: 4,000 configurations, 22,200 solutions, labels identical, worst gap
//! 3.4e-11 rad (140 gaps above 1e-12, all at sigma_min < 2e-3; gap * sigma_min <= 6.3e-15);
//! the plan was the closer to the true configuration (6.6e-12 against 3.3e-11). With
//! 200,000: 7 failures, all within 1e-5 of a singularity: gaps up to 1.2e-9 at sigma_min
//! 5e-5, and one pose with |sin theta6| = 2.5e-6 where the plan flags two true solutions
//! inexact (its wrist subproblems' tolerance of 1e-10 against rounding amplified by
//! 1 / |sin theta6|).
//!
//! Default 4,000 configurations; `JACO2_PLAN_POSES=N` for a longer run. Prints the figures.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use generated_kin::arms::Jaco2;
use generated_kin::closed_form::{Class, Plan, PlanShape, Position};
use generated_kin::ik::AnalyticIk;
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use verify::strategies::config_in_limits;

/// Position (m) and orientation (rad) error of `pose` against `target`.
fn pose_error(pose: &generated_kin::Pose<f64>, target: &generated_kin::Pose<f64>) -> (f64, f64) {
    let (p, o) = generated_kin::pose_error::pose_residuals(target, pose);
    (p, o)
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

fn config_gap(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| angle_gap(*x, *y))
        .fold(0.0, f64::max)
}

/// The smallest singular value of the 6x6 Jacobian of the joints other than joint 3 (the
/// theta3-fixed problem's conditioning: rounding in either solver is amplified by its inverse).
fn sigma_min6(q: &[f64; 7]) -> f64 {
    let j = Jaco2::jacobian(q);
    let cols = [0usize, 1, 3, 4, 5, 6];
    nalgebra::Matrix6::from_fn(|r, c| j[r][cols[c]])
        .singular_values()
        .min()
}

#[test]
fn analytic_ik_and_plan_give_the_same_branches() {
    let poses: usize = std::env::var("JACO2_PLAN_POSES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000);
    let shape = PlanShape {
        class: Class::SphericalWrist {
            position: Position::TwoIntersecting,
        },
        reversed: false,
        free_joint: Some(2),
    };
    let plan = Plan::from_table(&Jaco2::TABLE, shape).unwrap();
    let ik = AnalyticIk::jaco2();
    let strategy = config_in_limits::<7>(Jaco2::TABLE.limits);
    let mut runner = TestRunner::deterministic();
    let mut solutions = 0usize;
    // Worst gap overall, and among solutions whose sigma_min is at least 1e-2.
    let (mut worst, mut worst_q, mut worst_well) = (0.0f64, [0.0; 7], 0.0f64);
    let mut above = 0usize;
    // Each solver's worst distance from the true configuration (its nearest solution).
    let (mut hand_to_true, mut plan_to_true) = (0.0f64, 0.0f64);
    let mut labels: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut failures = Vec::new();
    for _ in 0..poses {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        let target = Jaco2::fk(&q);
        let theirs: Vec<_> = ik
            .solve_all(&target, q[2], None)
            .map(|all| all.iter().copied().collect())
            .unwrap_or_default();
        let ours: Vec<_> = plan
            .solve(&target, Some(q[2]), None)
            .unwrap()
            .iter()
            .filter(|s| {
                let (p, o) = pose_error(&Jaco2::fk(&s.q), &target);
                s.exact || (p <= 1e-9 && o <= 1e-9)
            })
            .copied()
            .collect();
        if theirs.len() != ours.len() {
            failures.push(format!(
                "q {q:?}: {} analytic, {} plan solutions",
                theirs.len(),
                ours.len()
            ));
            continue;
        }
        let nearest_true = |set: &mut dyn Iterator<Item = [f64; 7]>| {
            set.map(|s| config_gap(&s, &q))
                .fold(f64::INFINITY, f64::min)
        };
        hand_to_true = hand_to_true.max(nearest_true(&mut theirs.iter().map(|s| s.q)));
        plan_to_true = plan_to_true.max(nearest_true(&mut ours.iter().map(|s| s.q)));
        // One to one: each analytic solution to its nearest plan solution, none twice.
        let mut used = vec![false; ours.len()];
        for a in &theirs {
            let Some((k, gap)) = ours
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, b)| (k, config_gap(&a.q, &b.q)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
            else {
                break;
            };
            used[k] = true;
            solutions += 1;
            let hand = a.branch.map_or("none".to_string(), |b| b.to_string());
            let theirs_label = ours[k].branch.to_string();
            if hand != theirs_label {
                failures.push(format!(
                    "q {q:?}: label {hand} against the plan's {theirs_label}"
                ));
            }
            *labels.entry((hand, theirs_label)).or_default() += 1;
            if gap > worst {
                worst = gap;
                worst_q = q;
            }
            if gap > 1e-12 {
                above += 1;
                let sigma = sigma_min6(&a.q);
                if sigma >= 1e-2 {
                    worst_well = worst_well.max(gap);
                }
                // Rounding amplified by the conditioning (measured: gap * sigma_min up to
                // 6.3e-15 on the default set).
                if gap * sigma > 1e-14 {
                    failures.push(format!(
                        "q {q:?}: gap {gap:e} at sigma_min {sigma:e} ({:?})",
                        a.branch
                    ));
                }
            }
        }
    }
    println!(
        "{poses} poses, {solutions} solutions matched one to one; worst gap {worst:e} rad at \
         {worst_q:?}; {above} gaps above 1e-12, the worst with sigma_min >= 1e-2: \
         {worst_well:e}; farthest nearest solution from the true q: analytic \
         {hand_to_true:e}, plan {plan_to_true:e}"
    );
    for ((hand, plan), n) in &labels {
        println!("  analytic {hand} -> plan {plan}: {n}");
    }
    assert!(
        failures.is_empty(),
        "{} failures: {:#?}",
        failures.len(),
        &failures[..failures.len().min(10)]
    );
    assert_eq!(
        worst_well, 0.0,
        "a gap above 1e-12 at a well-conditioned configuration"
    );
}
