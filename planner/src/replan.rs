//! What the planner daemon knows and decides, without IPC, logging or the clock: the last good
//! snapshot, robot state and goal (every received message validated and sequence-checked),
//! whether to plan now (not while the robot reports the current goal reached, not during an
//! obstacle outage), the planning call itself (on the budget less a [`DeadlineGuard`] learnt
//! from recent overshoots), and the facts the daemon logs (reject counts,
//! unsafe streaks, planning-time summaries).

use std::time::Duration;

use ipc_types::{
    Disc, Goal, Header, Message, MessageError, MessageErrorKind, ObstacleSnapshot, PATH_OK,
    PlannedPath, Point2, ROBOT_REACHED, RobotState, SeqEvent, SeqTracker,
};

use crate::optim::Budget;
use crate::plan::{Plan, PlanError, Planner, World};
pub use guard::DeadlineGuard;
pub use motion::MotionMargin;
use publish::{Provenance, Timing};

/// Planning slower than the budget by more than this is an overrun (WARN).
pub const OVERRUN_SLACK: Duration = Duration::from_millis(5);

/// Two goal positions closer than this (m) are the same goal.
const SAME_GOAL: f64 = 1e-9;

/// The three streams the daemon receives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// `ObstacleSnapshot`.
    Obstacles,
    /// `RobotState`.
    RobotState,
    /// `Goal`.
    Goal,
}

impl Stream {
    /// The topic name, for logs.
    pub fn name(self) -> &'static str {
        match self {
            Stream::Obstacles => "obstacles",
            Stream::RobotState => "robot_state",
            Stream::Goal => "goal",
        }
    }
}

/// A rejected message: why, and how many of that kind on that stream so far (1 = first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rejected {
    /// The stream.
    pub stream: Stream,
    /// Why.
    pub error: MessageError,
    /// Rejects of this kind on this stream so far, this one included.
    pub count: u64,
}

/// Reject counters per stream and per [`MessageErrorKind`].
#[derive(Debug, Clone, Default)]
pub struct Rejects {
    counts: [[u64; MessageErrorKind::ALL.len()]; 3],
}

impl Rejects {
    /// Counts one reject; returns the new count for its stream and kind.
    pub fn record(&mut self, stream: Stream, kind: MessageErrorKind) -> u64 {
        let slot = &mut self.counts[stream as usize][kind as usize];
        *slot += 1;
        *slot
    }

    /// All rejects so far.
    pub fn total(&self) -> u64 {
        self.counts.iter().flatten().sum()
    }
}

/// Planning times since the last summary.
#[derive(Debug, Clone, Default)]
pub struct PlanTimes {
    ms: Vec<f64>,
    overruns: u64,
}

/// One summary window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Planning cycles.
    pub replans: usize,
    /// Median planning time (ms).
    pub p50_ms: f64,
    /// Longest planning time (ms).
    pub max_ms: f64,
    /// Cycles over budget + [`OVERRUN_SLACK`].
    pub overruns: u64,
}

impl PlanTimes {
    /// Records one cycle; returns true when it overran a time budget.
    pub fn record(&mut self, planning: Duration, budget: Budget) -> bool {
        self.ms.push(planning.as_secs_f64() * 1e3);
        let overrun = matches!(budget, Budget::Time(b) if planning > b + OVERRUN_SLACK);
        self.overruns += u64::from(overrun);
        overrun
    }

    /// The window's summary (`None` without cycles), and a new window.
    pub fn take(&mut self) -> Option<Summary> {
        let mut ms = std::mem::take(&mut self.ms);
        let overruns = std::mem::take(&mut self.overruns);
        if ms.is_empty() {
            return None;
        }
        ms.sort_by(f64::total_cmp);
        Some(Summary {
            replans: ms.len(),
            p50_ms: ms[(ms.len() - 1) / 2],
            max_ms: ms[ms.len() - 1],
            overruns,
        })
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
    /// The robot reports the current goal reached (idle until a new goal).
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

/// One planning call, ready to become a message.
#[derive(Debug)]
pub struct Attempt {
    /// The planner's answer.
    pub result: Result<Plan, PlanError>,
    start: Point2,
    goal: Point2,
    provenance: Provenance,
}

/// A published cycle's facts, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// The message (header as given).
    pub msg: PlannedPath,
    /// True for the first non-OK path of a streak.
    pub bad_streak_started: bool,
    /// True for the first OK path after a non-OK streak.
    pub recovered: bool,
    /// True when planning took longer than budget + [`OVERRUN_SLACK`].
    pub overrun: bool,
}

/// The daemon's state between wake-ups.
#[derive(Debug)]
pub struct Replanner {
    planner: Planner,
    budget: Budget,
    guard: DeadlineGuard,
    /// The budget given to the planner in the last [`Replanner::plan`].
    inner: Budget,
    start: Point2,
    goal: GoalTarget,
    snapshot: Option<(Header, Vec<Disc>)>,
    /// The snapshot's discs grown by their motion margins: what the planner plans around.
    motion: MotionMargin,
    state: Option<RobotState>,
    trackers: [SeqTracker; 3],
    rejects: Rejects,
    times: PlanTimes,
    outage: bool,
    last_path: Option<PlannedPath>,
    bad_streak: bool,
}

impl Replanner {
    /// Plans with `planner` on `budget`, from `start` (until a robot state arrives) to the
    /// scenario goal `goal` (goal seq 0).
    pub fn new(planner: Planner, budget: Budget, start: Point2, goal: Point2) -> Self {
        let time = match budget {
            Budget::Time(d) => d,
            _ => Duration::ZERO,
        };
        Self {
            planner,
            budget,
            guard: DeadlineGuard::new(time),
            inner: budget,
            start,
            goal: GoalTarget {
                seq: 0,
                point: goal,
            },
            snapshot: None,
            motion: MotionMargin::new(0.0),
            state: None,
            trackers: [SeqTracker::new(); 3],
            rejects: Rejects::default(),
            times: PlanTimes::default(),
            outage: false,
            last_path: None,
            bad_streak: false,
        }
    }

