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
pub mod handles;
mod polish;
pub mod safe;
mod seeds;

use std::time::Duration;

use ipc_types::{Disc, Point2};
use rand::SeedableRng;

pub use config::{Handles, PlannerConfig, RefinedOptions, Variant};
pub use safe::Shortfall;
pub use seeds::ALTERNATIVES_MAX_OBSTACLES;

use crate::exact::ExactSolver;
use crate::optim::cma::CmaScratch;
use crate::optim::{
    Allowance, Budget, Clock, ConvergencePoint, Init, Optimizer, Rng, build, minimize_within,
};
use crate::path::{Motion, PathError, PathEval, PathParams, PathProblem, SmoothCost};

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
    /// Wall time of the whole call, from its clock's start ([`Planner::plan_within`]).
    pub elapsed: Duration,
    /// `(elapsed_ms, evals, best_cost)` once per iteration, plus the refinement's end point.
    pub convergence: Vec<ConvergencePoint>,
    /// Why the answer is not collision-free (`None` when it is).
    pub shortfall: Option<Shortfall>,
}

impl Plan {
    /// Handling points of the answer (`z.len() / 2`; 0 for a straight segment).
    pub fn handles(&self) -> usize {
        self.z.len() / 2
    }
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
    /// Handling points of the last call (the dimension of `last_population`).
    handles: usize,
}

