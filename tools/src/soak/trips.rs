//! Keeps the robot driving for the whole soak: the two ends are where the robot first was and
//! its first goal (the scenario's start and goal); when it reaches its goal, or a trip takes
//! too long, the next goal is the end farther from where it is now. So it shuttles between
//! start and goal and the planner never runs out of work, and a robot stuck half-way is sent
//! to an end that is far away (never to where it already is). Pure: the caller passes the
//! robot state, the obstacles and the time, and publishes the goal this returns.
//!
//! A trip that times out is explained against the ground truth ([`Trips::watch`]): for how
//! much of it the goal lay inside an obstacle grown by the robot's radius (no robot could
//! stand there: *blocked*) or by the planner's clearance (the planner waits at a standoff
//! then: *covered*), and the longest stretch in which it was free of both.

use ipc_types::{Disc, Point2, Pose2, ROBOT_REACHED, RobotState};
use serde::Serialize;

/// A goal not acknowledged by the simulator (its `goal_seq` in the robot state) within this
/// many nanoseconds is sent again.
pub const RESEND_AFTER_NS: u64 = 2_000_000_000;

/// The goal-cycling state machine.
#[derive(Debug, Clone)]
pub struct Trips {
    /// Longest trip before the robot is sent back anyway (ns).
    timeout_ns: u64,
    /// The two ends: the first position and the first goal.
    ends: Option<[Point2; 2]>,
    /// When the current trip started (ns).
    started_ns: u64,
    /// The goal sent last: its point, seq, and when it was sent (ns); `None` once acknowledged.
    awaiting: Option<(Point2, u64, u64)>,
    /// The current trip has shown a state without REACHED (the simulator may still report
    /// the previous goal's REACHED right after taking up a new goal).
    underway: bool,
    /// The current trip's goal (`None` before the first state).
    goal: Option<Point2>,
    /// The current trip's goal against the obstacles.
    watch: GoalWatch,
    /// Robot radius and planner clearance the goal is watched with (m).
    radii: GoalRadii,
    /// When the first trip started (ns).
    first_ns: Option<u64>,
    stats: TripStats,
}

/// The two radii a goal is watched with (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalRadii {
    /// The robot's radius: an obstacle nearer than this to the goal blocks it.
    pub robot: f64,
    /// The planner's clearance: an obstacle nearer than this covers it.
    pub clearance: f64,
}

/// How the current trip's goal stood against the obstacles so far (ns).
#[derive(Debug, Clone, Copy, Default)]
struct GoalWatch {
    /// The last call of [`Trips::watch`] in this trip, and whether the goal was free and
    /// whether it was blocked then.
    last: Option<(u64, bool, bool)>,
    blocked_ns: u64,
    covered_ns: u64,
    /// Start of the current free stretch.
    free_since_ns: Option<u64>,
    longest_free_ns: u64,
    /// When the longest free stretch began (the first of equally long ones).
    longest_free_from_ns: u64,
}

impl GoalWatch {
    /// Counts the stretch since the last call as the state the goal was in then.
    fn advance(&mut self, now_ns: u64) {
        if let Some((last, was_free, was_blocked)) = self.last {
            let dt = now_ns.saturating_sub(last);
            if !was_free {
                self.covered_ns += dt;
            }
            if was_blocked {
                self.blocked_ns += dt;
            }
        }
    }

    /// Ends the current free stretch (if any) at `now_ns`.
    fn close_free(&mut self, now_ns: u64) {
        if let Some(since) = self.free_since_ns.take() {
            let stretch = now_ns.saturating_sub(since);
            if stretch > self.longest_free_ns {
                self.longest_free_ns = stretch;
                self.longest_free_from_ns = since;
            }
        }
    }
}

/// A trip abandoned at the timeout, explained against the ground truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimedOutTrip {
    /// When it started, counted from the first trip's start (s).
    pub started_s: f64,
    /// Its goal.
    pub goal: [f64; 2],
    /// Share of the trip in which the goal lay within the robot's radius of an obstacle: a
    /// robot standing there would have touched it (%).
    pub goal_blocked_pct: f64,
    /// Share of the trip in which the goal lay within the planner's clearance of an obstacle
    /// (blocked included): the planner waits at a standoff then (%).
    pub goal_covered_pct: f64,
    /// Longest stretch of the trip in which the goal was outside the clearance of every
    /// obstacle (s).
    pub longest_free_s: f64,
    /// When that stretch began, counted from the trip's start (s; 0 when there was none).
    pub longest_free_from_s: f64,
    /// Where the robot was at the timeout, from its goal (m).
    pub end_distance_m: f64,
}

