//! [`Scalar`] for `wide`'s SIMD vectors [`f64x4`] and [`f64x8`]: the emitted straight-line code
//! run on 4 or 8 configurations at once, one configuration per lane (structure of arrays).
//!
//! Every operation is lane-wise IEEE arithmetic, so each lane gets exactly what the `f64` code
//! computes for that configuration:
//! - `sin_cos` is [`trig::sin_cos_f64x4`] / [`trig::sin_cos_f64x8`], the same kernel (and the same
//!   libm fallback beyond `|x| > 1e5`) that `f64`'s [`Scalar::sin_cos_array`] uses;
//! - `mul_add` is fused exactly where `f64`'s is (`cfg(target_feature = "fma")`), and a multiply
//!   and an add otherwise (wide would otherwise fuse on some targets, e.g. aarch64, where the
//!   `f64` impl does not);
//! - `sqrt` is the correctly rounded lane-wise square root.
//!
//! So the batched results ([`crate::batch`]) are bitwise those of the single `f64` call on this
//! target (tests/batch.rs checks them to `1e-14` and reports how many differ at all).
//!
//! [`Scalar::sin_cos_array`] (one lane vector per joint) is, with AVX-512, the interleaved
//! [`trig::sin_cos_f64x8_array`] / [`trig::sin_cos_f64x4_array`] (bitwise the per-vector kernel;
//! faster with 32 vector registers), and elsewhere the per-element default: with 16 registers
//! the interleaved form spilled so much that the portable 8-lane batch went from 49 to 65 ns per
//! configuration.
//!
//! [`Lanes::scatter`] writes lane vectors back to one array per configuration: lane by lane by
//! default, through in-register 8x8 transposes for [`f64x8`] with AVX-512 (via `safe_arch`'s
//! safe wrappers of the shuffle intrinsics).

use wide::{f64x4, f64x8};

use crate::scalar::Scalar;
use crate::trig;

/// A SIMD vector of `L` `f64` lanes that [`crate::batch`] transposes configurations into.
pub trait Lanes<const L: usize>: Scalar {
    /// The vector with `lanes[k]` in lane `k`.
    fn from_lanes(lanes: [f64; L]) -> Self;
    /// The lanes, lane `k` at index `k`.
    fn to_lanes(self) -> [f64; L];

    /// Writes lane `k` of `rows[e]` to `outs[k][e]` for every `e < rows.len()` and `k < L`
    /// (structure of arrays back to one array per configuration).
    ///
    /// # Panics
    /// If an `outs[k]` is shorter than `rows`.
    #[inline(always)]
    fn scatter(rows: &[Self], outs: [&mut [f64]; L]) {
        let mut outs = outs;
        for (e, r) in rows.iter().enumerate() {
            for (o, x) in outs.iter_mut().zip(r.to_lanes()) {
                o[e] = x;
            }
        }
    }
}

/// 8x8 transposes in AVX-512 registers, for [`Lanes::scatter`] of [`f64x8`]: three rounds of
/// eight two-register shuffles turn 8 rows of 8 lanes into 8 columns, each then stored as one
/// run of consecutive `f64` (against 64 scalar stores; measured in `crate::batch`).
#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
mod transpose {
    use safe_arch::{
        cast_to_m512d_from_m512i, cast_to_m512i_from_m512d, m512d, m512i,
        shuffle_abv_i64_all_m512i, shuffle_m512d,
    };
    use wide::f64x8;

    /// `out[k]` lane `e` = `r[e]` lane `k`.
    #[inline(always)]
    pub(super) fn t8(r: [f64x8; 8]) -> [[f64; 8]; 8] {
        let r = r.map(|v| m512d::from(v.to_array()));
        // Round 1, within 128-bit blocks: t[2p] = (r[2p][0], r[2p+1][0], r[2p][2], ..),
        // t[2p+1] = (r[2p][1], r[2p+1][1], ..).
        let t: [m512i; 8] = core::array::from_fn(|i| {
            let (a, b) = (r[i & !1], r[i | 1]);
            cast_to_m512i_from_m512d(if i % 2 == 0 {
                shuffle_m512d::<0x00>(a, b)
            } else {
                shuffle_m512d::<0xFF>(a, b)
            })
        });
        let perm =
            |a: m512i, idx: [i64; 8], b: m512i| shuffle_abv_i64_all_m512i(a, m512i::from(idx), b);
        // Round 2, pairs of 128-bit blocks: v[j] holds rows 4h..4h+3 of columns j (mod 4) and
        // j + 4 (h = j / 4).
        const LO2: [i64; 8] = [0, 1, 8, 9, 4, 5, 12, 13];
        const HI2: [i64; 8] = [2, 3, 10, 11, 6, 7, 14, 15];
        let v = [
            perm(t[0], LO2, t[2]),
            perm(t[1], LO2, t[3]),
            perm(t[0], HI2, t[2]),
            perm(t[1], HI2, t[3]),
            perm(t[4], LO2, t[6]),
            perm(t[5], LO2, t[7]),
            perm(t[4], HI2, t[6]),
            perm(t[5], HI2, t[7]),
        ];
        // Round 3, 256-bit halves.
        const LO3: [i64; 8] = [0, 1, 2, 3, 8, 9, 10, 11];
        const HI3: [i64; 8] = [4, 5, 6, 7, 12, 13, 14, 15];
        let c = [
            perm(v[0], LO3, v[4]),
            perm(v[1], LO3, v[5]),
            perm(v[2], LO3, v[6]),
            perm(v[3], LO3, v[7]),
            perm(v[0], HI3, v[4]),
            perm(v[1], HI3, v[5]),
            perm(v[2], HI3, v[6]),
            perm(v[3], HI3, v[7]),
        ];
        c.map(|x| cast_to_m512d_from_m512i(x).to_array())
    }
}

