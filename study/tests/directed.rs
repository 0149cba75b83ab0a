//! An obstacle that keeps its heading, driven straight through the robot standing at its goal,
//! in the closed loop of the daemons' own pure cores (`study::closed_loop`) on a simulated
//! clock: the feed's snapshots (velocity estimate and speed bound), the planner daemon's
//! `Replanner` on an evaluation budget, the simulator's `Sim` with its safety layer. The
//! same situation as the e2e test `threats::an_obstacle_driven_at_the_robot…`, at speeds and
//! angles a process test could not afford to sweep, and deterministic.

use ipc_types::{Disc, Header, MovingDisc, ObstacleSnapshot, PATH_EVADE, Point2, Pose2};
use planner::optim::Budget;
use planner::path::PathParams;
use planner::plan::{Planner, PlannerConfig, Variant};
use planner::replan::{ReplanConfig, Replanner};
use robot_sim::{Motion, Sim, SimParams};
use study::closed_loop::{ClosedLoop, Field, LoopTiming};

const PERIOD_S: f64 = 0.2;
/// The feed's speed bound, the robot's own top speed (a faster walker raises it).
const BOUND: f64 = 0.5;
const DT: f64 = 0.02;
const GOAL: Point2 = Point2 { x: 2.0, y: 0.0 };

/// One disc walking a straight line at a constant velocity, under the feed's speed bound.
struct Walker {
    now: MovingDisc,
    bound: f64,
}

impl Field for Walker {
    fn step(&mut self) {
        let c = self.now.centre_at(PERIOD_S);
        self.now = MovingDisc::new(
            Disc::new(c.x, c.y, self.now.disc.r),
            self.now.vx,
            self.now.vy,
        );
    }
    fn snapshot(&self, header: Header) -> ObstacleSnapshot {
        let mut s = ObstacleSnapshot::from_slice(header, &[])
            .expect("empty snapshot")
            .with_motion(PERIOD_S, self.bound);
        s.set_moving(&[self.now]).expect("one obstacle");
        s
    }
    fn moving(&self) -> &[MovingDisc] {
        std::slice::from_ref(&self.now)
    }
}

/// What happened to the robot.
#[derive(Debug)]
struct Outcome {
    contacts: u64,
    min_clearance: f64,
    evaded: bool,
    back_at_goal: bool,
}

/// A disc of radius 0.5 starting 5 m from the goal, bearing `from_deg` from it, walking at
/// `speed` (m/s) through the goal and 5 m beyond; the robot stands at the goal from the
/// start.
fn run(speed: f64, from_deg: f64) -> Outcome {
    let a = from_deg.to_radians();
    let (ux, uy) = (a.cos(), a.sin());
    let walker = Walker {
        now: MovingDisc::new(
            Disc::new(GOAL.x + 5.0 * ux, GOAL.y + 5.0 * uy, 0.5),
            -speed * ux,
            -speed * uy,
        ),
        bound: BOUND.max(speed),
    };
    let cfg = PlannerConfig {
        variant: Variant::Refined,
        path: PathParams {
            clearance: 0.3,
            ..PathParams::default()
        },
        ..PlannerConfig::default()
    };
    let planner = Planner::new(cfg, 7).expect("planner");
    let replanner = Replanner::new(planner, Budget::Evaluations(10_000), GOAL, GOAL)
        .with_config(ReplanConfig::default());
    let sim_params = SimParams {
        max_path_age_ns: (3.0 * PERIOD_S * 1e9) as u64,
        ..SimParams::default()
    };
    let sim = Sim::new(sim_params, Pose2::new(GOAL.x, GOAL.y, 0.0), GOAL).expect("sim");
    let timing = LoopTiming {
        dt: DT,
        period_ticks: (PERIOD_S / DT).round() as u64,
        latency_ns: 50_000_000,
    };
    let mut run = ClosedLoop::new(walker, replanner, sim, timing);
    // The walk, then 5 s to come back.
    let ticks = ((10.0 / speed + 5.0) / DT) as u64;
    let mut evaded = false;
    for _ in 0..ticks {
        if let Some(c) = run.step() {
            evaded |= c.msg.status == PATH_EVADE;
        }
    }
    Outcome {
        contacts: run.sim().collisions().collisions(),
        min_clearance: run.sim().collisions().min_clearance(),
        evaded,
        back_at_goal: run.sim().motion() == Motion::Reached,
    }
}

/// Twelve directions 30° apart: every walk is evaded with no contact, the robot keeps at
/// least 10 cm more than touching (the clearance is 0.3 m, its radius 0.2 m), and it is
/// back at its goal when the walker has gone.
fn check_all_sides(speed: f64) {
    for k in 0..12 {
        let deg = 30.0 * k as f64;
        let o = run(speed, deg);
        let at = format!("{speed} m/s from {deg}°: {o:?}");
        assert!(o.evaded, "never evaded: {at}");
        assert_eq!(o.contacts, 0, "{at}");
        assert!(o.min_clearance >= 0.1, "{at}");
        assert!(o.back_at_goal, "{at}");
    }
}

#[test]
fn a_walker_at_a_quarter_of_a_metre_a_second_is_evaded_from_every_side() {
    check_all_sides(0.25);
}

#[test]
fn a_walker_at_four_tenths_of_a_metre_a_second_is_evaded_from_every_side() {
    check_all_sides(0.4);
}

#[test]
fn a_walker_as_fast_as_the_robot_is_evaded_from_every_side() {
    check_all_sides(0.5);
}

#[test]
fn a_walker_faster_than_the_robot_is_evaded_from_every_side_when_the_bound_says_so() {
    // 0.8 m/s against the robot's 0.5: it cannot be outrun along its track, only sidestepped.
    check_all_sides(0.8);
}