/// What happened to the trips.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TripStats {
    /// Trips that ended with the robot at its goal.
    pub reached: u64,
    /// Trips abandoned after the timeout.
    pub timed_out: u64,
    /// Goals sent (including resends).
    pub goals_sent: u64,
    /// Goals sent again because the simulator did not take them up.
    pub resends: u64,
    /// Longest completed trip (s).
    pub longest_trip_s: f64,
    /// Every trip abandoned at the timeout, explained.
    pub timed_out_trips: Vec<TimedOutTrip>,
}

/// What the caller should do after [`Trips::tick`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Nothing.
    Wait,
    /// Publish this goal, then call [`Trips::sent`] with its seq.
    Send(Point2),
}

impl Trips {
    /// A cycler that abandons a trip after `timeout_ns` and explains it with `radii`.
    pub fn new(timeout_ns: u64, radii: GoalRadii) -> Self {
        Self {
            timeout_ns,
            ends: None,
            started_ns: 0,
            awaiting: None,
            underway: false,
            goal: None,
            watch: GoalWatch::default(),
            radii,
            first_ns: None,
            stats: TripStats::default(),
        }
    }

    /// Looks at the obstacles now (the ground truth) against the current trip's goal; call it
    /// before [`Trips::tick`] on every tick. Each stretch between two calls counts as the
    /// state the goal was in at its start.
    pub fn watch(&mut self, obstacles: &[Disc], now_ns: u64) {
        let Some(goal) = self.goal else { return };
        if self.awaiting.is_some() {
            return;
        }
        let gap = robot_sim::clearance(Pose2::new(goal.x, goal.y, 0.0), obstacles, 0.0);
        let w = &mut self.watch;
        w.advance(now_ns);
        let free = gap >= self.radii.clearance;
        if !free {
            w.close_free(now_ns);
        } else if w.free_since_ns.is_none() {
            w.free_since_ns = Some(now_ns);
        }
        w.last = Some((now_ns, free, gap < self.radii.robot));
    }

    /// The figures so far.
    pub fn stats(&self) -> &TripStats {
        &self.stats
    }

    /// Looks at the newest robot state at `now_ns` and says whether to send a goal.
    pub fn tick(&mut self, state: Option<&RobotState>, now_ns: u64) -> Action {
        let Some(s) = state else {
            return Action::Wait;
        };
        let here = Point2::new(s.truth.x, s.truth.y);
        let Some(ends) = self.ends else {
            let goal = s.goal().unwrap_or(here);
            self.ends = Some([here, goal]);
            self.start_trip(goal, now_ns);
            self.first_ns = Some(now_ns);
            return Action::Wait;
        };
        if let Some((goal, seq, sent)) = self.awaiting {
            if s.goal_seq == seq && s.goal().is_some_and(|g| g.dist(goal) < 1e-6) {
                self.awaiting = None;
                self.underway = false;
                self.start_trip(goal, now_ns);
                return Action::Wait;
            }
            if now_ns.saturating_sub(sent) >= RESEND_AFTER_NS {
                self.stats.resends += 1;
                return Action::Send(goal);
            }
            return Action::Wait;
        }
        let took = now_ns.saturating_sub(self.started_ns);
        if !s.has(ROBOT_REACHED) {
            self.underway = true;
        }
        if s.has(ROBOT_REACHED) && self.underway {
            self.stats.reached += 1;
            self.stats.longest_trip_s = self.stats.longest_trip_s.max(took as f64 * 1e-9);
        } else if took >= self.timeout_ns {
            self.stats.timed_out += 1;
            let explained = self.explain(here, now_ns);
            self.stats.timed_out_trips.extend(explained);
        } else {
            return Action::Wait;
        }
        self.started_ns = now_ns;
        let far = if here.dist(ends[0]) >= here.dist(ends[1]) {
            ends[0]
        } else {
            ends[1]
        };
        Action::Send(far)
    }

