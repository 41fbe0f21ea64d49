#![allow(clippy::unwrap_used)]
use generated_kin::arms::Jaco2;
use generated_kin::ik::*;
use std::time::Instant;
fn best<F: FnMut()>(n: usize, mut f: F) -> f64 { let mut b = f64::INFINITY; for _ in 0..15 { let t = Instant::now(); f(); b = b.min(t.elapsed().as_secs_f64()*1e6/n as f64);} b }
#[test]
fn scratch() {
    let ik = AnalyticIk::jaco2();
    let home: [f64;7] = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(f64::to_radians);
    let start = Jaco2::fk(&home);
    let mut targets = vec![];
    for k in 1..=30 { let mut t = start; t.translation[1] += 0.01 * k as f64; targets.push(t); }
    let s = best(30, || { let mut prev = home; for tg in &targets { prev = ik.search(tg, Some(&prev), &Cost::default(), &SearchOptions::default()).unwrap().q; } });
    println!("search {s:.2} us");
    let s = best(30, || { for tg in &targets { std::hint::black_box(ik.solve_all(tg, 0.1, None).ok()); } });
    println!("solve_all {s:.2} us");
    let s = best(3000, || { let mut x = 0.0; for i in 0..3000 { let mut q = home; q[0] += i as f64 * 1e-7; x += Jaco2::fk(&q).translation[0]; } std::hint::black_box(x); });
    println!("fk {s:.3} us");
    let s = best(30, || { let mut prev = home; for tg in &targets { prev = solve_numeric(&Jaco2, tg, &prev, &NumericOptions::default()).unwrap().q; } });
    println!("numeric path {s:.2} us");
}
