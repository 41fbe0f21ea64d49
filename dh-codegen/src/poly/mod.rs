//! Exact multivariate polynomials over the rationals, for singularity analysis.
//!
//! The singularity conditions of a serial arm are determinants and minors of its Jacobian, which
//! are polynomials in `s_i = sin(theta_i)`, `c_i = cos(theta_i)` and the symbolic link lengths.
//! To print them the way a paper does (`d3*d5*s4*(d4*s3 + c3*d5*s4)`) they must be computed
//! exactly and factored, and equal trigonometric expressions must compare equal. This module
//! knows nothing about syntax trees: it is plain algebra, deterministic, and never panics on
//! overflow (every fallible operation returns [`PolyError`]).
//!
//! - [`Rational`]: an exact `i128` fraction with checked arithmetic.
//! - [`VarSet`] / [`VarId`] / [`VarKind`]: the interned variables and what they stand for.
//! - [`Monomial`] and [`Poly`]: sparse polynomials in a fixed monomial order (graded lex).
//! - [`Poly::trig_reduce`]: the canonical normal form modulo `s_i^2 + c_i^2 = 1`.
//! - [`determinant`], [`mat_mul`]: small polynomial matrices.
//! - [`gcd`], [`content_in`], [`factor`], [`factor_plain`], [`Factorization`]: GCD, contents
//!   and factoring, including factors that the reduction hides (see [`factor`]).
//! - [`Poly::display`], [`Factorization::display`]: paper-like text.
//!
//! For lowering to expression trees: [`Poly::terms`] yields `(monomial, coefficient)` in
//! descending monomial order, [`Monomial::exponents`] yields `(variable, exponent)` in
//! increasing [`VarId`] order, and [`Rational::numer`] / [`Rational::denom`] give the exact
//! coefficient.

mod display;
mod factor;
mod gcd;
mod halfangle;
mod matrix;
mod modp;
mod monomial;
mod plain;
#[allow(clippy::module_inception)]
mod poly;
mod rational;
#[cfg(test)]
mod testutil;
mod var;

pub use display::{FactorizationDisplay, MonomialDisplay, PolyDisplay};
pub use factor::factor;
pub use gcd::{content_in, gcd};
pub use matrix::{MAX_DET_SIZE, determinant, mat_mul};
pub use monomial::Monomial;
pub use plain::{Factorization, factor_plain};
pub use poly::Poly;
pub use rational::Rational;
pub(crate) use rational::gcd_u128;
pub use var::{VarId, VarKind, VarSet};

use core::fmt;

/// Why an exact computation could not be completed. Overflow is reported rather than wrapped
/// or panicked on, so the compiler can fall back to numeric code instead of crashing rustc.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PolyError {
    /// An `i128` numerator, denominator or a `u32` exponent did not fit.
    Overflow,
    /// Division by zero (a zero denominator or a zero divisor polynomial).
    DivisionByZero,
    /// A matrix was not square or the dimensions of a product did not match.
    Dimension,
    /// A matrix too large for the exact determinant (the cost is `n * 2^n` products).
    MatrixTooLarge(usize),
    /// A variable name was interned twice with different kinds.
    VarConflict(String),
    /// A joint index of 0 (joints are numbered from 1) or an empty variable name.
    InvalidVar,
}

impl fmt::Display for PolyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolyError::Overflow => f.write_str("exact arithmetic overflowed (i128 or exponent)"),
            PolyError::DivisionByZero => f.write_str("division by zero"),
            PolyError::Dimension => f.write_str("matrix dimensions do not match"),
            PolyError::MatrixTooLarge(n) => {
                write!(
                    f,
                    "matrix of size {n} is too large for an exact determinant"
                )
            }
            PolyError::VarConflict(name) => {
                write!(f, "variable `{name}` already exists with a different kind")
            }
            PolyError::InvalidVar => f.write_str("invalid variable (joint 0 or empty name)"),
        }
    }
}

impl std::error::Error for PolyError {}

/// Shorthand for results of this module.
pub type PolyResult<T> = Result<T, PolyError>;
