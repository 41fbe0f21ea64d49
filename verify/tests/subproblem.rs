//! Properties of the geometric subproblem solvers (`generated_kin::subproblem`) on random
//! instances, checked against rotations built independently (nalgebra's axis-angle):
//! - constructed from known angles: the known angles are among the solutions (modulo 2 pi),
//!   and every exact solution satisfies its equation within `1e-12` times the magnitudes;
//! - unreachable: only least-squares candidates, flagged so, no worse than a dense scan of the
//!   angle (10,000 samples; a 200 x 200 grid for SP2's two angles);
//! - the ends of SP3's and SP4's ranges: one double root, exact;
//! - any input, degenerate or extreme (zeros, points on axes, parallel axes, 1e-300 and
//!   1e300): finite values, never an empty result for a finite one, and scaling every length
//!   by a power of two changes nothing.
//!
//! Case counts are modest (`cases(256)`); set `PROPTEST_CASES` for a long run.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{PI, TAU};

use generated_kin::subproblem::{self, Solutions, Vec3};
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;
use verify::strategies::{cases, unit_vector};

const TOL: f64 = 1e-12;
const SCAN: usize = 10_000;

fn rot(k: &Vec3, t: f64, p: &Vec3) -> Vec3 {
    let axis = Unit::new_normalize(Vector3::from(*k));
    let r = Rotation3::from_axis_angle(&axis, t) * Vector3::from(*p);
    [r.x, r.y, r.z]
}

fn sub(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: &Vec3) -> f64 {
    Vector3::from(*a).norm()
}

fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross_norm(a: &Vec3, b: &Vec3) -> f64 {
    Vector3::from(*a).cross(&Vector3::from(*b)).norm()
}

fn max_abs(vs: &[&Vec3], extra: f64) -> f64 {
    vs.iter()
        .flat_map(|v| v.iter())
        .fold(extra.abs(), |m, x| m.max(x.abs()))
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let r = (a - b).rem_euclid(TAU);
    r.min(TAU - r)
}

/// The circle of `p` about the unit `k`, `t -> (k·p) k + cos t (p - (k·p) k) + sin t (k × p)`,
/// for the dense scans (plain arrays: cheaper than a rotation per sample in a debug build).
fn circle(k: &Vec3, p: &Vec3, n: usize) -> Vec<Vec3> {
    let along = dot(k, p);
    let centre = k.map(|x| x * along);
    let cos_part = sub(p, &centre);
    let sin_part: Vec3 = Vector3::from(*k).cross(&Vector3::from(*p)).into();
    (0..n)
        .map(|i| {
            let (s, c) = (-PI + TAU * i as f64 / n as f64).sin_cos();
            std::array::from_fn(|j| centre[j] + cos_part[j] * c + sin_part[j] * s)
        })
        .collect()
}

