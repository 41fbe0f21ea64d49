//! The IK solvers on arbitrary targets and seeds: never a panic, and every `Ok` meets its
//! tolerance (checked independently by forward kinematics).
#![no_main]

use generated_kin::arms::Jaco2;
use generated_kin::ik::{AnalyticIk, Cost, LmOptions, NumericOptions, SearchOptions, solve_lm, solve_numeric};
use generated_kin::pose_error::pose_residuals;
use generated_kin::{Kinematics, Pose};
use libfuzzer_sys::fuzz_target;

fn floats(data: &[u8]) -> Vec<f64> {
    data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect()
}

fn check(target: &Pose<f64>, q: &[f64; 7]) {
    let (p, o) = pose_residuals(target, &Jaco2.fk(q));
    assert!(p <= 1e-9 * 1.0001 && o <= 1e-9 * 1.0001, "Ok with residuals {p:e} m, {o:e} rad");
}

fuzz_target!(|data: &[u8]| {
    let v = floats(data);
    if v.len() < 13 {
        return;
    }
    // A target either from joint values (reachable) or from raw numbers (anything).
    let target = if v[0].is_finite() && v[0] > 0.0 {
        let q: [f64; 7] = core::array::from_fn(|k| v[1 + k] % 10.0);
        Jaco2.fk(&q)
    } else {
        Pose::from_euler_xyz([v[1], v[2], v[3]], [v[4], v[5], v[6]])
    };
    let seed: [f64; 7] = core::array::from_fn(|k| v[6 + k]);
    let ik = AnalyticIk::jaco2();
    if let Ok(s) = ik.search(&target, Some(&seed), &Cost::default(), &SearchOptions::default()) {
        check(&target, &s.q);
    }
    if let Ok(s) = solve_numeric(&Jaco2, &target, &seed, &NumericOptions::default()) {
        check(&target, &s.q);
    }
    if let Ok(s) = solve_lm(&Jaco2, &target, &seed, &LmOptions::default()) {
        check(&target, &s.q);
    }
});
