//! [`Exact`]: numbers of the field Q(√2, √3), `a + b√2 + c√3 + d√6` with rational `a..d`.
//!
//! The sines and cosines of every multiple of pi/12 lie in this field (`cos pi/12 =
//! (√6 + √2)/4`, `cos pi/6 = √3/2`, `cos pi/4 = √2/2`), it is closed under `+ - * /`, and
//! since `1, √2, √3, √6` are linearly independent over Q a number is zero exactly when its
//! four coefficients are: equality is decided, never estimated.

use super::GeometryError;
use super::exact::{self, Q, QResult};
use core::fmt;

/// `c[0] + c[1]√2 + c[2]√3 + c[3]√6`, exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Exact {
    c: [Q; 4],
}

const SQRT: [f64; 4] = [
    1.0,
    core::f64::consts::SQRT_2,
    1.732_050_807_568_877_2,
    2.449_489_742_783_178,
];

impl Exact {
    /// Zero.
    pub const ZERO: Exact = Exact {
        c: [exact::ZERO; 4],
    };
    /// One.
    pub const ONE: Exact = Exact {
        c: [exact::ONE, exact::ZERO, exact::ZERO, exact::ZERO],
    };

    /// A rational number.
    pub fn rational(r: Q) -> Exact {
        Exact {
            c: [r, exact::ZERO, exact::ZERO, exact::ZERO],
        }
    }

    /// The coefficients of `1, √2, √3, √6`.
    pub fn coefficients(&self) -> [Q; 4] {
        self.c
    }

    /// Whether the number is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.c.iter().all(|c| c.is_zero())
    }

    /// The nearest `f64` (for display and numeric checks only; never for decisions).
    pub fn to_f64(&self) -> f64 {
        self.c
            .iter()
            .zip(SQRT)
            .map(|(c, s)| exact::to_f64(*c) * s)
            .sum()
    }

    /// `self + rhs`.
    pub fn add(&self, rhs: &Exact) -> QResult<Exact> {
        let mut c = self.c;
        for (ci, ri) in c.iter_mut().zip(rhs.c) {
            *ci = exact::add(*ci, ri)?;
        }
        Ok(Exact { c })
    }

    /// `self - rhs`.
    pub fn sub(&self, rhs: &Exact) -> QResult<Exact> {
        self.add(&rhs.neg())
    }

    /// `-self`.
    pub fn neg(&self) -> Exact {
        Exact {
            c: self.c.map(|c| -c),
        }
    }

    /// `self * rhs`, with `√2√3 = √6`, `√2√6 = 2√3`, `√3√6 = 3√2`, `√k√k = k`.
    pub fn mul(&self, rhs: &Exact) -> QResult<Exact> {
        // PRODUCT[i][j] = (factor, basis index) of basis_i * basis_j.
        const PRODUCT: [[(i64, usize); 4]; 4] = [
            [(1, 0), (1, 1), (1, 2), (1, 3)],
            [(1, 1), (2, 0), (1, 3), (2, 2)],
            [(1, 2), (1, 3), (3, 0), (3, 1)],
            [(1, 3), (2, 2), (3, 1), (6, 0)],
        ];
        let mut out = [exact::ZERO; 4];
        for (i, a) in self.c.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in rhs.c.iter().enumerate() {
                if b.is_zero() {
                    continue;
                }
                let (k, at) = PRODUCT[i][j];
                let term = exact::mul(exact::mul(*a, *b)?, exact::int(k))?;
                out[at] = exact::add(out[at], term)?;
            }
        }
        Ok(Exact { c: out })
    }

    /// `self * r` for a rational `r`.
    pub fn scale(&self, r: Q) -> QResult<Exact> {
        let mut c = self.c;
        for ci in &mut c {
            *ci = exact::mul(*ci, r)?;
        }
        Ok(Exact { c })
    }

    /// `1 / self`, by the conjugates: with `x = A + B√3` (`A`, `B` in Q(√2)),
    /// `x (A - B√3) = A² - 3B² = N` in Q(√2), and `N (e - f√2) = e² - 2f²` is rational.
    pub fn recip(&self) -> QResult<Exact> {
        if self.is_zero() {
            return Err(GeometryError::DivisionByZero);
        }
        let [a, b, c, d] = self.c;
        let conj3 = Exact { c: [a, b, -c, -d] };
        let n = self.mul(&conj3)?; // in Q(√2)
        let conj2 = Exact {
            c: [n.c[0], -n.c[1], exact::ZERO, exact::ZERO],
        };
        let norm = n.mul(&conj2)?.c[0]; // rational, nonzero as self != 0
        conj3.mul(&conj2)?.scale(exact::div(exact::ONE, norm)?)
    }

    /// `self / rhs`.
    pub fn div(&self, rhs: &Exact) -> QResult<Exact> {
        self.mul(&rhs.recip()?)
    }

    /// `(cos, sin)` of `k * pi/12`, exact.
    pub fn cos_sin_twelfths(k: i64) -> QResult<(Exact, Exact)> {
        let k = k.rem_euclid(24);
        Ok((Exact::cos_twelfths(k)?, Exact::cos_twelfths(k - 6)?))
    }

    /// `cos(k pi/12)` from the first quadrant by symmetry.
    fn cos_twelfths(k: i64) -> QResult<Exact> {
        let k = k.rem_euclid(24);
        // cos is even and cos(pi - x) = -cos x: reduce to 0..=6.
        let (k, sign) = match k {
            0..=6 => (k, 1),
            7..=12 => (12 - k, -1),
            13..=18 => (k - 12, -1),
            _ => (24 - k, 1),
        };
        let q = |n, d| exact::frac(n, d);
        let z = exact::ZERO;
        let c = match k {
            0 => [exact::ONE, z, z, z],
            1 => [z, q(1, 4)?, z, q(1, 4)?],  // (√6 + √2)/4
            2 => [z, z, q(1, 2)?, z],         // √3/2
            3 => [z, q(1, 2)?, z, z],         // √2/2
            4 => [q(1, 2)?, z, z, z],         // 1/2
            5 => [z, q(-1, 4)?, z, q(1, 4)?], // (√6 - √2)/4
            _ => [z; 4],
        };
        let x = Exact { c };
        Ok(if sign < 0 { x.neg() } else { x })
    }
}

