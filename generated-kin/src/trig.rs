//! Fast, accurate `sin` and `cos` of many angles at once (SIMD lanes across the angles).
//!
//! The emitted kinematics need `(sin q_i, cos q_i)` for every joint angle before any algebra can
//! start; through libm that is about 130 ns for a 7-joint arm, more than the algebra itself. This
//! module evaluates all the angles together in [`wide`] SIMD lanes (8 or 4 `f64` per vector, one
//! angle per lane), branch-free in the common case:
//!
//! 1. **Range reduction** `x = n * pi/2 + r`, `|r| <= pi/4` (Cody & Waite, *Software Manual for
//!    the Elementary Functions*, 1980). `n = round(x * 2/pi)` is formed with the `1.5 * 2^52`
//!    trick, which also leaves `n mod 4` in the low mantissa bits. `pi/2` is split into three
//!    33-bit parts `P1 + P2 + P3` (so `n * Pk` is exact for `|n| < 2^20`) and a 53-bit tail `P4`:
//!    152 bits in all. Three parts (119 bits) are not enough on `|x| <= 1e5`: the double
//!    closest to a multiple of `pi/2` there is `x = 45.553093477052` (`29 * pi/2`, distance
//!    `6.2e-19 = 2^-60.5`), so `r` needs an absolute error near `2^-113` to be good to an ulp.
//!    The subtractions are error-free transformations (Dekker's Fast2Sum, 1971), giving `r` as
//!    an unevaluated pair `hi + lo` good to about `2^-104` relative (better than `2^-135`
//!    absolute where `r` is tiny); `lo` is carried into the
//!    polynomials (`sin(hi + lo) ~ sin hi + lo cos hi`, as fdlibm's `__kernel_sin(x, y)` does).
//!
//!    **Where the target has FMA** (`cfg(target_feature = "fma")`, e.g. `-C target-cpu=native`)
//!    the reduction is three fused steps instead, with `pi/2` in three 53-bit parts
//!    `Q0 + Q1 + Q2` (159 bits): `a = x - n Q0` is exact (its exact value is a multiple of
//!    `ulp(Q0) = 2^-52`, or of `ulp(x)` below 1, and smaller than 1 in size), `b = a - n Q1` and
//!    `r = b - n Q2` are each rounded once. Where `r` is tiny, `a` and `n Q1` nearly cancel and
//!    `b` is exact too, so `r` keeps its full relative precision at the worst case above; elsewhere
//!    `r` is good to about an ulp, and no `lo` is carried. That is 4 fused operations and 1 add
//!    where the unfused reduction takes 5 multiplies and 9 adds, and about 4 more operations for
//!    `lo` in the polynomials; measured
//!    (tests/trig.rs `timing`, native build, Zen 4): 7 angles in 12.1 ns instead of 14.3. Both
//!    stay within 1 ulp of libm (below); the fused one is off by that ulp more often (10.7 % of
//!    the results of the full grid against 1.6 %).
//! 2. **Polynomials** on `[-pi/4, pi/4]`, in `z = r^2`: `sin r = r + r^3 S(z)` (odd, degree 13)
//!    and `cos r = 1 - z/2 + z^2 C(z)` (even, degree 14), with `S` and `C` of degree 5. The
//!    coefficients were derived for this module by the Remez exchange algorithm (E. Ya. Remez,
//!    1934; see J.-M. Muller, *Elementary Functions: Algorithms and Implementation*, ch. 3), as a
//!    weighted minimax fit of the *relative* error of `sin` and `cos`; the same method and degrees
//!    as fdlibm's `k_sin.c`/`k_cos.c` and Cephes. Then the leading coefficient of each was rounded
//!    to `f64` and the rest refitted with it fixed (a one-step form of the sequential rounding in
//!    Brisebarre, Muller & Tisserand, 2006). Max relative error of the rounded polynomials
//!    (evaluated exactly): `sin` `2^-57.8`, `cos` `2^-63.8`. The derivation (mpmath, 256 bits) is
//!    sketched at the end of this file. `1 - z/2` is summed with its rounding error recovered, as
//!    in fdlibm's `__kernel_cos`. The polynomials are evaluated in Estrin form (shorter
//!    dependency chain) with `mul_add`, which is one fused instruction where the target has FMA
//!    and a multiply and an add otherwise.
//! 3. **Quadrant** from `n mod 4`: swap `sin`/`cos` by a lane mask and flip signs with a bit XOR.
//!
//! For batches, where each of the `N` joints is a whole vector of configurations,
//! [`sin_cos_f64x8_array`] and [`sin_cos_f64x4_array`] run `N` kernels with every step written
//! once for all `N` vectors, so the compiler interleaves `N` independent chains (a loop over the
//! one-vector kernel kept one kernel at a time: `batch::fk_jacobian_batch_soa` went from 18.8 to
//! 16.9 ns per configuration with AVX-512). Lane by lane the operations are the same, so the
//! results are bitwise those of [`sin_cos_f64x8`], which is the array kernel with `N = 1`.
//!
//! Lanes with `|x| > 1e5` ([`REDUCTION_LIMIT`]) or non-finite `x` are recomputed with libm's
//! [`f64::sin_cos`] after the vector pass (one well-predicted branch per vector), so huge angles
//! get libm's full reduction and `NaN`/`inf` give `NaN` exactly as libm does.
//!
//! Accuracy (tests/trig.rs, dense grids, every multiple of `pi/2` up to `1e5` and its
//! neighbours, random samples): within 1 ulp of libm for both `sin` and `cos` on
//! `|x| <= 1e5`, with either reduction; the claim asserted is 2 ulp. CI runs the tests both in
//! the portable build and with `-C target-cpu=native` (README), so both reductions are checked.

