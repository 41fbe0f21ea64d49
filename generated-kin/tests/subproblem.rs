//! Edge cases of the geometric subproblems (`generated_kin::subproblem`): points on the axis,
//! parallel axes, zero vectors, distances exactly at the ends of their range, huge and tiny
//! magnitudes, and one timing run (ignored; `cargo test --release -p generated-kin --test
//! subproblem -- --ignored --nocapture`). The random properties are in
//! `verify/tests/subproblem.rs`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;
use std::time::Instant;

use generated_kin::subproblem::{Vec3, rotate, sp1, sp2, sp3, sp4, wrap_angle};

use generated_kin::rng::XorShift as Rng;

const X: Vec3 = [1.0, 0.0, 0.0];
const Y: Vec3 = [0.0, 1.0, 0.0];
const Z: Vec3 = [0.0, 0.0, 1.0];

fn unit(rng: &mut Rng) -> Vec3 {
    let z = rng.uniform(-1.0, 1.0);
    let phi = rng.uniform(-PI, PI);
    let r = (1.0 - z * z).sqrt();
    [r * phi.cos(), r * phi.sin(), z]
}

fn distance(a: &Vec3, b: &Vec3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn point_on_the_axis_is_degenerate_in_every_subproblem() {
    let on = [0.0, 0.0, 0.7];
    let s = sp1(&Z, &on, &on);
    assert!(s.is_exact() && s.is_degenerate() && s.len() == 1);
    let s = sp1(&Z, &on, &[0.0, 0.0, 0.8]);
    assert!(s.is_least_squares() && s.is_degenerate());
    // |R p1 - p2| = |(0, 0, 0.7) - x| for every t.
    let d = distance(&on, &X);
    let s = sp3(&Z, &on, &X, d);
    assert!(s.is_exact() && s.is_degenerate() && s.len() == 1, "{s:?}");
    let s = sp3(&Z, &on, &X, d + 0.1);
    assert!(s.is_least_squares() && s.is_degenerate());
    // The height of a point on the axis does not change.
    let s = sp4(&Y, &Z, &on, 0.0);
    assert!(s.is_exact() && s.is_degenerate());
    let s = sp4(&Y, &Z, &on, 0.3);
    assert!(s.is_least_squares() && s.is_degenerate());
    // SP2 with p1 on k1: t1 is free, t2 still brings p2 onto the axis point.
    let p2 = rotate(&X, -0.4, &on);
    let s = sp2(&Z, &on, &X, &p2);
    assert!(s.is_exact() && s.is_degenerate(), "{s:?}");
    for [t1, t2] in s.iter() {
        assert!(distance(&rotate(&Z, t1, &on), &rotate(&X, t2, &p2)) < 1e-15);
    }
}

#[test]
fn zero_vectors() {
    let zero = [0.0; 3];
    let s = sp1(&Z, &zero, &zero);
    assert!(s.is_exact() && s.is_degenerate());
    let s = sp2(&Z, &zero, &X, &zero);
    assert!(s.is_exact() && s.is_degenerate() && s.first() == Some([0.0, 0.0]));
    let s = sp2(&Z, &zero, &X, &Y);
    assert!(s.is_least_squares() && s.is_degenerate());
    let s = sp3(&Z, &zero, &zero, 0.0);
    assert!(s.is_exact() && s.is_degenerate());
    let s = sp4(&Y, &Z, &zero, 0.0);
    assert!(s.is_exact() && s.is_degenerate());
    // A zero axis is an invalid input: an empty result, neither exact nor least squares.
    let s = sp1(&zero, &X, &Y);
    assert!(s.is_empty() && !s.is_exact() && !s.is_least_squares());
    assert!(sp2(&Z, &X, &zero, &Y).is_empty());
    assert!(sp3(&zero, &X, &Y, 1.0).is_empty());
    assert!(sp4(&zero, &Z, &X, 1.0).is_empty());
    assert!(sp4(&Y, &zero, &X, 1.0).is_empty());
}

#[test]
fn parallel_axes_in_sp2_give_one_pair_of_a_family() {
    let mut rng = Rng::new(0x5EED_0051);
    for _ in 0..200 {
        let k = unit(&mut rng);
        let p1: Vec3 = rng.uniform_array(-1.0, 1.0);
        let (t1, t2) = (rng.uniform(-PI, PI), rng.uniform(-PI, PI));
        for sign in [1.0, -1.0] {
            let k2 = k.map(|x| sign * x);
            let p2 = rotate(&k2, -t2, &rotate(&k, t1, &p1));
            let s = sp2(&k, &p1, &k2, &p2);
            assert!(s.is_exact() && s.is_degenerate() && s.len() == 1, "{s:?}");
            let [a, b] = s.first().unwrap();
            // Every member of the family solves it.
            for v in [0.0, 0.5, -2.0] {
                let (a, b) = (a + v, b + sign * v);
                let gap = distance(&rotate(&k, a, &p1), &rotate(&k2, b, &p2));
                assert!(gap < 1e-12, "{gap:e}");
            }
        }
    }
}

#[test]
fn distance_exactly_at_the_ends_is_one_double_root() {
    // |R(z, t) p1 - p2| for p1 = (1, 0, 0.5), p2 = (2, 0, 0): from sqrt(1 + 0.25) to
    // sqrt(9 + 0.25), exactly representable inputs.
    let (p1, p2) = ([1.0, 0.0, 0.5], [2.0, 0.0, 0.0]);
    let near = sp3(&Z, &p1, &p2, 1.25f64.sqrt());
    assert!(near.len() == 1 && near.is_exact() && !near.is_degenerate());
    assert!(wrap_angle(near.first().unwrap()).abs() < 1e-15);
    let far = sp3(&Z, &p1, &p2, 9.25f64.sqrt());
    assert!(far.len() == 1 && far.is_exact());
    assert!((wrap_angle(far.first().unwrap()).abs() - PI).abs() < 1e-15);
    // 1e-14 inside: still the double root (the roots' half-distance, 6e-7, is below
    // DOUBLE_ROOT_SINE).
    let inside = sp3(&Z, &p1, &p2, 9.25f64.sqrt() * (1.0 - 1e-14));
    assert!(inside.len() == 1 && inside.is_exact());
    // 1e-12 inside: two true roots 6e-6 rad apart, not one snapped (a residual tolerance
    // would have snapped them).
    let near_two = sp3(&Z, &p1, &p2, 9.25f64.sqrt() * (1.0 - 1e-12));
    assert!(near_two.len() == 2 && near_two.is_exact());
    for &t in near_two.as_slice() {
        let gap = distance(&rotate(&Z, t, &p1), &p2) - 9.25f64.sqrt() * (1.0 - 1e-12);
        assert!(gap.abs() < 1e-14, "{gap:e}");
        assert!((wrap_angle(t).abs() - PI).abs() < 1e-4);
    }
    // Beyond the tolerance inside: two roots; beyond it outside: least squares.
    let two = sp3(&Z, &p1, &p2, 9.25f64.sqrt() * (1.0 - 1e-9));
    assert!(two.len() == 2 && two.is_exact());
    let out = sp3(&Z, &p1, &p2, 9.25f64.sqrt() * (1.0 + 1e-9));
    assert!(out.len() == 1 && out.is_least_squares());
    // SP4 at its top and just beyond.
    let top = sp4(&Y, &Z, &[2.0, 0.0, 0.0], 2.0);
    assert!(top.len() == 1 && top.is_exact());
    assert!((top.first().unwrap() - FRAC_PI_2).abs() < 1e-15);
    let over = sp4(&Y, &Z, &[2.0, 0.0, 0.0], 2.0 * (1.0 + 1e-9));
    assert!(over.len() == 1 && over.is_least_squares());
}

#[test]
fn huge_and_tiny_magnitudes_solve_as_the_unit_instance() {
    let mut rng = Rng::new(0x5EED_0052);
    for _ in 0..100 {
        let (k, k2) = (unit(&mut rng), unit(&mut rng));
        let p1: Vec3 = rng.uniform_array(-1.0, 1.0);
        let t = rng.uniform(-PI, PI);
        let p2 = rotate(&k, t, &p1);
        let d = distance(&p1, &X);
        for f in [1e-300, 1e-200, 1e200, 1e300] {
            let (q1, q2, x) = (p1.map(|v| v * f), p2.map(|v| v * f), X.map(|v| v * f));
            let s = sp1(&k, &q1, &q2);
            assert!(s.is_exact(), "scale {f}: {s:?}");
            assert!(wrap_angle(s.first().unwrap() - t).abs() < 1e-9, "scale {f}");
            let s = sp3(&k, &q1, &x, d * f);
            assert!(
                s.is_exact() && s.iter().all(f64::is_finite),
                "scale {f}: {s:?}"
            );
            let s = sp2(&k, &q1, &k2, &rotate(&k2, 0.3, &q2));
            assert!(s.iter().all(|[a, b]| a.is_finite() && b.is_finite()));
            let s = sp4(&k2, &k, &q1, 0.1 * f);
            assert!(!s.is_empty() && s.iter().all(f64::is_finite));
        }
    }
    // The largest finite coordinates.
    let big = [f64::MAX, -f64::MAX, f64::MAX];
    let s = sp1(&Z, &big, &big);
    assert!(s.is_exact() && s.iter().all(f64::is_finite), "{s:?}");
    let s = sp3(&Z, &big, &big, f64::MAX);
    assert!(!s.is_empty() && s.iter().all(f64::is_finite), "{s:?}");
    assert!(sp4(&Y, &Z, &big, f64::MAX).iter().all(f64::is_finite));
    assert!(
        sp2(&Z, &big, &X, &big)
            .iter()
            .all(|[a, b]| a.is_finite() && b.is_finite())
    );
}

#[test]
fn axes_need_not_be_unit() {
    let s = sp1(&[0.0, 0.0, 3.0], &X, &Y);
    assert!(s.is_exact() && (s.first().unwrap() - FRAC_PI_2).abs() < 1e-15);
    let s = sp1(&[0.0, 0.0, 1e-310], &X, &Y);
    assert!(s.is_exact() && (s.first().unwrap() - FRAC_PI_2).abs() < 1e-15);
    let s = sp1(&[0.0, 0.0, -1e300], &X, &Y);
    assert!(s.is_exact() && (s.first().unwrap() + FRAC_PI_2).abs() < 1e-15);
}

/// Two axes, two points and a distance of one timed call.
type Case = (Vec3, Vec3, Vec3, Vec3, f64);

/// Rough cost per call (not an assertion): run in `--release` with `--ignored --nocapture`.
#[test]
#[ignore = "timing, for information"]
fn timing_per_call() {
    let mut rng = Rng::new(0x5EED_0053);
    let n = 4096;
    let cases: Vec<Case> = (0..n)
        .map(|_| {
            let (k1, k2) = (unit(&mut rng), unit(&mut rng));
            let p1: Vec3 = rng.uniform_array(-1.0, 1.0);
            let t = rng.uniform(-PI, PI);
            let p2 = rotate(&k2, -0.5, &rotate(&k1, t, &p1));
            (k1, k2, p1, p2, distance(&rotate(&k1, t, &p1), &p2))
        })
        .collect();
    let reps = 200;
    let time = |name: &str, f: &dyn Fn(&Case) -> f64| {
        let mut sum = 0.0;
        let start = Instant::now();
        for _ in 0..reps {
            for c in &cases {
                sum += f(black_box(c));
            }
        }
        let ns = start.elapsed().as_nanos() as f64 / (reps * n) as f64;
        println!("{name}: {ns:.1} ns per call (checksum {sum:.3})");
    };
    // A calibration on a shared machine: one libm atan2 of the same data.
    time("atan2 (baseline)", &|(_, _, p1, p2, _)| p1[0].atan2(p2[1]));
    time("sp1", &|(k1, _, p1, p2, _)| {
        sp1(k1, p1, p2).first().unwrap_or(0.0)
    });
    time("sp2", &|(k1, k2, p1, p2, _)| {
        sp2(k1, p1, k2, p2).iter().map(|[a, b]| a + b).sum()
    });
    time("sp3", &|(k1, _, p1, p2, d)| {
        sp3(k1, p1, p2, *d).iter().sum()
    });
    time("sp4", &|(k1, k2, p1, _, d)| {
        sp4(k2, k1, p1, 0.3 * d).iter().sum()
    });
}
