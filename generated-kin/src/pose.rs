//! Poses and Jacobians as plain arrays, so the emitted code needs no matrix library.

use crate::scalar::Scalar;

/// A rigid transform `[R p; 0 1]`: `rotation` row-major, `translation` in metres.
///
/// As a result of `fk`, it is the pose of the tool frame in the world (base) frame:
/// `world_T_tool`, base and tool transforms of the table included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<T> {
    /// Rotation matrix, row-major: `rotation[r][c]`.
    pub rotation: [[T; 3]; 3],
    /// Translation (the frame's origin), metres.
    pub translation: [T; 3],
}

/// The 6xN geometric Jacobian of the tool point in base coordinates, row-major, rows
/// `[v_x v_y v_z w_x w_y w_z]`: `jacobian[row][joint]`.
pub type Jacobian<T, const N: usize> = [[T; N]; 6];

impl<T: Scalar> Pose<T> {
    /// The identity transform.
    pub fn identity() -> Self {
        let (o, l) = (T::from_f64(0.0), T::from_f64(1.0));
        Pose {
            rotation: [[l, o, o], [o, l, o], [o, o, l]],
            translation: [o, o, o],
        }
    }

    /// `self * other`.
    pub fn compose(&self, other: &Pose<T>) -> Pose<T> {
        let (a, b) = (&self.rotation, &other.rotation);
        let mut rotation = [[T::from_f64(0.0); 3]; 3];
        let mut translation = self.translation;
        for r in 0..3 {
            for c in 0..3 {
                rotation[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
            }
            translation[r] = a[r][0] * other.translation[0]
                + a[r][1] * other.translation[1]
                + a[r][2] * other.translation[2]
                + self.translation[r];
        }
        Pose {
            rotation,
            translation,
        }
    }

    /// The 12 numbers of the CLI's batch format: `R` row-major, then `p`.
    pub fn to_row_major(&self) -> [T; 12] {
        let (r, p) = (&self.rotation, &self.translation);
        [
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2], p[0],
            p[1], p[2],
        ]
    }
}

impl Pose<f64> {
    /// x-y-z Euler angles `[a, b, c]` with `R = Rx(a) Ry(b) Rz(c)` (the paper's convention),
    /// `b` in `[-pi/2, pi/2]`. At `|b| = pi/2` (gimbal lock) `c` is set to 0.
    pub fn euler_xyz(&self) -> [f64; 3] {
        let r = &self.rotation;
        // R = Rx(a) Ry(b) Rz(c): r02 = sin b, r12 = -sin a cos b, r22 = cos a cos b,
        // r01 = -cos b sin c, r00 = cos b cos c.
        let sb = r[0][2].clamp(-1.0, 1.0);
        let b = crate::math::asin(sb);
        if (1.0 - sb.abs()) > 1e-12 {
            let a = crate::math::atan2(-r[1][2], r[2][2]);
            let c = crate::math::atan2(-r[0][1], r[0][0]);
            [a, b, c]
        } else {
            // Gimbal lock: only a + c (or a - c) is defined; put it all in a.
            let a = crate::math::atan2(r[2][1], r[1][1]);
            [a, b, 0.0]
        }
    }

    /// The rotation `Rx(a) Ry(b) Rz(c)` with translation `p`.
    pub fn from_euler_xyz(euler: [f64; 3], p: [f64; 3]) -> Self {
        let (sa, ca) = crate::math::sin_cos(euler[0]);
        let (sb, cb) = crate::math::sin_cos(euler[1]);
        let (sc, cc) = crate::math::sin_cos(euler[2]);
        Pose {
            rotation: [
                [cb * cc, -cb * sc, sb],
                [ca * sc + sa * sb * cc, ca * cc - sa * sb * sc, -sa * cb],
                [sa * sc - ca * sb * cc, sa * cc + ca * sb * sc, ca * cb],
            ],
            translation: p,
        }
    }
}