fn distance(a: &Vec3, b: &Vec3) -> f64 {
    let d = sub(a, b);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// The least of `f` over [`SCAN`] points of the circle of `p` about `k`.
fn scan_min(k: &Vec3, p: &Vec3, f: impl Fn(&Vec3) -> f64) -> f64 {
    circle(k, p, SCAN)
        .iter()
        .map(f)
        .fold(f64::INFINITY, f64::min)
}

fn point() -> impl Strategy<Value = Vec3> {
    proptest::array::uniform3(-2.0..2.0f64)
}

fn angle() -> impl Strategy<Value = f64> {
    -PI..PI
}

/// Every value finite, at least one, at most `N`.
fn well_formed<T: Copy, const N: usize>(
    s: &Solutions<T, N>,
    finite: impl Fn(T) -> bool,
) -> Result<(), TestCaseError> {
    prop_assert!(!s.is_empty() && s.len() <= N, "{} values", s.len());
    prop_assert!(s.iter().all(finite), "non-finite value");
    Ok(())
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(256),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sp1_recovers_the_angle(k in unit_vector(), p1 in point(), t in angle()) {
        let p2 = rot(&k, t, &p1);
        let s = subproblem::sp1(&k, &p1, &p2);
        well_formed(&s, f64::is_finite)?;
        prop_assert!(s.is_exact(), "{s:?}");
        let scale = max_abs(&[&p1, &p2], 0.0);
        let found = s.first().unwrap();
        let residual = norm(&sub(&rot(&k, found, &p1), &p2));
        prop_assert!(residual <= TOL * scale, "residual {residual:e}");
        // The angle is determined to about eps / (distance from the axis).
        let r = cross_norm(&k, &p1);
        if r > 1e-3 * scale {
            prop_assert!(angle_gap(found, t) <= 1e-12 * scale / r, "{found} vs {t}");
        }
    }

    #[test]
    fn sp1_off_height_is_least_squares(
        k in unit_vector(), p1 in point(), t in angle(), lift in 1e-6..1.0f64,
    ) {
        let p2 = rot(&k, t, &p1);
        let p2 = [p2[0] + lift * k[0], p2[1] + lift * k[1], p2[2] + lift * k[2]];
        let s = subproblem::sp1(&k, &p1, &p2);
        well_formed(&s, f64::is_finite)?;
        prop_assert!(s.is_least_squares());
        let f = |t: f64| norm(&sub(&rot(&k, t, &p1), &p2));
        let scale = max_abs(&[&p1, &p2], 0.0);
        let best = scan_min(&k, &p1, |x| distance(x, &p2));
        prop_assert!(f(s.first().unwrap()) <= best + TOL * scale);
    }

    #[test]
    fn sp2_recovers_the_angles(
        k1 in unit_vector(), k2 in unit_vector(), p1 in point(), t1 in angle(), t2 in angle(),
    ) {
        prop_assume!(cross_norm(&k1, &k2) > 1e-3);
        let x = rot(&k1, t1, &p1);
        let p2 = rot(&k2, -t2, &x);
        let s = subproblem::sp2(&k1, &p1, &k2, &p2);
        well_formed(&s, |[a, b]: [f64; 2]| a.is_finite() && b.is_finite())?;
        prop_assert!(s.is_exact(), "{s:?}");
        let scale = max_abs(&[&p1, &p2], 0.0);
        for [a, b] in s.iter() {
            let residual = norm(&sub(&rot(&k1, a, &p1), &rot(&k2, b, &p2)));
            prop_assert!(residual <= TOL * scale, "residual {residual:e} at {a}, {b}");
        }
        let on_axis = cross_norm(&k1, &p1).min(cross_norm(&k2, &p2)) < 1e-3 * scale;
        if !on_axis {
            prop_assert!(
                s.iter().any(|[a, b]| angle_gap(a, t1) < 1e-6 && angle_gap(b, t2) < 1e-6),
                "{s:?} lacks {t1}, {t2}"
            );
        }
    }

    #[test]
    fn sp2_least_squares_is_no_worse_than_a_grid(
        k1 in unit_vector(), k2 in unit_vector(), p1 in point(), p2 in point(),
    ) {
        let s = subproblem::sp2(&k1, &p1, &k2, &p2);
        well_formed(&s, |[a, b]: [f64; 2]| a.is_finite() && b.is_finite())?;
        let f = |a: f64, b: f64| norm(&sub(&rot(&k1, a, &p1), &rot(&k2, b, &p2)));
        let scale = max_abs(&[&p1, &p2], 0.0);
        // Random lengths differ: never exact (the residual is at least ||p1| - |p2||).
        let gap = (norm(&p1) - norm(&p2)).abs();
        if gap > 1e-9 * scale {
            prop_assert!(s.is_least_squares(), "{s:?}");
        }
        let (c1, c2) = (circle(&k1, &p1, 200), circle(&k2, &p2, 200));
        let best = c1
            .iter()
            .flat_map(|x| c2.iter().map(move |y| distance(x, y)))
            .fold(f64::INFINITY, f64::min);
        for [a, b] in s.iter() {
            prop_assert!(f(a, b) <= best + TOL * scale, "{} > grid {best}", f(a, b));
            prop_assert!(f(a, b) >= gap - TOL * scale);
        }
    }

    #[test]
    fn sp3_recovers_the_angle(k in unit_vector(), p1 in point(), p2 in point(), t in angle()) {
        let d = norm(&sub(&rot(&k, t, &p1), &p2));
        let s = subproblem::sp3(&k, &p1, &p2, d);
        well_formed(&s, f64::is_finite)?;
        prop_assert!(s.is_exact(), "{s:?}");
        let scale = max_abs(&[&p1, &p2], d);
        for found in s.iter() {
            let residual = (norm(&sub(&rot(&k, found, &p1), &p2)) - d).abs();
            prop_assert!(residual <= TOL * scale, "residual {residual:e}");
        }
        // Conditioning: the distance's slope at t is r1 r2 |sin(t - phi)| / d.
        let slope = {
            let h = 1e-6;
            let f = |t: f64| norm(&sub(&rot(&k, t, &p1), &p2));
            ((f(t + h) - f(t - h)) / (2.0 * h)).abs()
        };
        if slope > 1e-3 * scale {
            let best = s.iter().map(|x| angle_gap(x, t)).fold(f64::INFINITY, f64::min);
            prop_assert!(best <= 1e-12 * scale / slope + 1e-12, "{s:?} lacks {t}");
        }
    }

    #[test]
    fn sp3_out_of_range_is_least_squares_and_ends_are_double_roots(
        k in unit_vector(), p1 in point(), p2 in point(), beyond in 1e-6..1.0f64,
    ) {
        let r1 = cross_norm(&k, &p1);
        let r2 = cross_norm(&k, &p2);
        let dz = dot(&k, &p1) - dot(&k, &p2);
        let d_min = dz.hypot(r1 - r2);
        let d_max = dz.hypot(r1 + r2);
        prop_assume!(d_max - d_min > 1e-6);
        let f = |t: f64| norm(&sub(&rot(&k, t, &p1), &p2));
        for d in [d_max + beyond, d_min * (1.0 - beyond)] {
            prop_assume!((d - d_min).abs() > 1e-9 && (d - d_max).abs() > 1e-9);
            let s = subproblem::sp3(&k, &p1, &p2, d);
            well_formed(&s, f64::is_finite)?;
            prop_assert!(s.is_least_squares() && s.len() == 1, "d = {d}: {s:?}");
            let scale = max_abs(&[&p1, &p2], d);
            let best = scan_min(&k, &p1, |x| (distance(x, &p2) - d).abs());
            prop_assert!((f(s.first().unwrap()) - d).abs() <= best + TOL * scale);
        }
        for d in [d_min, d_max] {
            let s = subproblem::sp3(&k, &p1, &p2, d);
            prop_assert!(s.is_exact() && s.len() == 1, "d = {d} at an end: {s:?}");
            let scale = max_abs(&[&p1, &p2], d);
            prop_assert!((f(s.first().unwrap()) - d).abs() <= 4.0 * TOL * scale);
        }
    }

    #[test]
    fn sp4_recovers_the_angle(h in unit_vector(), k in unit_vector(), p in point(), t in angle()) {
        let d = dot(&h, &rot(&k, t, &p));
        let s = subproblem::sp4(&h, &k, &p, d);
        well_formed(&s, f64::is_finite)?;
        prop_assert!(s.is_exact(), "{s:?}");
        let scale = max_abs(&[&p], d);
        for found in s.iter() {
            let residual = (dot(&h, &rot(&k, found, &p)) - d).abs();
            prop_assert!(residual <= TOL * scale, "residual {residual:e}");
        }
        let slope = dot(&h, &Vector3::from(k).cross(&Vector3::from(rot(&k, t, &p))).into()).abs();
        if slope > 1e-3 * scale {
            let best = s.iter().map(|x| angle_gap(x, t)).fold(f64::INFINITY, f64::min);
            prop_assert!(best <= 1e-12 * scale / slope + 1e-12, "{s:?} lacks {t}");
        }
    }

    #[test]
    fn sp4_out_of_range_is_least_squares_and_ends_are_double_roots(
        h in unit_vector(), k in unit_vector(), p in point(), beyond in 1e-6..1.0f64,
    ) {
        let centre = dot(&k, &p) * dot(&k, &h);
        let radius = cross_norm(&k, &h) * cross_norm(&k, &p);
        prop_assume!(radius > 1e-6);
        let f = |t: f64| dot(&h, &rot(&k, t, &p));
        for d in [centre + radius + beyond, centre - radius - beyond] {
            let s = subproblem::sp4(&h, &k, &p, d);
            well_formed(&s, f64::is_finite)?;
            prop_assert!(s.is_least_squares() && s.len() == 1, "d = {d}: {s:?}");
            let scale = max_abs(&[&p], d);
            let best = scan_min(&k, &p, |x| (dot(x, &h) - d).abs());
            prop_assert!((f(s.first().unwrap()) - d).abs() <= best + TOL * scale);
        }
        for d in [centre + radius, centre - radius] {
            let s = subproblem::sp4(&h, &k, &p, d);
            prop_assert!(s.is_exact() && s.len() == 1, "d = {d} at an end: {s:?}");
            let scale = max_abs(&[&p], d);
            prop_assert!((f(s.first().unwrap()) - d).abs() <= 4.0 * TOL * scale);
        }
    }
}

/// A coordinate from a mix of the awkward: zero, exact units, tiny and huge, random.
fn awkward() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        1 => Just(1.0),
        1 => Just(-1.0),
        1 => Just(1e-300),
        1 => Just(-1e300),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN_POSITIVE / 8.0),
        3 => -2.0..2.0f64,
    ]
}

