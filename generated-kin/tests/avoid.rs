#![allow(clippy::needless_range_loop, clippy::expect_used, clippy::unwrap_used)]
use generated_kin::arms::Jaco2;
use generated_kin::avoid::*;

#[test]
#[ignore]
fn explore() {
    let mut x: u64 = 88172645463325252;
    let mut rnd = || { x ^= x << 13; x ^= x >> 7; x ^= x << 17; (x >> 11) as f64 / (1u64<<53) as f64 };
    for case in 0..4 {
        for _ in 0..3 {
            let mut q: [f64;7] = std::array::from_fn(|_| rnd()*6.283);
            match case { 0 => q[3] = std::f64::consts::PI, 1 => q[5] = std::f64::consts::PI, 2 => q[1] = std::f64::consts::PI, _ => {q[1] = std::f64::consts::PI; q[5]=std::f64::consts::PI;} }
            let j = Jaco2::jacobian(&q);
            let lq = Lq::new(&j);
            println!("case {case} sigma {:e} det {:e}", lq.sigma_min(None).sigma, lq.det_jjt());
        }
    }
    let t0 = std::time::Instant::now();
    let exp = run_experiment_4_2(&Experiment42Config::default()).unwrap();
    println!("time {:?}", t0.elapsed());
    for r in &exp.runs {
        println!("{:?}", r.summary);
        for s in r.run.samples.iter().filter(|s| (r.summary.strategy == "none" && s.t > 4.4 && s.t < 4.9) || ((s.t*100.0).round() as i64) % 100 == 0) {
            println!("  t {:.2} s {:.3} q4 {:.3} sig {:.4} det {:.3e} |dq| {:.3} ep {:.2e} eo {:.2e} rate {:.3} b {:?} ev {:?} z {:.4}", s.t, s.s, s.q[3].to_degrees(), s.sigma_min, s.det_jjt, s.peak_joint_speed().0, s.position_error_norm(), s.orientation_error_norm(), s.path_rate, s.b, s.events, s.position[2]);
        }
    }
}
