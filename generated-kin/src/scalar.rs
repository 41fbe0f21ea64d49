//! The small scalar trait the emitted code is generic over.
//!
//! Emitted kinematics use only `+ - * /`, negation, `sin`/`cos` (always as a pair), `sqrt`
//! and constants, so anything that provides these can run them: `f64`, `f32`, dual numbers
//! for forward-mode differentiation (in `verify`), SIMD lanes.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A number the generated kinematics can be evaluated in.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The constant `x`, rounded to this type.
    fn from_f64(x: f64) -> Self;
    /// `(sin(self), cos(self))`.
    fn sin_cos(self) -> (Self, Self);
    /// The square root.
    fn sqrt(self) -> Self;
    /// `(sin, cos)` of every entry: the emitted code computes all joint angles in one call,
    /// which types with SIMD kernels override (`f64` and `f32` use [`crate::trig`]).
    #[inline(always)]
    fn sin_cos_array<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let (mut s, mut c) = (x, x);
        for i in 0..N {
            (s[i], c[i]) = x[i].sin_cos();
        }
        (s, c)
    }

    /// `self * a + b`; types with a fused instruction may round once.
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
}

macro_rules! impl_float {
    ($t:ty, $batch:path, $sin_cos:path, $sqrt:path, $fma:path) => {
        impl Scalar for $t {
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sin_cos(self)
            }
            #[inline(always)]
            fn sin_cos_array<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
                $batch(&x)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            // Fused only where the target has the instruction: elsewhere `mul_add` is a slow
            // libm call, and the unfused form is what the emitted code means. (With `std`, or
            // on x86-64 without it: `math::fma`.)
            #[cfg(all(target_feature = "fma", any(feature = "std", target_arch = "x86_64")))]
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                $fma(self, a, b)
            }
        }
    };
}

impl_float!(
    f64,
    crate::trig::sin_cos_array,
    crate::math::sin_cos,
    crate::math::sqrt,
    crate::math::fma
);
impl_float!(
    f32,
    crate::trig::sin_cos_array_f32,
    crate::math::sin_cos_f32,
    crate::math::sqrt_f32,
    crate::math::fma_f32
);
