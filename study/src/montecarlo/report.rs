//! `report.md`: per mode the Table 3 analogue (means, improvement of the hybrid over the
//! strongest baseline, the refined hybrid against the best), the Table 4 analogue (rank-sum
//! p-values), the gap to the exact optimum, the comparison with the paper, and the figures.

use std::fmt::Write as _;

use planner::optim::Algorithm;

use super::compare;
use super::config::{Contender, Mode, describe_budget};
use super::figures::Figure;
use super::runner::{ModeResult, Study};
use super::summary::{AlgorithmStats, ModeStats};

/// `(b - a) / b` in percent: how much lower `a` is than `b`.
pub fn improvement(a: f64, b: f64) -> f64 {
    (b - a) / b * 100.0
}

/// The contender among `pool` with the lowest mean of `metric`.
pub fn strongest(
    stats: &ModeStats,
    pool: impl Fn(Contender) -> bool,
    metric: fn(&AlgorithmStats) -> f64,
) -> Option<&AlgorithmStats> {
    stats
        .algorithms
        .iter()
        .filter(|a| pool(a.contender) && metric(a).is_finite())
        .min_by(|a, b| metric(a).total_cmp(&metric(b)))
}

pub(super) fn mean_length(a: &AlgorithmStats) -> f64 {
    a.length.mean
}

pub(super) fn mean_duration(a: &AlgorithmStats) -> f64 {
    a.duration.mean
}

/// Significant digits for p-values, plain decimals for the rest.
pub(super) fn p_fmt(p: f64) -> String {
    if !p.is_finite() {
        "n/a".into()
    } else if p < 1e-3 {
        format!("{p:.2e}")
    } else {
        format!("{p:.4}")
    }
}

fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{:.2} %", v * 100.0)
    } else {
        "n/a".into()
    }
}

/// The whole report.
pub fn report_md(study: &Study, stats: &[ModeStats], figures: &[Vec<Figure>]) -> String {
    let cfg = &study.config;
    let mut md = String::new();
    let names: Vec<&str> = cfg.contenders.iter().map(|c| c.name()).collect();
    let _ = writeln!(
        md,
        "# Monte Carlo study of the hybrid HHO-AVOA and its baselines\n"
    );
    let _ = writeln!(
        md,
        "{} trials per mode; algorithms {}; N = {} agents. `hybrid`, `hho`, `avoa`, `woa`, `gwo`, \
         `sca` run their paper variant (as published); `refined` is the hybrid with this project's \
         additions (seeding from the exact routes, local refinement, safety margin). Trial k draws \
         its start and goal by SPEC §1 and seeds every algorithm with k. Rank-sum tests: MATLAB \
         `ranksum` (SPEC §7), x = hybrid. The exact reference is the tangent-graph shortest path \
         (SPEC §8); gap = length / exact − 1. Raw data: `trials.csv`; statistics: `summary.json`; \
         the configuration: `run.json`.\n",
        cfg.trials,
        names.join(", "),
        cfg.agents
    );
    for ((result, s), figs) in study.modes.iter().zip(stats).zip(figures) {
        mode_section(&mut md, study, result, s, figs);
    }
    md
}

