//! Independent numerics: Jacobians by central differences and by dual numbers of a
//! forward-kinematics function, the D-H product and the general chain's product from their
//! definitions, orthonormality.

use generated_kin::dual::Dual;
use generated_kin::{ChainJoint, Convention, Jacobian, JointKind, Link, Pose, Scalar};

/// The geometric Jacobian of `fk` at `q` by central differences with step `h`:
/// linear rows from `dp/dq_i`, angular rows from the axial vector of `(dR/dq_i) R^T`.
/// The truncation error is `O(h^2)`; with `h = 1e-6` entries are good to about `1e-8`.
pub fn central_jacobian<const N: usize>(
    fk: impl Fn(&[f64; N]) -> Pose<f64>,
    q: &[f64; N],
    h: f64,
) -> Jacobian<f64, N> {
    let columns = central_columns(
        |q| match <&[f64; N]>::try_from(q) {
            Ok(q) => fk(q),
            Err(_) => nan_pose(),
        },
        q,
        h,
    );
    let mut jac = [[0.0; N]; 6];
    for (i, col) in columns.iter().enumerate() {
        for (row, v) in col.iter().enumerate() {
            jac[row][i] = *v;
        }
    }
    jac
}

/// [`central_jacobian`] for any joint count: the Jacobian's columns, one per joint.
pub fn central_columns(fk: impl Fn(&[f64]) -> Pose<f64>, q: &[f64], h: f64) -> Vec<[f64; 6]> {
    let r = fk(q).rotation;
    (0..q.len())
        .map(|i| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[i] += h;
            qm[i] -= h;
            let (fp, fm) = (fk(&qp), fk(&qm));
            let dp = |k: usize| (fp.translation[k] - fm.translation[k]) / (2.0 * h);
            let dr = |a: usize, b: usize| (fp.rotation[a][b] - fm.rotation[a][b]) / (2.0 * h);
            // W = dR R^T is skew-symmetric: w = [W21, W02, W10].
            let w = |a: usize, b: usize| (0..3).map(|k| dr(a, k) * r[b][k]).sum::<f64>();
            [dp(0), dp(1), dp(2), w(2, 1), w(0, 2), w(1, 0)]
        })
        .collect()
}

/// The Jacobian's columns from forward-mode dual numbers through `fk`, one joint at a time
/// (`Dual<1>`, so any joint count): exact to rounding, no step size.
pub fn dual_columns(fk: impl Fn(&[Dual<1>]) -> Pose<Dual<1>>, q: &[f64]) -> Vec<[f64; 6]> {
    (0..q.len())
        .map(|i| {
            let seeded: Vec<Dual<1>> = q
                .iter()
                .enumerate()
                .map(|(k, &x)| {
                    if k == i {
                        Dual::variable(x, 0)
                    } else {
                        Dual::constant(x)
                    }
                })
                .collect();
            let pose = fk(&seeded);
            let r = pose.rotation.map(|row| row.map(|x| x.re));
            let dp = pose.translation.map(|x| x.eps[0]);
            let dr = pose.rotation.map(|row| row.map(|x| x.eps[0]));
            // Angular velocity: the axial vector of dR R^T.
            let w = |a: usize, b: usize| (0..3).map(|k| dr[a][k] * r[b][k]).sum::<f64>();
            [dp[0], dp[1], dp[2], w(2, 1), w(0, 2), w(1, 0)]
        })
        .collect()
}

/// `world_T_tool` of a D-H chain at `q`, in any scalar, by composing each row's elementary
/// motions as the convention defines them (standard: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`;
/// modified: `Rx(alpha) Tx(a) Rz(theta) Tz(d)`) between the base and tool transforms: an
/// independent reference for the generic chain's closed-form link matrices. `None` for a `q`
/// of another length.
pub fn dh_product<T: Scalar>(
    convention: Convention,
    links: &[Link],
    base: &Pose<f64>,
    tool: &Pose<f64>,
    q: &[T],
) -> Option<Pose<T>> {
    if q.len() != links.len() {
        return None;
    }
    let mut t = lift(base);
    for (link, &qi) in links.iter().zip(q) {
        let qi = if link.reversed { -qi } else { qi };
        let (theta, d) = match link.kind {
            JointKind::Revolute => (qi + T::from_f64(link.theta), T::from_f64(link.d)),
            JointKind::Prismatic => (T::from_f64(link.theta), qi + T::from_f64(link.d)),
        };
        let (rz, tz) = (rotation(2, theta), translation(2, d));
        let (rx, tx) = (
            rotation(0, T::from_f64(link.alpha)),
            translation(0, T::from_f64(link.a)),
        );
        let steps = match convention {
            Convention::Standard => [rz, tz, tx, rx],
            Convention::Modified => [rx, tx, rz, tz],
        };
        for step in &steps {
            t = t.compose(step);
        }
    }
    Some(t.compose(&lift(tool)))
}

