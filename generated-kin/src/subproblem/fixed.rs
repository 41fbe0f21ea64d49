//! The subproblems with the parts of their input that a plan knows before the target (its axes
//! and constant points) prepared once: the same arithmetic as [`sp1_turn`], [`sp2_turns`],
//! [`sp3_turns`] and [`sp4_turns`] (bit for bit), without recomputing those parts per call.
//!
//! Each prepared form holds its inputs as the general function would use them (axes through
//! [`unit_axis`]) and the products of them alone; a call whose inputs need the general
//! function's scaling (the largest coordinate outside `[2^-250, 2^250]`, zero, or NaN) runs the
//! general function instead, so every result is the general function's. Everything is `const`,
//! so that an arm's plan prepares them at compile time.

#[cfg(feature = "std")]
use super::lanes::{self, L, Turns, V3};
use super::sp1::{AboutAxis, sp1_turn};
use super::sp2::{TurnPairs, nearest_in_plane, parallel};
use super::sp3::sp3_turns;
use super::sp4::sp4_turns;
use super::turn::Turn;
use super::vector::{
    Vec3, abs, combine, cross, dot, max_abs, max_or_nan, norm, scaled, sqrt_const,
};
use super::{DOUBLE_ROOT_SINE, Solutions};
use crate::math;

