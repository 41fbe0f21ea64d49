//! The interned variables of a polynomial computation.

use super::{PolyError, PolyResult};
use std::collections::BTreeMap;

/// A variable, as an index into its [`VarSet`]. Polynomials store only ids, so the monomial
/// order is the order of interning: intern in a fixed order to get the same output every run.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct VarId(u32);

impl VarId {
    /// The position in the [`VarSet`] (also the index into an evaluation slice).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a variable stands for. Only the trigonometric kinds take part in the identity
/// `s_i^2 + c_i^2 = 1`; the rest are free symbols.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum VarKind {
    /// `sin(theta_j)`, joint `j` counted from 1; named `s{j}`.
    Sin(usize),
    /// `cos(theta_j)`, joint `j` counted from 1; named `c{j}`.
    Cos(usize),
    /// A symbolic constant of the table (a link length or offset such as `d3`, `a2`).
    Length,
    /// Anything else (test variables, parameters).
    Other,
}

#[derive(Clone, Debug)]
struct VarInfo {
    name: String,
    kind: VarKind,
    /// For a `Cos(j)`: the `Sin(j)` variable, and vice versa.
    partner: Option<VarId>,
}

/// The interner: names to ids and back, with each variable's kind. One set per derivation;
/// polynomials from different sets must not be mixed.
#[derive(Clone, Debug, Default)]
pub struct VarSet {
    vars: Vec<VarInfo>,
    by_name: BTreeMap<String, VarId>,
}

impl VarSet {
    /// An empty set.
    pub fn new() -> VarSet {
        VarSet::default()
    }

    fn intern(&mut self, name: &str, kind: VarKind) -> PolyResult<VarId> {
        if name.is_empty() {
            return Err(PolyError::InvalidVar);
        }
        if let Some(&id) = self.by_name.get(name) {
            return if self.vars[id.index()].kind == kind {
                Ok(id)
            } else {
                Err(PolyError::VarConflict(name.to_string()))
            };
        }
        let id = VarId(u32::try_from(self.vars.len()).map_err(|_| PolyError::Overflow)?);
        self.vars.push(VarInfo {
            name: name.to_string(),
            kind,
            partner: None,
        });
        self.by_name.insert(name.to_string(), id);
        Ok(id)
    }

    /// `(s_j, c_j)`, interning both (sine first) so every cosine has its sine for the identity.
    pub fn sin_cos(&mut self, joint: usize) -> PolyResult<(VarId, VarId)> {
        if joint == 0 {
            return Err(PolyError::InvalidVar);
        }
        let s = self.intern(&format!("s{joint}"), VarKind::Sin(joint))?;
        let c = self.intern(&format!("c{joint}"), VarKind::Cos(joint))?;
        self.vars[s.index()].partner = Some(c);
        self.vars[c.index()].partner = Some(s);
        Ok((s, c))
    }

    /// `s_j = sin(theta_j)` (also interns `c_j`).
    pub fn sin(&mut self, joint: usize) -> PolyResult<VarId> {
        Ok(self.sin_cos(joint)?.0)
    }

    /// `c_j = cos(theta_j)` (also interns `s_j`).
    pub fn cos(&mut self, joint: usize) -> PolyResult<VarId> {
        Ok(self.sin_cos(joint)?.1)
    }

    /// A symbolic length such as `d3`. Errors if the name is taken by another kind.
    pub fn length(&mut self, name: &str) -> PolyResult<VarId> {
        self.intern(name, VarKind::Length)
    }

    /// A free symbol of no particular meaning.
    pub fn other(&mut self, name: &str) -> PolyResult<VarId> {
        self.intern(name, VarKind::Other)
    }

    /// The id of a name, if interned.
    pub fn lookup(&self, name: &str) -> Option<VarId> {
        self.by_name.get(name).copied()
    }

    /// The name of a variable (`None` for an id from another set).
    pub fn name(&self, v: VarId) -> Option<&str> {
        self.vars.get(v.index()).map(|i| i.name.as_str())
    }

    /// Sort key of a variable's name: letters, then the trailing number numerically, then the
    /// id (for names from another set), so `c3 < d5 < s4` and `s2 < s10`.
    pub(crate) fn name_key(&self, v: VarId) -> (String, u64, String, VarId) {
        let name = self
            .name(v)
            .map_or_else(|| format!("x{}", v.index()), str::to_string);
        let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (stem, num) = name.split_at(name.len() - digits);
        let n = num.parse::<u64>().unwrap_or(0);
        (stem.to_string(), n, name.clone(), v)
    }

    /// The kind of a variable.
    pub fn kind(&self, v: VarId) -> Option<&VarKind> {
        self.vars.get(v.index()).map(|i| &i.kind)
    }

    /// For `c_j`, the matching `s_j`: the substitution target of `c_j^2 -> 1 - s_j^2`.
    pub fn sin_of_cos(&self, c: VarId) -> Option<VarId> {
        let info = self.vars.get(c.index())?;
        match info.kind {
            VarKind::Cos(_) => info.partner,
            _ => None,
        }
    }

    /// For `s_j`, the matching `c_j`.
    pub fn cos_of_sin(&self, s: VarId) -> Option<VarId> {
        let info = self.vars.get(s.index())?;
        match info.kind {
            VarKind::Sin(_) => info.partner,
            _ => None,
        }
    }

    /// The `k`-th id past the end of the set, for a temporary variable of an internal
    /// computation (never returned to callers inside a polynomial).
    pub(crate) fn fresh_id(&self, k: usize) -> Option<VarId> {
        u32::try_from(self.vars.len().checked_add(k)?)
            .ok()
            .map(VarId)
    }

    /// The number of variables.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    /// Whether no variable is interned.
    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }

    /// All variables in id order.
    pub fn iter(&self) -> impl Iterator<Item = (VarId, &str, &VarKind)> + '_ {
        self.vars
            .iter()
            .enumerate()
            .map(|(i, v)| (VarId(i as u32), v.name.as_str(), &v.kind))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn interning() {
        let mut vs = VarSet::new();
        let c3 = vs.cos(3).unwrap();
        let s3 = vs.sin(3).unwrap();
        assert_eq!(s3.index(), 0);
        assert_eq!(c3.index(), 1);
        assert_eq!(vs.sin_of_cos(c3), Some(s3));
        assert_eq!(vs.cos_of_sin(s3), Some(c3));
        assert_eq!(vs.sin_of_cos(s3), None);
        let d3 = vs.length("d3").unwrap();
        assert_eq!(vs.length("d3").unwrap(), d3);
        assert_eq!(vs.name(d3), Some("d3"));
        assert_eq!(vs.kind(c3), Some(&VarKind::Cos(3)));
        assert_eq!(vs.other("d3"), Err(PolyError::VarConflict("d3".into())));
        assert_eq!(vs.length("s3"), Err(PolyError::VarConflict("s3".into())));
        assert_eq!(vs.sin(0), Err(PolyError::InvalidVar));
        assert_eq!(vs.length(""), Err(PolyError::InvalidVar));
        assert_eq!(vs.len(), 3);
    }
}
