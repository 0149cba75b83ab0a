//! Static mode: one plan per trial and algorithm, cold start, on the fixed obstacles.

use crate::trial::TrialDraw;
use ipc_types::scenario::Scenario;
use ipc_types::{Disc, Point2};
use planner::optim::Budget;
use planner::path::{PathParams, segment_distance};
use planner::plan::{PlanError, Planner, PlannerConfig, World};

use super::config::{Contender, Mode};
use super::record::{FigureData, TrialOutput, TrialRecord};

/// What a trial of either mode needs besides the trial index.
#[derive(Debug, Clone, Copy)]
pub struct TrialSetup<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Which optimizer.
    pub contender: Contender,
    /// Budget of every planning call.
    pub budget: Budget,
    /// Population size N.
    pub agents: usize,
    /// Keep the path and convergence curve for the figures.
    pub keep_figure: bool,
}

/// The planner configuration of `contender` with `clearance` (the dynamic mode adds its
/// profile's half, [`PlannerConfig::with_profile`]).
pub(super) fn planner_config(
    setup: &TrialSetup<'_>,
    clearance: f64,
    warm_start: bool,
) -> PlannerConfig {
    PlannerConfig {
        algorithm: setup.contender.algorithm(),
        variant: setup.contender.variant(),
        agents: setup.agents,
        path: PathParams {
            clearance,
            ..PathParams::default()
        },
        bounds: [setup.scenario.lb, setup.scenario.ub],
        warm_start,
        ..PlannerConfig::default()
    }
}

/// How many of `discs` (inflated by `clearance`) the polyline `points` enters.
pub fn obstacles_entered(points: &[Point2], discs: &[Disc], clearance: f64) -> u64 {
    let entered = |d: &&Disc| {
        let d = d.inflated(clearance);
        points
            .windows(2)
            .any(|w| segment_distance(w[0], w[1], d.centre()) < d.r)
    };
    discs.iter().filter(entered).count() as u64
}

/// Trial `k` of static mode: start and goal by SPEC §1's draw (with `clearance`), seed k.
pub fn run_static(
    setup: &TrialSetup<'_>,
    k: usize,
    clearance: f64,
) -> Result<TrialOutput, PlanError> {
    let scn = setup.scenario;
    let (start, goal) = scn.trial_endpoints(k as u64, clearance);
    let mut planner = Planner::new(planner_config(setup, clearance, false), k as u64)?;
    let world = World {
        start,
        goal,
        obstacles: &scn.obstacles,
    };
    let plan = planner.plan(&world, setup.budget)?;
    let e = plan.eval;
    let record = TrialRecord {
        mode: Mode::Static,
        contender: setup.contender,
        trial: k,
        seed: k as u64,
        start,
        goal,
        length: e.length,
        duration: e.duration,
        cost: e.cost,
        feasible: e.feasible,
        collision_free: e.collision_free,
        min_clearance: e.min_clearance,
        collisions: obstacles_entered(&plan.waypoints, &scn.obstacles, clearance),
        reached: None,
        goal_distance: None,
        goal_covered_s: None,
        goal_blocked_s: None,
        driven_ok: None,
        driven_standoff: None,
        driven_evade: None,
        replans: 1,
        evals: plan.evals,
        iterations: plan.iterations as u64,
        elapsed_ms: plan.elapsed.as_secs_f64() * 1e3,
        exact_length: plan.exact_length,
        gap: plan.exact_length.map(|x| e.length / x - 1.0),
        contacts: Vec::new(),
    };
    let figure = setup.keep_figure.then(|| FigureData {
        convergence: plan
            .convergence
            .iter()
            .map(|c| (c.evals as f64, c.best))
            .collect(),
        path: plan.waypoints,
        obstacles: scn.obstacles.clone(),
        end_time_s: 0.0,
    });
    Ok(TrialOutput { record, figure })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obstacles_entered_counts_discs_the_polyline_crosses() {
        let discs = [Disc::new(5.0, 0.0, 1.0), Disc::new(5.0, 3.0, 1.0)];
        let line = [Point2::new(0.0, 0.0), Point2::new(10.0, 0.0)];
        assert_eq!(obstacles_entered(&line, &discs, 0.0), 1);
        // Inflated by 2.5 the second disc (centre 3 m off the line, radius 3.5) is entered too.
        assert_eq!(obstacles_entered(&line, &discs, 2.5), 2);
        let above = [Point2::new(0.0, 1.5), Point2::new(10.0, 1.5)];
        assert_eq!(obstacles_entered(&above, &discs, 0.0), 0);
    }
}