/// A `const fn` and a run-time `fn` of one body in which `sqrt` is the square root:
/// [`sqrt_const`] in the first (a plan's constants, at compile time), the hardware's in the
/// second (per solve, for data moved by a 7R arm's free joint); both give the same bits.
macro_rules! const_and_runtime {
    ($(#[$attr:meta])* fn $const_name:ident | $runtime_name:ident ($($args:tt)*) -> $ret:ty $body:block) => {
        $(#[$attr])*
        pub(crate) const fn $const_name($($args)*) -> $ret {
            const fn sqrt(x: f64) -> f64 {
                sqrt_const(x)
            }
            $body
        }
        $(#[$attr])*
        #[inline(always)]
        pub(crate) fn $runtime_name($($args)*) -> $ret {
            #[inline(always)]
            fn sqrt(x: f64) -> f64 {
                math::sqrt(x)
            }
            $body
        }
    };
}

/// The range of the largest coordinate in which the general functions do not scale their
/// inputs (see `vector::scale_factor`).
const LOW: f64 = f64::from_bits((1023 - 250) << 52);
const HIGH: f64 = f64::from_bits((1023 + 250) << 52);

/// Whether a call whose largest coordinate is `m` is computed unscaled (false also for NaN).
#[inline(always)]
fn unscaled(m: f64) -> bool {
    (LOW..=HIGH).contains(&m)
}

/// `k` as `vector::unit_axis` returns it, in `const` (`None` for an axis it would normalise, zero or
/// not finite: the prepared forms then always run the general function).
const fn unit_axis_const(k: &Vec3) -> Option<Vec3> {
    let n2 = dot(k, k);
    if abs(n2 - 1.0) <= 8.0 * f64::EPSILON {
        Some(*k)
    } else {
        None
    }
}

/// The parts of SP1 and SP3 that depend on the axis `k` and the first point `p1` alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixedFirst {
    k: Vec3,
    p1: Vec3,
    /// `k x p1`, `|k x p1|`, `k . p1`, the largest coordinate of `p1`.
    u1: Vec3,
    r1: f64,
    along1: f64,
    m1: f64,
    /// Whether `k` passes `vector::unit_axis` unchanged (else every call is general).
    ready: bool,
}

impl FixedFirst {
    const_and_runtime! {
        /// The parts of `k` (an axis) and `p1`.
        fn new | new_runtime(k: &Vec3, p1: &Vec3) -> FixedFirst {
            let (k, ready) = match unit_axis_const(k) {
                Some(k) => (k, true),
                None => (*k, false),
            };
            let u1 = cross(&k, p1);
            FixedFirst {
                k,
                p1: *p1,
                u1,
                r1: sqrt(dot(&u1, &u1)),
                along1: dot(&k, p1),
                m1: max_abs(p1),
                ready,
            }
        }
    }

    /// [`AboutAxis::new`] of `(k, p1, p2)`, the parts of `p1` reused.
    #[inline(always)]
    fn about(&self, p2: &Vec3) -> AboutAxis {
        let u2 = cross(&self.k, p2);
        AboutAxis {
            a: dot(&self.u1, &u2),
            b: dot(&self.u1, p2),
            r1: self.r1,
            r2: norm(&u2),
            dz: self.along1 - dot(&self.k, p2),
        }
    }

    /// [`sp1_turn`]`(k, p1, p2, tol)`.
    #[inline(always)]
    pub(crate) fn sp1(&self, p2: &Vec3, tol: f64) -> Solutions<Turn, 1> {
        let m = max_or_nan(self.m1, max_abs(p2));
        if !(self.ready && unscaled(m)) {
            return sp1_turn(&self.k, &self.p1, p2, tol);
        }
        let g = self.about(p2);
        let tol_abs = tol * m;
        Solutions::from_values(
            &[g.closest()],
            Turn::new(1.0, 0.0),
            g.closest_within(tol_abs),
            g.is_free(tol_abs),
        )
    }
}

/// SP3 with the axis and both points fixed: only the distance varies per call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixedSp3 {
    k: Vec3,
    p1: Vec3,
    p2: Vec3,
    a: f64,
    b: f64,
    r1: f64,
    r2: f64,
    dz: f64,
    d_min: f64,
    d_max: f64,
    /// `r1^2 + r2^2 + dz^2`, in the general function's order.
    squares: f64,
    /// The largest coordinate of `p1` and `p2`.
    m12: f64,
    ready: bool,
}

impl FixedSp3 {
    const_and_runtime! {
        /// The parts of `(k, p1, p2)`.
        fn new | new_runtime(k: &Vec3, p1: &Vec3, p2: &Vec3) -> FixedSp3 {
            let (k, ready) = match unit_axis_const(k) {
                Some(k) => (k, true),
                None => (*k, false),
            };
            let (u1, u2) = (cross(&k, p1), cross(&k, p2));
            let (r1, r2) = (sqrt(dot(&u1, &u1)), sqrt(dot(&u2, &u2)));
            let dz = dot(&k, p1) - dot(&k, p2);
            let lo = r1 - r2;
            let hi = r1 + r2;
            let (m1, m2) = (max_abs(p1), max_abs(p2));
            FixedSp3 {
                k,
                p1: *p1,
                p2: *p2,
                a: dot(&u1, &u2),
                b: dot(&u1, p2),
                r1,
                r2,
                dz,
                d_min: sqrt(dz * dz + lo * lo),
                d_max: sqrt(dz * dz + hi * hi),
                squares: r1 * r1 + r2 * r2 + dz * dz,
                m12: if m2 > m1 { m2 } else { m1 },
                ready,
            }
        }
    }

    /// How far `d` is outside the distances the circle reaches, `[d_min, d_max]` (0 inside):
    /// a lower bound of the distance residual of every angle.
    #[inline(always)]
    pub(crate) fn miss(&self, d: f64) -> f64 {
        (self.d_min - d).max(d - self.d_max).max(0.0)
    }

    /// [`sp3_turns`]`(k, p1, p2, d, tol)`.
    #[inline(always)]
    pub(crate) fn solve(&self, d: f64, tol: f64) -> Solutions<Turn, 2> {
        let m = max_or_nan(self.m12, abs(d));
        if !(self.ready && unscaled(m)) {
            return sp3_turns(&self.k, &self.p1, &self.p2, d, tol);
        }
        let g = AboutAxis {
            a: self.a,
            b: self.b,
            r1: self.r1,
            r2: self.r2,
            dz: self.dz,
        };
        let tol_abs = tol * m;
        let one = |t: Turn, exact: bool, free: bool| {
            Solutions::from_values(&[t], Turn::new(1.0, 0.0), exact, free)
        };
        let (d_min, d_max) = (self.d_min, self.d_max);
        if g.is_free_with(tol_abs, d_min, d_max) {
            let reached = d >= d_min - tol_abs && d <= d_max + tol_abs;
            return one(g.closest(), reached, true);
        }
        if d <= d_min {
            return one(g.closest(), d >= d_min - tol_abs, false);
        }
        if d >= d_max {
            return one(g.farthest(), d <= d_max + tol_abs, false);
        }
        let c = 0.5 * (self.squares - d * d);
        let w = 0.5 * math::sqrt((d - d_min) * (d + d_min) * ((d_max - d) * (d_max + d)));
        if w <= DOUBLE_ROOT_SINE * g.r1 * g.r2 {
            let end = if d - d_min <= d_max - d {
                g.closest()
            } else {
                g.farthest()
            };
            return one(end, true, false);
        }
        let (a, b) = (g.a, g.b);
        let plus = Turn::new(a * c - b * w, b * c + a * w);
        let minus = Turn::new(a * c + b * w, b * c - a * w);
        Solutions::from_values(&[plus, minus], Turn::new(1.0, 0.0), true, false)
    }
}

/// SP4 with the direction `h` and the axis `k` fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixedSp4 {
    h: Vec3,
    k: Vec3,
    /// `k x h`, `k . h`.
    kxh: Vec3,
    kh: f64,
    ready: bool,
}

