//! What the planner daemon knows and decides, without IPC, logging or the clock.
//!
//! The [`Replanner`] keeps the last good snapshot (obstacles with their velocity estimates
//! and speed bound), robot state and goal — every received message validated and
//! sequence-checked — and on each new snapshot decides what to plan ([`Intent`]):
//!
//! - **evade** when the robot stands still (stopped, waiting, at its goal), is following
//!   an evasive path, or (with [`ReplanConfig::closing_s`], off by default) moves on a
//!   collision course with an obstacle, and an obstacle's predicted region reaches it
//!   within the evasion horizon (or a directed obstacle would run it over within the
//!   look-ahead): the straight path to the nearby point with the best predicted clearance
//!   ([`target::evasion`]), status `PATH_EVADE`;
//! - **stand off** when the goal lies inside an inflated obstacle or is walled in: a plan to
//!   the reachable free point nearest the goal, status `PATH_STANDOFF`; the robot waits at its
//!   end, and the next snapshot that frees the goal plans to the goal again;
//! - **the goal** otherwise — and nothing at all while the robot reports the goal reached and
//!   nothing threatens it.
//!
//! A snapshot that makes the current path unsafe first gets an **early** path
//! ([`Replanner::plan_early`]: the warm-started population's best on a small evaluation
//! budget, `PATH_PHASE_EARLY`), then the full plan at the end of the budget. A time budget
//! runs from the snapshot's acceptance (one [`Clock`] per cycle: the early path and the
//! decision are spent from it), less a [`DeadlineGuard`] learnt from recent overshoots. The
//! facts the daemon logs (reject counts, unsafe streaks, planning-time summaries, escapes
//! that were impossible) are kept here too.

mod attempt;
mod decide;
mod facts;
mod guard;
mod motion;
pub mod predict;
pub mod publish;
pub mod target;
#[cfg(test)]
mod tests;
pub mod track;

use std::time::Duration;

use ipc_types::{
    Goal, Header, Message, MessageError, MovingDisc, ObstacleSnapshot, PlannedPath, Point2, Pose2,
    Profile, RobotState, SeqEvent, SeqTracker, path_is_followable,
};

pub use attempt::{Attempt, Intent, NotHeld};
pub use facts::{OVERRUN_SLACK, PlanTimes, Rejected, Rejects, Stream, Summary};
pub use guard::DeadlineGuard;
pub use motion::MotionMargin;
pub use predict::{Model, Prediction};

use crate::optim::{Budget, Clock};
use crate::plan::Planner;
use target::Agility;

/// Two points closer than this (m) are the same (two goals the same goal, a path's end the goal).
const SAME_GOAL: f64 = 1e-9;

/// How the replanner reacts to moving obstacles; the daemon's flags and the study set it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanConfig {
    /// How obstacle regions are predicted.
    pub model: Model,
    /// The largest growth of a predicted region (m).
    pub cap: f64,
    /// Path samples the robot reaches within this time are checked against the obstacles'
    /// predicted regions at their arrival times (s); 0: the still-world cost.
    pub horizon_s: f64,
    /// Time from a snapshot to the robot's start on the path planned on it (s): the
    /// planning budget of a time-budgeted daemon; what the study simulates.
    pub latency_s: f64,
    /// How many times the predicted regions' extra violation counts in the cost, in
    /// (0, 1] ([`crate::path::Motion::weight`]).
    pub timed_weight: f64,
    /// A standing robot evades when a region reaches it within this horizon (s); 0: never.
    pub evade_horizon_s: f64,
    /// A *moving* robot on a collision course with an obstacle within this time (s; both
    /// going straight on, an obstacle faster than the robot looked at longer in proportion,
    /// [`target::on_collision_course`]) evades too; 0 (the default): only a standing robot
    /// evades.
    pub closing_s: f64,
    /// The robot's cruise speed and turn rate (evasion arrival times).
    pub agility: Agility,
    /// A standoff point keeps this much more than the clearance and the evasion reach
    /// (the speed bound times the evasion horizon) from every obstacle (m).
    pub standoff_margin: f64,
    /// Grow obstacles by this many periods of their recent step ([`MotionMargin`]).
    pub motion_periods: f64,
    /// The share of a gap between two clearance-inflated obstacles that their motion
    /// margins leave open, in [0, 1]; 0 (the default): margins fill gaps.
    pub gap_left: f64,
    /// Evaluations of an early path ([`Replanner::plan_early`]); 0: no early paths.
    pub early_evals: u64,
    /// The track of a directed obstacle ([`track::Directed`]) over this many seconds ahead
    /// is planned around, and a standing robot it would run over within it evades (s); 0:
    /// off.
    pub lookahead_s: f64,
}

