//! A passive subscriber to every topic of one namespace: records what the system did, so
//! `launch`, `soak` and the end-to-end tests judge the system only by what it published.
//!
//! [`observe`] sleeps in an iceoryx2 WaitSet on the three topics' listeners plus a tick,
//! records every message (not just the newest), and calls the caller back on each tick with
//! the [`Record`] so far; the callback decides when to stop and may publish goals.

use std::ops::ControlFlow;
use std::time::Duration;

use anyhow::{Context, Result};
use hdrhistogram::Histogram;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{
    Goal, Message, MovingDisc, ObstacleSnapshot, PlannedPath, Point2, ROBOT_COLLIDING,
    ROBOT_REACHED, ROBOT_STOPPED_NO_PATH, ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE, RobotState,
    now_ns,
};
use node_runtime::transport::{Inbox, Topic, iceoryx_config, open_node};
use robot_sim::Contact;

/// All `ROBOT_STOPPED_*` bits.
pub const STOPPED_BITS: u32 = ROBOT_STOPPED_STALE | ROBOT_STOPPED_UNSAFE | ROBOT_STOPPED_NO_PATH;

/// One obstacle snapshot as seen by the observer.
#[derive(Debug, Clone, Copy)]
pub struct SnapshotSeen {
    /// Its sequence number.
    pub seq: u64,
    /// Publish stamp (CLOCK_MONOTONIC ns).
    pub stamp_ns: u64,
    /// When the observer received it.
    pub recv_ns: u64,
}

/// One path as seen by the observer.
#[derive(Debug, Clone, Copy)]
pub struct PathSeen {
    /// The path message itself.
    pub msg: PlannedPath,
    /// When the observer received it.
    pub recv_ns: u64,
}

impl PathSeen {
    /// Obstacle snapshot published → this path published (ns).
    pub fn latency_ns(&self) -> u64 {
        self.msg
            .header
            .stamp_ns
            .saturating_sub(self.msg.obstacles_stamp_ns)
    }
}

/// A robot state whose status word differs from the previous state's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StatusChange {
    /// The state's seq.
    pub seq: u64,
    /// The state's stamp (CLOCK_MONOTONIC ns).
    pub stamp_ns: u64,
    /// The new status word (`ROBOT_*` bits).
    pub status: u32,
}

impl StatusChange {
    /// True when a `ROBOT_STOPPED_*` bit is set.
    pub fn stopped(&self) -> bool {
        self.status & STOPPED_BITS != 0
    }

    /// True when following the path (neither stopped nor reached).
    pub fn following(&self) -> bool {
        self.status & (STOPPED_BITS | ROBOT_REACHED) == 0
    }
}

/// Everything observed so far.
#[derive(Debug)]
pub struct Record {
    /// Every snapshot, in arrival order.
    pub snapshots: Vec<SnapshotSeen>,
    /// Every path, in arrival order.
    pub paths: Vec<PathSeen>,
    /// Robot states received.
    pub states: u64,
    /// The first robot state.
    pub first_state: Option<RobotState>,
    /// The newest robot state.
    pub last_state: Option<RobotState>,
    /// Stamp of the first state that reported REACHED for the current goal.
    pub reached_stamp_ns: Option<u64>,
    /// Times the robot went from moving to a stopped state (stale, unsafe or no path).
    pub stop_events: u64,
    /// The first state, every state whose status differs from its predecessor's, and the
    /// first state of a restarted simulator (its seq went back).
    pub status_changes: Vec<StatusChange>,
    /// Stop events by cause: `[stale, unsafe, no path]` (a stop with several bits counts for
    /// each; "no path" includes the short wait for the first path to a new goal).
    pub stops_by_cause: [u64; 3],
    /// Publish → receive (ns) of obstacle snapshots. The hop histograms leave out messages
    /// published before observation started (history handed to a late subscriber).
    pub hop_obstacles: Histogram<u64>,
    /// Publish → receive (ns) of paths.
    pub hop_path: Histogram<u64>,
    /// Publish → receive (ns) of robot states.
    pub hop_state: Histogram<u64>,
    /// Messages that failed validation, per topic name.
    pub rejected: u64,
    /// Every ground-truth contact the simulator reported (a state whose collision count
    /// rose), explained against the newest snapshot and path the observer had then: the
    /// obstacle touched, both speeds, the depth, what the robot was doing, the path status.
    /// `t_s` counts from the first robot state.
    pub contacts: Vec<Contact>,
    /// The newest valid snapshot (explains contacts).
    pub last_snapshot: Option<ObstacleSnapshot>,
    /// The status of the newest valid path (explains contacts).
    pub last_path_status: Option<u32>,
    /// Robot disc radius the contact depths are computed with (m; robot-sim's default).
    pub robot_radius_m: f64,
    /// When observation started.
    pub start_ns: u64,
}

