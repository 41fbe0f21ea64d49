//! Accuracy of the batched sin/cos (`generated_kin::trig`) against libm's `f64::sin_cos`, and
//! its exact libm behaviour outside the reduced range; a timing beside libm (ignored).
//!
//! Error measure: the **ulp distance** of two `f64` is the difference of their bit patterns read
//! as ordered integers (`ord` below: non-negative patterns as they are, negative ones mirrored
//! below zero, so `-0.0` and `+0.0` are both 0 and neighbouring doubles differ by 1 across the
//! whole line, subnormals included). It is measured *strictly*, also where the result is near
//! zero (`sin` near `k*pi`, `cos` near `(k + 1/2)*pi`): there one ulp of the result is far
//! smaller than one ulp of the argument, and a common relaxation is an absolute tolerance
//! `|a - b| <= ulp(x)`. No such relaxation is applied or needed: the range reduction carries
//! `pi/2` to 152 bits, so even `cos(45.553093477052) ~ 6.2e-19` (the double closest to a multiple
//! of `pi/2` below `1e5`) is within an ulp of libm. `Stats::abs_scaled` reports the relaxed
//! figure anyway (the error in units of `ulp(max(1, |x|))`, the argument's scale) for comparison.
//!
//! `accuracy_quick` runs in every `cargo test` (about 2 million angles, ~3 s in debug);
//! `accuracy_full` (about 6.7 million, under 1 s in release) is ignored in debug builds and runs
//! with
//!
//! ```text
//! cargo test --release -p generated-kin --test trig -- --nocapture
//! ```
//!
//! The timing: `cargo test --release -p generated-kin --test trig -- --ignored --nocapture`.

// Tests index arrays in lock-step and fail loudly.
#![allow(clippy::needless_range_loop, clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;
use std::time::Instant;

use generated_kin::rng::XorShift;
use generated_kin::trig::{
    REDUCTION_LIMIT, sin_cos_array, sin_cos_array_f32, sin_cos_f64x4, sin_cos_f64x8, sin_cos_slice,
};

// ---------------------------------------------------------------------------------------------
// Measure and generators
// ---------------------------------------------------------------------------------------------

/// The bit pattern as an ordered integer: monotone in the value, `-0.0` and `+0.0` both 0.
fn ord(v: f64) -> i128 {
    let b = v.to_bits();
    let mag = i128::from(b & !(1u64 << 63));
    if b >> 63 == 1 { -mag } else { mag }
}

/// Ulp distance of two doubles (see the file doc); 0 for two NaNs, huge for one NaN.
fn ulps(a: f64, b: f64) -> u64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0,
        (false, false) => u64::try_from((ord(a) - ord(b)).abs()).unwrap_or(u64::MAX),
        _ => u64::MAX,
    }
}

/// The same for `f32`.
fn ulps32(a: f32, b: f32) -> u64 {
    let o = |v: f32| {
        let b = v.to_bits();
        let mag = i64::from(b & !(1u32 << 31));
        if b >> 31 == 1 { -mag } else { mag }
    };
    if a.is_nan() || b.is_nan() {
        return if a.is_nan() && b.is_nan() {
            0
        } else {
            u64::MAX
        };
    }
    (o(a) - o(b)).unsigned_abs()
}

/// The spacing of doubles at `|v|`.
fn ulp_of(v: f64) -> f64 {
    let v = v.abs();
    f64::from_bits(v.to_bits() + 1) - v
}

/// Steps `x` by `d` representable doubles (`d` may be negative).
fn step(x: f64, d: i64) -> f64 {
    let o = ord(x) + i128::from(d);
    let mag = u64::try_from(o.abs()).unwrap();
    if o < 0 {
        f64::from_bits(mag | (1u64 << 63))
    } else {
        f64::from_bits(mag)
    }
}

/// The double nearest `k * pi/2`, to within an ulp (double-double product with a two-part
/// `pi/2`; `step` around it then covers the nearest for certain).
fn near_k_pi_2(k: i64) -> f64 {
    const HI: f64 = FRAC_PI_2;
    const LO: f64 = 6.123_233_995_736_766e-17; // pi/2 - HI
    let kf = k as f64;
    let p = kf * HI;
    let err = kf.mul_add(HI, -p); // exact
    p + (err + kf * LO)
}

// ---------------------------------------------------------------------------------------------
// Accumulated errors
// ---------------------------------------------------------------------------------------------