/// `world_T_tool` of a general chain at `q`, in any scalar, from its definition:
/// `base · fixed_1 · M_1 ··· fixed_N · M_N · tool`, each motion `M` by `±q + offset` about the
/// joint's unit axis `u` (`R = cos t I + sin t [u]x + (1 - cos t) u u^T`, written out entry by
/// entry) or along it: an independent reference for the generic chain's matrices. `None` for a
/// `q` of another length.
pub fn joint_product<T: Scalar>(
    joints: &[ChainJoint],
    base: &Pose<f64>,
    tool: &Pose<f64>,
    q: &[T],
) -> Option<Pose<T>> {
    if q.len() != joints.len() {
        return None;
    }
    let mut t = lift(base);
    for (joint, &qi) in joints.iter().zip(q) {
        let sign = if joint.reversed { -qi } else { qi };
        let amount = sign + T::from_f64(joint.offset);
        let u = joint.axis.map(T::from_f64);
        let mut motion = Pose::identity();
        match joint.kind {
            JointKind::Revolute => {
                let (s, c) = amount.sin_cos();
                let v = T::from_f64(1.0) - c;
                for (i, row) in motion.rotation.iter_mut().enumerate() {
                    for (j, entry) in row.iter_mut().enumerate() {
                        let diagonal = if i == j { c } else { T::from_f64(0.0) };
                        // The skew part: [u]x has -u_k at (i, j) for (i, j, k) an even
                        // permutation of (0, 1, 2), +u_k for an odd one.
                        let skew = match (i, j) {
                            (0, 1) => -u[2],
                            (1, 0) => u[2],
                            (0, 2) => u[1],
                            (2, 0) => -u[1],
                            (1, 2) => -u[0],
                            (2, 1) => u[0],
                            _ => T::from_f64(0.0),
                        };
                        *entry = diagonal + skew * s + u[i] * u[j] * v;
                    }
                }
            }
            JointKind::Prismatic => motion.translation = u.map(|x| x * amount),
        }
        t = t.compose(&lift(&joint.fixed)).compose(&motion);
    }
    Some(t.compose(&lift(tool)))
}

/// A pose in another scalar.
fn lift<T: Scalar>(p: &Pose<f64>) -> Pose<T> {
    Pose {
        rotation: p.rotation.map(|row| row.map(T::from_f64)),
        translation: p.translation.map(T::from_f64),
    }
}

/// The rotation by `angle` about axis `k` (0 = x, 1 = y, 2 = z).
fn rotation<T: Scalar>(k: usize, angle: T) -> Pose<T> {
    let (s, c) = angle.sin_cos();
    let mut p = Pose::identity();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    p.rotation[i][i] = c;
    p.rotation[i][j] = -s;
    p.rotation[j][i] = s;
    p.rotation[j][j] = c;
    p
}

/// The translation by `length` along axis `k`.
fn translation<T: Scalar>(k: usize, length: T) -> Pose<T> {
    let mut p = Pose::identity();
    p.translation[k] = length;
    p
}

/// A pose of NaNs: what a reference returns for a configuration it refused, so the comparison
/// fails instead of panicking.
pub fn nan_pose<T: Scalar>() -> Pose<T> {
    let nan = T::from_f64(f64::NAN);
    Pose {
        rotation: [[nan; 3]; 3],
        translation: [nan; 3],
    }
}

/// The largest deviation of `r` from orthonormality with determinant +1:
/// `max(|R R^T - I|_max, |det R - 1|)`.
pub fn orthonormality_error(r: &[[f64; 3]; 3]) -> f64 {
    let mut worst: f64 = 0.0;
    for a in 0..3 {
        for b in 0..3 {
            let dot: f64 = (0..3).map(|k| r[a][k] * r[b][k]).sum();
            let want = if a == b { 1.0 } else { 0.0 };
            worst = worst.max((dot - want).abs());
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    worst.max((det - 1.0).abs())
}