fn mode_section(md: &mut String, study: &Study, r: &ModeResult, s: &ModeStats, figs: &[Figure]) {
    let cfg = &study.config;
    let mode = r.mode;
    let _ = writeln!(
        md,
        "## {} mode — scenario `{}` (`{}`)\n",
        capital(mode.name()),
        r.scenario.name,
        r.scenario_file
    );
    let budget = describe_budget(r.budget);
    let reproducible = if matches!(r.budget, planner::optim::Budget::Time(_)) {
        "a wall-time budget: NOT reproducible run to run"
    } else {
        "reproducible bit for bit from the seeds"
    };
    match mode {
        Mode::Static => {
            let _ = writeln!(
                md,
                "One cold-started plan per trial and algorithm, budget {budget} per plan ({reproducible}). \
                 Obstacles inflated by {} m ({}). `length` and `duration` (eq 32) are those of the \
                 planned path; feasible ⇔ V = 0 at the 100 samples; collision-free ⇔ the sample \
                 polyline clears every obstacle.\n",
                cfg.static_clearance,
                if cfg.static_clearance == 0.0 {
                    "the paper's point robot"
                } else {
                    "a round robot"
                }
            );
        }
        Mode::Dynamic => {
            let d = &cfg.dynamic;
            let _ = writeln!(
                md,
                "A simulated closed loop per trial and algorithm: the obstacles move by SPEC §6 \
                 (seeded with k), the planner replans with warm start every period from the \
                 robot's position, budget {budget} per replan ({reproducible}), the DWMR \
                 (pure pursuit, dt = {} s) follows the latest path. Collisions are judged on the \
                 ground truth for a robot disc of radius {} m; the planner inflates the obstacles by \
                 {} m (the paper's robot is a point: this is this project's choice). A trial stops \
                 when the goal is reached or after {} s of simulated time (reached = false). \
                 `length` is the driven length, `duration` the simulated time to the goal (or the \
                 limit), feasible ⇔ reached with no collision, and the exact length is the shortest \
                 path at the start among the inflated obstacles at home (the obstacles move \
                 afterwards, so the gap is not a strict bound and can be negative).\n",
                d.dt, d.robot_radius, d.clearance, d.time_limit_s
            );
        }
    }
    table3(md, r, s);
    let _ = writeln!(
        md,
        "{}\n",
        compare::table3_paragraph(r, s, study.config.trials)
    );
    table4(md, s);
    let _ = writeln!(
        md,
        "{}\n",
        compare::table4_paragraph(mode, s, study.config.trials)
    );
    gap_table(md, r, s);
    let _ = writeln!(md, "### Figures\n");
    for f in figs {
        let _ = writeln!(md, "- [{}](figures/{}): {}", f.file, f.file, f.caption);
    }
    let _ = writeln!(md);
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

fn table3(md: &mut String, r: &ModeResult, s: &ModeStats) {
    let dynamic = r.mode == Mode::Dynamic;
    let _ = writeln!(
        md,
        "### Table 3 analogue: mean path length and travel duration\n"
    );
    let _ = write!(
        md,
        "| algorithm | length mean ± std (m) | length median | duration mean ± std (s) | duration median | feasible | collision-free | min clearance median (m) |"
    );
    if dynamic {
        let _ = write!(md, " reached | collisions / trial |");
    }
    let _ = writeln!(md);
    let _ = write!(md, "|---|---|---|---|---|---|---|---|");
    if dynamic {
        let _ = write!(md, "---|---|");
    }
    let _ = writeln!(md);
    for a in &s.algorithms {
        let _ = write!(
            md,
            "| {} | {:.3} ± {:.3} | {:.3} | {:.3} ± {:.3} | {:.3} | {} | {} | {:.4} |",
            a.contender,
            a.length.mean,
            a.length.std,
            a.length.median,
            a.duration.mean,
            a.duration.std,
            a.duration.median,
            pct(a.feasible_fraction),
            pct(a.collision_free_fraction),
            a.min_clearance.median
        );
        if dynamic {
            let _ = write!(
                md,
                " {} | {:.2} |",
                pct(a.reached_fraction),
                a.mean_collisions
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Improvement = (other − hybrid) / other of the means; negative: the hybrid is worse.\n"
    );
    if let Some(h) = s.get(Contender::HYBRID) {
        for (what, metric) in [
            ("length", mean_length as fn(&AlgorithmStats) -> f64),
            ("duration", mean_duration),
        ] {
            if let Some(b) = strongest(s, Contender::is_baseline, metric) {
                let _ = writeln!(
                    md,
                    "- Improvement of the hybrid over the strongest baseline by mean {what} ({}): **{:.2} %** ({:.3} vs {:.3}).",
                    b.contender,
                    improvement(metric(h), metric(b)),
                    metric(h),
                    metric(b)
                );
            }
            let avoa = Contender::Paper(Algorithm::Avoa);
            if let Some(b) = s.get(avoa) {
                let _ = writeln!(
                    md,
                    "- Improvement of the hybrid over AVOA (the competitor the paper names) by mean {what}: {:.2} %.",
                    improvement(metric(h), metric(b))
                );
            }
        }
    }
    if let Some(rf) = s.get(Contender::Refined) {
        for (what, metric) in [
            ("length", mean_length as fn(&AlgorithmStats) -> f64),
            ("duration", mean_duration),
        ] {
            if let Some(b) = strongest(s, |c| c != Contender::Refined, metric) {
                let _ = writeln!(
                    md,
                    "- Refined hybrid against the best paper-variant algorithm by mean {what} ({}): **{:.2} %** ({:.3} vs {:.3}).",
                    b.contender,
                    improvement(metric(rf), metric(b)),
                    metric(rf),
                    metric(b)
                );
            }
        }
    }
    let _ = writeln!(md);
}

fn table4(md: &mut String, s: &ModeStats) {
    let _ = writeln!(
        md,
        "### Table 4 analogue: rank-sum p-values, hybrid against each\n"
    );
    if s.versus_hybrid.is_empty() {
        let _ = writeln!(md, "The hybrid did not run: no tests.\n");
        return;
    }
    let head: Vec<&str> = s.versus_hybrid.iter().map(|v| v.contender.name()).collect();
    let _ = writeln!(md, "| | {} |", head.join(" | "));
    let _ = writeln!(md, "|---|{}", "---|".repeat(head.len()));
    let row = |label: &str, f: &dyn Fn(&super::summary::Versus) -> String| {
        let cells: Vec<String> = s.versus_hybrid.iter().map(f).collect();
        format!("| {label} | {} |", cells.join(" | "))
    };
    let better = |v: &super::summary::Versus, z: f64| {
        let _ = v;
        if z < 0.0 {
            "hybrid lower"
        } else if z > 0.0 {
            "hybrid higher"
        } else {
            "tie"
        }
        .to_string()
    };
    let _ = writeln!(md, "{}", row("length p", &|v| p_fmt(v.length.p)));
    let _ = writeln!(md, "{}", row("length: ranks", &|v| better(v, v.length.z)));
    let _ = writeln!(md, "{}", row("duration p", &|v| p_fmt(v.duration.p)));
    let _ = writeln!(
        md,
        "{}",
        row("duration: ranks", &|v| better(v, v.duration.z))
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "\"hybrid lower\": the hybrid's values rank lower (z < 0), i.e. it tends to be shorter / faster.\n"
    );
}

fn gap_table(md: &mut String, r: &ModeResult, s: &ModeStats) {
    let _ = writeln!(
        md,
        "### Gap to the exact shortest path (not in the paper)\n"
    );
    let exact: Vec<f64> = r
        .records
        .iter()
        .filter(|x| x.contender == s.algorithms[0].contender)
        .filter_map(|x| x.exact_length)
        .collect();
    let mean_exact = exact.iter().sum::<f64>() / exact.len().max(1) as f64;
    let _ = writeln!(
        md,
        "Mean exact shortest length over the trials: {mean_exact:.3} m ({} of {} trials have one).\n",
        exact.len(),
        r.records
            .iter()
            .filter(|x| x.contender == s.algorithms[0].contender)
            .count()
    );
    let _ = writeln!(
        md,
        "| algorithm | mean gap | median gap | min gap | max gap |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for a in &s.algorithms {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            a.contender,
            pct(a.gap.mean),
            pct(a.gap.median),
            pct(a.gap.min),
            pct(a.gap.max)
        );
    }
    let _ = writeln!(md);
}