#[derive(Default)]
struct Stats {
    n: usize,
    sin_max: u64,
    cos_max: u64,
    sin_worst: f64,
    cos_worst: f64,
    /// Counts of 0, 1, 2 and more ulp, sin and cos together.
    hist: [usize; 4],
    /// The relaxed measure: max |kernel - libm| / ulp(max(1, |x|)).
    abs_scaled: f64,
}

impl Stats {
    /// Evaluates `xs` seven at a time (the 7-joint call the kinematics make, one padded 8-lane
    /// vector) and the remainder through `sin_cos_slice`, and compares with libm.
    fn check(&mut self, xs: &[f64]) {
        let mut s = vec![0.0; xs.len()];
        let mut c = vec![0.0; xs.len()];
        let chunks = xs.len() / 7;
        for i in 0..chunks {
            let x: [f64; 7] = xs[7 * i..7 * i + 7].try_into().unwrap();
            let (si, ci) = sin_cos_array(&x);
            s[7 * i..7 * i + 7].copy_from_slice(&si);
            c[7 * i..7 * i + 7].copy_from_slice(&ci);
        }
        sin_cos_slice(
            &xs[7 * chunks..],
            &mut s[7 * chunks..],
            &mut c[7 * chunks..],
        );
        for i in 0..xs.len() {
            self.add(xs[i], s[i], c[i]);
        }
    }

    fn add(&mut self, x: f64, s: f64, c: f64) {
        let (ls, lc) = x.sin_cos();
        let (us, uc) = (ulps(s, ls), ulps(c, lc));
        self.n += 1;
        if us > self.sin_max {
            self.sin_max = us;
            self.sin_worst = x;
        }
        if uc > self.cos_max {
            self.cos_max = uc;
            self.cos_worst = x;
        }
        self.hist[us.min(3) as usize] += 1;
        self.hist[uc.min(3) as usize] += 1;
        let scale = ulp_of(x.abs().max(1.0));
        let rel = ((s - ls).abs().max((c - lc).abs())) / scale;
        if rel > self.abs_scaled {
            self.abs_scaled = rel;
        }
    }

    fn merge(&mut self, o: &Stats) {
        self.n += o.n;
        if o.sin_max > self.sin_max {
            (self.sin_max, self.sin_worst) = (o.sin_max, o.sin_worst);
        }
        if o.cos_max > self.cos_max {
            (self.cos_max, self.cos_worst) = (o.cos_max, o.cos_worst);
        }
        for i in 0..4 {
            self.hist[i] += o.hist[i];
        }
        self.abs_scaled = self.abs_scaled.max(o.abs_scaled);
    }

    fn report(&self, name: &str) {
        eprintln!(
            "{name}: {} angles, max ulp vs libm: sin {} (x = {:e}), cos {} (x = {:e}); \
             ulp counts 0/1/2/>2: {:?}; relaxed |err|/ulp(max(1,|x|)) max {:.3}",
            self.n,
            self.sin_max,
            self.sin_worst,
            self.cos_max,
            self.cos_worst,
            self.hist,
            self.abs_scaled
        );
    }