impl FixedSp4 {
    /// The parts of `(h, k)` (no square root: one function for both times).
    pub(crate) const fn new(h: &Vec3, k: &Vec3) -> FixedSp4 {
        let (uh, uk) = (unit_axis_const(h), unit_axis_const(k));
        let ready = uh.is_some() && uk.is_some();
        FixedSp4 {
            h: *h,
            k: *k,
            kxh: cross(k, h),
            kh: dot(k, h),
            ready,
        }
    }

    /// [`sp4_turns`]`(h, k, p, d, tol)`.
    #[inline(always)]
    pub(crate) fn solve(&self, p: &Vec3, d: f64, tol: f64) -> Solutions<Turn, 2> {
        let m = max_or_nan(max_abs(p), abs(d));
        if !(self.ready && unscaled(m)) {
            return sp4_turns(&self.h, &self.k, p, d, tol);
        }
        let kxp = cross(&self.k, p);
        let a = dot(&kxp, &self.kxh);
        let b = dot(&kxp, &self.h);
        let c = d - dot(&self.k, p) * self.kh;
        sp4_roots(a, b, c, math::sqrt(a * a + b * b), tol * m)
    }

    const_and_runtime! {
        /// SP4 of a fixed point too: only the height varies.
        fn with_point | with_point_runtime(&self, p: &Vec3) -> FixedSp4Point {
            let kxp = cross(&self.k, p);
            let a = dot(&kxp, &self.kxh);
            let b = dot(&kxp, &self.h);
            FixedSp4Point {
                axes: *self,
                p: *p,
                a,
                b,
                e: dot(&self.k, p) * self.kh,
                r: sqrt(a * a + b * b),
                m: max_abs(p),
            }
        }
    }
}

/// SP4 with `h`, `k` and `p` fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixedSp4Point {
    axes: FixedSp4,
    p: Vec3,
    a: f64,
    b: f64,
    /// `(k . p)(k . h)`, `sqrt(a^2 + b^2)`, the largest coordinate of `p`.
    e: f64,
    r: f64,
    m: f64,
}

impl FixedSp4Point {
    /// [`sp4_turns`]`(h, k, p, d, tol)`.
    #[inline(always)]
    pub(crate) fn solve(&self, d: f64, tol: f64) -> Solutions<Turn, 2> {
        let m = max_or_nan(self.m, abs(d));
        if !(self.axes.ready && unscaled(m)) {
            return sp4_turns(&self.axes.h, &self.axes.k, &self.p, d, tol);
        }
        sp4_roots(self.a, self.b, d - self.e, self.r, tol * m)
    }
}

