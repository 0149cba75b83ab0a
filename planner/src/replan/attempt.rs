//! One planning call of the replanner and the message it becomes: [`Replanner::plan`] (the
//! final answer of a cycle), [`Replanner::plan_early`] (a quick safe path when a snapshot
//! invalidates the current one) and [`Replanner::message`] (statuses by intent). A final
//! plan cut short by its time budget ([`Shortfall::OutOfTime`]) gives way to the current
//! path when that is still collision-free (`PATH_REASON_HELD`).

use std::time::Duration;

use ipc_types::{
    ALGORITHM_EXACT, Disc, Header, PATH_EVADE, PATH_OK, PATH_PHASE_EARLY, PATH_PHASE_FINAL,
    PATH_REASON_HELD, PATH_REASON_START_COVERED, PATH_REASON_THREATENED, PATH_STANDOFF,
    PATH_UNSAFE, PlannedPath, Point2, path_is_followable,
};

use super::publish::{self, Provenance, Timing};
use super::target::segment_points;
use super::{Replanner, SAME_GOAL, Skip};
use crate::optim::{Allowance, Budget, Clock};
use crate::path::{PathEval, min_clearance, polyline_length, travel_duration};
use crate::plan::{Plan, PlanError, Shortfall, World};

/// Waypoints of an evasive segment.
const EVASION_POINTS: usize = 12;
/// A robot this close to its standoff point (m) gets the straight segment there instead of
/// a plan (a spline between two nearly equal points is all loops).
const AT_STANDOFF: f64 = 0.15;

/// What a planning call is for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Intent {
    /// The goal.
    Goal,
    /// A standoff point near a goal that is covered (or walled in), and why
    /// (`PATH_REASON_GOAL_COVERED` or `PATH_REASON_GOAL_WALLED_IN`).
    Standoff {
        /// Where to wait.
        to: Point2,
        /// Why the goal cannot be planned to.
        reason: u32,
    },
    /// A point to evade to.
    Evade {
        /// Where to go.
        to: Point2,
    },
}

/// One planning call, ready to become a message.
#[derive(Debug)]
pub struct Attempt {
    /// The planner's answer (an evasion is a straight segment, not an optimizer's plan).
    pub result: Result<Plan, PlanError>,
    /// What it was for.
    pub intent: Intent,
    phase: u32,
    start: Point2,
    target: Point2,
    provenance: Provenance,
    /// Whether this is the current path kept in place of a plan that ran out of time, or
    /// why it was not ([`Replanner::held`]).
    hold: Hold,
}

/// What the hold of [`Replanner::held`] made of an attempt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hold {
    /// Not a final plan that ran out of time (or an attempt not made by the planner).
    NotTried,
    /// The current path, kept.
    Kept,
    /// A final plan that ran out of time, and why the current path was not kept for it.
    Refused(NotHeld),
}

/// Why the current path was not kept in place of a final plan that ran out of time
/// ([`Replanner::held`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotHeld {
    /// The plan was for a standoff point, not the goal.
    NotGoal,
    /// No followable path to this goal was published before.
    NoCurrentPath,
    /// The current path leads elsewhere (an evasion or a standoff point).
    OtherTarget,
    /// The current path, from the robot on, no longer passes the publish rules: the
    /// `PATH_*` status it would get.
    NotClear {
        /// The status it would get.
        status: u32,
    },
}

impl NotHeld {
    /// One line for the daemon's log.
    pub fn describe(&self) -> &'static str {
        match self {
            NotHeld::NotGoal => "the plan was for a standoff point",
            NotHeld::NoCurrentPath => "no followable path to this goal was published before",
            NotHeld::OtherTarget => "the current path leads to an evasion or standoff point",
            NotHeld::NotClear { .. } => "the current path no longer passes the publish rules",
        }
    }
}

impl Attempt {
    /// The planner's own measure of the call (zero for a call that could not run).
    pub fn elapsed(&self) -> Duration {
        self.result.as_ref().map_or(Duration::ZERO, |p| p.elapsed)
    }

    /// `PATH_PHASE_FINAL` or `PATH_PHASE_EARLY`.
    pub fn phase(&self) -> u32 {
        self.phase
    }

    /// Where the path ends: the goal, the standoff or the evasion point.
    pub fn target(&self) -> Point2 {
        self.target
    }