use wide::{f64x4, f64x8, u64x4, u64x8};

/// Largest `|x|` handled by the vector reduction; beyond it (and for `NaN`, `inf`) each lane
/// falls back to libm's [`f64::sin_cos`].
pub const REDUCTION_LIMIT: f64 = 1.0e5;

/// `2/pi` rounded to `f64`.
const FRAC_2_PI: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// `1.5 * 2^52`: adding it rounds to an integer and leaves that integer in the low bits.
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// `pi/2` in four parts: three of 33 significant bits (exact products with `|n| < 2^20`), and
/// the 53-bit tail. `P1 + P2 + P3 + P4` differs from `pi/2` by `7.4e-49`.
#[cfg(not(target_feature = "fma"))]
const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000); // 0x1.921fb544p+0
#[cfg(not(target_feature = "fma"))]
const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000); // 0x1.0b4611a6p-34
#[cfg(not(target_feature = "fma"))]
const P3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000); // 0x1.3198a2ep-69
#[cfg(not(target_feature = "fma"))]
const P4: f64 = f64::from_bits(0x397B_839A_2520_49C1); // 0x1.b839a252049c1p-104

/// `S(z)`, `sin r ~ r + r^3 S(r^2)`: coefficients of `z^0 .. z^5` (minimax, see the module doc).
const S: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5548), // -0x1.5555555555548p-3
    f64::from_bits(0x3F81_1111_1110_F730), //  0x1.111111110f730p-7
    f64::from_bits(0xBF2A_01A0_19BE_9318), // -0x1.a01a019be9318p-13
    f64::from_bits(0x3EC7_1DE3_5553_CAF4), //  0x1.71de35553caf4p-19
    f64::from_bits(0xBE5A_E5E4_B937_D056), // -0x1.ae5e4b937d056p-26
    f64::from_bits(0x3DE5_D8B5_A8F3_63F1), //  0x1.5d8b5a8f363f1p-33
];

/// `C(z)`, `cos r ~ 1 - r^2/2 + r^4 C(r^2)`: coefficients of `z^0 .. z^5`.
const C: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554B), //  0x1.555555555554bp-5
    f64::from_bits(0xBF56_C16C_16C1_5015), // -0x1.6c16c16c15015p-10
    f64::from_bits(0x3EFA_01A0_19C8_F291), //  0x1.a01a019c8f291p-16
    f64::from_bits(0xBE92_7E4F_7F19_4E11), // -0x1.27e4f7f194e11p-22
    f64::from_bits(0x3E21_EE9D_BD1E_61D2), //  0x1.1ee9dbd1e61d2p-29
    f64::from_bits(0xBDA8_FA68_63DC_94B0), // -0x1.8fa6863dc94b0p-37
];

/// `pi/2` in three 53-bit parts for the fused reduction: `Q0` rounded to nearest, `Q1`
/// truncated (so that `Q2` is positive: `-(n Q2) + b` keeps the sign of `b = -0`), `Q2` rounded.
/// `Q0 + Q1 + Q2` differs from `pi/2` by `6.3e-49`.
#[cfg(target_feature = "fma")]
const Q: [f64; 3] = [
    f64::from_bits(0x3FF9_21FB_5444_2D18),
    f64::from_bits(0x3C91_A626_3314_5C06),
    f64::from_bits(0x394C_1CD1_2902_4E09),
];

