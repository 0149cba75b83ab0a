//! The deadline guard: the planner is given the budget minus what recent cycles overshot
//! it by, so that the whole planning call (the last optimizer iteration, the polish step,
//! the final evaluation) ends within the budget. Only a time budget is guarded; an
//! evaluation or iteration budget passes unchanged. Pure: the caller measures the times.

use std::time::Duration;

use crate::optim::Budget;

/// Overshoots remembered.
const WINDOW: usize = 16;
/// Margin on top of the largest remembered overshoot.
const MARGIN: Duration = Duration::from_micros(50);
/// The guard never takes more than this share of the budget (1/`MAX_SHARE_DIV`).
const MAX_SHARE_DIV: u32 = 10;

/// Keeps the largest overshoot of the last [`WINDOW`] cycles.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeadlineGuard {
    budget: Duration,
    recent: [Duration; WINDOW],
    next: usize,
}

impl DeadlineGuard {
    /// A guard for `budget`, starting with no overshoot seen.
    pub fn new(budget: Duration) -> Self {
        Self {
            budget,
            recent: [Duration::ZERO; WINDOW],
            next: 0,
        }
    }

    /// The budget to give the planner for `budget`: a time budget less the guard (see
    /// [`DeadlineGuard::inner_budget`]), any other budget as it is.
    pub fn guarded(&self, budget: Budget) -> Budget {
        match budget {
            Budget::Time(_) => Budget::Time(self.inner_budget()),
            other => other,
        }
    }

    /// The time budget to give the planner: the budget minus the largest recent overshoot and
    /// [`MARGIN`], at least 9/10 of the budget.
    pub fn inner_budget(&self) -> Duration {
        let worst = self.recent.iter().max().copied().unwrap_or_default();
        let guard = (worst + MARGIN).min(self.budget / MAX_SHARE_DIV);
        self.budget.saturating_sub(guard)
    }

    /// Records a planning call that was given `inner` and took `planning` (a budget that is
    /// not a time budget is not recorded).
    pub fn record(&mut self, inner: Budget, planning: Duration) {
        if let Budget::Time(inner) = inner {
            self.recent[self.next] = planning.saturating_sub(inner);
            self.next = (self.next + 1) % WINDOW;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);
    const US: Duration = Duration::from_micros(1);

    #[test]
    fn starts_with_the_margin_only() {
        let sut = DeadlineGuard::new(50 * MS);
        assert_eq!(sut.inner_budget(), 50 * MS - MARGIN);
    }

    #[test]
    fn subtracts_the_largest_recent_overshoot_until_it_leaves_the_window() {
        let mut sut = DeadlineGuard::new(50 * MS);
        let inner = sut.inner_budget();
        sut.record(Budget::Time(inner), inner + 300 * US);
        assert_eq!(sut.inner_budget(), 50 * MS - 300 * US - MARGIN);
        // Early finishes do not count as negative overshoots.
        for _ in 1..WINDOW {
            sut.record(Budget::Time(sut.inner_budget()), MS);
            assert_eq!(sut.inner_budget(), 50 * MS - 300 * US - MARGIN);
        }
        sut.record(Budget::Time(sut.inner_budget()), MS);
        assert_eq!(sut.inner_budget(), 50 * MS - MARGIN);
    }

    #[test]
    fn never_takes_more_than_a_tenth_of_the_budget() {
        let mut sut = DeadlineGuard::new(20 * MS);
        sut.record(Budget::Time(sut.inner_budget()), 100 * MS);
        assert_eq!(sut.guarded(Budget::Evaluations(7)), Budget::Evaluations(7));
        assert_eq!(sut.inner_budget(), 18 * MS);
    }
}
