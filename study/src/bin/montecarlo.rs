//! `montecarlo`: the Monte Carlo study of issue 4 (the paper's Tables 3–4 and Figs 2–13).
//!
//! ```text
//! cargo run --release --bin montecarlo -- --out docs/results          # the default study
//! cargo run --release --bin montecarlo -- --scenario scenarios/paper-static.toml \
//!     --trials 50 --algorithms hybrid,hho,avoa,woa,gwo,sca,refined --budget-ms 10000 --out DIR
//! ```
//! Without `--scenario` it runs static mode on `scenarios/paper-static.toml` and dynamic mode
//! on `scenarios/paper-dynamic.toml` (or only the one `--mode` names). Bad flags print one
//! line and exit with code 2; a failed run exits with 1.

// Shared by both binaries of the crate; each uses part of it.
#[allow(dead_code)]
#[path = "common/cli.rs"]
mod cli;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use cli::{BudgetArgs, time_budget};
use indicatif::{ProgressBar, ProgressStyle};
use ipc_types::scenario::Scenario;
use node_runtime::cli::ProfileArgs;
use node_runtime::ranges::{int, path, real, tools as range};
use planner::optim::Budget;
use planner::replan::ReplanConfig;
use study::montecarlo::{
    Contender, DEFAULT_REPLAN_EVALS, DEFAULT_STATIC_EVALS, DynamicParams, Mode, ModeRun,
    StudyConfig, run_study, write_outputs,
};

