//! The replanning figures of a soak, built incrementally from what the observer saw.
//!
//! Snapshots and paths are fed in batches ([`Figures::ingest`]) and processed in the order
//! they were *published* (their CLOCK_MONOTONIC header stamps, one clock on one machine),
//! with a hold-back window so a message received a little late is still put in its place.
//! Memory stays bounded: only unresolved snapshots and the hold-back window are kept.
//!
//! Definitions (per path `p` planned on snapshot `q = p.obstacles_seq`):
//! - *latency*: `p.stamp − q.stamp`, for the first path planned on each snapshot only (a
//!   replan on the same snapshot is counted as `extra_replans`), and not for the first path
//!   to a new goal (`goal_replans`: the planner idles while the robot is at its goal and
//!   replans when the goal message comes, on the snapshot it has, however old);
//! - *planning time*: `p.planning_ns`, every path; an *overrun* is `planning_ns > budget_ns`,
//!   its amount goes to `overrun_us`;
//! - a snapshot older than `q` still unplanned when `p` appears got no path: *superseded*
//!   when it was published while the planner was busy (before the previous path), else
//!   *skipped* (the planner was idle and still did not plan it);
//! - snapshots left unplanned when a new goal's first path appears came while the planner
//!   idled at the reached goal: `idle_at_goal`, neither planned nor missed;
//! - `p` is *stale* when a snapshot newer than `q` was published before `p`;
//! - an *early* path (`PATH_PHASE_EARLY`: the planner's quick safe answer to a snapshot that
//!   cut the current path, a final one follows) counts only in `early_latency_us`,
//!   `early_paths` and `early_by_status`; everything else above is about final paths;
//! - a final `OK` path with reason `HELD` (the planner ran out of time and kept the current
//!   path) counts in `by_status` as OK and in `held_paths`.
//!
//! Snapshots published before the planner's first path (start-up) are not counted; those
//! still unplanned at the end are reported as `pending_at_end`, not as missed.

use std::collections::VecDeque;

use hdrhistogram::Histogram;
use ipc_types::{PATH_OK, PATH_PHASE_EARLY, PATH_REASON_HELD, path_is_followable};

use crate::observer::{PathSeen, SnapshotSeen};

/// A histogram of microseconds, 1 µs to 1 h, 3 significant digits.
pub fn histogram_us() -> Histogram<u64> {
    Histogram::new_with_bounds(1, 3_600_000_000, 3).expect("valid histogram bounds")
}

/// Unresolved snapshots beyond this many are counted as missed (bounds memory when the
/// planner stops publishing).
const MAX_PENDING: usize = 65_536;

/// The facts of one path that the figures need.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PathFacts {
    stamp_ns: u64,
    obstacles_seq: u64,
    obstacles_stamp_ns: u64,
    planning_ns: u64,
    budget_ns: u64,
    status: u32,
    reason: u32,
    phase: u32,
    goal_seq: u64,
}

/// Paths per `PATH_*` status code (index = code; 0 OK … 5 EVADE).
pub type ByStatus = [u64; 6];