    /// Grows every obstacle the planner plans around by `periods` times its largest recent
    /// step (see [`MotionMargin`]); paths are still judged OK or UNSAFE on the snapshot as
    /// received. The default is 0 (no margin).
    pub fn with_motion_periods(mut self, periods: f64) -> Self {
        self.motion = MotionMargin::new(periods);
        self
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
        let discs = publish::obstacle_discs(msg, now_ns)
            .map_err(|error| self.reject(Stream::Obstacles, error))?;
        self.sequence(Stream::Obstacles, &msg.header)?;
        self.motion.observe(&discs);
        self.snapshot = Some((msg.header, discs));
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
        self.check(Stream::Goal, msg, now_ns)?;
        let target = GoalTarget {
            seq: msg.header.seq,
            point: msg.point(),
        };
        if target.seq == self.goal.seq && target.point.dist(self.goal.point) <= SAME_GOAL {
            return Ok(false);
        }
        self.goal = target;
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

    /// Why planning now would be pointless, if it would.
    pub fn skip(&self) -> Option<Skip> {
        if self.snapshot.is_none() {
            return Some(Skip::NoSnapshot);
        }
        if self.outage {
            return Some(Skip::Outage);
        }
        let reached = self.state.is_some_and(|s| {
            s.has(ROBOT_REACHED)
                && s.goal_seq == self.goal.seq
                && s.goal()
                    .is_some_and(|g| g.dist(self.goal.point) <= SAME_GOAL)
        });
        reached.then_some(Skip::Reached)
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

    /// Plans from the robot's latest odometry pose (or the start) to the goal on the last
    /// snapshot. `None` when [`Replanner::skip`] says not to.
    pub fn plan(&mut self) -> Option<Attempt> {
        if self.skip().is_some() {
            return None;
        }
        let (header, real) = self.snapshot.as_ref()?;
        let start = self
            .state
            .map_or(self.start, |s| Point2::new(s.odom.x, s.odom.y));
        let clearance = self.planner.config().path.clearance;
        let discs = self.motion.grown(start, self.goal.point, clearance);
        let world = World {
            start,
            goal: self.goal.point,
            obstacles: discs,
        };
        let provenance = Provenance {
            obstacles: *header,
            state: self.state.map(|s| s.header),
            goal_seq: self.goal.seq,
        };
        self.inner = self.guard.guarded(self.budget);
        let mut result = self.planner.plan(&world, self.inner);
        // The growth may close a gap that is open: "no path" is the real field's answer.
        if let Ok(plan) = &mut result
            && plan.exact_length.is_none()
            && discs != &real[..]
        {
            let real_world = World {
                obstacles: real,
                ..world
            };
            plan.exact_length = self.planner.exact_length(&real_world);
        }
        Some(Attempt {
            result,
            start,
            goal: self.goal.point,
            provenance,
        })
    }

    /// Turns `attempt` into the message to publish under `header`, and remembers it as the
    /// last path. The planning time is the planner's own measure of its call
    /// ([`Plan::elapsed`]; zero for a call that could not run).
    pub fn finish(&mut self, attempt: &Attempt, header: Header) -> Cycle {
        let planning = attempt
            .result
            .as_ref()
            .map_or(Duration::ZERO, |plan| plan.elapsed);
        self.guard.record(self.inner, planning);
        let timing = Timing {
            planning_ns: u64::try_from(planning.as_nanos()).unwrap_or(u64::MAX),
            budget_ns: match self.budget {
                Budget::Time(d) => u64::try_from(d.as_nanos()).unwrap_or(u64::MAX),
                _ => 0,
            },
        };
        let obstacles = self
            .snapshot
            .as_ref()
            .map_or(&[][..], |(_, d)| d.as_slice());
        let world = World {
            start: attempt.start,
            goal: attempt.goal,
            obstacles,
        };
        let cfg = self.planner.config();
        let msg = match &attempt.result {
            Ok(plan) => publish::path_message(
                header,
                plan,
                &world,
                cfg.path.clearance,
                cfg.algorithm,
                &attempt.provenance,
                timing,
            ),
            Err(_) => publish::failed_message(header, &attempt.provenance, timing),
        };
        let ok = msg.status == PATH_OK;
        let bad_streak_started = !ok && !self.bad_streak;
        let recovered = ok && self.bad_streak;
        self.bad_streak = !ok;
        self.last_path = Some(msg);
        Cycle {
            msg,
            bad_streak_started,
            recovered,
            overrun: self.times.record(planning, self.budget),
        }
    }

    /// The planning-time summary since the last call.
    pub fn take_summary(&mut self) -> Option<Summary> {
        self.times.take()
    }
}

mod guard;
mod motion;
pub mod publish;
#[cfg(test)]
mod tests;