/// Monte Carlo comparison of the hybrid HHO-AVOA, its five baselines and the refined hybrid.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// Scenario file; without it, the default study on both paper scenarios.
    #[arg(long, value_parser = path(&range::SCENARIO))]
    scenario: Option<PathBuf>,
    /// Trials per mode (trial k: SPEC §1 start/goal draw k, seed k).
    #[arg(long, default_value_t = 50, value_parser = int::<usize>(&range::TRIALS))]
    trials: usize,
    /// The first trial's index (trials --first-trial .. --first-trial + --trials run): seeds to
    /// tune on that the reported study, from 0, does not use.
    #[arg(long, default_value_t = 0, value_parser = int::<usize>(&range::FIRST_TRIAL))]
    first_trial: usize,
    /// Comma-separated: hybrid,hho,avoa,woa,gwo,sca,refined.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "hybrid,hho,avoa,woa,gwo,sca,refined"
    )]
    algorithms: Vec<Contender>,
    /// The budget per plan and per replan, and the population size.
    #[command(flatten)]
    budget: BudgetArgs,
    /// Wall-time budget per dynamic replan (ms), overriding --budget-ms / --max-evals there.
    #[arg(long, group = "replan", value_parser = real(&range::REPLAN_BUDGET_MS), allow_hyphen_values = true)]
    replan_budget_ms: Option<f64>,
    /// Evaluation budget per dynamic replan, overriding --budget-ms / --max-evals there.
    #[arg(long, group = "replan", value_parser = int::<u64>(&range::REPLAN_MAX_EVALS))]
    replan_max_evals: Option<u64>,
    /// static or dynamic (default: dynamic if the scenario has [dynamics]; both without --scenario).
    #[arg(long)]
    mode: Option<Mode>,
    /// Parallel work items (default: the available cores).
    #[arg(long, value_parser = int::<usize>(&range::JOBS))]
    jobs: Option<usize>,
    /// Output directory.
    #[arg(long, value_parser = path(&range::OUT))]
    out: PathBuf,
    /// Obstacle inflation of static plans (m); 0 = the paper's point robot.
    #[arg(long, default_value_t = 0.0, value_parser = real(&range::STATIC_CLEARANCE), allow_hyphen_values = true)]
    static_clearance: f64,
    /// Dynamic: radius of the robot disc judged for collisions (m).
    #[arg(long, default_value_t = 0.2, value_parser = real(&range::ROBOT_RADIUS), allow_hyphen_values = true)]
    robot_radius: f64,
    /// Dynamic: obstacle inflation used by the planner (m).
    #[arg(long, default_value_t = 0.3, value_parser = real(&range::CLEARANCE), allow_hyphen_values = true)]
    clearance: f64,
    /// Dynamic: simulated time limit per trial (s).
    #[arg(long, default_value_t = 60.0, value_parser = real(&range::TIME_LIMIT_S), allow_hyphen_values = true)]
    time_limit_s: f64,
    /// Dynamic: simulation step (s).
    #[arg(long, default_value_t = 0.02, value_parser = real(&range::DT), allow_hyphen_values = true)]
    dt: f64,
    /// Dynamic: replanning period (s); default the scenario's dynamics.period_s.
    #[arg(long, value_parser = real(&range::REPLAN_PERIOD_S), allow_hyphen_values = true)]
    replan_period_s: Option<f64>,
    /// Dynamic: start every replan from a fresh uniform population (no warm start).
    #[arg(long)]
    cold_replans: bool,
    /// Dynamic: the safety profile of the planner and the robot (`--profile cautious|lean`,
    /// `--lean`; lean: shorter trips, more contacts, docs/dynamic-tuning/README.md).
    #[command(flatten)]
    profile: ProfileArgs,
    /// Dynamic: time from a snapshot to the publication of its path (ms), the daemon's
    /// budget [default: 50].
    #[arg(long, value_parser = real(&range::LATENCY_MS), allow_hyphen_values = true)]
    latency_ms: Option<f64>,
    /// Dynamic: the daemon's time-aware horizon (s, 0 = off) [default: the daemon's].
    #[arg(long, value_parser = real(&range::HORIZON_S), allow_hyphen_values = true)]
    horizon_s: Option<f64>,
    /// Dynamic: the daemon's motion margin (periods, 0 = off) [default: the daemon's].
    #[arg(long, value_parser = real(&range::MOTION_PERIODS), allow_hyphen_values = true)]
    motion_periods: Option<f64>,
    /// Dynamic: the daemon's evasion horizon (s, 0 = never evade) [default: the daemon's].
    #[arg(long, value_parser = real(&range::EVADE_HORIZON_S), allow_hyphen_values = true)]
    evade_horizon_s: Option<f64>,
    /// Dynamic: a moving robot on a collision course with an obstacle within this time
    /// evades (s, 0 = only a standing robot does; docs/dynamic-tuning/README.md) [default:
    /// 0].
    #[arg(long, value_parser = real(&range::CLOSING_S), allow_hyphen_values = true)]
    closing_s: Option<f64>,
    /// Dynamic: the daemon's early paths (evaluations, 0 = none) [default: the daemon's].
    #[arg(long, value_parser = int::<u64>(&range::EARLY_EVALS))]
    early_evals: Option<u64>,
    /// Dynamic: the daemon's look-ahead along directed obstacles' tracks (s, 0 = off)
    /// [default: the daemon's].
    #[arg(long, value_parser = real(&range::LOOKAHEAD_S), allow_hyphen_values = true)]
    lookahead_s: Option<f64>,
    /// Dynamic: the daemon's standoff margin (m) [default: the daemon's].
    #[arg(long, value_parser = real(&range::STANDOFF_MARGIN_M), allow_hyphen_values = true)]
    standoff_margin_m: Option<f64>,
    /// The trial drawn in the path and convergence figures [default: --first-trial].
    #[arg(long, value_parser = int::<usize>(&range::FIGURE_TRIAL))]
    figure_trial: Option<usize>,
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => return node_runtime::cli::flag_error("montecarlo", &e),
    };
    let cfg = match config(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("montecarlo: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&cfg, &args.out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("montecarlo: {e}");
            ExitCode::from(1)
        }
    }
}

