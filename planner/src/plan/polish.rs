//! The refined variant's last phase: a race of (1+1)-CMA-ES polishes on the smooth surrogate
//! of the cost ([`crate::path::SmoothCost`]). Every start (the swarm's best, then the fitted
//! seed of each exact route) gets an equal probe from half of the polish allowance; the best
//! one continues with the rest. Each probe and the final polish spend an [`Allowance`] of
//! the planning call's clock, so the phase stops exactly where the call's budget ends.

use crate::optim::cma::{CmaScratch, polish};
use crate::optim::{Allowance, Budget, Objective, Rng};
use crate::path::{PathEval, PathProblem, SmoothCost};

/// The winner of the race and the evaluations spent.
#[derive(Debug)]
pub struct Polished {
    /// The best decision vector (by [`better`] on the reported problem).
    pub z: Vec<f64>,
    /// Its evaluation on the reported problem.
    pub eval: PathEval,
    /// Evaluations of the surrogate spent.
    pub evals: u64,
}

/// Races `starts` (the swarm's best first) within `allowance`.
pub fn race(
    report: &PathProblem,
    smooth: &SmoothCost<'_>,
    starts: Vec<Vec<f64>>,
    allowance: Allowance,
    scratch: &mut CmaScratch,
    rng: &mut Rng,
) -> Polished {
    let clock = allowance.clock();
    let mut starts = starts.into_iter();
    let mut z = starts.next().unwrap_or_default();
    let mut best = report.evaluate(&z);
    let others: Vec<Vec<f64>> = starts.collect();
    let total = 1 + others.len() as u32;
    let probe = Allowance::new(allowance.budget().divided(2), clock);
    let mut evals = 0;
    let first = std::iter::once(z.clone());
    for (i, mut zp) in first.chain(others).enumerate() {
        let parts = total - i as u32;
        let slice = Allowance::new(probe.left(evals).divided(parts), clock);
        evals += polish_from(smooth, &mut zp, &slice, scratch, rng);
        let e = report.evaluate(&zp);
        if better(&e, &best) {
            best = e;
            z = zp;
        }
    }
    let mut zp = z.clone();
    let rest = Allowance::new(allowance.left(evals), clock);
    evals += polish_from(smooth, &mut zp, &rest, scratch, rng);
    let polished = report.evaluate(&zp);
    if !better(&best, &polished) {
        best = polished;
        z = zp;
    }
    Polished {
        z,
        eval: best,
        evals,
    }
}

/// Polishes `z` on `smooth` within `allowance`; `z` only moves to a better point of the
/// surrogate. Returns the evaluations used.
fn polish_from(
    smooth: &SmoothCost<'_>,
    z: &mut [f64],
    allowance: &Allowance,
    scratch: &mut CmaScratch,
    rng: &mut Rng,
) -> u64 {
    if allowance.budget() == Budget::Evaluations(0) || allowance.exhausted(0) {
        return 0;
    }
    let mut fz = smooth.cost(z);
    polish(smooth, z, &mut fz, allowance, scratch, rng)
}

/// True when `a` is the better path: collision-free first, then lower cost.
pub fn better(a: &PathEval, b: &PathEval) -> bool {
    match (a.collision_free, b.collision_free) {
        (true, false) => true,
        (false, true) => false,
        _ => a.cost < b.cost,
    }
}
