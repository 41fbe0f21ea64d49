//! The 3-vector and 3x3 rotation arithmetic of the plans (plain arrays, no `std`).

use crate::math;
use crate::subproblem::Vec3;
#[cfg(feature = "std")]
use crate::subproblem::lanes::{self, L, V3};
/// The subproblems' vector operations, shared.
pub(crate) use crate::subproblem::vector::{abs, cross, dot, norm, scaled as scale};

/// A rotation matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

#[inline(always)]
pub const fn sub(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub const fn add(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `m v`.
#[inline(always)]
pub const fn mul_vec(m: &Mat3, v: &Vec3) -> Vec3 {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}

/// `m^T v`.
#[inline(always)]
pub const fn mul_t_vec(m: &Mat3, v: &Vec3) -> Vec3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// The identity.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// `m^T`.
pub const fn transpose(m: &Mat3) -> Mat3 {
    [
        [m[0][0], m[1][0], m[2][0]],
        [m[0][1], m[1][1], m[2][1]],
        [m[0][2], m[1][2], m[2][2]],
    ]
}

/// `a b`.
#[inline(always)]
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (row, a_row) in m.iter_mut().zip(a) {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = a_row[0] * b[0][c] + a_row[1] * b[1][c] + a_row[2] * b[2][c];
        }
    }
    m
}

/// `a b^T`.
#[inline(always)]
pub fn mul_t(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (row, a_row) in m.iter_mut().zip(a) {
        for (entry, b_row) in row.iter_mut().zip(b) {
            *entry = dot(a_row, b_row);
        }
    }
    m
}

/// `a^T b`.
#[inline(always)]
pub fn t_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = a[0][r] * b[0][c] + a[1][r] * b[1][c] + a[2][r] * b[2][c];
        }
    }
    m
}

/// `R(k, t)` for a unit `k` (Rodrigues).
#[inline(always)]
pub fn rotation(k: &Vec3, t: f64) -> Mat3 {
    rotation_sc(k, math::sin_cos(t))
}

/// `R(k, t)` for a unit `k` from `(sin t, cos t)` (Rodrigues).
#[inline(always)]
pub fn rotation_sc(k: &Vec3, (s, c): (f64, f64)) -> Mat3 {
    let v = 1.0 - c;
    let [x, y, z] = *k;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ]
}

/// The largest entry of `|R R^T - I|` and `|det R - 1|`, NaN if an entry is. `R R^T` is
/// symmetric: its upper triangle only, and the maxima without branches (every target passes
/// here).
pub fn rotation_defect(r: &Mat3) -> f64 {
    let det = dot(&r[0], &cross(&r[1], &r[2]));
    let off = |i: usize, j: usize| abs(dot(&r[i], &r[j]));
    let on = |i: usize| abs(dot(&r[i], &r[i]) - 1.0);
    let terms = [
        abs(det - 1.0),
        on(0),
        on(1),
        on(2),
        off(0, 1),
        off(0, 2),
        off(1, 2),
    ];
    let worst = terms.iter().fold(0.0, |m: f64, &d| m.max(d));
    // `f64::max` passes a NaN over; any NaN entry makes the sum NaN.
    if terms.iter().sum::<f64>().is_nan() {
        f64::NAN
    } else {
        worst
    }
}

