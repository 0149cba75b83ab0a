//! The pure planner: one call plans one path on a world snapshot, warm-starting from the
//! previous call.
//!
//! Two variants of every algorithm (the daemon and `plan` use the hybrid HHO-AVOA):
//! - [`Variant::Paper`]: the optimizer exactly as published, uniform random initial population
//!   (or, with warm start, the previous population). The Monte Carlo study compares these.
//! - [`Variant::Refined`]: the same optimizer plus what a real-time planner needs, each a named,
//!   switchable option of [`RefinedOptions`]: agents seeded from the exact shortest path's routes
//!   fitted to handling points ([`seeds`]), the straight line, the previous best, a small safety
//!   margin, and a race of local polishes at the end of the budget ([`polish`]).
//!
//! One call, in order: the path problems (reported, and optimised with the safety margin), the
//! exact length, the seeds, the swarm ([`crate::optim::minimize_within`]), the polish race,
//! the warm-start rule. The call starts one [`Clock`]; the seeding, the swarm and the polish
//! each spend an [`Allowance`] of it, so one rule decides when each phase stops. The planner
//! holds the optimizer, the exact solver, the RNG and the last population; it never logs and
//! never touches IPC.

mod config;
mod polish;
mod seeds;

use std::time::Duration;

use ipc_types::{Disc, Point2};
use rand::SeedableRng;

pub use config::{PlannerConfig, RefinedOptions, Variant};
pub use seeds::ALTERNATIVES_MAX_OBSTACLES;

use crate::exact::ExactSolver;
use crate::optim::cma::CmaScratch;
use crate::optim::{
    Allowance, Budget, Clock, ConvergencePoint, Init, Optimizer, Rng, build, minimize_within,
};
use crate::path::{PathError, PathEval, PathProblem, SmoothCost};

/// What one planning call sees.
#[derive(Debug, Clone, Copy)]
pub struct World<'a> {
    /// Where the path starts (the robot's position).
    pub start: Point2,
    /// Where it ends.
    pub goal: Point2,
    /// The obstacles, not inflated (the planner adds the clearance).
    pub obstacles: &'a [Disc],
}

/// The result of one planning call.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The decision vector `[x1..xn, y1..yn]`.
    pub z: Vec<f64>,
    /// Its evaluation against the world (with the configured clearance, without the safety margin).
    pub eval: PathEval,
    /// The sampled path, start to goal.
    pub waypoints: Vec<Point2>,
    /// Length of the exact shortest path among the inflated obstacles, when it exists.
    pub exact_length: Option<f64>,
    /// Objective evaluations (swarm + refinement).
    pub evals: u64,
    /// Swarm iterations.
    pub iterations: usize,
    /// Wall time of the whole call.
    pub elapsed: Duration,
    /// `(elapsed_ms, evals, best_cost)` once per iteration, plus the refinement's end point.
    pub convergence: Vec<ConvergencePoint>,
}

/// Why a planning call could not run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The configuration is invalid.
    #[error("invalid planner configuration: {0}")]
    Config(String),
    /// The world cannot be turned into a path problem.
    #[error(transparent)]
    Path(#[from] PathError),
}

/// A stateful planner: optimizer, exact solver, RNG and the last population for warm start.
pub struct Planner {
    cfg: PlannerConfig,
    optimizer: Box<dyn Optimizer>,
    exact: ExactSolver,
    rng: Rng,
    scratch: CmaScratch,
    last_population: Option<Vec<Vec<f64>>>,
}

/// Polish evaluations of a plan whose budget counts iterations.
const ITERATION_BUDGET_POLISH_EVALS: u64 = 2_000;

