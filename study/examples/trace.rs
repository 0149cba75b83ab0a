//! One dynamic trial, cycle by cycle: what the replanner published and what the robot did.
//!
//! ```text
//! cargo run --release -p study --example trace -- [SCENARIO] [--trial K] [--max-s S] [--profile cautious|lean] [--csv]
//! ```
//! (`SCENARIO` defaults to `scenarios/paper-dynamic.toml`, `--trial` to 0, `--max-s` to the
//! study's 60 s; `--help` lists the ranges.)
//! Prints one line per planning cycle (time, robot position, speed, turn rate, distance driven and
//! status bits, path status, reason, the path's length and end point, clearance, and the
//! robot's speed, turn rate and bits on the state the cycle was planned from) and every contact, for
//! finding out why a trial of the Monte Carlo study ended as it did. `--csv` prints the same
//! cycles as CSV rows under a header, at the same precision (for scripts such as
//! `docs/dynamic-tuning/evasions.sh`), and the contacts and the end on stderr. It runs the study's own
//! closed loop ([`study::montecarlo::dynamic_trial::closed_loop`]) with the study's defaults
//! (refined hybrid, 100 agents, 10 000 evaluations per replan, the daemon's reaction to moving
//! obstacles) and the given profile, so a trial's line-by-line story ends where the study's
//! `trials.csv` row does.

use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use ipc_types::ranges::Range;
use node_runtime::ranges::{Flag, int, real, tools as range};

use ipc_types::scenario::Scenario;
use ipc_types::{path_reason_name, path_status_name};
use node_runtime::cli::ProfileArgs;
use planner::optim::Budget;
use planner::path::polyline_length;
use planner::plan::PlannerConfig;
use robot_sim::Motion;
use study::montecarlo::config::Contender;
use study::montecarlo::dynamic_trial::closed_loop;
use study::montecarlo::static_trial::TrialSetup;
use study::montecarlo::{DEFAULT_REPLAN_EVALS, DynamicParams};

/// One dynamic trial of the study, cycle by cycle.
#[derive(Debug, Parser)]
struct Args {
    /// The dynamic scenario file.
    #[arg(default_value = "scenarios/paper-dynamic.toml")]
    scenario: PathBuf,
    /// The trial (the study's start/goal draw and seed k).
    #[arg(long, default_value_t = 0, value_parser = int::<u32>(&TRIAL))]
    trial: u32,
    /// Stop after this much simulated time (s), in (0, 3600]; the study's trials end at 60 s.
    #[arg(long, default_value_t = 60.0, value_parser = real(&MAX_S), allow_hyphen_values = true)]
    max_s: f64,
    /// The safety profile of the planner and the robot.
    #[command(flatten)]
    profile: ProfileArgs,
    /// One CSV row per cycle under a header; contacts and the end on stderr.
    #[arg(long)]
    csv: bool,
}

/// `--trial`: the montecarlo `--first-trial` range.
const TRIAL: Flag = Flag {
    range: Range {
        input: "--trial",
        ..range::FIRST_TRIAL.range
    },
    bins: &["trace"],
};
/// `--max-s`: (0, 3600] s.
const MAX_S: Flag = Flag {
    range: Range::real("--max-s", "s", 0.0, 3600.0, "simulated time").open_lo(),
    bins: &["trace"],
};

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        // Output piped into `head` and the like: its reader has seen enough.
        Err(e)
            if e.downcast_ref::<io::Error>().map(io::Error::kind)
                == Some(io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("trace: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let mut out = io::stdout().lock();
    let (csv, k, max_s) = (args.csv, args.trial as usize, args.max_s);
    let profile = args.profile.profile();
    let scn = Scenario::load(&args.scenario)?;
    let params = DynamicParams {
        profile,
        ..DynamicParams::default()
    };
    let setup = TrialSetup {
        scenario: &scn,
        contender: Contender::Refined,
        budget: Budget::Evaluations(DEFAULT_REPLAN_EVALS),
        agents: PlannerConfig::default().agents,
        keep_figure: false,
    };
    let (mut run, start, goal) = closed_loop(&setup, k, &params)?;
    if csv {
        writeln!(out, "{CSV_HEADER}")?;
    } else {
        writeln!(out, "trial {k} ({profile}): start {start:?} goal {goal:?}")?;
    }
    let mut contacts = 0;
    while run.ticks() as f64 * params.dt < max_s && run.sim().motion() != Motion::Reached {
        let before = run.state().copied().unwrap_or_default();
        let cycle = run.step();
        let t = run.ticks() as f64 * params.dt;
        let s = run.state().copied().unwrap_or_default();
        if let Some(c) = cycle {
            let m = c.msg;
            let points: Vec<_> = m.points().collect();
            let end = points.last().map_or((f64::NAN, f64::NAN), |p| (p.x, p.y));
            let f2 = |x: f64| format!("{x:.2}");
            // The fields at the precision both formats print.
            let cells = [
                f2(t),
                f2(s.truth.x),
                f2(s.truth.y),
                f2(s.v_mps),
                f2(run.sim().distance()),
                s.status.to_string(),
                path_status_name(m.status).unwrap_or("?").to_owned(),
                path_reason_name(m.reason).unwrap_or("?").to_owned(),
                f2(polyline_length(&points)),
                f2(end.0),
                f2(end.1),
                format!("{:+.3}", m.min_clearance_m),
                f2(before.v_mps),
                before.status.to_string(),
                f2(s.omega_radps),
                f2(before.omega_radps),
            ];
            if csv {
                writeln!(out, "{}", cells.join(","))?;
            } else {
                writeln!(out, "{}", text_line(cells))?;
            }
        }
        for c in &run.contacts()[contacts..] {
            side_line(&mut out, csv, &format!("        CONTACT {}", c.describe()))?;
        }
        contacts = run.contacts().len();
    }
    let end = format!(
        "end: {:?} after {:.2} s, {} contacts, trapped {}",
        run.sim().motion(),
        run.ticks() as f64 * params.dt,
        run.contacts().len(),
        run.replanner().trapped()
    );
    Ok(side_line(&mut out, csv, &end)?)
}

const CSV_HEADER: &str = "t_s,x_m,y_m,v_mps,driven_m,bits,status,reason,length_m,end_x_m,end_y_m,clearance_m,v_before_mps,bits_before,omega_radps,omega_before_radps";

/// A line that is not a cycle (a contact, the end): on stdout in the text format, on stderr
/// beside the CSV rows.
fn side_line(out: &mut impl Write, csv: bool, line: &str) -> io::Result<()> {
    if csv {
        writeln!(io::stderr(), "{line}")
    } else {
        writeln!(out, "{line}")
    }
}

/// One cycle's cells in the text format.
fn text_line(cells: [String; 16]) -> String {
    let [
        t,
        x,
        y,
        v,
        driven,
        bits,
        status,
        reason,
        len,
        ex,
        ey,
        clear,
        vb,
        bb,
        w,
        wb,
    ] = cells;
    format!(
        "{t:>6} s  at ({x:>6}, {y:>6}) v {v:>5} w {w:>5} driven {driven:>6} m  bits {bits:>3}  path \
         {status:8} {reason:15} {len:>5} m to ({ex:>5}, {ey:>5}) clear {clear}  (before: v \
         {vb:>5} w {wb:>5} bits {bb})"
    )
}
