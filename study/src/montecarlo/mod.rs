//! The Monte Carlo study of issue 4: every optimizer on the paper's two scenarios, many trials,
//! compared with each other (the paper's Tables 3–4 and Figs 2–13) and with the exact
//! shortest path.
//!
//! [`StudyConfig`] names the modes (static: one plan per trial; dynamic: a simulated closed
//! loop per trial, see [`dynamic_trial`]), the algorithms ([`Contender`]: the six in their paper
//! variant plus the refined hybrid), the budgets and the threads. [`run_study`] runs every work
//! item `(mode, trial, algorithm)` on `jobs` threads and returns them in item order, so the
//! results do not depend on `jobs`. [`write_outputs`] writes `trials.csv`, `summary.json`,
//! `report.md`, `run.json`, `convergence.csv` and `figures/*.svg`. With evaluation budgets
//! everything except the `elapsed_ms` column (and `run.json`'s timing) is reproducible bit for
//! bit from the configuration.

mod compare;
pub mod config;
pub mod dynamic_trial;
pub mod figures;
pub mod paper;
pub mod record;
pub mod report;
pub mod runner;
pub mod static_trial;
pub mod summary;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::json;

pub use config::{
    ConfigError, Contender, DEFAULT_REPLAN_EVALS, DEFAULT_STATIC_EVALS, DynamicParams, Mode,
    ModeRun, StudyConfig, describe_budget,
};
pub use record::{CSV_COLUMNS, FigureData, TrialOutput, TrialRecord, to_csv};
pub use runner::{ModeResult, RunError, Study, run_study};
pub use summary::{ModeStats, mode_stats, summary_json};

/// Why the results could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or directory could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
}

fn write(path: PathBuf, text: &str) -> Result<(), OutputError> {
    std::fs::write(&path, text).map_err(|source| OutputError::Io { path, source })
}

/// The convergence curves of the figure trial: `mode,algorithm,trial,iteration,evals,best`.
fn convergence_csv(study: &Study) -> String {
    let mut out = String::from("mode,algorithm,trial,iteration,evals,best\n");
    for m in &study.modes {
        for (c, f) in &m.figures {
            for (i, (evals, best)) in f.convergence.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    m.mode, c, study.config.figure_trial, i, evals, best
                );
            }
        }
    }
    out
}

/// `run.json`: what ran (scenarios, budgets, parameters) and, if given, the wall time (s).
fn run_json(study: &Study, wall_s: Option<f64>) -> serde_json::Value {
    let cfg = &study.config;
    let d = &cfg.dynamic;
    let replan = d.replan_config();
    let modes: Vec<_> = cfg
        .runs
        .iter()
        .map(|r| {
            json!({
                "mode": r.mode.name(),
                "scenario_file": r.scenario_file,
                "scenario": r.scenario.name,
                "budget": describe_budget(r.budget),
            })
        })
        .collect();
    json!({
        "trials": cfg.trials,
        "first_trial": cfg.first_trial,
        "algorithms": cfg.contenders.iter().map(|c| c.name()).collect::<Vec<_>>(),
        "agents": cfg.agents,
        "jobs": cfg.jobs,
        "figure_trial": cfg.figure_trial,
        "static_clearance": cfg.static_clearance,
        "dynamic": {
            "robot_radius": d.robot_radius,
            "clearance": d.clearance,
            "time_limit_s": d.time_limit_s,
            "dt": d.dt,
            "replan_period_s": d.replan_period_s,
            "warm_start": d.warm_start,
            "profile": d.profile.name(),
            "safety_caution": format!("{:?}", d.caution()).to_lowercase(),
            "timed_weight": replan.timed_weight,
            "gap_left": replan.gap_left,
            "closing_s": replan.closing_s,
            "detour_check": planner::plan::RefinedOptions::default()
                .with_profile(d.profile)
                .detour_check,
        },
        "modes": modes,
        "wall_s": wall_s,
    })
}

/// Writes every output of `study` into `dir` (created if needed); `wall_s` goes to `run.json`.
pub fn write_outputs(study: &Study, dir: &Path, wall_s: Option<f64>) -> Result<(), OutputError> {
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|source| OutputError::Io {
        path: figures_dir.clone(),
        source,
    })?;
    let stats: Vec<ModeStats> = study
        .modes
        .iter()
        .map(|m| mode_stats(m, &study.config.contenders))
        .collect();
    let records: Vec<TrialRecord> = study
        .modes
        .iter()
        .flat_map(|m| m.records.iter().cloned())
        .collect();
    write(dir.join("trials.csv"), &to_csv(&records))?;
    let pretty = |v: &serde_json::Value| serde_json::to_string_pretty(v).unwrap_or_default() + "\n";
    write(
        dir.join("summary.json"),
        &pretty(&summary_json(study, &stats)),
    )?;
    write(dir.join("run.json"), &pretty(&run_json(study, wall_s)))?;
    write(dir.join("convergence.csv"), &convergence_csv(study))?;
    let mut figures = Vec::new();
    for (m, s) in study.modes.iter().zip(&stats) {
        let clearance = match m.mode {
            Mode::Static => study.config.static_clearance,
            Mode::Dynamic => study.config.dynamic.clearance,
        };
        figures.push(figures::write_figures(
            &figures_dir,
            m,
            s,
            clearance,
            study.config.figure_trial,
        )?);
    }
    write(
        dir.join("report.md"),
        &report::report_md(study, &stats, &figures),
    )?;
    Ok(())
}
