//! Keeps the robot driving for the whole soak: the two ends are where the robot first was and
//! its first goal (the scenario's start and goal); when it reaches its goal, or a trip takes
//! too long, the next goal is the end farther from where it is now. So it shuttles between
//! start and goal and the planner never runs out of work, and a robot stuck half-way is sent
//! to an end that is far away (never to where it already is). Pure: the caller passes the
//! robot state and the time, and publishes the goal this returns.

use ipc_types::{Point2, ROBOT_REACHED, RobotState};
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
    stats: TripStats,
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
    /// A cycler that abandons a trip after `timeout_ns`.
    pub fn new(timeout_ns: u64) -> Self {
        Self {
            timeout_ns,
            ends: None,
            started_ns: 0,
            awaiting: None,
            underway: false,
            stats: TripStats::default(),
        }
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
            self.started_ns = now_ns;
            return Action::Wait;
        };
        if let Some((goal, seq, sent)) = self.awaiting {
            if s.goal_seq == seq && s.goal().is_some_and(|g| g.dist(goal) < 1e-6) {
                self.awaiting = None;
                self.underway = false;
                self.started_ns = now_ns;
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
        let mut t = Trips::new(100 * S);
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
        let mut t = Trips::new(30 * S);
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
        let mut t = Trips::new(100 * S);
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
}
