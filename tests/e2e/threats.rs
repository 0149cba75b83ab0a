//! Moving obstacles with the test as the obstacle feed: the real planner and simulator, and
//! snapshots the test scripts (every 200 ms, with velocities and the speed bound, as the feed
//! publishes them). The simulator judges contacts against these same snapshots.
//!
//! - an obstacle driven straight at the robot standing at its goal: the planner publishes an
//!   evasive path, the robot gets out of the way without contact and returns to its goal;
//! - an obstacle parked on the goal: the robot gets a standoff path, waits at its end, and
//!   finishes when the obstacle leaves;
//! - an obstacle appearing across the path of a moving robot: the planner answers that
//!   snapshot with an early path (phase EARLY) that does not cut the obstacle, then a final
//!   one, and the robot reaches its goal without being hit. (How fast the early path comes is measured by the soak, not asserted here.)

use std::cell::Cell;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use ipc_types::{
    Disc, Header, MovingDisc, ObstacleSnapshot, PATH_EVADE, PATH_OK, PATH_PHASE_EARLY,
    PATH_PHASE_FINAL, PATH_STANDOFF, PlannedPath, Point2, ROBOT_REACHED, ROBOT_WAITING,
};
use node_runtime::transport::{Topic, iceoryx_config, open_node};
use tools::observer::{ObserverConfig, Record, observe};
use tools::proc::{Proc, describe};
use tools::system::SystemConfig;

use crate::support::{TempDir, exclusive, isolated, scenario_text, start_daemon};

const PLANNER: usize = 1;
const SIM: usize = 2;
/// The feed period (s).
const PERIOD_S: f64 = 0.2;
/// The speed bound the scripted snapshots announce (m/s).
const BOUND_MPS: f64 = 0.5;
/// The simulator's robot radius (its default).
const ROBOT_R: f64 = 0.2;

/// What a scripted run left: the record, why it ended, each daemon's exit and output.
struct Run {
    record: Record,
    reason: String,
    exits: Vec<String>,
    outputs: Vec<Vec<String>>,
}

/// Starts the planner and the simulator on an empty dynamic field from `start` to `goal`, then
/// publishes `obstacles(t)` (t: seconds since the first snapshot) every period and calls
/// `script(t, record)` on every 50 ms tick until it breaks or `timeout`.
fn run(
    tag: &str,
    start: [f64; 2],
    goal: [f64; 2],
    timeout: Duration,
    mut obstacles: impl FnMut(f64, &Record) -> Vec<MovingDisc>,
    mut script: impl FnMut(f64, &Record) -> ControlFlow<String>,
) -> Run {
    let dir = TempDir::new(tag);
    let file = dir.write(
        "field.toml",
        &scenario_text(tag, start, goal, &[], Some(PERIOD_S)),
    );
    let mut cfg: SystemConfig = isolated("paper-dynamic.toml", tag);
    cfg.scenario = file;
    let _machine = exclusive();
    let mut procs: Vec<Proc> = [PLANNER, SIM]
        .into_iter()
        .map(|i| start_daemon(&cfg, i, "info"))
        .collect();
    let config = iceoryx_config(cfg.prefix.as_deref()).expect("config");
    let node = open_node("scripted-feed", &config).expect("node");
    let mut feed = Topic::<ObstacleSnapshot>::open(&node, &cfg.namespace).expect("topic");
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let started = Instant::now();
    let mut next_snapshot = 0.0;
    let mut reason = String::from("timeout");
    let (record, _) = observe(&obs, |rec, _| {
        if started.elapsed() > timeout {
            return ControlFlow::Break(());
        }
        let exited = procs
            .iter_mut()
            .find_map(|p| p.try_status().map(|_| p.name().to_owned()));
        if let Some(name) = exited {
            reason = format!("{name} exited early");
            return ControlFlow::Break(());
        }
        let t = started.elapsed().as_secs_f64();
        if t >= next_snapshot {
            next_snapshot += PERIOD_S;
            let discs = obstacles(t, rec);
            let header: Header = feed.next_header();
            let mut m = ObstacleSnapshot::from_slice(header, &[])
                .expect("empty")
                .with_motion(PERIOD_S, BOUND_MPS);
            m.set_moving(&discs).expect("fits");
            if let Err(e) = feed.send(&m) {
                reason = format!("send a snapshot: {e}");
                return ControlFlow::Break(());
            }
        }
        match script(t, rec) {
            ControlFlow::Continue(()) => ControlFlow::Continue(()),
            ControlFlow::Break(why) => {
                reason = why;
                ControlFlow::Break(())
            }
        }
    })
    .expect("observe");
    let exits = procs
        .iter_mut()
        .map(|p| describe(p.terminate(Duration::from_secs(5))))
        .collect();
    let outputs = procs.iter().map(Proc::output).collect();
    drop((feed, node));
    Run {
        record,
        reason,
        exits,
        outputs,
    }
}