/// A scenario path: as given, else relative to the workspace this binary was built in.
fn default_scenario(file: &str) -> PathBuf {
    let here = PathBuf::from("scenarios").join(file);
    if here.exists() {
        return here;
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(file)
}

fn config(a: &Args) -> Result<StudyConfig, String> {
    // The parsers keep every budget in its documented range (> 0).
    let common = a.budget.one()?;
    let replan = match (a.replan_budget_ms, a.replan_max_evals) {
        (Some(ms), _) => Some(time_budget(ms)),
        (_, Some(n)) => Some(Budget::Evaluations(n)),
        _ => None,
    };
    let budget = |mode: Mode| match mode {
        Mode::Static => common.unwrap_or(Budget::Evaluations(DEFAULT_STATIC_EVALS)),
        Mode::Dynamic => replan
            .or(common)
            .unwrap_or(Budget::Evaluations(DEFAULT_REPLAN_EVALS)),
    };
    let load = |path: &Path| Scenario::load(path).map_err(|e| e.to_string());
    let mut runs = Vec::new();
    let mut add = |mode: Mode, path: PathBuf, scenario: Scenario| {
        runs.push(ModeRun {
            mode,
            scenario_file: path.display().to_string(),
            scenario,
            budget: budget(mode),
        });
    };
    match &a.scenario {
        Some(path) => {
            let scn = load(path)?;
            let mode = a.mode.unwrap_or(if scn.is_dynamic() {
                Mode::Dynamic
            } else {
                Mode::Static
            });
            add(mode, path.clone(), scn);
        }
        None => {
            for (mode, file) in [
                (Mode::Static, "paper-static.toml"),
                (Mode::Dynamic, "paper-dynamic.toml"),
            ] {
                if a.mode.is_none_or(|m| m == mode) {
                    let path = default_scenario(file);
                    let scn = load(&path)?;
                    add(mode, path, scn);
                }
            }
        }
    }
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let cfg = StudyConfig {
        runs,
        trials: a.trials,
        first_trial: a.first_trial,
        contenders: a.algorithms.clone(),
        agents: a.budget.agents,
        static_clearance: a.static_clearance,
        dynamic: DynamicParams {
            robot_radius: a.robot_radius,
            clearance: a.clearance,
            time_limit_s: a.time_limit_s,
            dt: a.dt,
            replan_period_s: a.replan_period_s,
            warm_start: !a.cold_replans,
            ..dynamic_defaults(a)
        },
        jobs,
        figure_trial: a.figure_trial.unwrap_or(a.first_trial),
    };
    cfg.validate().map_err(|e| e.to_string())?;
    Ok(cfg)
}

/// The daemon's reaction to moving obstacles, with the flags that override it.
fn dynamic_defaults(a: &Args) -> DynamicParams {
    let d = DynamicParams::default();
    let latency_s = a.latency_ms.map_or(d.latency_s, |ms| ms / 1e3);
    let r = d.replan;
    DynamicParams {
        latency_s,
        profile: a.profile.profile(),
        replan: ReplanConfig {
            latency_s,
            closing_s: a.closing_s.unwrap_or(r.closing_s),
            horizon_s: a.horizon_s.unwrap_or(r.horizon_s),
            motion_periods: a.motion_periods.unwrap_or(r.motion_periods),
            evade_horizon_s: a.evade_horizon_s.unwrap_or(r.evade_horizon_s),
            early_evals: a.early_evals.unwrap_or(r.early_evals),
            standoff_margin: a.standoff_margin_m.unwrap_or(r.standoff_margin),
            lookahead_s: a.lookahead_s.unwrap_or(r.lookahead_s),
            ..r
        },
        ..d
    }
}

fn run(cfg: &StudyConfig, out: &Path) -> Result<(), String> {
    let t0 = Instant::now();
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} trials ({eta} left)",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar
    });
    let mut on_done = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let study = run_study(cfg, &mut on_done).map_err(|e| e.to_string())?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let wall = t0.elapsed().as_secs_f64();
    write_outputs(&study, out, Some(wall)).map_err(|e| e.to_string())?;
    let rows: usize = study.modes.iter().map(|m| m.records.len()).sum();
    eprintln!(
        "montecarlo: {rows} rows, {} mode(s), {wall:.1} s; wrote {}",
        study.modes.len(),
        out.display()
    );
    Ok(())
}
