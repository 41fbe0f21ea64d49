//! `atan2` for the closed forms' angles (the subproblems, the plans of `closed_form`, and
//! `ik::analytic`): about a third of libm's instructions (glibc's `atan2` is a correctly
//! rounded multi-stage algorithm, ~140 instructions a call, and Algorithm 1 calls it five
//! times a theta3 sample), within 2 ulp of it (unit tests below). No `std`: the fallback for
//! zeros, infinities and NaN is `crate::math::atan2` (the standard library's, or libm's).
//!
//! Method: with `m = min(|x|, |y|)` and `M = max(|x|, |y|)`, `atan(m / M)` in `[0, pi/4]` is
//! reduced to `|z| <= tan(pi/8)` by `atan(t) = pi/4 + atan((m - M) / (m + M))` when
//! `t = m / M > tan(pi/8)` (one division either way), evaluated by a minimax polynomial
//! `atan z ~ z - z^3 P(z^2)`, `P` of degree 10, then moved to the octant of `(x, y)` as
//! `pi/2 - r`, `pi - r` or `pi/2 + r`, the constant's low part added first (the order fdlibm's
//! `e_atan2.c` uses). Both arguments zero or infinite, or a NaN, go to the standard library.
//!
//! `P`'s coefficients were derived for this module, as those of [`crate::trig`]: the Remez
//! exchange algorithm for the weighted minimax fit of the *relative* error of `atan` on
//! `|z| <= 0.41422` (just above `tan(pi/8) = 0.414213...`), the leading coefficient rounded to
//! `f64` and the rest refitted with it fixed, then rounded. Max relative error of the rounded
//! polynomial (evaluated exactly): `2^-59.1`. The derivation is sketched at the end of this file.

use wide::f64x2;

#[cfg(feature = "std")]
use crate::subproblem::lanes::L as Lanes;

/// `atan(t) ~ t - t^3 (AT[0] + AT[1] t^2 + ... + AT[10] t^20)` on `|t| <= 0.41422` (minimax,
/// see the module doc), by their bit patterns.
const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_553D), //  3.33333333333331982562e-01
    f64::from_bits(0xBFC9_9999_9999_5867), // -1.99999999999536742790e-01
    f64::from_bits(0x3FC2_4924_922A_D415), //  1.42857142802001263471e-01
    f64::from_bits(0xBFBC_71C7_0E60_095C), // -1.11111107835346556438e-01
    f64::from_bits(0x3FB7_45CF_8DA9_A64E), //  9.09089775901971985927e-02
    f64::from_bits(0xBFB3_B111_8FBE_0EB0), // -7.69206024106618979630e-02
    f64::from_bits(0x3FB1_0EBB_6E7A_4A8A), //  6.66310448380419695358e-02
    f64::from_bits(0xBFAD_F0F3_8D07_A84E), // -5.84789380698827881977e-02
    f64::from_bits(0x3FA9_CD27_2513_E1AE), //  5.03933174858873650370e-02
    f64::from_bits(0xBFA3_7D4F_D22A_1988), // -3.80654281662372029338e-02
    f64::from_bits(0x3F92_5691_AF56_9CAC), //  1.79083598392508064334e-02
];
/// `pi/4`, `pi/2` and `pi`, each as the nearest double and the rest.
const PI_4: (f64, f64) = (
    f64::from_bits(0x3FE9_21FB_5444_2D18),
    f64::from_bits(0x3C81_A626_3314_5C07),
);
const PI_2: (f64, f64) = (
    f64::from_bits(0x3FF9_21FB_5444_2D18),
    f64::from_bits(0x3C91_A626_3314_5C07),
);
const PI: (f64, f64) = (
    f64::from_bits(0x4009_21FB_5444_2D18),
    f64::from_bits(0x3CA1_A626_3314_5C07),
);
/// `tan(pi/8)`, rounded down: either side of it the reduced argument is within the fit's
/// `|z| <= 0.41422`.
const TAN_PI_8: f64 = 0.414_213_562_373_095;

/// `atan2(y, x)` within 2 ulp of the standard library's; identical for zeros, infinities and
/// NaN: [`atan2_x2`]'s first lane.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let [r, _] = atan2_x2([y, y], [x, x]);
    r
}

