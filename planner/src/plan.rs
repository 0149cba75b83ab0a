//! The pure planner: one call plans one path on a world snapshot, warm-starting from the
//! previous call.
//!
//! Two variants of every algorithm (the daemon and `plan` use the hybrid HHO-AVOA):
//! - [`Variant::Paper`]: the optimizer exactly as published, uniform random initial population
//!   (or, with warm start, the previous population). The Monte Carlo study compares these.
//! - [`Variant::Refined`]: the same optimizer plus what a real-time planner needs, each a named,
//!   switchable option of [`RefinedOptions`]: agents seeded from the exact shortest path's routes
//!   (fitted to handling points), the straight line, the previous best, a small safety margin,
//!   and a local polish of the best agent at the end of the budget ((1+1)-CMA-ES on a smooth
//!   surrogate of the cost, see [`crate::path::SmoothCost`]).
//!
//! The planner holds the optimizer, the exact solver, the RNG and the last population; it never
//! logs and never touches IPC. Only time budgets read the clock (through the optimizer driver and
//! one `Instant` that splits the budget between the swarm and the local refinement).

use std::fmt;
use std::str::FromStr;
use std::time::{Duration, Instant};

use ipc_types::{Disc, Point2};
use rand::SeedableRng;

use crate::exact::ExactSolver;
use crate::optim::cma::{CmaScratch, polish};
use crate::optim::{
    Algorithm, Budget, ConvergencePoint, Init, Objective, Optimizer, Rng, build, minimize,
};
use crate::path::{PathError, PathEval, PathParams, PathProblem, SmoothCost};

/// Which flavour of the optimizer runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Variant {
    /// The optimizer exactly as its paper (and SPEC §4) describes it.
    Paper,
    /// The optimizer plus seeding from exact routes, local refinement and a safety margin.
    #[default]
    Refined,
}

impl Variant {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Refined => "refined",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Variant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(Variant::Paper),
            "refined" => Ok(Variant::Refined),
            other => Err(format!(
                "unknown variant '{other}' (expected paper or refined)"
            )),
        }
    }
}

/// The additions of the refined variant; each can be switched off.
#[derive(Debug, Clone, PartialEq)]
pub struct RefinedOptions {
    /// Seed agents with the exact shortest path (tangent graph) and its alternative routes,
    /// fitted to the handling points by least squares. Buys: the swarm starts in the right
    /// homotopy class next to the optimum instead of searching for it.
    pub seed_exact_routes: bool,
    /// How many alternative routes (distinct homotopy classes) to seed from.
    pub routes: usize,
    /// Extra inflations (m) of the obstacles for which each route is recomputed and fitted:
    /// a fitted spline cuts the corners of its route, so slightly inflated routes give
    /// collision-free seeds.
    pub route_margins: Vec<f64>,
    /// Seed one agent with the straight line (Yarpiz's first agent).
    pub seed_straight_line: bool,
    /// Polish the best agent at the end of the budget with (1+1)-CMA-ES on the smooth
    /// surrogate of the cost. Buys: the last percent of length, which the swarm (and any local
    /// search on the kinked cost itself) reaches slowly or never.
    pub local_refine: bool,
    /// Share of the budget left for the polish (0..1).
    pub refine_share: f64,
    /// Penalty weight of the smooth surrogate.
    pub polish_rho: f64,
    /// Also polish the fitted seed of each exact route (one per homotopy class) and keep the
    /// best. Buys: robustness when the swarm's best sits in a worse class than the optimum
    /// (seen in the Monte Carlo study: +8.4 % on one start/goal pair without it).
    pub polish_routes: bool,
    /// Extra margin (m) added to the obstacles while optimising (not when reporting), so that
    /// a spline that is feasible at its samples also clears the obstacles between samples.
    pub safety_margin: f64,
}

impl Default for RefinedOptions {
    fn default() -> Self {
        Self {
            seed_exact_routes: true,
            routes: 3,
            route_margins: vec![0.0, 0.05, 0.15],
            seed_straight_line: true,
            local_refine: true,
            refine_share: 0.3,
            polish_rho: 1e3,
            polish_routes: true,
            safety_margin: 0.005,
        }
    }
}