impl Default for ReplanConfig {
    /// Bound model capped at 0.5 m, a time-aware horizon of 0.6 s (three periods of the
    /// paper's 0.2 s) with 50 ms of latency at full weight, evasion over 0.6 s, the paper's DWMR (0.5 m/s,
    /// 3 rad/s), standoff margin 0.1 m, motion margin 1.5 periods, early paths of 300
    /// evaluations, a 4 s look-ahead along directed obstacles' tracks.
    fn default() -> Self {
        Self {
            model: Model::Bound,
            cap: 0.5,
            horizon_s: 0.6,
            latency_s: 0.05,
            timed_weight: 1.0,
            evade_horizon_s: 0.6,
            closing_s: 0.0,
            agility: Agility { v: 0.5, w: 3.0 },
            standoff_margin: 0.1,
            motion_periods: 1.5,
            gap_left: 0.0,
            early_evals: 300,
            lookahead_s: 4.0,
        }
    }
}

/// The lean profile's weight of the time-aware cost ([`ReplanConfig::with_profile`]).
pub const LEAN_TIMED_WEIGHT: f64 = 0.3;
/// The lean profile's share of a gap that motion margins leave open
/// ([`ReplanConfig::with_profile`]).
pub const LEAN_GAP_LEFT: f64 = 0.5;

impl ReplanConfig {
    /// The replanner's half of `profile` ([`ipc_types::profile`],
    /// `docs/dynamic-tuning/README.md`): the cautious profile keeps `self`; the lean one has
    /// the time-aware cost weigh [`LEAN_TIMED_WEIGHT`] and motion margins leave
    /// [`LEAN_GAP_LEFT`] of an open gap open, the rest of `self` kept. With the robot's half
    /// (`robot_sim::Caution::Now`) and the refined planner's detour check
    /// ([`crate::plan::RefinedOptions::with_profile`]) the lean profile drives shorter trips
    /// than the default and has more contacts, so it is an option.
    pub fn with_profile(self, profile: Profile) -> Self {
        match profile {
            Profile::Cautious => self,
            Profile::Lean => Self {
                timed_weight: LEAN_TIMED_WEIGHT,
                gap_left: LEAN_GAP_LEFT,
                ..self
            },
        }
    }
}

/// The goal being planned to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalTarget {
    /// 0 for the scenario's goal, else the `Goal` message's seq.
    pub seq: u64,
    /// Where.
    pub point: Point2,
}

/// Why no planning happens now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Skip {
    /// No valid obstacle snapshot yet.
    NoSnapshot,
    /// The robot reports the current goal reached and nothing threatens it.
    Reached,
    /// The obstacle feed is silent; wait for it.
    Outage,
}

/// What a missed obstacle deadline means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Missed {
    /// The first miss of an outage: re-publish [`Replanner::last_path`] as stale.
    Started,
    /// The outage goes on (or no snapshot ever arrived).
    Continues,
}

/// A published cycle's facts, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// The message (header as given).
    pub msg: PlannedPath,
    /// True for the first non-followable path of a streak.
    pub bad_streak_started: bool,
    /// True for the first followable path after a non-followable streak.
    pub recovered: bool,
    /// True when planning took longer than budget + [`OVERRUN_SLACK`].
    pub overrun: bool,
}

/// The last good snapshot.
#[derive(Debug, Clone, PartialEq)]
struct Snapshot {
    header: Header,
    obstacles: Vec<MovingDisc>,
    speed_bound: f64,
}

