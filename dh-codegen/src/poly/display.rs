//! Paper-like text: `d3*d5*s4*(c3*d5*s4 + d4*s3)`, `-s6`, `s2^2`, `1/2*a2`.
//!
//! Terms print in descending monomial order (as [`Poly::terms`]); the variables of a monomial
//! and the single-variable factors of a [`Factorization`] print in natural name order
//! (`c3 < d5 < s4`, `s2 < s10`). Coefficients print as integers or reduced fractions.

use super::{Factorization, Monomial, Poly, Rational, VarId, VarSet};
use core::fmt;

/// A [`Monomial`] with variable names from a [`VarSet`].
#[derive(Debug, Clone, Copy)]
pub struct MonomialDisplay<'a> {
    monomial: &'a Monomial,
    vars: &'a VarSet,
}

/// A [`Poly`] with variable names from a [`VarSet`].
#[derive(Debug, Clone, Copy)]
pub struct PolyDisplay<'a> {
    poly: &'a Poly,
    vars: &'a VarSet,
}

/// A [`Factorization`] with variable names from a [`VarSet`].
#[derive(Debug, Clone, Copy)]
pub struct FactorizationDisplay<'a> {
    factorization: &'a Factorization,
    vars: &'a VarSet,
}

impl Monomial {
    /// Printable with names from `vars` (`1` for the unit monomial).
    pub fn display<'a>(&'a self, vars: &'a VarSet) -> MonomialDisplay<'a> {
        MonomialDisplay {
            monomial: self,
            vars,
        }
    }
}

impl Poly {
    /// Printable with names from `vars`: `c3*d5*s4 + d4*s3`, `-s6`, `0`.
    pub fn display<'a>(&'a self, vars: &'a VarSet) -> PolyDisplay<'a> {
        PolyDisplay { poly: self, vars }
    }
}

impl Factorization {
    /// Printable with names from `vars`: `-2*d3*s4^2*(c3*d5*s4 + d4*s3)`.
    pub fn display<'a>(&'a self, vars: &'a VarSet) -> FactorizationDisplay<'a> {
        FactorizationDisplay {
            factorization: self,
            vars,
        }
    }
}

impl fmt::Display for MonomialDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.monomial.is_one() {
            return f.write_str("1");
        }
        let mut vs: Vec<(VarId, u32)> = self.monomial.exponents().collect();
        vs.sort_by_cached_key(|&(v, _)| self.vars.name_key(v));
        for (i, (v, e)) in vs.into_iter().enumerate() {
            if i > 0 {
                f.write_str("*")?;
            }
            match self.vars.name(v) {
                Some(n) => f.write_str(n)?,
                None => write!(f, "x{}", v.index())?,
            }
            if e != 1 {
                write!(f, "^{e}")?;
            }
        }
        Ok(())
    }
}

/// `|c|*m`, `m` or `|c|` (the sign is written by the caller).
fn write_term(f: &mut fmt::Formatter<'_>, m: &Monomial, c: Rational, vars: &VarSet) -> fmt::Result {
    let a = c.abs();
    if m.is_one() {
        write!(f, "{a}")
    } else if a.is_one() {
        write!(f, "{}", m.display(vars))
    } else {
        write!(f, "{a}*{}", m.display(vars))
    }
}

impl fmt::Display for PolyDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.poly.is_zero() {
            return f.write_str("0");
        }
        for (i, (m, c)) in self.poly.terms().enumerate() {
            match (i, c.is_negative()) {
                (0, true) => f.write_str("-")?,
                (0, false) => {}
                (_, true) => f.write_str(" - ")?,
                (_, false) => f.write_str(" + ")?,
            }
            write_term(f, m, c, self.vars)?;
        }
        Ok(())
    }
}

impl fmt::Display for FactorizationDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let fz = self.factorization;
        if fz.factors.is_empty() || fz.constant.is_zero() {
            return write!(f, "{}", fz.constant);
        }
        if fz.constant == Rational::MINUS_ONE {
            f.write_str("-")?;
        } else if !fz.constant.is_one() {
            write!(f, "{}*", fz.constant)?;
        }
        for (i, (p, e)) in fz.factors.iter().enumerate() {
            if i > 0 {
                f.write_str("*")?;
            }
            let single = p.len() == 1 && p.leading_coeff().is_one();
            match (single, *e) {
                (true, 1) => write!(f, "{}", p.display(self.vars))?,
                (true, e) => match p.leading_term() {
                    // A single variable to a power prints as `s4^2`.
                    Some((m, _)) if m.num_vars() == 1 => match m.checked_pow(e) {
                        Ok(me) => write!(f, "{}", me.display(self.vars))?,
                        Err(_) => write!(f, "{}^{e}", p.display(self.vars))?,
                    },
                    _ => write!(f, "({})^{e}", p.display(self.vars))?,
                },
                (false, 1) => write!(f, "({})", p.display(self.vars))?,
                (false, e) => write!(f, "({})^{e}", p.display(self.vars))?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::testutil::parse;
    use super::*;

    #[test]
    fn formats() {
        let mut vs = VarSet::new();
        let show = |s: &str, vs: &mut VarSet| {
            let p = parse(s, vs);
            p.display(vs).to_string()
        };
        assert_eq!(show("d4*s3 + s4*d5*c3", &mut vs), "c3*d5*s4 + d4*s3");
        assert_eq!(show("-s6", &mut vs), "-s6");
        assert_eq!(show("s2^2 - 3*s2 + 1/2", &mut vs), "s2^2 - 3*s2 + 1/2");
        assert_eq!(show("-2/3*a2*s10*s9", &mut vs), "-2/3*a2*s9*s10");
        assert_eq!(show("0", &mut vs), "0");
        assert_eq!(show("-7", &mut vs), "-7");
        let f = Factorization {
            constant: Rational::int(-2),
            factors: vec![
                (parse("s4", &mut vs), 2),
                (parse("d4*s3 + c3*d5*s4", &mut vs), 1),
                (parse("s1 + c1", &mut vs), 3),
            ],
            proven_irreducible: true,
        };
        assert_eq!(
            f.display(&vs).to_string(),
            "-2*s4^2*(c3*d5*s4 + d4*s3)*(s1 + c1)^3"
        );
    }
}
