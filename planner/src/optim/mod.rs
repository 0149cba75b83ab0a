//! Optimizers behind one small trait, and the driver that runs them.
//!
//! Every optimizer is an [`Optimizer`]: `init` resets its memories, `step` performs ONE
//! iteration of the original MATLAB loop on a [`Swarm`] and cannot fail. The driver
//! [`minimize`] owns everything else: the budget ([`Budget`], spent as an [`Allowance`] on the
//! planning call's [`Clock`], the only code here that reads the time), the progress `tau`
//! that replaces every `t/T` of the papers, the convergence curve and the warm start
//! ([`Init::Population`]). The six algorithms are
//! [`Hho`], [`Avoa`], [`HhoAvoa`] (the hybrid), [`Woa`], [`Gwo`] and [`Sca`]; [`build`]
//! makes any of them with the paper's parameters, and [`local::refine`] polishes one point.
//!
//! ```
//! use planner::optim::{minimize, testfns::Sphere, Budget, Hho, HhoParams, Init, Rng};
//! use rand::SeedableRng;
//!
//! let mut hho = Hho::new(HhoParams::default())?;
//! let mut rng = Rng::seed_from_u64(1);
//! let out = minimize(&mut hho, &Sphere::new(5), Init::Uniform, 30, Budget::Iterations(100), &mut rng);
//! assert!(out.best_f < 1e-10);
//! assert_eq!(out.iterations, 100);
//! # Ok::<(), planner::optim::ParamError>(())
//! ```

#![allow(
    clippy::needless_range_loop,
    reason = "per-dimension loops mirror the `for j = 1:dim` of the original MATLAB codes"
)]

mod algorithm;
pub mod avoa;
mod budget;
pub mod cma;
#[cfg(test)]
mod conformance;
mod driver;
pub mod gwo;
pub mod hho;
pub mod hho_avoa;
pub mod levy;
pub mod local;
pub mod sca;
mod swarm;
pub mod testfns;
pub mod woa;

pub use algorithm::{Algorithm, ParamError, UnknownAlgorithm, build};
pub use avoa::{Avoa, AvoaParams};
pub use budget::{Allowance, Budget, Clock};
pub use driver::{
    ConvergencePoint, Init, Outcome, StopReason, minimize, minimize_observed, minimize_within,
};
pub use gwo::{Gwo, GwoParams};
pub use hho::{Hho, HhoParams};
pub use hho_avoa::{HhoAvoa, HhoAvoaParams};
pub use sca::{Sca, ScaParams};
pub use swarm::{Evaluator, Scratch, Swarm};
pub use woa::{Woa, WoaParams};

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

/// One population-based optimizer: the body of its paper's main loop, one iteration at a time.
///
/// Implementations never read the clock and never allocate in `step` (the buffers they
/// need are sized in `init` or live in the [`Swarm`]'s scratch).
pub trait Optimizer: Send {
    /// Short display name ("HHO", "HHO-AVOA", ...).
    fn name(&self) -> &'static str;
    /// Forget every memory (best vultures, rabbit, leaders, ...) and size them for `swarm`.
    /// Called once by the driver after the population is placed, before the first `step`.
    fn init(&mut self, swarm: &mut Swarm, f: &dyn Objective, rng: &mut Rng);
    /// One iteration at progress `swarm.tau` in [0, 1). Leaves every agent inside the bounds.
    fn step(&mut self, swarm: &mut Swarm, f: &dyn Objective, rng: &mut Rng);
}