    fn assert_within(&self, name: &str, max_ulp: u64) {
        self.report(name);
        assert!(
            self.sin_max <= max_ulp && self.cos_max <= max_ulp,
            "{name}: sin {} ulp at x = {:e} ({:?}), cos {} ulp at x = {:e} ({:?}); allowed {max_ulp}",
            self.sin_max,
            self.sin_worst,
            self.sin_worst.to_bits(),
            self.cos_max,
            self.cos_worst,
            self.cos_worst.to_bits()
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Point sets
// ---------------------------------------------------------------------------------------------

/// `n` points evenly over `[lo, hi]`, each nudged by a random fraction of the spacing so that the
/// grid does not sit on round numbers.
fn grid(lo: f64, hi: f64, n: usize, rng: &mut XorShift) -> Vec<f64> {
    let h = (hi - lo) / n as f64;
    (0..n)
        .map(|i| lo + h * (i as f64 + rng.next_f64()))
        .collect()
}

/// For every `k` with `|k * pi/2| <= 1e5`, positive and negative: the double nearest `k*pi/2`
/// and its `neighbours` neighbours either side (where `sin` or `cos` cancels to a tiny result),
/// plus `k*pi/2 + d` for a few moderate offsets `d`.
fn near_multiples(neighbours: i64, offsets: &[f64]) -> Vec<f64> {
    let kmax = (REDUCTION_LIMIT / FRAC_PI_2) as i64;
    let mut v = Vec::new();
    for k in -kmax..=kmax {
        let x = near_k_pi_2(k);
        for d in -neighbours..=neighbours {
            v.push(step(x, d));
        }
        for &d in offsets {
            v.push(x + d);
            v.push(x - d);
        }
    }
    v.retain(|x| x.abs() <= REDUCTION_LIMIT);
    v
}

/// `n` random angles: a quarter uniform on `[-1e5, 1e5]`, a quarter on `[-pi, pi]` (joint
/// ranges), a quarter on `[-4pi, 4pi]`, a quarter log-uniform in magnitude over `[1e-300, 1e5]`
/// with random sign (tiny angles, subnormal squares).
fn random(n: usize, rng: &mut XorShift) -> Vec<f64> {
    (0..n)
        .map(|i| match i % 4 {
            0 => rng.uniform(-REDUCTION_LIMIT, REDUCTION_LIMIT),
            1 => rng.uniform(-PI, PI),
            2 => rng.uniform(-4.0 * PI, 4.0 * PI),
            _ => {
                let e = rng.uniform(-300.0, 5.0);
                let x = 10f64.powf(e).min(REDUCTION_LIMIT);
                if rng.next_u64() & 1 == 1 { -x } else { x }
            }
        })
        .collect()
}

fn run_accuracy(name: &str, dense: usize, fine: usize, neighbours: i64, rand: usize) {
    let mut rng = XorShift::new(0x9E37_79B9_7F4A_7C15);
    let t0 = Instant::now();
    let offsets = [1e-12, 1e-9, 1e-6, 1e-3];
    let sets: [(&str, Vec<f64>); 4] = [
        (
            "dense [-1e5, 1e5]",
            grid(-REDUCTION_LIMIT, REDUCTION_LIMIT, dense, &mut rng),
        ),
        (
            "fine [-4pi, 4pi]",
            grid(-4.0 * PI, 4.0 * PI, fine, &mut rng),
        ),
        ("near k*pi/2", near_multiples(neighbours, &offsets)),
        ("random", random(rand, &mut rng)),
    ];
    let mut all = Stats::default();
    for (set, xs) in &sets {
        let mut st = Stats::default();
        st.check(xs);
        st.report(&format!("{name} / {set}"));
        all.merge(&st);
    }
    all.assert_within(name, 2);
    eprintln!("{name}: {:.2} s", t0.elapsed().as_secs_f64());
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

/// Within 2 ulp of libm (observed: 1) on a reduced set: 300k dense, 100k fine, every multiple of
/// pi/2 with one neighbour each side and four offsets, 200k random.
#[test]
fn accuracy_quick() {
    run_accuracy("quick", 300_000, 100_000, 1, 200_000);
}

/// The full set: 2M dense over [-1e5, 1e5], 1M fine over [-4pi, 4pi], every multiple of pi/2
/// with 8 neighbours each side and four offsets (about 2.5M), 500k random. Release only:
/// `cargo test --release -p generated-kin --test trig -- --nocapture`.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug; run with cargo test --release -p generated-kin --test trig"
)]
fn accuracy_full() {
    run_accuracy("full", 2_000_000, 1_000_000, 8, 500_000);
}

/// Beyond the reduced range, and for non-finite angles, each lane is libm's own result, bit for
/// bit (NaN for NaN and +-inf); in-range lanes of the same vector are unaffected.
#[test]
fn fallback_is_libm() {
    let big = [
        f64::from_bits(REDUCTION_LIMIT.to_bits() + 1),
        -f64::from_bits(REDUCTION_LIMIT.to_bits() + 1),
        1e6,
        -3.0e7,
        1e22,
        1e300,
        f64::MAX,
        -f64::MAX,
    ];
    let (s, c) = sin_cos_array(&big);
    for i in 0..big.len() {
        let (ls, lc) = big[i].sin_cos();
        assert_eq!(s[i].to_bits(), ls.to_bits(), "sin({:e})", big[i]);
        assert_eq!(c[i].to_bits(), lc.to_bits(), "cos({:e})", big[i]);
    }
    for x in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos_array(&[0.5, x, 1.5]);
        assert!(s[1].is_nan() && c[1].is_nan(), "{x}");
        assert!(x.sin().is_nan() && x.cos().is_nan());
        assert!(ulps(s[0], 0.5f64.sin()) <= 1 && ulps(c[2], 1.5f64.cos()) <= 1);
    }
    // Mixed lanes in 8- and 4-lane vectors.
    let x = [
        1.0,
        1e9,
        -2.0,
        f64::NAN,
        3.0,
        -1e12,
        4.0,
        5.0,
        1e5,
        -1e5,
        6.0,
    ];
    let (s, c) = sin_cos_array(&x);
    for i in 0..x.len() {
        let (ls, lc) = x[i].sin_cos();
        if x[i].abs() > REDUCTION_LIMIT {
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (ls.to_bits(), lc.to_bits())
            );
        } else if x[i].is_nan() {
            assert!(s[i].is_nan() && c[i].is_nan());
        } else {
            assert!(ulps(s[i], ls) <= 1 && ulps(c[i], lc) <= 1, "x = {}", x[i]);
        }
    }
}

