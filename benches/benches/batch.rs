//! The batch functions of `generated_kin::batch` against single calls of the generated JACO2,
//! on the same fixed-seed inputs as `kinematics.rs`; the ratios of this run are printed after
//! criterion's summary.
//!
//! Each benchmark iteration is one loop (or one batch call) over all inputs
//! (`Throughput::Elements`, so criterion reports time per configuration), into outputs allocated
//! once outside the timing. Functions of each group:
//! - `single`: one `fk`/`jacobian`/`fk_jacobian`/`det_jjt` call per configuration;
//! - `batch`: the SIMD batch (one output struct per configuration), one core;
//! - `batch_soa` (`fk_jacobian` only): the SIMD batch into structure-of-arrays blocks;
//! - `par_batch`: the rayon batch (below `2 * PAR_CHUNK` configurations it is the one-core
//!   batch, so the 1000-input groups show its overhead only; `fk_jacobian_100k` shows the
//!   parallel case);
//! - `generic_chain`: the generic numeric chain's single call, for scale.
//!
//! Before anything is timed, every batch result is checked against the single call (the run
//! panics if one differs by more than 1e-14).
//!
//!     cargo bench -p benches --bench batch
//!     RUSTFLAGS="-C target-cpu=native" cargo bench -p benches --bench batch --target-dir target/native

use std::hint::black_box;
use std::time::{Duration, SystemTime};

use benches::{N, N_INPUTS, criterion_home, inputs, jacobian_diff, pose_diff, ratio_table};
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::Jaco2;
use generated_kin::batch::{self, FkJacobianLanes};
use generated_kin::{Chain, Jacobian, Kinematics, Pose};

const GROUPS: [&str; 4] = [
    "batch_fk",
    "batch_jacobian",
    "batch_fk_jacobian",
    "batch_det_jjt",
];
const LARGE_GROUPS: [&str; 1] = ["batch_fk_jacobian_100k"];
const FUNCTIONS: [&str; 5] = ["single", "batch", "batch_soa", "par_batch", "generic_chain"];
const LARGE: usize = 100_000;

/// Output buffers for `n` configurations.
struct Outputs {
    poses: Vec<Pose<f64>>,
    jacobians: Vec<Jacobian<f64, N>>,
    dets: Vec<f64>,
    blocks: Vec<FkJacobianLanes<N>>,
}

impl Outputs {
    fn new(n: usize) -> Outputs {
        Outputs {
            poses: vec![Pose::identity(); n],
            jacobians: vec![[[0.0; N]; 6]; n],
            dets: vec![0.0; n],
            blocks: vec![FkJacobianLanes::default(); n.div_ceil(batch::SOA_LANES)],
        }
    }
}

/// Every batch function agrees with the single calls on `qs` (to 1e-14), or the run stops.
fn check(qs: &[[f64; N]]) {
    const TOL: f64 = 1e-14;
    let mut o = Outputs::new(qs.len());
    let mut p = Outputs::new(qs.len());
    let ok = batch::fk_batch::<Jaco2, N>(qs, &mut o.poses)
        .and(batch::jacobian_batch::<Jaco2, N>(qs, &mut o.jacobians))
        .and(batch::det_jjt_batch::<Jaco2, N>(qs, &mut o.dets))
        .and(batch::fk_jacobian_batch::<Jaco2, N>(
            qs,
            &mut p.poses,
            &mut p.jacobians,
        ))
        .and(batch::fk_jacobian_batch_soa::<Jaco2, N>(qs, &mut p.blocks));
    if let Err(e) = ok {
        panic!("batch call failed: {e}");
    }
    let mut worst: f64 = 0.0;
    for (i, q) in qs.iter().enumerate() {
        let (pose, jac) = Jaco2::fk_jacobian(q);
        let lane = i % batch::SOA_LANES;
        let b = &p.blocks[i / batch::SOA_LANES];
        let (bp, bj) = match (b.pose(lane), b.jacobian(lane)) {
            (Some(bp), Some(bj)) => (bp, bj),
            _ => panic!("no lane {lane} in a block"),
        };
        for d in [
            pose_diff(&o.poses[i], &Jaco2::fk(q)),
            jacobian_diff(&o.jacobians[i], &Jaco2::jacobian(q)),
            (o.dets[i] - Jaco2::det_jjt(q)).abs(),
            pose_diff(&p.poses[i], &pose),
            jacobian_diff(&p.jacobians[i], &jac),
            pose_diff(&bp, &pose),
            jacobian_diff(&bj, &jac),
        ] {
            worst = worst.max(if d.is_nan() { f64::INFINITY } else { d });
        }
    }
    assert!(
        worst <= TOL,
        "refusing to time a wrong batch: max |batch - single| = {worst:e} (tol {TOL:e})"
    );
    eprintln!(
        "batch results agree with single calls on {} inputs (max diff {worst:e})",
        qs.len()
    );
}

