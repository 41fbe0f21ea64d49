//! `benches::compare` on every bundled arm: each arm's generated code against its generic chain
//! and its `k` chain (kinematics, predicates, closed-form IK), one ratio table an arm. The same
//! call a user's bench makes for their own arm (README, "Verifying your arm").
//!
//!     cargo bench -p benches --bench compare                  # every arm (a few minutes)
//!     cargo bench -p benches --bench compare -- Ur5_          # one arm's groups
//!     cargo bench -p benches --bench compare -- --warm-up-time 0.5 --measurement-time 1

use criterion::{Criterion, criterion_group, criterion_main};
use generated_kin::arms::{Iiwa14, Jaco2, Panda, Puma560, Ur5};

fn bundled(c: &mut Criterion) {
    benches::compare::<Jaco2, 7>(c);
    benches::compare::<Puma560, 6>(c);
    benches::compare::<Ur5, 6>(c);
    benches::compare::<Iiwa14, 7>(c);
    benches::compare::<Panda, 7>(c);
}

criterion_group! {
    name = compare;
    config = benches::criterion_config(30);
    targets = bundled
}
criterion_main!(compare);