    /// A trip to `goal` starts at `now_ns`.
    fn start_trip(&mut self, goal: Point2, now_ns: u64) {
        self.started_ns = now_ns;
        self.goal = Some(goal);
        self.watch = GoalWatch::default();
    }

    /// The current trip, abandoned at `now_ns` with the robot at `here`, against the ground
    /// truth [`Trips::watch`] saw.
    fn explain(&self, here: Point2, now_ns: u64) -> Option<TimedOutTrip> {
        let goal = self.goal?;
        let mut w = self.watch;
        w.advance(now_ns);
        w.close_free(now_ns);
        let took = now_ns.saturating_sub(self.started_ns).max(1) as f64;
        let pct = |ns: u64| 100.0 * ns as f64 / took;
        Some(TimedOutTrip {
            started_s: self.started_ns.saturating_sub(self.first_ns.unwrap_or(0)) as f64 * 1e-9,
            goal: [goal.x, goal.y],
            goal_blocked_pct: pct(w.blocked_ns),
            goal_covered_pct: pct(w.covered_ns),
            longest_free_s: w.longest_free_ns as f64 * 1e-9,
            longest_free_from_s: if w.longest_free_ns > 0 {
                w.longest_free_from_ns.saturating_sub(self.started_ns) as f64 * 1e-9
            } else {
                0.0
            },
            end_distance_m: here.dist(goal),
        })
    }

