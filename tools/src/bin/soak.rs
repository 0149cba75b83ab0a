//! `soak`: run the three daemons under obstacle churn for a long time and measure replanning
//! latency, deadline overruns, IPC hops, and each daemon's CPU and memory.
//!
//! ```text
//! cargo run --release --bin soak -- --scenario FILE --duration-s S [--budget-ms MS]
//!     [--period-ms P] [--obstacles K] [--max-step M] [--out DIR] [--max-p99-ms X]
//!     [--max-overruns N] [--pin-planner CPU] [--record FILE.mcap] [--split [--port PORT]]
//!     [--profile cautious|lean | --lean] [--closing-s S]
//! ```
//! `--profile lean` (or `--lean`) and `--closing-s` soak the lean profile and the
//! collision-course horizon (as `launch` does; recorded in `soak.json`'s `run`).
//! `--split` soaks the two-domain set-up of `launch --split` (feed + planner in one iceoryx2
//! domain, the simulator and this monitor in the other, two bridges over Zenoh on loopback;
//! the bridges are reported like the daemons; the file census counts the robot's domain).
//! `--record` records every topic into an MCAP file (a recorder thread in this process, one
//! more subscriber; its CPU counts in the monitor's figure).
//! Exit 0 when every daemon survived and every threshold held, 1 when a daemon crashed, a
//! threshold broke (each named) or the system did not start, 2 for bad flags.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use ipc_types::MAX_OBSTACLES;
use ipc_types::scenario::Scenario;
use node_runtime::cli::{ProfileArgs, parse_namespace, parse_prefix};
use node_runtime::ranges::{int, path, real, tools as range};
use tools::launch::default_scenario;
use tools::proc::{refresh_daemons, unique_name};
use tools::soak::{SoakConfig, Thresholds, report::table, run, write_outputs};
use tools::system::SystemConfig;

