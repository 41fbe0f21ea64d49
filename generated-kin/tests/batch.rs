//! The batch functions (`generated_kin::batch`) against the single `f64` calls: equal to `1e-14`
//! (absolute) for every length `0..=20` and 1000 (so every tail length of both lane widths),
//! for the JACO2 (7 joints), the Puma 560 (6) and the Panda (7); refused length mismatches.
//!
//! The lanes compute exactly what the `f64` code computes, so the results are in fact bitwise
//! equal; the tests assert the tolerance and print how many entries differ at all.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use generated_kin::arms::{Jaco2, Panda, Puma560};
use generated_kin::batch::{self, BatchError};
use generated_kin::rng::XorShift;
use generated_kin::{GeneratedArm, Jacobian, Pose};

const TOL: f64 = 1e-14;

/// Fixed-seed configurations uniform in `[-pi, pi]` (xorshift64*), a few beyond `1e5` rad (the
/// sin/cos fallback lanes) and exact zeros mixed in.
fn configs<const N: usize>(n: usize, seed: u64) -> Vec<[f64; N]> {
    let mut rng = XorShift::new(seed | 1);
    (0..n)
        .map(|i| {
            std::array::from_fn(|j| match (i * 7 + j) % 23 {
                0 => 0.0,
                1 => 2.0e5 * (rng.next_f64() - 0.5) + 1.1e5,
                _ => PI * (2.0 * rng.next_f64() - 1.0),
            })
        })
        .collect()
}

fn lengths() -> impl Iterator<Item = usize> {
    (0..=20).chain([1000])
}

#[derive(Debug, Default)]
struct Diff {
    max: f64,
    entries: usize,
    differing: usize,
}

impl Diff {
    fn add(&mut self, a: f64, b: f64) {
        let d = (a - b).abs();
        assert!(!d.is_nan(), "NaN in a comparison: {a} vs {b}");
        self.max = self.max.max(d);
        self.entries += 1;
        self.differing += usize::from(a.to_bits() != b.to_bits());
    }
    fn pose(&mut self, a: &Pose<f64>, b: &Pose<f64>) {
        for (x, y) in a.to_row_major().iter().zip(&b.to_row_major()) {
            self.add(*x, *y);
        }
    }
    fn jacobian<const N: usize>(&mut self, a: &Jacobian<f64, N>, b: &Jacobian<f64, N>) {
        for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
            self.add(*x, *y);
        }
    }
}

