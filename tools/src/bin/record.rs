//! `record`: subscribe to every topic of a namespace and write it to an MCAP file.
//!
//! ```text
//! cargo run --release --bin record -- --namespace NS [--iox-prefix P] --out FILE.mcap [--duration-s S] [--json]
//! ```
//! Records until SIGINT/SIGTERM or `--duration-s`, then completes the file and prints what it
//! recorded per topic (messages, sequence gaps, publisher restarts). Exit 0 when the file was
//! written, 1 on a runtime failure, 2 for bad flags (or an `--out` that cannot be created).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use clap::Parser;
use node_runtime::cli::{parse_namespace, parse_prefix};
use node_runtime::ranges::{path, real, tools as range};
use tools::record::{RecordConfig, record};

/// Record every topic of a namespace (obstacles, robot_state, path, goal) to MCAP.
#[derive(Debug, Parser)]
#[command(name = "record", version)]
struct Args {
    /// Service namespace to record.
    #[arg(long, value_parser = parse_namespace)]
    namespace: String,
    /// iceoryx2 prefix (domain); default: $REPLAN_IOX2_PREFIX or iceoryx2's own.
    #[arg(long, value_parser = parse_prefix)]
    iox_prefix: Option<String>,
    /// The MCAP file to write (created or truncated).
    #[arg(long, value_parser = path(&range::RECORD_OUT))]
    out: PathBuf,
    /// Stop after this many seconds (default: until SIGINT/SIGTERM).
    #[arg(long, value_parser = real(&range::RECORD_DURATION_S))]
    duration_s: Option<f64>,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    node_runtime::tool_main("record", |args: Args| {
        let cfg = RecordConfig {
            namespace: args.namespace.clone(),
            prefix: args.iox_prefix.clone(),
            out: args.out.clone(),
            duration: args.duration_s.map(Duration::from_secs_f64),
            source: "record".into(),
            scenario: None,
        };
        let never = AtomicBool::new(false);
        let stats = record(&cfg, &never, || {
            eprintln!(
                "record: ready, recording namespace `{}` to {}",
                cfg.namespace,
                cfg.out.display()
            );
        })?;
        if args.json {
            println!("{}", serde_json::to_string(&stats)?);
        } else {
            println!("{}", stats.line());
        }
        Ok(ExitCode::SUCCESS)
    })
}
