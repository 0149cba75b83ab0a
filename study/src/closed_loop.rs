//! The three daemons' pure cores wired as the daemons wire them over iceoryx2, on a simulated
//! clock: the obstacle feed's [`ObstacleField`], the planner daemon's [`Replanner`] and the
//! simulator's [`Sim`]. Nothing here plans, follows or judges by itself: every decision is
//! the daemons' own code, so what the dynamic study measures is what users run.
//!
//! One [`ClosedLoop::step`] is one simulator tick of `dt`, in this order:
//! 1. a path whose publication time has come is handed to the simulator (a plan is published
//!    `latency` after the snapshot it answers, the time the daemon spends planning);
//! 2. at every obstacle period the field moves (SPEC §6) and its snapshot, stamped now, goes
//!    to the simulator (collisions are judged on it) and to the replanner, which plans at once
//!    from the robot state it last received, as the daemon does;
//! 3. the simulator steps `dt`, and its robot state goes to the replanner.
//!
//! Messages carry the simulated time as their stamps, so the receivers' stale and future
//! checks work on the simulated clock.

use ipc_types::{Header, ObstacleSnapshot, PlannedPath, RobotState};
use obstacle_feed::ObstacleField;
use planner::Replanner;
use planner::plan::Plan;
use robot_sim::Sim;

/// Where the loop starts its clock (ns): any stamp ≥ 1 s keeps "0 = never" apart.
pub const START_NS: u64 = 1_000_000_000;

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
pub struct ClosedLoop {
    field: ObstacleField,
    replanner: Replanner,
    sim: Sim,
    timing: LoopTiming,
    tick: u64,
    snapshot_seq: u64,
    path_seq: u64,
    in_flight: Vec<(u64, PlannedPath)>,
    state: Option<RobotState>,
}

impl ClosedLoop {
    /// The loop at time [`START_NS`]; the first snapshot goes out on the first step.
    pub fn new(field: ObstacleField, replanner: Replanner, sim: Sim, timing: LoopTiming) -> Self {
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
        self.state = Some(state);
        self.tick += 1;
        cycle
    }

    /// The snapshot to the simulator and the replanner, and the cycle it triggers.
    fn take_snapshot(&mut self, snapshot: &ObstacleSnapshot, now: u64) -> Option<CycleRecord> {
        self.sim.set_obstacles(snapshot.discs());
        self.replanner.accept_snapshot(snapshot, now).ok()?;
        let attempt = self.replanner.plan()?;
        let header = Header {
            seq: self.path_seq,
            stamp_ns: now + self.timing.latency_ns,
        };
        self.path_seq += 1;
        let cycle = self.replanner.finish(&attempt, header);
        self.in_flight.push((header.stamp_ns, cycle.msg));
        Some(CycleRecord {
            msg: cycle.msg,
            plan: attempt.result.ok(),
        })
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
    pub fn field(&self) -> &ObstacleField {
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

    /// Ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }
}
