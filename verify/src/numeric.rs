//! Jacobians by central differences of a forward-kinematics function.

use generated_kin::{Jacobian, Pose};

/// The geometric Jacobian of `fk` at `q` by central differences with step `h`:
/// linear rows from `dp/dq_i`, angular rows from the axial vector of `(dR/dq_i) R^T`.
/// The truncation error is `O(h^2)`; with `h = 1e-6` entries are good to about `1e-8`.
pub fn central_jacobian<const N: usize>(
    fk: impl Fn(&[f64; N]) -> Pose<f64>,
    q: &[f64; N],
    h: f64,
) -> Jacobian<f64, N> {
    let r = fk(q).rotation;
    let mut jac = [[0.0; N]; 6];
    for i in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[i] += h;
        qm[i] -= h;
        let (fp, fm) = (fk(&qp), fk(&qm));
        let dp = |k: usize| (fp.translation[k] - fm.translation[k]) / (2.0 * h);
        let dr = |a: usize, b: usize| (fp.rotation[a][b] - fm.rotation[a][b]) / (2.0 * h);
        // W = dR R^T is skew-symmetric: w = [W21, W02, W10].
        let w = |a: usize, b: usize| (0..3).map(|k| dr(a, k) * r[b][k]).sum::<f64>();
        let col = [dp(0), dp(1), dp(2), w(2, 1), w(0, 2), w(1, 0)];
        for (row, v) in col.into_iter().enumerate() {
            jac[row][i] = v;
        }
    }
    jac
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