fn check_arm<A: GeneratedArm<N> + Default, const N: usize>(seed: u64) {
    let arm = A::default();
    let mut diff = Diff::default();
    for n in lengths() {
        let qs = configs::<N>(n, seed ^ n as u64);
        let mut poses = vec![Pose::identity(); n];
        let mut jacs: Vec<Jacobian<f64, N>> = vec![[[0.0; N]; 6]; n];
        let mut poses2 = vec![Pose::identity(); n];
        let mut jacs2: Vec<Jacobian<f64, N>> = vec![[[0.0; N]; 6]; n];
        let mut dets = vec![0.0; n];

        batch::fk_batch::<A, N>(&qs, &mut poses).unwrap();
        batch::jacobian_batch::<A, N>(&qs, &mut jacs).unwrap();
        batch::det_jjt_batch::<A, N>(&qs, &mut dets).unwrap();
        batch::fk_jacobian_batch::<A, N>(&qs, &mut poses2, &mut jacs2).unwrap();
        for (i, q) in qs.iter().enumerate() {
            let (p, j) = arm.fk_jacobian(q);
            diff.pose(&poses[i], &arm.fk(q));
            diff.jacobian(&jacs[i], &arm.jacobian(q));
            diff.pose(&poses2[i], &p);
            diff.jacobian(&jacs2[i], &j);
            diff.add(dets[i], A::det_jjt_in::<f64>(q));
        }
        assert!(
            diff.max <= TOL,
            "{} n = {n}: max |batch - single| = {:e}",
            arm.name(),
            diff.max
        );

        // Both lane widths, explicitly.
        batch::fk_jacobian_batch_lanes::<A, wide::f64x4, N, 4>(&qs, &mut poses2, &mut jacs2)
            .unwrap();
        for (i, q) in qs.iter().enumerate() {
            let (p, j) = arm.fk_jacobian(q);
            diff.pose(&poses2[i], &p);
            diff.jacobian(&jacs2[i], &j);
        }
        assert!(diff.max <= TOL, "{} x4 n = {n}: {:e}", arm.name(), diff.max);

        // Structure of arrays: configuration i is lane i % SOA_LANES of block i / SOA_LANES.
        let mut blocks = vec![batch::FkJacobianLanes::<N>::default(); n.div_ceil(batch::SOA_LANES)];
        batch::fk_jacobian_batch_soa::<A, N>(&qs, &mut blocks).unwrap();
        for (i, q) in qs.iter().enumerate() {
            let (p, j) = arm.fk_jacobian(q);
            let b = &blocks[i / batch::SOA_LANES];
            diff.pose(&b.pose(i % batch::SOA_LANES).unwrap(), &p);
            diff.jacobian(&b.jacobian(i % batch::SOA_LANES).unwrap(), &j);
        }
        if let Some(last) = blocks.last() {
            // Padding lanes: the results at q = 0.
            let (p0, j0) = arm.fk_jacobian(&[0.0; N]);
            if n % batch::SOA_LANES != 0 {
                for k in n % batch::SOA_LANES..batch::SOA_LANES {
                    assert_eq!(last.pose(k), Some(p0));
                    assert_eq!(last.jacobian(k), Some(j0));
                }
            }
            assert_eq!(last.pose(batch::SOA_LANES), None);
            assert_eq!(last.jacobian(batch::SOA_LANES), None);
        }
        assert!(
            diff.max <= TOL,
            "{} soa n = {n}: {:e}",
            arm.name(),
            diff.max
        );

        #[cfg(feature = "parallel")]
        {
            let (mut pp, mut pj) = (vec![Pose::identity(); n], vec![[[0.0; N]; 6]; n]);
            let (mut pf, mut pjac, mut pd) = (
                vec![Pose::identity(); n],
                vec![[[0.0; N]; 6]; n],
                vec![0.0; n],
            );
            batch::par_fk_jacobian_batch::<A, N>(&qs, &mut pp, &mut pj).unwrap();
            batch::par_fk_batch::<A, N>(&qs, &mut pf).unwrap();
            batch::par_jacobian_batch::<A, N>(&qs, &mut pjac).unwrap();
            batch::par_det_jjt_batch::<A, N>(&qs, &mut pd).unwrap();
            batch::fk_jacobian_batch::<A, N>(&qs, &mut poses2, &mut jacs2).unwrap();
            // The parallel chunks are multiples of the lane width: identical to one core.
            assert_eq!(pp, poses2);
            assert_eq!(pj, jacs2);
            assert_eq!(pf, poses);
            assert_eq!(pjac, jacs);
            assert_eq!(
                pd.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                dets.iter().map(|d| d.to_bits()).collect::<Vec<_>>()
            );
        }
    }
    println!(
        "{}: {} entries compared, max |batch - single| = {:e}, {} not bitwise equal",
        arm.name(),
        diff.entries,
        diff.max,
        diff.differing
    );
}

#[test]
fn jaco2_batches_equal_single_calls() {
    check_arm::<Jaco2, 7>(0x9E37_79B9_7F4A_7C15);
}

#[test]
fn puma560_batches_equal_single_calls() {
    check_arm::<Puma560, 6>(0xD1B5_4A32_D192_ED03);
}

#[test]
fn panda_batches_equal_single_calls() {
    check_arm::<Panda, 7>(0x8CB9_2BA7_2F3D_8DD7);
}

/// Large enough for several rayon chunks, with a tail that is not a multiple of the lanes.
#[cfg(feature = "parallel")]
#[test]
fn parallel_large_batch_equals_single_calls() {
    let n = 3 * batch::PAR_CHUNK + 5;
    let qs = configs::<7>(n, 42);
    let mut poses = vec![Pose::identity(); n];
    let mut jacs = vec![[[0.0; 7]; 6]; n];
    let mut dets = vec![0.0; n];
    batch::par_fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses, &mut jacs).unwrap();
    batch::par_det_jjt_batch::<Jaco2, 7>(&qs, &mut dets).unwrap();
    let mut diff = Diff::default();
    for (i, q) in qs.iter().enumerate() {
        let (p, j) = Jaco2::fk_jacobian(q);
        diff.pose(&poses[i], &p);
        diff.jacobian(&jacs[i], &j);
        diff.add(dets[i], Jaco2::det_jjt(q));
    }
    assert!(diff.max <= TOL, "max {:e}", diff.max);
}

