//! One IPC hop (publish → receive) measured alone, over exactly the transport the daemons
//! use (`Topic<T>` → `Inbox<T>` of `node_runtime::transport`), in a fresh iceoryx2 domain.
//!
//! The main process publishes a ping (a real message type, header stamped with `now_ns`,
//! `CLOCK_MONOTONIC`); an echo process (this program again, see [`echo`]) receives it, writes
//! its receive time into the pong and republishes at once on a second topic; the main
//! receives the pong. With `t0` ping stamp, `t1` echo receive, `t2` pong stamp, `t3` main
//! receive, one run records per ping:
//!
//! | figure | value | what it is |
//! |---|---|---|
//! | `ping_hop` | `t1 - t0` | one hop, main → echo |
//! | `pong_hop` | `t3 - t2` | one hop, echo → main |
//! | `round_trip` | `t3 - t0` | both hops and the echo's turnaround |
//! | `echo_turnaround` | `t2 - t1` | receive → republish inside the echo |
//!
//! Pings go out at a fixed rate (the processes idle between them, as the daemons do). Two
//! wait modes: [`WaitMode::Waitset`] sleeps in an iceoryx2 `WaitSet` on the topic's listener
//! and drains it on wake, as the daemons do (the hop includes the OS wake-up);
//! [`WaitMode::Spin`] busy-polls the same `Inbox::drain` without sleeping (iceoryx2's own
//! cost, plus the notify syscall of `Topic::send`; burns a CPU per process while it runs).
//!
//! With [`HopConfig::bridge`], every wait mode is measured twice: in one domain (`local`) and
//! with the echo in a second domain (`bridge`), joined by two `bridge` processes over Zenoh on
//! a loopback TCP port: the main side's bridge exports the pings and imports the pongs, the
//! echo side's the reverse, so each hop crosses both bridges (iceoryx2 → Zenoh → iceoryx2).
//! The difference of the two is what a bridged hop adds.

mod probe;
mod report;

use std::cell::Cell;
use std::io;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use hdrhistogram::Histogram;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{Header, ObstacleSnapshot, PlannedPath, RobotState, now_ns};
use node_runtime::transport::{
    Inbox, NodeOpenError, PrivateDomain, Svc, Topic, TopicOpenError, TopicSendError,
    iceoryx_config, open_node,
};

pub use probe::Probe;
pub use report::{Figure, HopReport, ModeReport, table};

use crate::proc::{Proc, describe, pin_to_cpu, unique_name};

/// The line the echo prints once its ports are open.
pub const ECHO_READY: &str = "hop echo ready";
/// How long the echo may take to start and open its ports.
const ECHO_START_TIMEOUT: Duration = Duration::from_secs(10);
/// How long the first exchange (connections being set up) may take.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(10);
/// How long the echo may take to exit on SIGTERM.
const ECHO_STOP_TIMEOUT: Duration = Duration::from_secs(3);
/// Spin polls between two checks for SIGINT/SIGTERM in the spinning echo.
const SPIN_SIGNAL_CHECK: u32 = 1024;

/// Which message type travels (`--message`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MessageKind {
    /// `RobotState` (the 100 Hz topic).
    State,
    /// `ObstacleSnapshot`, 64 obstacles.
    Obstacles,
    /// `PlannedPath`, 128 waypoints (the largest).
    Path,
}

impl MessageKind {
    /// The `--message` name.
    pub fn name(self) -> &'static str {
        match self {
            Self::State => RobotState::NAME,
            Self::Obstacles => ObstacleSnapshot::NAME,
            Self::Path => PlannedPath::NAME,
        }
    }

    /// Size of the message struct (bytes).
    pub fn bytes(self) -> usize {
        match self {
            Self::State => size_of::<RobotState>(),
            Self::Obstacles => size_of::<ObstacleSnapshot>(),
            Self::Path => size_of::<PlannedPath>(),
        }
    }
}

/// How both processes wait for the next message (`--wait`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WaitMode {
    /// Sleep in a `WaitSet` on the listener, drain on wake (the daemons' way).
    Waitset,
    /// Busy-poll `Inbox::drain` without sleeping.
    Spin,
}

impl WaitMode {
    /// The `--wait` name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Waitset => "waitset",
            Self::Spin => "spin",
        }
    }
}

/// One hop run.
#[derive(Debug, Clone)]
pub struct HopConfig {
    /// The message type.
    pub message: MessageKind,
    /// The wait modes to run, one after the other, each in its own domain with its own echo.
    pub modes: Vec<WaitMode>,
    /// Pings per second (> 0).
    pub rate_hz: f64,
    /// Measured pings per mode.
    pub count: usize,
    /// Unmeasured pings before them.
    pub warmup: usize,
    /// CPUs for the main and the echo process.
    pub pin: Option<[usize; 2]>,
    /// How long to wait for one pong before counting the ping lost.
    pub pong_timeout: Duration,
    /// This program, to start as the echo (`--echo PREFIX NS`).
    pub exe: PathBuf,
    /// Also measure each mode across two bridges (the `bridge` binary beside this one).
    pub bridge: bool,
}

