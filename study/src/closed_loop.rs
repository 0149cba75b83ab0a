//! The three daemons' pure cores wired as the daemons wire them over iceoryx2, on a simulated
//! clock: the obstacle feed's [`ObstacleField`], the planner daemon's [`Replanner`] and the
//! simulator's [`Sim`]. Nothing here plans, follows or judges by itself: every decision is
//! the daemons' own code, so what the dynamic study measures is what users run.
//!
//! One [`ClosedLoop::step`] is one simulator tick of `dt`, in this order:
//! 1. a path whose publication time has come is handed to the simulator (a plan is published
//!    `latency` after the snapshot it answers, the time the daemon spends planning; an early
//!    path 5 ms after it);
//! 2. at every obstacle period the field moves (SPEC §6) and its snapshot, stamped now, goes
//!    to the simulator (collisions are judged on it) and to the replanner, which plans at once
//!    from the robot state it last received, as the daemon does;
//! 3. the simulator steps `dt`, and its robot state goes to the replanner.
//!
//! Messages carry the simulated time as their stamps, so the receivers' stale and future
//! checks work on the simulated clock.
//!
//! The obstacles come from any [`Field`]: the feed's random walk in the study, a scripted
//! walker in the tests of situations the random walk rarely makes (an obstacle that keeps
//! its heading at the robot, `study/tests/directed.rs`).

use ipc_types::{Header, MovingDisc, ObstacleSnapshot, PlannedPath, ROBOT_COLLIDING, RobotState};
use obstacle_feed::ObstacleField;
use planner::Replanner;
use planner::plan::Plan;
use planner::replan::Attempt;
use robot_sim::{Contact, Sim};

/// Where the loop starts its clock (ns): any stamp ≥ 1 s keeps "0 = never" apart.
pub const START_NS: u64 = 1_000_000_000;
/// Time from a snapshot to an early path's publication (ns), fixed so the study does not
/// depend on the machine: an early plan takes well under it (the soak measures the daemon's).
const EARLY_LATENCY_NS: u64 = 5_000_000;

/// Where the obstacles of a closed loop come from: the ground truth, moved one period at a
/// time.
pub trait Field {
    /// Advances one period.
    fn step(&mut self);
    /// The snapshot of the obstacles now, under `header`, as the feed would publish it.
    fn snapshot(&self, header: Header) -> ObstacleSnapshot;
    /// The obstacles now (the ground truth contacts are explained on).
    fn moving(&self) -> &[MovingDisc];
}

impl Field for ObstacleField {
    fn step(&mut self) {
        ObstacleField::step(self);
    }
    fn snapshot(&self, header: Header) -> ObstacleSnapshot {
        ObstacleField::snapshot(self, header)
    }
    fn moving(&self) -> &[MovingDisc] {
        ObstacleField::moving(self)
    }
}

/// The timing of a closed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopTiming {
    /// Simulator tick (s).
    pub dt: f64,
    /// Ticks between two obstacle snapshots (the feed's period).
    pub period_ticks: u64,
    /// Time from a snapshot to the publication of the path planned on it (ns).
    pub latency_ns: u64,
}

/// One planning cycle as the loop saw it.
#[derive(Debug, Clone)]
pub struct CycleRecord {
    /// The message published.
    pub msg: PlannedPath,
    /// The planner's answer (`None` when the call could not run).
    pub plan: Option<Plan>,
}

/// The field, the replanner and the simulator on one simulated clock.
#[derive(Debug)]
pub struct ClosedLoop<F = ObstacleField> {
    field: F,
    replanner: Replanner,
    sim: Sim,
    timing: LoopTiming,
    tick: u64,
    snapshot_seq: u64,
    path_seq: u64,
    in_flight: Vec<(u64, PlannedPath)>,
    state: Option<RobotState>,
    contacts: Vec<Contact>,
}

impl<F: Field> ClosedLoop<F> {
    /// The loop at time [`START_NS`]; the first snapshot goes out on the first step.
    pub fn new(field: F, replanner: Replanner, sim: Sim, timing: LoopTiming) -> Self {
        Self {
            field,
            replanner,
            sim,
            timing,
            tick: 0,
            snapshot_seq: 0,
            path_seq: 0,
            in_flight: Vec::new(),
            state: None,
            contacts: Vec::new(),
        }
    }

    /// The simulated time now (ns).
    pub fn now_ns(&self) -> u64 {
        START_NS + (self.tick as f64 * self.timing.dt * 1e9).round() as u64
    }

    /// One tick (see the module docs); returns the planning cycle it ran, if any.
    pub fn step(&mut self) -> Option<CycleRecord> {
        let now = self.now_ns();
        self.deliver(now);
        let mut cycle = None;
        if self.tick.is_multiple_of(self.timing.period_ticks.max(1)) {
            if self.tick > 0 {
                self.field.step();
            }
            let snapshot = self.field.snapshot(Header {
                seq: self.snapshot_seq,
                stamp_ns: now,
            });
            self.snapshot_seq += 1;
            cycle = self.take_snapshot(&snapshot, now);
        }
        let state = self.sim.step(now, self.timing.dt);
        // The simulator's own state is valid by construction; a reject would be a bug the
        // replanner counts (see `Replanner::rejects`).
        let _ = self.replanner.accept_state(&state, now);
        let was = self.state.is_some_and(|s| s.status & ROBOT_COLLIDING != 0);
        if !was {
            let t_s = (now - START_NS) as f64 / 1e9;
            let radius = self.sim.collisions().robot_radius();
            let status = self.sim.path().map(|p| p.status);
            self.contacts.extend(Contact::explain(
                t_s,
                &state,
                self.field.moving(),
                radius,
                status,
            ));
        }
        self.state = Some(state);
        self.tick += 1;
        cycle
    }

    /// The snapshot to the simulator and the replanner, and the cycle it triggers.
    fn take_snapshot(&mut self, snapshot: &ObstacleSnapshot, now: u64) -> Option<CycleRecord> {
        self.sim.set_snapshot(snapshot);
        self.replanner.accept_snapshot(snapshot, now).ok()?;
        if let Some(early) = self.replanner.plan_early() {
            self.publish(&early, now + EARLY_LATENCY_NS);
        }
        let attempt = self.replanner.plan().ok()?;
        let msg = self.publish(&attempt, now + self.timing.latency_ns);
        Some(CycleRecord {
            msg,
            plan: attempt.result.ok(),
        })
    }

    /// The message of `attempt`, published at `at` (ns).
    fn publish(&mut self, attempt: &Attempt, at: u64) -> PlannedPath {
        let header = Header {
            seq: self.path_seq,
            stamp_ns: at,
        };
        self.path_seq += 1;
        let msg = self.replanner.finish(attempt, header).msg;
        self.in_flight.push((at, msg));
        self.in_flight.sort_by_key(|(t, _)| *t);
        msg
    }

    /// Hands every path published by `now` to the simulator, oldest first.
    fn deliver(&mut self, now: u64) {
        while let Some(&(at, msg)) = self.in_flight.first() {
            if at > now {
                break;
            }
            self.sim.accept_path(&msg);
            self.in_flight.remove(0);
        }
    }

    /// The simulator (pose, motion, collisions).
    pub fn sim(&self) -> &Sim {
        &self.sim
    }

    /// The obstacle field (ground truth).
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The replanner (rejects, summaries).
    pub fn replanner(&self) -> &Replanner {
        &self.replanner
    }

    /// The last robot state the simulator published.
    pub fn state(&self) -> Option<&RobotState> {
        self.state.as_ref()
    }

    /// Every contact so far, explained.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }
}