/// Soak the three daemons: replanning latency, overruns, IPC hops, CPU and memory.
#[derive(Debug, Parser)]
#[command(name = "soak", version)]
struct Args {
    /// Scenario file (default: scenarios/paper-dynamic.toml).
    #[arg(long, value_parser = path(&range::SCENARIO))]
    scenario: Option<PathBuf>,
    /// How long to soak once the daemons are ready (s).
    #[arg(long, default_value_t = 600.0, value_parser = real(&range::SOAK_DURATION_S))]
    duration_s: f64,
    /// Planner time budget per replan (ms).
    #[arg(long, default_value_t = 50.0, value_parser = real(&range::BUDGET_MS))]
    budget_ms: f64,
    /// Obstacle period (ms; default: the scenario's, 200 ms for a static one).
    #[arg(long, value_parser = real(&range::PERIOD_MS))]
    period_ms: Option<f64>,
    /// Obstacles in the field, in total (the feed adds the missing ones reproducibly; at
    /// least the scenario's, at most 64).
    #[arg(long, value_parser = int::<usize>(&range::OBSTACLES))]
    obstacles: Option<usize>,
    /// Largest obstacle step per period (m; dynamic scenarios only).
    #[arg(long, value_parser = real(&range::MAX_STEP))]
    max_step: Option<f64>,
    /// Write soak.json and latency.svg here.
    #[arg(long, value_parser = path(&range::OUT))]
    out: Option<PathBuf>,
    /// Fail when the snapshot -> path latency p99 exceeds this (ms).
    #[arg(long, value_parser = real(&range::MAX_P99_MS))]
    max_p99_ms: Option<f64>,
    /// Fail when more planning cycles than this exceed their budget.
    #[arg(long, value_parser = int::<u64>(&range::MAX_OVERRUNS))]
    max_overruns: Option<u64>,
    /// Fail when any daemon's RSS grows by more than this after the warm-up (kB).
    #[arg(long, value_parser = int::<i64>(&range::MAX_RSS_GROWTH_KB))]
    max_rss_growth_kb: Option<i64>,
    /// Fail when fewer snapshots than this got a path (%).
    #[arg(long, value_parser = real(&range::MIN_PLANNED_PCT))]
    min_planned_pct: Option<f64>,
    /// Fail when the run's iceoryx2 files grow by more than this many.
    #[arg(long, value_parser = int::<i64>(&range::MAX_SHM_GROWTH))]
    max_shm_growth: Option<i64>,
    /// Fail when the robot touched obstacles more often than this (ground truth).
    #[arg(long, value_parser = int::<u32>(&range::MAX_CONTACTS))]
    max_contacts: Option<u32>,
    /// Fail when more final paths than this are not OK (UNSAFE, NO_PATH, STALE; %).
    #[arg(long, value_parser = real(&range::MAX_NOT_OK_PCT))]
    max_not_ok_pct: Option<f64>,
    /// Fail when the snapshot -> early path latency p99 exceeds this (ms).
    #[arg(long, value_parser = real(&range::MAX_EARLY_P99_MS))]
    max_early_p99_ms: Option<f64>,
    /// Run the planner pinned to this CPU (sched_setaffinity before exec, like taskset -c).
    #[arg(long, value_parser = int::<usize>(&range::PIN_PLANNER))]
    pin_planner: Option<usize>,
    /// Run the feed, the simulator and this monitor pinned to this CPU (with
    /// `--pin-planner`: the planner alone on its core, so nothing waits for its time slice).
    #[arg(long, value_parser = int::<usize>(&range::PIN_OTHERS))]
    pin_others: Option<usize>,
    /// Seed of the obstacle motion, the extra obstacles and the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Service namespace (default: a fresh one of this run).
    #[arg(long, value_parser = parse_namespace)]
    namespace: Option<String>,
    /// iceoryx2 prefix (domain) (default: a fresh one of this run, removed afterwards).
    #[arg(long, value_parser = parse_prefix)]
    iox_prefix: Option<String>,
    /// Seconds between live lines (0: none).
    #[arg(long, default_value_t = 5.0, value_parser = real(&range::LIVE_S))]
    live_s: f64,
    /// Echo the daemons' logs.
    #[arg(long)]
    verbose: bool,
    /// Record every topic of the soak into this MCAP file.
    #[arg(long, value_parser = path(&range::RECORD))]
    record: Option<PathBuf>,
    /// Two domains joined by two bridges over Zenoh on loopback (see `launch --split`).
    #[arg(long)]
    split: bool,
    /// The loopback TCP port of --split's Zenoh link (default: a free one).
    #[arg(long, requires = "split", value_parser = int::<u16>(&range::PORT))]
    port: Option<u16>,
    /// The dynamic safety profile, passed to the planner and the simulator alike.
    #[command(flatten)]
    profile: ProfileArgs,
    /// A moving robot on a collision course with an obstacle within this time evades
    /// (`planner-daemon --closing-s`; s, 0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = real(&range::CLOSING_S), allow_hyphen_values = true)]
    closing_s: f64,
}

