//! Small rotation helpers for the path follower: the log and exp maps of SO(3) and the pose
//! error. (Private to `avoid`; inverse kinematics has its own, to be merged later.)

/// A 3x3 matrix, row-major.
pub(crate) type Mat3 = [[f64; 3]; 3];

/// `a * b`.
#[inline]
pub(crate) fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c])
    })
}

/// `a * b^T`.
#[inline]
pub(crate) fn mul_transpose(a: &Mat3, b: &Mat3) -> Mat3 {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| a[r][0] * b[c][0] + a[r][1] * b[c][1] + a[r][2] * b[c][2])
    })
}

/// The rotation `exp([w]x)` (Rodrigues), `w` a rotation vector (axis times angle, radians).
pub(crate) fn exp(w: &[f64; 3]) -> Mat3 {
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let t = t2.sqrt();
    // a = sin t / t, b = (1 - cos t) / t^2, by their series near 0.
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

/// The rotation vector `w` with `exp([w]x) = r`, `|w|` in `[0, pi]`, for a rotation matrix `r`.
///
/// The angle is `atan2(|v|, (tr r - 1) / 2)` with `v` the vee of the skew part (accurate at 0
/// and at pi); below pi/2 the axis is `v / |v|`, above it the largest column of the symmetric
/// part `(r + r^T)/2 - cos(t) I = (1 - cos t) n n^T`, signed like `v`.
pub(crate) fn log(r: &Mat3) -> [f64; 3] {
    let v = [
        0.5 * (r[2][1] - r[1][2]),
        0.5 * (r[0][2] - r[2][0]),
        0.5 * (r[1][0] - r[0][1]),
    ];
    let sn = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cs = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
    let t = sn.atan2(cs);
    if t < 1e-6 {
        // t / sin t = 1 + t^2/6.
        let f = 1.0 + t * t / 6.0;
        return v.map(|x| x * f);
    }
    if t < core::f64::consts::FRAC_PI_2 {
        let f = t / sn;
        return v.map(|x| x * f);
    }
    // Symmetric part minus cos(t) I: (1 - cos t) n n^T; take its largest diagonal's column.
    let s: Mat3 = core::array::from_fn(|i| {
        core::array::from_fn(|j| 0.5 * (r[i][j] + r[j][i]) - if i == j { cs } else { 0.0 })
    });
    let mut k = 0;
    for i in 1..3 {
        if s[i][i] > s[k][k] {
            k = i;
        }
    }
    let col = [s[0][k], s[1][k], s[2][k]];
    let norm = (col[0] * col[0] + col[1] * col[1] + col[2] * col[2]).sqrt();
    if norm <= 0.0 {
        return [0.0; 3];
    }
    let mut n = col.map(|x| x / norm);
    // Sign: v = sin(t) n.
    if n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0.0 {
        n = n.map(|x| -x);
    }
    n.map(|x| x * t)
}

/// Euclidean norm of a 3-vector.
#[inline]
pub(crate) fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The pose error `[p_d - p; log(R_d R^T)]` (world frame), split into position (metres) and
/// orientation (rotation vector, radians).
#[inline]
pub(crate) fn pose_error(
    p_d: &[f64; 3],
    r_d: &Mat3,
    p: &[f64; 3],
    r: &Mat3,
) -> ([f64; 3], [f64; 3]) {
    let ep = [p_d[0] - p[0], p_d[1] - p[1], p_d[2] - p[2]];
    let eo = log(&mul_transpose(r_d, r));
    (ep, eo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_inverts_exp_over_the_whole_range() {
        let mut x: u64 = 0x1234_5678_9abc_def1;
        for i in 0..2000 {
            let mut next = || {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            let axis = [next(), next(), next()];
            let n = norm3(&axis);
            let angle = match i % 4 {
                0 => core::f64::consts::PI * (1.0 - 1e-9 * next().abs()),
                1 => 1e-7 * next().abs(),
                _ => core::f64::consts::PI * next().abs(),
            };
            let w = axis.map(|a| a / n * angle);
            let back = log(&exp(&w));
            let r1 = exp(&w);
            let r2 = exp(&back);
            for a in 0..3 {
                for b in 0..3 {
                    assert!((r1[a][b] - r2[a][b]).abs() < 1e-9, "{w:?} {back:?}");
                }
            }
            assert!((norm3(&back) - angle).abs() < 1e-7);
        }
    }
}