/// The lanes of `atan2(y, x)` (`$lanes` the vector type), NaN where the standard library's
/// is to be taken (0/0, inf/inf, a NaN input).
macro_rules! atan2_lanes {
    ($lanes:ty, $y:expr, $x:expr) => {{
        type V = $lanes;
        let (yv, xv): (V, V) = ($y, $x);
        let (ax, ay) = (xv.abs(), yv.abs());
        let swap = ay.simd_gt(ax);
        let m = swap.select(ax, ay);
        let big = swap.select(ay, ax);
        let reduce = m.simd_gt(V::splat(TAN_PI_8) * big);
        let num = reduce.select(m - big, m);
        let den = reduce.select(m + big, big);
        let z = num / den;
        let z2 = z * z;
        let w = z2 * z2;
        let c = |i: usize| V::splat(AT[i]);
        // Odd and even coefficients separately (two shorter dependency chains).
        let s1 = z2 * (c(0) + w * (c(2) + w * (c(4) + w * (c(6) + w * (c(8) + w * c(10))))));
        let s2 = w * (c(1) + w * (c(3) + w * (c(5) + w * (c(7) + w * c(9)))));
        let p = z * (s1 + s2);
        // a = atan(m / big) in [0, pi/4].
        let reduced = V::splat(PI_4.0) - ((p - V::splat(PI_4.1)) - z);
        let a = reduce.select(reduced, z - p);
        // The octant: a, pi/2 - a, pi - a or pi/2 + a, the constant's low part added first.
        let negative = xv.simd_lt(V::ZERO);
        let pick = |swapped: f64, behind: f64| {
            swap.select(
                V::splat(swapped),
                negative.select(V::splat(behind), V::ZERO),
            )
        };
        let (hi, lo) = (pick(PI_2.0, PI.0), pick(PI_2.1, PI.1));
        let a = (swap ^ negative).select(-a, a);
        // NaN from 0/0 or inf/inf (or a NaN input) stays NaN; one infinity alone gives z = 0
        // and the right multiple of pi/2.
        (hi + (a + lo)).copysign(yv)
    }};
}
/// [`atan2`] of two pairs at once, each lane as the one-pair function computes it.
///
/// Without branches on the common path: the octant and the reduction are lane selects (masks),
/// since the plans' angles fall in every octant at random and a branch on them mispredicts
/// about half the time (a scalar form with `if`s cost the UR5's all-branch solve 42
/// mispredictions a pose, about a sixth of its time). A NaN lane goes to the standard
/// library's `atan2`.
#[inline]
pub(crate) fn atan2_x2(y: [f64; 2], x: [f64; 2]) -> [f64; 2] {
    let r = atan2_lanes!(f64x2, f64x2::from(y), f64x2::from(x)).to_array();
    if r.iter().any(|r| r.is_nan()) {
        return nan_lanes(r, y, x);
    }
    r
}

/// [`atan2_x2`] of the plans' lanes (`subproblem::lanes::L`).
#[cfg(feature = "std")]
#[inline]
pub(crate) fn atan2_lanes(y: Lanes, x: Lanes) -> Lanes {
    let r = atan2_lanes!(Lanes, y, x);
    if r.is_nan().any() {
        return Lanes::from(nan_lanes(r.to_array(), y.to_array(), x.to_array()));
    }
    r
}

