//! The facts the daemon logs: which stream a message came on, reject counts per stream and
//! kind (so a flood of bad messages is logged once per kind), and planning-time summaries.

use std::time::Duration;

use ipc_types::{MessageError, MessageErrorKind};

use crate::optim::Budget;

/// Planning slower than the budget by more than this is an overrun (WARN).
pub const OVERRUN_SLACK: Duration = Duration::from_millis(5);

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
