//! The simulator daemon: the only code of this crate that touches iceoryx2, the clock and
//! signals; every decision is [`Sim`]'s.
//!
//! One node `robot-sim`; inboxes `path`, `goal`, `obstacles`; topic `robot_state`. One
//! WaitSet with an `attach_interval(dt)` tick and the path inbox's listener. On a path
//! wake-up the path is taken at once; on every tick the goal and obstacle inboxes are
//! drained, the [`Sim`] steps `dt` and the state is published (the first one right after
//! "ready"). Every received message is validated and sequence-checked; a rejected one is
//! counted per topic and kind (WARN the first time, then DEBUG) and the last good one kept.
//! Returns `Ok` on SIGINT/SIGTERM.

use std::time::{Duration, Instant};

use anyhow::Context;
use iceoryx2::prelude::*;
use ipc_types::{
    Goal, Message, MessageError, MessageErrorKind, ObstacleSnapshot, PlannedPath, RobotState,
    SeqEvent, SeqTracker, now_ns,
};
use node_runtime::transport::{Inbox, Svc, Topic, iceoryx_config, open_node};
use tracing::{debug, info, trace, warn};

use robot_sim::{Motion, Sim, StopReason};

use crate::args::{Args, SimConfig};

/// DEBUG state lines at most this often.
const DEBUG_EVERY: Duration = Duration::from_secs(1);

/// Runs the simulator until SIGINT/SIGTERM. Errors: bad input (exit 2) or a start-up or
/// runtime failure (exit 1).
pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = SimConfig::from_args(&args)?;
    let sim = Sim::new(cfg.params, cfg.start, cfg.goal).context("build the simulator")?;
    let config = iceoryx_config(args.node.iox_prefix.as_deref()).context("iceoryx2 config")?;
    let node = open_node("robot-sim", &config).context("open the iceoryx2 node")?;
    let ns = cfg.namespace.as_str();
    let ports = Ports {
        paths: Inbox::open(&node, ns).context("open the path topic")?,
        goals: Inbox::open(&node, ns).context("open the goal topic")?,
        obstacles: Inbox::open(&node, ns).context("open the obstacles topic")?,
        states: Topic::open(&node, ns).context("open the robot_state topic")?,
    };
    let waitset = WaitSetBuilder::new()
        .create::<Svc>()
        .context("create the WaitSet")?;
    let tick = waitset
        .attach_interval(cfg.dt)
        .context("attach the sampling tick")?;
    let path_wake = waitset
        .attach_notification(ports.paths.listener())
        .context("attach the path listener")?;
    info!(
        scenario = %cfg.scenario.name,
        service = ports.states.service_name(),
        start = ?cfg.start,
        goal = ?cfg.goal,
        dt_ms = cfg.dt.as_secs_f64() * 1e3,
        max_path_age_ms = cfg.params.max_path_age_ns as f64 / 1e6,
        robot_radius = cfg.params.robot_radius,
        caution = ?cfg.params.safety.map(|s| s.caution),
        "ready"
    );
    info!("stopped: {}", StopReason::WaitingForPath.describe());
    let mut driver = Driver::new(sim, cfg.dt.as_secs_f64());
    driver.bounds = [cfg.scenario.lb, cfg.scenario.ub];
    driver.tick(&ports);
    node_runtime::transport::serve(&waitset, |id| {
        if id.has_event_from(&path_wake) {
            driver.take_path(&ports);
        }
        if id.has_event_from(&tick) {
            driver.tick(&ports);
        }
    })?;
    info!(published = driver.published, "stopping on signal");
    Ok(())
}

/// The simulator's ports (borrowed by the WaitSet callback, never mutated).
struct Ports {
    paths: Inbox<PlannedPath>,
    goals: Inbox<Goal>,
    obstacles: Inbox<ObstacleSnapshot>,
    states: Topic<RobotState>,
}

/// Topics whose messages are validated, as indices into [`Rejections`].
#[derive(Debug, Clone, Copy)]
enum Source {
    Path = 0,
    Goal = 1,
    Obstacles = 2,
}

impl Source {
    const fn name(self) -> &'static str {
        match self {
            Self::Path => "path",
            Self::Goal => "goal",
            Self::Obstacles => "obstacles",
        }
    }
}

/// Rejected messages per source and kind.
#[derive(Debug, Default)]
struct Rejections {
    counts: [[u64; MessageErrorKind::ALL.len()]; 3],
}

