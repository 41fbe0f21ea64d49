//! The error between two poses as a 6-vector, and the checks a target pose must pass.
//!
//! `pose_error(target, current) = [p_t - p_c; log(R_t R_c^T)]`, both parts in world (base)
//! coordinates: the translation that moves the current origin onto the target's and the
//! rotation vector (axis times angle) that turns the current orientation onto the target's,
//! in the frame in which the geometric Jacobian's angular rows are expressed. So
//! `J dq = e` is the first-order step of a Newton iteration, and `|e[0..3]|` (metres) and
//! `|e[3..6]|` (radians, in `[0, pi]`) are the residuals that inverse kinematics reports.
//!
//! The log map is robust over the whole range: the angle comes from `atan2(|v|, (tr R - 1)/2)`
//! (`v` the vee of the skew part), accurate near 0 and near pi; below pi/2 the axis is
//! `v / |v|` (with `theta / sin theta` expanded near 0), above pi/2 it comes from the symmetric
//! part `(R + R^T)/2 - cos(theta) I = (1 - cos theta) n n^T`, whose largest column is well
//! conditioned, with the sign of `v`. Its inverse, the exp map ([`rotation_exp`], Rodrigues),
//! moves orientations along the avoidance paths.

use crate::pose::Pose;

/// How far from orthonormal a target rotation may be: the largest entry of `|R R^T - I|`
/// and `|det R - 1|` must be at most this. Targets within it are projected onto the nearest
/// rotation ([`nearest_rotation`]) before solving.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// A 3x3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// `a * b`.
#[inline]
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
        }
    }
    m
}

/// `a * b^T`.
#[inline]
pub fn mat_mul_transpose(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = a[r][0] * b[c][0] + a[r][1] * b[c][1] + a[r][2] * b[c][2];
        }
    }
    m
}

/// The transpose.
#[inline]
pub fn transpose(a: &Mat3) -> Mat3 {
    [
        [a[0][0], a[1][0], a[2][0]],
        [a[0][1], a[1][1], a[2][1]],
        [a[0][2], a[1][2], a[2][2]],
    ]
}

/// The determinant.
#[inline]
pub fn determinant(a: &Mat3) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// The rotation vector `theta * n` of a rotation matrix (`R = exp([theta n]_x)`),
/// `theta` in `[0, pi]`. Robust near 0 and near pi (see the module documentation); at exactly
/// pi either of the two opposite axes is a valid answer and one is returned.
///
/// `r` must be a rotation (orthonormal, `det = +1`) up to rounding; anything else gives a
/// finite but meaningless vector.
pub fn rotation_log(r: &Mat3) -> [f64; 3] {
    // v = vee(R - R^T) = 2 sin(theta) n.
    let v = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let two_sin = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let two_cos = r[0][0] + r[1][1] + r[2][2] - 1.0;
    let theta = two_sin.atan2(two_cos);
    if two_cos >= 0.0 {
        // theta <= pi/2: n = v / (2 sin theta); theta / sin theta -> 1 + theta^2/6 near 0.
        let scale = if theta < 1e-6 {
            0.5 * (1.0 + theta * theta / 6.0)
        } else {
            theta / two_sin
        };
        return [v[0] * scale, v[1] * scale, v[2] * scale];
    }
    // theta > pi/2: B = (R + R^T)/2 - cos(theta) I = (1 - cos theta) n n^T.
    let cos_t = theta.cos();
    let one_minus = 1.0 - cos_t;
    let b = |i: usize, j: usize| 0.5 * (r[i][j] + r[j][i]) - if i == j { cos_t } else { 0.0 };
    let diag = [b(0, 0), b(1, 1), b(2, 2)];
    let mut k = 0;
    for i in 1..3 {
        if diag[i] > diag[k] {
            k = i;
        }
    }
    // Column k = (1 - cos) n_k n, and B_kk = (1 - cos) n_k^2 > (1 - cos)/3 > 0.
    let denom = (diag[k].max(0.0) * one_minus).sqrt();
    if denom <= 0.0 {
        return [0.0; 3];
    }
    let mut n = [b(0, k) / denom, b(1, k) / denom, b(2, k) / denom];
    // Renormalise against rounding, then take the sign of v (sin theta > 0 for theta < pi).
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if norm > 0.0 {
        for x in &mut n {
            *x /= norm;
        }
    }
    if n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0.0 {
        for x in &mut n {
            *x = -*x;
        }
    }
    [n[0] * theta, n[1] * theta, n[2] * theta]
}

/// The rotation `exp([w]_x)` (Rodrigues) of a rotation vector `w` (axis times angle, radians):
/// the inverse of [`rotation_log`] for `|w|` in `[0, pi]`. `sin t / t` and `(1 - cos t) / t^2`
/// are taken by their series below `t = 1e-4`.
pub fn rotation_exp(w: &[f64; 3]) -> Mat3 {
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        let (s, c) = t.sin_cos();
        (s / t, (1.0 - c) / t2)
    };
    let [x, y, z] = *w;
    [
        [
            1.0 - b * (y * y + z * z),
            b * x * y - a * z,
            b * x * z + a * y,
        ],
        [
            b * x * y + a * z,
            1.0 - b * (x * x + z * z),
            b * y * z - a * x,
        ],
        [
            b * x * z - a * y,
            b * y * z + a * x,
            1.0 - b * (x * x + y * y),
        ],
    ]
}