    /// True when this is the current path kept because the planning call ran out of time
    /// (`PATH_REASON_HELD`).
    pub fn held(&self) -> bool {
        self.hold == Hold::Kept
    }

    /// Why the current path was not kept in place of this plan, which ran out of time
    /// (`None` for any other plan, or a held one).
    pub fn not_held(&self) -> Option<NotHeld> {
        match self.hold {
            Hold::Refused(why) => Some(why),
            Hold::NotTried | Hold::Kept => None,
        }
    }
}

impl Replanner {
    /// The cycle's final planning call on the last snapshot, or why there is none. A plan
    /// that cannot be followed (unsafe, no path) while an obstacle's region is about to
    /// reach the robot gives way to an evasion: the robot must not stop in the way. Else a
    /// plan that ran out of time gives way to the current path, when that is still
    /// collision-free from where the robot is ([`Replanner::held`]).
    ///
    /// A time budget runs from the cycle's start (the snapshot's acceptance, else this call):
    /// the early path and the decision are spent from it, so the final path is published
    /// within the budget of the snapshot it answers.
    pub fn plan(&mut self) -> Result<Attempt, Skip> {
        let clock = self.cycle.take().unwrap_or_else(Clock::start);
        let intent = self.decide()?;
        match intent {
            Intent::Evade { to } => return Ok(self.segment_attempt(intent, to, clock)),
            Intent::Standoff { to, .. } if self.pose().position().dist(to) < AT_STANDOFF => {
                return Ok(self.segment_attempt(intent, to, clock));
            }
            _ => {}
        }
        self.inner = self.guard.guarded(self.budget);
        let call = Allowance::from_start(self.inner, clock);
        let attempt = self.planner_attempt(intent, call, PATH_PHASE_FINAL);
        Ok(self.settle(attempt, clock))
    }

    /// The final answer for the planner's `attempt` on the cycle's `clock`: `attempt` when
    /// it can be followed; else an evasion when an obstacle's region is about to reach the
    /// robot, else the current path held ([`Replanner::held`]), else `attempt`.
    pub(super) fn settle(&mut self, attempt: Attempt, clock: Clock) -> Attempt {
        let status = self
            .message(&attempt, Header::default(), Duration::ZERO)
            .status;
        if path_is_followable(status) {
            return attempt;
        }
        if let Some(to) = self.evasion_target() {
            return self.segment_attempt(Intent::Evade { to }, to, clock);
        }
        let held = match &attempt.result {
            Ok(plan) if plan.shortfall == Some(Shortfall::OutOfTime) => {
                self.held(plan, attempt.intent, attempt.target, clock)
            }
            _ => return attempt,
        };
        held.unwrap_or_else(|why| Attempt {
            hold: Hold::Refused(why),
            ..attempt
        })
    }

    /// The current path from where the robot is, kept in place of `plan` (for `intent`,
    /// ending at `target`), a final plan that ran out of time ([`Shortfall::OutOfTime`]) before it found a collision-free
    /// path to the goal: when the last path published was followable, led to the goal (the
    /// same goal message), and from the robot on (the robot, then the path from its nearest point)
    /// passes the publish rules on this snapshot as `PATH_OK`. Its message says
    /// `PATH_REASON_HELD`. A robot that stopped on the UNSAFE answer would stand where an
    /// obstacle may come; the held path is as safe by the rules as a new plan.
    fn held(
        &self,
        plan: &Plan,
        intent: Intent,
        target: Point2,
        clock: Clock,
    ) -> Result<Attempt, NotHeld> {
        if intent != Intent::Goal {
            return Err(NotHeld::NotGoal);
        }
        let last = self
            .last_path
            .as_ref()
            .filter(|l| path_is_followable(l.status) && l.goal_seq == self.goal.seq)
            .ok_or(NotHeld::NoCurrentPath)?;
        if last
            .points()
            .last()
            .is_none_or(|end| end.dist(target) > SAME_GOAL)
        {
            return Err(NotHeld::OtherTarget);
        }
        let start = self.pose().position();
        let waypoints = self.path_ahead(last);
        let plan = Plan {
            evals: plan.evals,
            iterations: plan.iterations,
            ..self.polyline_plan(waypoints, plan.exact_length, clock)
        };
        let held = Attempt {
            result: Ok(plan),
            intent,
            phase: PATH_PHASE_FINAL,
            start,
            target,
            provenance: self.provenance(),
            hold: Hold::Kept,
        };
        let msg = self.message(&held, Header::default(), Duration::ZERO);
        if msg.reason == PATH_REASON_HELD {
            Ok(held)
        } else {
            Err(NotHeld::NotClear { status: msg.status })
        }
    }