#[test]
fn length_mismatches_are_errors() {
    let qs = configs::<7>(5, 1);
    let mut poses = vec![Pose::identity(); 4];
    let mut jacs = vec![[[0.0; 7]; 6]; 5];
    let mut dets = vec![0.0; 6];
    let sentinel = Pose {
        rotation: [[9.0; 3]; 3],
        translation: [9.0; 3],
    };
    poses.fill(sentinel);

    let e = batch::fk_batch::<Jaco2, 7>(&qs, &mut poses).unwrap_err();
    assert_eq!(
        e,
        BatchError::LengthMismatch {
            output: "out",
            expected: 5,
            len: 4
        }
    );
    assert_eq!(
        e.to_string(),
        "batch output `out` has 4 entries, expected 5"
    );
    let boxed: Box<dyn std::error::Error> = Box::new(e);
    assert!(boxed.source().is_none());
    assert!(poses.iter().all(|p| *p == sentinel), "nothing written");

    assert!(matches!(
        batch::fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses, &mut jacs),
        Err(BatchError::LengthMismatch {
            output: "poses",
            expected: 5,
            len: 4
        })
    ));
    let mut poses5 = vec![Pose::identity(); 5];
    let mut jacs3 = vec![[[0.0; 7]; 6]; 3];
    assert!(matches!(
        batch::fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses5, &mut jacs3),
        Err(BatchError::LengthMismatch {
            output: "jacobians",
            expected: 5,
            len: 3
        })
    ));
    assert!(matches!(
        batch::jacobian_batch::<Jaco2, 7>(&qs, &mut jacs3),
        Err(BatchError::LengthMismatch {
            output: "out",
            expected: 5,
            len: 3
        })
    ));
    assert!(matches!(
        batch::det_jjt_batch::<Jaco2, 7>(&qs, &mut dets),
        Err(BatchError::LengthMismatch {
            output: "out",
            expected: 5,
            len: 6
        })
    ));
    assert!(
        batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x4, 7, 4>(&qs, &mut poses, &mut jacs)
            .is_err()
    );
    #[cfg(feature = "parallel")]
    {
        assert!(batch::par_fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses5, &mut jacs3).is_err());
        assert!(batch::par_fk_batch::<Jaco2, 7>(&qs, &mut poses).is_err());
        assert!(batch::par_jacobian_batch::<Jaco2, 7>(&qs, &mut jacs3).is_err());
        assert!(batch::par_det_jjt_batch::<Jaco2, 7>(&qs, &mut dets).is_err());
    }
    let need = qs.len().div_ceil(batch::SOA_LANES);
    let mut blocks = vec![batch::FkJacobianLanes::<7>::default(); need + 1];
    assert_eq!(
        batch::fk_jacobian_batch_soa::<Jaco2, 7>(&qs, &mut blocks),
        Err(BatchError::LengthMismatch {
            output: "blocks",
            expected: need,
            len: need + 1
        })
    );
    assert!(batch::fk_jacobian_batch_soa::<Jaco2, 7>(&qs, &mut blocks[..need]).is_ok());
    // Empty is fine.
    batch::fk_jacobian_batch::<Jaco2, 7>(&[], &mut [], &mut []).unwrap();
}

