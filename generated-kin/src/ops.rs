//! Operation counts of emitted functions, as the macro measured them.

/// What one emitted function costs. Each distinct operation is counted once (shared
/// subexpressions are computed once).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: u32,
    /// Multiplications.
    pub mul: u32,
    /// Divisions.
    pub div: u32,
    /// Negations.
    pub neg: u32,
    /// `sin_cos` pairs, one per angle.
    pub sin_cos: u32,
    /// Square roots.
    pub sqrt: u32,
    /// Multiply-adds emitted as one `mul_add` (each also counted in `add` and `mul`).
    pub fma: u32,
}

impl OpCounts {
    /// Arithmetic operations: additions, multiplications, divisions and negations.
    pub const fn arithmetic(&self) -> u32 {
        self.add + self.mul + self.div + self.neg
    }

    /// Arithmetic instructions on a target with fused multiply-add: each `mul_add` is one.
    pub const fn fused(&self) -> u32 {
        self.arithmetic() - self.fma
    }
}