impl Rejections {
    /// Counts `e`; WARN on the first of its source and kind, DEBUG afterwards.
    fn record(&mut self, source: Source, e: &MessageError) {
        let kind = e.kind();
        let count = &mut self.counts[source as usize][kind as usize];
        *count += 1;
        if *count == 1 {
            warn!(
                topic = source.name(),
                kind = kind.name(),
                "rejected a message, keeping the last good one (further ones at DEBUG): {e}"
            );
        } else {
            debug!(
                topic = source.name(),
                kind = kind.name(),
                count = *count,
                "rejected: {e}"
            );
        }
    }
}

/// The simulator with its receive-side checks and log state.
struct Driver {
    sim: Sim,
    dt_s: f64,
    checks: Checks,
    /// The scenario's bounds: a goal outside is rejected.
    bounds: [f64; 2],
    published: u64,
    send_errors: u64,
    collisions: u32,
    last_debug: Option<Instant>,
}

impl Driver {
    fn new(sim: Sim, dt_s: f64) -> Self {
        Self {
            sim,
            dt_s,
            checks: Checks::default(),
            bounds: [f64::NEG_INFINITY, f64::INFINITY],
            published: 0,
            send_errors: 0,
            collisions: 0,
            last_debug: None,
        }
    }

    /// One sampling step: take new goal/obstacles/path, step, log transitions, publish.
    fn tick(&mut self, ports: &Ports) {
        self.take_goal(ports);
        self.take_obstacles(ports);
        self.take_path(ports);
        let now = now_ns();
        let before = self.sim.motion();
        let state = self.sim.step(now, self.dt_s);
        self.log_changes(before, &state, now);
        match ports.states.send(&state) {
            Ok(_) => self.published += 1,
            Err(e) => {
                self.send_errors += 1;
                if self.send_errors == 1 {
                    warn!("cannot publish the robot state (logged once, then at DEBUG): {e}");
                } else {
                    debug!(
                        errors = self.send_errors,
                        "cannot publish the robot state: {e}"
                    );
                }
            }
        }
        if self.last_debug.is_none_or(|t| t.elapsed() >= DEBUG_EVERY) {
            self.last_debug = Some(Instant::now());
            debug!(
                seq = state.header.seq,
                x = state.odom.x,
                y = state.odom.y,
                theta = state.odom.theta,
                v = state.v_mps,
                w = state.omega_radps,
                distance_m = state.distance_m,
                status = state.status,
                path_seq = state.path_seq,
                "state"
            );
        }
    }

    /// Each `take_*` validates against the clock read after the drain: a message published
    /// between an earlier reading and the drain would look stamped in the future.
    fn take_path(&mut self, ports: &Ports) {
        let checks = &mut self.checks;
        let Some(path) =
            (ports.paths.drain_latest()).and_then(|m| checks.admit(Source::Path, m, now_ns()))
        else {
            return;
        };
        if !self.sim.accept_path(&path) {
            let (seq, goal_seq) = (path.header.seq, path.goal_seq);
            debug!(seq, goal_seq, "ignored a path for an old goal");
        }
    }

    fn take_goal(&mut self, ports: &Ports) {
        let checks = &mut self.checks;
        let bounds = self.bounds;
        let Some(goal) = (ports.goals.drain_latest()).and_then(|m| checks.admit_goal(m, bounds))
        else {
            return;
        };
        let (goal_seq, x, y) = (goal.header.seq, goal.x, goal.y);
        if self.sim.set_goal(goal_seq, goal.point()) {
            info!(goal_seq, x, y, "new goal: new trip");
        } else {
            let current = self.sim.goal().1;
            debug!(goal_seq, current, "ignored a goal that is not newer");
        }
    }

    fn take_obstacles(&mut self, ports: &Ports) {
        let checks = &mut self.checks;
        if let Some(snapshot) = (ports.obstacles.drain_latest())
            .and_then(|m| checks.admit(Source::Obstacles, m, now_ns()))
        {
            self.sim.set_snapshot(&snapshot);
        }
    }

    /// INFO on reaching the goal and on stopping/resuming (with the reason); WARN per new
    /// collision episode.
    fn log_changes(&mut self, before: Motion, state: &RobotState, now: u64) {
        let after = self.sim.motion();
        if after != before {
            match after {
                Motion::Reached => {
                    let started = self.sim.trip_started_ns().unwrap_or(now);
                    info!(
                        goal_seq = state.goal_seq,
                        time_s = now.saturating_sub(started) as f64 / 1e9,
                        distance_m = state.distance_m,
                        collisions = state.collisions,
                        min_clearance_m = state.min_clearance_m,
                        "goal reached"
                    );
                }
                Motion::Following => info!(path_seq = state.path_seq, "following the path"),
                Motion::Stopped(reason) => {
                    let age_ms = self
                        .sim
                        .path()
                        .map(|p| now.saturating_sub(p.header.stamp_ns) as f64 / 1e6);
                    let reason_text = reason.describe();
                    match age_ms {
                        Some(age_ms) if reason != StopReason::WaitingForPath => {
                            let path_seq = state.path_seq;
                            info!(path_seq, age_ms, "stopped: {reason_text}");
                        }
                        _ => info!(goal_seq = state.goal_seq, "stopped: {reason_text}"),
                    }
                }
            }
        }
        if state.collisions > self.collisions {
            self.collisions = state.collisions;
            warn!(
                collisions = state.collisions,
                x = state.truth.x,
                y = state.truth.y,
                "collision (ground truth)"
            );
        }
    }
}

