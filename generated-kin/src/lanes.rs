//! The registers of the lane form: what the emitted `f64` kinematics call on x86-64 targets with
//! AVX2 and FMA (`-C target-cpu=native` on any recent x86-64, or `-C target-feature=+avx2,+fma`).
//!
//! The compiler's lane form (`dh_codegen::lanes`) keeps a 3-vector in one [`F64x4`] register,
//! lanes `(x, y, z, 0)`, and a scalar broadcast to all four lanes, so that a joint's rotation is
//! four register operations where the scalar form needs twelve. Everything here is a thin,
//! inlined wrapper of one or a few instructions (through `safe_arch`, so without `unsafe`):
//! arithmetic with the four signs of the fused multiply-add, lane broadcasts, the 4 x 4
//! transpose that turns the registers of 4 joints' axes into rows of the Jacobian, the joint
//! angle loads, the sin/cos pass ([`crate::trig`]'s 4-lane kernel, bitwise the scalar form's
//! results), and the stores of the pose and the Jacobian.
//!
//! The emitted code uses this module only under
//! `#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]`, the
//! condition the module itself is compiled under; elsewhere the `f64` entry points run the
//! scalar form. AVX-512 changes how the pose and the Jacobian's last lanes are stored (masked
//! stores, [`pose`]); the arithmetic stays in 256-bit registers, which on Zen 4 beat 512-bit
//! ones for a single call.
//!
//! ```
//! use generated_kin::lanes::{self, F64x4};
//!
//! // (x, y, z) x (1, 0, 0) by the formula the emitted Jacobian rows use, four at a time.
//! let z = F64x4::new(0.0, 0.0, 1.0, 0.0);
//! let s = lanes::lane::<2>(z);
//! assert_eq!(s.to_array(), [1.0; 4]);
//! assert_eq!(lanes::mul_sub(s, z, z).to_array(), [0.0; 4]);
//! let [r0, r1, r2] = lanes::transpose3(z, s, -z, F64x4::splat(2.0));
//! assert_eq!(r2.to_array(), [1.0, 1.0, -1.0, 2.0]);
//! assert_eq!(r0.to_array(), [0.0, 1.0, -0.0, 2.0]);
//! assert_eq!(r1.to_array()[1], 1.0);
//! ```

use core::ops::{Add, Mul, Neg, Sub};

use dh_core::lanes::{WIDTH, group_count, group_start};
use safe_arch::{
    add_m256d, bitxor_m256d, blend_m256d, fused_mul_add_m256d, fused_mul_neg_add_m256d,
    fused_mul_neg_sub_m256d, fused_mul_sub_m256d, load_unaligned_m256d, m256d, mul_m256d,
    permute2z_m256d, set_splat_m256d, shuffle_ai_f64_all_m256d, sub_m256d, unpack_hi_m256d,
    unpack_lo_m256d,
};

use crate::pose::{Jacobian, Pose};

/// Four `f64` lanes in one 256-bit register.
#[derive(Debug, Clone, Copy)]
#[repr(transparent)]
pub struct F64x4(m256d);

impl F64x4 {
    /// The register `(l0, l1, l2, l3)`.
    #[inline(always)]
    pub fn new(l0: f64, l1: f64, l2: f64, l3: f64) -> Self {
        F64x4(m256d::from_array([l0, l1, l2, l3]))
    }

    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        F64x4(set_splat_m256d(x))
    }

    /// The lanes.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 4] {
        self.0.to_array()
    }
}

impl Add for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn add(self, b: F64x4) -> F64x4 {
        F64x4(add_m256d(self.0, b.0))
    }
}

impl Sub for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn sub(self, b: F64x4) -> F64x4 {
        F64x4(sub_m256d(self.0, b.0))
    }
}

impl Mul for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn mul(self, b: F64x4) -> F64x4 {
        F64x4(mul_m256d(self.0, b.0))
    }
}

impl Neg for F64x4 {
    type Output = F64x4;
    /// The sign bits flipped (one XOR): `-0.0` for `0.0`, as `f64`'s negation.
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(bitxor_m256d(self.0, set_splat_m256d(-0.0)))
    }
}

/// `a b + c`, rounded once.
#[inline(always)]
pub fn mul_add(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
    F64x4(fused_mul_add_m256d(a.0, b.0, c.0))
}

/// `a b - c`, rounded once.
#[inline(always)]
pub fn mul_sub(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
    F64x4(fused_mul_sub_m256d(a.0, b.0, c.0))
}

/// `c - a b`, rounded once.
#[inline(always)]
pub fn neg_mul_add(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
    F64x4(fused_mul_neg_add_m256d(a.0, b.0, c.0))
}

/// `-(a b) - c`, rounded once.
#[inline(always)]
pub fn neg_mul_sub(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
    F64x4(fused_mul_neg_sub_m256d(a.0, b.0, c.0))
}

/// Lane `L` of `v` in every lane (one lane permute).
#[inline(always)]
pub fn lane<const L: usize>(v: F64x4) -> F64x4 {
    F64x4(match L {
        0 => shuffle_ai_f64_all_m256d::<0b00_00_00_00>(v.0),
        1 => shuffle_ai_f64_all_m256d::<0b01_01_01_01>(v.0),
        2 => shuffle_ai_f64_all_m256d::<0b10_10_10_10>(v.0),
        _ => shuffle_ai_f64_all_m256d::<0b11_11_11_11>(v.0),
    })
}

