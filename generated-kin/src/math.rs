//! The few transcendental functions the core needs: the standard library's where it is there,
//! `libm`'s without it (the `std` feature off, for microcontrollers).

#[cfg(feature = "std")]
mod imp {
    pub fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    pub fn sin_cos_f32(x: f32) -> (f32, f32) {
        x.sin_cos()
    }
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    pub fn sqrt_f32(x: f32) -> f32 {
        x.sqrt()
    }
    pub fn asin(x: f64) -> f64 {
        x.asin()
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    pub fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    pub fn sin_cos_f32(x: f32) -> (f32, f32) {
        libm::sincosf(x)
    }
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    pub fn sqrt_f32(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    pub fn asin(x: f64) -> f64 {
        libm::asin(x)
    }
    pub fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
}

pub(crate) use imp::*;

/// `a * b + c` rounded once, where the target has the instruction: the standard library's
/// `mul_add`, or without it (no `std`) the x86 scalar FMA through `safe_arch` (`core` has no
/// `mul_add`; the unfused fallback would throw away what `-C target-cpu=native` buys).
#[cfg(all(target_feature = "fma", feature = "std"))]
#[inline(always)]
pub(crate) fn fma(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}
#[cfg(all(target_feature = "fma", feature = "std"))]
#[inline(always)]
pub(crate) fn fma_f32(a: f32, b: f32, c: f32) -> f32 {
    a.mul_add(b, c)
}
#[cfg(all(target_feature = "fma", not(feature = "std"), target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn fma(a: f64, b: f64, c: f64) -> f64 {
    use safe_arch::{fused_mul_add_m128d_s, get_f64_from_m128d_s, set_m128d_s};
    get_f64_from_m128d_s(fused_mul_add_m128d_s(
        set_m128d_s(a),
        set_m128d_s(b),
        set_m128d_s(c),
    ))
}
#[cfg(all(target_feature = "fma", not(feature = "std"), target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn fma_f32(a: f32, b: f32, c: f32) -> f32 {
    use safe_arch::{fused_mul_add_m128_s, get_f32_from_m128_s, set_m128_s};
    get_f32_from_m128_s(fused_mul_add_m128_s(
        set_m128_s(a),
        set_m128_s(b),
        set_m128_s(c),
    ))
}