impl Record {
    fn new() -> Self {
        let hist =
            || Histogram::<u64>::new_with_bounds(1, 60_000_000_000, 3).expect("valid bounds");
        Record {
            snapshots: Vec::new(),
            paths: Vec::new(),
            states: 0,
            first_state: None,
            last_state: None,
            reached_stamp_ns: None,
            stop_events: 0,
            status_changes: Vec::new(),
            stops_by_cause: [0; 3],
            hop_obstacles: hist(),
            hop_path: hist(),
            hop_state: hist(),
            rejected: 0,
            contacts: Vec::new(),
            last_snapshot: None,
            last_path_status: None,
            robot_radius_m: robot_sim::SimParams::default().robot_radius,
            start_ns: now_ns(),
        }
    }

    /// True once the robot reported REACHED for its current goal.
    pub fn reached(&self) -> bool {
        self.last_state.is_some_and(|s| s.has(ROBOT_REACHED))
    }

    /// The first status change stamped at or after `t_ns` for which `pred` holds.
    pub fn change_after(
        &self,
        t_ns: u64,
        pred: impl Fn(&StatusChange) -> bool,
    ) -> Option<StatusChange> {
        self.status_changes
            .iter()
            .find(|c| c.stamp_ns >= t_ns && pred(c))
            .copied()
    }

    /// Distance from the robot (ground truth) to its goal (m).
    pub fn distance_to_goal(&self) -> Option<f64> {
        let s = self.last_state?;
        Some((s.goal_x - s.truth.x).hypot(s.goal_y - s.truth.y))
    }

    /// Seconds from the first robot state to the first REACHED state.
    pub fn time_to_goal_s(&self) -> Option<f64> {
        let first = self.first_state?.header.stamp_ns;
        Some(self.reached_stamp_ns?.saturating_sub(first) as f64 * 1e-9)
    }

    fn on_snapshot(&mut self, m: &ObstacleSnapshot, now: u64) {
        if m.validate(now).is_err() {
            self.rejected += 1;
            return;
        }
        if m.header.stamp_ns >= self.start_ns {
            let _ = self
                .hop_obstacles
                .record(now.saturating_sub(m.header.stamp_ns).max(1));
        }
        self.last_snapshot = Some(*m);
        self.snapshots.push(SnapshotSeen {
            seq: m.header.seq,
            stamp_ns: m.header.stamp_ns,
            recv_ns: now,
        });
    }

    fn on_path(&mut self, m: &PlannedPath, now: u64) {
        if m.validate(now).is_err() {
            self.rejected += 1;
            return;
        }
        if m.header.stamp_ns >= self.start_ns {
            let _ = self
                .hop_path
                .record(now.saturating_sub(m.header.stamp_ns).max(1));
        }
        self.last_path_status = Some(m.status);
        self.paths.push(PathSeen {
            msg: *m,
            recv_ns: now,
        });
    }

    fn on_state(&mut self, m: &RobotState, now: u64) {
        if m.validate(now).is_err() {
            self.rejected += 1;
            return;
        }
        if m.header.stamp_ns >= self.start_ns {
            let _ = self
                .hop_state
                .record(now.saturating_sub(m.header.stamp_ns).max(1));
        }
        self.states += 1;
        if self.first_state.is_none() {
            self.first_state = Some(*m);
        }
        let was = self.last_state;
        if was.is_none_or(|prev| prev.status != m.status || m.header.seq < prev.header.seq) {
            self.status_changes.push(StatusChange {
                seq: m.header.seq,
                stamp_ns: m.header.stamp_ns,
                status: m.status,
            });
        }
        if let Some(prev) = was {
            if prev.goal_seq != m.goal_seq {
                self.reached_stamp_ns = None;
            }
            if prev.status & STOPPED_BITS == 0 && m.status & STOPPED_BITS != 0 {
                self.stop_events += 1;
                let causes = [
                    ROBOT_STOPPED_STALE,
                    ROBOT_STOPPED_UNSAFE,
                    ROBOT_STOPPED_NO_PATH,
                ];
                for (n, bit) in self.stops_by_cause.iter_mut().zip(causes) {
                    *n += u64::from(m.status & bit != 0);
                }
            }
        }
        let restarted = was.is_some_and(|prev| m.header.seq < prev.header.seq);
        let prev_collisions = was.filter(|_| !restarted).map_or(0, |p| p.collisions);
        if m.collisions > prev_collisions || (m.has(ROBOT_COLLIDING) && was.is_none()) {
            self.on_contact(m);
        }
        if m.has(ROBOT_REACHED) && self.reached_stamp_ns.is_none() {
            self.reached_stamp_ns = Some(m.header.stamp_ns);
        }
        self.last_state = Some(*m);
    }
}

