//! `planner-daemon`: replans on every obstacle snapshot and publishes the path over iceoryx2.
//!
//! ```text
//! planner-daemon --scenario scenarios/paper-dynamic.toml [--budget-ms 50] [--variant paper]
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a start-up or runtime failure (one line), 2 on a bad
//! flag or value (clap's one-line error). `RUST_LOG` filters the logs (default `info`).

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use planner_daemon::daemon::{self, Args};
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return ipc_types::cli::flag_error("planner-daemon", &e),
    };
    tracing_subscriber::fmt()
        .with_env_filter(
            EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    match daemon::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("planner-daemon: error: {e:#}");
            let bad_flag = e.downcast_ref::<daemon::BadFlag>().is_some();
            ExitCode::from(if bad_flag { 2 } else { 1 })
        }
    }
}
