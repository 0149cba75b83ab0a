//! `obstacle-feed`: publishes the obstacle snapshot of a scenario every period.
//!
//! ```text
//! obstacle-feed --scenario scenarios/paper-dynamic.toml --seed 3 --obstacles 5
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a failure at run time, 2 on bad input (a flag or the
//! scenario file), each with one line. `RUST_LOG` filters the logs (default `info`).

mod args;
mod node;

fn main() -> std::process::ExitCode {
    node_runtime::daemon_main("obstacle-feed", node::run)
}
