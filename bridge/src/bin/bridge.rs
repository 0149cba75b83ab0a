//! `bridge`: mirror chosen topics of a namespace between this host's iceoryx2 domain and
//! Zenoh (see the `bridge` crate).
//!
//! ```text
//! bridge --namespace NS [--iox-prefix P] (--listen tcp/HOST:PORT | --connect tcp/HOST:PORT)
//!     [--export obstacles,path] [--import robot_state,goal] [--restamp]
//! ```
//! Exit 0 on SIGINT/SIGTERM, 1 on an iceoryx2 or Zenoh failure, 2 for bad flags or a
//! `--listen` endpoint that cannot be bound (one line on stderr).

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let args = match bridge::Args::try_parse() {
        Ok(args) => args,
        Err(e) => return node_runtime::cli::flag_error("bridge", &e),
    };
    // Like every daemon's logging, with Zenoh's own INFO/WARN lines off by default.
    tracing_subscriber::fmt()
        .with_env_filter(
            EnvFilter::try_from_default_env().unwrap_or_else(|_| bridge::DEFAULT_LOG.into()),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    match bridge::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => node_runtime::exit::report("bridge", &e),
    }
}
