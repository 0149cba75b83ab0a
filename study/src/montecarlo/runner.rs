//! Runs every work item `(mode, trial, algorithm)` on `jobs` threads and puts the results in
//! item order, so the output does not depend on the number of threads or their timing.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use ipc_types::scenario::Scenario;
use planner::optim::Budget;

use super::config::{Contender, Mode, StudyConfig};
use super::dynamic_trial::{DynamicError, run_dynamic};
use super::record::{FigureData, TrialOutput, TrialRecord};
use super::static_trial::{TrialSetup, run_static};

/// The results of one mode.
#[derive(Debug, Clone)]
pub struct ModeResult {
    /// Which mode.
    pub mode: Mode,
    /// The scenario file it ran on.
    pub scenario_file: String,
    /// The scenario.
    pub scenario: Scenario,
    /// Budget of every planning call.
    pub budget: Budget,
    /// One record per trial and contender, trial-major, contenders in configuration order.
    pub records: Vec<TrialRecord>,
    /// The figure trial's data per contender, in configuration order.
    pub figures: Vec<(Contender, FigureData)>,
}

impl ModeResult {
    /// The records of `contender`, in trial order.
    pub fn of(&self, contender: Contender) -> impl Iterator<Item = &TrialRecord> {
        self.records
            .iter()
            .filter(move |r| r.contender == contender)
    }
}

/// A whole study: the configuration and one result per mode.
#[derive(Debug, Clone)]
pub struct Study {
    /// What ran.
    pub config: StudyConfig,
    /// Per mode, in configuration order.
    pub modes: Vec<ModeResult>,
}

/// Why a study stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] super::config::ConfigError),
    /// A trial failed.
    #[error("{mode} trial {trial} of {contender}: {source}")]
    Trial {
        /// Mode of the failed trial.
        mode: Mode,
        /// Trial index.
        trial: usize,
        /// Algorithm.
        contender: Contender,
        /// What went wrong.
        #[source]
        source: DynamicError,
    },
}

/// Runs `cfg`, calling `on_done(done, total)` on the calling thread after each work item.
pub fn run_study(
    cfg: &StudyConfig,
    on_done: &mut dyn FnMut(usize, usize),
) -> Result<Study, RunError> {
    cfg.validate()?;
    let per_mode = cfg.trials * cfg.contenders.len();
    let total = per_mode * cfg.runs.len();
    let item = |i: usize| {
        let (m, rest) = (i / per_mode, i % per_mode);
        (
            m,
            cfg.first_trial + rest / cfg.contenders.len(),
            cfg.contenders[rest % cfg.contenders.len()],
        )
    };
    let run_item = |i: usize| -> Result<TrialOutput, RunError> {
        let (m, k, contender) = item(i);
        let run = &cfg.runs[m];
        let setup = TrialSetup {
            scenario: &run.scenario,
            contender,
            budget: run.budget,
            agents: cfg.agents,
            keep_figure: k == cfg.figure_trial,
        };
        let out = match run.mode {
            Mode::Static => run_static(&setup, k, cfg.static_clearance).map_err(DynamicError::from),
            Mode::Dynamic => run_dynamic(&setup, k, &cfg.dynamic),
        };
        out.map_err(|source| RunError::Trial {
            mode: run.mode,
            trial: k,
            contender,
            source,
        })
    };

    let mut slots: Vec<Option<TrialOutput>> = vec![None; total];
    let mut first_error: Option<(usize, RunError)> = None;
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..cfg.jobs.min(total) {
            let tx = tx.clone();
            let (next, stop, run_item) = (&next, &stop, &run_item);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= total {
                        break;
                    }
                    let result = run_item(i);
                    if result.is_err() {
                        stop.store(true, Ordering::Relaxed);
                    }
                    if tx.send((i, result)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut done = 0;
        for (i, result) in rx {
            match result {
                Ok(out) => slots[i] = Some(out),
                Err(e) => {
                    if first_error.as_ref().is_none_or(|(j, _)| i < *j) {
                        first_error = Some((i, e));
                    }
                }
            }
            done += 1;
            on_done(done, total);
        }
    });
    if let Some((_, e)) = first_error {
        return Err(e);
    }

    let mut outputs = slots.into_iter().flatten();
    let modes = cfg
        .runs
        .iter()
        .map(|run| {
            let mut records = Vec::with_capacity(per_mode);
            let mut figures = Vec::new();
            for out in outputs.by_ref().take(per_mode) {
                if let Some(f) = out.figure {
                    figures.push((out.record.contender, f));
                }
                records.push(out.record);
            }
            ModeResult {
                mode: run.mode,
                scenario_file: run.scenario_file.clone(),
                scenario: run.scenario.clone(),
                budget: run.budget,
                records,
                figures,
            }
        })
        .collect();
    Ok(Study {
        config: cfg.clone(),
        modes,
    })
}
