//! Test helpers: a tiny parser for polynomials written as text, and a deterministic RNG.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::{Poly, Rational, VarId, VarKind, VarSet};

/// Parses `+ - * ^`, integers, `/ integer`, parentheses and names: `s<j>`/`c<j>` are
/// trigonometric, `a<j>`/`d<j>` lengths, anything else `Other`. Panics on bad input (tests only).
pub(crate) fn parse(src: &str, vs: &mut VarSet) -> Poly {
    let toks: Vec<char> = src.chars().filter(|c| !c.is_whitespace()).collect();
    let mut p = Parser { t: toks, i: 0, vs };
    let r = p.expr();
    assert_eq!(p.i, p.t.len(), "trailing input in {src:?}");
    r
}

/// Interns a name with the kind its spelling suggests.
pub(crate) fn var(vs: &mut VarSet, name: &str) -> VarId {
    let num = |p: &str| name.strip_prefix(p).and_then(|j| j.parse::<usize>().ok());
    if let Some(j) = num("s") {
        vs.sin(j).unwrap()
    } else if let Some(j) = num("c") {
        vs.cos(j).unwrap()
    } else if num("a").is_some() || num("d").is_some() {
        vs.length(name).unwrap()
    } else {
        vs.other(name).unwrap()
    }
}

struct Parser<'a> {
    t: Vec<char>,
    i: usize,
    vs: &'a mut VarSet,
}

impl Parser<'_> {
    fn peek(&self) -> Option<char> {
        self.t.get(self.i).copied()
    }
    fn expr(&mut self) -> Poly {
        let mut acc = self.term();
        while let Some(c @ ('+' | '-')) = self.peek() {
            self.i += 1;
            let t = self.term();
            acc = if c == '+' {
                acc.checked_add(&t)
            } else {
                acc.checked_sub(&t)
            }
            .unwrap();
        }
        acc
    }
    fn term(&mut self) -> Poly {
        let mut acc = self.unary();
        loop {
            match self.peek() {
                Some('*') => {
                    self.i += 1;
                    let u = self.unary();
                    acc = acc.checked_mul(&u).unwrap();
                }
                Some('/') => {
                    self.i += 1;
                    let n = self.number();
                    acc = acc.checked_scale(Rational::new(1, n).unwrap()).unwrap();
                }
                _ => return acc,
            }
        }
    }
    fn unary(&mut self) -> Poly {
        if self.peek() == Some('-') {
            self.i += 1;
            return -self.unary();
        }
        let a = self.atom();
        if self.peek() == Some('^') {
            self.i += 1;
            let e = self.number();
            return a.checked_pow(e as u32).unwrap();
        }
        a
    }
    fn number(&mut self) -> i128 {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.i += 1;
        }
        self.t[start..self.i]
            .iter()
            .collect::<String>()
            .parse()
            .unwrap()
    }
    fn atom(&mut self) -> Poly {
        match self.peek() {
            Some('(') => {
                self.i += 1;
                let e = self.expr();
                assert_eq!(self.peek(), Some(')'));
                self.i += 1;
                e
            }
            Some(c) if c.is_ascii_digit() => {
                Poly::constant(Rational::from_i128(self.number()).unwrap())
            }
            Some(c) if c.is_alphabetic() || c == '_' => {
                let start = self.i;
                while self.peek().is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    self.i += 1;
                }
                let name: String = self.t[start..self.i].iter().collect();
                Poly::var(var(self.vs, &name))
            }
            other => panic!("unexpected {other:?} at {}", self.i),
        }
    }
}

/// The workspace's one generator (xorshift64*), with the integer draw these tests need.
pub(crate) use dh_core::rng::XorShift as Rng;

/// Uniform integer in `[lo, hi]`.
pub(crate) fn int(rng: &mut Rng, lo: i64, hi: i64) -> i64 {
    lo + (rng.next_u64() % ((hi - lo + 1) as u64)) as i64
}

/// Random values for every variable of `vs`: an angle per joint (so `s^2 + c^2 = 1`), lengths
/// and other variables in [-2, 2].
pub(crate) fn random_point(vs: &VarSet, rng: &mut Rng) -> Vec<f64> {
    let mut angles = std::collections::BTreeMap::new();
    vs.iter()
        .map(|(_, _, kind)| match kind {
            VarKind::Sin(j) => angles
                .entry(*j)
                .or_insert_with(|| rng.uniform(-3.2, 3.2))
                .sin(),
            VarKind::Cos(j) => angles
                .entry(*j)
                .or_insert_with(|| rng.uniform(-3.2, 3.2))
                .cos(),
            VarKind::Length | VarKind::Other => rng.uniform(-2.0, 2.0),
        })
        .collect()
}
