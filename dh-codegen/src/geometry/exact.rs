//! The adapter between the geometry and the rest of the compiler: the one file that names the
//! exact rational type and reads numbers out of the validated table ([`crate::model::Value`]).
//! When the exact rational types of `parse` and `poly` are merged, or the model starts carrying
//! exact lengths, only this file changes.

use super::GeometryError;
use crate::model::Value;
use crate::poly::{PolyError, Rational};

/// The exact rational coefficient of every geometric number.
pub type Q = Rational;

/// A checked rational result, overflow mapped to [`GeometryError::Overflow`].
pub(crate) type QResult<T> = Result<T, GeometryError>;

impl From<PolyError> for GeometryError {
    fn from(e: PolyError) -> GeometryError {
        match e {
            PolyError::DivisionByZero => GeometryError::DivisionByZero,
            _ => GeometryError::Overflow,
        }
    }
}

/// `0`.
pub(crate) const ZERO: Q = Rational::ZERO;
/// `1`.
pub(crate) const ONE: Q = Rational::ONE;

/// A small integer.
pub(crate) fn int(n: i64) -> Q {
    Rational::int(n)
}

/// `n / d`.
pub(crate) fn frac(n: i128, d: i128) -> QResult<Q> {
    Ok(Rational::new(n, d)?)
}

pub(crate) fn add(a: Q, b: Q) -> QResult<Q> {
    Ok(a.checked_add(b)?)
}

pub(crate) fn mul(a: Q, b: Q) -> QResult<Q> {
    Ok(a.checked_mul(b)?)
}

pub(crate) fn div(a: Q, b: Q) -> QResult<Q> {
    Ok(a.checked_div(b)?)
}

pub(crate) fn to_f64(a: Q) -> f64 {
    a.to_f64()
}

/// A length of the table as an exact rational: the shortest decimal that rounds to the model's
/// `f64`. The model keeps lengths as `f64` only; the parser produced that `f64` as the nearest
/// double of the exact decimal the user wrote (`0.0825`, `-0.39225`, `82.5 mm`), and the
/// shortest round-trip decimal of a double recovers that decimal whenever it has at most 15
/// significant digits, so `0.0825 - 0.0825` and `0.1 - 0.05 - 0.05` cancel exactly. A length
/// that is not a short decimal (`1/3`) becomes the 17-digit decimal of its double: still the
/// table's number, exact to the last bit the model holds.
pub fn length(v: Value) -> QResult<Q> {
    decimal_of_f64(v.value).ok_or(GeometryError::Overflow)
}

fn decimal_of_f64(x: f64) -> Option<Q> {
    if !x.is_finite() {
        return None;
    }
    if x == 0.0 {
        return Some(ZERO);
    }
    // `{:e}` prints the shortest round-trip digits: `-3.9225e-1`.
    let text = format!("{x:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let exp: i32 = exp.parse().ok()?;
    let (neg, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa),
    };
    let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let mut n: i128 = 0;
    for b in int_part.bytes().chain(frac_part.bytes()) {
        n = n
            .checked_mul(10)?
            .checked_add(i128::from(b.checked_sub(b'0')?))?;
    }
    if neg {
        n = -n;
    }
    let scale = exp.checked_sub(i32::try_from(frac_part.len()).ok()?)?;
    let pow = 10i128.checked_pow(scale.unsigned_abs())?;
    if scale >= 0 {
        Rational::new(n.checked_mul(pow)?, 1).ok()
    } else {
        Rational::new(n, pow).ok()
    }
}

/// `Some(k)` when the angle is exactly `k * pi/12` (the model's exact pi multiple), the
/// angles whose sine and cosine [`super::Exact`] holds.
pub fn twelfths(v: Value) -> Option<i64> {
    let (p, q) = v.pi_multiple?;
    if q > 0 && 12 % q == 0 {
        p.checked_mul(12 / q)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_recover_the_written_decimal() {
        let q = |x: f64| length(Value::number(x)).expect("finite");
        assert_eq!(q(0.0825), frac(825, 10000).expect("fits"));
        assert_eq!(q(-0.39225), frac(-39225, 100000).expect("fits"));
        assert_eq!(q(1e-4), frac(1, 10000).expect("fits"));
        assert_eq!(q(250.0), int(250));
        let sum = add(add(q(0.1), -q(0.05)).expect("fits"), -q(0.05)).expect("fits");
        assert!(sum.is_zero(), "0.1 - 0.05 - 0.05 = {sum}");
        assert!(length(Value::number(f64::NAN)).is_err());
    }

    #[test]
    fn twelfths_of_pi_multiples() {
        assert_eq!(twelfths(Value::pi_fraction(1, 2)), Some(6));
        assert_eq!(twelfths(Value::pi_fraction(-1, 4)), Some(-3));
        assert_eq!(twelfths(Value::pi_fraction(5, 6)), Some(10));
        assert_eq!(twelfths(Value::ZERO), Some(0));
        assert_eq!(twelfths(Value::pi_fraction(1, 5)), None);
        assert_eq!(twelfths(Value::number(1.5709)), None);
    }
}
