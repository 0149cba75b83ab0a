//! The plain paragraphs of `report.md` that set our Tables 3 and 4 beside the paper's, built
//! from the numbers (no judgement beyond the comparisons stated).
//!
//! The paper's own inconsistencies are quoted from `reference/algorithms-notes.md` §9: item 23
//! (four durations shorter than length / 0.5 m/s), item 24 (the dynamic "improvement over
//! AVOA" is over WOA), item 25 (its p-values are those of complete separation of 10–13
//! samples, not of 50 vs 50 trials).

use std::fmt::Write as _;

use planner::optim::Algorithm;

use super::config::{Contender, Mode};
use super::paper::{self, PaperRow};
use super::record::TrialRecord;
use super::report::{improvement, mean_duration, mean_length, p_fmt, strongest};
use super::runner::ModeResult;
use super::summary::{AlgorithmStats, ModeStats};
use crate::stats::ranksum;

/// Top speed of eq 32 (m/s): a duration below length / V_MAX is impossible.
const V_MAX: f64 = 0.5;

/// Names ordered by a value, joined by " < ".
fn order(mut items: Vec<(&str, f64)>) -> String {
    items.sort_by(|a, b| a.1.total_cmp(&b.1));
    items
        .iter()
        .map(|(n, v)| format!("{n} ({v:.2})"))
        .collect::<Vec<_>>()
        .join(" < ")
}

fn paper_order(row: &PaperRow, present: &[Contender]) -> String {
    order(
        row.values
            .iter()
            .filter(|(a, _)| present.contains(&Contender::Paper(*a)))
            .map(|(a, v)| (a.as_str(), *v))
            .collect(),
    )
}

fn our_order(s: &ModeStats, metric: fn(&AlgorithmStats) -> f64) -> String {
    order(
        s.algorithms
            .iter()
            .filter(|a| a.contender != Contender::Refined)
            .map(|a| (a.contender.name(), metric(a)))
            .collect(),
    )
}

fn rank_of(s: &ModeStats, c: Contender, metric: fn(&AlgorithmStats) -> f64) -> (usize, usize) {
    let pool: Vec<f64> = s
        .algorithms
        .iter()
        .filter(|a| a.contender != Contender::Refined)
        .map(metric)
        .collect();
    let mine = s.get(c).map_or(f64::NAN, metric);
    (1 + pool.iter().filter(|v| **v < mine).count(), pool.len())
}

