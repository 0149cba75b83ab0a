//! Budgets and the one clock that measures them.
//!
//! A [`Budget`] is what a caller grants: iterations, evaluations or wall time; it travels
//! unchanged from the command line to the planner. A planning call starts one [`Clock`] (the
//! only code of this crate that reads the time) and hands each of its phases (seeding, the
//! swarm, the polish race) an [`Allowance`]: a budget started on that clock. Every phase
//! asks its allowance the same two questions, so one rule decides when anything stops:
//! [`Allowance::progress`] ("how far along am I", the `tau` of SPEC §4, or `None`: stop) and
//! [`Allowance::left`] ("what remains", as a budget for the next phase).

use std::time::{Duration, Instant};

/// When to stop, and how progress `tau` in [0, 1) is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// `T` iterations; `tau = t / T`. Reproducible from the seed.
    Iterations(usize),
    /// At least this many objective calls; `tau = evals / max_evals`. Reproducible.
    Evaluations(u64),
    /// Wall-clock budget (the paper's 10 s); `tau = elapsed / budget`, read once at the top
    /// of each iteration. Not reproducible.
    Time(Duration),
}

impl Budget {
    /// `share` (0..=1) of this budget: evaluations rounded (at least 1), time scaled; an
    /// iteration budget is not split (each phase runs its own count).
    pub fn scaled(self, share: f64) -> Budget {
        match self {
            Budget::Iterations(t) => Budget::Iterations(t),
            Budget::Evaluations(e) => {
                Budget::Evaluations(((e as f64) * share).round().max(1.0) as u64)
            }
            Budget::Time(d) => Budget::Time(d.mul_f64(share)),
        }
    }

    /// One `parts`-th of this budget (integer division of evaluations and iterations).
    pub fn divided(self, parts: u32) -> Budget {
        let parts = parts.max(1);
        match self {
            Budget::Iterations(t) => Budget::Iterations(t / parts as usize),
            Budget::Evaluations(e) => Budget::Evaluations(e / u64::from(parts)),
            Budget::Time(d) => Budget::Time(d / parts),
        }
    }

    /// The time budget, if this is one.
    pub fn time(self) -> Option<Duration> {
        match self {
            Budget::Time(d) => Some(d),
            _ => None,
        }
    }
}

/// The clock of one planning call: started once, read by every phase's [`Allowance`].
#[derive(Debug, Clone, Copy)]
pub struct Clock {
    start: Instant,
}

impl Clock {
    /// A clock starting now.
    pub fn start() -> Self {
        Self {
            start: Instant::now(),
        }
    }

    /// Time since the clock started.
    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }
}

/// A budget being spent: granted at some moment of a [`Clock`].
#[derive(Debug, Clone, Copy)]
pub struct Allowance {
    budget: Budget,
    clock: Clock,
    from: Duration,
}

impl Allowance {
    /// `budget`, starting now on `clock`.
    pub fn new(budget: Budget, clock: Clock) -> Self {
        Self {
            budget,
            clock,
            from: clock.elapsed(),
        }
    }

    /// `budget`, counted from `clock`'s start: time the caller spent on `clock` before the
    /// call is spent from a time budget too.
    pub fn from_start(budget: Budget, clock: Clock) -> Self {
        Self {
            budget,
            clock,
            from: Duration::ZERO,
        }
    }

    /// The budget granted.
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// The clock it is measured on.
    pub fn clock(&self) -> Clock {
        self.clock
    }

    /// Progress `tau` in [0, 1) after `iterations` iterations and `evals` evaluations spent
    /// on this allowance, or `None` once it is used up (a time budget reads the clock).
    pub fn progress(&self, iterations: usize, evals: u64) -> Option<f64> {
        match self.budget {
            Budget::Iterations(max) if iterations < max => Some(iterations as f64 / max as f64),
            Budget::Evaluations(max) if evals < max => Some(evals as f64 / max as f64),
            Budget::Time(max) => {
                let spent = self.clock.elapsed().saturating_sub(self.from);
                (spent < max).then(|| spent.as_secs_f64() / max.as_secs_f64())
            }
            _ => None,
        }
    }

    /// True once `evals` evaluations (or the time) used the allowance up; an iteration
    /// budget is never used up by evaluations.
    pub fn exhausted(&self, evals: u64) -> bool {
        match self.budget {
            Budget::Iterations(_) => false,
            _ => self.progress(0, evals).is_none(),
        }
    }

    /// What remains after `evals` evaluations, as a budget for a later phase: the
    /// evaluations not spent, or the time until this allowance's deadline.
    pub fn left(&self, evals: u64) -> Budget {
        match self.budget {
            Budget::Iterations(t) => Budget::Iterations(t),
            Budget::Evaluations(e) => Budget::Evaluations(e.saturating_sub(evals)),
            Budget::Time(d) => {
                let spent = self.clock.elapsed().saturating_sub(self.from);
                Budget::Time(d.saturating_sub(spent))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluation_and_iteration_progress_is_the_share_spent() {
        let clock = Clock::start();
        let sut = Allowance::new(Budget::Evaluations(200), clock);
        assert_eq!(sut.progress(7, 50), Some(0.25));
        assert_eq!(sut.progress(0, 200), None);
        assert!(sut.exhausted(200) && !sut.exhausted(199));
        assert_eq!(sut.left(150), Budget::Evaluations(50));
        assert_eq!(sut.left(300), Budget::Evaluations(0));
        let sut = Allowance::new(Budget::Iterations(4), clock);
        assert_eq!(sut.progress(1, 1_000_000), Some(0.25));
        assert_eq!(sut.progress(4, 0), None);
        assert!(!sut.exhausted(u64::MAX));
    }

    #[test]
    fn a_time_allowance_counts_from_when_it_was_granted() {
        let clock = Clock::start();
        let zero = Allowance::new(Budget::Time(Duration::ZERO), clock);
        assert_eq!(zero.progress(0, 0), None);
        let long = Allowance::new(Budget::Time(Duration::from_secs(3600)), clock);
        let tau = long.progress(0, 0).expect("an hour is not over");
        assert!((0.0..1e-3).contains(&tau));
        let left = long.left(0).time().expect("a time budget");
        assert!(left <= Duration::from_secs(3600) && left > Duration::from_secs(3599));
    }

    #[test]
    fn budgets_scale_and_divide() {
        assert_eq!(
            Budget::Evaluations(1000).scaled(0.7),
            Budget::Evaluations(700)
        );
        assert_eq!(Budget::Evaluations(1).scaled(0.1), Budget::Evaluations(1));
        assert_eq!(Budget::Iterations(9).scaled(0.5), Budget::Iterations(9));
        assert_eq!(
            Budget::Time(Duration::from_millis(10)).scaled(0.5),
            Budget::Time(Duration::from_millis(5))
        );
        assert_eq!(Budget::Evaluations(10).divided(3), Budget::Evaluations(3));
        assert_eq!(
            Budget::Time(Duration::from_millis(9)).divided(3),
            Budget::Time(Duration::from_millis(3))
        );
    }
}