fn bench_small(c: &mut Criterion) {
    let qs = inputs::<N>(N_INPUTS);
    check(&qs);
    let qs = &qs[..];
    let chain = Chain::new(&Jaco2::TABLE);
    let mut o = Outputs::new(qs.len());

    let mut g = c.benchmark_group("batch_fk");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("single", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::fk(q));
            }
        })
    });
    g.bench_function("batch", |b| {
        b.iter(|| {
            black_box(batch::fk_batch::<Jaco2, N>(black_box(qs), &mut o.poses)).ok();
            black_box(&o.poses);
        })
    });
    g.bench_function("par_batch", |b| {
        b.iter(|| {
            black_box(batch::par_fk_batch::<Jaco2, N>(black_box(qs), &mut o.poses)).ok();
            black_box(&o.poses);
        })
    });
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.fk(q));
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("batch_jacobian");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("single", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::jacobian(q));
            }
        })
    });
    g.bench_function("batch", |b| {
        b.iter(|| {
            black_box(batch::jacobian_batch::<Jaco2, N>(
                black_box(qs),
                &mut o.jacobians,
            ))
            .ok();
            black_box(&o.jacobians);
        })
    });
    g.bench_function("par_batch", |b| {
        b.iter(|| {
            black_box(batch::par_jacobian_batch::<Jaco2, N>(
                black_box(qs),
                &mut o.jacobians,
            ))
            .ok();
            black_box(&o.jacobians);
        })
    });
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.jacobian(q));
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("batch_fk_jacobian");
    g.throughput(Throughput::Elements(qs.len() as u64));
    fk_jacobian_functions(&mut g, qs, &mut o, true);
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.fk_jacobian(q));
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("batch_det_jjt");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("single", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::det_jjt(q));
            }
        })
    });
    g.bench_function("batch", |b| {
        b.iter(|| {
            black_box(batch::det_jjt_batch::<Jaco2, N>(black_box(qs), &mut o.dets)).ok();
            black_box(&o.dets);
        })
    });
    g.bench_function("par_batch", |b| {
        b.iter(|| {
            black_box(batch::par_det_jjt_batch::<Jaco2, N>(
                black_box(qs),
                &mut o.dets,
            ))
            .ok();
            black_box(&o.dets);
        })
    });
    g.finish();
}

/// `single`, `batch`, `batch_soa` and `par_batch` of `fk_jacobian` in group `g`.
fn fk_jacobian_functions(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    qs: &[[f64; N]],
    o: &mut Outputs,
    single: bool,
) {
    if single {
        g.bench_function("single", |b| {
            b.iter(|| {
                for q in black_box(qs) {
                    black_box(Jaco2::fk_jacobian(q));
                }
            })
        });
    }
    g.bench_function("batch", |b| {
        b.iter(|| {
            black_box(batch::fk_jacobian_batch::<Jaco2, N>(
                black_box(qs),
                &mut o.poses,
                &mut o.jacobians,
            ))
            .ok();
            black_box((&o.poses, &o.jacobians));
        })
    });
    g.bench_function("batch_soa", |b| {
        b.iter(|| {
            black_box(batch::fk_jacobian_batch_soa::<Jaco2, N>(
                black_box(qs),
                &mut o.blocks,
            ))
            .ok();
            black_box(&o.blocks);
        })
    });
    g.bench_function("par_batch", |b| {
        b.iter(|| {
            black_box(batch::par_fk_jacobian_batch::<Jaco2, N>(
                black_box(qs),
                &mut o.poses,
                &mut o.jacobians,
            ))
            .ok();
            black_box((&o.poses, &o.jacobians));
        })
    });
}

/// 100,000 configurations (the inputs repeated): where rayon has chunks to share out.
fn bench_large(c: &mut Criterion) {
    let qs: Vec<[f64; N]> = inputs::<N>(N_INPUTS)
        .into_iter()
        .cycle()
        .take(LARGE)
        .collect();
    let mut o = Outputs::new(qs.len());
    let mut g = c.benchmark_group("batch_fk_jacobian_100k");
    g.throughput(Throughput::Elements(qs.len() as u64));
    fk_jacobian_functions(&mut g, &qs, &mut o, true);
    g.finish();
}

/// Modest times: two shared, noisy cores.
fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_millis(2500))
        .sample_size(50)
}

criterion_group! {
    name = batches;
    config = config();
    targets = bench_small, bench_large
}

fn main() {
    // Estimates older than this are from another run and are not used for the ratios.
    let start = SystemTime::now() - Duration::from_secs(1);
    batches();
    let criterion = Criterion::default().configure_from_args();
    criterion.final_summary();
    let args: Vec<String> = std::env::args().collect();
    let benchmarking =
        args.iter().any(|a| a == "--bench") && !args.iter().any(|a| a == "--list" || a == "--test");
    if benchmarking {
        let home = criterion_home();
        println!(
            "{}",
            ratio_table(&home, &GROUPS, &FUNCTIONS, N_INPUTS, start)
        );
        println!(
            "{}",
            ratio_table(&home, &LARGE_GROUPS, &FUNCTIONS, LARGE, start)
        );
    }
}
