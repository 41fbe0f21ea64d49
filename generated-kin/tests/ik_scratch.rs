#![allow(clippy::unwrap_used)]
use generated_kin::arms::Jaco2;
use generated_kin::ik::*;
use std::time::Instant;
#[test]
fn scratch() {
    let ik = AnalyticIk::jaco2();
    let home: [f64;7] = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(f64::to_radians);
    let mut prev = home;
    let start = Jaco2::fk(&home);
    let mut targets = vec![];
    for k in 1..=30 { let mut t = start; t.translation[1] += 0.01 * k as f64; targets.push(t); }
    let reps = 200;
    let t = Instant::now();
    for _ in 0..reps { prev = home; for tg in &targets { prev = ik.search(tg, Some(&prev), &Cost::default(), &SearchOptions::default()).unwrap().q; } }
    println!("search {:.2} us", t.elapsed().as_secs_f64()*1e6/(reps*30) as f64);
    let t = Instant::now();
    for _ in 0..reps { for tg in &targets { std::hint::black_box(ik.solve_all(tg, 0.1, None).ok()); } }
    println!("solve_all {:.2} us", t.elapsed().as_secs_f64()*1e6/(reps*30) as f64);
    let t = Instant::now();
    let mut x = 0.0;
    for i in 0..reps*30*10 { let mut q = home; q[0] += i as f64 * 1e-7; x += Jaco2::fk(&q).translation[0]; }
    println!("fk {:.3} us {x}", t.elapsed().as_secs_f64()*1e6/(reps*30*10) as f64);
    let t = Instant::now();
    for _ in 0..reps { prev = home; for tg in &targets { prev = solve_numeric(&Jaco2, tg, &prev, &NumericOptions::default()).unwrap().q; } }
    println!("numeric path {:.2} us", t.elapsed().as_secs_f64()*1e6/(reps*30) as f64);
}
