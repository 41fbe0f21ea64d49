//! Helpers shared by the integration tests: `mod common; use common::Rng;` in a test file.

#![allow(
    dead_code,
    reason = "each test binary compiles its own copy of this module and uses only some of it"
)]

/// A tiny deterministic xorshift64* generator (Vigna), no dependencies: the state is the
/// tuple field, so `Rng(seed)` with a fixed nonzero seed gives a fixed sequence of draws.
#[derive(Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits (one xorshift step of the state, then the `*` multiplier).
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`: the top 53 bits of one [`next_u64`](Self::next_u64).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`: `lo + (hi - lo) * unit()`, one draw.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// `N` draws of [`uniform(lo, hi)`](Self::uniform), in index order.
    pub fn array<const N: usize>(&mut self, lo: f64, hi: f64) -> [f64; N] {
        std::array::from_fn(|_| self.uniform(lo, hi))
    }
}