/// The daemon's state between wake-ups.
#[derive(Debug)]
pub struct Replanner {
    planner: Planner,
    cfg: ReplanConfig,
    budget: Budget,
    guard: DeadlineGuard,
    /// The budget given to the planner in the last final planning call.
    inner: Budget,
    /// The clock of the cycle under way, started when its snapshot was accepted: the early
    /// path, the decision and the final plan all spend a time budget on it.
    cycle: Option<Clock>,
    start: Point2,
    goal: GoalTarget,
    snapshot: Option<Snapshot>,
    /// The snapshot's discs grown by their motion margins.
    motion: MotionMargin,
    /// Which obstacles keep their heading.
    directed: track::Directed,
    state: Option<RobotState>,
    trackers: [SeqTracker; 3],
    rejects: Rejects,
    times: PlanTimes,
    outage: bool,
    last_path: Option<PlannedPath>,
    last_standoff: Option<Point2>,
    /// The point of the evasion under way ([`target::evasion`] keeps it while it is good).
    last_evasion: Option<Point2>,
    trapped: u64,
    /// The snapshot last counted as trapped (once per snapshot).
    trapped_on: Option<u64>,
    bad_streak: bool,
}

impl Replanner {
    /// Plans with `planner` on `budget`, from `start` (until a robot state arrives) to the
    /// scenario goal `goal` (goal seq 0), with the default [`ReplanConfig`].
    pub fn new(planner: Planner, budget: Budget, start: Point2, goal: Point2) -> Self {
        let time = budget.time().unwrap_or(Duration::ZERO);
        let cfg = ReplanConfig::default();
        Self {
            planner,
            cfg,
            budget,
            guard: DeadlineGuard::new(time),
            inner: budget,
            cycle: None,
            start,
            goal: GoalTarget {
                seq: 0,
                point: goal,
            },
            snapshot: None,
            motion: MotionMargin::new(cfg.motion_periods, cfg.gap_left),
            directed: track::Directed::default(),
            state: None,
            trackers: [SeqTracker::new(); 3],
            rejects: Rejects::default(),
            times: PlanTimes::default(),
            outage: false,
            last_path: None,
            last_standoff: None,
            last_evasion: None,
            trapped: 0,
            trapped_on: None,
            bad_streak: false,
        }
    }

    /// The same with `cfg`.
    pub fn with_config(mut self, cfg: ReplanConfig) -> Self {
        self.motion = MotionMargin::new(cfg.motion_periods, cfg.gap_left);
        self.cfg = cfg;
        self
    }

    /// The configuration.
    pub fn config(&self) -> &ReplanConfig {
        &self.cfg
    }

    /// The budget of one planning cycle (what [`Replanner::new`] was given).
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// Counts a reject of `error` on `stream`.
    fn reject(&mut self, stream: Stream, error: MessageError) -> Rejected {
        Rejected {
            stream,
            error,
            count: self.rejects.record(stream, error.kind()),
        }
    }

    /// Sequence-checks a valid message's header (a rejected one leaves the tracker as it was).
    fn sequence(&mut self, stream: Stream, header: &Header) -> Result<SeqEvent, Rejected> {
        self.trackers[stream as usize]
            .check(header)
            .map_err(|error| self.reject(stream, error))
    }

    /// Validates and sequence-checks `msg` of `stream` at `now_ns`.
    fn check<T: Message>(
        &mut self,
        stream: Stream,
        msg: &T,
        now_ns: u64,
    ) -> Result<SeqEvent, Rejected> {
        msg.validate(now_ns)
            .map_err(|error| self.reject(stream, error))?;
        self.sequence(stream, msg.header())
    }

    /// Takes a received snapshot; `Ok(true)` when it ended an outage.
    pub fn accept_snapshot(
        &mut self,
        msg: &ObstacleSnapshot,
        now_ns: u64,
    ) -> Result<bool, Rejected> {
        self.check(Stream::Obstacles, msg, now_ns)?;
        let obstacles: Vec<MovingDisc> = msg.moving().collect();
        let discs: Vec<_> = obstacles.iter().map(|m| m.disc).collect();
        self.motion.observe(&discs);
        self.directed.observe(&obstacles);
        self.snapshot = Some(Snapshot {
            header: msg.header,
            obstacles,
            speed_bound: msg.speed_bound_mps,
        });
        self.cycle = Some(Clock::start());
        Ok(std::mem::replace(&mut self.outage, false))
    }

    /// Takes a received robot state (the pose to plan from).
    pub fn accept_state(&mut self, msg: &RobotState, now_ns: u64) -> Result<(), Rejected> {
        self.check(Stream::RobotState, msg, now_ns)?;
        self.state = Some(*msg);
        Ok(())
    }