impl fmt::Display for Exact {
    /// The exact form: `1/2 + 3/4*√2`, or `0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const NAMES: [&str; 4] = ["", "√2", "√3", "√6"];
        let mut first = true;
        for (c, name) in self.c.iter().zip(NAMES) {
            if c.is_zero() {
                continue;
            }
            let (neg, mag) = (c.is_negative(), c.abs());
            match (first, neg) {
                (true, true) => f.write_str("-")?,
                (false, true) => f.write_str(" - ")?,
                (false, false) => f.write_str(" + ")?,
                (true, false) => {}
            }
            first = false;
            match (name.is_empty(), mag.is_one()) {
                (true, _) => write!(f, "{mag}")?,
                (false, true) => f.write_str(name)?,
                (false, false) => write!(f, "{mag}*{name}")?,
            }
        }
        if first {
            f.write_str("0")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trig_of_twelfths_matches_libm() {
        for k in -30..30 {
            let (c, s) = Exact::cos_sin_twelfths(k).expect("small");
            let t = k as f64 * core::f64::consts::PI / 12.0;
            assert!((c.to_f64() - t.cos()).abs() < 1e-14, "cos {k}: {c}");
            assert!((s.to_f64() - t.sin()).abs() < 1e-14, "sin {k}: {s}");
            // s^2 + c^2 = 1 exactly (libm differs by the rounding of k*pi/12 itself).
            let one = c
                .mul(&c)
                .and_then(|cc| s.mul(&s).and_then(|ss| cc.add(&ss)));
            assert_eq!(one, Ok(Exact::ONE), "k = {k}");
        }
    }

    #[test]
    fn reciprocal_is_exact() {
        let (c, s) = Exact::cos_sin_twelfths(1).expect("small");
        let x = c
            .add(&s.scale(exact::int(3)).expect("small"))
            .expect("small");
        let inv = x.recip().expect("nonzero");
        assert_eq!(x.mul(&inv), Ok(Exact::ONE), "{x} * {inv}");
        assert_eq!(Exact::ZERO.recip(), Err(GeometryError::DivisionByZero));
        assert_eq!(format!("{c}"), "1/4*√2 + 1/4*√6");
        assert_eq!(
            format!("{}", Exact::ZERO.sub(&Exact::ONE).expect("small")),
            "-1"
        );
    }
}
