//! Lanes of the subproblems' vector arithmetic (`wide::f64x2`: two lanes, one SSE2 register;
//! four in two registers spilled more and were no faster), for the plans that solve several
//! free values of one pose at once (Algorithm 1's samples): each lane holds one, and
//! every operation is the one the one-lane code does, in the same order, so a lane's result is
//! that code's bit for bit. The common case only: a lane that needs another path (a degenerate
//! or least-squares subproblem, a far scale) is flagged, and its caller solves it one lane at a
//! time.

use wide::f64x2;

use super::Vec3;

/// [`LANES`] `f64` lanes.
pub(crate) type L = f64x2;

/// How many lanes `L` has.
pub(crate) const LANES: usize = 2;

/// A 3-vector in lanes.
pub(crate) type V3 = [L; 3];

/// `v` in every lane.
#[inline(always)]
pub(crate) fn splat3(v: &Vec3) -> V3 {
    v.map(L::splat)
}

#[inline(always)]
pub(crate) fn dot(a: &V3, b: &V3) -> L {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub(crate) fn scaled(a: &V3, f: L) -> V3 {
    [a[0] * f, a[1] * f, a[2] * f]
}

/// `x a + y b`.
#[inline(always)]
pub(crate) fn combine(x: L, a: &V3, y: L, b: &V3) -> V3 {
    [
        x * a[0] + y * b[0],
        x * a[1] + y * b[1],
        x * a[2] + y * b[2],
    ]
}

/// `vector::max_or_nan` lane by lane: the larger, NaN if either is.
#[inline(always)]
pub(crate) fn max_or_nan(a: L, b: L) -> L {
    (b.simd_gt(a) | b.is_nan()).select(b, a)
}

/// `vector::max_abs` lane by lane.
#[inline(always)]
pub(crate) fn max_abs(a: &V3) -> L {
    max_or_nan(max_or_nan(a[0].abs(), a[1].abs()), a[2].abs())
}

/// A lane mask as booleans.
#[inline(always)]
pub(crate) fn bools(mask: L) -> [bool; LANES] {
    let bits = mask.to_bitmask();
    core::array::from_fn(|i| bits & (1 << i) != 0)
}

/// A [`Turn`](super::Turn) per lane: `(x, y)` with the angle `atan2(y, x)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Turns {
    pub x: L,
    pub y: L,
}

impl Turns {
    /// `Turn::angle` of each lane.
    #[inline(always)]
    pub fn angle(self) -> L {
        crate::atan2::atan2_lanes(self.y, self.x)
    }

    /// `Turn::sin_cos` of each lane, `(sin, cos)`, and the lanes where that is the normalised
    /// pair (the others need the one-lane function).
    #[inline(always)]
    pub fn sin_cos(self) -> ((L, L), L) {
        let r2 = self.x * self.x + self.y * self.y;
        let normal = r2.simd_ge(L::splat(f64::MIN_POSITIVE)) & r2.is_finite();
        let inv = L::ONE / r2.sqrt();
        ((self.y * inv, self.x * inv), normal)
    }
}