/// The roots of `e + a cos t + b sin t = d` from `c = d - e` and `r = sqrt(a^2 + b^2)`, as
/// [`sp4_turns`] takes them.
#[inline(always)]
fn sp4_roots(a: f64, b: f64, c: f64, r: f64, tol_abs: f64) -> Solutions<Turn, 2> {
    let one = |t: Turn, exact: bool, free: bool| {
        Solutions::from_values(&[t], Turn::new(1.0, 0.0), exact, free)
    };
    if r <= tol_abs {
        return one(Turn::new(a, b), c <= r + tol_abs && c >= -r - tol_abs, true);
    }
    if c >= r {
        return one(Turn::new(a, b), c <= r + tol_abs, false);
    }
    if c <= -r {
        return one(Turn::new(-a, -b), c >= -r - tol_abs, false);
    }
    let w = math::sqrt((r - c) * (r + c));
    if w <= DOUBLE_ROOT_SINE * r {
        let top = if c > 0.0 { 1.0 } else { -1.0 };
        return one(Turn::new(top * a, top * b), true, false);
    }
    let plus = Turn::new(a * c - b * w, b * c + a * w);
    let minus = Turn::new(a * c + b * w, b * c - a * w);
    Solutions::from_values(&[plus, minus], Turn::new(1.0, 0.0), true, false)
}

/// SP2 with both axes fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixedSp2 {
    k1: Vec3,
    k2: Vec3,
    /// `k1 x k2`, its squared length, `k1 . k2`.
    w: Vec3,
    s2: f64,
    c: f64,
    ready: bool,
}

/// The parts of one SP2 point: its length, direction, height along its axis and the cross
/// product with it (as `sp2_turns` computes them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sp2Point {
    p: Vec3,
    n: f64,
    u: Vec3,
    a: f64,
    /// `k x u` and its squared length.
    kxu: Vec3,
    kxu2: f64,
    m: f64,
}

impl Sp2Point {
    /// The parts of `p` about the unit axis `k`.
    #[inline(always)]
    pub(crate) fn new(k: &Vec3, p: &Vec3) -> Sp2Point {
        let n = norm(p);
        Sp2Point::with_norm(k, p, n, max_abs(p))
    }

    /// [`Sp2Point::new`] in `const`, for plan constants (finite).
    pub(crate) const fn new_const(k: &Vec3, p: &Vec3) -> Sp2Point {
        Sp2Point::with_norm(k, p, sqrt_const(dot(p, p)), max_abs(p))
    }

    #[inline(always)]
    const fn with_norm(k: &Vec3, p: &Vec3, n: f64, m: f64) -> Sp2Point {
        let u = scaled(p, 1.0 / n);
        let kxu = cross(k, &u);
        Sp2Point {
            p: *p,
            n,
            u,
            a: dot(k, &u),
            kxu,
            kxu2: dot(&kxu, &kxu),
            m,
        }
    }
}

impl FixedSp2 {
    /// The parts of the axes `k1`, `k2`.
    pub(crate) const fn new(k1: &Vec3, k2: &Vec3) -> FixedSp2 {
        let ready = unit_axis_const(k1).is_some() && unit_axis_const(k2).is_some();
        let w = cross(k1, k2);
        FixedSp2 {
            k1: *k1,
            k2: *k2,
            w,
            s2: dot(&w, &w),
            c: dot(k1, k2),
            ready,
        }
    }

    /// The first point's parts (about `k1`), to share between calls.
    #[inline(always)]
    pub(crate) fn first(&self, p1: &Vec3) -> Sp2Point {
        Sp2Point::new(&self.k1, p1)
    }

    /// [`FixedSp2::first`] with `|p1|` known (computed as `norm(p1)`).
    #[inline(always)]
    pub(crate) fn first_with_norm(&self, p1: &Vec3, n: f64) -> Sp2Point {
        Sp2Point::with_norm(&self.k1, p1, n, max_abs(p1))
    }

    /// The second point's parts (about `k2`).
    #[inline(always)]
    pub(crate) fn second(&self, p2: &Vec3) -> Sp2Point {
        Sp2Point::new(&self.k2, p2)
    }

    /// The second point's parts in `const` (a plan constant; [`FixedSp2::second`] at run
    /// time gives the same).
    pub(crate) const fn second_const(&self, p2: &Vec3) -> Sp2Point {
        Sp2Point::new_const(&self.k2, p2)
    }

