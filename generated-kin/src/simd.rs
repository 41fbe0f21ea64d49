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
//! [`Scalar::sin_cos_array`] keeps its per-element default: for an array of lane vectors (one
//! per joint) each element is one full SIMD kernel call, which is what batching wants.

use wide::{f64x4, f64x8};

use crate::scalar::Scalar;
use crate::trig;

/// A SIMD vector of `L` `f64` lanes that [`crate::batch`] transposes configurations into.
pub trait Lanes<const L: usize>: Scalar {
    /// The vector with `lanes[k]` in lane `k`.
    fn from_lanes(lanes: [f64; L]) -> Self;
    /// The lanes, lane `k` at index `k`.
    fn to_lanes(self) -> [f64; L];
}

macro_rules! impl_lanes {
    ($V:ident, $L:literal, $kernel:path) => {
        impl Scalar for $V {
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                $V::splat(x)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $kernel(self)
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
                $V::new(lanes)
            }
            #[inline(always)]
            fn to_lanes(self) -> [f64; $L] {
                self.to_array()
            }
        }
    };
}

impl_lanes!(f64x4, 4, trig::sin_cos_f64x4);
impl_lanes!(f64x8, 8, trig::sin_cos_f64x8);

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
        let (a, b) = (f64x4::new([1.5, -0.25, 3.0, 7.0]), f64x4::splat(0.125));
        let fma = Scalar::mul_add(v, a, b);
        let root = Scalar::sqrt(f64x4::new([4.0, 2.0, 0.0, 1e-300]));
        for (k, &xk) in x.iter().enumerate() {
            let (sk, ck) = <f64 as Scalar>::sin_cos_array([xk]);
            assert_eq!(lanes4(s)[k].to_bits(), sk[0].to_bits(), "sin lane {k}");
            assert_eq!(lanes4(c)[k].to_bits(), ck[0].to_bits(), "cos lane {k}");
            let f = Scalar::mul_add(xk, a.to_array()[k], 0.125);
            assert_eq!(lanes4(fma)[k].to_bits(), f.to_bits(), "mul_add lane {k}");
        }
        assert_eq!(lanes4(root)[0], 2.0);
        assert_eq!(lanes4(root)[1], 2f64.sqrt());
        let w = f64x8::from_f64(1.25).to_lanes();
        assert!(w.iter().all(|&e| e == 1.25));
        assert_eq!(f64x8::from_lanes([1.0; 8]).to_lanes(), [1.0; 8]);
    }
}
