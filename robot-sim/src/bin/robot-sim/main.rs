//! `robot-sim`: the differential-drive robot simulator daemon.
//!
//! ```text
//! robot-sim --scenario scenarios/paper-dynamic.toml --dt-ms 20 --robot-radius 0.2
//! ```
//! Exit codes: 0 on SIGINT/SIGTERM, 1 on a failure at run time, 2 on bad input (a flag or the
//! scenario file), each with one line. `RUST_LOG` filters the logs (default `info`).

mod args;
mod node;

fn main() -> std::process::ExitCode {
    node_runtime::daemon_main("robot-sim", node::run)
}
