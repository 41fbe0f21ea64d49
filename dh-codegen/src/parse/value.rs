//! Exact numbers of the table: `r0 + r1*pi` with `r0`, `r1` exact rationals (i128), next to
//! the plain f64 value, and the numeric expressions that produce them (with the joint
//! variable `q` tracked as an affine term, so `q + pi/2` is recognised as variable plus offset).

use super::cursor::{Cursor, Errors, describe, error_range};
use crate::model::Value;
use crate::poly::Rational;
use core::f64::consts::PI;
use proc_macro2::{Delimiter, Span, TokenTree};

/// The nearest f64 of `r` when numerator and denominator are exact in f64, else `None`.
fn exact_f64(r: Rational) -> Option<f64> {
    const EXACT: u128 = 1 << 53;
    if r.numer().unsigned_abs() <= EXACT && r.denom().unsigned_abs() <= EXACT {
        Some(r.numer() as f64 / r.denom() as f64)
    } else {
        None
    }
}

/// A constant: its f64 value, and `Some((r0, r1))` when it is exactly `r0 + r1*pi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Num {
    pub(crate) f: f64,
    pub(crate) exact: Option<(Rational, Rational)>,
}

impl Num {
    pub(crate) const ZERO: Num = Num {
        f: 0.0,
        exact: Some((Rational::ZERO, Rational::ZERO)),
    };
    const PI: Num = Num {
        f: PI,
        exact: Some((Rational::ZERO, Rational::ONE)),
    };

    fn rational(r: Rational, f: f64) -> Num {
        Num {
            f,
            exact: Some((r, Rational::ZERO)),
        }
    }

    fn add(self, o: Num) -> Num {
        let exact = match (self.exact, o.exact) {
            (Some((a0, a1)), Some((b0, b1))) => {
                a0.checked_add(b0).ok().zip(a1.checked_add(b1).ok())
            }
            _ => None,
        };
        Num {
            f: self.f + o.f,
            exact,
        }
    }

    fn neg(self) -> Num {
        // Cannot overflow: a `Rational` is never `i128::MIN` over anything.
        let exact = self.exact.map(|(a0, a1)| (-a0, -a1));
        Num { f: -self.f, exact }
    }

    fn mul(self, o: Num) -> Num {
        let exact = match (self.exact, o.exact) {
            (Some((a0, a1)), Some((b0, b1))) if a1.is_zero() => {
                a0.checked_mul(b0).ok().zip(a0.checked_mul(b1).ok())
            }
            (Some((a0, a1)), Some((b0, b1))) if b1.is_zero() => {
                a0.checked_mul(b0).ok().zip(a1.checked_mul(b0).ok())
            }
            _ => None, // pi * pi, or inexact
        };
        Num {
            f: self.f * o.f,
            exact,
        }
    }

    fn div(self, o: Num) -> Num {
        let exact = match (self.exact, o.exact) {
            (Some((a0, a1)), Some((b0, b1))) if b1.is_zero() => b0
                .checked_recip()
                .ok()
                .and_then(|r| a0.checked_mul(r).ok().zip(a1.checked_mul(r).ok())),
            _ => None, // division by an expression with pi, or inexact
        };
        Num {
            f: self.f / o.f,
            exact,
        }
    }

    /// Whether the value is exactly (or, without an exact form, numerically) zero.
    fn is_zero(self) -> bool {
        match self.exact {
            Some((r0, r1)) => r0.is_zero() && r1.is_zero(),
            None => self.f == 0.0,
        }
    }

    /// `self * pi/180` (degrees to radians), exact where possible.
    pub(crate) fn deg_to_rad(self) -> Num {
        let k = Num {
            f: PI / 180.0,
            exact: Rational::new(1, 180).ok().map(|r| (Rational::ZERO, r)),
        };
        let mut out = self.mul(k);
        out.f = self.f * PI / 180.0;
        if let Some(v) = out.exact_value() {
            out.f = v;
        }
        out
    }

    /// `self / 1000` (millimetres to metres), exact where possible.
    pub(crate) fn mm_to_m(self) -> Num {
        let mut out = self.div(Num::rational(Rational::int(1000), 1000.0));
        if let Some(v) = out.exact_value() {
            out.f = v;
        }
        out
    }

    /// The f64 value computed from the exact form, if that is precise.
    fn exact_value(self) -> Option<f64> {
        let (r0, r1) = self.exact?;
        if r1.is_zero() {
            exact_f64(r0)
        } else if r0.is_zero() {
            let (p, q) = (
                i64::try_from(r1.numer()).ok()?,
                i64::try_from(r1.denom()).ok()?,
            );
            Some(Value::pi_fraction(p, q).value)
        } else {
            Some(exact_f64(r0)? + exact_f64(r1)? * PI)
        }
    }

