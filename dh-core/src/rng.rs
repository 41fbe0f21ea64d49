//! A small deterministic random generator (xorshift64*, Vigna 2016) for reproducible inputs:
//! the restarts of the numeric IK, the benchmark configurations, the random draws of the
//! compiler's and the runtime's tests (one generator for all; `generated_kin::rng` re-exports it).
//!
//! Not for cryptography, and not a statistical workhorse: 64 bits of state, period `2^64 - 1`,
//! the same sequence on every machine and with or without `std` (integer steps and one exact
//! scaling to `f64`).

/// The seed used in place of zero (xorshift's fixed point: a zero state stays zero).
pub const DEFAULT_SEED: u64 = 0x9E37_79B9_7F4A_7C15;

/// The xorshift64* generator: state `x`, step `x ^= x >> 12; x ^= x << 25; x ^= x >> 27`,
/// output `x * 0x2545_F491_4F6C_DD1D`.
///
/// ```
/// use dh_core::rng::XorShift;
///
/// let mut a = XorShift::new(42);
/// let mut b = XorShift::new(42);
/// let q: [f64; 7] = a.uniform_array(-1.0, 1.0);
/// assert_eq!(q, b.uniform_array(-1.0, 1.0));
/// assert!(q.iter().all(|x| (-1.0..1.0).contains(x)));
/// // The first output of seed 1, fixed by the algorithm.
/// assert_eq!(XorShift::new(1).next_u64(), 0x47E4_CE4B_896C_DD1D);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct XorShift {
    state: u64,
}

impl XorShift {
    /// A generator started at `seed`; a zero seed is replaced by [`DEFAULT_SEED`].
    pub const fn new(seed: u64) -> XorShift {
        XorShift {
            state: if seed == 0 { DEFAULT_SEED } else { seed },
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`: the top 53 bits of one [`next_u64`](Self::next_u64), scaled
    /// exactly.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)` (for `lo < hi`): `lo + (hi - lo) * next_f64()`, one draw.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// `N` draws of [`uniform(lo, hi)`](Self::uniform), in index order.
    pub fn uniform_array<const N: usize>(&mut self, lo: f64, hi: f64) -> [f64; N] {
        core::array::from_fn(|_| self.uniform(lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of seeds 1 and [`DEFAULT_SEED`], computed independently (Python big
    /// integers, masked to 64 bits), so that a change of the step or the constant fails here.
    #[test]
    fn first_outputs_match_an_independent_computation() {
        let mut rng = XorShift::new(1);
        let first = [rng.next_u64(), rng.next_u64(), rng.next_u64()];
        assert_eq!(
            first,
            [
                0x47E4_CE4B_896C_DD1D,
                0xABCF_A6A8_E079_651D,
                0xB9D1_0D8F_EB73_1F57
            ]
        );
        let mut rng = XorShift::new(0);
        let first = [rng.next_u64(), rng.next_u64(), rng.next_u64()];
        assert_eq!(
            first,
            [
                0x0D83_B3E2_9A21_487A,
                0x54C4_4C79_F1FE_9D67,
                0xA845_F342_007A_0E78
            ]
        );
    }

    #[test]
    fn zero_seed_is_the_default_seed() {
        assert_eq!(XorShift::new(0), XorShift::new(DEFAULT_SEED));
        assert_ne!(XorShift::new(0).next_u64(), 0);
    }

    #[test]
    fn uniform_stays_in_its_interval() {
        let mut rng = XorShift::new(3);
        for _ in 0..10_000 {
            let u = rng.next_f64();
            assert!((0.0..1.0).contains(&u));
            let x = rng.uniform(-2.5, 0.5);
            assert!((-2.5..0.5).contains(&x));
        }
    }
}
