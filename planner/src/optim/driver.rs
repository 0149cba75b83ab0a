//! The driver: places the population, spends an [`Allowance`] (the progress `tau`, the stop
//! rule), records the convergence curve, and hands back an [`Outcome`] ready for a warm start.
//!
//! Stop rule: BEFORE each iteration the driver asks the allowance and stops once it is used
//! (`t >= T`, `evals >= max_evals`, or the time is up). An iteration that has started always
//! finishes, so an evaluation or time budget may be overshot by at most one iteration (its
//! evaluations, or its duration); an iteration budget is met exactly. Optimizers whose `init`
//! evaluates (SCA) spend those evaluations before the first check.

use std::time::Duration;

use super::budget::{Allowance, Budget, Clock};
use super::{Objective, Optimizer, Rng, Swarm};

/// Which budget ended the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// `T` iterations done.
    Iterations,
    /// The evaluation budget is used.
    Evaluations,
    /// The time budget is used.
    Time,
}

/// Starting population.
#[derive(Debug, Clone, Copy)]
pub enum Init<'a> {
    /// Every coordinate uniform in its bounds.
    Uniform,
    /// These agents first (clamped to the bounds; a short row is completed uniformly, extra
    /// rows or coordinates are ignored), the rest uniform. For a warm start pass the previous
    /// [`Outcome::population`] (best as agent 0); costs and memories are re-evaluated.
    Population(&'a [Vec<f64>]),
}

/// Best-so-far after one iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergencePoint {
    /// Time since the clock started (the planning call's), in milliseconds.
    pub elapsed_ms: f64,
    /// Objective calls so far.
    pub evals: u64,
    /// Best in-bounds cost so far.
    pub best: f64,
}

/// Result of [`minimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Best in-bounds point evaluated (agent 0 if nothing was evaluated).
    pub best_x: Vec<f64>,
    /// Its cost (`+inf` if nothing was evaluated).
    pub best_f: f64,
    /// Objective calls.
    pub evals: u64,
    /// Iterations (`step` calls) done.
    pub iterations: usize,
    /// Wall-clock duration of the run.
    pub elapsed: Duration,
    /// One point per iteration (preallocated for up to 65 536 iterations; grows beyond,
    /// outside the step).
    pub convergence: Vec<ConvergencePoint>,
    /// Final population, clamped, with `best_x` as agent 0: ready for [`Init::Population`].
    pub population: Vec<Vec<f64>>,
    /// Which budget ended the run.
    pub stop: StopReason,
}

/// Run `opt` on `f` with `agents` agents until `budget` is used (on a clock of its own).
pub fn minimize(
    opt: &mut dyn Optimizer,
    f: &dyn Objective,
    init: Init,
    agents: usize,
    budget: Budget,
    rng: &mut Rng,
) -> Outcome {
    let allowance = Allowance::new(budget, Clock::start());
    minimize_observed(opt, f, init, agents, allowance, rng, &mut |_| {})
}

/// Run `opt` on `f` with `agents` agents until `allowance` is used: the planner's call, on
/// the planning call's clock.
pub fn minimize_within(
    opt: &mut dyn Optimizer,
    f: &dyn Objective,
    init: Init,
    agents: usize,
    allowance: Allowance,
    rng: &mut Rng,
) -> Outcome {
    minimize_observed(opt, f, init, agents, allowance, rng, &mut |_| {})
}

