//! Exact vectors and rigid transforms over [`Exact`].

use super::Exact;
use super::exact::{Q, QResult};

/// An exact 3-vector.
pub type Vec3 = [Exact; 3];

/// The zero vector.
pub const ZERO3: Vec3 = [Exact::ZERO; 3];

/// The unit vector along axis `i` (0 = x, 1 = y, 2 = z), times `sign`.
pub fn unit(i: usize, negative: bool) -> Vec3 {
    let mut v = ZERO3;
    v[i] = if negative {
        Exact::ONE.neg()
    } else {
        Exact::ONE
    };
    v
}

/// `a + b`.
pub fn add3(a: &Vec3, b: &Vec3) -> QResult<Vec3> {
    Ok([a[0].add(&b[0])?, a[1].add(&b[1])?, a[2].add(&b[2])?])
}

/// `a - b`.
pub fn sub3(a: &Vec3, b: &Vec3) -> QResult<Vec3> {
    Ok([a[0].sub(&b[0])?, a[1].sub(&b[1])?, a[2].sub(&b[2])?])
}

/// `a * s`.
pub fn scale3(a: &Vec3, s: &Exact) -> QResult<Vec3> {
    Ok([a[0].mul(s)?, a[1].mul(s)?, a[2].mul(s)?])
}

/// `a . b`.
pub fn dot(a: &Vec3, b: &Vec3) -> QResult<Exact> {
    a[0].mul(&b[0])?
        .add(&a[1].mul(&b[1])?)?
        .add(&a[2].mul(&b[2])?)
}

/// `a x b`.
pub fn cross(a: &Vec3, b: &Vec3) -> QResult<Vec3> {
    let c = |i: usize, j: usize| a[i].mul(&b[j])?.sub(&a[j].mul(&b[i])?);
    Ok([c(1, 2)?, c(2, 0)?, c(0, 1)?])
}

/// Whether every component is exactly zero.
pub fn is_zero3(a: &Vec3) -> bool {
    a.iter().all(Exact::is_zero)
}

/// The nearest `f64` vector.
pub fn to_f64_3(a: &Vec3) -> [f64; 3] {
    a.map(|x| x.to_f64())
}

/// An exact rigid transform `[r p; 0 1]`, `r` row-major.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    /// Rotation, row-major.
    pub r: [Vec3; 3],
    /// Translation.
    pub p: Vec3,
}

impl Frame {
    /// The identity.
    pub fn identity() -> Frame {
        Frame {
            r: [unit(0, false), unit(1, false), unit(2, false)],
            p: ZERO3,
        }
    }

    /// Rotation about coordinate axis `axis` (0 = x, 1 = y, 2 = z) by `k * pi/12`.
    pub fn rotation_twelfths(axis: usize, k: i64) -> QResult<Frame> {
        let (c, s) = Exact::cos_sin_twelfths(k)?;
        let (o, l, ns) = (Exact::ZERO, Exact::ONE, s.neg());
        let r = match axis {
            0 => [[l, o, o], [o, c, ns], [o, s, c]],
            1 => [[c, o, s], [o, l, o], [ns, o, c]],
            _ => [[c, ns, o], [s, c, o], [o, o, l]],
        };
        Ok(Frame { r, p: ZERO3 })
    }

    /// Translation by rationals.
    pub fn translation(t: [Q; 3]) -> Frame {
        Frame {
            r: Frame::identity().r,
            p: t.map(Exact::rational),
        }
    }

    /// `r v`.
    pub fn rotate(&self, v: &Vec3) -> QResult<Vec3> {
        Ok([
            dot(&self.r[0], v)?,
            dot(&self.r[1], v)?,
            dot(&self.r[2], v)?,
        ])
    }

    /// `r v + p`.
    pub fn apply(&self, v: &Vec3) -> QResult<Vec3> {
        add3(&self.rotate(v)?, &self.p)
    }

    /// Column `j` of the rotation: where the frame's axis `j` points.
    pub fn column(&self, j: usize) -> Vec3 {
        [self.r[0][j], self.r[1][j], self.r[2][j]]
    }

    /// `self * other`.
    pub fn compose(&self, other: &Frame) -> QResult<Frame> {
        let mut r = [ZERO3; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = dot(&self.r[i], &other.column(j))?;
            }
        }
        Ok(Frame {
            r,
            p: self.apply(&other.p)?,
        })
    }

    /// The nearest `f64` transform: rotation row-major, translation.
    pub fn to_f64(&self) -> ([[f64; 3]; 3], [f64; 3]) {
        (self.r.map(|row| to_f64_3(&row)), to_f64_3(&self.p))
    }
}