const SIGN: u64 = 1 << 63;

/// Recomputes with libm the lanes the vector reduction does not cover. (Inlined: measured, an
/// out-of-line cold function made the vector code around it slower.)
#[inline(always)]
fn fix_lanes<const L: usize>(x: [f64; L], s: &mut [f64; L], c: &mut [f64; L]) {
    for i in 0..L {
        if x[i].is_nan() || x[i].abs() > REDUCTION_LIMIT {
            (s[i], c[i]) = crate::math::sin_cos(x[i]);
        }
    }
}

macro_rules! lane_kernel {
    ($(#[$doc:meta])* $name:ident, $(#[$adoc:meta])* $array:ident, $V:ident, $U:ident, $L:literal) => {
        $(#[$doc])*
        #[inline(always)]
        pub fn $name(x: $V) -> ($V, $V) {
            let ([s], [c]) = $array([x]);
            (s, c)
        }

        $(#[$adoc])*
        #[inline(always)]
        pub fn $array<const N: usize>(x: [$V; N]) -> ([$V; N], [$V; N]) {
            // Every step is written once for all `N` vectors (`m!`), so that the compiler sees
            // `N` independent chains it can interleave, instead of one kernel in a loop.
            macro_rules! m {
                ($i:ident => $e:expr) => {
                    core::array::from_fn::<_, N, _>(|$i| $e)
                };
            }
            let k = $V::splat;
            // n = round(x * 2/pi); the low bits of t's pattern are n mod 2^k (two's complement).
            let t: [$V; N] = m!(i => x[i].mul_add(k(FRAC_2_PI), k(ROUNDER)));
            let n: [$V; N] = m!(i => t[i] - k(ROUNDER));
            let q: [$U; N] = m!(i => t[i].to_bits());

            // r = x - n*pi/2.
            #[cfg(not(target_feature = "fma"))]
            let (s, lo) = {
                // As s + lo. Every n*Pk is exact, so is x - n*P1 (fused or not). The two
                // Fast2Sums are exact: either |a| >= |w2| (|b| >= |w3|), or the difference is
                // itself representable.
                let a: [$V; N] = m!(i => n[i].mul_neg_add(k(P1), x[i]));
                let w2: [$V; N] = m!(i => n[i] * k(P2));
                let w3: [$V; N] = m!(i => n[i] * k(P3));
                let w4: [$V; N] = m!(i => n[i] * k(P4));
                let b: [$V; N] = m!(i => a[i] - w2[i]);
                let e1: [$V; N] = m!(i => (a[i] - b[i]) - w2[i]);
                let s: [$V; N] = m!(i => b[i] - w3[i]);
                let e2: [$V; N] = m!(i => (b[i] - s[i]) - w3[i]);
                let lo: [$V; N] = m!(i => e2[i] + (e1[i] - w4[i]));
                (s, lo)
            };
            // Fused: x - n*Q0 is exact (module doc), then two more fused steps, each rounded
            // once; no correction term. This relies on `wide` fusing `mul_neg_add` wherever
            // `target_feature = "fma"` is set (it does for f64x2/x4/x8 in wide 1.7; the native
            // test run of CI would fail on the accuracy grid if that changed).
            #[cfg(target_feature = "fma")]
            let s = {
                let a: [$V; N] = m!(i => n[i].mul_neg_add(k(Q[0]), x[i]));
                let b: [$V; N] = m!(i => n[i].mul_neg_add(k(Q[1]), a[i]));
                let s: [$V; N] = m!(i => n[i].mul_neg_add(k(Q[2]), b[i]));
                s
            };

            let z: [$V; N] = m!(i => s[i] * s[i]);
            let z2: [$V; N] = m!(i => z[i] * z[i]);
            let hz: [$V; N] = m!(i => k(0.5) * z[i]);
            let ps: [$V; N] = m!(i => {
                let s01 = z[i].mul_add(k(S[1]), k(S[0]));
                let s23 = z[i].mul_add(k(S[3]), k(S[2]));
                let s45 = z[i].mul_add(k(S[5]), k(S[4]));
                z2[i].mul_add(z2[i].mul_add(s45, s23), s01)
            });
            let pc: [$V; N] = m!(i => {
                let c01 = z[i].mul_add(k(C[1]), k(C[0]));
                let c23 = z[i].mul_add(k(C[3]), k(C[2]));
                let c45 = z[i].mul_add(k(C[5]), k(C[4]));
                z2[i].mul_add(z2[i].mul_add(c45, c23), c01)
            });
            // 1 - z/2 is summed exactly as w + ((1 - w) - z/2). sin is written as s - (-...)
            // so that sin(-0) = -0: every term of the negated correction is +0 when x = +-0.
            let w: [$V; N] = m!(i => k(1.0) - hz[i]);
            let w_err: [$V; N] = m!(i => (k(1.0) - w[i]) - hz[i]);
            // sin(s + lo) ~ s + s*z*S(z) + lo*(1 - z/2), cos(s + lo) ~ (1 - z/2) + z^2*C(z) - s*lo.
            #[cfg(not(target_feature = "fma"))]
            let (sin_r, cos_r) = (
                m!(i => s[i] - (z[i] * s[i]).mul_neg_add(ps[i], hz[i].mul_sub(lo[i], lo[i]))),
                m!(i => w[i] + (w_err[i] + z2[i].mul_add(pc[i], -(s[i] * lo[i])))),
            );
            #[cfg(target_feature = "fma")]
            let (sin_r, cos_r) = (
                m!(i => s[i] - (z[i] * s[i]).mul_neg_add(ps[i], k(0.0))),
                m!(i => w[i] + z2[i].mul_add(pc[i], w_err[i])),
            );

            // Quadrant n mod 4: odd swaps sin and cos; sin flips sign for n mod 4 in {2, 3},
            // cos for n mod 4 in {1, 2}.
            let one = $U::splat(1);
            let sign = $U::splat(SIGN);
            let swap: [$V; N] = m!(i => $V::from_bits((q[i] & one).simd_eq(one)));
            let mut sin_x: [$V; N] = m!(i => {
                let sin_q = swap[i].select(cos_r[i], sin_r[i]);
                $V::from_bits(sin_q.to_bits() ^ ((q[i] << 62) & sign))
            });
            let mut cos_x: [$V; N] = m!(i => {
                let cos_q = swap[i].select(sin_r[i], cos_r[i]);
                $V::from_bits(cos_q.to_bits() ^ (((q[i] + one) << 62) & sign))
            });

            // One branch for all N vectors: are all their lanes in the reduced range? (Else every
            // vector goes through `fix_lanes`, which changes only the lanes out of range.)
            let mut in_range = x.map(|x| x.abs().simd_le(k(REDUCTION_LIMIT)));
            for i in 1..N {
                in_range[0] &= in_range[i];
            }
            if N > 0 && !in_range[0].all() {
                for i in 0..N {
                    let mut sa = sin_x[i].to_array();
                    let mut ca = cos_x[i].to_array();
                    fix_lanes::<$L>(x[i].to_array(), &mut sa, &mut ca);
                    sin_x[i] = $V::from(sa);
                    cos_x[i] = $V::from(ca);
                }
            }
            (sin_x, cos_x)
        }
    };
}

lane_kernel!(
    /// `(sin x, cos x)` lane by lane for 8 angles: within 1 ulp of libm on `|x| <= 1e5`, libm's
    /// own result beyond (see the module doc).
    sin_cos_f64x8,
    /// [`sin_cos_f64x8`] of each of `N` vectors, bitwise the same, with the `N` kernels written
    /// as independent chains the compiler can interleave (for batches: one vector per joint).
    sin_cos_f64x8_array,
    f64x8,
    u64x8,
    8
);

lane_kernel!(
    /// `(sin x, cos x)` lane by lane for 4 angles: within 1 ulp of libm on `|x| <= 1e5`, libm's
    /// own result beyond (see the module doc).
    sin_cos_f64x4,
    /// [`sin_cos_f64x4`] of each of `N` vectors, bitwise the same (see [`sin_cos_f64x8_array`]).
    sin_cos_f64x4_array,
    f64x4,
    u64x4,
    4
);

/// Fills `sin[i], cos[i]` with `sin x[i], cos x[i]`: 8-lane vectors, then one padded vector of
/// 8 or 4 lanes for the rest. Inlined so that for arrays all the bounds fold away.
#[inline(always)]
fn fill(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let len = x.len();
    let mut i = 0;
    while i + 8 <= len {
        let (s, c) = sin_cos_f64x8(f64x8::from(core::array::from_fn(|k| x[i + k])));
        sin[i..i + 8].copy_from_slice(&s.to_array());
        cos[i..i + 8].copy_from_slice(&c.to_array());
        i += 8;
    }
    let rest = len - i;
    if rest > 4 {
        let v = f64x8::from(core::array::from_fn(
            |k| if k < rest { x[i + k] } else { 0.0 },
        ));
        let (s, c) = sin_cos_f64x8(v);
        sin[i..].copy_from_slice(&s.to_array()[..rest]);
        cos[i..].copy_from_slice(&c.to_array()[..rest]);
    } else if rest > 0 {
        let v = f64x4::from(core::array::from_fn(
            |k| if k < rest { x[i + k] } else { 0.0 },
        ));
        let (s, c) = sin_cos_f64x4(v);
        sin[i..].copy_from_slice(&s.to_array()[..rest]);
        cos[i..].copy_from_slice(&c.to_array()[..rest]);
    }
}

/// `(sin x[i], cos x[i])` for all `N` angles at once, in SIMD lanes.
///
/// Within 1 ulp of libm's [`f64::sin_cos`] for `|x[i]| <= 1e5` ([`REDUCTION_LIMIT`]); beyond that,
/// and for `NaN`/`inf` (which give `NaN`), each such angle gets libm's own result.
///
/// Measured for 7 angles (tests/trig.rs, `timing`; 2-core Zen 4): 12.1 ns against 124 ns for 7
/// libm calls with `-C target-cpu=native` (one AVX-512 vector, the fused reduction), 31 ns
/// against 125 ns in the portable x86-64 build (SSE2).
///
/// ```
/// let q = [0.1, -2.0, 3.0, 1e4, 0.0, -0.0, 7.5];
/// let (s, c) = generated_kin::trig::sin_cos_array(&q);
/// for i in 0..q.len() {
///     assert!((s[i] - q[i].sin()).abs() <= 2.0 * f64::EPSILON * q[i].sin().abs());
///     assert!((c[i] - q[i].cos()).abs() <= 2.0 * f64::EPSILON * q[i].cos().abs());
/// }
/// ```
#[inline]
pub fn sin_cos_array<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    fill(x, &mut sin, &mut cos);
    (sin, cos)
}

/// [`sin_cos_array`] for `f32`: the angles are widened, evaluated in `f64` and rounded once, so
/// the results are within 1 ulp (`f32`) of the correctly rounded values.
#[inline]
pub fn sin_cos_array_f32<const N: usize>(x: &[f32; N]) -> ([f32; N], [f32; N]) {
    let (s, c) = sin_cos_array(&x.map(f64::from));
    (s.map(|v| v as f32), c.map(|v| v as f32))
}

/// [`sin_cos_array`] over slices of any length (for batches).
///
/// # Panics
/// If `sin` or `cos` is not as long as `x`.
pub fn sin_cos_slice(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    assert!(
        sin.len() == x.len() && cos.len() == x.len(),
        "sin_cos_slice: output lengths {} and {} differ from the input's {}",
        sin.len(),
        cos.len(),
        x.len()
    );
    fill(x, sin, cos);
}

// How the constants were derived (Python with mpmath at 256 bits; run once, not at build time).
//
// Split of pi/2: `trunc(v, bits)` keeps the leading `bits` significant bits of `v`:
//     rem = pi/2; P1 = trunc(rem, 33); rem -= P1; P2 = trunc(rem, 33); rem -= P2
//     P3 = trunc(rem, 33); rem -= P3; P4 = float(rem)            # residual 7.4e-49
// Worst case of the reduction: min over k = 1..63662 of |float(k*pi/2) - k*pi/2| is 6.19e-19
// at k = 29 (x = 45.553093477052).
//
// Remez exchange, weighted: approximate f(z) by a polynomial p of degree 5 on z in [0, (pi/4)^2]
// minimising max |w(z) (p(z) - f(z))|, with
//     sin: f(z) = (sin x - x)/x^3,        w(z) = x^3 / sin x      (x = sqrt z)
//     cos: f(z) = (cos x - 1 + z/2)/z^2,  w(z) = z^2 / cos x
// (f by its Taylor series, so there is no cancellation near 0), so that w*(p - f) is the
// relative error of the whole sin or cos. Each step solves the 7x7 system
//     sum_j c_j z_i^j + (-1)^i E / w(z_i) = f(z_i)   at the 7 reference points,
// then moves the reference to the 7 alternating extrema of the error (dense grid of 1500 points),
// starting from Chebyshev points; 12 steps converge to 6 digits of E. Then c_0 is rounded to f64
// and the other five refitted the same way for (f(z) - c_0)/z with weight w(z)*z, and rounded.
// Minimax relative errors: sin 2^-57.9 (2^-57.8 after rounding), cos 2^-64.0 (2^-63.8).