/// An obstacle of radius `r` that moves from `from` at velocity `v` (m/s) from `t0` on.
fn moving(from: Point2, v: [f64; 2], r: f64, t0: f64, t: f64) -> MovingDisc {
    let dt = (t - t0).max(0.0);
    let (vx, vy) = if t >= t0 { (v[0], v[1]) } else { (0.0, 0.0) };
    MovingDisc::new(Disc::new(from.x + v[0] * dt, from.y + v[1] * dt, r), vx, vy)
}

fn common(run: &Run) {
    for (i, exit) in run.exits.iter().enumerate() {
        assert_eq!(exit, "exit 0", "daemon {i}: {:#?}", run.outputs[i]);
    }
    let s = run.record.last_state.expect("robot states");
    assert_eq!(
        s.collisions, 0,
        "contacts: {:?}\n{:#?}",
        run.record.contacts, run.outputs
    );
    assert!(run.record.contacts.is_empty());
    assert_eq!(run.record.rejected, 0);
}

fn reached(rec: &Record) -> bool {
    rec.last_state.is_some_and(|s| s.has(ROBOT_REACHED))
}

/// Smallest gap between the polyline of `p` and disc `d` (m; negative inside).
fn polyline_gap(p: &PlannedPath, d: &Disc) -> f64 {
    let c = d.centre();
    let points: Vec<Point2> = p.points().collect();
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (abx, aby) = (b.x - a.x, b.y - a.y);
            let len2 = abx * abx + aby * aby;
            let u = if len2 > 0.0 {
                (((c.x - a.x) * abx + (c.y - a.y) * aby) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Point2::new(a.x + u * abx, a.y + u * aby).dist(c) - d.r
        })
        .fold(f64::INFINITY, f64::min)
}

/// The speed of the obstacle driven at the robot (m/s).
const SPEED: f64 = 0.4;

#[test]
fn an_obstacle_driven_at_the_robot_standing_at_its_goal_is_evaded_without_contact() {
    // The robot reaches (2, 0); then a disc of radius 0.5 comes along the x axis at
    // 0.4 m/s, through the goal and on, and the robot must step aside, wait beside the track
    // and come back. (Every direction and speeds up to 0.8 m/s: study/tests/directed.rs.)
    let goal = Point2::new(2.0, 0.0);
    let launched: Cell<Option<f64>> = Cell::new(None);
    let mut evade_seen = false;
    let mut came_back = false;
    let run = run(
        "e2e_evade",
        [0.0, 0.0],
        [goal.x, goal.y],
        Duration::from_secs(75),
        |t, rec| {
            if launched.get().is_none() && reached(rec) {
                launched.set(Some(t));
            }
            match launched.get() {
                None => vec![],
                Some(t0) => vec![moving(
                    Point2::new(7.0, 0.0),
                    [-SPEED, 0.0],
                    0.5,
                    t0 + 0.5,
                    t,
                )],
            }
        },
        |t, rec| {
            let Some(t0) = launched.get() else {
                return ControlFlow::Continue(());
            };
            evade_seen |= rec.paths.iter().any(|p| p.msg.status == PATH_EVADE);
            // The disc has passed the goal by 2.5 m after (5 + 2.5) / SPEED s.
            if t > t0 + 0.5 + 7.5 / SPEED && reached(rec) {
                came_back = true;
                return ControlFlow::Break("back at the goal".into());
            }
            ControlFlow::Continue(())
        },
    );
    assert_eq!(run.reason, "back at the goal", "{:#?}", run.outputs);
    assert!(evade_seen, "no EVADE path");
    assert!(came_back);
    common(&run);
    let s = run.record.last_state.expect("a state");
    println!(
        "FIGURE evade: min clearance {:.3} m, {} paths ({} EVADE)",
        s.min_clearance_m,
        run.record.paths.len(),
        run.record
            .paths
            .iter()
            .filter(|p| p.msg.status == PATH_EVADE)
            .count()
    );
}

