//! The shortest contact-free trip with full foresight ([`study::hindsight`]) for each trial of
//! a dynamic scenario: the same start, goal and obstacle field (seed k) as trial k of the
//! Monte Carlo study, one CSV row a trial on stdout.
//!
//! ```text
//! cargo run --release -p study --example hindsight -- scenarios/paper-dynamic.toml --trials 50 [--clearance 0.3]
//! ```
//! Columns: `trial`, the start and goal, `straight_m` (their distance), `length_m` of the
//! trip (empty: none within `--max-factor` times the straight distance arrives by the study's
//! time limit), `expanded` (states searched) and `ms` (wall time, this machine). `docs/hindsight/run.sh` runs it for the committed study and compares.

use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use clap::Parser;
use ipc_types::ranges::Range;
use ipc_types::scenario::Scenario;
use node_runtime::ranges::{Flag, int, real, tools as range};
use robot_sim::SimParams;
use study::hindsight::{Lattice, Search, TrialWorld, Trip};
use study::montecarlo::DynamicParams;

/// The shortest contact-free trip with full foresight, per trial of a dynamic scenario.
#[derive(Debug, Parser)]
struct Args {
    /// The dynamic scenario file.
    #[arg(default_value = "scenarios/paper-dynamic.toml")]
    scenario: PathBuf,
    /// The first trial.
    #[arg(long, default_value_t = 0, value_parser = int::<u32>(&range::FIRST_TRIAL))]
    first_trial: u32,
    /// How many trials.
    #[arg(long, default_value_t = 50, value_parser = int::<u32>(&TRIALS))]
    trials: u32,
    /// The robot's centre keeps this from every obstacle's edge (m), in [0, 2]: 0.3 is the
    /// study's clearance, 0.2 its robot radius (contact only).
    #[arg(long, default_value_t = 0.3, value_parser = real(&CLEARANCE), allow_hyphen_values = true)]
    clearance: f64,
    /// Lattice spacing (m), in [0.01, 0.5].
    #[arg(long, default_value_t = 0.05, value_parser = real(&SPACING), allow_hyphen_values = true)]
    h: f64,
    /// The longest move (periods), 1 to 8.
    #[arg(long, default_value_t = 3, value_parser = int::<u8>(&MAX_PERIODS))]
    max_periods: u8,
    /// Trips longer than this many times the straight distance are not searched, in [1, 10].
    #[arg(long, default_value_t = 2.0, value_parser = real(&MAX_FACTOR), allow_hyphen_values = true)]
    max_factor: f64,
    /// Trials searched at once, 1 to 64 (each holds a lattice of about 200 MB).
    #[arg(long, default_value_t = 2, value_parser = int::<u8>(&JOBS))]
    jobs: u8,
}

/// A flag of this example in the project's range table format (`node_runtime::ranges`).
const fn flag(range: Range) -> Flag {
    Flag {
        range,
        bins: &["hindsight"],
    }
}
const TRIALS: Flag =
    flag(Range::real("--trials", "trials", 1.0, 10_000.0, "trials searched").integer());
const CLEARANCE: Flag = flag(Range::real(
    "--clearance",
    "m",
    0.0,
    2.0,
    "kept from every edge",
));
const SPACING: Flag = flag(Range::real("--h", "m", 0.01, 0.5, "the lattice spacing"));
const MAX_PERIODS: Flag =
    flag(Range::real("--max-periods", "periods", 1.0, 8.0, "the longest move").integer());
const MAX_FACTOR: Flag = flag(Range::real(
    "--max-factor",
    "1",
    1.0,
    10.0,
    "the longest trip searched, in straight distances",
));
const JOBS: Flag = flag(
    Range::real(
        "--jobs",
        "threads",
        1.0,
        64.0,
        "each holds a lattice of about 200 MB",
    )
    .integer(),
);

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hindsight: {e}");
            ExitCode::FAILURE
        }
    }
}

/// One trial's row.
struct Row {
    k: u64,
    start: (f64, f64),
    goal: (f64, f64),
    trip: Option<Trip>,
    expanded: u64,
    ms: f64,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let scn = Scenario::load(&args.scenario)?;
    let study = DynamicParams::default();
    let follower = SimParams::default().follower;
    let lattice = Lattice {
        h: args.h,
        max_periods: args.max_periods.into(),
    };
    let ks: Vec<u64> = (0..args.trials)
        .map(|i| u64::from(args.first_trial + i))
        .collect();
    let next = Mutex::new(ks.iter());
    let rows = Mutex::new(Vec::new());
    let trial = |search: &mut Search, k: u64| -> Result<Row, String> {
        let world = TrialWorld::new(&scn, k, study.clearance, study.time_limit_s)?;
        let q = world.query(
            follower.cruise_speed,
            follower.goal_tolerance,
            args.clearance,
            study.time_limit_s,
            args.max_factor,
        );
        let t0 = Instant::now();
        let trip = search
            .shortest_trip(&q, lattice)
            .map_err(|e| e.to_string())?;
        Ok(Row {
            k,
            start: (world.start.x, world.start.y),
            goal: (world.goal.x, world.goal.y),
            trip,
            expanded: search.expanded,
            ms: t0.elapsed().as_secs_f64() * 1e3,
        })
    };
    let failed = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..args.jobs)
            .map(|_| {
                scope.spawn(|| -> Result<(), String> {
                    let mut search = Search::default();
                    loop {
                        let Some(&k) = next.lock().map_err(|e| e.to_string())?.next() else {
                            return Ok(());
                        };
                        let row = trial(&mut search, k)?;
                        rows.lock().map_err(|e| e.to_string())?.push(row);
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|_| Err("a worker panicked".into())))
            .find_map(Result::err)
    });
    if let Some(e) = failed {
        return Err(e.into());
    }
    let mut rows = rows.into_inner().map_err(|e| e.to_string())?;
    rows.sort_by_key(|r| r.k);
    let mut out = io::stdout().lock();
    writeln!(
        out,
        "trial,start_x,start_y,goal_x,goal_y,straight_m,length_m,expanded,ms"
    )?;
    for r in &rows {
        let straight = (r.goal.0 - r.start.0).hypot(r.goal.1 - r.start.1);
        let length = r.trip.map_or(String::new(), |t| format!("{:.4}", t.length));
        writeln!(
            out,
            "{},{:.6},{:.6},{:.6},{:.6},{straight:.4},{length},{},{:.0}",
            r.k, r.start.0, r.start.1, r.goal.0, r.goal.1, r.expanded, r.ms
        )?;
    }
    Ok(())
}