/// The doubles closest to a multiple of pi/2 below 1e5 (found with 300-bit arithmetic over every
/// multiple): there `sin` or `cos` cancels to about 1e-18, the hardest case for the reduction.
#[test]
fn worst_cases_of_the_reduction() {
    // x, and the exact |x - k*pi/2|.
    let worst = [
        (45.553093477052, 6.189806365883577e-19),  // k = 29
        (91.106186954104, 1.2379612731767154e-18), // k = 58
        (182.212373908208, 2.475922546353431e-18), // k = 116
        (364.424747816416, 4.951845092706862e-18), // k = 232
        (std::f64::consts::FRAC_PI_2, 6.123233995736766e-17), // k = 1
    ];
    for (x, r) in worst {
        for x in [x, -x] {
            let (s, c) = sin_cos_array(&[x]);
            let (ls, lc) = x.sin_cos();
            let tiny = if s[0].abs() < c[0].abs() { s[0] } else { c[0] };
            assert!(
                (tiny.abs() - r).abs() <= 1e-15 * r,
                "x = {x}: {tiny:e} vs {r:e}"
            );
            assert!(ulps(s[0], ls) <= 1 && ulps(c[0], lc) <= 1, "x = {x}");
        }
    }
}

/// Signed zeros and tiny angles: sin(+-0) = +-0 exactly, cos = 1; subnormals give sin x = x.
#[test]
fn zeros_and_tiny() {
    let x = [0.0, -0.0, 5e-324, -5e-324, 1e-310, -2.2e-308, 1e-20, -1e-9];
    let (s, c) = sin_cos_array(&x);
    for i in 0..x.len() {
        let (ls, lc) = x[i].sin_cos();
        assert_eq!(s[i].to_bits(), ls.to_bits(), "sin({:e})", x[i]);
        assert_eq!(c[i].to_bits(), lc.to_bits(), "cos({:e})", x[i]);
    }
    assert_eq!(s[1].to_bits(), (-0.0f64).to_bits());
}

/// Every array length up to 20 (8-lane vectors, a padded 8- or 4-lane tail) and the slice entry
/// point give the same lanes as the vector kernels themselves.
#[test]
fn lengths_and_entry_points() {
    fn one<const N: usize>(rng: &mut XorShift) {
        let x: [f64; N] = core::array::from_fn(|_| rng.uniform(-10.0, 10.0));
        let (s, c) = sin_cos_array(&x);
        let (mut s2, mut c2) = (vec![0.0; N], vec![0.0; N]);
        sin_cos_slice(&x, &mut s2, &mut c2);
        for i in 0..N {
            let (ls, lc) = x[i].sin_cos();
            assert!(
                ulps(s[i], ls) <= 1 && ulps(c[i], lc) <= 1,
                "N = {N}, i = {i}"
            );
            assert_eq!((s[i], c[i]), (s2[i], c2[i]));
            let (v8s, v8c) = sin_cos_f64x8(wide::f64x8::splat(x[i]));
            let (v4s, v4c) = sin_cos_f64x4(wide::f64x4::splat(x[i]));
            assert_eq!((v8s.to_array()[i % 8], v8c.to_array()[i % 8]), (s[i], c[i]));
            assert_eq!((v4s.to_array()[i % 4], v4c.to_array()[i % 4]), (s[i], c[i]));
        }
    }
    let mut rng = XorShift::new(7);
    let _ = sin_cos_array::<0>(&[]);
    one::<1>(&mut rng);
    one::<2>(&mut rng);
    one::<3>(&mut rng);
    one::<4>(&mut rng);
    one::<5>(&mut rng);
    one::<6>(&mut rng);
    one::<7>(&mut rng);
    one::<8>(&mut rng);
    one::<9>(&mut rng);
    one::<12>(&mut rng);
    one::<13>(&mut rng);
    one::<16>(&mut rng);
    one::<17>(&mut rng);
    one::<20>(&mut rng);
}

