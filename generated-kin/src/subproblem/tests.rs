//! Worked instances with known answers (the random properties are in `verify/tests/subproblem.rs`,
//! the edge cases in `generated-kin/tests/subproblem.rs`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use core::f64::consts::{FRAC_PI_2, PI};

use super::vector::{far_scale_factor, scale_factor};
use super::*;

const X: Vec3 = [1.0, 0.0, 0.0];
const Y: Vec3 = [0.0, 1.0, 0.0];
const Z: Vec3 = [0.0, 0.0, 1.0];

fn close(a: f64, b: f64) -> bool {
    (wrap_angle(a - b)).abs() <= 1e-14
}

#[test]
fn sp1_quarter_turn_about_z() {
    let s = sp1(&Z, &[1.0, 0.0, 0.5], &[0.0, 1.0, 0.5]);
    assert_eq!(s.len(), 1);
    assert!(s.is_exact() && !s.is_degenerate());
    assert!(close(s.first().unwrap(), FRAC_PI_2));
}

#[test]
fn sp1_different_heights_is_least_squares_with_the_same_angle() {
    let s = sp1(&Z, &[1.0, 0.0, 0.0], &[-2.0, 0.0, 1.0]);
    assert!(s.is_least_squares() && !s.is_degenerate());
    assert!(close(s.first().unwrap(), PI));
}

#[test]
fn sp1_point_on_axis_is_free() {
    let s = sp1(&Z, &[0.0, 0.0, 2.0], &[0.0, 0.0, 2.0]);
    assert!(s.is_exact() && s.is_degenerate());
}

#[test]
fn sp2_two_solutions_about_z_and_x() {
    // By construction: R(z, 0.3) p = R(x, -0.7) p2.
    let p = [0.3, -0.4, 0.8];
    let target = rotate(&Z, 0.3, &p);
    let p2 = rotate(&X, 0.7, &target);
    let s = sp2(&Z, &p, &X, &p2);
    assert_eq!(s.len(), 2);
    assert!(s.is_exact() && !s.is_degenerate());
    assert!(
        s.iter().any(|[t1, t2]| close(t1, 0.3) && close(t2, -0.7)),
        "{s:?}"
    );
}

#[test]
fn sp2_disjoint_cones_give_one_candidate_in_the_plane() {
    // p1 stays near z about z and p2 near x about x: the cones are far apart.
    let s = sp2(&Z, &[0.1, 0.0, 1.0], &X, &[1.0, 0.1, 0.0]);
    assert_eq!(s.len(), 1);
    assert!(s.is_least_squares());
}

#[test]
fn sp2_parallel_axes_are_degenerate() {
    let s = sp2(&Z, &X, &[0.0, 0.0, -1.0], &Y);
    assert_eq!(s.len(), 1);
    assert!(s.is_exact() && s.is_degenerate());
    let [t1, t2] = s.first().unwrap();
    // R(z, t1) x = R(-z, t2) y = R(z, -t2) y.
    let a = rotate(&Z, t1, &X);
    let b = rotate(&Z, -t2, &Y);
    assert!((0..3).all(|i| (a[i] - b[i]).abs() < 1e-15), "{a:?} {b:?}");
}

#[test]
fn sp3_elbow_has_two_symmetric_roots() {
    // |R(z, t) x - x| = sqrt(2): t = ±pi/2.
    let s = sp3(&Z, &X, &X, 2f64.sqrt());
    assert_eq!(s.len(), 2);
    assert!(s.is_exact());
    assert!(close(s.as_slice()[0], FRAC_PI_2) && close(s.as_slice()[1], -FRAC_PI_2));
}

#[test]
fn sp3_at_the_ends_and_beyond() {
    let stretched = sp3(&Z, &X, &X, 2.0);
    assert_eq!(stretched.len(), 1);
    assert!(stretched.is_exact() && close(stretched.first().unwrap(), PI));
    let folded = sp3(&Z, &X, &X, 0.0);
    assert!(folded.is_exact() && close(folded.first().unwrap(), 0.0));
    let far = sp3(&Z, &X, &X, 3.0);
    assert!(far.is_least_squares() && close(far.first().unwrap(), PI));
}