/// The paragraph after the Table 3 analogue.
pub fn table3_paragraph(r: &ModeResult, s: &ModeStats, trials: usize) -> String {
    let mode = r.mode;
    let (pl, pd) = (paper::length(mode), paper::duration(mode));
    let (il, id) = paper::improvement(mode);
    let present: Vec<Contender> = s.algorithms.iter().map(|a| a.contender).collect();
    let mut t = String::new();
    let env = mode.name();
    let _ = write!(
        t,
        "**Against the paper's Table 3 ({env}).** The paper reports the hybrid at {:.2} m and {:.2} s \
         and a {il:.2} % / {id:.2} % improvement over \"its strongest competitor, AVOA\"",
        pl.get(Algorithm::HhoAvoa).unwrap_or(f64::NAN),
        pd.get(Algorithm::HhoAvoa).unwrap_or(f64::NAN)
    );
    if mode == Mode::Dynamic {
        let (h, a) = (7.75, 9.19);
        let (hd, ad) = (17.08, 22.68);
        let _ = write!(
            t,
            " (these two figures are in fact against WOA; against AVOA its own means give {:.2} % / {:.2} %, notes §9 item 24)",
            improvement(h, a),
            improvement(hd, ad)
        );
    }
    let _ = write!(
        t,
        "; its order by mean length is {}. ",
        paper_order(&pl, &present)
    );
    let Some(h) = s.get(Contender::HYBRID) else {
        let _ = write!(
            t,
            "The hybrid did not run here, so there is nothing to compare."
        );
        return t;
    };
    let _ = write!(
        t,
        "Here the hybrid averages {:.3} m and {:.3} s; our order by mean length is {}. ",
        h.length.mean,
        h.duration.mean,
        our_order(s, mean_length)
    );
    for (what, metric, paper_pct, lower) in [
        (
            "length",
            mean_length as fn(&AlgorithmStats) -> f64,
            il,
            "shorter",
        ),
        ("duration", mean_duration, id, "faster"),
    ] {
        let (rank, n) = rank_of(s, Contender::HYBRID, metric);
        let Some(b) = strongest(s, Contender::is_baseline, metric) else {
            continue;
        };
        let x = improvement(metric(h), metric(b));
        let verdict = if rank == 1 {
            "agrees with"
        } else {
            "disagrees with"
        };
        let _ = write!(
            t,
            "By mean {what} the hybrid ranks {rank} of {n} paper-variant algorithms, which {verdict} the paper \
             (rank 1); against the strongest baseline here ({}, {:.3}) it is {:.2} % {} (the paper: {paper_pct:.2} % {lower}). ",
            b.contender,
            metric(b),
            x.abs(),
            if x >= 0.0 {
                lower
            } else if lower == "shorter" {
                "longer"
            } else {
                "slower"
            },
        );
    }
    let rows = r
        .records
        .iter()
        .filter(|x| x.contender != Contender::Refined);
    let (mut n, mut bad) = (0, 0);
    for x in rows {
        n += 1;
        if x.duration < x.length / V_MAX - 1e-9 {
            bad += 1;
        }
    }
    let _ = write!(
        t,
        "Duration ≥ length / 0.5 m/s holds in {} of our {n} rows; in the paper's Table 3 it fails in four cells \
         (static HHO, WOA, SCA — its 3.83 s for 15.92 m is impossible — and dynamic SCA; notes §9 item 23). \
         Absolute values are not comparable: the paper gives no obstacle radii (ours are this project's choice) \
         and does not say how its 50 start/goal pairs were drawn",
        n - bad
    );
    if mode == Mode::Dynamic {
        let _ = write!(
            t,
            ", nor what its dynamic \"path length\" measures (Fig. 8 draws planned paths over the obstacles' final \
             positions); ours is the length driven by the simulated DWMR, which reached the goal in {:.0} % of the \
             hybrid's {trials} trials",
            h.reached_fraction * 100.0
        );
    }
    let _ = write!(t, ". ");
    if mode == Mode::Dynamic {
        let stalled: Vec<String> = s
            .algorithms
            .iter()
            .filter(|a| a.reached_fraction < 1.0)
            .map(|a| {
                let unreached = || r.of(a.contender).filter(|x| x.reached == Some(false));
                let d: Vec<f64> = unreached().filter_map(|x| x.goal_distance).collect();
                // The goal under an obstacle's clearance for at least half the trial.
                let covered = unreached()
                    .filter(|x| x.goal_covered_s.is_some_and(|c| c >= 0.5 * x.duration))
                    .count();
                format!(
                    "{} {} of {trials} (median final distance to the goal {:.2} m; the goal covered for at least \
                     half the trial in {covered})",
                    a.contender,
                    d.len(),
                    crate::stats::Summary::of(&d).median
                )
            })
            .collect();
        if !stalled.is_empty() {
            let _ = write!(
                t,
                "Trials that did not reach the goal within the time limit (their duration is the limit): {}. ",
                stalled.join(", ")
            );
        }
        let rows: Vec<&TrialRecord> = r.of(Contender::Refined).collect();
        if !rows.is_empty() {
            let mean = |f: fn(&TrialRecord) -> Option<f64>| {
                rows.iter().filter_map(|x| f(x)).sum::<f64>() / rows.len() as f64
            };
            let _ = write!(
                t,
                "Where the refined hybrid's robot drove its {:.2} m on average: {:.2} m along OK paths, {:.2} m \
                 evading, {:.2} m to standoff points (`trials.csv`: `driven_ok`, `driven_evade`, `driven_standoff`). ",
                mean(|x| Some(x.length)),
                mean(|x| x.driven_ok),
                mean(|x| x.driven_evade),
                mean(|x| x.driven_standoff)
            );
        }
    }
    if let Some(rf) = s.get(Contender::Refined)
        && let Some(b) = strongest(s, |c| c != Contender::Refined, mean_length)
    {
        let _ = write!(
            t,
            "Beyond the paper: the refined hybrid averages {:.3} m (mean gap {:.2} % to the exact optimum), \
             {:.2} % {} than the best paper-variant algorithm ({}, mean gap {:.2} %).",
            rf.length.mean,
            rf.gap.mean * 100.0,
            improvement(rf.length.mean, b.length.mean).abs(),
            if rf.length.mean <= b.length.mean {
                "shorter"
            } else {
                "longer"
            },
            b.contender,
            b.gap.mean * 100.0
        );
    }
    t
}

