//! `launch`: start obstacle-feed, planner-daemon and robot-sim, show a live status line,
//! and print a summary when the robot reaches its goal.
//!
//! ```text
//! cargo run --release --bin launch -- [--scenario FILE] [--budget-ms MS] [--seed K] [--timeout-s S] [--json]
//!     [--record FILE.mcap] [--svg FILE.svg] [--split [--port PORT]]
//!     [--profile cautious|lean | --lean] [--closing-s S]
//! ```
//! `--profile lean` (or `--lean`) runs the lean profile: `--profile lean` to the planner and
//! the simulator alike (`ipc_types::profile`); `--closing-s` the planner's collision-course
//! horizon (docs/dynamic-tuning/README.md).
//! `--split` runs the system as two iceoryx2 domains on this machine, as it would run on two
//! hosts: the feed and the planner in `<P>planner_`, the simulator in `<P>robot_` (`P` the
//! `--iox-prefix`, default `replan_`), a `bridge` in each, linked by Zenoh over
//! `tcp/127.0.0.1:PORT` (default 7447). The summary is observed from the robot's domain.
//! `--record` records every topic into an MCAP file (`tools::record`); `--svg` draws the run
//! (`tools::look`), from that recording or from a temporary one.
//! Exit 0 when the goal was reached, 1 otherwise (timeout, a crashed daemon, a start-up
//! failure), 2 for bad flags.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use ipc_types::scenario::Scenario;
use node_runtime::cli::{ProfileArgs, parse_namespace, parse_prefix};
use node_runtime::ranges::{int, path, real, tools as range};
use tools::launch::{default_scenario, print_human, run};
use tools::proc::{refresh_daemons, refresh_daemons_and_bridge, unique_name};
use tools::system::{Split, SystemConfig};

/// Launch the three daemons locally and drive the robot to its goal.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// Scenario file (default: scenarios/paper-dynamic.toml).
    #[arg(long, value_parser = path(&range::SCENARIO))]
    scenario: Option<PathBuf>,
    /// Planner time budget per replan (ms).
    #[arg(long, default_value_t = 50.0, value_parser = real(&range::BUDGET_MS), allow_hyphen_values = true)]
    budget_ms: f64,
    /// Seed of the obstacle motion and of the planner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 120.0, value_parser = real(&range::TIMEOUT_S), allow_hyphen_values = true)]
    timeout_s: f64,
    /// Service namespace (default: the scenario's name).
    #[arg(long, value_parser = parse_namespace)]
    namespace: Option<String>,
    /// iceoryx2 prefix (domain); default: $REPLAN_IOX2_PREFIX or iceoryx2's own.
    #[arg(long, value_parser = parse_prefix)]
    iox_prefix: Option<String>,
    /// Echo the daemons' logs.
    #[arg(long)]
    verbose: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
    /// Record every topic of the run into this MCAP file.
    #[arg(long, value_parser = path(&range::RECORD))]
    record: Option<PathBuf>,
    /// Draw the run (trajectory, obstacles, paths, timeline) into this SVG file.
    #[arg(long, value_parser = path(&range::SVG))]
    svg: Option<PathBuf>,
    /// Two iceoryx2 domains joined by two bridges over Zenoh on loopback (feed + planner in
    /// one, the simulator in the other).
    #[arg(long)]
    split: bool,
    /// The loopback TCP port of the Zenoh link of --split.
    #[arg(long, default_value_t = 7447, requires = "split", value_parser = int::<u16>(&range::PORT))]
    port: u16,
    /// The dynamic safety profile, passed to the planner and the simulator alike.
    #[command(flatten)]
    profile: ProfileArgs,
    /// A moving robot on a collision course with an obstacle within this time evades
    /// (`planner-daemon --closing-s`; s, 0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = real(&range::CLOSING_S), allow_hyphen_values = true)]
    closing_s: f64,
}

/// Draws the recording `file` into `svg`.
fn draw(file: &std::path::Path, svg: &std::path::Path, scenario: &str) -> anyhow::Result<String> {
    let rec = tools::record::file::open(file)?;
    let title = format!("{scenario} (launch, namespace {})", rec.meta.namespace);
    tools::look::draw(&rec, svg, &title)
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return node_runtime::cli::flag_error("launch", &e),
    };
    let scenario_path = args.scenario.clone().unwrap_or_else(default_scenario);
    let scenario = match Scenario::load(&scenario_path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("launch: error: {e}");
            return ExitCode::from(2);
        }
    };
    if args.split {
        refresh_daemons_and_bridge();
    } else {
        refresh_daemons();
    }
    // The path as given (the daemons run in this working directory).
    let mut cfg = SystemConfig::new(
        scenario_path,
        args.namespace.as_deref().unwrap_or(&scenario.name),
    );
    cfg.prefix = args.iox_prefix.clone();
    if args.split {
        let base = args.iox_prefix.as_deref().unwrap_or("replan_");
        cfg.prefix = Some(format!("{base}robot_"));
        cfg.split = Some(Split {
            planner_prefix: format!("{base}planner_"),
            port: args.port,
            extra: Default::default(),
        });
    }
    cfg.seed = args.seed;
    cfg.profile = args.profile.profile();
    cfg.closing_s = args.closing_s;
    cfg.budget_ms = args.budget_ms;
    cfg.echo = args.verbose;
    // --svg without --record draws from a temporary recording, removed afterwards.
    let temporary = (args.svg.is_some() && args.record.is_none())
        .then(|| std::env::temp_dir().join(format!("{}.mcap", unique_name("launch_svg"))));
    let recording = args.record.clone().or(temporary.clone());
    let result = run(
        &cfg,
        Duration::from_secs_f64(args.timeout_s),
        !args.json,
        recording.as_deref(),
    );
    let drawn = match (&result, &args.svg, &recording) {
        (Ok(_), Some(svg), Some(file)) => Some(draw(file, svg, &scenario.name)),
        _ => None,
    };
    if let Some(t) = &temporary {
        let _ = std::fs::remove_file(t);
    }
    match result {
        Ok(summary) => {
            if args.json {
                println!("{}", serde_json::to_string(&summary).unwrap_or_default());
            } else {
                print_human(&summary);
            }
            match drawn {
                Some(Ok(line)) => eprintln!("launch: {line}"),
                Some(Err(e)) => {
                    eprintln!("launch: error: {}", node_runtime::cli::one_line(e.as_ref()));
                    return ExitCode::from(1);
                }
                None => {}
            }
            if summary.reached {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("launch: error: {e:#}");
            ExitCode::from(1)
        }
    }
}
