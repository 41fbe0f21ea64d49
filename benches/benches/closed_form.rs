//! The closed-form IK, every branch of a pose (`closed_form::Plan::solve`), for the PUMA 560,
//! the UR5, the iiwa14 with q3 fixed and the JACO2 with theta3 fixed, on 1,000 poses each:
//! the forward kinematics of fixed-seed configurations (joints uniform in `[-pi, pi]`; the
//! fixed joint's value is the configuration's own). `plan_solve` is the interpreted plan
//! built at run time (`Plan::from_table`), `emitted_ik` the arm's emitted `ik` (its constant
//! `IK_PLAN`). The arm's generated `fk` on the same configurations is the reference of the
//! ratio table: a baseline every run has, so the ratios compare across machines.
//!
//!     cargo bench -p benches --bench closed_form

use std::hint::black_box;

use benches::{N_INPUTS, SEED, random_configs};
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::{Iiwa14, Jaco2, Puma560, Ur5};
use generated_kin::closed_form::{IkSolutions, Plan, PlanShape, SolveError};
use generated_kin::{ArmTable, Pose};

const GROUPS: [&str; 4] = ["puma560", "ur5", "iiwa14", "jaco2"];
const FUNCTIONS: [&str; 3] = ["fk", "plan_solve", "emitted_ik"];

/// One arm's benchmark: `fk` of the configurations, then the all-branch solve of their poses
/// (`free`: the index of the fixed joint, whose value each configuration gives).
fn bench_arm<const M: usize>(
    c: &mut Criterion,
    name: &str,
    table: &ArmTable<M>,
    fk: fn(&[f64; M]) -> Pose<f64>,
    emitted: fn(&Pose<f64>, Option<f64>) -> Result<IkSolutions<M>, SolveError>,
    shape: Option<PlanShape>,
) {
    let qs = random_configs::<M>(N_INPUTS, SEED);
    let targets: Vec<Pose<f64>> = qs.iter().map(fk).collect();
    let Some((shape, plan)) = shape.and_then(|s| Some((s, Plan::from_table(table, s).ok()?)))
    else {
        println!("{name}: no closed-form plan (not benchmarked)");
        return;
    };
    let free = |q: &[f64; M]| shape.free_joint.map(|j| q[j]);
    let solutions: usize = qs
        .iter()
        .zip(&targets)
        .map(|(q, t)| plan.solve(t, free(q), None).map_or(0, |s| s.len()))
        .sum();
    println!(
        "{name}: {:.2} solutions per pose within the limits",
        solutions as f64 / N_INPUTS as f64
    );
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("fk", |b| {
        b.iter(|| {
            for q in black_box(&qs) {
                black_box(fk(q));
            }
        })
    });
    g.bench_function("plan_solve", |b| {
        b.iter(|| {
            for (q, t) in black_box(&qs).iter().zip(black_box(&targets)) {
                black_box(plan.solve(t, free(q), None)).ok();
            }
        })
    });
    g.bench_function("emitted_ik", |b| {
        b.iter(|| {
            for (q, t) in black_box(&qs).iter().zip(black_box(&targets)) {
                black_box(emitted(t, free(q))).ok();
            }
        })
    });
    g.finish();
}

fn bench_closed_form(c: &mut Criterion) {
    // The shapes the compiler emitted (the free joint: joint 3 of the iiwa14 and the JACO2).
    bench_arm(
        c,
        "puma560",
        &Puma560::TABLE,
        Puma560::fk,
        |t, _| Puma560::ik(t, None),
        Puma560::IK_SHAPE,
    );
    bench_arm(
        c,
        "ur5",
        &Ur5::TABLE,
        Ur5::fk,
        |t, _| Ur5::ik(t, None),
        Ur5::IK_SHAPE,
    );
    bench_arm(
        c,
        "iiwa14",
        &Iiwa14::TABLE,
        Iiwa14::fk,
        |t, free| Iiwa14::ik(t, free.unwrap_or(0.0), None),
        Iiwa14::IK_SHAPE,
    );
    bench_arm(
        c,
        "jaco2",
        &Jaco2::TABLE,
        Jaco2::fk,
        |t, free| Jaco2::ik(t, free.unwrap_or(0.0), None),
        Jaco2::IK_SHAPE,
    );
}

criterion_group! {
    name = closed_form;
    config = benches::criterion_config(30);
    targets = bench_closed_form
}

fn main() {
    benches::run_and_report(closed_form, &GROUPS, &FUNCTIONS, N_INPUTS);
}