macro_rules! impl_lanes {
    ($V:ident, $L:literal, $kernel:path, $array:path, { $($scatter:item)* }) => {
        impl Scalar for $V {
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                $V::splat(x)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $kernel(self)
            }
            // The `N` kernels as interleaved chains where 32 vector registers hold them
            // (AVX-512); elsewhere one kernel after the other (the default), which measured
            // faster with 16 registers (module doc). Bitwise the same either way.
            #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
            #[inline(always)]
            fn sin_cos_array<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
                $array(x)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $V::sqrt(self)
            }
            // Fused only where `f64`'s `mul_add` is (see the module doc).
            #[cfg(target_feature = "fma")]
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                $V::mul_add(self, a, b)
            }
        }

        impl Lanes<$L> for $V {
            #[inline(always)]
            fn from_lanes(lanes: [f64; $L]) -> Self {
                $V::from(lanes)
            }
            #[inline(always)]
            fn to_lanes(self) -> [f64; $L] {
                self.to_array()
            }
            $($scatter)*
        }
    };
}

impl_lanes!(f64x4, 4, trig::sin_cos_f64x4, trig::sin_cos_f64x4_array, {});
impl_lanes!(f64x8, 8, trig::sin_cos_f64x8, trig::sin_cos_f64x8_array, {
    // With AVX-512: 8 rows at a time through an in-register transpose, each configuration's 8
    // values then one contiguous copy; a last group of 2 to 7 rows padded with zeros.
    #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
    #[inline(always)]
    fn scatter(rows: &[Self], outs: [&mut [f64]; 8]) {
        let mut outs = outs;
        let (full, rest) = rows.as_chunks::<8>();
        for (g, r) in full.iter().enumerate() {
            let cols = transpose::t8(*r);
            for (o, c) in outs.iter_mut().zip(&cols) {
                o[8 * g..8 * g + 8].copy_from_slice(c);
            }
        }
        // The rest (its length a constant where the caller's is): one padded transpose, or for
        // one row its lanes.
        let e = 8 * full.len();
        let m = rest.len();
        if m == 1 {
            for (o, x) in outs.iter_mut().zip(rest[0].to_array()) {
                o[e] = x;
            }
        } else if m > 1 {
            let cols = transpose::t8(core::array::from_fn(|i| {
                rest.get(i).copied().unwrap_or(f64x8::ZERO)
            }));
            for (o, c) in outs.iter_mut().zip(&cols) {
                o[e..e + m].copy_from_slice(&c[..m]);
            }
        }
    }
});

#[cfg(test)]
mod tests {
    use super::*;

    fn lanes4(v: f64x4) -> [f64; 4] {
        v.to_array()
    }

    #[test]
    fn lane_wise_like_f64() {
        let x = [0.3, -2.5, 1e4, 2e5];
        let v = f64x4::from_lanes(x);
        let (s, c) = Scalar::sin_cos(v);
        let (a, b) = (f64x4::from([1.5, -0.25, 3.0, 7.0]), f64x4::splat(0.125));
        let fma = Scalar::mul_add(v, a, b);
        let root = Scalar::sqrt(f64x4::from([4.0, 2.0, 0.0, 1e-300]));
        for (k, &xk) in x.iter().enumerate() {
            let (sk, ck) = <f64 as Scalar>::sin_cos_array([xk]);
            assert_eq!(lanes4(s)[k].to_bits(), sk[0].to_bits(), "sin lane {k}");
            assert_eq!(lanes4(c)[k].to_bits(), ck[0].to_bits(), "cos lane {k}");
            let f = Scalar::mul_add(xk, a.to_array()[k], 0.125);
            assert_eq!(lanes4(fma)[k].to_bits(), f.to_bits(), "mul_add lane {k}");
        }
        assert_eq!(lanes4(root)[0], 2.0);
        assert_eq!(lanes4(root)[1], 2f64.sqrt());
        // `scatter` (the 8x8 transposes with AVX-512): every length, full groups and rests.
        for e in 0..=20 {
            let rows: [f64x8; 20] = core::array::from_fn(|r| {
                f64x8::from(core::array::from_fn(|k| (100 * r + k) as f64))
            });
            let mut outs = [[-1.0; 21]; 8];
            f64x8::scatter(&rows[..e], outs.each_mut().map(|o| &mut o[..]));
            for (k, o) in outs.iter().enumerate() {
                for (r, x) in o.iter().enumerate() {
                    let want = if r < e { (100 * r + k) as f64 } else { -1.0 };
                    assert_eq!(*x, want, "f64x8 scatter of {e} rows: config {k}, entry {r}");
                }
            }
            let rows4: [f64x4; 20] = core::array::from_fn(|r| {
                f64x4::from(core::array::from_fn(|k| (100 * r + k) as f64))
            });
            let mut outs4 = [[-1.0; 20]; 4];
            f64x4::scatter(&rows4[..e], outs4.each_mut().map(|o| &mut o[..e]));
            for (k, o) in outs4.iter().enumerate() {
                for (r, x) in o.iter().enumerate() {
                    let want = if r < e { (100 * r + k) as f64 } else { -1.0 };
                    assert_eq!(*x, want, "f64x4 scatter of {e} rows: config {k}, entry {r}");
                }
            }
        }
        let w = f64x8::from_f64(1.25).to_lanes();
        assert!(w.iter().all(|&e| e == 1.25));
        assert_eq!(f64x8::from_lanes([1.0; 8]).to_lanes(), [1.0; 8]);
    }
}