    /// [`sp2_turns`](super::sp2_turns)`(k1, p1, k2, p2, tol)` of the points' parts. With
    /// `only = Some(i)`, the root `i` alone is computed (the other is left as `(1, 0)`, the
    /// count and flags as for both).
    #[inline(always)]
    pub(crate) fn solve(
        &self,
        one: &Sp2Point,
        two: &Sp2Point,
        tol: f64,
        only: Option<usize>,
    ) -> TurnPairs {
        let m = max_or_nan(one.m, two.m);
        if !(self.ready && unscaled(m)) {
            return super::sp2::sp2_turns(&self.k1, &one.p, &self.k2, &two.p, tol);
        }
        let tol_abs = tol * m;
        let (n1, n2) = (one.n, two.n);
        if n1 <= tol_abs || n2 <= tol_abs {
            let both = n1 <= tol_abs && n2 <= tol_abs;
            return Solutions::from_values(
                &[[Turn::new(1.0, 0.0); 2]],
                [Turn::new(1.0, 0.0); 2],
                both,
                true,
            );
        }
        let (k1, k2, w, s2, c) = (&self.k1, &self.k2, &self.w, self.s2, self.c);
        if s2 <= tol * tol {
            return parallel(k1, &one.p, &two.p, tol_abs);
        }
        let (u1, u2) = (&one.u, &two.u);
        let (a1, a2) = (one.a, two.a);
        let alpha = (a1 - c * a2) / s2;
        let beta = (a2 - c * a1) / s2;
        let g = 1.0 - alpha * a1 - beta * a2;
        let free = one.kxu2 <= tol * tol || two.kxu2 <= tol * tol;
        if g > 0.25 * tol * tol {
            let gamma = math::sqrt(g / s2);
            let v = combine(alpha, k1, beta, k2);
            let mut pairs = [[Turn::new(1.0, 0.0); 2]; 2];
            for (i, (pair, sign)) in pairs.iter_mut().zip([1.0, -1.0]).enumerate() {
                if only.is_some_and(|o| o != i) {
                    continue;
                }
                let x = combine(1.0, &v, sign * gamma, w);
                *pair = [turn_with(&one.kxu, k1, &x), turn_with(&two.kxu, k2, &x)];
            }
            let exact = abs(n1 - n2) <= tol_abs;
            return Solutions::from_values(&pairs, [Turn::new(1.0, 0.0); 2], exact, free);
        }
        nearest_in_plane(k1, u1, n1, k2, u2, n2, c, s2, tol_abs, free)
    }
}

/// `sp2::turn(k, u, x)` with `k x u` given.
#[inline(always)]
fn turn_with(kxu: &Vec3, k: &Vec3, x: &Vec3) -> Turn {
    Turn::new(dot(kxu, &cross(k, x)), dot(kxu, x))
}

/// The lanes forms (`lanes`), for the plans' several branches or free values at once.
#[cfg(feature = "std")]
mod in_lanes {
    use super::*;

