//! Exact rational numbers on `i128`, with checked arithmetic.

use super::{PolyError, PolyResult};
use core::cmp::Ordering;
use core::fmt;

/// An exact fraction `num/den`, always reduced with `den > 0`, and `num != i128::MIN` (so
/// negation and absolute value can never overflow). Coefficients of kinematic polynomials are
/// small integers; `i128` leaves a wide margin, and anything beyond it is an error, not a wrap.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// The greatest common divisor of two integers (the crate's one integer gcd; `gcd(0, 0) = 0`).
pub(crate) fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

fn ovf<T>(x: Option<T>) -> PolyResult<T> {
    x.ok_or(PolyError::Overflow)
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    /// Minus one.
    pub const MINUS_ONE: Rational = Rational { num: -1, den: 1 };

    /// `num/den`, reduced. Errors on a zero denominator or when the reduced value needs
    /// `i128::MIN`.
    pub fn new(num: i128, den: i128) -> PolyResult<Rational> {
        if den == 0 {
            return Err(PolyError::DivisionByZero);
        }
        if num == 0 {
            return Ok(Rational::ZERO);
        }
        let g = gcd_u128(num.unsigned_abs(), den.unsigned_abs());
        // g >= 1 and divides both; dividing i128::MIN by g > 1 is safe, by 1 is the value itself.
        let (mut n, mut d) = if g == 1 {
            (num, den)
        } else {
            let g = i128::try_from(g).map_err(|_| PolyError::Overflow)?;
            (num / g, den / g)
        };
        if d < 0 {
            n = ovf(n.checked_neg())?;
            d = ovf(d.checked_neg())?;
        }
        if n == i128::MIN {
            return Err(PolyError::Overflow);
        }
        Ok(Rational { num: n, den: d })
    }

    /// An integer; infallible because every `i64` fits.
    pub const fn int(n: i64) -> Rational {
        Rational {
            num: n as i128,
            den: 1,
        }
    }

    /// An `i128` integer (errors only for `i128::MIN`).
    pub fn from_i128(n: i128) -> PolyResult<Rational> {
        Rational::new(n, 1)
    }

    /// The numerator (sign carrier).
    pub fn numer(self) -> i128 {
        self.num
    }

    /// The denominator, always positive.
    pub fn denom(self) -> i128 {
        self.den
    }

    /// Whether the value is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Whether the value is one.
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    /// Whether the denominator is one.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// Whether the value is negative.
    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    /// -1, 0 or 1.
    pub fn signum(self) -> i32 {
        self.num.signum() as i32
    }

    /// The absolute value (cannot overflow by the invariant).
    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// `self + rhs`, or an overflow error.
    pub fn checked_add(self, rhs: Rational) -> PolyResult<Rational> {
        if self.den == 1 && rhs.den == 1 {
            return Rational::new(ovf(self.num.checked_add(rhs.num))?, 1);
        }
        let g = gcd_u128(self.den.unsigned_abs(), rhs.den.unsigned_abs()) as i128;
        let (b1, d1) = (self.den / g, rhs.den / g);
        let num = ovf(ovf(self.num.checked_mul(d1))?.checked_add(ovf(rhs.num.checked_mul(b1))?))?;
        let den = ovf(b1.checked_mul(rhs.den))?;
        Rational::new(num, den)
    }

    /// `self - rhs`, or an overflow error.
    pub fn checked_sub(self, rhs: Rational) -> PolyResult<Rational> {
        self.checked_add(-rhs)
    }

    /// `self * rhs`, or an overflow error.
    pub fn checked_mul(self, rhs: Rational) -> PolyResult<Rational> {
        if self.num == 0 || rhs.num == 0 {
            return Ok(Rational::ZERO);
        }
        let g1 = gcd_u128(self.num.unsigned_abs(), rhs.den.unsigned_abs()) as i128;
        let g2 = gcd_u128(rhs.num.unsigned_abs(), self.den.unsigned_abs()) as i128;
        let num = ovf((self.num / g1).checked_mul(rhs.num / g2))?;
        let den = ovf((self.den / g2).checked_mul(rhs.den / g1))?;
        Rational::new(num, den)
    }

    /// `1 / self`; errors on zero.
    pub fn checked_recip(self) -> PolyResult<Rational> {
        if self.num == 0 {
            return Err(PolyError::DivisionByZero);
        }
        Rational::new(self.den, self.num)
    }

    /// `self / rhs`; errors on zero or overflow.
    pub fn checked_div(self, rhs: Rational) -> PolyResult<Rational> {
        self.checked_mul(rhs.checked_recip()?)
    }

    /// `self^e` by repeated squaring, or an overflow error.
    pub fn checked_pow(self, mut e: u32) -> PolyResult<Rational> {
        let mut base = self;
        let mut acc = Rational::ONE;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.checked_mul(base)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.checked_mul(base)?;
            }
        }
        Ok(acc)
    }

    /// The non-negative GCD of two rationals: `gcd(numerators) / lcm(denominators)`, so both
    /// divided by it are coprime integers. `gcd(0, x) = |x|`.
    pub fn gcd(self, rhs: Rational) -> PolyResult<Rational> {
        if self.num == 0 {
            return Ok(rhs.abs());
        }
        if rhs.num == 0 {
            return Ok(self.abs());
        }
        let gn = gcd_u128(self.num.unsigned_abs(), rhs.num.unsigned_abs());
        let gd = gcd_u128(self.den.unsigned_abs(), rhs.den.unsigned_abs());
        let lcm = ovf((self.den.unsigned_abs() / gd).checked_mul(rhs.den.unsigned_abs()))?;
        let gn = i128::try_from(gn).map_err(|_| PolyError::Overflow)?;
        let lcm = i128::try_from(lcm).map_err(|_| PolyError::Overflow)?;
        Rational::new(gn, lcm)
    }

    /// The nearest `f64` (exact for numerators and denominators below 2^53).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl core::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        // Cannot overflow: num != i128::MIN by the invariant.
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::int(n)
    }
}

