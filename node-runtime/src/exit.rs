//! The exit-code convention of every binary of the workspace, and the `main` of a daemon.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success; a daemon stopped by SIGINT or SIGTERM |
//! | 1 | a failure at run time (iceoryx2, I/O, a goal not reached by `launch`, a broken soak threshold) |
//! | 2 | bad input: a flag (clap's own checks or a [`BadInput`]), a scenario or configuration file ([`ipc_types::ScenarioError`]) |
//!
//! Errors are printed as one line on stderr: `PROGRAM: error: what: why`.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use tracing_subscriber::EnvFilter;

use crate::cli::{flag_error, one_line};

/// Exit code of a failure at run time.
pub const EXIT_FAILURE: u8 = 1;
/// Exit code of bad input (flags, files).
pub const EXIT_BAD_INPUT: u8 = 2;

/// Start-up input that parses but is wrong (a flag value that does not fit the scenario, a
/// start inside an obstacle, ...): exit code 2.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what}: {reason}")]
pub struct BadInput {
    /// The flag (`--start`), file or key that is wrong.
    pub what: String,
    /// Why, with the value.
    pub reason: String,
}

impl BadInput {
    /// `what` is wrong because `reason`.
    pub fn new(what: impl Into<String>, reason: impl std::fmt::Display) -> Self {
        Self {
            what: what.into(),
            reason: reason.to_string(),
        }
    }
}

/// The exit code for `e`: 2 when bad input is anywhere in its chain, else 1.
pub fn exit_code(e: &anyhow::Error) -> ExitCode {
    let bad = e
        .chain()
        .any(|c| c.is::<BadInput>() || c.is::<ipc_types::ScenarioError>());
    ExitCode::from(if bad { EXIT_BAD_INPUT } else { EXIT_FAILURE })
}

/// Prints `e` as one line for `program` and returns its exit code.
pub fn report(program: &str, e: &anyhow::Error) -> ExitCode {
    eprintln!("{program}: error: {}", one_line(e.as_ref()));
    exit_code(e)
}

/// Logs to stderr with `tracing`, filtered by `RUST_LOG` (default `info`).
pub fn init_logging() {
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
}

/// The `main` of a daemon: parses `A` (a bad flag: one line, exit 2), sets up logging, runs
/// `run` and maps its result to the exit convention (`Ok`: 0, e.g. after SIGINT/SIGTERM).
pub fn daemon_main<A: Parser>(
    program: &str,
    run: impl FnOnce(A) -> anyhow::Result<()>,
) -> ExitCode {
    let args = match A::try_parse() {
        Ok(args) => args,
        Err(e) => return flag_error(program, &e),
    };
    init_logging();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report(program, &e),
    }
}

/// The `main` of a tool: like [`daemon_main`] without logging; `run` returns the exit code
/// of a run that went through (e.g. 1 when `launch` did not reach the goal).
pub fn tool_main<A: Parser>(
    program: &str,
    run: impl FnOnce(A) -> anyhow::Result<ExitCode>,
) -> ExitCode {
    let args = match A::try_parse() {
        Ok(args) => args,
        Err(e) => return flag_error(program, &e),
    };
    match run(args) {
        Ok(code) => code,
        Err(e) => report(program, &e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_anywhere_in_the_chain_exits_2_else_1() {
        let bad = anyhow::Error::new(BadInput::new("--start", "inside obstacle 0"))
            .context("load the scenario");
        assert_eq!(exit_code(&bad), ExitCode::from(EXIT_BAD_INPUT));
        let failure = anyhow::anyhow!("iceoryx2 failed");
        assert_eq!(exit_code(&failure), ExitCode::from(EXIT_FAILURE));
    }

    #[test]
    fn a_scenario_error_is_bad_input() {
        let e = ipc_types::scenario::Scenario::parse("name = 1", "x.toml").unwrap_err();
        assert_eq!(
            exit_code(&anyhow::Error::new(e)),
            ExitCode::from(EXIT_BAD_INPUT)
        );
    }
}