#[test]
fn an_obstacle_parked_on_the_goal_gives_a_standoff_wait_and_the_trip_finishes_when_it_leaves() {
    // A disc of radius 0.6 sits on the goal (4, 0) until the robot waits at its standoff
    // point, then drives off along +y at 0.3 m/s.
    let goal = Point2::new(4.0, 0.0);
    let left_at: Cell<Option<f64>> = Cell::new(None);
    let run = run(
        "e2e_parked",
        [0.0, 0.0],
        [goal.x, goal.y],
        Duration::from_secs(60),
        |t, rec| {
            let waiting = rec.last_state.is_some_and(|s| s.has(ROBOT_WAITING));
            if left_at.get().is_none() && waiting {
                left_at.set(Some(t + 1.0));
            }
            let t0 = left_at.get().unwrap_or(f64::INFINITY);
            vec![moving(goal, [0.0, 0.3], 0.6, t0, t)]
        },
        |_, rec| {
            if left_at.get().is_some() && reached(rec) {
                return ControlFlow::Break("reached".into());
            }
            ControlFlow::Continue(())
        },
    );
    assert_eq!(run.reason, "reached", "{:#?}", run.outputs);
    common(&run);
    let rec = &run.record;
    let standoff = rec
        .paths
        .iter()
        .find(|p| p.msg.status == PATH_STANDOFF)
        .expect("a STANDOFF path while the goal was covered");
    let end = standoff.msg.points().last().expect("points");
    assert!(
        end.dist(goal) >= 0.6 + ROBOT_R,
        "the standoff point {end:?} is inside the parked disc"
    );
    let ok_last = rec
        .paths
        .iter()
        .rev()
        .find(|p| p.msg.phase == PATH_PHASE_FINAL);
    assert!(
        ok_last.is_some_and(|p| p.msg.status == PATH_OK),
        "the trip did not end on an OK path"
    );
}

#[test]
fn a_snapshot_that_cuts_the_path_of_a_moving_robot_gets_an_early_safe_path() {
    // The robot drives from (0, 0) to (7, 0); once it is past x = 1 a still disc of radius
    // 0.6 appears at (3.5, 0), across its path.
    let blocker = Disc::new(3.5, 0.0, 0.6);
    let appeared_after: Cell<Option<u64>> = Cell::new(None);
    let run = run(
        "e2e_early",
        [0.0, 0.0],
        [7.0, 0.0],
        Duration::from_secs(60),
        |_, rec| {
            let past = rec.last_state.is_some_and(|s| s.truth.x > 1.0);
            if appeared_after.get().is_none() && past {
                appeared_after.set(Some(rec.snapshots.last().map_or(0, |s| s.seq)));
            }
            match appeared_after.get() {
                Some(_) => vec![MovingDisc::still(blocker)],
                None => vec![],
            }
        },
        |_, rec| {
            // Done once the early path and a final one on its snapshot are in and the robot
            // has reached its goal past the disc (the safety layer's reach stays below the
            // planner's clearance, so a path passing the disc at the clearance is not held).
            let Some(before) = appeared_after.get() else {
                return ControlFlow::Continue(());
            };
            let early = rec
                .paths
                .iter()
                .find(|p| p.msg.phase == PATH_PHASE_EARLY && p.msg.obstacles_seq > before);
            let answered = early.is_some_and(|e| {
                rec.paths.iter().any(|p| {
                    p.msg.phase == PATH_PHASE_FINAL
                        && p.msg.obstacles_seq == e.msg.obstacles_seq
                        && p.msg.header.seq > e.msg.header.seq
                })
            });
            if answered && reached(rec) {
                return ControlFlow::Break("answered, reached".into());
            }
            ControlFlow::Continue(())
        },
    );
    assert_eq!(run.reason, "answered, reached", "{:#?}", run.outputs);
    common(&run);
    let rec = &run.record;
    let before = appeared_after.get().expect("the disc appeared");
    let early = rec
        .paths
        .iter()
        .find(|p| p.msg.phase == PATH_PHASE_EARLY && p.msg.obstacles_seq > before)
        .expect("an early path after the disc appeared");
    assert!(
        ipc_types::path_is_followable(early.msg.status),
        "early path status {}",
        early.msg.status
    );
    let gap = polyline_gap(&early.msg, &blocker);
    assert!(
        gap >= ROBOT_R,
        "the early path passes {gap:.3} m from the disc"
    );
    let final_after = rec.paths.iter().any(|p| {
        p.msg.phase == PATH_PHASE_FINAL
            && p.msg.obstacles_seq == early.msg.obstacles_seq
            && p.msg.header.seq > early.msg.header.seq
    });
    assert!(final_after, "no final path on the early path's snapshot");
    println!(
        "FIGURE early path: snapshot -> early {:.2} ms, status {}, gap {gap:.3} m",
        early.latency_ns() as f64 * 1e-6,
        early.msg.status
    );
}
