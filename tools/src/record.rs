//! `record`: subscribe to every topic of a namespace and write what arrives to an MCAP file.
//!
//! [`record`] runs the subscriber in the calling thread: it sleeps in an iceoryx2 WaitSet on
//! the four topics' listeners plus a 100 ms tick, copies every sample out at once (stamping
//! its arrival) and hands it to a writer thread, which encodes and compresses at nice +10, so
//! disk and zstd never hold up the subscriber, and both yield to the daemons. It ends on
//! SIGINT/SIGTERM, after the configured duration, or when the stop flag is set ([`Recorder`]
//! runs it in a thread for `launch --record` and `soak --record`). It is one more subscriber
//! of each service: the daemons do not wait for it (safe overflow drops what a slow
//! subscriber did not take; the recorder counts such gaps per topic).
//!
//! Publishers may come and go: the subscriber stays, a restarted publisher connects to it,
//! and the recorder cleans up dead nodes once a second and whenever iceoryx2 reports a dead
//! publisher. The file format: [`format`].

pub mod file;
pub mod format;
pub mod foxglove;
pub mod json;
mod recorder;
pub mod schema;
pub mod sink;
mod stats;
pub mod wire;

pub use recorder::Recorder;
pub use stats::{RecordStats, TopicStats};

#[cfg(test)]
mod schema_tests;
#[cfg(test)]
mod tests;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow};
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{Goal, ObstacleSnapshot, PlannedPath, RobotState, now_ns};
use node_runtime::BadInput;
use node_runtime::transport::{Inbox, iceoryx_config, open_node};

use format::Meta;
use sink::Sink;
use wire::Msg;

/// What to record, and where.
#[derive(Debug, Clone)]
pub struct RecordConfig {
    /// The namespace.
    pub namespace: String,
    /// The iceoryx2 prefix (domain); `None` = environment or default.
    pub prefix: Option<String>,
    /// The MCAP file to write.
    pub out: PathBuf,
    /// Stop after this long (`None`: until a signal or the stop flag).
    pub duration: Option<Duration>,
    /// Who records (`record`, `launch`, `soak`), for the metadata.
    pub source: String,
    /// The scenario file of the run, when known, for the metadata.
    pub scenario: Option<String>,
}

/// Records until a signal, the duration, or `stop`; calls `ready` once subscribed.
pub fn record(cfg: &RecordConfig, stop: &AtomicBool, ready: impl FnOnce()) -> Result<RecordStats> {
    let ns = cfg.namespace.as_str();
    let mut meta = Meta::now(ns, cfg.prefix.as_deref(), &cfg.source);
    meta.scenario = cfg.scenario.clone();
    let sink =
        Sink::create(&cfg.out, meta).map_err(|e| BadInput::new("--out", format!("{e:#}")))?;
    let config = iceoryx_config(cfg.prefix.as_deref()).context("iceoryx2 config")?;
    let node = open_node("recorder", &config).context("open the recorder node")?;
    let obstacles = Inbox::<ObstacleSnapshot>::open(&node, ns).context("open obstacles")?;
    let states = Inbox::<RobotState>::open(&node, ns).context("open robot_state")?;
    let paths = Inbox::<PlannedPath>::open(&node, ns).context("open path")?;
    let goals = Inbox::<Goal>::open(&node, ns).context("open goal")?;
    let (tx, rx) = mpsc::channel::<(u64, Msg)>();
    let writer = std::thread::Builder::new()
        .name("record-writer".into())
        .spawn(move || write_all(sink, rx))
        .context("start the writer thread")?;
    let waitset = WaitSetBuilder::new()
        .create::<ipc::Service>()
        .context("create waitset")?;
    let _guards = [
        waitset.attach_notification(obstacles.listener())?,
        waitset.attach_notification(states.listener())?,
        waitset.attach_notification(paths.listener())?,
        waitset.attach_notification(goals.listener())?,
    ];
    let tick = waitset.attach_interval(Duration::from_millis(100))?;
    ready();
    let started = Instant::now();
    let mut stats = [TopicStats::default(); 4];
    let mut last_cleanup = Instant::now();
    let mut ended = String::from("stopped");
    let result = loop {
        let result = waitset
            .wait_and_process(|id| {
                let mut push = |msg: Msg| {
                    stats[msg.kind() as usize].on(msg.header());
                    let _ = tx.send((now_ns(), msg));
                };
                obstacles.drain(|m| push(Msg::Obstacles(*m)));
                states.drain(|m| push(Msg::RobotState(*m)));
                paths.drain(|m| push(Msg::Path(*m)));
                goals.drain(|m| push(Msg::Goal(*m)));
                if id.has_event_from(&tick) {
                    let died = [
                        obstacles.take_publisher_died(),
                        states.take_publisher_died(),
                        paths.take_publisher_died(),
                        goals.take_publisher_died(),
                    ];
                    if died.contains(&true) || last_cleanup.elapsed() >= Duration::from_secs(1) {
                        node.try_cleanup_dead_nodes();
                        last_cleanup = Instant::now();
                    }
                    if stop.load(Ordering::Relaxed) {
                        return CallbackProgression::Stop;
                    }
                    if cfg.duration.is_some_and(|d| started.elapsed() >= d) {
                        ended = "duration elapsed".into();
                        return CallbackProgression::Stop;
                    }
                }
                CallbackProgression::Continue
            })
            .context("wait for messages")?;
        match result {
            // EINTR (a SIGSTOP/SIGCONT, or the signal a termination request follows): go on.
            WaitSetRunResult::Interrupt => {}
            other => break other,
        }
    };
    if let WaitSetRunResult::TerminationRequest = result {
        // iceoryx2 reports SIGINT and SIGTERM alike.
        ended = "SIGINT or SIGTERM".into();
    }
    drop(tx);
    let elapsed_s = started.elapsed().as_secs_f64();
    writer
        .join()
        .map_err(|_| anyhow!("the writer thread panicked"))??;
    let bytes = std::fs::metadata(&cfg.out).map_or(0, |m| m.len());
    Ok(RecordStats {
        out: cfg.out.clone(),
        topics: stats,
        bytes,
        elapsed_s,
        ended,
    })
}

fn write_all(
    mut sink: Sink<std::io::BufWriter<std::fs::File>>,
    rx: mpsc::Receiver<(u64, Msg)>,
) -> Result<()> {
    lower_priority();
    for (recv_ns, msg) in rx {
        sink.write(recv_ns, &msg)?;
    }
    sink.finish().map(drop)
}

/// Nice +10 for the calling thread (Linux: a thread's nice value is its own).
fn lower_priority() {
    // SAFETY: gettid and setpriority have no memory-safety preconditions.
    #[allow(unsafe_code)]
    unsafe {
        let tid = libc::gettid();
        libc::setpriority(libc::PRIO_PROCESS, tid as libc::id_t, 10);
    }
}
