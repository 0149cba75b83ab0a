//! `planner-daemon`: replans on every obstacle snapshot and publishes the path over iceoryx2.
//!
//! ```text
//! planner-daemon --scenario scenarios/paper-dynamic.toml [--budget-ms 50] [--variant paper]
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a failure at run time, 2 on bad input (a flag or the
//! scenario file), each with one line. `RUST_LOG` filters the logs (default `info`).

mod args;
mod cadence;
mod node;

fn main() -> std::process::ExitCode {
    node_runtime::daemon_main("planner-daemon", node::run)
}