/// A vector across `h` (unit), of length between `sqrt(2/3)` and 1: not normalised (the
/// plans use it as a reference point of SP1, which takes any length), so that it is
/// computed in `const` (without a square root).
pub const fn perpendicular(h: &Vec3) -> Vec3 {
    // Cross with the coordinate axis least aligned with h.
    let e = if abs(h[0]) <= abs(h[1]) && abs(h[0]) <= abs(h[2]) {
        [1.0, 0.0, 0.0]
    } else if abs(h[1]) <= abs(h[2]) {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    cross(h, &e)
}

/// `R(k, t) p` for a unit `k` from `(sin t, cos t)` (Rodrigues), so that one angle's
/// `sin_cos` serves several vectors.
#[inline(always)]
pub fn rotate_sc(k: &Vec3, (s, c): (f64, f64), p: &Vec3) -> Vec3 {
    let kxp = cross(k, p);
    let along = dot(k, p) * (1.0 - c);
    [
        p[0] * c + kxp[0] * s + k[0] * along,
        p[1] * c + kxp[1] * s + k[1] * along,
        p[2] * c + kxp[2] * s + k[2] * along,
    ]
}

/// `(sin t, cos t)`.
#[inline(always)]
pub fn sc(t: f64) -> (f64, f64) {
    math::sin_cos(t)
}

/// `(sin(-t), cos(-t))` of a pair of `t`.
#[inline(always)]
pub fn neg((s, c): (f64, f64)) -> (f64, f64) {
    (-s, c)
}

/// A unit axis and, when it is a coordinate axis (two entries exactly zero and the third
/// exactly `+-1`, as the compiler's exact geometry gives a D-H arm's axes), which one: a rotation
/// about it then turns two coordinates with four products, where [`rotate_sc`] takes fifteen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub v: Vec3,
    /// `0`: any axis; `i + 1` or `-(i + 1)`: `+-e_i`.
    along: i8,
}

impl Axis {
    /// The axis `v` (unit), classified.
    pub const fn new(v: &Vec3) -> Axis {
        let mut along = 0;
        let mut i = 0;
        while i < 3 {
            let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
            if a == 0.0 && b == 0.0 && (v[i] == 1.0 || v[i] == -1.0) {
                let index = (i + 1) as i8;
                along = if v[i] > 0.0 { index } else { -index };
            }
            i += 1;
        }
        Axis { v: *v, along }
    }

    /// `R(v, t) p` from `(sin t, cos t)`: [`rotate_sc`] for any axis; for `+-e_i` the plane
    /// rotation of the other two coordinates (by `t` or `-t`), the `i`-th kept exactly.
    #[inline(always)]
    pub fn rotate(&self, (s, c): (f64, f64), p: &Vec3) -> Vec3 {
        // R(e_z, t) (x, y) = (x c - y s, x s + y c), and cyclically for e_x, e_y.
        let plane = |x: f64, y: f64, s: f64| (x * c - y * s, x * s + y * c);
        match self.along {
            3 | -3 => {
                let (x, y) = plane(p[0], p[1], if self.along > 0 { s } else { -s });
                [x, y, p[2]]
            }
            1 | -1 => {
                let (y, z) = plane(p[1], p[2], if self.along > 0 { s } else { -s });
                [p[0], y, z]
            }
            2 | -2 => {
                let (z, x) = plane(p[2], p[0], if self.along > 0 { s } else { -s });
                [x, p[1], z]
            }
            _ => rotate_sc(&self.v, (s, c), p),
        }
    }
}

#[cfg(feature = "std")]
impl Axis {
    /// [`Axis::rotate`] in lanes (each lane's `(sin, cos)` and point), lane by lane the
    /// same operations.
    #[inline(always)]
    pub fn rotate_lanes(&self, (s, c): (L, L), p: &V3) -> V3 {
        let plane = |x: L, y: L, s: L| (x * c - y * s, x * s + y * c);
        match self.along {
            3 | -3 => {
                let (x, y) = plane(p[0], p[1], if self.along > 0 { s } else { -s });
                [x, y, p[2]]
            }
            1 | -1 => {
                let (y, z) = plane(p[1], p[2], if self.along > 0 { s } else { -s });
                [p[0], y, z]
            }
            2 | -2 => {
                let (z, x) = plane(p[2], p[0], if self.along > 0 { s } else { -s });
                [x, p[1], z]
            }
            _ => {
                // `rotate_sc` lane by lane.
                let k = lanes::splat3(&self.v);
                let kxp = lanes::cross(&k, p);
                let along = lanes::dot(&k, p) * (L::ONE - c);
                [
                    p[0] * c + kxp[0] * s + k[0] * along,
                    p[1] * c + kxp[1] * s + k[1] * along,
                    p[2] * c + kxp[2] * s + k[2] * along,
                ]
            }
        }
    }
}
