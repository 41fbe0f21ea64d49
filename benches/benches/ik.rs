//! Inverse kinematics of the JACO2 on 1,000 random reachable poses (the forward kinematics of
//! random in-limit configurations, fixed seed):
//!
//! - `algorithm1`: the paper's Algorithm 1 (search over theta3, n = 10 samples a layer,
//!   epsilon = 1e-6 rad, motion cost) from the previous configuration of a path, modelled as
//!   the true configuration with every joint moved by up to 0.01 rad;
//! - `algorithm2_previous`: Algorithm 2 (pseudo-inverse iteration) from that same point;
//! - `lm_previous`: Levenberg-Marquardt from that same point;
//! - `lm_random`: Levenberg-Marquardt (with its random restarts) from a random in-limit seed;
//! - `algorithm1_eps1e-4`: Algorithm 1 with epsilon = 1e-4 rad (the speed knob of `docs/ik.md`).
//!
//! Before timing, every solver runs on every pose once (warm-up, and the success rate: `Ok` and
//! the residuals, recomputed here by `Jaco2::fk`, within 1e-9 m / 1e-9 rad), then
//! [`TIMED_PASSES`] more times, each solve timed with `Instant`; per pose the fastest of those
//! (the machine is shared: preemption only ever adds time), and over the poses the median, 90th
//! percentile, maximum and mean are printed. Criterion then times loops over all 1,000 poses
//! (its time per pose is the mean over the poses, long tail included).
//!
//!     cargo bench -p benches --bench ik

use std::hint::black_box;
use std::time::Instant;

use benches::ik_cases::{Case, PATH_STEP, cases};
use benches::{N, N_INPUTS};
use criterion::{Criterion, SamplingMode, Throughput, criterion_group};
use generated_kin::Kinematics;
use generated_kin::arms::Jaco2;
use generated_kin::ik::{
    AnalyticIk, Cost, IkError, IkSolution, LmOptions, NumericOptions, SearchOptions, Tolerance,
    solve_lm, solve_numeric, wrap_angle,
};
use generated_kin::pose_error::pose_residuals;

const GROUPS: [&str; 1] = ["ik"];
const FUNCTIONS: [&str; 5] = [
    "algorithm1",
    "algorithm2_previous",
    "lm_previous",
    "lm_random",
    "algorithm1_eps1e-4",
];

/// Timed passes over the poses before criterion runs (per pose: the fastest).
const TIMED_PASSES: usize = 5;

type Solve<'a> = Box<dyn Fn(&Case) -> Result<IkSolution<N>, IkError<N>> + 'a>;

fn solvers(ik: &AnalyticIk) -> Vec<(&'static str, Solve<'_>)> {
    vec![
        (
            "algorithm1",
            Box::new(move |c: &Case| {
                ik.search(
                    &c.target,
                    Some(&c.previous),
                    &Cost::default(),
                    &SearchOptions::default(),
                )
            }),
        ),
        (
            "algorithm2_previous",
            Box::new(|c: &Case| {
                solve_numeric(&Jaco2, &c.target, &c.previous, &NumericOptions::default())
            }),
        ),
        (
            "lm_previous",
            Box::new(|c: &Case| solve_lm(&Jaco2, &c.target, &c.previous, &LmOptions::default())),
        ),
        (
            "lm_random",
            Box::new(|c: &Case| solve_lm(&Jaco2, &c.target, &c.random_seed, &LmOptions::default())),
        ),
        (
            "algorithm1_eps1e-4",
            Box::new(move |c: &Case| {
                let options = SearchOptions {
                    epsilon: 1e-4,
                    ..SearchOptions::default()
                };
                ik.search(&c.target, Some(&c.previous), &Cost::default(), &options)
            }),
        ),
    ]
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Success rates and per-solve times, measured before criterion runs.
fn report(cases: &[Case], ik: &AnalyticIk) {
    let tolerance = Tolerance::default();
    println!(
        "JACO2 inverse kinematics, {} random reachable poses (fk of random in-limit \
         configurations); 'previous' = the true configuration moved by up to {PATH_STEP} rad \
         per joint; tolerance {:.0e} m / {:.0e} rad; times: per pose the fastest of \
         {TIMED_PASSES} solves",
        cases.len(),
        tolerance.position_m,
        tolerance.orientation_rad
    );
    println!(
        "{:<20} {:>8} {:>10} {:>8} {:>8} {:>8} {:>6} {:>16}",
        "solver", "success", "median us", "p90 us", "max us", "mean us", "work", "|q - previous|"
    );
    for (name, solve) in solvers(ik) {
        // Warm-up pass, and the success rate.
        let mut ok = 0usize;
        let mut work = Vec::with_capacity(cases.len());
        let mut moved = Vec::with_capacity(cases.len());
        for c in cases {
            if let Ok(s) = black_box(solve(c)) {
                let (p, o) = pose_residuals(&c.target, &Jaco2.fk(&s.q));
                if p <= tolerance.position_m && o <= tolerance.orientation_rad {
                    ok += 1;
                }
                work.push(s.iterations as f64);
                // How far the solution is from the previous configuration (the arm is
                // redundant: the nearest solution, not the true configuration).
                let d =
                    s.q.iter()
                        .zip(&c.previous)
                        .map(|(a, b)| wrap_angle(a - b).abs())
                        .fold(0.0, f64::max);
                moved.push(d);
            }
        }
        let mut times = vec![f64::INFINITY; cases.len()];
        for _ in 0..TIMED_PASSES {
            for (c, best) in cases.iter().zip(&mut times) {
                let start = Instant::now();
                black_box(solve(c)).ok();
                *best = best.min(start.elapsed().as_secs_f64() * 1e6);
            }
        }
        let mean = times.iter().sum::<f64>() / times.len().max(1) as f64;
        times.sort_by(f64::total_cmp);
        work.sort_by(f64::total_cmp);
        moved.sort_by(f64::total_cmp);
        println!(
            "{name:<20} {:>7.1}% {:>10.2} {:>8.2} {:>8.1} {:>8.2} {:>6} {:>12.4} rad",
            100.0 * ok as f64 / cases.len().max(1) as f64,
            percentile(&times, 0.5),
            percentile(&times, 0.9),
            times.last().copied().unwrap_or(f64::NAN),
            mean,
            percentile(&work, 0.5),
            percentile(&moved, 0.5),
        );
    }
    println!(
        "(work: median theta3 samples for algorithm1, iterations over all attempts otherwise; \
         |q - previous|: median over poses of the largest joint difference, modulo 2 pi)"
    );
}

fn bench_ik(c: &mut Criterion) {
    let cases = cases(N_INPUTS);
    let ik = AnalyticIk::jaco2();
    report(&cases, &ik);
    let mut g = c.benchmark_group("ik");
    g.throughput(Throughput::Elements(cases.len() as u64));
    // One iteration is a loop over all poses (milliseconds): flat sampling.
    g.sampling_mode(SamplingMode::Flat);
    for (name, solve) in solvers(&ik) {
        g.bench_function(name, |b| {
            b.iter(|| {
                for case in black_box(&cases) {
                    black_box(solve(case)).ok();
                }
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = ik;
    config = benches::criterion_config(20);
    targets = bench_ik
}

fn main() {
    benches::run_and_report(ik, &GROUPS, &FUNCTIONS, N_INPUTS);
}