    /// The robot's position, then `last`'s points from the one nearest the robot on (past
    /// it, when the robot is on it).
    fn path_ahead(&self, last: &PlannedPath) -> Vec<Point2> {
        let here = self.pose().position();
        let points: Vec<Point2> = last.points().collect();
        let mut from = nearest_index(&points, here);
        if points.get(from).is_some_and(|p| p.dist(here) <= SAME_GOAL) {
            from += 1;
        }
        let mut ahead = Vec::with_capacity(points.len() - from + 1);
        ahead.push(here);
        ahead.extend_from_slice(&points[from..]);
        ahead
    }

    /// A quick path when the last snapshot makes the current path unsafe: the robot's path
    /// from where it stands goes deeper into an inflated obstacle than the robot is. `None`
    /// when the current path is still safe, when there is none to follow, when early paths
    /// are off, or when the robot must evade (an evasion is quick by itself).
    pub fn plan_early(&mut self) -> Option<Attempt> {
        let snap = self.snapshot.as_ref()?;
        let last = self.last_path.as_ref()?;
        if self.cfg.early_evals == 0
            || !path_is_followable(last.status)
            || last.obstacles_seq == snap.header.seq
        {
            return None;
        }
        let clearance = self.planner.config().path.clearance;
        let inflated: Vec<Disc> = snap
            .obstacles
            .iter()
            .map(|m| m.disc.inflated(clearance))
            .collect();
        let here = self.pose().position();
        let ahead = self.path_ahead(last);
        let start_gap = min_clearance(&[here], &inflated).min(0.0);
        if min_clearance(&ahead, &inflated) >= start_gap - 1e-6 {
            return None;
        }
        let intent = self.decide().ok()?;
        if matches!(intent, Intent::Evade { .. }) {
            return None;
        }
        let clock = *self.cycle.get_or_insert_with(Clock::start);
        let call = Allowance::new(Budget::Evaluations(self.cfg.early_evals), clock);
        Some(self.planner_attempt(intent, call, PATH_PHASE_EARLY))
    }

    /// The planner's call for `intent` (the goal or a standoff point) within `call`.
    fn planner_attempt(&mut self, intent: Intent, call: Allowance, phase: u32) -> Attempt {
        let start = self.pose().position();
        let target = match intent {
            Intent::Standoff { to, .. } | Intent::Evade { to } => to,
            Intent::Goal => self.goal.point,
        };
        let clearance = self.planner.config().path.clearance;
        let mut discs = self.motion.grown(start, target, clearance).to_vec();
        discs.extend(self.ghosts(&[start, target]));
        let world = World {
            start,
            goal: target,
            obstacles: &discs,
        };
        let motion = self.motion();
        self.planner.set_motion(motion);
        let mut result = self.planner.plan_within(&world, call);
        // The growth may close a gap that is open: "no path" is the real field's answer.
        let real: Vec<Disc> = self.real_discs();
        if let Ok(plan) = &mut result
            && plan.exact_length.is_none()
            && discs != real
        {
            let real_world = World {
                obstacles: &real,
                ..world
            };
            plan.exact_length = self.planner.exact_length(&real_world);
        }
        Attempt {
            result,
            intent,
            phase,
            start,
            target,
            provenance: self.provenance(),
            hold: Hold::NotTried,
        }
    }

    /// The straight segment from the robot to `to`, for `intent` (an evasion, or the last
    /// bit to a standoff point), timed on the cycle's `clock`.
    fn segment_attempt(&mut self, intent: Intent, to: Point2, clock: Clock) -> Attempt {
        let start = self.pose().position();
        let waypoints = segment_points(start, to, EVASION_POINTS);
        let mut plan = self.polyline_plan(waypoints, Some(start.dist(to)), clock);
        plan.shortfall = (!plan.eval.collision_free).then_some(Shortfall::Segment);
        Attempt {
            result: Ok(plan),
            intent,
            phase: PATH_PHASE_FINAL,
            start,
            target: to,
            provenance: self.provenance(),
            hold: Hold::NotTried,
        }
    }