#[test]
#[should_panic(expected = "output lengths")]
fn slice_length_mismatch_panics() {
    let mut s = [0.0; 2];
    let mut c = [0.0; 3];
    sin_cos_slice(&[1.0, 2.0, 3.0], &mut s, &mut c);
}

/// The f32 version: within 1 ulp of the correctly rounded value (f64 libm rounded to f32), and
/// within 2 ulp of libm's own `f32::sin_cos`.
#[test]
fn f32_version() {
    let mut rng = XorShift::new(11);
    let (mut max_ref, mut max_libm) = (0u64, 0u64);
    let mut xs: Vec<f32> = (0..70_000)
        .map(|i| match i % 2 {
            0 => rng.uniform(-1e5, 1e5) as f32,
            _ => rng.uniform(-7.0, 7.0) as f32,
        })
        .collect();
    xs.extend([0.0, -0.0, 1e-40, f32::MIN_POSITIVE, 1e5, -1e5]);
    for ch in xs.chunks_exact(7) {
        let x: [f32; 7] = ch.try_into().unwrap();
        let (s, c) = sin_cos_array_f32(&x);
        for i in 0..7 {
            let (rs, rc) = f64::from(x[i]).sin_cos();
            let (ls, lc) = x[i].sin_cos();
            max_ref = max_ref
                .max(ulps32(s[i], rs as f32))
                .max(ulps32(c[i], rc as f32));
            max_libm = max_libm.max(ulps32(s[i], ls)).max(ulps32(c[i], lc));
        }
    }
    let (s, c) = sin_cos_array_f32(&[f32::NAN, f32::INFINITY, 1e30]);
    assert!(s[0].is_nan() && c[0].is_nan() && s[1].is_nan() && c[1].is_nan());
    assert_eq!(s[2], f64::from(1e30f32).sin() as f32);
    assert_eq!(c[2], f64::from(1e30f32).cos() as f32);
    eprintln!("f32: max ulp vs f64-rounded {max_ref}, vs libm f32 {max_libm}");
    assert!(max_ref <= 1 && max_libm <= 2, "{max_ref} {max_libm}");
}

/// Time per 7-angle call, this module against 7 calls of libm's `sin_cos` (median of 21 passes
/// over 10,000 random joint configurations in [-pi, pi], outputs kept alive).
///
/// `cargo test --release -p generated-kin --test trig -- --ignored --nocapture`
/// (add `RUSTFLAGS="-C target-cpu=native"` and a separate `--target-dir` for the AVX-512/FMA
/// figure).
#[test]
#[ignore = "timing; run in release with --ignored --nocapture"]
fn timing() {
    type SinCos7 = ([f64; 7], [f64; 7]);
    #[inline(never)]
    fn fast(q: &[f64; 7]) -> SinCos7 {
        sin_cos_array(q)
    }
    #[inline(never)]
    fn libm(q: &[f64; 7]) -> SinCos7 {
        let mut s = [0.0; 7];
        let mut c = [0.0; 7];
        for i in 0..7 {
            (s[i], c[i]) = q[i].sin_cos();
        }
        (s, c)
    }
    fn time(f: fn(&[f64; 7]) -> SinCos7, qs: &[[f64; 7]]) -> (f64, f64) {
        let mut per = Vec::new();
        for _ in 0..21 {
            let t0 = Instant::now();
            for q in qs {
                black_box(f(black_box(q)));
            }
            per.push(t0.elapsed().as_nanos() as f64 / qs.len() as f64);
        }
        per.sort_by(f64::total_cmp);
        (per[per.len() / 2], per[0])
    }
    let mut rng = XorShift::new(42);
    let qs: Vec<[f64; 7]> = (0..10_000)
        .map(|_| core::array::from_fn(|_| rng.uniform(-PI, PI)))
        .collect();
    for _ in 0..2 {
        let (fm, fmin) = time(fast, &qs);
        let (lm, lmin) = time(libm, &qs);
        eprintln!(
            "7 angles: trig::sin_cos_array {fm:.1} ns (min {fmin:.1}), libm 7 x sin_cos {lm:.1} ns \
             (min {lmin:.1}), ratio {:.1}x",
            lm / fm
        );
    }
}
