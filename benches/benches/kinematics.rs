//! The generated JACO2 kinematics against the generic chain and against the `k` crate, on the
//! same fixed-seed inputs; the ratios of this run are printed after criterion's summary. The
//! groups are those `benches::compare` measures for any arm ([`benches::any_arm`]), named
//! without the arm's prefix, as in every earlier run.
//!
//! Each benchmark iteration is one loop over all inputs (`Throughput::Elements`, so criterion
//! reports time per configuration). Before anything is timed, the three implementations are
//! checked to agree on every input; the run panics if they do not.
//!
//!     cargo bench -p benches                  # all groups, then the ratio table
//!     cargo bench -p benches -- fk_jacobian   # one group (the table shows '-' for the others)

use benches::any_arm::{Baselines, FUNCTIONS, KINEMATICS_GROUPS, bench_kinematics};
use benches::{N, N_INPUTS, check_agreement, inputs};
use criterion::{Criterion, criterion_group};
use generated_kin::arms::Jaco2;

fn bench(c: &mut Criterion) {
    let qs = inputs::<N>(N_INPUTS);
    let base = Baselines::of(&Jaco2::CHAIN);
    match check_agreement::<Jaco2, N>(&qs, &base.chain, &base.k) {
        Ok(a) => eprintln!("baselines agree with the generated JACO2: {a}"),
        Err(e) => panic!("refusing to time a wrong baseline: {e}"),
    }
    bench_kinematics::<Jaco2, N>(c, "", &qs, &base.chain, &base.k);
}

criterion_group! {
    name = kinematics;
    config = benches::criterion_config(50);
    targets = bench
}

fn main() {
    benches::run_and_report(kinematics, &KINEMATICS_GROUPS, &FUNCTIONS, N_INPUTS);
}
