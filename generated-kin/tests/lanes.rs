//! The lane form's register primitives (`generated_kin::lanes`, built where the target has AVX2
//! and FMA): the stores put every lane where the row-major Jacobian and the pose want it for
//! every group layout, the loads and the sin/cos pass give what the scalar code computes.
#![cfg(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    target_feature = "fma"
))]

use dh_core::lanes::{group_count, group_start};
use generated_kin::lanes::{self, F64x4};

/// A value naming its place: row `r`, joint `j`.
fn tag(r: usize, j: usize) -> f64 {
    (100 * r + j) as f64
}

/// Registers holding `tag(r, joint)` in each lane of each group (junk past the last joint).
fn tagged_rows<const N: usize, const G: usize>() -> [[F64x4; G]; 6] {
    core::array::from_fn(|r| {
        core::array::from_fn(|g| {
            let s = group_start(g, N);
            let lane = |l: usize| if s + l < N { tag(r, s + l) } else { -1.0 };
            F64x4::new(lane(0), lane(1), lane(2), lane(3))
        })
    })
}

fn check_jacobian<const N: usize, const G: usize>() {
    assert_eq!(G, group_count(N));
    let j = lanes::jacobian::<N, G>(tagged_rows::<N, G>());
    for r in 0..6 {
        for c in 0..N {
            assert_eq!(j[r][c], tag(r, c), "N = {N}: J[{r}][{c}]");
        }
    }
}

#[test]
fn jacobian_rows_land_in_place_for_every_group_layout() {
    check_jacobian::<1, 1>();
    check_jacobian::<2, 1>();
    check_jacobian::<3, 1>();
    check_jacobian::<4, 1>();
    check_jacobian::<5, 2>();
    check_jacobian::<6, 2>();
    check_jacobian::<7, 2>();
    check_jacobian::<8, 2>();
    check_jacobian::<9, 3>();
    check_jacobian::<12, 3>();
}

#[test]
fn pose_takes_columns_and_origin() {
    let x = F64x4::new(1.0, 2.0, 3.0, 0.0);
    let y = F64x4::new(4.0, 5.0, 6.0, 0.0);
    let z = F64x4::new(7.0, 8.0, 9.0, 0.0);
    let p = F64x4::new(10.0, 11.0, 12.0, 0.0);
    let pose = lanes::pose(x, y, z, p);
    assert_eq!(
        pose.rotation,
        [[1.0, 4.0, 7.0], [2.0, 5.0, 8.0], [3.0, 6.0, 9.0]]
    );
    assert_eq!(pose.translation, [10.0, 11.0, 12.0]);
}

#[test]
fn groups_load_their_joints_padded_with_zeros() {
    let q7 = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5];
    assert_eq!(
        lanes::load_group::<7, 0>(&q7).to_array(),
        [0.5, 1.5, 2.5, 3.5]
    );
    assert_eq!(
        lanes::load_group::<7, 1>(&q7).to_array(),
        [3.5, 4.5, 5.5, 6.5]
    );
    let q3 = [0.5, 1.5, 2.5];
    assert_eq!(
        lanes::load_group::<3, 0>(&q3).to_array(),
        [0.5, 1.5, 2.5, 0.0]
    );
}

#[test]
fn sin_cos_is_the_scalar_forms_bit_for_bit() {
    let q = [0.1, -2.0, 3.0, 1e4, 0.0, -0.0, 7.5, 2e5, f64::NAN];
    let (s, c) = generated_kin::trig::sin_cos_array(&q);
    let regs = |k: usize| F64x4::new(q[k], q[k + 1], q[k + 2], q[k + 3]);
    // One, two (one 8-lane pass with AVX-512) and three registers.
    let (s1, c1) = lanes::sin_cos([regs(0)]);
    let (s2, c2) = lanes::sin_cos([regs(0), regs(4)]);
    let (s3, c3) = lanes::sin_cos([regs(0), regs(4), regs(5)]);
    let same = |got: [f64; 4], want: &[f64]| {
        for (g, w) in got.iter().zip(want) {
            assert!(
                g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                "{got:?} {want:?}"
            );
        }
    };
    same(s1[0].to_array(), &s[0..4]);
    same(c1[0].to_array(), &c[0..4]);
    same(s2[0].to_array(), &s[0..4]);
    same(s2[1].to_array(), &s[4..8]);
    same(c2[0].to_array(), &c[0..4]);
    same(c2[1].to_array(), &c[4..8]);
    same(s3[2].to_array(), &s[5..9]);
    same(c3[2].to_array(), &c[5..9]);
}

#[test]
fn arithmetic_broadcasts_and_blends() {
    let a = F64x4::new(1.0, 2.0, 3.0, 4.0);
    let b = F64x4::new(0.5, -1.0, 2.0, 0.25);
    let c = F64x4::splat(10.0);
    assert_eq!(lanes::mul_add(a, b, c).to_array(), [10.5, 8.0, 16.0, 11.0]);
    assert_eq!(
        lanes::mul_sub(a, b, c).to_array(),
        [-9.5, -12.0, -4.0, -9.0]
    );
    assert_eq!(
        lanes::neg_mul_add(a, b, c).to_array(),
        [9.5, 12.0, 4.0, 9.0]
    );
    assert_eq!(
        lanes::neg_mul_sub(a, b, c).to_array(),
        [-10.5, -8.0, -16.0, -11.0]
    );
    assert_eq!((-a).to_array(), [-1.0, -2.0, -3.0, -4.0]);
    assert_eq!((a - b * c).to_array(), [-4.0, 12.0, -17.0, 1.5]);
    assert_eq!(lanes::lane::<3>(a).to_array(), [4.0; 4]);
    assert_eq!(lanes::lane::<1>(b).to_array(), [-1.0; 4]);
    assert_eq!(
        lanes::blend::<0b0110>(a, b).to_array(),
        [1.0, -1.0, 2.0, 4.0]
    );
    // The fused forms round once.
    let e = F64x4::splat(1.0 + f64::EPSILON);
    let fused = lanes::mul_sub(e, e, F64x4::splat(1.0)).to_array()[0];
    assert_eq!(fused, 2.0 * f64::EPSILON + f64::EPSILON * f64::EPSILON);
}
