//! The few 3-vector operations the subproblems (and the closed-form plans) need, the input checks (axes, scaling) and two
//! public helpers: [`rotate`] and [`wrap_angle`].

use core::f64::consts::{PI, TAU};

use crate::math;

/// A vector of the caller's frame.
pub type Vec3 = [f64; 3];

#[inline(always)]
pub(crate) const fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(crate) const fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub(crate) fn norm(a: &Vec3) -> f64 {
    math::sqrt(dot(a, a))
}

#[inline(always)]
pub(crate) const fn scaled(a: &Vec3, f: f64) -> Vec3 {
    [a[0] * f, a[1] * f, a[2] * f]
}

/// `a * x + b * y`.
#[inline(always)]
pub(super) fn combine(x: f64, a: &Vec3, y: f64, b: &Vec3) -> Vec3 {
    [
        x * a[0] + y * b[0],
        x * a[1] + y * b[1],
        x * a[2] + y * b[2],
    ]
}

/// The square root, correctly rounded as `f64::sqrt` is (IEEE 754 requires it), in `const`:
/// for a plan's constants, computed at compile time and equal to what the same code computes
/// at run time. By integers: `x = m 2^e` with `e` even, `sqrt(m 2^64)` by `u128::isqrt` has 59
/// bits, rounded to 53 to nearest (never a tie: a square root is never halfway between two
/// doubles).
pub(crate) const fn sqrt_const(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 || x == f64::INFINITY {
        return x;
    }
    let bits = x.to_bits();
    let mut biased = ((bits >> 52) & 0x7ff) as i64;
    let mut fraction = bits & ((1u64 << 52) - 1);
    if biased == 0 {
        // Subnormal: bring the leading bit to bit 52.
        let shift = fraction.leading_zeros() as i64 - 11;
        fraction <<= shift;
        biased = 1 - shift;
    }
    // x = m 2^e, m in [2^52, 2^53).
    let mut m = ((fraction & ((1u64 << 52) - 1)) | (1u64 << 52)) as u128;
    let mut e = biased - 1075;
    if e & 1 != 0 {
        m <<= 1;
        e -= 1;
    }
    let n = m << 64;
    let r = n.isqrt();
    // r in [2^58, 2^59): 53 bits and 6 to round away.
    let mut q = (r >> 6) as u64;
    let rest = (r & 63) as u64;
    if rest > 32 || (rest == 32 && r * r != n) {
        q += 1;
    }
    // sqrt(x) = r 2^((e - 64) / 2) = q 2^((e - 52) / 2).
    let mut exponent = (e - 52) / 2 + 52;
    if q == 1u64 << 53 {
        q >>= 1;
        exponent += 1;
    }
    f64::from_bits((((exponent + 1023) as u64) << 52) | (q & ((1u64 << 52) - 1)))
}

/// `|x|` (by the sign bit: no `std` needed).
#[inline(always)]
pub(crate) const fn abs(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !(1u64 << 63))
}

/// The larger of `a` and `b`, NaN if either is (`f64::max` drops a NaN operand, which would
/// hide it from the finiteness checks).
#[inline(always)]
pub(super) const fn max_or_nan(a: f64, b: f64) -> f64 {
    if b > a || b.is_nan() { b } else { a }
}

/// The largest absolute coordinate, NaN if one is NaN.
#[inline(always)]
pub(super) const fn max_abs(a: &Vec3) -> f64 {
    max_or_nan(max_or_nan(abs(a[0]), abs(a[1])), abs(a[2]))
}

/// The axis as a unit vector, `None` if it has a non-finite entry or is zero.
#[inline(always)]
pub(super) fn unit_axis(k: &Vec3) -> Option<Vec3> {
    let n2 = dot(k, k);
    if abs(n2 - 1.0) <= 8.0 * f64::EPSILON {
        return Some(*k);
    }
    normalise_slow(k)
}

#[cold]
fn normalise_slow(k: &Vec3) -> Option<Vec3> {
    let m = max_abs(k);
    // Rejects NaN (`max_abs` keeps it), infinity and zero.
    if !m.is_finite() || m == 0.0 {
        return None;
    }
    // Divide by the largest coordinate first, so the squares neither overflow nor underflow
    // (dividing: the reciprocal of a subnormal overflows).
    let k = [k[0] / m, k[1] / m, k[2] / m];
    let n = norm(&k);
    Some([k[0] / n, k[1] / n, k[2] / n])
}

/// The power of two that brings `m` (the largest coordinate of a call, finite, `>= 0`) near 1
/// when it lies outside `[2^-250, 2^250]`, else 1: with it, products of up to four lengths
/// stay within the normal range.
#[inline(always)]
pub(super) fn scale_factor(m: f64) -> f64 {
    const LOW: f64 = f64::from_bits((1023 - 250) << 52);
    const HIGH: f64 = f64::from_bits((1023 + 250) << 52);
    if (LOW..=HIGH).contains(&m) || m == 0.0 {
        1.0
    } else {
        far_scale_factor(m)
    }
}

#[cold]
pub(super) fn far_scale_factor(m: f64) -> f64 {
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i64;
    // A subnormal `m` (biased exponent 0) is below 2^-1022: 2^1022 brings it to at most 1.
    let exponent = if biased == 0 { -1022 } else { biased - 1023 };
    let power = (-exponent).clamp(-1022, 1022);
    f64::from_bits(((power + 1023) as u64) << 52)
}

/// `R(k, t) p` for a unit `k` (Rodrigues: `p cos t + (k × p) sin t + k (k · p)(1 - cos t)`).
pub fn rotate(k: &Vec3, t: f64, p: &Vec3) -> Vec3 {
    let (s, c) = math::sin_cos(t);
    let kxp = cross(k, p);
    let along = dot(k, p) * (1.0 - c);
    [
        p[0] * c + kxp[0] * s + k[0] * along,
        p[1] * c + kxp[1] * s + k[1] * along,
        p[2] * c + kxp[2] * s + k[2] * along,
    ]
}

/// `t` wrapped into `(-pi, pi]`; a non-finite `t` is returned as it is.
#[inline]
pub fn wrap_angle(t: f64) -> f64 {
    if (-PI..=PI).contains(&t) && t != -PI {
        return t;
    }
    // One turn off (the plans' sums and differences of angles): `t -+ 2 pi` is exact there
    // (Sterbenz), and what the general form below gives, `round(t / 2 pi)` being `+-1`.
    if t > PI && t <= TAU {
        return t - TAU;
    }
    if (-TAU..=-PI).contains(&t) {
        return t + TAU;
    }
    wrap_turns(t)
}

/// [`wrap_angle`] past one turn.
#[cold]
fn wrap_turns(t: f64) -> f64 {
    if !t.is_finite() {
        return t;
    }
    let mut r = t - TAU * round(t / TAU);
    if r <= -PI {
        r += TAU;
    } else if r > PI {
        r -= TAU;
    }
    r
}

/// Round half away from zero, without `std`.
fn round(x: f64) -> f64 {
    // Beyond 2^52 every f64 is an integer.
    if abs(x) >= 4_503_599_627_370_496.0 {
        return x;
    }
    let shifted = x + if x < 0.0 { -0.5 } else { 0.5 };
    (shifted as i64) as f64
}