fn awkward_vector() -> impl Strategy<Value = Vec3> {
    proptest::array::uniform3(awkward())
}

/// An axis: a random unit one, a coordinate axis, or an awkward (non-unit, maybe zero) one.
fn any_axis() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        unit_vector(),
        Just([0.0, 0.0, 1.0]),
        Just([1.0, 0.0, 0.0]),
        awkward_vector(),
    ]
}

fn finite_all(s: &[f64]) -> bool {
    s.iter().all(|x| x.is_finite())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn awkward_inputs_give_finite_flagged_results(
        k1 in any_axis(), k2 in any_axis(), p1 in awkward_vector(), p2 in awkward_vector(),
        d in awkward(),
    ) {
        // An empty result means a zero axis (every input here is finite).
        let zero = |k: &Vec3| k.iter().all(|&x| x == 0.0);
        let s1 = subproblem::sp1(&k1, &p1, &p2);
        prop_assert!(finite_all(s1.as_slice()) && s1.is_empty() == zero(&k1), "{s1:?}");
        let s2 = subproblem::sp2(&k1, &p1, &k2, &p2);
        let flat: Vec<f64> = s2.iter().flatten().collect();
        prop_assert!(finite_all(&flat) && s2.is_empty() == (zero(&k1) || zero(&k2)), "{s2:?}");
        let s3 = subproblem::sp3(&k1, &p1, &p2, d);
        prop_assert!(finite_all(s3.as_slice()) && s3.is_empty() == zero(&k1), "{s3:?}");
        let s4 = subproblem::sp4(&k2, &k1, &p1, d);
        prop_assert!(
            finite_all(s4.as_slice()) && s4.is_empty() == (zero(&k1) || zero(&k2)),
            "{s4:?}"
        );
        for s in [s1.as_slice(), s3.as_slice(), s4.as_slice()] {
            prop_assert!(s.iter().all(|x| x.abs() <= PI));
        }
    }

    #[test]
    fn scaling_every_length_by_a_power_of_two_changes_nothing(
        k1 in unit_vector(), k2 in unit_vector(), p1 in point(), p2 in point(),
        d in 0.0..4.0f64, exponent in prop_oneof![Just(-700), Just(-300), Just(300), Just(700)],
    ) {
        let f = 2f64.powi(exponent);
        let sc = |p: &Vec3| [p[0] * f, p[1] * f, p[2] * f];
        let (q1, q2) = (sc(&p1), sc(&p2));
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| angle_gap(*x, *y) <= 1e-14)
        };
        let flags = |e: bool, g: bool| (e, g);
        let (a, b) = (subproblem::sp1(&k1, &p1, &p2), subproblem::sp1(&k1, &q1, &q2));
        prop_assert!(same(a.as_slice(), b.as_slice()));
        prop_assert_eq!(flags(a.is_exact(), a.is_degenerate()), flags(b.is_exact(), b.is_degenerate()));
        let (a, b) = (subproblem::sp2(&k1, &p1, &k2, &p2), subproblem::sp2(&k1, &q1, &k2, &q2));
        let fa: Vec<f64> = a.iter().flatten().collect();
        let fb: Vec<f64> = b.iter().flatten().collect();
        prop_assert!(same(&fa, &fb), "{a:?} {b:?}");
        prop_assert_eq!(flags(a.is_exact(), a.is_degenerate()), flags(b.is_exact(), b.is_degenerate()));
        let (a, b) = (subproblem::sp3(&k1, &p1, &p2, d), subproblem::sp3(&k1, &q1, &q2, d * f));
        prop_assert!(same(a.as_slice(), b.as_slice()), "{a:?} {b:?}");
        prop_assert_eq!(flags(a.is_exact(), a.is_degenerate()), flags(b.is_exact(), b.is_degenerate()));
        let (a, b) = (subproblem::sp4(&k2, &k1, &p1, d), subproblem::sp4(&k2, &k1, &q1, d * f));
        prop_assert!(same(a.as_slice(), b.as_slice()), "{a:?} {b:?}");
        prop_assert_eq!(flags(a.is_exact(), a.is_degenerate()), flags(b.is_exact(), b.is_degenerate()));
    }
}
