//! `replay`: publish a recording's obstacle snapshots and goals on their recorded timing, or
//! draw the recorded run.
//!
//! ```text
//! cargo run --release --bin replay -- FILE.mcap --namespace NS [--iox-prefix P] [--speed X]
//!     [--hold-s S] [--any-namespace] [--compare [--tail-s S]] [--json]
//! cargo run --release --bin replay -- FILE.mcap --svg OUT.svg
//! ```
//! Exit 0 after the last message (or SIGINT/SIGTERM), 1 on a runtime failure, 2 for bad flags
//! or a bad recording (not MCAP, truncated, foreign, another namespace, another message
//! layout): one line, and nothing is published.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use node_runtime::cli::{parse_namespace, parse_prefix};
use node_runtime::ranges::{path, real, tools as range};
use tools::record::file::open;
use tools::replay::{ReplayConfig, run};

/// Replay a recording into a namespace (obstacles and goals), or draw it with --svg.
#[derive(Debug, Parser)]
#[command(name = "replay", version)]
struct Args {
    /// The recording (MCAP, written by record, launch --record or soak --record).
    #[arg(value_parser = path(&range::FILE))]
    file: PathBuf,
    /// Publish into this namespace (the file's own, unless --any-namespace).
    #[arg(long, value_parser = parse_namespace, required_unless_present = "svg")]
    namespace: Option<String>,
    /// iceoryx2 prefix (domain); default: $REPLAN_IOX2_PREFIX or iceoryx2's own.
    #[arg(long, value_parser = parse_prefix)]
    iox_prefix: Option<String>,
    /// Time factor: 2 replays twice as fast.
    #[arg(long, default_value_t = 1.0, value_parser = real(&range::SPEED))]
    speed: f64,
    /// After the recording, keep publishing its last snapshot for this many seconds.
    #[arg(long, default_value_t = 0.0, value_parser = real(&range::HOLD_S))]
    hold_s: f64,
    /// Publish into --namespace even though the file was recorded in another one.
    #[arg(long)]
    any_namespace: bool,
    /// Subscribe to the new paths and compare them with the recorded ones, cycle by cycle.
    #[arg(long)]
    compare: bool,
    /// With --compare: wait this long after the last message for the last paths (s).
    #[arg(long, default_value_t = 1.0, value_parser = real(&range::TAIL_S))]
    tail_s: f64,
    /// Draw the recorded run into this SVG file instead of replaying it.
    #[arg(long, value_parser = path(&range::SVG), conflicts_with_all = ["namespace", "compare", "hold_s", "any_namespace"])]
    svg: Option<PathBuf>,
    /// Print one JSON object (stats, and with --compare the summary and cycles).
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    node_runtime::tool_main("replay", |args: Args| {
        let rec = open(&args.file)?;
        if let Some(svg) = &args.svg {
            let title = format!(
                "{} ({}, namespace {})",
                file_name(&args.file),
                rec.meta.source,
                rec.meta.namespace
            );
            println!("{}", tools::look::draw(&rec, svg, &title)?);
            return Ok(ExitCode::SUCCESS);
        }
        let cfg = ReplayConfig {
            namespace: args.namespace.clone().unwrap_or_default(),
            prefix: args.iox_prefix.clone(),
            speed: args.speed,
            hold_s: args.hold_s,
            any_namespace: args.any_namespace,
            compare_tail: args.compare.then(|| Duration::from_secs_f64(args.tail_s)),
        };
        // Every check before the first line of output: a bad recording prints one line.
        tools::replay::check_namespace(&rec, &cfg)?;
        tools::replay::schedule(&rec)?;
        let counts = rec.counts();
        eprintln!(
            "replay: {} holds namespace `{}` ({} snapshots, {} goals, {} paths, {} robot states); publishing into `{}`",
            args.file.display(),
            rec.meta.namespace,
            counts[0],
            counts[3],
            counts[2],
            counts[1],
            cfg.namespace
        );
        let (stats, comparison) = run(&rec, &cfg)?;
        if args.json {
            let mut v = serde_json::json!({ "stats": stats });
            if let Some(c) = &comparison {
                v["summary"] = serde_json::to_value(c.summary())?;
                v["cycles"] = serde_json::to_value(c.cycles())?;
            }
            println!("{v}");
        } else {
            if let Some(c) = &comparison {
                c.print(&mut std::io::stdout())?;
            }
            println!(
                "replay: published {} snapshots and {} goals in {:.1} s ({} held, {} invalid left out): {}",
                stats.snapshots,
                stats.goals,
                stats.elapsed_s,
                stats.held,
                stats.skipped_invalid,
                stats.ended
            );
        }
        Ok(ExitCode::SUCCESS)
    })
}

fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