impl Planner {
    /// A planner for `cfg`, drawing every random number from `seed`.
    pub fn new(cfg: PlannerConfig, seed: u64) -> Result<Self, PlanError> {
        cfg.validate()?;
        let dim = 2 * cfg.path.handles;
        Ok(Self {
            optimizer: build(cfg.algorithm),
            exact: ExactSolver::default(),
            rng: Rng::seed_from_u64(seed),
            scratch: CmaScratch::new(dim),
            last_population: None,
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PlannerConfig {
        &self.cfg
    }

    /// Forget the previous population (the next call starts cold).
    pub fn reset(&mut self) {
        self.last_population = None;
    }

    /// The exact shortest path's length on `world` with the obstacles inflated by the
    /// configured clearance (`None`: no path, or the start or goal is inside one).
    pub fn exact_length(&mut self, world: &World<'_>) -> Option<f64> {
        let inflated = self.inflated(world.obstacles);
        self.exact_length_among(world, &inflated)
    }

    /// `obstacles` grown by the configured clearance.
    fn inflated(&self, obstacles: &[Disc]) -> Vec<Disc> {
        obstacles
            .iter()
            .map(|d| d.inflated(self.cfg.path.clearance))
            .collect()
    }

    /// The exact shortest path's length from `world`'s start to its goal among `inflated`.
    fn exact_length_among(&mut self, world: &World<'_>, inflated: &[Disc]) -> Option<f64> {
        match self.exact.solve(world.start, world.goal, inflated) {
            Ok(Some(sp)) => Some(sp.length),
            Ok(None) | Err(_) => None,
        }
    }

    /// Plan one path on `world` within `budget`.
    pub fn plan(&mut self, world: &World<'_>, budget: Budget) -> Result<Plan, PlanError> {
        let clock = Clock::start();
        let call = Allowance::new(budget, clock);
        let refined = self.cfg.variant == Variant::Refined;
        let report = PathProblem::new(
            world.start,
            world.goal,
            world.obstacles,
            self.cfg.bounds,
            self.cfg.path,
        )?;
        let problem = if refined && self.cfg.refined.safety_margin > 0.0 {
            let mut p = self.cfg.path;
            p.clearance += self.cfg.refined.safety_margin;
            PathProblem::new(world.start, world.goal, world.obstacles, self.cfg.bounds, p)?
        } else {
            report.clone()
        };
        let inflated = self.inflated(world.obstacles);
        let exact_length = self.exact_length_among(world, &inflated);

        let previous = match (self.cfg.warm_start, self.last_population.take()) {
            (true, Some(p)) => p,
            _ => Vec::new(),
        };
        let previous_best = previous.first().cloned();
        let seeds = seeds::seeds(
            &self.cfg,
            &mut self.exact,
            previous,
            world,
            &problem,
            &inflated,
        );
        let init = if seeds.agents.is_empty() {
            Init::Uniform
        } else {
            Init::Population(&seeds.agents)
        };

        // The seeding spent part of a time budget; the swarm gets its share of the rest.
        let polishing = refined && self.cfg.refined.local_refine;
        let share = if polishing {
            self.cfg.refined.refine_share
        } else {
            0.0
        };
        let swarm = Allowance::new(call.left(0).scaled(1.0 - share), clock);
        let outcome = minimize_within(
            self.optimizer.as_mut(),
            &problem,
            init,
            self.cfg.agents,
            swarm,
            &mut self.rng,
        );

        let mut z = outcome.best_x.clone();
        let mut evals = outcome.evals;
        let mut convergence = outcome.convergence;
        if polishing {
            let mut starts = vec![z];
            if self.cfg.refined.polish_routes {
                starts.extend(seeds.routes);
            }
            let smooth = SmoothCost::new(
                &report,
                self.cfg.refined.polish_rho,
                self.cfg.refined.safety_margin,
            );
            let rest = match budget {
                Budget::Iterations(_) => Budget::Evaluations(ITERATION_BUDGET_POLISH_EVALS),
                _ => call.left(outcome.evals),
            };
            let race = polish::race(
                &report,
                &smooth,
                starts,
                Allowance::new(rest, clock),
                &mut self.scratch,
                &mut self.rng,
            );
            evals += race.evals;
            z = race.z;
            convergence.push(ConvergencePoint {
                elapsed_ms: clock.elapsed().as_secs_f64() * 1e3,
                evals,
                best: outcome.best_f.min(race.eval.cost),
            });
        }

        // Warm start never does worse: the previous best, judged on this world, stays if it
        // is cheaper and no less safe (the swarm optimises with the safety margin, so without
        // this the reported cost could rise by a hair between cycles on an unchanged world).
        // Cheaper, not merely collision-free: in a moving world an old detour that is clear
        // but long must not win over a shorter new path (measured: it stalls robots).
        if let Some(prev) = previous_best {
            let (old, new) = (report.evaluate(&prev), report.evaluate(&z));
            if old.cost < new.cost && (old.collision_free || !new.collision_free) {
                z = prev;
            }
        }

        if self.cfg.warm_start {
            let mut population = outcome.population;
            if let Some(first) = population.first_mut() {
                first.clone_from(&z);
            }
            self.last_population = Some(population);
        }

        let eval = report.evaluate(&z);
        let mut waypoints = Vec::with_capacity(self.cfg.path.samples);
        report.samples_into(&z, &mut waypoints);
        Ok(Plan {
            z,
            eval,
            waypoints,
            exact_length,
            evals,
            iterations: outcome.iterations,
            elapsed: clock.elapsed(),
            convergence,
        })
    }
}

impl std::fmt::Debug for Planner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Planner")
            .field("cfg", &self.cfg)
            .field("warm", &self.last_population.is_some())
            .finish()
    }
}

#[cfg(test)]
mod tests;