    /// The goal `p` went out with sequence number `seq` at `now_ns`.
    pub fn sent(&mut self, p: Point2, seq: u64, now_ns: u64) {
        self.stats.goals_sent += 1;
        self.awaiting = Some((p, seq, now_ns));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: u64 = 1_000_000_000;
    const A: Point2 = Point2::new(-4.0, -2.0);
    const B: Point2 = Point2::new(3.0, 1.0);
    const RADII: GoalRadii = GoalRadii {
        robot: 0.2,
        clearance: 0.3,
    };

    /// A state at (x, y) pursuing `goal` with `goal_seq`.
    fn state(x: f64, y: f64, goal: Point2, goal_seq: u64, reached: bool) -> RobotState {
        let mut s = RobotState {
            goal_seq,
            goal_x: goal.x,
            goal_y: goal.y,
            status: if reached { ROBOT_REACHED } else { 0 },
            ..RobotState::default()
        };
        (s.truth.x, s.truth.y) = (x, y);
        s
    }

    #[test]
    fn shuttles_between_start_and_goal() {
        let mut t = Trips::new(100 * S, RADII);
        assert_eq!(t.tick(None, 0), Action::Wait);
        assert_eq!(
            t.tick(Some(&state(-4.0, -2.0, B, 0, false)), 0),
            Action::Wait
        );
        assert_eq!(
            t.tick(Some(&state(0.0, 0.0, B, 0, false)), 5 * S),
            Action::Wait
        );
        // Arrived: back to the start.
        let a = t.tick(Some(&state(3.0, 1.0, B, 0, true)), 10 * S);
        assert_eq!(a, Action::Send(A));
        t.sent(A, 1, 10 * S);
        // Still the old REACHED state: no second goal.
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, B, 0, true)), 11 * S),
            Action::Wait
        );
        // Taken up, but the simulator still says REACHED for a moment: not a new arrival.
        for _ in 0..2 {
            let a = t.tick(Some(&state(3.0, 1.0, A, 1, true)), 11 * S);
            assert_eq!(a, Action::Wait);
        }
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, A, 1, false)), 11 * S),
            Action::Wait
        );
        // Arrived again: back to the goal.
        let a = t.tick(Some(&state(-4.0, -2.0, A, 1, true)), 20 * S);
        assert_eq!(a, Action::Send(B));
        assert_eq!(t.stats().reached, 2);
        assert!((t.stats().longest_trip_s - 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_stuck_robot_goes_to_the_far_end_never_where_it_is() {
        let mut t = Trips::new(30 * S, RADII);
        t.tick(Some(&state(-4.0, -2.0, B, 0, false)), 0);
        // Stuck near B for the whole trip: sent to A.
        let a = t.tick(Some(&state(1.0, 0.5, B, 0, false)), 30 * S);
        assert_eq!(a, Action::Send(A));
        t.sent(A, 1, 30 * S);
        t.tick(Some(&state(1.0, 0.5, A, 1, false)), 31 * S);
        // Still stuck there after the next timeout: A again, not its own position.
        let a = t.tick(Some(&state(1.0, 0.5, A, 1, false)), 61 * S);
        assert_eq!(a, Action::Send(A));
        assert_eq!(t.stats().timed_out, 2);
        assert_eq!(t.stats().reached, 0);
    }

    #[test]
    fn resends_a_goal_until_the_simulator_takes_it_up() {
        let mut t = Trips::new(100 * S, RADII);
        t.tick(Some(&state(-4.0, -2.0, B, 0, false)), 0);
        t.tick(Some(&state(-3.0, -2.0, B, 0, false)), S);
        let a = t.tick(Some(&state(3.0, 1.0, B, 0, true)), 10 * S);
        assert_eq!(a, Action::Send(A));
        t.sent(A, 1, 10 * S);
        // Seq 1 but another point: not ours; resent 2 s after sending.
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, B, 1, true)), 11 * S),
            Action::Wait
        );
        let a = t.tick(Some(&state(3.0, 1.0, B, 0, true)), 12 * S);
        assert_eq!(a, Action::Send(A));
        assert_eq!(t.stats().resends, 1);
        t.sent(A, 2, 12 * S);
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, A, 2, false)), 13 * S),
            Action::Wait
        );
        assert_eq!(t.stats().goals_sent, 2);
        assert_eq!(t.stats().reached, 1);
    }

    #[test]
    fn a_timed_out_trip_says_how_long_its_goal_was_blocked_covered_and_free() {
        let mut t = Trips::new(100 * S, RADII);
        // The goal B with an obstacle of radius 1 at distance d from it: gap d - 1.
        let at = |d: f64| [Disc::new(B.x + d, B.y, 1.0)];
        t.watch(&at(1.0), 0); // before the first state: no trip, nothing counted
        t.tick(Some(&state(-4.0, -2.0, B, 0, false)), 0);
        t.watch(&at(2.0), 0); // free for 10 s
        t.watch(&at(1.25), 10 * S); // covered (gap 0.25 < 0.3) for 20 s
        t.watch(&at(1.1), 30 * S); // blocked (gap 0.1 < 0.2) for 40 s
        t.watch(&at(1.5), 70 * S); // free for the last 30 s
        t.tick(Some(&state(0.0, 1.0, B, 0, false)), 70 * S);
        let a = t.tick(Some(&state(0.0, 1.0, B, 0, false)), 100 * S);
        assert_eq!(a, Action::Send(A));
        assert_eq!(t.stats().timed_out, 1);
        let trip = &t.stats().timed_out_trips[0];
        assert_eq!(trip.goal, [B.x, B.y]);
        assert_eq!(trip.started_s, 0.0);
        assert!((trip.goal_blocked_pct - 40.0).abs() < 1e-9, "{trip:?}");
        assert!((trip.goal_covered_pct - 60.0).abs() < 1e-9, "{trip:?}");
        assert!((trip.longest_free_s - 30.0).abs() < 1e-9, "{trip:?}");
        assert!(
            (trip.longest_free_from_s - 70.0).abs() < 1e-9,
            "the last 30 s: {trip:?}"
        );
        assert!((trip.end_distance_m - 3.0).abs() < 1e-9);
        // The next trip (to A, once taken up) starts its own watch: while its goal is not
        // yet acknowledged nothing is counted.
        t.sent(A, 1, 100 * S);
        t.watch(&[Disc::new(A.x, A.y, 1.0)], 100 * S);
        t.tick(Some(&state(0.0, 1.0, A, 1, false)), 101 * S);
        t.watch(&[Disc::new(A.x, A.y, 1.0)], 101 * S);
        t.tick(Some(&state(0.0, 1.0, A, 1, false)), 201 * S);
        let trip = &t.stats().timed_out_trips[1];
        assert_eq!(trip.goal, [A.x, A.y]);
        assert!((trip.started_s - 101.0).abs() < 1e-9);
        assert!((trip.goal_blocked_pct - 100.0).abs() < 1e-9, "{trip:?}");
        assert_eq!(trip.longest_free_s, 0.0);
        assert_eq!(trip.longest_free_from_s, 0.0);
    }
}
