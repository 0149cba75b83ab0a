//! When a new goal waits for the next obstacle snapshot.
//!
//! A new goal replans at once, on the last snapshot, for the full budget. When the next
//! snapshot is due within that budget, the snapshot arrives while that plan runs: its own
//! path goes out up to a budget late, and the goal's path is planned on a snapshot that is
//! already old. (Measured before this change, in the first 10-minute soaks of the lean
//! profile, not committed: 7 such paths in each run, and in the 4-obstacle run every
//! snapshot → path outlier of about 61 ms came at a new goal.) So a goal that comes within
//! one budget of the next snapshot is planned on that snapshot: its first path comes at most
//! one budget later, and on fresh obstacles.

use std::time::{Duration, Instant};

/// The rhythm of the accepted snapshots, to expect the next one.
#[derive(Debug, Clone, Copy, Default)]
pub struct Cadence {
    /// When the last snapshot was accepted.
    last: Option<Instant>,
    /// The interval between the last two.
    interval: Option<Duration>,
}

impl Cadence {
    /// A snapshot was accepted at `at`.
    pub fn snapshot(&mut self, at: Instant) {
        if let Some(last) = self.last {
            self.interval = Some(at.saturating_duration_since(last));
        }
        self.last = Some(at);
    }

    /// Whether a replan for a new goal alone, at `now`, should wait for the next snapshot:
    /// it is due (the last one plus the last interval) after `now` and within `budget` of
    /// it. A late snapshot (a feed that has stopped, or not yet two snapshots) never holds a
    /// goal back.
    pub fn defer_goal(&self, now: Instant, budget: Duration) -> bool {
        let (Some(last), Some(interval)) = (self.last, self.interval) else {
            return false;
        };
        let due = last + interval;
        due > now && due - now < budget
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn a_goal_waits_only_for_a_snapshot_due_within_the_budget() {
        let t0 = Instant::now();
        let mut sut = Cadence::default();
        assert!(!sut.defer_goal(t0, 50 * MS), "no snapshot yet");
        sut.snapshot(t0);
        assert!(!sut.defer_goal(t0 + 190 * MS, 50 * MS), "no interval yet");
        sut.snapshot(t0 + 200 * MS);
        // The next one is due at 400 ms.
        assert!(
            !sut.defer_goal(t0 + 260 * MS, 50 * MS),
            "140 ms to go: plan now"
        );
        assert!(
            !sut.defer_goal(t0 + 350 * MS, 50 * MS),
            "exactly one budget: plan now"
        );
        assert!(sut.defer_goal(t0 + 351 * MS, 50 * MS));
        assert!(sut.defer_goal(t0 + 399 * MS, 50 * MS));
        assert!(!sut.defer_goal(t0 + 400 * MS, 50 * MS), "due now");
        assert!(
            !sut.defer_goal(t0 + 900 * MS, 50 * MS),
            "late: the feed may be gone"
        );
        // A faster feed (the soak's --period-ms 50 with a 50 ms budget): every goal waits,
        // at most one period.
        sut.snapshot(t0 + 1000 * MS);
        sut.snapshot(t0 + 1050 * MS);
        assert!(sut.defer_goal(t0 + 1051 * MS, 50 * MS));
    }
}