/// The Euclidean norm of a 3-vector.
#[inline]
pub(crate) fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The pose error `[p_t - p_c; log(R_t R_c^T)]` in world coordinates (metres, radians).
#[inline]
pub fn pose_error(target: &Pose<f64>, current: &Pose<f64>) -> [f64; 6] {
    let (pt, pc) = (&target.translation, &current.translation);
    let w = rotation_log(&mat_mul_transpose(&target.rotation, &current.rotation));
    [
        pt[0] - pc[0],
        pt[1] - pc[1],
        pt[2] - pc[2],
        w[0],
        w[1],
        w[2],
    ]
}

/// The two residuals of a pose error: `(|e[0..3]|` metres, `|e[3..6]|` radians`)`.
#[inline]
pub fn error_norms(e: &[f64; 6]) -> (f64, f64) {
    (norm3(&[e[0], e[1], e[2]]), norm3(&[e[3], e[4], e[5]]))
}

/// `(position error m, orientation error rad)` of `current` against `target`.
#[inline]
pub fn pose_residuals(target: &Pose<f64>, current: &Pose<f64>) -> (f64, f64) {
    error_norms(&pose_error(target, current))
}

/// How far `r` is from a rotation: the larger of `max |R R^T - I|` (entrywise) and
/// `|det R - 1|`. NaN if an entry is NaN.
pub fn rotation_defect(r: &Mat3) -> f64 {
    let rrt = mat_mul_transpose(r, r);
    let mut worst = (determinant(r) - 1.0).abs();
    for (i, row) in rrt.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            let d = (x - if i == j { 1.0 } else { 0.0 }).abs();
            // `max` would drop a NaN; keep it.
            if d.is_nan() || d > worst {
                worst = d;
            }
        }
    }
    worst
}

/// The rotation nearest to `r` (its orthogonal polar factor), by Newton's iteration
/// `X <- (X + X^-T) / 2`, which converges quadratically for a matrix close to a rotation.
/// `r` is returned unchanged if it is singular.
pub fn nearest_rotation(r: &Mat3) -> Mat3 {
    let mut x = *r;
    for _ in 0..8 {
        let det = determinant(&x);
        if det == 0.0 || !det.is_finite() {
            return *r;
        }
        // X^-T = cofactor(X) / det.
        let cof = [
            [
                x[1][1] * x[2][2] - x[1][2] * x[2][1],
                x[1][2] * x[2][0] - x[1][0] * x[2][2],
                x[1][0] * x[2][1] - x[1][1] * x[2][0],
            ],
            [
                x[0][2] * x[2][1] - x[0][1] * x[2][2],
                x[0][0] * x[2][2] - x[0][2] * x[2][0],
                x[0][1] * x[2][0] - x[0][0] * x[2][1],
            ],
            [
                x[0][1] * x[1][2] - x[0][2] * x[1][1],
                x[0][2] * x[1][0] - x[0][0] * x[1][2],
                x[0][0] * x[1][1] - x[0][1] * x[1][0],
            ],
        ];
        let mut change = 0.0f64;
        for i in 0..3 {
            for j in 0..3 {
                let next = 0.5 * (x[i][j] + cof[i][j] / det);
                change = change.max((next - x[i][j]).abs());
                x[i][j] = next;
            }
        }
        if change < 1e-16 {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot(axis: [f64; 3], angle: f64) -> Mat3 {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let (x, y, z) = (axis[0] / n, axis[1] / n, axis[2] / n);
        let (s, c) = angle.sin_cos();
        let t = 1.0 - c;
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    }

    #[test]
    fn log_recovers_axis_angle_over_the_whole_range() {
        let axis = [0.3, -0.5, 0.8];
        let n = (0.09f64 + 0.25 + 0.64).sqrt();
        let pi = core::f64::consts::PI;
        for &angle in &[
            0.0,
            1e-9,
            1e-4,
            0.5,
            1.5,
            2.0,
            3.0,
            pi - 1e-5,
            pi - 1e-9,
            pi - 1e-10,
        ] {
            let w = rotation_log(&rot(axis, angle));
            for k in 0..3 {
                let expect = axis[k] / n * angle;
                assert!((w[k] - expect).abs() < 1e-9, "angle {angle}: {w:?}");
            }
        }
    }

    #[test]
    fn log_inverts_exp_over_the_whole_range() {
        let mut rng = crate::rng::XorShift::new(0x1234_5678_9abc_def1);
        for i in 0..2000 {
            let mut next = || rng.uniform(-1.0, 1.0);
            let axis = [next(), next(), next()];
            let n = norm3(&axis);
            let angle = match i % 4 {
                0 => core::f64::consts::PI * (1.0 - 1e-9 * next().abs()),
                1 => 1e-7 * next().abs(),
                _ => core::f64::consts::PI * next().abs(),
            };
            let w = axis.map(|a| a / n * angle);
            let back = rotation_log(&rotation_exp(&w));
            let r1 = rotation_exp(&w);
            let r2 = rotation_exp(&back);
            for a in 0..3 {
                for b in 0..3 {
                    assert!((r1[a][b] - r2[a][b]).abs() < 1e-9, "{w:?} {back:?}");
                }
            }
            assert!((norm3(&back) - angle).abs() < 1e-7);
        }
    }

    #[test]
    fn nearest_rotation_projects() {
        let mut r = rot([1.0, 2.0, 3.0], 1.0);
        r[0][1] += 3e-7;
        r[2][2] -= 2e-7;
        let p = nearest_rotation(&r);
        assert!(rotation_defect(&p) < 1e-14);
        assert!(rotation_defect(&r) > 1e-7);
    }
}
