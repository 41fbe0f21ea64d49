//! The JACO2's derived singularity predicates against the generated Jacobian and against
//! nalgebra's SVD of the 6x7 Jacobian (the textbook way to find sigma_min), same inputs.
//!
//!     cargo bench -p benches --bench singularity

use std::hint::black_box;

use benches::{N, N_INPUTS, inputs};
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::Jaco2;
use nalgebra::SMatrix;

const GROUPS: [&str; 1] = ["singularity"];
const FUNCTIONS: [&str; 3] = ["predicates", "jacobian", "svd"];

fn bench_singularity(c: &mut Criterion) {
    let qs = inputs::<N>(N_INPUTS);
    let jacobians: Vec<SMatrix<f64, 6, N>> = qs
        .iter()
        .map(|q| {
            let j = Jaco2::jacobian(q);
            SMatrix::<f64, 6, N>::from_fn(|r, c| j[r][c])
        })
        .collect();
    let mut g = c.benchmark_group("singularity");
    g.throughput(Throughput::Elements(qs.len() as u64));
    // Every factor, the minors of J11, det(J22) and det(J J^T).
    g.bench_function("predicates", |b| {
        b.iter(|| {
            for q in black_box(&qs) {
                black_box(Jaco2::singularity(q));
            }
        })
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            for q in black_box(&qs) {
                black_box(Jaco2::jacobian(q));
            }
        })
    });
    // The singular values alone, of Jacobians computed beforehand.
    g.bench_function("svd", |b| {
        b.iter(|| {
            for j in black_box(&jacobians) {
                black_box(j.singular_values());
            }
        })
    });
    g.finish();
}

criterion_group! {
    name = singularity;
    config = benches::criterion_config(50);
    targets = bench_singularity
}

fn main() {
    benches::run_and_report(singularity, &GROUPS, &FUNCTIONS, N_INPUTS);
}