    /// Takes a received goal; `Ok(true)` when it changes the goal (the warm-start population
    /// is then dropped: the new trip starts cold).
    pub fn accept_goal(&mut self, msg: &Goal, now_ns: u64) -> Result<bool, Rejected> {
        // A goal outside the world (issue 15: a goal in millimetres) is rejected before its
        // sequence counts, so the last good goal stays and a corrected resend is accepted.
        msg.validate_within(now_ns, self.planner.config().bounds)
            .map_err(|error| self.reject(Stream::Goal, error))?;
        self.check(Stream::Goal, msg, now_ns)?;
        let target = GoalTarget {
            seq: msg.header.seq,
            point: msg.point(),
        };
        if target.seq == self.goal.seq && target.point.dist(self.goal.point) <= SAME_GOAL {
            return Ok(false);
        }
        self.goal = target;
        self.last_standoff = None;
        self.last_evasion = None;
        self.planner.reset();
        Ok(true)
    }

    /// The current goal.
    pub fn goal(&self) -> GoalTarget {
        self.goal
    }

    /// Reject counters.
    pub fn rejects(&self) -> &Rejects {
        &self.rejects
    }

    /// Snapshots on which a standing robot was threatened and no reachable point was safer
    /// (the escape the robot cannot make, counted for the logs and the soak).
    pub fn trapped(&self) -> u64 {
        self.trapped
    }

    /// The obstacle deadline passed without a snapshot.
    pub fn deadline_missed(&mut self) -> Missed {
        if self.outage || self.snapshot.is_none() {
            return Missed::Continues;
        }
        self.outage = true;
        Missed::Started
    }

    /// The last path published (to re-publish as stale).
    pub fn last_path(&self) -> Option<&PlannedPath> {
        self.last_path.as_ref()
    }

    /// True while the obstacle feed is silent.
    pub fn in_outage(&self) -> bool {
        self.outage
    }

    /// The robot's pose as it last reported it (odometry), else the start.
    fn pose(&self) -> Pose2 {
        self.state
            .map_or(Pose2::new(self.start.x, self.start.y, 0.0), |s| {
                Pose2::new(s.odom.x, s.odom.y, s.odom.theta)
            })
    }

    /// The time-aware cost's motion for a plan from the robot's pose now (`None` in a still
    /// world or with the horizon off).
    fn motion(&self) -> Option<crate::path::Motion> {
        let snap = self.snapshot.as_ref()?;
        (self.cfg.horizon_s > 0.0 && snap.speed_bound > 0.0).then(|| crate::path::Motion {
            speed_bound: snap.speed_bound,
            horizon_s: self.cfg.horizon_s,
            latency_s: self.cfg.latency_s,
            cap: self.cfg.cap,
            heading: self.pose().theta,
            weight: self.cfg.timed_weight,
        })
    }

    /// The prediction of the last snapshot's obstacles.
    fn prediction(&self) -> Option<Prediction> {
        self.snapshot.as_ref().map(|s| Prediction {
            model: self.cfg.model,
            speed_bound: s.speed_bound,
            cap: self.cfg.cap,
        })
    }

    /// Turns `attempt` into the message to publish under `header`, and remembers it as the
    /// last path. The planning time is the cycle's, from the snapshot's acceptance to the end
    /// of the planning call ([`crate::plan::Plan::elapsed`]; zero for a call that could not
    /// run).
    pub fn finish(&mut self, attempt: &Attempt, header: Header) -> Cycle {
        let planning = attempt.elapsed();
        let early = attempt.phase() == ipc_types::PATH_PHASE_EARLY;
        if !early {
            self.guard.record(self.inner, planning);
        }
        let msg = self.message(attempt, header, planning);
        let ok = path_is_followable(msg.status);
        let bad_streak_started = !ok && !self.bad_streak;
        let recovered = ok && self.bad_streak;
        self.bad_streak = !ok;
        self.last_path = Some(msg);
        let overrun = !early && self.times.record(planning, self.budget);
        Cycle {
            msg,
            bad_streak_started,
            recovered,
            overrun,
        }
    }

    /// The planning-time summary since the last call.
    pub fn take_summary(&mut self) -> Option<Summary> {
        self.times.take()
    }
}
