//! A small seeded xorshift for the unit tests: the same cases on every run.

/// Uniform numbers in [0, 1) from a fixed seed.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// The next number in [0, 1).
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A whole number below `n`.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() * n as f64) as usize
    }
}
