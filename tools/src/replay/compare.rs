//! `replay --compare`: the new build's path for each replayed snapshot against the recorded
//! one.
//!
//! A cycle is one recorded snapshot, keyed by its recorded `(seq, stamp)`. The recorded path of
//! a cycle is the recorded path planned on that snapshot (`obstacles_seq`/`obstacles_stamp_ns`),
//! the replayed path the new planner's path planned on the replayed copy (the replay maps its
//! new stamp back to the recorded one). When a snapshot got several paths (an early and a final
//! one), the last final one counts. Latency is snapshot stamp → path stamp, each run on its own
//! clock. The robot of a replay drives on its own, so paths differ once its pose does.

use std::collections::BTreeMap;
use std::io::Write;

use ipc_types::{Header, PATH_PHASE_EARLY, PlannedPath, path_status_name};
use serde::Serialize;

use crate::record::file::Recording;
use crate::record::wire::Msg;

/// What one path said.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathFacts {
    /// `PATH_*` status.
    pub status: u32,
    /// Length (m).
    pub length_m: f64,
    /// Snapshot stamp → path stamp (ms).
    pub latency_ms: f64,
    /// Early (1) or final (0).
    pub phase: u32,
}

impl PathFacts {
    fn of(p: &PlannedPath) -> Self {
        Self {
            status: p.status,
            length_m: p.length_m,
            latency_ms: p.header.stamp_ns.saturating_sub(p.obstacles_stamp_ns) as f64 * 1e-6,
            phase: p.phase,
        }
    }
}

/// One recorded cycle.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Cycle {
    /// The recorded snapshot's seq.
    pub seq: u64,
    /// The recorded path.
    pub recorded: Option<PathFacts>,
    /// The new build's path.
    pub replayed: Option<PathFacts>,
}

/// The comparison's summary.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Recorded snapshots published.
    pub cycles: usize,
    /// Cycles with a path in both runs.
    pub both: usize,
    /// Cycles with a recorded path but none from the new build.
    pub recorded_only: usize,
    /// Cycles with a path from the new build only.
    pub replayed_only: usize,
    /// Cycles of `both` with the same status.
    pub same_status: usize,
    /// Median and largest |new − recorded| length over `both` with finite lengths (m).
    pub length_delta_m: [f64; 2],
    /// Latency p50 / p99 of the recorded paths (ms).
    pub recorded_latency_ms: [f64; 2],
    /// Latency p50 / p99 of the new paths (ms).
    pub replayed_latency_ms: [f64; 2],
}

/// Paths of both runs, keyed by recorded snapshot.
#[derive(Debug, Default)]
pub struct Comparison {
    recorded: BTreeMap<(u64, u64), PathFacts>,
    replayed: BTreeMap<(u64, u64), PathFacts>,
    /// New stamp of a published snapshot → its recorded `(seq, stamp)`.
    published: BTreeMap<u64, (u64, u64)>,
    order: Vec<(u64, u64)>,
}

fn keep(map: &mut BTreeMap<(u64, u64), PathFacts>, key: (u64, u64), facts: PathFacts) {
    match map.get(&key) {
        Some(old) if old.phase != PATH_PHASE_EARLY && facts.phase == PATH_PHASE_EARLY => {}
        _ => {
            map.insert(key, facts);
        }
    }
}

impl Comparison {
    /// The recorded paths of `rec`.
    pub fn new(rec: &Recording) -> Self {
        let mut c = Self::default();
        for m in &rec.messages {
            if let Msg::Path(p) = &m.msg {
                keep(
                    &mut c.recorded,
                    (p.obstacles_seq, p.obstacles_stamp_ns),
                    PathFacts::of(p),
                );
            }
        }
        c
    }

    /// The replay published the recorded snapshot `recorded` with the stamp `new_stamp`.
    pub fn published(&mut self, recorded: Header, new_stamp: u64) {
        let key = (recorded.seq, recorded.stamp_ns);
        self.published.insert(new_stamp, key);
        self.order.push(key);
    }

