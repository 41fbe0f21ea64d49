//! The path follower on arbitrary short paths from arbitrary starts: no panic, and the
//! avoiding strategies (`dls`, `consistent`) never produce a non-finite rate or exceed their
//! joint-speed limits.
#![no_main]

use generated_kin::arms::Jaco2;
use generated_kin::avoid::{FollowerConfig, Follower, LinePath, Strategy};
use generated_kin::Kinematics;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let v: Vec<f64> = data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect();
    if v.len() < 11 || !v.iter().all(|x| x.is_finite()) {
        return;
    }
    let q0: [f64; 7] = core::array::from_fn(|k| v[k] % 7.0);
    let velocity = [v[7] % 0.5, v[8] % 0.5, v[9] % 0.5];
    let duration = (v[10].abs() % 0.3) + 0.01;
    let Ok(path) = LinePath::line(&Jaco2.fk(&q0), velocity, duration) else { return };
    let limits = [0.6; 7];
    for strategy in Strategy::all_default() {
        let config = FollowerConfig { speed_limits: Some(limits), time_budget: Some(1.0), ..FollowerConfig::default() };
        let Ok(follower) = Follower::new(&Jaco2, path.clone(), q0, strategy, config) else { continue };
        let run = follower.run();
        if matches!(strategy.name(), "dls" | "consistent") {
            for s in &run.samples {
                assert!(s.dq.iter().all(|x| x.is_finite()), "{}: non-finite rate", strategy.name());
                assert!(s.dq.iter().zip(&limits).all(|(d, l)| d.abs() <= l * (1.0 + 1e-9)), "{}: speed limit", strategy.name());
            }
        }
    }
});