    /// The model's value: an exact pi multiple exactly when the rational part is zero.
    pub(crate) fn to_value(self) -> Value {
        if let Some((r0, r1)) = self.exact
            && r0.is_zero()
            && let (Ok(p), Ok(q)) = (i64::try_from(r1.numer()), i64::try_from(r1.denom()))
        {
            return Value::pi_fraction(p, q);
        }
        Value::number(self.exact_value().unwrap_or(self.f))
    }
}

/// Parses a decimal literal's digits (`49`, `-0.2755`, `1e-3`, `2.5E+2`) exactly.
fn parse_decimal(digits: &str) -> Option<Rational> {
    let (neg, s) = match digits.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, digits),
    };
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (s.get(..i)?, s.get(i + 1..)?.parse::<i32>().ok()?),
        None => (s, 0),
    };
    let (int, frac) = match mantissa.find('.') {
        Some(i) => (mantissa.get(..i)?, mantissa.get(i + 1..)?),
        None => (mantissa, ""),
    };
    if !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) || int.len() + frac.len() == 0 {
        return None;
    }
    let mut n: i128 = 0;
    for b in int.bytes().chain(frac.bytes()) {
        n = n.checked_mul(10)?.checked_add(i128::from(b - b'0'))?;
    }
    let exp = exp.checked_sub(i32::try_from(frac.len()).ok()?)?;
    let pow = 10i128.checked_pow(exp.unsigned_abs())?;
    let n = if neg { n.checked_neg()? } else { n };
    if exp >= 0 {
        Rational::new(n.checked_mul(pow)?, 1).ok()
    } else {
        Rational::new(n, pow).ok()
    }
}

/// The sign and position of the joint variable in an expression.
#[derive(Debug, Clone, Copy)]
pub(crate) struct QTerm {
    /// `true` for `+q`, `false` for `-q`.
    pub(crate) positive: bool,
    /// The span of the `q` token.
    pub(crate) span: Span,
}

/// A parsed expression: `c + (±q)`; `val` is `None` if an error was already reported in it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Expr {
    pub(crate) val: Option<(Num, Option<QTerm>)>,
    pub(crate) start: Span,
    pub(crate) end: Span,
}

/// How deeply parentheses and unary operators may nest (keeps the recursion bounded).
const MAX_DEPTH: usize = 64;

/// Parses `expr := term (('+'|'-') term)*`, `term := unary (('*'|'/') unary)*`,
/// `unary := ('-'|'+') unary | atom`, `atom := number | pi | q | '(' expr ')'`.
/// Syntax errors are returned; semantic errors (non-finite values, misuse of `q`) are
/// pushed to `errors` and poison the value.
pub(crate) fn parse_expr(c: &mut Cursor<'_>, errors: &mut Errors) -> syn::Result<Expr> {
    parse_sum(c, errors, 0)
}

fn parse_sum(c: &mut Cursor<'_>, errors: &mut Errors, depth: usize) -> syn::Result<Expr> {
    let mut lhs = parse_product(c, errors, depth)?;
    while let Some(op) = c.eat_one_of(&['+', '-']) {
        let rhs = parse_product(c, errors, depth)?;
        let (start, end) = (lhs.start, rhs.end);
        let val = match (lhs.val, rhs.val) {
            (Some((a, qa)), Some((b, qb))) => {
                let qb = qb.map(|q| QTerm {
                    positive: q.positive == (op == '+'),
                    span: q.span,
                });
                let b = if op == '+' { b } else { b.neg() };
                match (qa, qb) {
                    (Some(_), Some(second)) => {
                        errors.push(syn::Error::new(
                            second.span,
                            "`q` appears more than once: the joint variable enters once, as `q + offset`",
                        ));
                        None
                    }
                    (qa, qb) => finite(a.add(b), start, end, errors).map(|n| (n, qa.or(qb))),
                }
            }
            _ => None,
        };
        lhs = Expr { val, start, end };
    }
    Ok(lhs)
}

fn parse_product(c: &mut Cursor<'_>, errors: &mut Errors, depth: usize) -> syn::Result<Expr> {
    let mut lhs = parse_unary(c, errors, depth)?;
    while let Some(op) = c.eat_one_of(&['*', '/']) {
        let rhs = parse_unary(c, errors, depth)?;
        let (start, end) = (lhs.start, rhs.end);
        let val = match (lhs.val, rhs.val) {
            (Some((a, qa)), Some((b, qb))) => {
                if qa.is_some() || qb.is_some() {
                    errors.push(error_range(
                        start,
                        end,
                        "`q` cannot be multiplied or divided (`q*2` is not allowed): the joint \
                         variable enters as `q + offset`",
                    ));
                    None
                } else if op == '/' && b.is_zero() {
                    errors.push(error_range(start, end, "division by zero"));
                    None
                } else {
                    let n = if op == '*' { a.mul(b) } else { a.div(b) };
                    finite(n, start, end, errors).map(|n| (n, None))
                }
            }
            _ => None,
        };
        lhs = Expr { val, start, end };
    }
    Ok(lhs)
}