impl From<i32> for Rational {
    fn from(n: i32) -> Rational {
        Rational::int(n as i64)
    }
}

/// Exact comparison of `a/b` and `c/d` (b, d > 0) by continued fractions, with no overflow.
fn cmp_frac(mut a: i128, mut b: i128, mut c: i128, mut d: i128) -> Ordering {
    let mut flip = false;
    loop {
        let (qa, ra) = (a.div_euclid(b), a.rem_euclid(b));
        let (qc, rc) = (c.div_euclid(d), c.rem_euclid(d));
        if qa != qc {
            let o = qa.cmp(&qc);
            return if flip { o.reverse() } else { o };
        }
        // a/b = q + ra/b, c/d = q + rc/d with 0 <= ra < b, 0 <= rc < d.
        match (ra == 0, rc == 0) {
            (true, true) => return Ordering::Equal,
            (true, false) => {
                return if flip {
                    Ordering::Greater
                } else {
                    Ordering::Less
                };
            }
            (false, true) => {
                return if flip {
                    Ordering::Less
                } else {
                    Ordering::Greater
                };
            }
            (false, false) => {
                // Compare ra/b with rc/d  <=>  compare d/rc with b/ra reversed.
                (a, b, c, d) = (b, ra, d, rc);
                flip = !flip;
            }
        }
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Rational) -> Ordering {
        if self.den == other.den {
            return self.num.cmp(&other.num);
        }
        cmp_frac(self.num, self.den, other.num, other.den)
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Rational) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn r(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn reduces_and_normalises_sign() {
        assert_eq!(r(2, -4), r(-1, 2));
        assert_eq!(r(-2, -4).numer(), 1);
        assert_eq!(r(0, -5), Rational::ZERO);
        assert_eq!(Rational::new(1, 0), Err(PolyError::DivisionByZero));
    }

    #[test]
    fn arithmetic() {
        assert_eq!(r(1, 2).checked_add(r(1, 3)).unwrap(), r(5, 6));
        assert_eq!(r(1, 2).checked_sub(r(1, 2)).unwrap(), Rational::ZERO);
        assert_eq!(r(2, 3).checked_mul(r(9, 4)).unwrap(), r(3, 2));
        assert_eq!(r(2, 3).checked_div(r(4, 9)).unwrap(), r(3, 2));
        assert_eq!(r(-2, 3).checked_pow(3).unwrap(), r(-8, 27));
        assert_eq!(r(5, 7).checked_pow(0).unwrap(), Rational::ONE);
        assert_eq!(r(4, 9).gcd(r(6, 15)).unwrap(), r(2, 45));
        assert_eq!(
            Rational::ZERO.checked_recip(),
            Err(PolyError::DivisionByZero)
        );
    }

    #[test]
    fn overflow_is_an_error() {
        let big = Rational::from_i128(i128::MAX).unwrap();
        assert_eq!(big.checked_add(Rational::ONE), Err(PolyError::Overflow));
        assert_eq!(big.checked_mul(Rational::int(2)), Err(PolyError::Overflow));
        assert_eq!(Rational::int(10).checked_pow(60), Err(PolyError::Overflow));
        assert_eq!(Rational::from_i128(i128::MIN), Err(PolyError::Overflow));
        assert_eq!(
            Rational::new(i128::MIN, 2).unwrap(),
            Rational::from_i128(i128::MIN / 2).unwrap()
        );
        assert_eq!(-big, Rational::from_i128(-i128::MAX).unwrap());
        let tiny = Rational::new(1, i128::MAX).unwrap();
        assert_eq!(
            tiny.checked_add(Rational::new(1, i128::MAX - 1).unwrap()),
            Err(PolyError::Overflow)
        );
    }

    #[test]
    fn ordering_is_exact() {
        let a = Rational::new(i128::MAX - 1, i128::MAX).unwrap();
        let b = Rational::new(i128::MAX - 2, i128::MAX - 1).unwrap();
        assert!(a > b);
        assert!(r(-1, 2) < r(-1, 3));
        assert!(r(7, 3) > r(2, 1));
        assert_eq!(r(3, 6).cmp(&r(1, 2)), Ordering::Equal);
        let mut v = vec![r(1, 2), r(-3, 4), r(5, 3), Rational::ZERO, r(-1, 7)];
        v.sort();
        assert_eq!(
            v,
            vec![r(-3, 4), r(-1, 7), Rational::ZERO, r(1, 2), r(5, 3)]
        );
    }
}
