//! Algorithm 1 on the 1,000 poses of `benches/ik.rs`, untimed: a driver for instruction counts
//! (`valgrind --tool=callgrind`), which are stable on a shared machine where timings are not.
//!
//!     cargo build --release -p benches --example ik_search
//!     valgrind --tool=callgrind target/release/examples/ik_search [epsilon]
//!
//! Prints the number solved, the total theta3 samples and a checksum of the solutions (to
//! compare variants of the search for identical results).

use std::hint::black_box;

use benches::N_INPUTS;
use benches::ik_cases::cases;
use generated_kin::ik::{AnalyticIk, Cost, SearchOptions};

fn main() {
    let epsilon = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(SearchOptions::default().epsilon);
    let options = SearchOptions {
        epsilon,
        ..SearchOptions::default()
    };
    let cases = cases(N_INPUTS);
    let ik = AnalyticIk::jaco2();
    let (mut ok, mut samples, mut checksum) = (0usize, 0usize, 0.0f64);
    for c in &cases {
        if let Ok(s) = black_box(ik.search(
            black_box(&c.target),
            Some(&c.previous),
            &Cost::default(),
            &options,
        )) {
            ok += 1;
            samples += s.iterations;
            checksum +=
                s.q.iter()
                    .enumerate()
                    .map(|(i, q)| (i + 1) as f64 * q)
                    .sum::<f64>();
        }
    }
    println!(
        "epsilon {epsilon:e}: {ok}/{} solved, {samples} samples, checksum {checksum:.12}",
        cases.len()
    );
}