/// The lanes of `r` that are NaN replaced by the standard library's `atan2`.
#[cold]
fn nan_lanes<const L: usize>(mut r: [f64; L], y: [f64; L], x: [f64; L]) -> [f64; L] {
    for ((r, y), x) in r.iter_mut().zip(y).zip(x) {
        if r.is_nan() {
            *r = crate::math::atan2(y, x);
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::atan2;
    use crate::rng::XorShift;

    /// Distance in units in the last place (both finite, same sign or zero).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn within_two_ulp_of_std() {
        let mut rng = XorShift::new(11);
        let mut worst = (0, 0.0, 0.0);
        let mut check = |y: f64, x: f64| {
            let (a, b) = (atan2(y, x), y.atan2(x));
            let d = ulps(a, b);
            if d > worst.0 {
                worst = (d, y, x);
            }
        };
        for _ in 0..1_000_000 {
            // Uniform directions (the closed form's unit vectors) ...
            let t = rng.uniform(-4.0, 4.0);
            let r = rng.uniform(0.0, 2.0);
            check(r * t.sin(), r * t.cos());
            // ... and magnitudes over many decades, near the axes and the diagonals.
            let (e1, e2) = (rng.uniform(-300.0, 300.0), rng.uniform(-20.0, 20.0));
            let y = 10f64.powf(e1) * rng.uniform(-1.0, 1.0);
            check(y, y * 10f64.powf(e2));
            check(y, -y * (1.0 + rng.uniform(-1e-8, 1e-8)));
            check(y, y * rng.uniform(0.41, 0.42));
        }
        eprintln!(
            "atan2: worst {} ulp at atan2({:e}, {:e})",
            worst.0, worst.1, worst.2
        );
        assert!(
            worst.0 <= 2,
            "{} ulp at atan2({:e}, {:e})",
            worst.0,
            worst.1,
            worst.2
        );
    }

    /// The pair form gives each lane the one-pair result, bit for bit (mixed octants, NaN and
    /// infinite lanes beside finite ones).
    #[test]
    fn pairs_are_lanes() {
        let mut rng = XorShift::new(12);
        let v = [
            0.0,
            -0.0,
            1.0,
            -3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for i in 0..200_000 {
            let mut r = || {
                if i % 10 == 0 {
                    v[(rng.uniform(0.0, 7.0) as usize).min(6)]
                } else {
                    rng.uniform(-2.0, 2.0)
                }
            };
            let (y, x) = ([r(), r()], [r(), r()]);
            let pair = super::atan2_x2(y, x);
            for k in 0..2 {
                let one = atan2(y[k], x[k]);
                let std = y[k].atan2(x[k]);
                assert!(
                    pair[k].to_bits() == one.to_bits() || (pair[k].is_nan() && one.is_nan()),
                    "{y:?} {x:?}"
                );
                assert!(ulps(one, std) <= 2 || (one.is_nan() && std.is_nan()));
            }
        }
    }

    #[test]
    fn constants() {
        use core::f64::consts;
        assert_eq!(super::PI_4.0, consts::FRAC_PI_4);
        assert_eq!(super::PI_2.0, consts::FRAC_PI_2);
        assert_eq!(super::PI.0, consts::PI);
        assert_eq!(super::PI.1, 2.0 * super::PI_2.1);
        // Near the Taylor coefficients 1/3, -1/5, 1/7 (a typo in a bit pattern would show).
        assert!((super::AT[0] - 1.0 / 3.0).abs() < 1e-14);
        assert!((super::AT[1] + 0.2).abs() < 1e-11);
        assert!((super::AT[2] - 1.0 / 7.0).abs() < 1e-9);
    }

    #[test]
    fn special_values_as_std() {
        let v = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-310,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &y in &v {
            for &x in &v {
                let (a, b) = (atan2(y, x), y.atan2(x));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "{y} {x}"
                );
            }
        }
    }
}

// How `AT` was derived (Python with mpmath at 256 bits; run once, not at build time).
//
// With `w = z^2`, fit `p(w)` of degree 10 to `f(w) = (z - atan z) / z^3` (by its series
// `1/3 - w/5 + w^2/7 - ...`, no cancellation near 0) on `w in [0, 0.41422^2]`, minimising
// `max |r(w) (p(w) - f(w))|` with `r(w) = z^3 / atan z`, so that `r (p - f)` is the relative
// error of `z - z^3 p(z^2)`. Remez exchange: solve the 12x12 system
// `sum_j c_j w_i^j + (-1)^i E / r(w_i) = f(w_i)` at 12 reference points (Chebyshev to start),
// move them to the alternating extrema of the error on a grid of 3000 points, 15 steps.
// Then `c_0` is rounded to f64 and `c_1..c_10` refitted the same way to
// `(f(w) - c_0) / w` with weight `r(w) w`, and rounded: 2^-59.1 on a grid of 4000 points.