impl Record {
    fn on_contact(&mut self, m: &RobotState) {
        let first = self
            .first_state
            .map_or(m.header.stamp_ns, |s| s.header.stamp_ns);
        let t_s = m.header.stamp_ns.saturating_sub(first) as f64 * 1e-9;
        let obstacles: Vec<MovingDisc> = self
            .last_snapshot
            .as_ref()
            .map(|s| s.moving().collect())
            .unwrap_or_default();
        // The state that counted the contact has its COLLIDING bit set; explain it as such
        // even if the simulator already left the contact within the same state period.
        let mut state = *m;
        state.status |= ROBOT_COLLIDING;
        if let Some(c) = Contact::explain(
            t_s,
            &state,
            &obstacles,
            self.robot_radius_m,
            self.last_path_status,
        ) {
            self.contacts.push(c);
        }
    }
}

/// What the tick callback may do besides reading the record.
pub struct Control {
    goal: Option<Topic<Goal>>,
    goal_seq: u64,
}

impl Control {
    /// Publishes a new goal (a new trip); returns its sequence number (always >= 1: goal
    /// seq 0 is the scenario's own goal, which planner and simulator never take from a message).
    pub fn send_goal(&mut self, p: Point2) -> Result<u64> {
        let topic = self
            .goal
            .as_ref()
            .context("this observer does not publish goals")?;
        // Goal sequence numbers start at 1: 0 is the scenario's own goal.
        self.goal_seq += 1;
        let seq = self.goal_seq;
        topic
            .send(&Goal::new(ipc_types::Header::now(seq), p))
            .map_err(|e| anyhow::anyhow!("send goal: {e}"))?;
        Ok(seq)
    }

    fn refresh(&self) {
        if let Some(t) = &self.goal {
            let _ = t.refresh();
        }
    }
}

/// How observing ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The tick callback said stop.
    Done,
    /// SIGINT.
    Interrupted,
    /// SIGTERM.
    Terminated,
}

/// Where and how to observe.
#[derive(Debug, Clone)]
pub struct ObserverConfig {
    /// The namespace of the services.
    pub namespace: String,
    /// The iceoryx2 prefix (domain); `None` = environment or default.
    pub prefix: Option<String>,
    /// Tick period of the callback.
    pub tick: Duration,
    /// Also publish goals (`Control::send_goal`).
    pub publish_goals: bool,
}

/// Observes until `on_tick` breaks or a signal arrives.
pub fn observe(
    cfg: &ObserverConfig,
    mut on_tick: impl FnMut(&mut Record, &mut Control) -> ControlFlow<()>,
) -> Result<(Record, Ended)> {
    let config = iceoryx_config(cfg.prefix.as_deref()).context("iceoryx2 config")?;
    let node = open_node("observer", &config).context("open observer node")?;
    let ns = cfg.namespace.as_str();
    let obstacles = Inbox::<ObstacleSnapshot>::open(&node, ns).context("open obstacles")?;
    let paths = Inbox::<PlannedPath>::open(&node, ns).context("open path")?;
    let states = Inbox::<RobotState>::open(&node, ns).context("open robot_state")?;
    let mut control = Control {
        goal: if cfg.publish_goals {
            Some(Topic::<Goal>::open(&node, ns).context("open goal")?)
        } else {
            None
        },
        goal_seq: 0,
    };
    let waitset = WaitSetBuilder::new()
        .create::<ipc::Service>()
        .context("create waitset")?;
    let _g1 = waitset.attach_notification(obstacles.listener())?;
    let _g2 = waitset.attach_notification(paths.listener())?;
    let _g3 = waitset.attach_notification(states.listener())?;
    let tick = waitset.attach_interval(cfg.tick)?;
    let mut record = Record::new();
    // epoll_wait also fails with EINTR when the process is stopped and continued (Ctrl-Z,
    // then `fg`), which iceoryx2 reports as `Interrupt`: wait again. A real SIGINT/SIGTERM is
    // still pending then, and the next call returns TerminationRequest at once, before any
    // callback: that is reported as the interrupt it was.
    let mut interrupted = false;
    let result = loop {
        let result = waitset
            .wait_and_process(|id| {
                interrupted = false;
                // The clock is read per message, after it was received: read once before
                // the drain, a message published meanwhile would look stamped in the future.
                obstacles.drain(|m| record.on_snapshot(m, now_ns()));
                paths.drain(|m| record.on_path(m, now_ns()));
                states.drain(|m| record.on_state(m, now_ns()));
                if id.has_event_from(&tick) {
                    control.refresh();
                    if on_tick(&mut record, &mut control).is_break() {
                        return CallbackProgression::Stop;
                    }
                }
                CallbackProgression::Continue
            })
            .context("wait for messages")?;
        match result {
            WaitSetRunResult::Interrupt => interrupted = true,
            other => break other,
        }
    };
    let ended = match result {
        WaitSetRunResult::TerminationRequest if interrupted => Ended::Interrupted,
        WaitSetRunResult::TerminationRequest => Ended::Terminated,
        _ => Ended::Done,
    };
    Ok((record, ended))
}

/// Percentile `q` (0..100) of a histogram, in milliseconds.
pub fn ms(h: &Histogram<u64>, q: f64) -> f64 {
    if h.is_empty() {
        return f64::NAN;
    }
    h.value_at_quantile(q / 100.0) as f64 * 1e-6
}
