//! Dynamic mode: one simulated closed loop per trial, reproducible from the trial index.
//!
//! The clock is simulated: step `i` is time `i·dt`, nothing reads the wall clock for a
//! decision (only `elapsed_ms` is measured, for the record). At every step, in this order:
//! the obstacles take their SPEC §6 step when a motion period has passed (`ObstacleField`
//! seeded with k); the planner (warm start on unless switched off, the mode's budget) replans from the robot's
//! ground-truth position to the goal when a replanning period has passed (at once: planning
//! takes no simulated time); the pure-pursuit follower gives a command along the latest path;
//! `reached` ends the trial; otherwise the DWMR moves by the exact arc for `dt` and the robot
//! disc is judged against the obstacles (entries into contact are collisions). A trial also
//! ends unreached at the time limit. Periods are whole numbers of steps (rounded).

use crate::trial::TrialDraw;
use ipc_types::{Point2, Pose2};
use obstacle_feed::{Dynamics, ObstacleField};
use planner::plan::{PlanError, World};
use robot_sim::{CollisionCounter, DiffDrive, Follower, FollowerParams};

use super::config::{DynamicParams, Mode};
use super::record::{FigureData, TrialOutput, TrialRecord};
use super::static_trial::{TrialSetup, planner};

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

/// Replanning period used when neither the flag nor the scenario gives one (s).
const FALLBACK_PERIOD_S: f64 = 0.2;

/// What is kept of a trial's first replan.
struct FirstPlan {
    cost: f64,
    exact_length: Option<f64>,
    convergence: Vec<(f64, f64)>,
}

/// Trial `k` of dynamic mode (see the module docs).
pub fn run_dynamic(
    setup: &TrialSetup<'_>,
    k: usize,
    params: &DynamicParams,
) -> Result<TrialOutput, DynamicError> {
    let scn = setup.scenario;
    let setup_err = |e: &dyn std::fmt::Display| DynamicError::Setup(e.to_string());
    let dynamics = scn.dynamics.map(|d| Dynamics {
        period_s: d.period_s,
        radius: d.radius,
        max_step: d.max_step,
    });
    let mut field =
        ObstacleField::new(&scn.obstacles, dynamics, k as u64).map_err(|e| setup_err(&e))?;
    let drive = DiffDrive::default();
    let mut follower =
        Follower::new(FollowerParams::default(), drive).map_err(|e| setup_err(&e))?;
    let mut judge = CollisionCounter::new(params.robot_radius).map_err(|e| setup_err(&e))?;
    let mut planner = planner(setup, params.clearance, params.warm_start, k as u64)?;

    let steps_of = |period: f64| ((period / params.dt).round() as u64).max(1);
    let motion_steps = steps_of(dynamics.map_or(FALLBACK_PERIOD_S, |d| d.period_s));
    let replan_steps = steps_of(
        params
            .replan_period_s
            .or(dynamics.map(|d| d.period_s))
            .unwrap_or(FALLBACK_PERIOD_S),
    );
    let max_steps = (params.time_limit_s / params.dt).ceil() as u64;

    let (start, goal) = scn.trial_endpoints(k as u64, params.clearance);
    let mut pose = Pose2::new(start.x, start.y, scn.start_heading);
    judge.update(pose, field.current());
    let mut trajectory = setup.keep_figure.then(|| vec![start]);
    let mut path: Vec<Point2> = Vec::new();
    let (mut driven, mut replans, mut evals, mut iterations) = (0.0, 0u64, 0u64, 0u64);
    let mut elapsed_ms = 0.0;
    let mut first: Option<FirstPlan> = None;
    let mut reached = false;
    let mut step = 0u64;
    while step < max_steps {
        if step > 0 && step.is_multiple_of(motion_steps) {
            field.step();
        }
        if step.is_multiple_of(replan_steps) {
            let world = World {
                start: pose.position(),
                goal,
                obstacles: field.current(),
            };
            let plan = planner.plan(&world, setup.budget)?;
            replans += 1;
            evals += plan.evals;
            iterations += plan.iterations as u64;
            elapsed_ms += plan.elapsed.as_secs_f64() * 1e3;
            if first.is_none() {
                let curve = if setup.keep_figure {
                    plan.convergence
                        .iter()
                        .map(|c| (c.evals as f64, c.best))
                        .collect()
                } else {
                    Vec::new()
                };
                first = Some(FirstPlan {
                    cost: plan.eval.cost,
                    exact_length: plan.exact_length,
                    convergence: curve,
                });
            }
            path = plan.waypoints;
        }
        let cmd = follower.command(pose, &path, params.dt);
        if cmd.reached {
            reached = true;
            break;
        }
        pose = drive.step(pose, cmd.v, cmd.w, params.dt);
        driven += cmd.v.abs() * params.dt;
        judge.update(pose, field.current());
        if let Some(t) = trajectory.as_mut() {
            t.push(pose.position());
        }
        step += 1;
    }
    let time = step as f64 * params.dt;
    let FirstPlan {
        cost,
        exact_length,
        convergence,
    } = first.unwrap_or(FirstPlan {
        cost: f64::INFINITY,
        exact_length: None,
        convergence: Vec::new(),
    });
    let collisions = judge.collisions();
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
        goal_distance: Some(pose.position().dist(goal)),
        replans,
        evals,
        iterations,
        elapsed_ms,
        exact_length,
        gap: exact_length.map(|x| driven / x - 1.0),
    };
    let figure = trajectory.map(|path| FigureData {
        path,
        convergence,
        obstacles: field.current().to_vec(),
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
