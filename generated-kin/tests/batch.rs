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
use generated_kin::{GeneratedArm, Jacobian, Pose};

const TOL: f64 = 1e-14;

/// Fixed-seed configurations uniform in `[-pi, pi]` (xorshift64*), a few beyond `1e5` rad (the
/// sin/cos fallback lanes) and exact zeros mixed in.
fn configs<const N: usize>(n: usize, seed: u64) -> Vec<[f64; N]> {
    let mut x = seed | 1;
    let mut next = move || {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            std::array::from_fn(|j| match (i * 7 + j) % 23 {
                0 => 0.0,
                1 => 2.0e5 * (next() - 0.5) + 1.1e5,
                _ => PI * (2.0 * next() - 1.0),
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

        #[cfg(feature = "parallel")]
        {
            let (mut pp, mut pj) = (vec![Pose::identity(); n], vec![[[0.0; N]; 6]; n]);
            let (mut pf, mut pjac, mut pd) =
                (vec![Pose::identity(); n], vec![[[0.0; N]; 6]; n], vec![0.0; n]);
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
            configurations: 5,
            len: 4
        }
    );
    assert_eq!(
        e.to_string(),
        "batch output `out` has 4 entries for 5 configurations (they must be equal)"
    );
    let boxed: Box<dyn std::error::Error> = Box::new(e);
    assert!(boxed.source().is_none());
    assert!(poses.iter().all(|p| *p == sentinel), "nothing written");

    assert!(matches!(
        batch::fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses, &mut jacs),
        Err(BatchError::LengthMismatch { output: "poses", configurations: 5, len: 4 })
    ));
    let mut poses5 = vec![Pose::identity(); 5];
    let mut jacs3 = vec![[[0.0; 7]; 6]; 3];
    assert!(matches!(
        batch::fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses5, &mut jacs3),
        Err(BatchError::LengthMismatch { output: "jacobians", configurations: 5, len: 3 })
    ));
    assert!(matches!(
        batch::jacobian_batch::<Jaco2, 7>(&qs, &mut jacs3),
        Err(BatchError::LengthMismatch { output: "out", configurations: 5, len: 3 })
    ));
    assert!(matches!(
        batch::det_jjt_batch::<Jaco2, 7>(&qs, &mut dets),
        Err(BatchError::LengthMismatch { output: "out", configurations: 5, len: 6 })
    ));
    assert!(batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x4, 7, 4>(&qs, &mut poses, &mut jacs).is_err());
    #[cfg(feature = "parallel")]
    {
        assert!(batch::par_fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses5, &mut jacs3).is_err());
        assert!(batch::par_fk_batch::<Jaco2, 7>(&qs, &mut poses).is_err());
        assert!(batch::par_jacobian_batch::<Jaco2, 7>(&qs, &mut jacs3).is_err());
        assert!(batch::par_det_jjt_batch::<Jaco2, 7>(&qs, &mut dets).is_err());
    }
    // Empty is fine.
    batch::fk_jacobian_batch::<Jaco2, 7>(&[], &mut [], &mut []).unwrap();
}

/// ns per configuration of the JACO2 `fk_jacobian`: single calls, the SIMD batch with 4 and 8
/// lanes, in blocks that stay in cache and over one 10,000-configuration output, and the rayon
/// batch at several sizes. Run with
/// `cargo test --release -p generated-kin --test batch -- --ignored --nocapture`
/// (and with `RUSTFLAGS="-C target-cpu=native"` and a separate `--target-dir`).
#[test]
#[ignore = "timing; run in release with --ignored --nocapture"]
fn timing() {
    use std::hint::black_box;
    use std::time::Instant;

    fn median_ns(n: usize, mut f: impl FnMut()) -> f64 {
        f();
        let mut per: Vec<f64> = (0..21)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_nanos() as f64 / n as f64
            })
            .collect();
        per.sort_by(f64::total_cmp);
        per[per.len() / 2]
    }
    let n = 10_000;
    let qs = configs::<7>(n, 7)
        .into_iter()
        .map(|q| q.map(|x| if x.abs() > PI { x.sin() } else { x }))
        .collect::<Vec<_>>();
    let mut poses = vec![Pose::identity(); n];
    let mut jacs: Vec<Jacobian<f64, 7>> = vec![[[0.0; 7]; 6]; n];
    for _ in 0..2 {
        let single = median_ns(n, || {
            for q in black_box(&qs) {
                black_box(Jaco2::fk_jacobian(q));
            }
        });
        let x8 = median_ns(n, || {
            batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x8, 7, 8>(
                black_box(&qs),
                &mut poses,
                &mut jacs,
            )
            .unwrap();
            black_box((&poses, &jacs));
        });
        let x4 = median_ns(n, || {
            batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x4, 7, 4>(
                black_box(&qs),
                &mut poses,
                &mut jacs,
            )
            .unwrap();
            black_box((&poses, &jacs));
        });
        // Blocks of 256 into one reused output (stays in L2).
        let block = |lanes: usize| {
            let (mut p, mut j) = (vec![Pose::identity(); 256], vec![[[0.0; 7]; 6]; 256]);
            median_ns(n, || {
                for q in black_box(&qs).chunks(256) {
                    let m = q.len();
                    if lanes == 8 {
                        batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x8, 7, 8>(
                            q,
                            &mut p[..m],
                            &mut j[..m],
                        )
                        .unwrap();
                    } else {
                        batch::fk_jacobian_batch_lanes::<Jaco2, wide::f64x4, 7, 4>(
                            q,
                            &mut p[..m],
                            &mut j[..m],
                        )
                        .unwrap();
                    }
                    black_box((&p, &j));
                }
            })
        };
        let (b8, b4) = (block(8), block(4));
        eprintln!(
            "fk_jacobian ns/config: single {single:.1}; batch x8 {x8:.1} ({:.2}x single), \
             x4 {x4:.1} ({:.2}x); blocks of 256 into a reused output: x8 {b8:.1}, x4 {b4:.1}",
            x8 / single,
            x4 / single
        );
        #[cfg(feature = "parallel")]
        for m in [1024, 2048, 4096, 10_000, 100_000] {
            let qm: Vec<[f64; 7]> = qs.iter().cycle().take(m).copied().collect();
            let (mut p, mut j) = (vec![Pose::identity(); m], vec![[[0.0; 7]; 6]; m]);
            let serial = median_ns(m, || {
                batch::fk_jacobian_batch::<Jaco2, 7>(black_box(&qm), &mut p, &mut j).unwrap();
                black_box((&p, &j));
            });
            let par = median_ns(m, || {
                batch::par_fk_jacobian_batch::<Jaco2, 7>(black_box(&qm), &mut p, &mut j).unwrap();
                black_box((&p, &j));
            });
            eprintln!(
                "  {m:>6} configurations: one core {serial:.1} ns/config, rayon {par:.1} \
                 ({:.2}x)",
                par / serial
            );
        }
    }
}