fn parse_unary(c: &mut Cursor<'_>, errors: &mut Errors, depth: usize) -> syn::Result<Expr> {
    if depth > MAX_DEPTH {
        return Err(c.error("expression nested too deeply"));
    }
    if let Some(op) = c.peek_one_of(&['-', '+']) {
        let start = c.span();
        c.next();
        let inner = parse_unary(c, errors, depth + 1)?;
        let val = inner.val.map(|(n, q)| {
            if op == '-' {
                (
                    n.neg(),
                    q.map(|q| QTerm {
                        positive: !q.positive,
                        span: q.span,
                    }),
                )
            } else {
                (n, q)
            }
        });
        return Ok(Expr {
            val,
            start,
            end: inner.end,
        });
    }
    parse_atom(c, errors, depth)
}

fn parse_atom(c: &mut Cursor<'_>, errors: &mut Errors, depth: usize) -> syn::Result<Expr> {
    let Some(tt) = c.peek() else {
        return Err(c.error("expected a value: a number, `pi` or `q`"));
    };
    let span = tt.span();
    let at = |val| {
        Ok(Expr {
            val,
            start: span,
            end: span,
        })
    };
    match tt {
        TokenTree::Literal(lit) => {
            let val = number(lit, errors);
            c.next();
            at(val.map(|n| (n, None)))
        }
        TokenTree::Ident(id) if id == "pi" => {
            c.next();
            at(Some((Num::PI, None)))
        }
        TokenTree::Ident(id) if id == "q" => {
            c.next();
            at(Some((
                Num::ZERO,
                Some(QTerm {
                    positive: true,
                    span,
                }),
            )))
        }
        TokenTree::Ident(id) => Err(syn::Error::new(
            span,
            format!("unknown name `{id}` in a value: expected a number, `pi` or `q`"),
        )),
        TokenTree::Group(g)
            if matches!(g.delimiter(), Delimiter::Parenthesis | Delimiter::None) =>
        {
            let toks = Cursor::tokens_of(g.stream());
            let mut inner = Cursor::new(&toks, g.span_close());
            if inner.is_empty() {
                return Err(syn::Error::new(span, "empty parentheses: expected a value"));
            }
            let e = parse_sum(&mut inner, errors, depth + 1)?;
            if !inner.is_empty() {
                return Err(inner.error(format!(
                    "expected an operator or `)`, found {}",
                    inner.peek().map_or_else(String::new, describe)
                )));
            }
            c.next();
            at(e.val)
        }
        other => Err(syn::Error::new(
            span,
            format!(
                "expected a value (a number, `pi` or `q`), found {}",
                describe(other)
            ),
        )),
    }
}

/// A number literal: exact when its decimal digits fit, non-finite ones reported.
fn number(lit: &proc_macro2::Literal, errors: &mut Errors) -> Option<Num> {
    let span = lit.span();
    let (digits, suffix) = match syn::Lit::new(lit.clone()) {
        syn::Lit::Int(i) => (i.base10_digits().to_owned(), i.suffix().to_owned()),
        syn::Lit::Float(f) => (f.base10_digits().to_owned(), f.suffix().to_owned()),
        _ => {
            errors.push(syn::Error::new(
                span,
                format!("expected a number, found `{lit}`"),
            ));
            return None;
        }
    };
    if !suffix.is_empty() {
        errors.push(syn::Error::new(
            span,
            format!("number `{lit}` has a type suffix `{suffix}`: write plain numbers"),
        ));
        return None;
    }
    let f = match digits.parse::<f64>() {
        Ok(f) if f.is_finite() => f,
        _ => {
            errors.push(syn::Error::new(
                span,
                format!("number `{lit}` is not finite"),
            ));
            return None;
        }
    };
    let exact = parse_decimal(&digits);
    Some(match exact {
        Some(r) => Num::rational(r, exact_f64(r).unwrap_or(f)),
        None => Num { f, exact: None },
    })
}

fn finite(n: Num, start: Span, end: Span, errors: &mut Errors) -> Option<Num> {
    if n.f.is_finite() {
        Some(n)
    } else {
        errors.push(error_range(start, end, "the value is not a finite number"));
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(parse_decimal("0.2755"), Rational::new(2755, 10000).ok());
        assert_eq!(parse_decimal("-1e-3"), Rational::new(-1, 1000).ok());
        assert_eq!(parse_decimal("2.5E+2"), Some(Rational::int(250)));
        assert_eq!(parse_decimal("1e999"), None);
        assert_eq!(parse_decimal(""), None);
    }

    #[test]
    fn pi_arithmetic() {
        let ninety = Num::rational(Rational::ONE, 1.0).mul(Num {
            f: 90.0,
            exact: Some((Rational::int(90), Rational::ZERO)),
        });
        let v = ninety
            .mul(Num::PI)
            .div(Num::rational(Rational::int(180), 180.0));
        assert_eq!(v.to_value().pi_multiple, Some((1, 2)));
        assert_eq!(Num::PI.mul(Num::PI).to_value().pi_multiple, None);
        assert_eq!(Num::ZERO.to_value().pi_multiple, Some((0, 1)));
    }
}
