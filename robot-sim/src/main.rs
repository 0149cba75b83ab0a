//! `robot-sim`: the differential-drive robot simulator daemon.
//!
//! ```text
//! robot-sim --scenario scenarios/paper-dynamic.toml --dt-ms 20 --robot-radius 0.2
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a start-up or runtime failure, 2 on a bad flag.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use robot_sim::config::{Args, FlagError};
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return flag_error(&e),
    };
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    match robot_sim::node::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("robot-sim: error: {}", one_line(&e));
            if e.is::<FlagError>() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// The error chain on one line (`{:#}`), skipping a cause already quoted by its parent.
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain().map(ToString::to_string) {
        if !line.contains(&cause) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&cause);
        }
    }
    line
}

/// A clap error as one line on stderr (`robot-sim: error: ...`, naming the flag and why), exit
/// code 2; `--help` and `--version` print as usual and exit 0.
fn flag_error(e: &clap::Error) -> ExitCode {
    if !e.use_stderr() {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    let text = e.to_string();
    let first = text.lines().next().unwrap_or("bad arguments");
    eprintln!("robot-sim: error: {}", first.trim_start_matches("error: "));
    ExitCode::from(2)
}
