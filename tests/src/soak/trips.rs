//! Keeps the robot driving for the whole soak: when it reaches its goal (or a trip takes too
//! long) the next goal is where the trip started, so the robot shuttles between the two ends
//! and the planner never runs out of work. Pure: the caller passes the robot state and the
//! time, and publishes the goal this returns.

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
    /// Where the current trip started, and when (ns).
    origin: Option<(Point2, u64)>,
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
            origin: None,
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
        let Some((origin, started)) = self.origin else {
            self.origin = Some((here, now_ns));
            return Action::Wait;
        };
        if let Some((goal, seq, sent)) = self.awaiting {
            if s.goal_seq == seq && s.goal().is_some_and(|g| g.dist(goal) < 1e-6) {
                self.awaiting = None;
                self.underway = false;
                self.origin = Some((origin, now_ns));
                return Action::Wait;
            }
            if now_ns.saturating_sub(sent) >= RESEND_AFTER_NS {
                self.stats.resends += 1;
                return Action::Send(goal);
            }
            return Action::Wait;
        }
        let took = now_ns.saturating_sub(started);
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
        // Back to where this trip started; the next trip starts here.
        self.origin = Some((here, now_ns));
        Action::Send(origin)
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

    /// A state at (x, y); goal seq 1 is (-4, -2), any other (0, 0).
    fn state(x: f64, y: f64, goal_seq: u64, reached: bool) -> RobotState {
        let mut s = RobotState {
            goal_seq,
            status: if reached { ROBOT_REACHED } else { 0 },
            ..RobotState::default()
        };
        s.truth.x = x;
        s.truth.y = y;
        if goal_seq == 1 {
            (s.goal_x, s.goal_y) = (-4.0, -2.0);
        }
        s
    }

    #[test]
    fn shuttles_between_the_two_ends() {
        let mut t = Trips::new(100 * S);
        assert_eq!(t.tick(None, 0), Action::Wait);
        assert_eq!(t.tick(Some(&state(-4.0, -2.0, 0, false)), 0), Action::Wait);
        assert_eq!(
            t.tick(Some(&state(0.0, 0.0, 0, false)), 5 * S),
            Action::Wait
        );
        // Arrived: back to the start.
        let a = t.tick(Some(&state(3.0, 1.0, 0, true)), 10 * S);
        assert_eq!(a, Action::Send(Point2::new(-4.0, -2.0)));
        t.sent(Point2::new(-4.0, -2.0), 1, 10 * S);
        // Still the old REACHED state: no second goal.
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, 0, true)), 11 * S),
            Action::Wait
        );
        // Taken up, but the simulator still says REACHED for a moment: not a new arrival.
        for _ in 0..2 {
            let a = t.tick(Some(&state(3.0, 1.0, 1, true)), 11 * S);
            assert_eq!(a, Action::Wait);
        }
        assert_eq!(
            t.tick(Some(&state(3.0, 1.0, 1, false)), 11 * S),
            Action::Wait
        );
        // Arrived again: back to where the second trip started.
        let a = t.tick(Some(&state(-4.0, -2.0, 1, true)), 20 * S);
        assert_eq!(a, Action::Send(Point2::new(3.0, 1.0)));
        assert_eq!(t.stats().reached, 2);
        assert!((t.stats().longest_trip_s - 10.0).abs() < 1e-9);
    }

    #[test]
    fn resends_an_ignored_goal_and_abandons_a_slow_trip() {
        let mut t = Trips::new(30 * S);
        t.tick(Some(&state(0.0, 0.0, 0, false)), 0);
        let a = t.tick(Some(&state(1.0, 0.0, 0, false)), 30 * S);
        assert_eq!(a, Action::Send(Point2::new(0.0, 0.0)));
        assert_eq!(t.stats().timed_out, 1);
        t.sent(Point2::new(0.0, 0.0), 7, 30 * S);
        assert_eq!(
            t.tick(Some(&state(1.0, 0.0, 0, false)), 31 * S),
            Action::Wait
        );
        let a = t.tick(Some(&state(1.0, 0.0, 0, false)), 32 * S);
        assert_eq!(a, Action::Send(Point2::new(0.0, 0.0)));
        assert_eq!(t.stats().resends, 1);
        t.sent(Point2::new(0.0, 0.0), 8, 32 * S);
        assert_eq!(
            t.tick(Some(&state(1.0, 0.0, 8, false)), 33 * S),
            Action::Wait
        );
        assert_eq!(t.stats().goals_sent, 2);
    }

    #[test]
    fn only_the_sent_goal_acknowledges() {
        let mut t = Trips::new(100 * S);
        t.tick(Some(&state(0.0, 0.0, 0, false)), 0);
        t.sent(Point2::new(5.0, 5.0), 1, S);
        // Seq 1 but another point (-4, -2): not ours, so it is resent after 2 s.
        assert_eq!(
            t.tick(Some(&state(0.0, 0.0, 1, false)), 2 * S),
            Action::Wait
        );
        let a = t.tick(Some(&state(0.0, 0.0, 1, false)), 3 * S);
        assert_eq!(a, Action::Send(Point2::new(5.0, 5.0)));
    }
}