    /// A path of the new build.
    pub fn observe(&mut self, p: &PlannedPath) {
        if let Some(key) = self.published.get(&p.obstacles_stamp_ns) {
            keep(&mut self.replayed, *key, PathFacts::of(p));
        }
    }

    /// Every published cycle, in publishing order.
    pub fn cycles(&self) -> Vec<Cycle> {
        self.order
            .iter()
            .map(|k| Cycle {
                seq: k.0,
                recorded: self.recorded.get(k).copied(),
                replayed: self.replayed.get(k).copied(),
            })
            .collect()
    }

    /// The summary over [`Comparison::cycles`].
    pub fn summary(&self) -> Summary {
        let cycles = self.cycles();
        let pairs: Vec<(PathFacts, PathFacts)> = cycles
            .iter()
            .filter_map(|c| Some((c.recorded?, c.replayed?)))
            .collect();
        let mut deltas: Vec<f64> = pairs
            .iter()
            .map(|(a, b)| (b.length_m - a.length_m).abs())
            .filter(|d| d.is_finite())
            .collect();
        deltas.sort_by(f64::total_cmp);
        let lat = |f: &dyn Fn(&Cycle) -> Option<PathFacts>| {
            let mut v: Vec<f64> = cycles.iter().filter_map(f).map(|p| p.latency_ms).collect();
            v.sort_by(f64::total_cmp);
            [quantile(&v, 0.5), quantile(&v, 0.99)]
        };
        Summary {
            cycles: cycles.len(),
            both: pairs.len(),
            recorded_only: cycles
                .iter()
                .filter(|c| c.recorded.is_some() && c.replayed.is_none())
                .count(),
            replayed_only: cycles
                .iter()
                .filter(|c| c.recorded.is_none() && c.replayed.is_some())
                .count(),
            same_status: pairs.iter().filter(|(a, b)| a.status == b.status).count(),
            length_delta_m: [
                quantile(&deltas, 0.5),
                deltas.last().copied().unwrap_or(f64::NAN),
            ],
            recorded_latency_ms: lat(&|c| c.recorded),
            replayed_latency_ms: lat(&|c| c.replayed),
        }
    }

    /// The per-cycle table and the summary, for people.
    pub fn print(&self, out: &mut impl Write) -> std::io::Result<()> {
        let cell = |p: Option<PathFacts>| {
            p.map_or(format!("{:>26}", "-"), |p| {
                let name = path_status_name(p.status).unwrap_or("?");
                format!("{name:>8} {:>7.3} m {:>6.1} ms", p.length_m, p.latency_ms)
            })
        };
        writeln!(
            out,
            "{:>6} | {:>26} | {:>26} | {:>8}",
            "seq", "recorded", "replayed", "Δ length"
        )?;
        for c in self.cycles() {
            let delta = match (c.recorded, c.replayed) {
                (Some(a), Some(b)) => format!("{:+.3}", b.length_m - a.length_m),
                _ => "-".into(),
            };
            writeln!(
                out,
                "{:>6} | {} | {} | {delta:>8}",
                c.seq,
                cell(c.recorded),
                cell(c.replayed)
            )?;
        }
        let s = self.summary();
        writeln!(
            out,
            "cycles {} | both {} ({} same status) | recorded only {} | replayed only {} | |Δ length| median {:.3} m, max {:.3} m | latency p50/p99 recorded {:.1}/{:.1} ms, replayed {:.1}/{:.1} ms",
            s.cycles,
            s.both,
            s.same_status,
            s.recorded_only,
            s.replayed_only,
            s.length_delta_m[0],
            s.length_delta_m[1],
            s.recorded_latency_ms[0],
            s.recorded_latency_ms[1],
            s.replayed_latency_ms[0],
            s.replayed_latency_ms[1]
        )
    }
}

/// Nearest-rank quantile of sorted values (NaN when empty).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

#[cfg(test)]
mod tests;