/// Under a time budget the collision-free fallback may run this long past the call's
/// deadline, no longer ([`Shortfall::OutOfTime`]): a late path misses the snapshot it
/// answers.
const FALLBACK_GRACE: Duration = Duration::from_millis(1);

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
            handles: cfg.path.handles,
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

    /// How obstacles move for the next calls: the time-aware cost of
    /// [`crate::path::timed`] (`None`: a still world, the paper's cost).
    pub fn set_motion(&mut self, motion: Option<Motion>) {
        self.cfg.path.motion = motion;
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
        self.plan_within(world, Allowance::new(budget, Clock::start()))
    }

    /// Plan one path on `world` within `call`, a budget on a clock the caller may have
    /// started earlier (the replanner's cycle: its decision counts against a time budget).
    /// [`Plan::elapsed`] is measured from that clock's start.
    pub fn plan_within(&mut self, world: &World<'_>, call: Allowance) -> Result<Plan, PlanError> {
        let clock = call.clock();
        let budget = call.budget();
        let refined = self.cfg.variant == Variant::Refined;
        let inflated = self.inflated(world.obstacles);
        let exact_length = self.exact_length_among(world, &inflated);
        let handles = self.choose_handles(world, &inflated, exact_length)?;
        let params = PathParams {
            handles,
            ..self.cfg.path
        };
        self.adapt_to(handles, world, params)?;
        let report = PathProblem::new(
            world.start,
            world.goal,
            world.obstacles,
            self.cfg.bounds,
            params,
        )?;
        let problem = if refined && self.cfg.refined.safety_margin > 0.0 {
            let mut p = params;
            p.clearance += self.cfg.refined.safety_margin;
            PathProblem::new(world.start, world.goal, world.obstacles, self.cfg.bounds, p)?
        } else {
            report.clone()
        };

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

        // A long way round while the exact route is much shorter: the exact route fitted
        // with enough handling points, built now (before the polish spends the rest of a time
        // budget) and taken at the end when it costs less.
        let detour = match exact_length {
            Some(x)
                if refined
                    && self.cfg.refined.detour_check
                    && safe::is_detour(report.evaluate(&outcome.best_x).length, x) =>
            {
                // The short way first; else any fit, which may still beat the swarm's.
                [safe::detour_limit(x), f64::INFINITY]
                    .into_iter()
                    .find_map(|longest| self.construct(world, &inflated, params, longest))
            }
            _ => None,
        };

        let mut z = outcome.best_x.clone();
        let mut evals = outcome.evals;
        let mut convergence = outcome.convergence;
        if polishing {
            let mut starts = vec![z];
            if self.cfg.refined.polish_routes {
                starts.extend(seeds.routes.iter().cloned());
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
        if let Some(prev) = &previous_best {
            let (old, new) = (report.evaluate(prev), report.evaluate(&z));
            if old.cost < new.cost && (old.collision_free || !new.collision_free) {
                z.clone_from(prev);
            }
        }

        let mut eval = report.evaluate(&z);
        let mut answer: Option<PathProblem> = None;
        let mut out_of_time = false;
        if refined
            && self.cfg.refined.collision_free_fallback
            && !eval.collision_free
            && exact_length.is_some()
        {
            // The best-cost answer cuts an obstacle: the best collision-free candidate, then
            // one built from the exact route; under a time budget, until the deadline and
            // FALLBACK_GRACE past it (costing every candidate among 64 obstacles took 13-18
            // ms past a 50 ms budget).
            let grace = match call.left(evals) {
                Budget::Time(d) => Some(Allowance::new(Budget::Time(d + FALLBACK_GRACE), clock)),
                _ => None,
            };
            let mut more = || {
                let go = grace.is_none_or(|g| !g.exhausted(0));
                out_of_time |= !go;
                go
            };
            let candidates = std::iter::once(&outcome.best_x)
                .chain(previous_best.iter())
                .chain(seeds.agents.iter())
                .chain(seeds.routes.iter());
            let found = safe::best_free(&report, candidates, &mut more)
                .or_else(|| safe::best_free(&report, outcome.population.iter(), &mut more));
            if let Some((zf, ef)) = found {
                z = zf;
                eval = ef;
            } else if more()
                && let Some((p, zf, ef)) = self.construct(world, &inflated, params, f64::INFINITY)
            {
                z = zf;
                eval = ef;
                answer = Some(p);
            }
        }
        if let Some((p, zd, ed)) = detour
            && ed.cost < eval.cost
        {
            z = zd;
            eval = ed;
            answer = Some(p);
        }
        let answer = answer.unwrap_or(report);
        let shortfall = match (eval.collision_free, exact_length, refined) {
            (true, _, _) => None,
            (false, None, _) => Some(Shortfall::NoPath),
            (false, Some(_), false) => Some(Shortfall::PaperVariant),
            (false, Some(_), true) if out_of_time => Some(Shortfall::OutOfTime),
            (false, Some(_), true) => Some(Shortfall::NoFit),
        };
        let mut waypoints = Vec::with_capacity(self.cfg.path.samples);
        answer.samples_into(&z, &mut waypoints);

        if self.cfg.warm_start {
            let mut population = outcome.population;
            if let Some(first) = population.first_mut() {
                if z.len() == first.len() {
                    first.clone_from(&z);
                } else {
                    // The fallback answer has more handling points: its samples refitted.
                    let refit = problem.fit_samples(&waypoints);
                    *first = refit;
                }
            }
            self.last_population = Some(population);
        }

        Ok(Plan {
            z,
            eval,
            waypoints,
            exact_length,
            evals,
            iterations: outcome.iterations,
            elapsed: clock.elapsed(),
            convergence,
            shortfall,
        })
    }

    /// [`safe::construct`] on `world` from the call's handling points (`params.handles`) up,
    /// routes no longer than `longest`.
    fn construct(
        &mut self,
        world: &World<'_>,
        inflated: &[Disc],
        params: PathParams,
        longest: f64,
    ) -> Option<(PathProblem, Vec<f64>, PathEval)> {
        safe::construct(
            &mut self.exact,
            world,
            inflated,
            self.cfg.bounds,
            params,
            params.handles,
            longest,
        )
    }

    /// The handling points of this call: `path.handles`, or with `Handles::Auto` (refined)
    /// the choice of [`handles::Fitting::choose`] on the exact route grown by its margin.
    fn choose_handles(
        &mut self,
        world: &World<'_>,
        inflated: &[Disc],
        exact_length: Option<f64>,
    ) -> Result<usize, PlanError> {
        let base = self.cfg.path.handles;
        let Handles::Auto { max } = self.cfg.handles else {
            return Ok(base);
        };
        let (Variant::Refined, Some(exact)) = (self.cfg.variant, exact_length) else {
            return Ok(if self.cfg.variant == Variant::Refined {
                self.handles
            } else {
                base
            });
        };
        let mut routes = Vec::with_capacity(handles::ROUTE_MARGINS.len());
        for m in handles::ROUTE_MARGINS {
            let grown: Vec<Disc> = inflated.iter().map(|d| d.inflated(m)).collect();
            if let Ok(Some(route)) = self.exact.solve(world.start, world.goal, &grown) {
                routes.push(route.resample(self.cfg.path.samples));
            }
        }
        if routes.is_empty() {
            return Ok(self.handles);
        }
        let previous = self.last_population.is_some().then_some(self.handles);
        let fitting = handles::Fitting {
            routes: &routes,
            exact,
            start: world.start,
            goal: world.goal,
            obstacles: world.obstacles,
            bounds: self.cfg.bounds,
            params: self.cfg.path,
        };
        Ok(fitting.choose((base, max), previous))
    }

    /// Switches to `handles` handling points: the scratch and the warm-start population
    /// (each agent's curve refitted with the new count) follow.
    fn adapt_to(
        &mut self,
        handles: usize,
        world: &World<'_>,
        params: PathParams,
    ) -> Result<(), PlanError> {
        if handles == self.handles {
            return Ok(());
        }
        let old = PathParams {
            handles: self.handles,
            ..params
        };
        if let Some(population) = self.last_population.take() {
            let from = PathProblem::new(world.start, world.goal, &[], self.cfg.bounds, old)?;
            let to = PathProblem::new(world.start, world.goal, &[], self.cfg.bounds, params)?;
            let mut samples = Vec::with_capacity(params.samples);
            let refitted = population
                .iter()
                .map(|z| {
                    from.samples_into(z, &mut samples);
                    to.fit_samples(&samples)
                })
                .collect();
            self.last_population = Some(refitted);
        }
        self.scratch = CmaScratch::new(2 * handles);
        self.handles = handles;
        Ok(())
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