fn count_status(by: &mut ByStatus, status: u32) {
    if let Some(n) = by.get_mut(status as usize) {
        *n += 1;
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    Snapshot { seq: u64, stamp_ns: u64 },
    Path(PathFacts),
}

impl Event {
    fn stamp(&self) -> u64 {
        match self {
            Event::Snapshot { stamp_ns, .. } => *stamp_ns,
            Event::Path(p) => p.stamp_ns,
        }
    }
}

/// Latency over time, in fixed-width bins (max and mean per bin).
#[derive(Debug, Clone)]
pub struct Series {
    origin_ns: u64,
    bin_ns: u64,
    /// (bin index, max µs, sum µs, count)
    bins: Vec<(u64, u64, u64, u64)>,
}

impl Series {
    /// Bins of `bin_ns` counted from `origin_ns`.
    pub fn new(origin_ns: u64, bin_ns: u64) -> Self {
        Self {
            origin_ns,
            bin_ns: bin_ns.max(1),
            bins: Vec::new(),
        }
    }

    fn push(&mut self, at_ns: u64, us: u64) {
        let bin = at_ns.saturating_sub(self.origin_ns) / self.bin_ns;
        match self.bins.last_mut() {
            Some(b) if b.0 == bin => {
                b.1 = b.1.max(us);
                b.2 += us;
                b.3 += 1;
            }
            _ => self.bins.push((bin, us, us, 1)),
        }
    }

    /// `(bin centre s, max ms)` per bin.
    pub fn max_ms(&self) -> Vec<(f64, f64)> {
        self.points(|b| b.1 as f64)
    }

    /// `(bin centre s, mean ms)` per bin.
    pub fn mean_ms(&self) -> Vec<(f64, f64)> {
        self.points(|b| b.2 as f64 / b.3 as f64)
    }

    fn points(&self, f: impl Fn(&(u64, u64, u64, u64)) -> f64) -> Vec<(f64, f64)> {
        let w = self.bin_ns as f64 * 1e-9;
        self.bins
            .iter()
            .map(|b| ((b.0 as f64 + 0.5) * w, f(b) * 1e-3))
            .collect()
    }
}

/// Counters and histograms of the replanning behaviour.
#[derive(Debug)]
pub struct Figures {
    /// Snapshot published → first final path planned on it published (µs).
    pub latency_us: Histogram<u64>,
    /// Snapshot published → early path planned on it published (µs): how fast the planner
    /// answered a snapshot that made the current path unsafe.
    pub early_latency_us: Histogram<u64>,
    /// Early paths published.
    pub early_paths: u64,
    /// Early paths per status.
    pub early_by_status: ByStatus,
    /// Final paths per status.
    pub by_status: ByStatus,
    /// Planning time of every path (µs).
    pub planning_us: Histogram<u64>,
    /// By how much each overrunning path exceeded its budget (µs).
    pub overrun_us: Histogram<u64>,
    /// Latency over time.
    pub series: Series,
    /// Snapshots counted (published from the first planned one on).
    pub snapshots: u64,
    /// Snapshots ignored because they came before the planner's first path.
    pub startup_snapshots: u64,
    /// Snapshots that got a path.
    pub planned: u64,
    /// Snapshots that got no path although the planner was idle when they came.
    pub skipped: u64,
    /// Snapshots that got no path because a newer one came while the planner was busy.
    pub superseded: u64,
    /// Paths published.
    pub paths: u64,
    /// Paths planned again on a snapshot that already had one, for the same goal.
    pub extra_replans: u64,
    /// First paths to a new goal (not in the latency).
    pub goal_replans: u64,
    /// Snapshots that came while the planner idled at a reached goal.
    pub idle_at_goal: u64,
    /// Paths planned on a snapshot older than the newest published before them.
    pub stale_paths: u64,
    /// Largest number of snapshots a stale path was behind.
    pub stale_max_behind: u64,
    /// Paths whose planning time exceeded their budget.
    pub overruns: u64,
    /// Final paths a robot must not follow (`UNSAFE`, `NO_PATH`, `STALE`); a `STANDOFF` or
    /// `EVADE` path is a safe, deliberate answer and is counted in `by_status` only.
    pub paths_not_ok: u64,
    /// Final OK paths that are the current path held (reason `HELD`): the planner ran out
    /// of time before it found a collision-free one.
    pub held_paths: u64,
    /// Budget the planner reported (ns, the last path's).
    pub budget_ns: u64,
    pending: VecDeque<(u64, u64)>,
    queue: Vec<Event>,
    newest_snapshot: Option<(u64, u64)>,
    last_path: Option<PathFacts>,
    last_first_seq: Option<u64>,
}

impl Figures {
    /// Empty figures; latency bins of `bin_ns` from `origin_ns`.
    pub fn new(origin_ns: u64, bin_ns: u64) -> Self {
        Self {
            latency_us: histogram_us(),
            early_latency_us: histogram_us(),
            early_paths: 0,
            early_by_status: [0; 6],
            by_status: [0; 6],
            planning_us: histogram_us(),
            overrun_us: histogram_us(),
            series: Series::new(origin_ns, bin_ns),
            snapshots: 0,
            startup_snapshots: 0,
            planned: 0,
            skipped: 0,
            superseded: 0,
            paths: 0,
            extra_replans: 0,
            goal_replans: 0,
            idle_at_goal: 0,
            stale_paths: 0,
            stale_max_behind: 0,
            overruns: 0,
            paths_not_ok: 0,
            held_paths: 0,
            budget_ns: 0,
            pending: VecDeque::new(),
            queue: Vec::new(),
            newest_snapshot: None,
            last_path: None,
            last_first_seq: None,
        }
    }

    /// Queues observed messages (any order) for processing.
    pub fn ingest(&mut self, snapshots: &[SnapshotSeen], paths: &[PathSeen]) {
        self.queue.extend(snapshots.iter().map(|s| Event::Snapshot {
            seq: s.seq,
            stamp_ns: s.stamp_ns,
        }));
        self.queue.extend(paths.iter().map(|p| {
            Event::Path(PathFacts {
                stamp_ns: p.msg.header.stamp_ns,
                obstacles_seq: p.msg.obstacles_seq,
                obstacles_stamp_ns: p.msg.obstacles_stamp_ns,
                planning_ns: p.msg.planning_ns,
                budget_ns: p.msg.budget_ns,
                status: p.msg.status,
                reason: p.msg.reason,
                phase: p.msg.phase,
                goal_seq: p.msg.goal_seq,
            })
        }));
    }

    /// Processes every queued message published before `cutoff_ns` (`u64::MAX`: all).
    pub fn process_until(&mut self, cutoff_ns: u64) {
        self.queue.sort_by_key(Event::stamp);
        let n = self.queue.partition_point(|e| e.stamp() < cutoff_ns);
        let ready: Vec<Event> = self.queue.drain(..n).collect();
        for e in ready {
            match e {
                Event::Snapshot { seq, stamp_ns } => self.on_snapshot(seq, stamp_ns),
                Event::Path(p) => self.on_path(p),
            }
        }
    }

    /// Snapshots published but not yet planned (at the end: not counted as missed).
    pub fn pending_at_end(&self) -> u64 {
        self.pending.len() as u64
    }

    /// Snapshots that got no path.
    pub fn missed(&self) -> u64 {
        self.skipped + self.superseded
    }

    /// Share of the resolved snapshots that got a path (%); 100 when none was resolved.
    pub fn planned_pct(&self) -> f64 {
        let resolved = self.planned + self.missed();
        if resolved == 0 {
            100.0
        } else {
            100.0 * self.planned as f64 / resolved as f64
        }
    }

    fn on_snapshot(&mut self, seq: u64, stamp_ns: u64) {
        if self.newest_snapshot.is_some_and(|(s, _)| s >= seq) {
            return; // a repeat (history on reconnect)
        }
        self.newest_snapshot = Some((seq, stamp_ns));
        self.pending.push_back((seq, stamp_ns));
        if self.pending.len() > MAX_PENDING {
            self.pending.pop_front();
            self.skipped += 1;
            self.snapshots += 1;
        }
    }

    fn on_path(&mut self, p: PathFacts) {
        if p.phase == PATH_PHASE_EARLY {
            self.early_paths += 1;
            count_status(&mut self.early_by_status, p.status);
            let us = (p.stamp_ns.saturating_sub(p.obstacles_stamp_ns) / 1000).max(1);
            let _ = self.early_latency_us.record(us);
            return;
        }
        let q = p.obstacles_seq;
        if self.last_path.is_none() {
            // Start-up: snapshots before the first planned one do not count.
            while self.pending.front().is_some_and(|&(s, _)| s < q) {
                self.pending.pop_front();
                self.startup_snapshots += 1;
            }
        }
        self.paths += 1;
        self.budget_ns = p.budget_ns;
        let _ = self.planning_us.record((p.planning_ns / 1000).max(1));
        if p.planning_ns > p.budget_ns {
            self.overruns += 1;
            let _ = self
                .overrun_us
                .record(((p.planning_ns - p.budget_ns) / 1000).max(1));
        }
        count_status(&mut self.by_status, p.status);
        if !path_is_followable(p.status) {
            self.paths_not_ok += 1;
        }
        if p.status == PATH_OK && p.reason == PATH_REASON_HELD {
            self.held_paths += 1;
        }
        if let Some((newest, _)) = self.newest_snapshot
            && newest > q
        {
            self.stale_paths += 1;
            self.stale_max_behind = self.stale_max_behind.max(newest - q);
        }
        let new_goal = self.last_path.is_some_and(|l| l.goal_seq != p.goal_seq);
        let new_snapshot = self.last_first_seq.is_none_or(|s| s < q);
        if new_goal {
            self.goal_replans += 1;
        } else if !new_snapshot {
            self.extra_replans += 1;
        }
        if new_snapshot {
            self.last_first_seq = Some(q);
            if !new_goal {
                let us = (p.stamp_ns.saturating_sub(p.obstacles_stamp_ns) / 1000).max(1);
                let _ = self.latency_us.record(us);
                self.series.push(p.obstacles_stamp_ns, us);
            }
            let busy_until = self.last_path.map_or(0, |l| l.stamp_ns);
            while let Some(&(s, stamp)) = self.pending.front() {
                if s > q {
                    break;
                }
                self.pending.pop_front();
                self.snapshots += 1;
                if s == q {
                    self.planned += 1;
                } else if new_goal {
                    self.idle_at_goal += 1;
                } else if stamp < busy_until {
                    self.superseded += 1;
                } else {
                    self.skipped += 1;
                }
            }
        }
        self.last_path = Some(p);
    }
}

#[cfg(test)]
mod tests;
