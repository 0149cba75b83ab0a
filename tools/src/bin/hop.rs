//! `hop`: one IPC hop (publish → receive) measured alone, over the daemons' transport, in a
//! fresh iceoryx2 domain, between this process and an echo process (this program again).
//!
//! ```text
//! cargo run --release --bin hop -- [--message state|obstacles|path] [--wait waitset|spin|both]
//!     [--rate-hz HZ] [--count N] [--warmup N] [--pin CPU_A,CPU_B] [--bridge] [--json]
//! ```
//! `--bridge` measures every wait mode twice: in one domain, and with the echo in a second
//! domain joined by two `bridge` processes over Zenoh on loopback (the added latency of a
//! bridged hop is the difference).
//! Prints ping_hop, pong_hop, round_trip and echo_turnaround (count, p50, p90, p99, p99.9,
//! max in µs) per wait mode. Exit 0 on success, 1 on a runtime failure (or lost pongs), 2
//! for bad flags.

use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use node_runtime::ranges::{int, real, tools as range};
use tools::hop::{self, HopConfig, MessageKind, WaitMode};

/// Measure one IPC hop (publish → receive) alone, over the daemons' transport.
#[derive(Debug, Parser)]
#[command(name = "hop", version)]
struct Args {
    /// Message type sent (state 136 B, obstacles 1568 B, path 2184 B, the largest).
    #[arg(long, value_enum, default_value_t = MessageKind::State)]
    message: MessageKind,
    /// How both processes wait: WaitSet sleep (the daemons' way), busy spin, or both in turn.
    #[arg(long, value_enum, default_value_t = Wait::Both)]
    wait: Wait,
    /// Pings per second.
    #[arg(long, default_value_t = 100.0, value_parser = real(&range::RATE_HZ))]
    rate_hz: f64,
    /// Measured pings per wait mode.
    #[arg(long, default_value_t = 5000, value_parser = int::<u64>(&range::COUNT))]
    count: u64,
    /// Unmeasured pings before them.
    #[arg(long, default_value_t = 100, value_parser = int::<u64>(&range::WARMUP))]
    warmup: u64,
    /// Pin the main process to CPU_A and the echo to CPU_B.
    #[arg(long, value_name = "CPU_A,CPU_B", value_parser = tools::proc::cpu_pair)]
    pin: Option<[usize; 2]>,
    /// A ping whose pong takes longer than this is counted lost (ms).
    #[arg(long, default_value_t = 1000, value_parser = int::<u64>(&range::TIMEOUT_MS))]
    timeout_ms: u64,
    /// Also measure each wait mode across two bridges (Zenoh over loopback TCP).
    #[arg(long)]
    bridge: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Internal: run as the echo in domain PREFIX, namespace NS.
    #[arg(long, hide = true, num_args = 2, value_names = ["PREFIX", "NS"])]
    echo: Option<Vec<String>>,
    /// Internal: the echo's CPU.
    #[arg(long, hide = true)]
    echo_cpu: Option<usize>,
}

/// `--wait` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Wait {
    Waitset,
    Spin,
    Both,
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => return node_runtime::cli::flag_error("hop", &e),
    };
    if let Some(echo) = &args.echo {
        let wait = match args.wait {
            Wait::Waitset => WaitMode::Waitset,
            Wait::Spin => WaitMode::Spin,
            Wait::Both => {
                eprintln!("hop: --echo needs --wait waitset or spin");
                return ExitCode::from(2);
            }
        };
        return match hop::echo(&echo[0], &echo[1], args.message, wait, args.echo_cpu) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("hop echo: error: {e}");
                ExitCode::from(1)
            }
        };
    }
    let exe = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("hop: error: cannot find this program to start the echo: {e}");
            return ExitCode::from(1);
        }
    };
    let cfg = HopConfig {
        message: args.message,
        modes: match args.wait {
            Wait::Waitset => vec![WaitMode::Waitset],
            Wait::Spin => vec![WaitMode::Spin],
            Wait::Both => vec![WaitMode::Waitset, WaitMode::Spin],
        },
        rate_hz: args.rate_hz,
        count: usize::try_from(args.count).unwrap_or(usize::MAX),
        warmup: usize::try_from(args.warmup).unwrap_or(usize::MAX),
        pin: args.pin,
        pong_timeout: Duration::from_millis(args.timeout_ms),
        exe,
        bridge: args.bridge,
    };
    let report = match hop::run(&cfg) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("hop: error: {e}");
            return ExitCode::from(1);
        }
    };
    if args.json {
        match serde_json::to_string(&report) {
            Ok(s) => println!("{s}"),
            Err(e) => {
                eprintln!("hop: error: {e}");
                return ExitCode::from(1);
            }
        }
    } else {
        print!("{}", hop::table(&report));
    }
    let lost: u64 = report.modes.iter().map(|m| m.lost).sum();
    if lost > 0 {
        eprintln!(
            "hop: error: {lost} pongs lost (timeout {} ms)",
            args.timeout_ms
        );
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}