/// The receive-side checks: one sequence tracker per source, and the rejection counts.
#[derive(Debug, Default)]
struct Checks {
    trackers: [SeqTracker; 3],
    rejections: Rejections,
}

impl Checks {
    /// [`Checks::admit`] for a goal, which must also lie inside the scenario's bounds (a goal
    /// outside is rejected before its sequence counts: the last good goal stays).
    fn admit_goal(&mut self, goal: Goal, bounds: [f64; 2]) -> Option<Goal> {
        let now = now_ns();
        if let Err(e) = goal.validate_within(now, bounds) {
            self.rejections.record(Source::Goal, &e);
            return None;
        }
        self.admit(Source::Goal, goal, now)
    }

    /// Validates `msg` and checks its sequence; a rejection is recorded and gives `None`.
    fn admit<T: Message>(&mut self, source: Source, msg: T, now: u64) -> Option<T> {
        let tracker = &mut self.trackers[source as usize];
        match msg.validate(now).and_then(|()| tracker.check(msg.header())) {
            Ok(SeqEvent::Restarted) => {
                info!(
                    topic = source.name(),
                    seq = msg.header().seq,
                    "publisher restarted"
                );
                Some(msg)
            }
            Ok(event) => {
                trace!(
                    topic = source.name(),
                    seq = msg.header().seq,
                    ?event,
                    "received"
                );
                Some(msg)
            }
            Err(e) => {
                self.rejections.record(source, &e);
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use ipc_types::{Header, Point2};

    use super::*;

    fn goal(seq: u64, stamp_ns: u64, x: f64) -> Goal {
        Goal::new(Header { seq, stamp_ns }, Point2::new(x, 0.0))
    }

    #[test]
    fn a_goal_outside_the_bounds_is_rejected_before_its_seq_counts() {
        let mut sut = Checks::default();
        let bounds = [-10.0, 10.0];
        assert!(sut.admit_goal(goal(1, 10, 1e9), bounds).is_none());
        assert!(sut.admit_goal(goal(1, 10, 11.0), bounds).is_none());
        let counts = sut.rejections.counts[Source::Goal as usize];
        assert_eq!(counts[MessageErrorKind::OutOfRange as usize], 2);
        assert!(sut.admit_goal(goal(1, 10, 9.0), bounds).is_some());
    }

    #[test]
    fn checks_admit_good_messages_and_count_rejections_per_source_and_kind() {
        let mut sut = Checks::default();
        assert!(sut.admit(Source::Goal, goal(1, 10, 1.0), 100).is_some());
        assert!(sut.admit(Source::Goal, goal(1, 10, 1.0), 100).is_none()); // duplicate
        assert!(
            sut.admit(Source::Goal, goal(2, 20, f64::NAN), 100)
                .is_none()
        );
        assert!(sut.admit(Source::Goal, goal(3, 5, 1.0), 100).is_none()); // regression
        assert!(sut.admit(Source::Goal, goal(3, 30, 2.0), 100).is_some());
        let future = goal(4, 100 + 2 * ipc_types::FUTURE_TOLERANCE_NS, 1.0);
        assert!(sut.admit(Source::Goal, future, 100).is_none());
        let counts = sut.rejections.counts[Source::Goal as usize];
        for (kind, n) in [
            (MessageErrorKind::Duplicate, 1),
            (MessageErrorKind::NonFinite, 1),
            (MessageErrorKind::SeqRegression, 1),
            (MessageErrorKind::FutureStamp, 1),
        ] {
            assert_eq!(counts[kind as usize], n, "{kind:?}");
        }
        assert_eq!(counts.iter().sum::<u64>(), 4);
        // Another source has its own tracker: seq 1 again is fine there.
        let path = PlannedPath {
            header: Header {
                seq: 1,
                stamp_ns: 10,
            },
            ..PlannedPath::default()
        };
        assert!(sut.admit(Source::Path, path, 100).is_some());
    }
}