#[test]
fn sp4_height_along_y() {
    // y^T R(z, t) x = sin t = 0.5: t = pi/6 or 5 pi/6.
    let s = sp4(&Y, &Z, &X, 0.5);
    assert_eq!(s.len(), 2);
    let mut found = s.as_slice().to_vec();
    found.sort_by(f64::total_cmp);
    assert!(
        close(found[0], PI / 6.0) && close(found[1], 5.0 * PI / 6.0),
        "{found:?}"
    );
    let top = sp4(&Y, &Z, &X, 1.0);
    assert!(top.len() == 1 && top.is_exact() && close(top.first().unwrap(), FRAC_PI_2));
    let over = sp4(&Y, &Z, &X, 1.5);
    assert!(over.is_least_squares() && close(over.first().unwrap(), FRAC_PI_2));
    let free = sp4(&Z, &Z, &X, 0.0);
    assert!(free.is_exact() && free.is_degenerate());
}

#[test]
fn invalid_inputs_give_empty_results() {
    assert!(sp1(&[0.0; 3], &X, &Y).is_empty());
    assert!(sp1(&Z, &[f64::NAN, 0.0, 0.0], &Y).is_empty());
    assert!(sp3(&Z, &X, &Y, f64::INFINITY).is_empty());
    assert!(sp3(&Z, &X, &Y, f64::NAN).is_empty());
    assert!(sp4(&[0.0; 3], &Z, &X, 0.0).is_empty());
    assert!(sp2(&Z, &X, &[f64::NAN; 3], &Y).is_empty());
    assert!(!sp1(&[0.0; 3], &X, &Y).is_least_squares());
}

#[test]
fn scale_factor_is_a_power_of_two_bringing_the_scale_near_one() {
    assert_eq!(scale_factor(1.0), 1.0);
    assert_eq!(scale_factor(0.0), 1.0);
    for m in [1e-300, 5e-324, 1e-100, 1e100, 1e300, f64::MAX] {
        let f = far_scale_factor(m);
        assert_eq!(f.to_bits() & ((1u64 << 52) - 1), 0, "{m}: {f} is not 2^n");
        let scaled = m * f;
        assert!((2f64.powi(-52)..4.0).contains(&scaled), "{m} -> {scaled}");
    }
}

#[test]
fn wrap_angle_range() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-15);
    assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
    assert!(wrap_angle(1e300).abs() <= PI);
}

#[test]
fn sqrt_const_is_the_correctly_rounded_square_root() {
    use super::vector::sqrt_const;
    let mut rng = crate::rng::XorShift::new(0x5c7);
    let check = |x: f64| {
        let (a, b) = (sqrt_const(x), x.sqrt());
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{x:e}: {a:e} {b:e}"
        );
    };
    for x in [
        0.0,
        -0.0,
        1.0,
        2.0,
        4.0,
        0.5,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::INFINITY,
        -1.0,
        f64::NAN,
    ] {
        check(x);
    }
    for _ in 0..2_000_000 {
        // Random bit patterns (every exponent, subnormals included) and values near squares.
        let bits = (rng.uniform(0.0, 1.0) * 9.2e18) as u64;
        check(f64::from_bits(bits & !(1u64 << 63)));
        let r = rng.uniform(0.0, 4.0);
        check(r * r);
        check(rng.uniform(0.0, 3.0));
    }
}

/// The one-turn shortcut of `wrap_angle` is the general form's value, bit for bit.
#[test]
fn wrap_angle_one_turn_is_the_general_form() {
    use core::f64::consts::TAU;
    let general = |t: f64| {
        let mut r = t - TAU * (t / TAU).round();
        if r <= -PI {
            r += TAU;
        } else if r > PI {
            r -= TAU;
        }
        r
    };
    let mut rng = crate::rng::XorShift::new(0x7a);
    let edges = [PI, -PI, TAU, -TAU, 1.5 * PI, -1.5 * PI];
    for i in 0..1_000_000 {
        let t = match i % 4 {
            0 => rng.uniform(-TAU, TAU),
            1 => {
                let e = edges[i % edges.len()];
                f64::from_bits((e.to_bits() as i64 + (i as i64 % 7) - 3) as u64)
            }
            _ => rng.uniform(-3.0 * TAU, 3.0 * TAU),
        };
        if (-PI..=PI).contains(&t) && t != -PI {
            continue;
        }
        assert_eq!(wrap_angle(t).to_bits(), general(t).to_bits(), "{t:e}");
    }
}
