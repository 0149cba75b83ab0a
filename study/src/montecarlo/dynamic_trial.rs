//! Dynamic mode: one simulated closed loop per trial, reproducible from the trial index.
//!
//! The trial runs the daemons' own pure cores in a [`ClosedLoop`]: the feed's obstacle
//! field (seeded with k), the planner daemon's [`Replanner`] (warm start, motion margin,
//! publish rules; the mode's evaluation budget, published `latency` after the snapshot) and
//! the simulator's [`Sim`] (follower, stop rules, collisions on the ground truth for a disc of
//! the robot's radius), on a simulated clock of `dt` ticks. Nothing reads the wall clock for a
//! decision (only `elapsed_ms` is measured, for the record). A trial ends when the simulator
//! reports the goal reached, or unreached at the time limit. Periods are whole ticks. Every
//! tick the goal is also checked against the ground truth: how long it lay within the
//! planner's clearance of an obstacle (covered: the planner stands off) and within the
//! robot's radius (blocked: no robot could stand there), so an unreached trial says whether
//! the goal could have been reached at all; and the distance driven is split by the status of
//! the path the robot followed (OK, standoff, evasion), so the length says where it went.

use ipc_types::{PATH_EVADE, PATH_OK, PATH_STANDOFF, Point2, Pose2};
use obstacle_feed::ObstacleField;
use planner::PlanError;
use planner::plan::Planner;
use planner::replan::Replanner;
use robot_sim::{Motion, SafetyParams, Sim, SimParams};

use super::config::{DynamicParams, Mode};
use super::record::{FigureData, TrialOutput, TrialRecord};
use super::static_trial::{TrialSetup, planner_config};
use crate::closed_loop::{ClosedLoop, LoopTiming};
use crate::trial::TrialDraw;

/// Why a dynamic trial could not run.
#[derive(Debug, thiserror::Error)]
pub enum DynamicError {
    /// The planner rejected its configuration or the world.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The robot model, follower, collision counter or obstacle field rejected a parameter.
    #[error("dynamic setup: {0}")]
    Setup(String),
}

/// Obstacle period used when the scenario gives none (s): the feed's heartbeat.
const FALLBACK_PERIOD_S: f64 = ipc_types::STATIC_PERIOD_S;

/// What is kept of a trial's first replan.
struct FirstPlan {
    cost: f64,
    exact_length: Option<f64>,
    convergence: Vec<(f64, f64)>,
}

/// Trial `k`'s closed loop, ready to step: the feed's field seeded with `k`, the replanner
/// (the contender's planner with the profile's half, seeded with `k`) and the simulator at the
/// trial's start, on `params`' clock. [`run_dynamic`] runs it; so does the trace example.
pub fn closed_loop(
    setup: &TrialSetup<'_>,
    k: usize,
    params: &DynamicParams,
) -> Result<(ClosedLoop, Point2, Point2), DynamicError> {
    let scn = setup.scenario;
    let setup_err = |e: &dyn std::fmt::Display| DynamicError::Setup(e.to_string());
    let dynamics = scn.dynamics;
    let field =
        ObstacleField::new(&scn.obstacles, dynamics, k as u64).map_err(|e| setup_err(&e))?;
    let period_s = params
        .replan_period_s
        .or(dynamics.map(|d| d.period_s))
        .unwrap_or(FALLBACK_PERIOD_S);
    let period_ticks = ((period_s / params.dt).round() as u64).max(1);
    let (start, goal) = scn.trial_endpoints(k as u64, params.clearance);
    let defaults = SimParams::default();
    let sim_params = SimParams {
        robot_radius: params.robot_radius,
        max_path_age_ns: (params.stale_periods * period_s * 1e9) as u64,
        safety: defaults.safety.map(|s| SafetyParams {
            caution: params.caution(),
            ..s
        }),
        ..defaults
    };
    let pose = Pose2::new(start.x, start.y, scn.start_heading);
    let sim = Sim::new(sim_params, pose, goal).map_err(|e| setup_err(&e))?;
    let cfg =
        planner_config(setup, params.clearance, params.warm_start).with_profile(params.profile);
    let replanner = Replanner::new(Planner::new(cfg, k as u64)?, setup.budget, start, goal)
        .with_config(params.replan_config());
    let timing = LoopTiming {
        dt: params.dt,
        period_ticks,
        latency_ns: (params.latency_s * 1e9) as u64,
    };
    Ok((ClosedLoop::new(field, replanner, sim, timing), start, goal))
}