/// Why a hop run failed.
#[derive(Debug, thiserror::Error)]
pub enum HopError {
    /// No iceoryx2 node.
    #[error(transparent)]
    Node(#[from] NodeOpenError),
    /// A topic could not be opened.
    #[error(transparent)]
    Topic(#[from] TopicOpenError),
    /// A ping or pong could not be sent.
    #[error(transparent)]
    Send(#[from] TopicSendError),
    /// The WaitSet could not be created, attached or run.
    #[error("WaitSet: {0}")]
    WaitSet(String),
    /// The CPU affinity could not be set.
    #[error("cannot pin to CPU {cpu}: {source}")]
    Pin {
        /// The CPU.
        cpu: usize,
        /// The OS's reason.
        source: io::Error,
    },
    /// The echo process could not be started.
    #[error("cannot start the echo process: {0}")]
    Spawn(io::Error),
    /// The echo did not report ready in time, or exited.
    #[error("the echo process did not get ready ({status}); it printed: {output}")]
    EchoNotReady {
        /// How it exited, or "running".
        status: String,
        /// What it printed.
        output: String,
    },
    /// No pong came back to the first pings.
    #[error("no pong within {0:?} of the first ping")]
    NoPong(Duration),
    /// SIGINT or SIGTERM.
    #[error("interrupted")]
    Interrupted,
}

/// Runs every mode of `cfg` and reports the figures.
pub fn run(cfg: &HopConfig) -> Result<HopReport, HopError> {
    if let Some([cpu, _]) = cfg.pin {
        pin_to_cpu(cpu).map_err(|source| HopError::Pin { cpu, source })?;
    }
    let mut modes = Vec::with_capacity(cfg.modes.len() * 2);
    let links: &[bool] = if cfg.bridge { &[false, true] } else { &[false] };
    for &wait in &cfg.modes {
        for &bridged in links {
            modes.push(match cfg.message {
                MessageKind::State => measure::<RobotState>(cfg, wait, bridged)?,
                MessageKind::Obstacles => measure::<ObstacleSnapshot>(cfg, wait, bridged)?,
                MessageKind::Path => measure::<PlannedPath>(cfg, wait, bridged)?,
            });
        }
    }
    Ok(HopReport {
        message: cfg.message.name(),
        bytes: cfg.message.bytes(),
        rate_hz: cfg.rate_hz,
        count: cfg.count,
        warmup: cfg.warmup,
        pin: cfg.pin,
        modes,
    })
}

/// The echo side (`--echo PREFIX NS`): pins itself to `cpu`, opens the ping inbox and the
/// pong topic in domain `prefix`, prints [`ECHO_READY`] and answers every ping until
/// SIGINT/SIGTERM (returns `Ok`).
pub fn echo(
    prefix: &str,
    namespace: &str,
    message: MessageKind,
    wait: WaitMode,
    cpu: Option<usize>,
) -> Result<(), HopError> {
    if let Some(cpu) = cpu {
        pin_to_cpu(cpu).map_err(|source| HopError::Pin { cpu, source })?;
    }
    match message {
        MessageKind::State => echo_loop::<RobotState>(prefix, namespace, wait),
        MessageKind::Obstacles => echo_loop::<ObstacleSnapshot>(prefix, namespace, wait),
        MessageKind::Path => echo_loop::<PlannedPath>(prefix, namespace, wait),
    }
}

fn ping_namespace(ns: &str) -> String {
    format!("{ns}_ping")
}

fn pong_namespace(ns: &str) -> String {
    format!("{ns}_pong")
}

fn waitset_error(what: &str, e: impl core::fmt::Debug) -> HopError {
    HopError::WaitSet(format!("{what}: {e:?}"))
}

/// The four time stamps of one exchange (ns).
#[derive(Clone, Copy)]
struct Times {
    t0: u64,
    t1: u64,
    t2: u64,
    t3: u64,
}

/// The main side of one exchange loop.
struct Pinger<'a, T: Probe> {
    pings: Topic<T>,
    pongs: &'a Inbox<T>,
    waitset: &'a WaitSet<Svc>,
    wait: WaitMode,
    msg: T,
}

impl<T: Probe> Pinger<'_, T> {
    /// Sends one ping and waits up to `timeout` for its pong.
    fn exchange(&mut self, timeout: Duration) -> Result<Option<Times>, HopError> {
        let header = self.pings.next_header();
        self.msg.set_header(header);
        self.pings.send(&self.msg)?;
        let deadline = Instant::now() + timeout;
        let got = Cell::new(None);
        let mut take = |m: &T| {
            let t3 = now_ns();
            if m.header().seq == header.seq {
                got.set(Some(Times {
                    t0: header.stamp_ns,
                    t1: m.echo_rx_ns(),
                    t2: m.header().stamp_ns,
                    t3,
                }));
            }
        };
        let pongs = self.pongs;
        loop {
            match self.wait {
                WaitMode::Spin => {
                    pongs.drain(&mut take);
                }
                WaitMode::Waitset => {
                    let left = deadline.saturating_duration_since(Instant::now());
                    let result = self
                        .waitset
                        .wait_and_process_once_with_timeout(
                            |_| {
                                pongs.drain(&mut take);
                                CallbackProgression::Continue
                            },
                            left,
                        )
                        .map_err(|e| waitset_error("wait for the pong", e))?;
                    if result == WaitSetRunResult::TerminationRequest {
                        return Err(HopError::Interrupted);
                    }
                }
            }
            if got.get().is_some() || Instant::now() >= deadline {
                return Ok(got.get());
            }
            core::hint::spin_loop();
        }
    }
}

fn histogram() -> Histogram<u64> {
    Histogram::new_with_bounds(1, 60_000_000_000, 3).expect("valid bounds")
}

/// The two bridges of a bridged run: the main side's (domain `main`, listening on a free
/// loopback port, exporting the pings) and the echo side's (domain `echo`, exporting the
/// pongs); each waited for until "ready".
fn start_bridges<T: Probe>(main: &str, echo: &str, ns: &str) -> Result<[Proc; 2], HopError> {
    let port = crate::proc::free_port().map_err(HopError::Spawn)?;
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let ping = format!("{}/{}", ping_namespace(ns), T::TOPIC);
    let pong = format!("{}/{}", pong_namespace(ns), T::TOPIC);
    let side = |name: &str, prefix: &str, link: &str, export: &str, import: &str| {
        let mut cmd = Command::new(crate::proc::bin("bridge"));
        cmd.args(["--namespace", ns, "--iox-prefix", prefix])
            .args([link, &endpoint, "--export", export, "--import", import]);
        let p = Proc::spawn(name, cmd, false).map_err(HopError::Spawn)?;
        if !p.wait_for_line("ready", ECHO_START_TIMEOUT) {
            return Err(HopError::EchoNotReady {
                status: format!("{name} not ready"),
                output: p.output().join(" | "),
            });
        }
        Ok(p)
    };
    let a = side("bridge-main", main, "--listen", &ping, &pong)?;
    let b = side("bridge-echo", echo, "--connect", &pong, &ping)?;
    Ok([a, b])
}

/// One mode: a fresh domain and namespace (bridged: a second domain for the echo, and the two
/// bridges), an echo process, handshake, warm-up, measurement.
fn measure<T: Probe>(
    cfg: &HopConfig,
    wait: WaitMode,
    bridged: bool,
) -> Result<ModeReport, HopError> {
    // Declared first so they are dropped last, after the nodes, the bridges and the echo.
    let domain = PrivateDomain::new("hop")?;
    let echo_domain = PrivateDomain::new("hop_echo")?;
    let ns = unique_name("hop");
    let echo_prefix = if bridged {
        echo_domain.prefix()
    } else {
        domain.prefix()
    };
    let _bridges = if bridged {
        Some(start_bridges::<T>(domain.prefix(), echo_prefix, &ns)?)
    } else {
        None
    };
    let node = open_node("hop", domain.config())?;
    let pongs = Inbox::<T>::open(&node, &pong_namespace(&ns))?;
    let waitset = WaitSetBuilder::new()
        .create::<Svc>()
        .map_err(|e| waitset_error("create", e))?;
    let _guard = waitset
        .attach_notification(pongs.listener())
        .map_err(|e| waitset_error("attach the pong listener", e))?;
    let mut pinger = Pinger {
        pings: Topic::<T>::open(&node, &ping_namespace(&ns))?,
        pongs: &pongs,
        waitset: &waitset,
        wait,
        msg: T::template(),
    };

    let mut cmd = Command::new(&cfg.exe);
    cmd.args(["--echo", echo_prefix, &ns]).args([
        "--message",
        cfg.message.name(),
        "--wait",
        wait.name(),
    ]);
    if let Some([_, cpu]) = cfg.pin {
        cmd.args(["--echo-cpu", &cpu.to_string()]);
    }
    let mut echo = Proc::spawn("echo", cmd, false).map_err(HopError::Spawn)?;
    if !echo.wait_for_line(ECHO_READY, ECHO_START_TIMEOUT) {
        let status = echo.try_status().map_or("running".into(), describe);
        return Err(HopError::EchoNotReady {
            status,
            output: echo.output().join(" | "),
        });
    }

    // Handshake: ping until a pong comes back (the connections are set up on first send).
    let started = Instant::now();
    while pinger.exchange(Duration::from_millis(50))?.is_none() {
        if started.elapsed() > HANDSHAKE_TIMEOUT || echo.try_status().is_some() {
            return Err(HopError::NoPong(HANDSHAKE_TIMEOUT));
        }
    }

    let period = Duration::from_secs_f64(1.0 / cfg.rate_hz);
    let (mut ping, mut pong, mut trip, mut turn) =
        (histogram(), histogram(), histogram(), histogram());
    let mut lost = 0;
    let mut next = Instant::now() + period;
    for i in 0..cfg.warmup + cfg.count {
        let sleep = next.saturating_duration_since(Instant::now());
        // Node::wait sleeps and reports SIGINT/SIGTERM; an EINTR (stop/continue) is
        // followed by a zero wait, which reports a real termination request.
        if node.wait(sleep).is_err() && node.wait(Duration::ZERO).is_err() {
            return Err(HopError::Interrupted);
        }
        next += period;
        let Some(t) = pinger.exchange(cfg.pong_timeout)? else {
            lost += u64::from(i >= cfg.warmup);
            if echo.try_status().is_some() {
                break;
            }
            continue;
        };
        if i >= cfg.warmup {
            ping.saturating_record(t.t1.saturating_sub(t.t0));
            pong.saturating_record(t.t3.saturating_sub(t.t2));
            trip.saturating_record(t.t3.saturating_sub(t.t0));
            turn.saturating_record(t.t2.saturating_sub(t.t1));
        }
    }
    if let Some(status) = echo.try_status() {
        return Err(HopError::EchoNotReady {
            status: describe(status),
            output: echo.output().join(" | "),
        });
    }
    echo.terminate(ECHO_STOP_TIMEOUT);
    Ok(ModeReport {
        wait: wait.name(),
        link: if bridged { "bridge" } else { "local" },
        lost,
        figures: vec![
            Figure::from_ns("ping_hop", &ping),
            Figure::from_ns("pong_hop", &pong),
            Figure::from_ns("round_trip", &trip),
            Figure::from_ns("echo_turnaround", &turn),
        ],
    })
}

/// The echo's state: the pong template and its topic.
struct Echoer<T: Probe> {
    pongs: Topic<T>,
    pong: T,
    error: Option<TopicSendError>,
}

impl<T: Probe> Echoer<T> {
    /// Answers one ping: receive time into the pong, the ping's seq and a fresh stamp into
    /// its header, send.
    fn reply(&mut self, ping: &T) {
        self.pong.set_echo_rx_ns(now_ns());
        self.pong.set_header(Header::now(ping.header().seq));
        if let Err(e) = self.pongs.send(&self.pong) {
            self.error = Some(e);
        }
    }
}

fn echo_loop<T: Probe>(prefix: &str, namespace: &str, wait: WaitMode) -> Result<(), HopError> {
    let config = iceoryx_config(Some(prefix))?;
    let node = open_node("hop-echo", &config)?;
    let pings = Inbox::<T>::open(&node, &ping_namespace(namespace))?;
    let mut echoer = Echoer {
        pongs: Topic::<T>::open(&node, &pong_namespace(namespace))?,
        pong: T::template(),
        error: None,
    };
    println!("{ECHO_READY}");
    match wait {
        WaitMode::Waitset => {
            let waitset = WaitSetBuilder::new()
                .create::<Svc>()
                .map_err(|e| waitset_error("create", e))?;
            let _guard = waitset
                .attach_notification(pings.listener())
                .map_err(|e| waitset_error("attach the ping listener", e))?;
            loop {
                let result = waitset
                    .wait_and_process(|_| {
                        pings.drain(|m| echoer.reply(m));
                        if echoer.error.is_some() {
                            CallbackProgression::Stop
                        } else {
                            CallbackProgression::Continue
                        }
                    })
                    .map_err(|e| waitset_error("wait for pings", e))?;
                if let Some(e) = echoer.error.take() {
                    return Err(HopError::Send(e));
                }
                match result {
                    // EINTR of a stop/continue: wait again (a real signal is reported next).
                    WaitSetRunResult::Interrupt => {}
                    _ => return Ok(()),
                }
            }
        }
        WaitMode::Spin => {
            let mut polls = 0u32;
            loop {
                pings.drain(|m| echoer.reply(m));
                if let Some(e) = echoer.error.take() {
                    return Err(HopError::Send(e));
                }
                polls = polls.wrapping_add(1);
                if polls.is_multiple_of(SPIN_SIGNAL_CHECK) && node.wait(Duration::ZERO).is_err() {
                    return Ok(());
                }
                core::hint::spin_loop();
            }
        }
    }
}
