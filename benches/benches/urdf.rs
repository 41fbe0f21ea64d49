//! Issue 14, item 6: the UR5 compiled from its URDF (`ur5_robot.urdf`, `base_link` -> `tool0`)
//! against the UR5 compiled from its D-H table (the bundled `Ur5`), in the same criterion run,
//! on the same fixed-seed inputs: `fk`, `jacobian` and `fk_jacobian`; the ratio table
//! (`urdf/dh_table`, target within 10% for `fk_jacobian`) is printed after criterion's summary.
//! Then `benches::compare` on the URDF arm (its generic chain and `k` chain), as for any arm.
//!
//! Before anything is timed, both arms are checked to agree (up to the URDF's base, `Rz(pi)`
//! from the D-H base) on every input; the run panics if they do not.
//!
//!     cargo bench -p benches --bench urdf -- urdf_     # the URDF/table groups only
//!     cargo bench -p benches --bench urdf              # and benches::compare of the URDF arm

use std::hint::black_box;

use benches::{N_INPUTS, inputs};
use criterion::{Criterion, Throughput, criterion_group};
use generated_kin::arms::Ur5;

generated_kin::arm!(
    urdf = "../dh-codegen/tests/urdf/ur5_robot.urdf",
    base = "base_link",
    tip = "tool0",
    name = Ur5Urdf
);

const GROUPS: [&str; 3] = ["urdf_fk", "urdf_jacobian", "urdf_fk_jacobian"];
const FUNCTIONS: [&str; 2] = ["dh_table", "urdf"];

/// The URDF's `base_link` is the D-H base turned by pi about z: `(x, y, z) -> (-x, -y, z)`.
fn agree(qs: &[[f64; 6]]) -> Result<(), String> {
    for q in qs {
        let ((p, j), (pu, ju)) = (Ur5::fk_jacobian(q), Ur5Urdf::fk_jacobian(q));
        let flip = |r: usize| if r % 3 == 2 { 1.0 } else { -1.0 };
        let pose_gap = (0..3)
            .flat_map(|r| (0..3).map(move |c| (r, c)))
            .map(|(r, c)| (flip(r) * p.rotation[r][c] - pu.rotation[r][c]).abs())
            .chain((0..3).map(|r| (flip(r) * p.translation[r] - pu.translation[r]).abs()))
            .fold(0.0, f64::max);
        let jac_gap = (0..6)
            .flat_map(|r| (0..6).map(move |c| (r, c)))
            .map(|(r, c)| (flip(r) * j[r][c] - ju[r][c]).abs())
            .fold(0.0, f64::max);
        if pose_gap.max(jac_gap) > 1e-12 {
            return Err(format!(
                "the URDF and table UR5 differ by {pose_gap:e}/{jac_gap:e} at {q:?}"
            ));
        }
    }
    Ok(())
}

fn twins(c: &mut Criterion) {
    let qs = inputs::<6>(N_INPUTS);
    if let Err(e) = agree(&qs) {
        panic!("refusing to time arms that disagree: {e}");
    }
    macro_rules! group {
        ($name:expr, $f:ident) => {{
            let mut g = c.benchmark_group($name);
            g.throughput(Throughput::Elements(qs.len() as u64));
            g.bench_function("dh_table", |b| {
                b.iter(|| {
                    for q in black_box(&qs) {
                        black_box(Ur5::$f(q));
                    }
                })
            });
            g.bench_function("urdf", |b| {
                b.iter(|| {
                    for q in black_box(&qs) {
                        black_box(Ur5Urdf::$f(q));
                    }
                })
            });
            g.finish();
        }};
    }
    group!(GROUPS[0], fk);
    group!(GROUPS[1], jacobian);
    group!(GROUPS[2], fk_jacobian);
}

fn compare(c: &mut Criterion) {
    benches::compare::<Ur5Urdf, 6>(c);
}

criterion_group! {
    name = urdf;
    config = benches::criterion_config(50);
    targets = twins, compare
}

fn main() {
    benches::run_and_report(urdf, &GROUPS, &FUNCTIONS, N_INPUTS);
}