    /// A plan that is the polyline `waypoints` (no optimizer ran), judged against the last
    /// snapshot inflated by the clearance, timed on `clock`.
    fn polyline_plan(
        &self,
        waypoints: Vec<Point2>,
        exact_length: Option<f64>,
        clock: Clock,
    ) -> Plan {
        let clearance = self.planner.config().path.clearance;
        let inflated: Vec<Disc> = self
            .real_discs()
            .iter()
            .map(|d| d.inflated(clearance))
            .collect();
        let length = polyline_length(&waypoints);
        let min = min_clearance(&waypoints, &inflated);
        Plan {
            z: Vec::new(),
            eval: PathEval {
                cost: length,
                length,
                violation: 0.0,
                duration: travel_duration(&waypoints, self.cfg.agility.v, self.cfg.agility.w),
                min_clearance: min,
                feasible: true,
                collision_free: min >= 0.0,
            },
            exact_length,
            waypoints,
            evals: 0,
            iterations: 0,
            elapsed: clock.elapsed(),
            convergence: Vec::new(),
            shortfall: None,
        }
    }

    /// The ghost discs along the directed obstacles' tracks ([`super::track`]), none within
    /// the clearance of `keep_clear`.
    pub(super) fn ghosts(&self, keep_clear: &[Point2]) -> Vec<Disc> {
        let clearance = self.planner.config().path.clearance;
        self.snapshot.as_ref().map_or_else(Vec::new, |s| {
            self.directed
                .ghosts(&s.obstacles, self.cfg.lookahead_s, clearance, keep_clear)
        })
    }

    /// The last snapshot's discs as received.
    pub(super) fn real_discs(&self) -> Vec<Disc> {
        self.snapshot
            .as_ref()
            .map_or_else(Vec::new, |s| s.obstacles.iter().map(|m| m.disc).collect())
    }

    fn provenance(&self) -> Provenance {
        Provenance {
            obstacles: self
                .snapshot
                .as_ref()
                .map_or_else(Header::default, |s| s.header),
            state: self.state.map(|s| s.header),
            goal_seq: self.goal.seq,
        }
    }

    /// The message of `attempt`, which took `planning`: the publish rules of [`publish`]
    /// judge the path against the snapshot as received (inflated by the clearance); a
    /// collision-free path to a standoff point is `PATH_STANDOFF`, an evasive segment that
    /// is collision-free (or leaves the obstacle the robot is in) is `PATH_EVADE`.
    pub(super) fn message(
        &self,
        attempt: &Attempt,
        header: Header,
        planning: Duration,
    ) -> PlannedPath {
        let timing = Timing {
            planning_ns: u64::try_from(planning.as_nanos()).unwrap_or(u64::MAX),
            budget_ns: self
                .budget
                .time()
                .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)),
        };
        let real = self.real_discs();
        let world = World {
            start: attempt.start,
            goal: attempt.target,
            obstacles: &real,
        };
        let cfg = self.planner.config();
        let mut msg = match &attempt.result {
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
        match attempt.intent {
            Intent::Standoff { reason, .. } if msg.status == PATH_OK => {
                msg.status = PATH_STANDOFF;
                msg.reason = reason;
            }
            Intent::Evade { .. }
                if msg.status == PATH_OK
                    || (msg.status == PATH_UNSAFE && msg.reason == PATH_REASON_START_COVERED) =>
            {
                msg.status = PATH_EVADE;
                msg.reason = PATH_REASON_THREATENED;
                msg.algorithm = ALGORITHM_EXACT;
            }
            Intent::Goal if attempt.held() && msg.status == PATH_OK => {
                msg.reason = PATH_REASON_HELD;
            }
            _ => {}
        }
        msg.phase = attempt.phase;
        msg
    }
}

/// Index of the point of `points` nearest `p` (0 for no points).
fn nearest_index(points: &[Point2], p: Point2) -> usize {
    points
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.dist(p).total_cmp(&b.1.dist(p)))
        .map_or(0, |(i, _)| i)
}
