//! `worlds`: the random-world benchmark of issue 12. Plans N seeded random worlds with each
//! setting at each budget and prints, per setting and budget, the median / p90 / worst gap
//! to the exact shortest path, the collision-free fraction and the median evaluations.
//!
//! ```text
//! cargo run --release --bin worlds -- --set holdout --worlds 100 \
//!     --variants paper,refined,refined-h3,refined-h5 --budgets-ms 5,20,50 --out docs/quality-results
//! cargo run --release --bin worlds -- --set tune --discs 32-32 --budgets-ms 20
//! ```
//! Tune on `--set tune` (seeds 0..N); report `--set holdout` (seeds 1000000..). Time budgets
//! are not reproducible (the machine's load changes them); `--max-evals` budgets are. Bad
//! flags print one line and exit with code 2.

// Shared by both binaries of the crate; each uses part of it.
#[allow(dead_code)]
#[path = "common/cli.rs"]
mod cli;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use cli::{BudgetArgs, parse_discs, parse_radius};
use node_runtime::ranges::{int, path, text, tools as range};
use planner::optim::Budget;
use planner::worlds::WorldSpec;
use study::worlds::{
    BenchVariant, SeedSet, WorldRecord, run_world, summarise, table_md, to_csv, worlds,
};

/// Random-world benchmark: gap to the exact shortest path and collision-free fraction.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// tune (seeds 0..N) or holdout (seeds 1000000..1000000+N).
    #[arg(long, default_value = "holdout")]
    set: SeedSet,
    /// Number of worlds N.
    #[arg(long, default_value_t = 100, value_parser = int::<usize>(&range::WORLDS))]
    worlds: usize,
    /// Disc count range, LO-HI.
    #[arg(long, default_value = "8-20", value_parser = parse_discs)]
    discs: [usize; 2],
    /// Disc radius range (m), LO-HI.
    #[arg(long, default_value = "0.4-1.4", value_parser = parse_radius)]
    radius: [f64; 2],
    /// Let discs overlap.
    #[arg(long)]
    overlap: bool,
    /// Comma-separated settings: paper, refined, refined-hN.
    #[arg(long, value_delimiter = ',', default_value = "paper,refined")]
    variants: Vec<BenchVariant>,
    /// The budgets (default: 20 ms) and the population size.
    #[command(flatten)]
    budget: BudgetArgs,
    /// Write NAME.csv (one line per answer) and NAME.md (the table) into this directory.
    #[arg(long, value_parser = path(&range::OUT))]
    out: Option<PathBuf>,
    /// File stem of the outputs [default: worlds-SET-DISCS].
    #[arg(long, value_parser = stem)]
    name: Option<String>,
}

/// `--name`: a file stem in range, without a `/`.
fn stem(s: &str) -> Result<String, String> {
    let name = text(&range::NAME)(s)?;
    if name.contains('/') {
        return Err(range::NAME.range.outside(&format!("'{s}' (a `/`)")));
    }
    Ok(name)
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => return node_runtime::cli::flag_error("worlds", &e),
    };
    let spec = WorldSpec {
        discs: args.discs,
        radius: args.radius,
        overlap: args.overlap,
        ..WorldSpec::default()
    };
    if let Err(e) = spec.check() {
        eprintln!("worlds: --discs/--radius: {e}");
        return ExitCode::from(2);
    }
    let mut budgets = args.budget.budgets();
    if budgets.is_empty() {
        budgets.push(Budget::Time(Duration::from_millis(20)));
    }
    match run(&args, &spec, &budgets) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("worlds: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(args: &Args, spec: &WorldSpec, budgets: &[Budget]) -> Result<(), String> {
    let ws = worlds(spec, args.set, args.worlds);
    let mut records: Vec<WorldRecord> = Vec::new();
    for &variant in &args.variants {
        for &budget in budgets {
            for w in &ws {
                let r = run_world(w, spec, variant, budget, args.budget.agents)
                    .map_err(|e| format!("world {}: {e}", w.seed))?;
                records.push(r);
            }
        }
    }
    let rows = summarise(&records);
    let [lo, hi] = spec.discs;
    let header = format!(
        "Random worlds ({} set, {} worlds, {lo}-{hi} discs, radius {}-{} m, overlap {}), \
         hybrid HHO-AVOA, {} agents, point robot; gap = L / L_exact - 1.\n\n",
        args.set.name(),
        args.worlds,
        spec.radius[0],
        spec.radius[1],
        if spec.overlap { "on" } else { "off" },
        args.budget.agents
    );
    let table = table_md(&rows);
    print!("{header}{table}");
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let stem = args
            .name
            .clone()
            .unwrap_or_else(|| format!("worlds-{}-{lo}-{hi}", args.set.name()));
        let write = |ext: &str, text: &str| {
            let path = dir.join(format!("{stem}.{ext}"));
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
        };
        write("csv", &to_csv(&records))?;
        write("md", &format!("{header}{table}"))?;
    }
    Ok(())
}