/// Trial `k` of dynamic mode (see the module docs).
pub fn run_dynamic(
    setup: &TrialSetup<'_>,
    k: usize,
    params: &DynamicParams,
) -> Result<TrialOutput, DynamicError> {
    let (mut run, start, goal) = closed_loop(setup, k, params)?;
    let max_ticks = (params.time_limit_s / params.dt).ceil() as u64;
    let mut trajectory = setup.keep_figure.then(|| vec![start]);
    let (mut replans, mut evals, mut iterations) = (0u64, 0u64, 0u64);
    let mut elapsed_ms = 0.0;
    let mut first: Option<FirstPlan> = None;
    // Ticks that end with the goal within the clearance / the robot's radius of an obstacle.
    let (mut covered_ticks, mut blocked_ticks) = (0u64, 0u64);
    let goal_pose = Pose2::new(goal.x, goal.y, 0.0);
    // Distance driven along OK, STANDOFF and EVADE paths (m).
    let (mut driven_by, mut driven_before) = ([0.0f64; 3], 0.0);
    while run.ticks() < max_ticks && run.sim().motion() != Motion::Reached {
        if let Some(cycle) = run.step() {
            replans += 1;
            evals += cycle.msg.evals;
            iterations += cycle.msg.iterations;
            elapsed_ms += cycle.msg.planning_ns as f64 / 1e6;
            if first.is_none() {
                first = Some(FirstPlan {
                    cost: cycle.msg.cost,
                    exact_length: cycle.plan.as_ref().and_then(|p| p.exact_length),
                    convergence: match (&cycle.plan, setup.keep_figure) {
                        (Some(p), true) => p
                            .convergence
                            .iter()
                            .map(|c| (c.evals as f64, c.best))
                            .collect(),
                        _ => Vec::new(),
                    },
                });
            }
        }
        if let Some(t) = trajectory.as_mut() {
            t.push(run.sim().truth().position());
        }
        // The tick's distance, by the status of the path followed on it.
        let driven_now = run.sim().distance();
        let slot = match run.sim().path().map(|p| p.status) {
            Some(PATH_OK) => Some(0),
            Some(PATH_STANDOFF) => Some(1),
            Some(PATH_EVADE) => Some(2),
            _ => None,
        };
        if let Some(i) = slot {
            driven_by[i] += driven_now - driven_before;
        }
        driven_before = driven_now;
        let gap = robot_sim::clearance(goal_pose, run.field().current(), 0.0);
        covered_ticks += u64::from(gap < params.clearance);
        blocked_ticks += u64::from(gap < params.robot_radius);
    }
    let reached = run.sim().motion() == Motion::Reached;
    // The tick that reached the goal moved the robot there: it counts.
    let time = run.ticks() as f64 * params.dt;
    let FirstPlan {
        cost,
        exact_length,
        convergence,
    } = first.unwrap_or(FirstPlan {
        cost: f64::INFINITY,
        exact_length: None,
        convergence: Vec::new(),
    });
    let judge = run.sim().collisions();
    let collisions = judge.collisions();
    let driven = run.sim().distance();
    let end: Point2 = run.sim().truth().position();
    let record = TrialRecord {
        mode: Mode::Dynamic,
        contender: setup.contender,
        trial: k,
        seed: k as u64,
        start,
        goal,
        length: driven,
        duration: time,
        cost,
        feasible: reached && collisions == 0,
        collision_free: collisions == 0,
        min_clearance: judge.min_clearance(),
        collisions,
        reached: Some(reached),
        goal_distance: Some(end.dist(goal)),
        goal_covered_s: Some(covered_ticks as f64 * params.dt),
        goal_blocked_s: Some(blocked_ticks as f64 * params.dt),
        driven_ok: Some(driven_by[0]),
        driven_standoff: Some(driven_by[1]),
        driven_evade: Some(driven_by[2]),
        replans,
        evals,
        iterations,
        elapsed_ms,
        exact_length,
        gap: exact_length.map(|x| driven / x - 1.0),
        contacts: run.contacts().iter().map(|c| c.describe()).collect(),
    };
    let figure = trajectory.map(|path| FigureData {
        path,
        convergence,
        obstacles: run.field().current().to_vec(),
        end_time_s: time,
    });
    Ok(TrialOutput { record, figure })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::config::Contender;
    use ipc_types::scenario::Scenario;
    use planner::optim::Budget;

    const OPEN: &str = r#"
name = "open"
bounds = [-10.0, 10.0]
start = [0.0, 0.0]
goal = [6.0, 0.0]
start_heading = 0.0
start_jitter = 0.0
goal_jitter = 0.0
[dynamics]
period_s = 0.2
radius = 0.5
max_step = 0.1
[[obstacles]]
x = 3.0
y = 6.0
r = 1.0
"#;

    #[test]
    fn open_field_is_driven_nearly_straight_and_within_the_speed_limit() {
        let scn = Scenario::parse(OPEN, "open.toml").unwrap();
        let setup = TrialSetup {
            scenario: &scn,
            contender: Contender::Refined,
            budget: Budget::Evaluations(500),
            agents: 20,
            keep_figure: true,
        };
        let out = run_dynamic(&setup, 0, &DynamicParams::default()).unwrap();
        let r = out.record;
        assert_eq!(r.reached, Some(true));
        assert_eq!(r.collisions, 0);
        assert!(r.length >= 6.0 - 0.05 && r.length < 6.3, "{}", r.length);
        assert!(
            r.duration >= r.length / 0.5 && r.duration < 20.0,
            "{}",
            r.duration
        );
        assert!((r.exact_length.unwrap() - 6.0).abs() < 1e-9);
        assert!(r.replans >= (r.duration / 0.2).floor() as u64);
        let fig = out.figure.unwrap();
        assert!(fig.path.last().unwrap().dist(scn.goal) <= 0.05 + 1e-9);
        assert_eq!(fig.end_time_s, r.duration);
        // The obstacle wandered but stayed within 0.5 m of home.
        let o = fig.obstacles[0];
        assert!(o.centre().dist(scn.obstacles[0].centre()) <= 0.5 + 1e-12);
    }

    #[test]
    fn time_limit_stops_an_unreached_trial() {
        let scn = Scenario::parse(OPEN, "open.toml").unwrap();
        let setup = TrialSetup {
            scenario: &scn,
            contender: Contender::HYBRID,
            budget: Budget::Evaluations(100),
            agents: 10,
            keep_figure: false,
        };
        let params = DynamicParams {
            time_limit_s: 2.0,
            ..DynamicParams::default()
        };
        let r = run_dynamic(&setup, 1, &params).unwrap().record;
        assert_eq!(r.reached, Some(false));
        assert!(!r.feasible);
        assert!((r.duration - 2.0).abs() < 1e-9 && r.length <= 1.0 + 1e-9);
    }
}