/// [`minimize_within`], calling `observe` with the swarm after every iteration.
pub fn minimize_observed(
    opt: &mut dyn Optimizer,
    f: &dyn Objective,
    init: Init,
    agents: usize,
    allowance: Allowance,
    rng: &mut Rng,
    observe: &mut dyn FnMut(&Swarm),
) -> Outcome {
    let clock = allowance.clock();
    let from = clock.elapsed();
    let mut s = Swarm::new(f, agents);
    place(&mut s, init, rng);
    opt.init(&mut s, f, rng);
    let mut convergence = Vec::with_capacity(match allowance.budget() {
        Budget::Iterations(t) => t.min(1 << 16),
        Budget::Evaluations(m) => (m / s.n as u64 + 2).min(1 << 16) as usize,
        Budget::Time(_) => 4096,
    });
    while let Some(tau) = allowance.progress(s.t, s.eval.evals()) {
        s.tau = tau;
        opt.step(&mut s, f, rng);
        s.t += 1;
        convergence.push(ConvergencePoint {
            elapsed_ms: clock.elapsed().as_secs_f64() * 1e3,
            evals: s.eval.evals(),
            best: s.eval.best_f(),
        });
        observe(&s);
    }
    let stop = match allowance.budget() {
        Budget::Iterations(_) => StopReason::Iterations,
        Budget::Evaluations(_) => StopReason::Evaluations,
        Budget::Time(_) => StopReason::Time,
    };
    s.clamp_all();
    if s.eval.has_best() {
        let best = s.eval.best_x().to_vec();
        s.row_mut(0).copy_from_slice(&best);
    }
    Outcome {
        best_x: s.row(0).to_vec(),
        best_f: s.eval.best_f(),
        evals: s.eval.evals(),
        iterations: s.t,
        elapsed: clock.elapsed().saturating_sub(from),
        convergence,
        population: s
            .x
            .chunks_exact(s.d.max(1))
            .take(s.n)
            .map(<[f64]>::to_vec)
            .collect(),
        stop,
    }
}

/// Fill the population: uniform draws for every agent, then the given agents on top.
fn place(s: &mut Swarm, init: Init, rng: &mut Rng) {
    let given: &[Vec<f64>] = match init {
        Init::Uniform => &[],
        Init::Population(p) => p,
    };
    for i in 0..s.n {
        s.place_uniform(i, rng);
        if let Some(agent) = given.get(i) {
            let n = agent.len().min(s.d);
            s.row_mut(i)[..n].copy_from_slice(&agent[..n]);
            s.clamp_agent(i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::{Algorithm, build, testfns::Sphere};
    use rand::SeedableRng;

    #[test]
    fn tau_is_t_over_t_max_or_evals_over_max() {
        let f = Sphere::new(3);
        let mut rng = Rng::seed_from_u64(3);
        let mut seen = Vec::new();
        let mut opt = build(Algorithm::Woa); // exactly N evaluations per iteration
        let mut obs = |s: &Swarm| seen.push((s.t, s.tau));
        minimize_observed(
            &mut *opt,
            &f,
            Init::Uniform,
            5,
            Allowance::new(Budget::Iterations(4), Clock::start()),
            &mut rng,
            &mut obs,
        );
        assert_eq!(seen, [(1, 0.0), (2, 0.25), (3, 0.5), (4, 0.75)]);
        let mut taus = Vec::new();
        let mut obs = |s: &Swarm| taus.push(s.tau);
        minimize_observed(
            &mut *opt,
            &f,
            Init::Uniform,
            5,
            Allowance::new(Budget::Evaluations(20), Clock::start()),
            &mut rng,
            &mut obs,
        );
        assert_eq!(taus, [0.0, 0.25, 0.5, 0.75]);
    }

    #[test]
    fn zero_budgets_stop_before_any_iteration() {
        let f = Sphere::new(2);
        let mut rng = Rng::seed_from_u64(0);
        let mut opt = build(Algorithm::Hho);
        for b in [
            Budget::Iterations(0),
            Budget::Evaluations(0),
            Budget::Time(Duration::ZERO),
        ] {
            let out = minimize(&mut *opt, &f, Init::Uniform, 4, b, &mut rng);
            assert_eq!(
                (out.iterations, out.evals, out.best_f),
                (0, 0, f64::INFINITY)
            );
            assert_eq!(out.population.len(), 4);
        }
    }

    #[test]
    fn given_agents_are_clamped_and_completed() {
        let f = Sphere::new(2);
        let mut rng = Rng::seed_from_u64(0);
        let given = vec![vec![500.0, f64::NAN], vec![1.0]];
        let mut s = Swarm::new(&f, 3);
        place(&mut s, Init::Population(&given), &mut rng);
        assert_eq!(s.row(0), [100.0, -100.0]);
        assert_eq!(s.row(1)[0], 1.0);
        assert!(s.x.iter().all(|v| (-100.0..=100.0).contains(v)));
    }
}