/// ns per configuration of the JACO2 `fk_jacobian` on 10,000 configurations: single calls, the
/// SIMD batch with 4 and 8 lanes into one output per configuration (the whole slice, and blocks
/// of 256 into a reused output that stays in cache), the structure-of-arrays batch, `det_jjt`
/// single and batched, and the rayon batch at several sizes. Median and (in brackets) the
/// fastest of 31 repetitions. Run with
/// `cargo test --release -p generated-kin --test batch -- --ignored --nocapture`
/// (and with `RUSTFLAGS="-C target-cpu=native"` and a separate `--target-dir`).
#[test]
#[ignore = "timing; run in release with --ignored --nocapture"]
fn timing() {
    use std::hint::black_box;
    use std::time::Instant;

    type Lanes4 = wide::f64x4;
    type Lanes8 = wide::f64x8;

    fn time(n: usize, mut f: impl FnMut()) -> String {
        f();
        let mut per: Vec<f64> = (0..31)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_nanos() as f64 / n as f64
            })
            .collect();
        per.sort_by(f64::total_cmp);
        format!("{:.1} ({:.1})", per[per.len() / 2], per[0])
    }
    let n = 10_000;
    let qs: Vec<[f64; 7]> = configs::<7>(n, 7)
        .into_iter()
        .map(|q| q.map(|x| if x.abs() > PI { x.sin() } else { x }))
        .collect();
    let mut poses = vec![Pose::identity(); n];
    let mut jacs: Vec<Jacobian<f64, 7>> = vec![[[0.0; 7]; 6]; n];
    let mut dets = vec![0.0; n];
    let mut blocks = vec![batch::FkJacobianLanes::<7>::default(); n.div_ceil(batch::SOA_LANES)];
    eprintln!(
        "JACO2 fk_jacobian, ns per configuration, median (fastest) of 31, lanes = {}",
        batch::LANES
    );
    for _ in 0..2 {
        let single = time(n, || {
            for q in black_box(&qs) {
                black_box(Jaco2::fk_jacobian(q));
            }
        });
        macro_rules! whole {
            ($V:ty, $L:literal) => {
                time(n, || {
                    batch::fk_jacobian_batch_lanes::<Jaco2, $V, 7, $L>(
                        black_box(&qs),
                        &mut poses,
                        &mut jacs,
                    )
                    .unwrap();
                    black_box((&poses, &jacs));
                })
            };
        }
        macro_rules! blocks {
            ($V:ty, $L:literal) => {{
                let (mut p, mut j) = (vec![Pose::identity(); 256], vec![[[0.0; 7]; 6]; 256]);
                time(n, || {
                    for q in black_box(&qs).chunks(256) {
                        let m = q.len();
                        batch::fk_jacobian_batch_lanes::<Jaco2, $V, 7, $L>(
                            q,
                            &mut p[..m],
                            &mut j[..m],
                        )
                        .unwrap();
                        black_box((&p, &j));
                    }
                })
            }};
        }
        let (w8, w4, b8, b4) = (
            whole!(Lanes8, 8),
            whole!(Lanes4, 4),
            blocks!(Lanes8, 8),
            blocks!(Lanes4, 4),
        );
        let soa = time(n, || {
            batch::fk_jacobian_batch_soa::<Jaco2, 7>(black_box(&qs), &mut blocks).unwrap();
            black_box(&blocks);
        });
        let det1 = time(n, || {
            for q in black_box(&qs) {
                black_box(Jaco2::det_jjt(q));
            }
        });
        let detb = time(n, || {
            batch::det_jjt_batch::<Jaco2, 7>(black_box(&qs), &mut dets).unwrap();
            black_box(&dets);
        });
        eprintln!(
            "single {single}; batch x8 {w8}, x4 {w4}; blocks of 256: x8 {b8}, x4 {b4}; \
             soa {soa}; det_jjt single {det1}, batch {detb}"
        );
    }
    #[cfg(feature = "parallel")]
    for m in [2048, 4096, 10_000, 100_000] {
        let qm: Vec<[f64; 7]> = qs.iter().cycle().take(m).copied().collect();
        let (mut p, mut j) = (vec![Pose::identity(); m], vec![[[0.0; 7]; 6]; m]);
        let serial = time(m, || {
            batch::fk_jacobian_batch::<Jaco2, 7>(black_box(&qm), &mut p, &mut j).unwrap();
            black_box((&p, &j));
        });
        let par = time(m, || {
            batch::par_fk_jacobian_batch::<Jaco2, 7>(black_box(&qm), &mut p, &mut j).unwrap();
            black_box((&p, &j));
        });
        eprintln!("  {m:>6} configurations: one core {serial}, rayon {par}");
    }
}
