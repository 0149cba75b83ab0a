//! The two best vultures BV1, BV2: AVOA's memories, shared with the hybrid.

use rand::Rng as _;

use crate::optim::Rng;

/// The two best vultures, memories kept across iterations (phase "determining the best
/// vulture in any group").
#[derive(Debug, Clone, Default)]
pub(crate) struct BestVultures {
    pub(crate) bv1: Vec<f64>,
    pub(crate) f1: f64,
    pub(crate) bv2: Vec<f64>,
    pub(crate) f2: f64,
}

impl BestVultures {
    /// Zero vectors with cost inf, as MATLAB initialises them.
    pub(crate) fn reset(&mut self, d: usize) {
        *self = Self {
            bv1: vec![0.0; d],
            f1: f64::INFINITY,
            bv2: vec![0.0; d],
            f2: f64::INFINITY,
        };
    }

    /// MATLAB's two separate `if`s, the second one against the possibly updated BV1.
    pub(crate) fn offer(&mut self, x: &[f64], fx: f64) {
        if fx < self.f1 {
            self.f1 = fx;
            self.bv1.copy_from_slice(x);
        }
        if fx > self.f1 && fx < self.f2 {
            self.f2 = fx;
            self.bv2.copy_from_slice(x);
        }
    }

    /// `R` (eq 17): BV1 if `rand <= alpha` (cumulative roulette over `[alpha, betha]`).
    pub(crate) fn select(&self, alpha: f64, rng: &mut Rng) -> &[f64] {
        if rng.random::<f64>() <= alpha {
            &self.bv1
        } else {
            &self.bv2
        }
    }
}
