//! `obstacle-feed`: publishes the obstacle snapshot of a scenario every period.
//!
//! ```text
//! obstacle-feed --scenario scenarios/paper-dynamic.toml --seed 3 --obstacles 5
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a start-up or runtime failure, 2 on a bad flag.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use ipc_types::cli::{flag_error, one_line};
use obstacle_feed::config::{Args, FlagError};
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return flag_error("obstacle-feed", &e),
    };
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    match obstacle_feed::node::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("obstacle-feed: error: {}", one_line(e.as_ref()));
            if e.is::<FlagError>() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