/// Everything that configures a [`Planner`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    /// The optimizer.
    pub algorithm: Algorithm,
    /// Paper or refined.
    pub variant: Variant,
    /// Population size N.
    pub agents: usize,
    /// Path model parameters (handles, samples, mu, clearance).
    pub path: PathParams,
    /// Bounds [lb, ub] of every handling-point coordinate (m).
    pub bounds: [f64; 2],
    /// Start each call from the previous call's final population (SPEC §4 warm start).
    pub warm_start: bool,
    /// The refined variant's additions (ignored by the paper variant).
    pub refined: RefinedOptions,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Hybrid,
            variant: Variant::Refined,
            agents: 100,
            path: PathParams::default(),
            bounds: [-10.0, 10.0],
            warm_start: true,
            refined: RefinedOptions::default(),
        }
    }
}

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

impl Planner {
    /// A planner for `cfg`, drawing every random number from `seed`.
    pub fn new(cfg: PlannerConfig, seed: u64) -> Result<Self, PlanError> {
        if cfg.agents < 4 {
            return Err(PlanError::Config(format!(
                "agents must be at least 4, got {}",
                cfg.agents
            )));
        }
        let r = &cfg.refined;
        if !(0.0..1.0).contains(&r.refine_share) {
            return Err(PlanError::Config(format!(
                "refine_share must be in [0, 1), got {}",
                r.refine_share
            )));
        }
        if !(r.safety_margin.is_finite() && r.safety_margin >= 0.0)
            || r.route_margins
                .iter()
                .any(|m| !(m.is_finite() && *m >= 0.0))
        {
            return Err(PlanError::Config(
                "margins must be finite and non-negative".into(),
            ));
        }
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
        let t0 = Instant::now();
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

        let previous_best = self
            .last_population
            .as_ref()
            .filter(|_| self.cfg.warm_start)
            .and_then(|p| p.first().cloned());
        let (seeds, route_seeds) = self.seeds(world, &problem, &inflated);
        let init = if seeds.is_empty() {
            Init::Uniform
        } else {
            Init::Population(&seeds)
        };

        let local = refined && self.cfg.refined.local_refine;
        let share = if local {
            self.cfg.refined.refine_share
        } else {
            0.0
        };
        // Time spent on seeding counts against a time budget.
        let swarm_budget = match budget {
            Budget::Time(d) => Budget::Time(d.saturating_sub(t0.elapsed()).mul_f64(1.0 - share)),
            other => split_budget(other, 1.0 - share),
        };
        let outcome = minimize(
            self.optimizer.as_mut(),
            &problem,
            init,
            self.cfg.agents,
            swarm_budget,
            &mut self.rng,
        );

        let mut z = outcome.best_x.clone();
        let fz = outcome.best_f;
        let mut evals = outcome.evals;
        let mut convergence = outcome.convergence;
        if local {
            let cap = refine_evals(budget, outcome.evals);
            let deadline = match budget {
                Budget::Time(d) => Some(d),
                _ => None,
            };
            let mut starts = vec![z.clone()];
            if self.cfg.refined.polish_routes {
                starts.extend(route_seeds);
            }
            let smooth = SmoothCost::new(
                &report,
                self.cfg.refined.polish_rho,
                self.cfg.refined.safety_margin,
            );
            // Race: every start gets an equal probe from half of the polish budget, then the
            // best one continues with the rest.
            let mut best = report.evaluate(&z);
            let total = starts.len() as u32;
            let probe_end = deadline.map(|d| {
                let now = t0.elapsed();
                now + d.saturating_sub(now) / 2
            });
            let mut left = cap;
            let probe_cap = cap / 2;
            for (i, mut zp) in starts.into_iter().enumerate() {
                let parts = total - i as u32;
                let slice_end = probe_end.map(|end| {
                    let now = t0.elapsed();
                    now + end.saturating_sub(now) / parts
                });
                let slice = probe_cap.saturating_sub(cap - left) / u64::from(parts);
                let used = self.polish_slice(&smooth, &mut zp, slice, slice_end, t0);
                evals += used;
                left = left.saturating_sub(used);
                let e = report.evaluate(&zp);
                if better(&e, &best) {
                    best = e;
                    z = zp;
                }
            }
            let mut zp = z.clone();
            evals += self.polish_slice(&smooth, &mut zp, left, deadline, t0);
            let polished = report.evaluate(&zp);
            if !better(&best, &polished) {
                best = polished;
                z = zp;
            }
            convergence.push(ConvergencePoint {
                elapsed_ms: t0.elapsed().as_secs_f64() * 1e3,
                evals,
                best: fz.min(best.cost),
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
            elapsed: t0.elapsed(),
            convergence,
        })
    }

    /// Polishes `z` on `smooth` with at most `cap` evaluations, until `end` (since `t0`) if
    /// given; `z` only moves to a better point of the surrogate. Returns the evaluations used.
    fn polish_slice(
        &mut self,
        smooth: &SmoothCost<'_>,
        z: &mut [f64],
        cap: u64,
        end: Option<Duration>,
        t0: Instant,
    ) -> u64 {
        let mut keep_going = || end.is_none_or(|end| t0.elapsed() < end);
        if cap == 0 || !keep_going() {
            return 0;
        }
        let mut fz = smooth.cost(z);
        polish(
            smooth,
            z,
            &mut fz,
            cap,
            &mut self.scratch,
            &mut self.rng,
            &mut keep_going,
        )
    }

    /// The agents given to the optimizer before the uniform ones: previous best first, then
    /// (refined) the fitted exact routes and the straight line, then the rest of the previous
    /// population; and (refined) the fit of each route of the first margin, for the polish.
    fn seeds(
        &mut self,
        world: &World<'_>,
        problem: &PathProblem,
        inflated: &[Disc],
    ) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = self.cfg.agents;
        let mut route_seeds = Vec::new();
        let previous = if self.cfg.warm_start {
            self.last_population.take().unwrap_or_default()
        } else {
            Vec::new()
        };
        let mut seeds: Vec<Vec<f64>> = Vec::with_capacity(n);
        let mut rest = previous.into_iter();
        if let Some(best) = rest.next() {
            seeds.push(best);
        }
        if self.cfg.variant == Variant::Refined {
            let opts = self.cfg.refined.clone();
            if opts.seed_exact_routes {
                // The alternatives search grows quickly with the number of obstacles (about
                // 75 us at 4 discs, 11 ms at 64): dense scenes seed from the shortest route only.
                let k = if inflated.len() <= ALTERNATIVES_MAX_OBSTACLES {
                    opts.routes
                } else {
                    1
                };
                for (m, &margin) in opts.route_margins.iter().enumerate() {
                    let grown: Vec<Disc> = inflated.iter().map(|d| d.inflated(margin)).collect();
                    let routes = if k > 1 {
                        self.exact.alternatives(world.start, world.goal, &grown, k)
                    } else {
                        self.exact
                            .solve(world.start, world.goal, &grown)
                            .map(|r| r.into_iter().collect())
                    };
                    if let Ok(routes) = routes {
                        for route in routes {
                            let fitted = problem.fit(&route.resample(problem.params().samples));
                            if m == 0 {
                                route_seeds.push(fitted.clone());
                            }
                            if seeds.len() < n {
                                seeds.push(fitted);
                            }
                        }
                    }
                }
            }
            if opts.seed_straight_line && seeds.len() < n {
                seeds.push(problem.straight_line());
            }
        }
        seeds.extend(rest.take(n.saturating_sub(seeds.len())));
        (seeds, route_seeds)
    }
}

