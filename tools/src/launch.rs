//! `launch`: start the three daemons, watch the robot drive to its goal, summarise.

use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Result;
use hdrhistogram::Histogram;
use serde::Serialize;

use crate::observer::{Ended, ObserverConfig, Record, ms, observe};
use crate::proc::describe;
use crate::record::{RecordConfig, RecordStats, Recorder};
use crate::system::{System, SystemConfig};

/// The scenario `launch` runs without arguments.
pub fn default_scenario() -> PathBuf {
    let local = PathBuf::from("scenarios/paper-dynamic.toml");
    if local.exists() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/paper-dynamic.toml")
}

/// What `launch` prints at the end (also as one JSON object with `--json`).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The robot reached its goal.
    pub reached: bool,
    /// Why the run ended.
    pub reason: String,
    /// Scenario name / namespace.
    pub namespace: String,
    /// Seconds from the robot's first state to REACHED.
    pub time_to_goal_s: Option<f64>,
    /// Ground-truth distance driven (m).
    pub driven_length_m: f64,
    /// Paths published.
    pub replans: usize,
    /// Paths the robot cannot follow (neither OK, STANDOFF nor EVADE), counted as the soak
    /// counts them.
    pub paths_not_ok: usize,
    /// Planning time per cycle, median (ms).
    pub planning_ms_p50: f64,
    /// Planning time per cycle, 99th percentile (ms).
    pub planning_ms_p99: f64,
    /// Obstacle snapshot published → path published, median (ms).
    pub latency_ms_p50: f64,
    /// Obstacle snapshot published → path published, 99th percentile (ms).
    pub latency_ms_p99: f64,
    /// Smallest ground-truth clearance of the robot disc to any obstacle (m).
    pub min_clearance_m: f64,
    /// Ground-truth collisions.
    pub collisions: u32,
    /// Times the robot stopped (stale or unsafe path).
    pub stops: u64,
    /// Obstacle snapshots observed.
    pub snapshots: usize,
    /// Exit of each daemon.
    pub exits: Vec<(String, String)>,
    /// What `--record` (or `--svg`) recorded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordStats>,
}

/// Planning-time and latency histograms (µs) over `paths`.
pub fn path_histograms(record: &Record) -> (Histogram<u64>, Histogram<u64>) {
    let mk = || Histogram::<u64>::new_with_bounds(1, 3_600_000_000, 3).expect("valid bounds");
    let (mut planning, mut latency) = (mk(), mk());
    for p in &record.paths {
        let _ = planning.record((p.msg.planning_ns / 1000).max(1));
        let _ = latency.record((p.latency_ns() / 1000).max(1));
    }
    (planning, latency)
}

/// Builds the summary from what was observed.
pub fn summarise(
    record: &Record,
    reason: String,
    namespace: &str,
    exits: Vec<(String, String)>,
) -> Summary {
    let (planning, latency) = path_histograms(record);
    let q = |h: &Histogram<u64>, p: f64| ms(h, p) * 1e3;
    let state = record.last_state;
    Summary {
        reached: record.reached(),
        reason,
        namespace: namespace.to_string(),
        time_to_goal_s: record.time_to_goal_s(),
        driven_length_m: state.map_or(0.0, |s| s.distance_m),
        replans: record.paths.len(),
        paths_not_ok: record
            .paths
            .iter()
            .filter(|p| !ipc_types::path_is_followable(p.msg.status))
            .count(),
        planning_ms_p50: q(&planning, 50.0),
        planning_ms_p99: q(&planning, 99.0),
        latency_ms_p50: q(&latency, 50.0),
        latency_ms_p99: q(&latency, 99.0),
        min_clearance_m: state.map_or(f64::NAN, |s| s.min_clearance_m),
        collisions: state.map_or(0, |s| s.collisions),
        stops: record.stop_events,
        snapshots: record.snapshots.len(),
        exits,
        recording: None,
    }
}