fn bad_flag(msg: String) -> ExitCode {
    eprintln!("soak: error: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return node_runtime::cli::flag_error("soak", &e),
    };
    let path = args.scenario.clone().unwrap_or_else(default_scenario);
    let scenario = match Scenario::load(&path) {
        Ok(s) => s,
        Err(e) => return bad_flag(format!("--scenario {}: {e}", path.display())),
    };
    let have = scenario.obstacles.len();
    let total = args.obstacles.unwrap_or(have);
    if total < have || total > MAX_OBSTACLES {
        return bad_flag(format!(
            "--obstacles {total}: the scenario has {have}, a snapshot holds at most {MAX_OBSTACLES}"
        ));
    }
    if args.max_step.is_some() && scenario.dynamics.is_none() {
        return bad_flag(format!(
            "--max-step: scenario `{}` is static",
            scenario.name
        ));
    }
    let cpus = std::thread::available_parallelism().map_or(1, usize::from);
    for (flag, cpu) in [
        ("--pin-planner", args.pin_planner),
        ("--pin-others", args.pin_others),
    ] {
        if let Some(cpu) = cpu
            && cpu >= cpus
        {
            return bad_flag(format!(
                "{flag} {cpu}: this machine has CPUs 0..{}",
                cpus - 1
            ));
        }
    }
    if args.split {
        tools::proc::refresh_daemons_and_bridge();
    } else {
        refresh_daemons();
    }
    // The path as given: the daemons run in this working directory, and their logs, which
    // the soak writes beside its report, then carry no machine path.
    let namespace = args
        .namespace
        .clone()
        .unwrap_or_else(|| unique_name("soak"));
    let mut system = SystemConfig::new(path, &namespace);
    let own_prefix = args.iox_prefix.is_none();
    system.prefix = Some(
        args.iox_prefix
            .clone()
            .unwrap_or_else(|| format!("{}_", unique_name("soak"))),
    );
    if args.split {
        let port = match args.port.map_or_else(tools::proc::free_port, Ok) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("soak: error: no free loopback port: {e}");
                return ExitCode::from(1);
            }
        };
        system.split = Some(tools::system::Split {
            planner_prefix: format!("{}planner_", system.prefix.clone().unwrap_or_default()),
            port,
            extra: Default::default(),
        });
    }
    system.seed = args.seed;
    system.profile = args.profile.profile();
    system.closing_s = args.closing_s;
    system.budget_ms = args.budget_ms;
    system.echo = args.verbose;
    system.detach = true;
    system.pin_cpu[1] = args.pin_planner;
    if let Some(cpu) = args.pin_others {
        system.pin_cpu[0] = Some(cpu);
        system.pin_cpu[2] = Some(cpu);
        if let Err(e) = tools::proc::pin_to_cpu(cpu) {
            eprintln!("soak: cannot pin the monitor to CPU {cpu}: {e}");
            return ExitCode::from(1);
        }
    }
    if let Some(p) = args.period_ms {
        // The feed publishes at this period; the simulator's path age limit follows it.
        for i in [0, 2] {
            system.extra[i].extend(["--period-ms".into(), p.to_string()]);
        }
    }
    let feed = &mut system.extra[0];
    if total > have {
        feed.extend(["--obstacles".into(), (total - have).to_string()]);
    }
    if let Some(m) = args.max_step {
        feed.extend(["--max-step".into(), m.to_string()]);
    }
    let period_ms = args.period_ms.unwrap_or_else(|| {
        scenario
            .dynamics
            .as_ref()
            .map_or(200.0, |d| d.period_s * 1e3)
    });
    let mut cfg = SoakConfig::new(system, Duration::from_secs_f64(args.duration_s));
    cfg.period_ms = period_ms;
    cfg.obstacles = total;
    cfg.max_step = args.max_step;
    cfg.own_prefix = own_prefix;
    cfg.record = args.record.clone();
    cfg.live_every = (args.live_s > 0.0).then(|| Duration::from_secs_f64(args.live_s));
    cfg.thresholds = Thresholds {
        max_p99_ms: args.max_p99_ms,
        max_overruns: args.max_overruns,
        max_rss_growth_kb: args.max_rss_growth_kb,
        min_planned_pct: args.min_planned_pct,
        max_shm_growth: args.max_shm_growth,
        max_contacts: args.max_contacts,
        max_not_ok_pct: args.max_not_ok_pct,
        max_early_p99_ms: args.max_early_p99_ms,
    };
    let report = match run(&cfg) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("soak: error: {e:#}");
            return ExitCode::from(1);
        }
    };
    print!("{}", table(&report));
    if let Some(r) = &report.recording {
        println!("recorded {}", r.line());
    }
    let mut failed = !report.failures.is_empty();
    if let Some(dir) = &args.out {
        match write_outputs(&report, dir) {
            Ok(()) => println!("wrote {}/soak.json and latency.svg", dir.display()),
            Err(e) => {
                eprintln!("soak: error: {e:#}");
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
