//! One damped-least-squares control step of the JACO2 (the paper's eq. 22-23): kinematics,
//! `sigma_min`, the variable damping and the damped solve `dq = J^T (J J^T + lambda^2 I)^-1 x'`.
//! The generated kinematics with `Dls::step` (no SVD: the trace of `(J J^T)^-1` decides whether
//! `sigma_min < eps`, warm-started power iteration on that inverse gives it inside) against the
//! same step with the generic chain and nalgebra's SVD and Cholesky. The inputs are the 1,501 configurations of
//! experiment 4.2's `dls` run, in order, as a controller meets them (45% of them in the
//! singular region).
//!
//!     cargo bench -p benches --bench avoid
#![allow(
    clippy::expect_used,
    reason = "a benchmark without its inputs has nothing to measure"
)]

use std::hint::black_box;

use benches::N;
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::Jaco2;
use generated_kin::avoid::{Dls, DlsState};
use generated_kin::paper::exp42::{Experiment42Config, run_experiment_4_2};
use generated_kin::{Chain, Kinematics};
use nalgebra::{SMatrix, SVector};

const GROUPS: [&str; 1] = ["dls_step"];
const FUNCTIONS: [&str; 2] = ["generated", "generic_svd"];
const XDOT: [f64; 6] = [0.0, 0.0, 0.1, 0.0, 0.0, 0.0];
/// The number of control steps of experiment 4.2 (15 s at 0.01 s, plus the end state).
const INPUTS: usize = 1501;

/// The step with the generated kinematics and `Dls::step`.
fn generated_step(q: &[f64; N], dls: &Dls, state: &mut DlsState) -> Option<[f64; N]> {
    let (_pose, j) = Jaco2::fk_jacobian(q);
    dls.step(&j, &XDOT, state).ok().map(|s| s.dq)
}

/// The textbook step: the generic chain, nalgebra's SVD for `sigma_min`, Cholesky for the solve.
fn generic_step(chain: &Chain<N>, q: &[f64; N], dls: &Dls) -> Option<[f64; N]> {
    let (_pose, j) = chain.fk_jacobian(q);
    let jm = SMatrix::<f64, 6, N>::from_fn(|r, c| j[r][c]);
    let sigma = jm.singular_values().min();
    let lambda2 = dls.damping(sigma);
    let a = jm * jm.transpose() + SMatrix::<f64, 6, 6>::identity() * lambda2;
    let y = a.cholesky()?.solve(&SVector::<f64, 6>::from(XDOT));
    let dq = jm.transpose() * y;
    Some(core::array::from_fn(|k| dq[k]))
}

fn bench_dls_step(c: &mut Criterion) {
    let exp = run_experiment_4_2(&Experiment42Config::default()).expect("experiment 4.2 runs");
    let run = exp
        .runs
        .iter()
        .find(|r| r.summary.strategy == "dls")
        .expect("a dls run");
    let qs: Vec<[f64; N]> = run.run.samples.iter().map(|s| s.q).collect();
    let chain = Chain::new(&Jaco2::TABLE);
    let dls = Dls::default();
    let mut state = DlsState::default();
    // Both steps compute the same rates (where J J^T + lambda^2 I is well conditioned).
    let mut worst: f64 = 0.0;
    for q in &qs {
        if let (Some(a), Some(b)) = (
            generated_step(q, &dls, &mut state),
            generic_step(&chain, q, &dls),
        ) {
            let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            worst = worst.max(
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
                    / scale,
            );
        }
    }
    assert!(
        worst < 1e-6,
        "the two DLS steps disagree: relative {worst:e}"
    );
    eprintln!("the two DLS steps agree to a relative {worst:.1e}");
    let mut g = c.benchmark_group("dls_step");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("generated", |b| {
        b.iter(|| {
            let mut state = DlsState::default();
            for q in black_box(&qs) {
                black_box(generated_step(q, &dls, &mut state));
            }
        })
    });
    g.bench_function("generic_svd", |b| {
        b.iter(|| {
            for q in black_box(&qs) {
                black_box(generic_step(&chain, q, &dls));
            }
        })
    });
    g.finish();
}

criterion_group! {
    name = avoid;
    config = benches::criterion_config(50);
    targets = bench_dls_step
}

fn main() {
    benches::run_and_report(avoid, &GROUPS, &FUNCTIONS, INPUTS);
}