/// The paragraph after the Table 4 analogue.
pub fn table4_paragraph(mode: Mode, s: &ModeStats, trials: usize) -> String {
    let pp = paper::p_values(mode);
    let paper_ps: Vec<f64> = pp
        .values
        .iter()
        .map(|v| v.1)
        .filter(|p| p.is_finite())
        .collect();
    let (lo, hi) = paper_ps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(*p), b.max(*p))
        });
    let mut t = String::new();
    let _ = write!(
        t,
        "**Against the paper's Table 4 ({}).** The paper reports p < 0.05 for the hybrid against all five \
         baselines (p from {} to {}) and reads that as the hybrid being better. ",
        mode.name(),
        p_fmt(lo),
        p_fmt(hi)
    );
    if s.versus_hybrid.is_empty() {
        let _ = write!(t, "The hybrid did not run here.");
        return t;
    }
    for (what, pick) in [("length", 0), ("duration", 1)] {
        let (mut better, mut worse, mut same) = (Vec::new(), Vec::new(), Vec::new());
        for v in s.versus_hybrid.iter().filter(|v| v.contender.is_baseline()) {
            let rs = if pick == 0 { v.length } else { v.duration };
            let item = format!("{} (p = {})", v.contender, p_fmt(rs.p));
            if rs.p >= 0.05 {
                same.push(item);
            } else if rs.z < 0.0 {
                better.push(item);
            } else {
                worse.push(item);
            }
        }
        let list = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        let _ = write!(
            t,
            "On {what}, we find the hybrid significantly lower (p < 0.05, z < 0) than {}, significantly higher \
             than {}, and no significant difference from {}. ",
            list(&better),
            list(&worse),
            list(&same)
        );
    }
    if let Some(v) = s
        .versus_hybrid
        .iter()
        .find(|v| v.contender == Contender::Refined)
    {
        let _ = write!(
            t,
            "The refined hybrid against the paper hybrid: p = {} on length (hybrid {}), {} on duration. ",
            p_fmt(v.length.p),
            if v.length.z < 0.0 { "lower" } else { "higher" },
            p_fmt(v.duration.p)
        );
    }
    let x: Vec<f64> = (0..trials).map(|i| i as f64).collect();
    let y: Vec<f64> = (0..trials).map(|i| (trials + i) as f64).collect();
    let _ = write!(
        t,
        "For scale: with {trials} against {trials} trials, complete separation of the two samples gives p = {}; \
         the paper's 0.00016 is the uncorrected p of complete separation of 10 against 10 samples \
         (0.00010, 0.00008, 0.00006: 10 against 11, 12, 13), so its Table 4 cannot come from 50 against 50 \
         trials as described (notes §9 item 25).",
        p_fmt(ranksum(&x, &y).p)
    );
    t
}
