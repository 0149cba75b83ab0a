//! The agents a planning call starts from: the previous best and population (warm start),
//! and for the refined variant the exact shortest path's routes fitted to the handling
//! points and the straight line.

use ipc_types::Disc;

use crate::exact::ExactSolver;
use crate::path::PathProblem;

use super::{PlannerConfig, Variant, World};

/// Above this many obstacles the refined variant seeds from the shortest route only: the
/// alternatives search grows quickly with the number of obstacles (about 75 us at 4 discs,
/// 11 ms at 64).
pub const ALTERNATIVES_MAX_OBSTACLES: usize = 16;

/// The seeded agents and, separately, the fit of each route of the first margin (the polish
/// race starts from them).
#[derive(Debug, Default)]
pub struct Seeds {
    /// Agents given to the optimizer before the uniform ones.
    pub agents: Vec<Vec<f64>>,
    /// One fitted route per homotopy class (the smallest margin whose fit is clear), for the
    /// polish.
    pub routes: Vec<Vec<f64>>,
}

/// Previous best first, then (refined) the fitted exact routes and the straight line, then
/// the rest of the `previous` population, at most `cfg.agents` in all.
pub fn seeds(
    cfg: &PlannerConfig,
    exact: &mut ExactSolver,
    previous: Vec<Vec<f64>>,
    world: &World<'_>,
    problem: &PathProblem,
    inflated: &[Disc],
) -> Seeds {
    let n = cfg.agents;
    let mut out = Seeds {
        agents: Vec::with_capacity(n),
        routes: Vec::new(),
    };
    let mut rest = previous.into_iter();
    if let Some(best) = rest.next() {
        out.agents.push(best);
    }
    if cfg.variant == Variant::Refined {
        let opts = &cfg.refined;
        if opts.seed_exact_routes {
            let k = if inflated.len() <= ALTERNATIVES_MAX_OBSTACLES {
                opts.routes
            } else {
                1
            };
            // Per route (by rank), the fit of the smallest margin that clears the obstacles
            // (with the safety margin), else the fit of the first margin: the polish race
            // starts from these, and a clear start keeps the race's answer clear.
            let mut per_rank: Vec<(Vec<f64>, bool)> = Vec::new();
            for &margin in &opts.route_margins {
                let grown: Vec<Disc> = inflated.iter().map(|d| d.inflated(margin)).collect();
                let routes = if k > 1 {
                    exact.alternatives(world.start, world.goal, &grown, k)
                } else {
                    exact
                        .solve(world.start, world.goal, &grown)
                        .map(|r| r.into_iter().collect())
                };
                for (rank, route) in routes.into_iter().flatten().enumerate() {
                    let fitted = problem.fit(&route.resample(problem.params().samples));
                    match per_rank.get_mut(rank) {
                        None => {
                            let clear = problem.evaluate(&fitted).collision_free;
                            per_rank.push((fitted.clone(), clear));
                        }
                        Some((best, false)) => {
                            if problem.evaluate(&fitted).collision_free {
                                *best = fitted.clone();
                                per_rank[rank].1 = true;
                            }
                        }
                        Some(_) => {}
                    }
                    if out.agents.len() < n {
                        out.agents.push(fitted);
                    }
                }
            }
            out.routes = per_rank.into_iter().map(|(z, _)| z).collect();
        }
        if opts.seed_straight_line && out.agents.len() < n {
            out.agents.push(problem.straight_line());
        }
    }
    let room = n.saturating_sub(out.agents.len());
    out.agents.extend(rest.take(room));
    out
}
