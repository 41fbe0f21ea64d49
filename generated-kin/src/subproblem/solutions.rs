//! The fixed-capacity result of a subproblem.

/// Up to `N` solutions of a subproblem, in a fixed array, with the two flags of the set (see
/// the [module doc](super)): whether they are exact or least-squares candidates, and whether
/// an angle is free.
///
/// `T` is `f64` for one angle, `[f64; 2]` for a pair `[t1, t2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solutions<T, const N: usize> {
    values: [T; N],
    len: usize,
    exact: bool,
    degenerate: bool,
}

/// Up to two angles (SP3, SP4).
pub type Angles = Solutions<f64, 2>;
/// Up to two pairs `[t1, t2]` (SP2).
pub type AnglePairs = Solutions<[f64; 2], 2>;

impl<T: Copy, const N: usize> Solutions<T, N> {
    /// The same set with each value mapped by `f` (the flags kept).
    #[inline(always)]
    pub(crate) fn map<U: Copy>(&self, fill: U, f: impl Fn(T) -> U) -> Solutions<U, N> {
        let mut values = [fill; N];
        for (slot, &v) in values.iter_mut().zip(self.as_slice()) {
            *slot = f(v);
        }
        Solutions {
            values,
            len: self.len,
            exact: self.exact,
            degenerate: self.degenerate,
        }
    }

    /// No values: the result of an invalid input. `fill` pads the unused slots.
    pub(super) const fn invalid(fill: T) -> Self {
        Solutions {
            values: [fill; N],
            len: 0,
            exact: false,
            degenerate: false,
        }
    }

    /// The given values (at most `N` are kept; the callers pass at most `N`).
    pub(super) fn from_values(values: &[T], fill: T, exact: bool, degenerate: bool) -> Self {
        let mut out = Self::invalid(fill);
        for (slot, &v) in out.values.iter_mut().zip(values) {
            *slot = v;
            out.len += 1;
        }
        out.exact = exact;
        out.degenerate = degenerate;
        out
    }

    /// The values, exact solutions or least-squares candidates, in the documented order.
    pub fn as_slice(&self) -> &[T] {
        self.values.get(..self.len).unwrap_or(&[])
    }

    /// The first value, if any.
    pub fn first(&self) -> Option<T> {
        self.as_slice().first().copied()
    }

    /// How many values there are (0 only for an invalid input).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True only for an invalid input (a non-finite entry or a zero axis).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Every value satisfies the equation within the tolerance.
    pub fn is_exact(&self) -> bool {
        self.exact
    }

    /// The values are least-squares candidates (the equation has no solution within the
    /// tolerance); false for an empty result.
    pub fn is_least_squares(&self) -> bool {
        !self.exact && self.len > 0
    }

    /// An angle is free: the residual does not depend on it (within the tolerance); each
    /// function's doc says which.
    pub fn is_degenerate(&self) -> bool {
        self.degenerate
    }

    /// The values, by value.
    pub fn iter(&self) -> impl Iterator<Item = T> + '_ {
        self.as_slice().iter().copied()
    }
}

impl<'a, T: Copy, const N: usize> IntoIterator for &'a Solutions<T, N> {
    type Item = &'a T;
    type IntoIter = core::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}