/// Runs the system until the goal is reached, `timeout` passes, a daemon dies or a signal
/// arrives, recording every topic into the MCAP file `record` if given (the recorder
/// subscribes before the daemons start). Returns the summary (reached decides the exit code).
pub fn run(
    cfg: &SystemConfig,
    timeout: Duration,
    live: bool,
    record: Option<&Path>,
) -> Result<Summary> {
    let recorder = match record {
        Some(out) => Some(Recorder::start(RecordConfig {
            namespace: cfg.namespace.clone(),
            prefix: cfg.prefix.clone(),
            out: out.to_path_buf(),
            duration: None,
            source: "launch".into(),
            scenario: Some(cfg.scenario.display().to_string()),
        })?),
        None => None,
    };
    let mut system = System::start(cfg)?;
    let started = Instant::now();
    let tty = live && std::io::stderr().is_terminal();
    let mut last_line = Instant::now();
    let mut reason = String::new();
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(100),
        publish_goals: false,
    };
    let (record, ended) = observe(&obs, |rec, _| {
        if let Some((name, status)) = system.exited() {
            reason = format!("{name} exited unexpectedly ({})", describe(status));
            return ControlFlow::Break(());
        }
        if rec.reached() {
            reason = "goal reached".into();
            return ControlFlow::Break(());
        }
        if started.elapsed() >= timeout {
            reason = format!("timeout after {:.0} s", timeout.as_secs_f64());
            return ControlFlow::Break(());
        }
        if live && last_line.elapsed() >= Duration::from_millis(if tty { 250 } else { 2000 }) {
            last_line = Instant::now();
            status_line(rec, started.elapsed(), tty);
        }
        ControlFlow::Continue(())
    })?;
    if tty {
        eprintln!();
    }
    match ended {
        Ended::Interrupted => reason = "interrupted (SIGINT)".into(),
        Ended::Terminated => reason = "terminated (SIGTERM)".into(),
        Ended::Done => {}
    }
    let recording = recorder.map(Recorder::stop).transpose()?;
    let exits = system
        .stop(Duration::from_secs(5))
        .into_iter()
        .map(|(n, s)| (n, describe(s)))
        .collect();
    let mut summary = summarise(&record, reason, &cfg.namespace, exits);
    summary.recording = recording;
    Ok(summary)
}

fn status_line(rec: &Record, elapsed: Duration, tty: bool) {
    let dist = rec
        .distance_to_goal()
        .map_or("-".to_string(), |d| format!("{d:.2} m"));
    let last = rec.paths.last().map_or("-".to_string(), |p| {
        format!("{:.1} ms", p.msg.planning_ns as f64 * 1e-6)
    });
    let line = format!(
        "t {:5.1} s | to goal {dist:>8} | replans {:4} | last plan {last:>8} | collisions {}",
        elapsed.as_secs_f64(),
        rec.paths.len(),
        rec.last_state.map_or(0, |s| s.collisions)
    );
    let mut err = std::io::stderr();
    if tty {
        let _ = write!(err, "\r{line}\x1b[K");
        let _ = err.flush();
    } else {
        let _ = writeln!(err, "{line}");
    }
}

/// The human summary.
pub fn print_human(s: &Summary) {
    let opt = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.2} s"));
    println!("{}: {}", s.namespace, s.reason);
    println!("  reached           {}", s.reached);
    println!("  time to goal      {}", opt(s.time_to_goal_s));
    println!("  driven length     {:.3} m", s.driven_length_m);
    println!(
        "  replans           {} ({} not OK)",
        s.replans, s.paths_not_ok
    );
    println!(
        "  planning time     p50 {:.2} ms, p99 {:.2} ms",
        s.planning_ms_p50, s.planning_ms_p99
    );
    println!(
        "  obstacle->path    p50 {:.2} ms, p99 {:.2} ms",
        s.latency_ms_p50, s.latency_ms_p99
    );
    println!("  min clearance     {:.3} m", s.min_clearance_m);
    println!("  collisions        {}", s.collisions);
    println!("  stops             {}", s.stops);
    let exits: Vec<String> = s.exits.iter().map(|(n, e)| format!("{n} {e}")).collect();
    println!("  daemons           {}", exits.join(", "));
    if let Some(r) = &s.recording {
        println!("  recorded          {}", r.line());
    }
}