/// Above this many obstacles the refined variant seeds from the shortest route only.
pub const ALTERNATIVES_MAX_OBSTACLES: usize = 16;

/// True when `a` is the better path: collision-free first, then lower cost.
fn better(a: &PathEval, b: &PathEval) -> bool {
    match (a.collision_free, b.collision_free) {
        (true, false) => true,
        (false, true) => false,
        _ => a.cost < b.cost,
    }
}

/// The swarm's part of `budget`.
fn split_budget(budget: Budget, share: f64) -> Budget {
    match budget {
        Budget::Iterations(t) => Budget::Iterations(t),
        Budget::Evaluations(e) => Budget::Evaluations(((e as f64) * share).round().max(1.0) as u64),
        Budget::Time(d) => Budget::Time(d.mul_f64(share)),
    }
}

/// How many evaluations the polish may spend after the swarm used `swarm_evals`; a time
/// budget instead stops the polish at the deadline.
fn refine_evals(budget: Budget, swarm_evals: u64) -> u64 {
    /// Fixed polish effort when the budget counts iterations.
    const ITERATION_BUDGET_POLISH_EVALS: u64 = 2_000;
    match budget {
        Budget::Iterations(_) => ITERATION_BUDGET_POLISH_EVALS,
        Budget::Evaluations(e) => e.saturating_sub(swarm_evals),
        Budget::Time(_) => u64::MAX,
    }
}

