//! The arm's generated code against the generic chain and the `k` crate (`cargo bench`; quicker:
//! `cargo bench -- --warm-up-time 0.5 --measurement-time 1`).

use benches::criterion::{Criterion, criterion_group, criterion_main};
use your_arm::Irb120;

fn compare(c: &mut Criterion) {
    benches::compare::<Irb120, 6>(c);
}

criterion_group!(arm, compare);
criterion_main!(arm);
