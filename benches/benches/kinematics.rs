//! The generated JACO2 kinematics against the generic chain and against the `k` crate, on the
//! same fixed-seed inputs; the ratios of this run are printed after criterion's summary.
//!
//! Each benchmark iteration is one loop over all inputs (`Throughput::Elements`, so criterion
//! reports time per configuration). Before anything is timed, the three implementations are
//! checked to agree on every input; the run panics if they do not.
//!
//!     cargo bench -p benches                  # all groups, then the ratio table
//!     cargo bench -p benches -- fk_jacobian   # one group (the table shows '-' for the others)

use std::hint::black_box;
use std::sync::OnceLock;

use benches::{KChain, N, N_INPUTS, check_jaco2_agreement, jaco2_inputs};
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::Jaco2;
use generated_kin::{Chain, Kinematics};

const GROUPS: [&str; 3] = ["fk", "jacobian", "fk_jacobian"];
const FUNCTIONS: [&str; 3] = ["generated", "generic_chain", "k_crate"];

/// The inputs, checked once: the generated code, the generic chain and the `k` chain agree.
fn inputs() -> &'static [[f64; N]] {
    static INPUTS: OnceLock<Vec<[f64; N]>> = OnceLock::new();
    INPUTS.get_or_init(|| {
        let inputs = jaco2_inputs(N_INPUTS);
        let chain = Chain::new(&Jaco2::TABLE);
        let kc = KChain::jaco2();
        match check_jaco2_agreement(&inputs, &chain, &kc) {
            Ok(a) => eprintln!("baselines agree with the generated JACO2: {a}"),
            Err(e) => panic!("refusing to time a wrong baseline: {e}"),
        }
        inputs
    })
}

fn bench_fk(c: &mut Criterion) {
    let qs = inputs();
    let chain = Chain::new(&Jaco2::TABLE);
    let kc = KChain::jaco2();
    let mut g = c.benchmark_group("fk");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::fk(q));
            }
        })
    });
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.fk(q));
            }
        })
    });
    g.bench_function("k_crate", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                kc.chain.set_joint_positions_unchecked(q);
                let frames = kc.chain.update_transforms();
                black_box(frames.last().copied());
            }
        })
    });
    g.finish();
}

fn bench_jacobian(c: &mut Criterion) {
    let qs = inputs();
    let chain = Chain::new(&Jaco2::TABLE);
    let kc = KChain::jaco2();
    let mut g = c.benchmark_group("jacobian");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::jacobian(q));
            }
        })
    });
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.jacobian(q));
            }
        })
    });
    // k::jacobian calls update_transforms (and end_transform) itself.
    g.bench_function("k_crate", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                kc.chain.set_joint_positions_unchecked(q);
                black_box(k::jacobian(&kc.chain));
            }
        })
    });
    g.finish();
}

fn bench_fk_jacobian(c: &mut Criterion) {
    let qs = inputs();
    let chain = Chain::new(&Jaco2::TABLE);
    let kc = KChain::jaco2();
    let mut g = c.benchmark_group("fk_jacobian");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(Jaco2::fk_jacobian(q));
            }
        })
    });
    g.bench_function("generic_chain", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                black_box(chain.fk_jacobian(q));
            }
        })
    });
    // k's cheapest way to both: k::jacobian fills the transform cache, the tool pose is read
    // from it.
    g.bench_function("k_crate", |b| {
        b.iter(|| {
            for q in black_box(qs) {
                kc.chain.set_joint_positions_unchecked(q);
                black_box(k::jacobian(&kc.chain));
                black_box(kc.tool.world_transform());
            }
        })
    });
    g.finish();
}

criterion_group! {
    name = kinematics;
    config = benches::criterion_config(50);
    targets = bench_fk, bench_jacobian, bench_fk_jacobian
}

fn main() {
    benches::run_and_report(kinematics, &GROUPS, &FUNCTIONS, N_INPUTS);
}