impl fmt::Debug for Planner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Planner")
            .field("cfg", &self.cfg)
            .field("warm", &self.last_population.is_some())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STATIC: [Disc; 4] = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    /// The exact shortest path of paper-static (SPEC §2).
    const EXACT: f64 = 7.968500928920221;

    fn world() -> World<'static> {
        World {
            start: Point2::new(0.0, 2.0),
            goal: Point2::new(6.0, 6.0),
            obstacles: &STATIC,
        }
    }

    fn planner(variant: Variant, seed: u64) -> Planner {
        let cfg = PlannerConfig {
            variant,
            warm_start: false,
            ..PlannerConfig::default()
        };
        Planner::new(cfg, seed).unwrap()
    }

    #[test]
    fn planner_refined_is_within_one_percent_of_exact() {
        let mut gaps: Vec<f64> = (0..5)
            .map(|seed| {
                let plan = planner(Variant::Refined, seed)
                    .plan(&world(), Budget::Evaluations(5_000))
                    .unwrap();
                assert!(plan.eval.collision_free, "seed {seed} not collision-free");
                assert!(plan.eval.length >= EXACT, "shorter than the exact optimum");
                plan.eval.length / EXACT - 1.0
            })
            .collect();
        gaps.sort_by(f64::total_cmp);
        assert!(gaps[2] < 0.01, "median gap {:.4}", gaps[2]);
    }

    #[test]
    fn planner_same_seed_same_plan_under_evaluation_budget() {
        let run = |seed| {
            planner(Variant::Refined, seed)
                .plan(&world(), Budget::Evaluations(3_000))
                .unwrap()
        };
        let (a, b, c) = (run(3), run(3), run(4));
        assert_eq!(a.z, b.z);
        assert_eq!(a.evals, b.evals);
        assert_ne!(a.z, c.z);
    }

    #[test]
    fn planner_warm_start_never_worsens_cost() {
        for variant in [Variant::Paper, Variant::Refined] {
            let cfg = PlannerConfig {
                variant,
                ..PlannerConfig::default()
            };
            let mut sut = Planner::new(cfg, 1).unwrap();
            let mut last = f64::INFINITY;
            for _ in 0..4 {
                let plan = sut.plan(&world(), Budget::Evaluations(1_500)).unwrap();
                assert!(
                    plan.eval.cost <= last + 1e-12,
                    "{variant}: {} > {last}",
                    plan.eval.cost
                );
                last = plan.eval.cost;
            }
        }
    }

    #[test]
    fn planner_refined_with_every_option_off_is_the_paper_variant() {
        let off = RefinedOptions {
            seed_exact_routes: false,
            seed_straight_line: false,
            local_refine: false,
            safety_margin: 0.0,
            ..RefinedOptions::default()
        };
        let mk = |variant, refined| {
            let cfg = PlannerConfig {
                variant,
                warm_start: false,
                refined,
                ..PlannerConfig::default()
            };
            Planner::new(cfg, 9)
                .unwrap()
                .plan(&world(), Budget::Iterations(20))
                .unwrap()
        };
        let paper = mk(Variant::Paper, RefinedOptions::default());
        let refined_off = mk(Variant::Refined, off);
        assert_eq!(paper.z, refined_off.z);
        assert_eq!(paper.evals, refined_off.evals);
    }

    #[test]
    fn planner_rejects_bad_configuration() {
        let bad = |cfg: PlannerConfig| Planner::new(cfg, 0).is_err();
        assert!(bad(PlannerConfig {
            agents: 3,
            ..PlannerConfig::default()
        }));
        let mut cfg = PlannerConfig::default();
        cfg.refined.refine_share = 1.0;
        assert!(bad(cfg));
        let mut cfg = PlannerConfig::default();
        cfg.refined.safety_margin = f64::NAN;
        assert!(bad(cfg));
    }

    #[test]
    fn planner_reports_exact_length_and_no_path() {
        let plan = planner(Variant::Paper, 0)
            .plan(&world(), Budget::Iterations(3))
            .unwrap();
        assert!((plan.exact_length.unwrap() - EXACT).abs() < 1e-9);
        // A goal walled in by a ring of overlapping discs has no exact path.
        let ring: Vec<Disc> = (0..12)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 12.0;
                Disc::new(5.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin(), 0.7)
            })
            .collect();
        let walled = World {
            start: Point2::new(0.0, 0.0),
            goal: Point2::new(5.0, 5.0),
            obstacles: &ring,
        };
        let plan = planner(Variant::Refined, 0)
            .plan(&walled, Budget::Iterations(3))
            .unwrap();
        assert_eq!(plan.exact_length, None);
        assert!(!plan.eval.collision_free);
    }
}
