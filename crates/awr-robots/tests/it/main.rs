//! Tests of the generated robot modules, one binary: generated == interpreted, snapshots and
//! freshness, control steps, and the counting allocator that proves evaluation allocates
//! nothing.

mod adversarial;
mod control;
mod generated;
mod no_alloc;
mod rover;
mod second_order;

/// The tests' one seeded generator (fastrand's wyrand, seeded per test: the same values on
/// every run and machine).
pub(crate) struct Rng(fastrand::Rng);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Rng(fastrand::Rng::with_seed(seed))
    }
    /// Uniform in `[lo, hi)`.
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.f64()
    }
    /// `n` values uniform in `[-s, s)`.
    pub(crate) fn vec(&mut self, n: usize, s: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(-s, s)).collect()
    }
}