    /// [`Sp2Point`] in lanes.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Sp2Lanes {
        n: L,
        a: L,
        kxu: V3,
        kxu2: L,
        m: L,
    }

    impl Sp2Point {
        /// The point in every lane.
        #[inline(always)]
        pub(crate) fn splat(&self) -> Sp2Lanes {
            Sp2Lanes {
                n: L::splat(self.n),
                a: L::splat(self.a),
                kxu: lanes::splat3(&self.kxu),
                kxu2: L::splat(self.kxu2),
                m: L::splat(self.m),
            }
        }
    }

    impl Sp2Lanes {
        /// [`Sp2Point::new`] of `p` about `k`, lane by lane.
        #[inline(always)]
        fn new(k: &Vec3, p: &V3) -> Sp2Lanes {
            let n = lanes::dot(p, p).sqrt();
            let u = lanes::scaled(p, L::ONE / n);
            let k = lanes::splat3(k);
            let kxu = lanes::cross(&k, &u);
            Sp2Lanes {
                n,
                a: lanes::dot(&k, &u),
                kxu,
                kxu2: lanes::dot(&kxu, &kxu),
                m: lanes::max_abs(p),
            }
        }
    }

    /// One root per lane of [`FixedSp2::solve_lanes`]: the two turns, whether exact, and the lanes
    /// whose SP2 is not the common case (two roots of meeting cones, no free angle, unscaled): those
    /// need [`FixedSp2::solve`].
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Sp2Roots {
        pub t1: Turns,
        pub t2: Turns,
        pub exact: L,
        pub other: L,
    }

    /// Whether each lane's largest coordinate `m` is one the general functions do not scale.
    #[inline(always)]
    fn unscaled_lanes(m: L) -> L {
        m.simd_ge(L::splat(LOW)) & m.simd_le(L::splat(HIGH))
    }

    impl FixedSp2 {
        /// [`FixedSp2::first`] of a point per lane.
        #[inline(always)]
        pub(crate) fn first_lanes(&self, p1: &V3) -> Sp2Lanes {
            Sp2Lanes::new(&self.k1, p1)
        }

        /// [`FixedSp2::second`] of a point per lane.
        #[inline(always)]
        pub(crate) fn second_lanes(&self, p2: &V3) -> Sp2Lanes {
            Sp2Lanes::new(&self.k2, p2)
        }

        /// [`FixedSp2::solve`] in lanes, the common case: lane `i`'s root is the first
        /// (`gamma > 0`) where `sign` is `1`, the second where it is `-1`.
        #[inline(always)]
        pub(crate) fn solve_lanes(
            &self,
            one: &Sp2Lanes,
            two: &Sp2Lanes,
            tol: f64,
            sign: L,
        ) -> Sp2Roots {
            let m = lanes::max_or_nan(one.m, two.m);
            let tol_abs = L::splat(tol) * m;
            let (n1, n2) = (one.n, two.n);
            let (k1, k2) = (lanes::splat3(&self.k1), lanes::splat3(&self.k2));
            let (s2, c) = (L::splat(self.s2), L::splat(self.c));
            let (a1, a2) = (one.a, two.a);
            let alpha = (a1 - c * a2) / s2;
            let beta = (a2 - c * a1) / s2;
            let g = L::ONE - alpha * a1 - beta * a2;
            let tol2 = L::splat(tol * tol);
            let free = one.kxu2.simd_le(tol2) | two.kxu2.simd_le(tol2);
            let meet = g.simd_gt(L::splat(0.25 * tol * tol));
            let short = n1.simd_le(tol_abs) | n2.simd_le(tol_abs);
            let common = if self.ready && self.s2 > tol * tol {
                unscaled_lanes(m) & !short & !free & meet
            } else {
                L::ZERO
            };
            let gamma = (g / s2).sqrt();
            let v = lanes::combine(alpha, &k1, beta, &k2);
            let x = lanes::combine(L::ONE, &v, sign * gamma, &lanes::splat3(&self.w));
            let turn = |kxu: &V3, k: &V3| Turns {
                x: lanes::dot(kxu, &lanes::cross(k, &x)),
                y: lanes::dot(kxu, &x),
            };
            Sp2Roots {
                t1: turn(&one.kxu, &k1),
                t2: turn(&two.kxu, &k2),
                exact: (n1 - n2).abs().simd_le(tol_abs),
                other: !common,
            }
        }
    }

    impl FixedFirst {
        /// [`FixedFirst::sp1`] in lanes, the common case: the turn, whether exact, and the
        /// lanes not in the common case (far scales, or not clearly off the axis), which need the
        /// one-lane function.
        #[inline(always)]
        pub(crate) fn sp1_lanes(&self, p2: &V3, tol: f64) -> (Turns, L, L) {
            let m = lanes::max_or_nan(L::splat(self.m1), lanes::max_abs(p2));
            let k = lanes::splat3(&self.k);
            let u1 = lanes::splat3(&self.u1);
            let u2 = lanes::cross(&k, p2);
            let r1 = L::splat(self.r1);
            let r2 = lanes::dot(&u2, &u2).sqrt();
            let dz = L::splat(self.along1) - lanes::dot(&k, p2);
            let tol_abs = L::splat(tol) * m;
            let lo = r1 - r2;
            let exact = (dz * dz + lo * lo).simd_le(tol_abs * tol_abs);
            // `AboutAxis::is_free`'s first test: a product this large is not free.
            let product = L::splat(4.0) * r1 * r2;
            let clearly = product.simd_gt(L::splat(4.0) * tol_abs * (dz.abs() + r1 + r2));
            let common = if self.ready {
                unscaled_lanes(m) & clearly
            } else {
                L::ZERO
            };
            let turn = Turns {
                x: lanes::dot(&u1, &u2),
                y: lanes::dot(&u1, p2),
            };
            (turn, exact, !common)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::sp1::sp1_turn;
    use super::super::sp2::sp2_turns;
    use super::super::sp3::sp3_turns;
    use super::super::sp4::sp4_turns;
    use super::*;
    use crate::rng::XorShift;

    fn unit(rng: &mut XorShift) -> Vec3 {
        let v: Vec3 = rng.uniform_array(-1.0, 1.0);
        scaled(&v, 1.0 / norm(&v))
    }

    /// Every prepared form gives the general function's result bit for bit, on random data,
    /// degenerate data (points on the axis, parallel axes, far scales) and every tolerance.
    #[test]
    fn prepared_forms_equal_the_general_functions() {
        let mut rng = XorShift::new(0xf1ed);
        for trial in 0..20_000 {
            let k = unit(&mut rng);
            let k2 = if trial % 13 == 0 { k } else { unit(&mut rng) };
            let mut p1: Vec3 = rng.uniform_array(-2.0, 2.0);
            let mut p2: Vec3 = rng.uniform_array(-2.0, 2.0);
            if trial % 17 == 1 {
                p1 = scaled(&k, 0.7);
            }
            if trial % 19 == 2 {
                p2 = [0.0; 3];
            }
            let far = [1.0, 1e-80, 1e90, 1e-300, 1e300][trial % 5];
            let p2f = scaled(&p2, far);
            let d = rng.uniform(0.0, 3.0) * if trial % 23 == 3 { far } else { 1.0 };
            let tol = [1e-12, 1e-10, 1e-3][trial % 3];
            let first = FixedFirst::new(&k, &p1);
            assert_eq!(first, FixedFirst::new_runtime(&k, &p1));
            assert_eq!(
                first.sp1(&p2f, tol),
                sp1_turn(&k, &p1, &p2f, tol),
                "{trial}"
            );
            let three = FixedSp3::new(&k, &p1, &p2);
            assert_eq!(three, FixedSp3::new_runtime(&k, &p1, &p2));
            assert_eq!(
                three.solve(d, tol),
                sp3_turns(&k, &p1, &p2, d, tol),
                "{trial}"
            );
            let four = FixedSp4::new(&k2, &k);
            assert_eq!(
                four.solve(&p2f, d, tol),
                sp4_turns(&k2, &k, &p2f, d, tol),
                "{trial}"
            );
            let four_p = four.with_point(&p1);
            assert_eq!(four_p, four.with_point_runtime(&p1));
            assert_eq!(
                four_p.solve(d, tol),
                sp4_turns(&k2, &k, &p1, d, tol),
                "{trial}"
            );
            let two = FixedSp2::new(&k, &k2);
            let (a, b) = (two.first(&p1), two.second(&p2f));
            let all = sp2_turns(&k, &p1, &k2, &p2f, tol);
            assert_eq!(two.solve(&a, &b, tol, None), all, "{trial}");
            // Debug text: a zero point's direction is NaN on both sides.
            let text = |p: &Sp2Point| format!("{p:?}");
            assert_eq!(text(&two.second_const(&p2f)), text(&b), "{trial}");
            for i in 0..2 {
                let one = two.solve(&a, &b, tol, Some(i));
                assert_eq!(one.as_slice().get(i), all.as_slice().get(i), "{trial}");
                assert_eq!((one.len(), one.is_exact()), (all.len(), all.is_exact()));
            }
        }
    }
}