/// Lane `l` of `b` where bit `l` of `MASK` is set, else of `a`.
#[inline(always)]
pub fn blend<const MASK: i32>(a: F64x4, b: F64x4) -> F64x4 {
    F64x4(blend_m256d::<MASK>(a.0, b.0))
}

/// Rows 0, 1 and 2 of the transpose of the registers `a, b, c, d`: `(a_r, b_r, c_r, d_r)`. Four
/// unpacks and three 128-bit permutes.
#[inline(always)]
pub fn transpose3(a: F64x4, b: F64x4, c: F64x4, d: F64x4) -> [F64x4; 3] {
    let (ab_low, ab_high) = (unpack_lo_m256d(a.0, b.0), unpack_hi_m256d(a.0, b.0)); // a0 b0 a2 b2, a1 b1 a3 b3
    let (cd_low, cd_high) = (unpack_lo_m256d(c.0, d.0), unpack_hi_m256d(c.0, d.0));
    [
        F64x4(permute2z_m256d::<0x20>(ab_low, cd_low)),
        F64x4(permute2z_m256d::<0x20>(ab_high, cd_high)),
        F64x4(permute2z_m256d::<0x31>(ab_low, cd_low)),
    ]
}

/// Group `G` of the joint variables (`dh_core::lanes::group_start`): one 4-lane load, or the
/// joints padded with zeros for an arm of fewer than 4.
#[inline(always)]
pub fn load_group<const N: usize, const G: usize>(q: &[f64; N]) -> F64x4 {
    let start = group_start(G, N);
    match q
        .get(start..start + WIDTH)
        .and_then(|w| <&[f64; WIDTH]>::try_from(w).ok())
    {
        Some(w) => F64x4(load_unaligned_m256d(w)),
        None => {
            let at = |i: usize| q.get(start + i).copied().unwrap_or(0.0);
            F64x4::new(at(0), at(1), at(2), at(3))
        }
    }
}

/// `(sin, cos)` of every lane of every register: [`crate::trig`]'s kernel, which the scalar
/// form's `sin_cos_array` runs too, lane by lane the same operations, so the results are the
/// same bits. With AVX-512, two registers (the groups of a 5- to 8-joint arm) go through one
/// 8-lane pass: half the instructions of two 4-lane ones, where the 4-lane kernels would queue
/// behind each other for the same units.
#[inline(always)]
pub fn sin_cos<const G: usize>(x: [F64x4; G]) -> ([F64x4; G], [F64x4; G]) {
    #[cfg(target_feature = "avx512f")]
    if let [a, b] = x.as_slice() {
        use safe_arch::{cast_m256d_to_m512d, cast_m512d_to_m256d, extract_m256d_from_m512d};
        use safe_arch::{insert_m256d_to_m512d, m512d};
        let both = insert_m256d_to_m512d::<1>(cast_m256d_to_m512d(a.0), b.0);
        let (s, c) = crate::trig::sin_cos_f64x8(wide::f64x8::from(both.0));
        let halves = |v: wide::f64x8| {
            let v = m512d(v.into());
            let (low, high) = (cast_m512d_to_m256d(v), extract_m256d_from_m512d::<1>(v));
            core::array::from_fn(|k| F64x4(if k == 0 { low } else { high }))
        };
        return (halves(s), halves(c));
    }
    let (s, c) = crate::trig::sin_cos_f64x4_array(x.map(|v| wide::f64x4::from(v.0.0)));
    let back = |v: wide::f64x4| F64x4(m256d(v.into()));
    (s.map(back), c.map(back))
}

/// The pose from the registers of the tool frame's axes `x, y, z` (the columns of its rotation)
/// and its origin `p`: one transpose gives the rotation's rows, each with a component of `p`.
#[inline(always)]
pub fn pose(x: F64x4, y: F64x4, z: F64x4, p: F64x4) -> Pose<f64> {
    let [r0, r1, r2] = transpose3(x, y, z, p).map(F64x4::to_array);
    Pose {
        rotation: [
            [r0[0], r0[1], r0[2]],
            [r1[0], r1[1], r1[2]],
            [r2[0], r2[1], r2[2]],
        ],
        translation: [r0[3], r1[3], r2[3]],
    }
}

/// The `6 x N` Jacobian from its rows, each as the registers of its `G` groups of 4 joints
/// (`dh_core::lanes::group_start`); a joint in two groups is taken from the second.
///
/// Each register is written once, its lanes up to the next group's first joint (the last one
/// whole): the writes do not overlap, so the compiler keeps each part of the result as a
/// value and stores it straight into the caller's array (overlapping writes made it assemble
/// the array on the stack and copy it out; entry by entry, it reshuffled whole rows across
/// registers). The last group written whole, the part left over is at the start of a register
/// (a 128-bit store and one lane), which costs fewer shuffles than lanes taken from its end.
#[inline(always)]
pub fn jacobian<const N: usize, const G: usize>(rows: [[F64x4; G]; 6]) -> Jacobian<f64, N> {
    const { assert!(G == group_count(N), "one register per group of 4 joints") };
    let mut j = [[0.0; N]; 6];
    for (row, registers) in j.iter_mut().zip(rows) {
        for (g, register) in registers.into_iter().enumerate() {
            let start = group_start(g, N);
            let end = if g + 1 < G {
                group_start(g + 1, N)
            } else {
                N.min(start + WIDTH)
            };
            row[start..end].copy_from_slice(&register.to_array()[..end - start]);
        }
    }
    j
}
