//! Per mode and algorithm: descriptive statistics, the feasible fraction, the mean gap, and
//! the Wilcoxon rank-sum test (SPEC §7) of the hybrid against each other algorithm; and
//! `summary.json` in the shape issue 4 gives.

use serde_json::{Map, Value, json};

use super::config::Contender;
use super::record::TrialRecord;
use super::runner::{ModeResult, Study};
use crate::stats::{RankSum, Summary, ranksum};

/// The statistics of one algorithm in one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct AlgorithmStats {
    /// Which algorithm.
    pub contender: Contender,
    /// Path length (m) over the trials.
    pub length: Summary,
    /// Travel duration (s) over the trials.
    pub duration: Summary,
    /// Fraction of trials whose record is `feasible`.
    pub feasible_fraction: f64,
    /// Fraction of trials without collision.
    pub collision_free_fraction: f64,
    /// Fraction of trials that reached the goal (dynamic; 1 in static mode).
    pub reached_fraction: f64,
    /// Mean collisions per trial.
    pub mean_collisions: f64,
    /// The gaps to the exact optimum.
    pub gap: Summary,
    /// The minimum clearances (m).
    pub min_clearance: Summary,
}

/// The hybrid against one other algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Versus {
    /// The other algorithm.
    pub contender: Contender,
    /// Rank-sum test on the lengths (x = hybrid).
    pub length: RankSum,
    /// Rank-sum test on the durations (x = hybrid).
    pub duration: RankSum,
}

/// The statistics of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeStats {
    /// One entry per algorithm, in configuration order.
    pub algorithms: Vec<AlgorithmStats>,
    /// The hybrid against every other algorithm; empty when the hybrid did not run.
    pub versus_hybrid: Vec<Versus>,
}

impl ModeStats {
    /// The statistics of `contender`, if it ran.
    pub fn get(&self, contender: Contender) -> Option<&AlgorithmStats> {
        self.algorithms.iter().find(|a| a.contender == contender)
    }
}

fn fraction(n: usize, of: usize) -> f64 {
    if of == 0 {
        f64::NAN
    } else {
        n as f64 / of as f64
    }
}

/// The statistics of `result` for the algorithms in `contenders`.
pub fn mode_stats(result: &ModeResult, contenders: &[Contender]) -> ModeStats {
    let column =
        |c: Contender, f: fn(&TrialRecord) -> f64| -> Vec<f64> { result.of(c).map(f).collect() };
    let algorithms = contenders
        .iter()
        .map(|&c| {
            let rows: Vec<_> = result.of(c).collect();
            let n = rows.len();
            let count = |p: &dyn Fn(&TrialRecord) -> bool| rows.iter().filter(|r| p(r)).count();
            AlgorithmStats {
                contender: c,
                length: Summary::of(&column(c, |r| r.length)),
                duration: Summary::of(&column(c, |r| r.duration)),
                feasible_fraction: fraction(count(&|r| r.feasible), n),
                collision_free_fraction: fraction(count(&|r| r.collision_free), n),
                reached_fraction: fraction(count(&|r| r.reached.unwrap_or(true)), n),
                mean_collisions: rows.iter().map(|r| r.collisions as f64).sum::<f64>()
                    / n.max(1) as f64,
                gap: Summary::of(&column(c, |r| r.gap.unwrap_or(f64::NAN))),
                min_clearance: Summary::of(&column(c, |r| r.min_clearance)),
            }
        })
        .collect();
    let versus_hybrid = if contenders.contains(&Contender::HYBRID) {
        let (hl, hd) = (
            column(Contender::HYBRID, |r| r.length),
            column(Contender::HYBRID, |r| r.duration),
        );
        contenders
            .iter()
            .filter(|&&c| c != Contender::HYBRID)
            .map(|&c| Versus {
                contender: c,
                length: ranksum(&hl, &column(c, |r| r.length)),
                duration: ranksum(&hd, &column(c, |r| r.duration)),
            })
            .collect()
    } else {
        Vec::new()
    };
    ModeStats {
        algorithms,
        versus_hybrid,
    }
}

/// A number for JSON: non-finite values become `null`.
fn number(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn five(s: &Summary) -> Value {
    json!({
        "mean": number(s.mean),
        "std": number(s.std),
        "median": number(s.median),
        "min": number(s.min),
        "max": number(s.max),
    })
}

/// The JSON object of one mode: `{"algorithms": {..}, "wilcoxon_vs_hybrid": {..}}`.
pub fn mode_json(stats: &ModeStats) -> Value {
    let mut algorithms = Map::new();
    for a in &stats.algorithms {
        algorithms.insert(
            a.contender.name().into(),
            json!({
                "length": five(&a.length),
                "duration": five(&a.duration),
                "feasible_fraction": number(a.feasible_fraction),
                "mean_gap": number(a.gap.mean),
            }),
        );
    }
    let mut versus = Map::new();
    for v in &stats.versus_hybrid {
        versus.insert(
            v.contender.name().into(),
            json!({"length": number(v.length.p), "duration": number(v.duration.p)}),
        );
    }
    json!({"algorithms": algorithms, "wilcoxon_vs_hybrid": versus})
}

/// `summary.json`: one key per mode that ran (`"static"`, `"dynamic"`).
pub fn summary_json(study: &Study, stats: &[ModeStats]) -> Value {
    let mut root = Map::new();
    for (m, s) in study.modes.iter().zip(stats) {
        root.insert(m.mode.name().into(), mode_json(s));
    }
    Value::Object(root)
}
