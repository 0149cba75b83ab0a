//! Optimizers behind one small trait, and the driver that runs them.

/// The seeded random number generator every optimizer draws from.
pub type Rng = rand_chacha::ChaCha8Rng;

/// A box-bounded minimisation problem.
pub trait Objective {
    /// Number of decision variables.
    fn dim(&self) -> usize;
    /// Lower bound of decision variable `j`.
    fn lower(&self, j: usize) -> f64;
    /// Upper bound of decision variable `j`.
    fn upper(&self, j: usize) -> f64;
    /// Cost of `x` (`x.len() == dim()`); lower is better. Never NaN: invalid input gives
    /// `f64::INFINITY`.
    fn cost(&self, x: &[f64]) -> f64;
}
