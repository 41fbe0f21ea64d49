//! The emitted kinematics and predicates on arbitrary f64 inputs: finite in, finite out.
#![no_main]

use generated_kin::arms::{Jaco2, Panda, Puma560};
use generated_kin::Singularities;
use libfuzzer_sys::fuzz_target;

fn config<const N: usize>(data: &[u8]) -> Option<[f64; N]> {
    let mut q = [0.0; N];
    for (k, chunk) in data.chunks_exact(8).take(N).enumerate() {
        q[k] = f64::from_le_bytes(chunk.try_into().ok()?);
    }
    Some(q)
}

fuzz_target!(|data: &[u8]| {
    let Some(q) = config::<7>(data) else { return };
    let finite_in = q.iter().all(|x| x.is_finite());
    let (pose, jac) = Jaco2::fk_jacobian(&q);
    let v = Jaco2::singularity(&q);
    let report = Jaco2.singularity_report(&q, &mut [0.0; 16]);
    let _ = Panda::fk_jacobian(&q);
    let q6 = [q[0], q[1], q[2], q[3], q[4], q[5]];
    let _ = Puma560::fk_jacobian(&q6);
    if finite_in {
        assert!(pose.to_row_major().iter().all(|x| x.is_finite()), "fk at {q:?}");
        assert!(jac.iter().flatten().all(|x| x.is_finite()), "jacobian at {q:?}");
        assert!(v.factors.iter().chain(&v.minors).all(|x| x.is_finite()), "predicates at {q:?}");
        assert!(v.det_jjt.is_finite() && v.det_jjt >= -1e-12, "det_jjt at {q:?}");
        assert!(report.distance.iter().all(|d| !d.is_nan()), "distances at {q:?}");
    }
});
