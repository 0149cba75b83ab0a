//! `soak`: run the three real daemons for a long time under obstacle churn and measure
//! replanning latency, deadline overruns, IPC hops and each daemon's CPU and memory.
//!
//! [`run`] starts the system (own namespace and iceoryx2 domain by default), observes every
//! topic with [`crate::observer::observe`], keeps the robot shuttling between its two ends
//! ([`trips`]) so planning never stops, feeds the observed messages into [`figures`] a tick
//! at a time (nothing grows with the soak's length), samples `/proc` every few seconds
//! ([`procfs`]) and counts the domain's iceoryx2 files at the start and the end ([`shm`]).
//! It ends after the duration, on SIGINT/SIGTERM, or when a daemon dies, and returns a
//! [`Report`]; [`write_outputs`] writes `soak.json` and `latency.svg`.

pub mod figures;
pub mod procfs;
pub mod report;
pub mod shm;
pub mod trips;

use std::io::Write;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use ipc_types::now_ns;

use crate::observer::{Ended, ObserverConfig, Record, observe};
use crate::proc::describe;
use crate::record::{RecordConfig, Recorder};
use crate::system::{System, SystemConfig};
use figures::Figures;
use procfs::{Usage, clock_ticks_per_s};
use report::{
    ContactReport, Counts, DaemonReport, Dist, Hops, LatencySeries, RunInfo, ShmReport,
    by_status_names,
};
pub use report::{Report, Thresholds};
use shm::Census;
use trips::{Action, GoalRadii, Trips};

/// Messages are put in publish order after this hold-back (ns), so a late one still fits.
const HOLD_BACK_NS: u64 = 1_000_000_000;
/// The observer's tick.
const TICK: Duration = Duration::from_millis(100);

/// How to soak.
#[derive(Debug, Clone)]
pub struct SoakConfig {
    /// The daemons (scenario, namespace, prefix, seed, budget, per-daemon flags, pinning).
    pub system: SystemConfig,
    /// How long to observe once every daemon is ready.
    pub duration: Duration,
    /// The obstacle period in effect (ms; for the report and the expected planner CPU).
    pub period_ms: f64,
    /// Obstacles in the field (for the report).
    pub obstacles: usize,
    /// Largest obstacle step override (m; for the report).
    pub max_step: Option<f64>,
    /// Limits that decide the verdict.
    pub thresholds: Thresholds,
    /// Time between live lines (`None`: quiet).
    pub live_every: Option<Duration>,
    /// Time between `/proc` samples.
    pub sample_every: Duration,
    /// A trip taking longer than this is abandoned (the robot is sent back).
    pub trip_timeout: Duration,
    /// The radii an abandoned trip's goal is explained with (robot-sim's robot radius, the
    /// planner's clearance).
    pub goal_radii: GoalRadii,
    /// The prefix is the soak's own: remove its leftover files after the run.
    pub own_prefix: bool,
    /// The roots of the iceoryx2 file census.
    pub shm_roots: Vec<PathBuf>,
    /// Record every topic into this MCAP file (a recorder thread in this process).
    pub record: Option<PathBuf>,
}

impl SoakConfig {
    /// Defaults around `system`, for `duration`.
    pub fn new(system: SystemConfig, duration: Duration) -> Self {
        Self {
            system,
            duration,
            period_ms: 200.0,
            obstacles: 0,
            max_step: None,
            thresholds: Thresholds::default(),
            live_every: Some(Duration::from_secs(5)),
            sample_every: Duration::from_secs(2),
            trip_timeout: Duration::from_secs(120),
            goal_radii: GoalRadii {
                robot: robot_sim::SimParams::default().robot_radius,
                // The soak starts the planner without `--clearance`: its default.
                clearance: planner_daemon::flags::ROBOT_CLEARANCE,
            },
            own_prefix: false,
            shm_roots: shm::default_roots(),
            record: None,
        }
    }

    /// Seconds before the RSS baseline is taken: a fifth of the soak, at most 10 s.
    pub fn warmup_s(&self) -> f64 {
        (self.duration.as_secs_f64() / 5.0).min(10.0)
    }
}

/// The state of a soak between ticks.
struct Soak {
    started: Instant,
    figures: Figures,
    trips: Trips,
    /// The newest snapshot's discs, for [`Trips::watch`] (reused every tick).
    discs: Vec<ipc_types::Disc>,
    pids: Vec<u32>,
    usage: Vec<Usage>,
    observer: Usage,
    ticks_per_s: f64,
    last_sample: Option<Instant>,
    last_live: Instant,
    cpus_allowed: Vec<String>,
    prefix: String,
    shm_roots: Vec<PathBuf>,
    warmup_s: f64,
    census_ready: Option<Census>,
    census_start: Option<Census>,
    census_end: Option<Census>,
    crash: Option<(usize, String)>,
}

impl Soak {
    /// Samples `/proc` and takes the file census: the first after the warm-up is the
    /// baseline, the newest the end census (the same processes are alive for both).
    fn sample(&mut self) {
        let t = self.started.elapsed().as_secs_f64();
        let census = Census::take(&self.prefix, &self.shm_roots);
        if self.census_ready.is_none() {
            self.census_ready = Some(census.clone());
        }
        if self.census_start.is_some() {
            self.census_end = Some(census);
        } else if t >= self.warmup_s {
            self.census_start = Some(census);
        }
        for (u, &pid) in self.usage.iter_mut().zip(&self.pids) {
            if let Some(s) = procfs::read(pid, t, self.ticks_per_s) {
                u.push(s);
            }
        }
        if let Some(s) = procfs::read(std::process::id(), t, self.ticks_per_s) {
            self.observer.push(s);
        }
        self.last_sample = Some(Instant::now());
    }

    fn take_messages(&mut self, rec: &mut Record, cutoff_ns: u64) {
        let snapshots = std::mem::take(&mut rec.snapshots);
        let paths = std::mem::take(&mut rec.paths);
        self.figures.ingest(&snapshots, &paths);
        self.figures.process_until(cutoff_ns);
    }

    fn live_line(&self, rec: &Record) {
        let f = &self.figures;
        let q = |p: f64| {
            if f.latency_us.is_empty() {
                f64::NAN
            } else {
                f.latency_us.value_at_quantile(p) as f64 * 1e-3
            }
        };
        let planner = self.usage.get(1).and_then(|u| u.figures(0.0));
        let line = format!(
            "t {:6.0} s | paths {:6} | latency p50 {:6.2} p99 {:6.2} max {:6.2} ms | overruns {:4} | planned {:5.1} % | planner {:5.1} % cpu {:6} kB | trips {:3} | stops {:3} | collisions {}",
            self.started.elapsed().as_secs_f64(),
            f.paths,
            q(0.5),
            q(0.99),
            f.latency_us.max() as f64 * 1e-3,
            f.overruns,
            f.planned_pct(),
            planner.as_ref().map_or(f64::NAN, |u| u.cpu_pct),
            planner.as_ref().map_or(0, |u| u.rss_end_kb),
            self.trips.stats().reached,
            rec.stop_events,
            rec.last_state.map_or(0, |s| s.collisions),
        );
        let mut err = std::io::stderr();
        let _ = writeln!(err, "{line}");
    }
}

/// `path` relative to the working directory when it is under it (reports that are committed
/// carry no machine paths), else as it is.
fn shown(path: &Path) -> String {
    std::env::current_dir()
        .ok()
        .and_then(|cwd| path.strip_prefix(cwd).ok())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Runs the soak and returns what it measured (start-up failures are errors; a crash
/// during the soak is a [`Report`] with a failure).
pub fn run(cfg: &SoakConfig) -> Result<Report> {
    let loadavg_start = loadavg_1m();
    let recorder = match &cfg.record {
        Some(out) => Some(Recorder::start(RecordConfig {
            namespace: cfg.system.namespace.clone(),
            prefix: cfg.system.prefix.clone(),
            out: out.clone(),
            duration: None,
            source: "soak".into(),
            scenario: Some(shown(&cfg.system.scenario)),
        })?),
        None => None,
    };
    let mut system = System::start(&cfg.system).context("start the daemons")?;
    let origin_ns = now_ns();
    let bin_ns = (cfg.duration.as_nanos() as u64 / 600).max(1_000_000_000);
    let mut soak = Soak {
        started: Instant::now(),
        figures: Figures::new(origin_ns, bin_ns),
        trips: Trips::new(cfg.trip_timeout.as_nanos() as u64, cfg.goal_radii),
        discs: Vec::new(),
        pids: system.procs.iter().map(crate::proc::Proc::pid).collect(),
        usage: vec![Usage::default(); system.procs.len()],
        observer: Usage::default(),
        ticks_per_s: clock_ticks_per_s(),
        last_sample: None,
        last_live: Instant::now(),
        cpus_allowed: system
            .procs
            .iter()
            .map(|p| procfs::status_field(p.pid(), "Cpus_allowed_list").unwrap_or_default())
            .collect(),
        prefix: cfg.system.prefix.clone().unwrap_or_default(),
        shm_roots: cfg.shm_roots.clone(),
        warmup_s: cfg.warmup_s(),
        census_ready: None,
        census_start: None,
        census_end: None,
        crash: None,
    };
    let prefix = soak.prefix.clone();
    let obs = ObserverConfig {
        namespace: cfg.system.namespace.clone(),
        prefix: cfg.system.prefix.clone(),
        tick: TICK,
        publish_goals: true,
    };
    let (mut record, ended) = observe(&obs, |rec, control| {
        let now = now_ns();
        if soak.last_sample.is_none() {
            soak.sample();
        }
        if let Some((name, status)) = system.exited() {
            let i = (system.procs.iter())
                .position(|p| p.name() == name)
                .unwrap_or(0);
            soak.crash = Some((
                i,
                format!("{name} exited during the soak ({})", describe(status)),
            ));
            return ControlFlow::Break(());
        }
        soak.take_messages(rec, now.saturating_sub(HOLD_BACK_NS));
        if let Some(snap) = &rec.last_snapshot {
            soak.discs.clear();
            soak.discs.extend(snap.moving().map(|m| m.disc));
            soak.trips.watch(&soak.discs, now);
        }
        if let Action::Send(goal) = soak.trips.tick(rec.last_state.as_ref(), now)
            && let Ok(seq) = control.send_goal(goal)
        {
            soak.trips.sent(goal, seq, now);
        }
        if soak
            .last_sample
            .is_none_or(|t| t.elapsed() >= cfg.sample_every)
        {
            soak.sample();
        }
        if let Some(every) = cfg.live_every
            && soak.last_live.elapsed() >= every
        {
            soak.last_live = Instant::now();
            soak.live_line(rec);
        }
        if soak.started.elapsed() >= cfg.duration {
            soak.sample();
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    })
    .context("observe the daemons")?;
    let elapsed_s = soak.started.elapsed().as_secs_f64();
    let recording = recorder.map(Recorder::stop);
    soak.take_messages(&mut record, u64::MAX);
    let ended = match (&soak.crash, ended) {
        (Some((_, why)), _) => why.clone(),
        (None, Ended::Interrupted) => "interrupted (SIGINT)".into(),
        (None, Ended::Terminated) => "terminated (SIGTERM)".into(),
        (None, Ended::Done) => "duration elapsed".into(),
    };
    let exits = system.stop(Duration::from_secs(5));
    let logs: Vec<Vec<String>> = system
        .procs
        .iter()
        .map(|p| {
            let mut lines = p.output();
            lines.drain(..lines.len().saturating_sub(report::LOG_TAIL));
            lines
        })
        .collect();
    drop(system);
    let left = Census::take(&prefix, &cfg.shm_roots);
    let removed = if cfg.own_prefix {
        shm::remove_all(&prefix, &cfg.shm_roots)
    } else {
        0
    };
    let info = RunInfo {
        scenario: shown(&cfg.system.scenario),
        namespace: cfg.system.namespace.clone(),
        prefix: prefix.clone(),
        duration_s: cfg.duration.as_secs_f64(),
        elapsed_s,
        ended,
        budget_ms: cfg.system.budget_ms,
        period_ms: cfg.period_ms,
        obstacles: cfg.obstacles,
        max_step: cfg.max_step,
        seed: cfg.system.seed,
        lean: cfg.system.profile == ipc_types::Profile::Lean,
        closing_s: cfg.system.closing_s,
        pin_planner: cfg.system.pin_cpu[1],
        pin_others: cfg.system.pin_cpu[2],
        cpus: std::thread::available_parallelism().map_or(0, usize::from),
        loadavg_1m: (loadavg_start, loadavg_1m()),
    };
    let warmup = cfg.warmup_s();
    let daemons = exits
        .iter()
        .enumerate()
        .map(|(i, (name, status))| DaemonReport {
            log: logs[i].clone(),
            name: name.clone(),
            pid: soak.pids[i],
            cpus_allowed: soak.cpus_allowed[i].clone(),
            usage: soak.usage[i].figures(warmup),
            rss_series: soak.usage[i].rss_series(300),
            exit: describe(*status),
            crashed: soak.crash.as_ref().is_some_and(|(c, _)| *c == i),
        })
        .collect();
    let ready = soak.census_ready.clone().unwrap_or_default();
    let start = soak.census_start.clone().unwrap_or_else(|| ready.clone());
    let end = soak.census_end.clone().unwrap_or_else(|| start.clone());
    let f = &soak.figures;
    let last = record.last_state;
    let mut report = Report {
        run: info,
        latency_ms: Dist::of(&f.latency_us, "ms", 1e-3),
        early_latency_ms: Dist::of(&f.early_latency_us, "ms", 1e-3),
        planning_ms: Dist::of(&f.planning_us, "ms", 1e-3),
        overrun_ms: Dist::of(&f.overrun_us, "ms", 1e-3),
        hop_us: Hops {
            obstacles: Dist::of(&record.hop_obstacles, "us", 1e-3),
            path: Dist::of(&record.hop_path, "us", 1e-3),
            robot_state: Dist::of(&record.hop_state, "us", 1e-3),
        },
        counts: Counts {
            snapshots: f.snapshots,
            startup_snapshots: f.startup_snapshots,
            planned: f.planned,
            planned_pct: f.planned_pct(),
            skipped: f.skipped,
            superseded: f.superseded,
            pending_at_end: f.pending_at_end(),
            paths: f.paths,
            extra_replans: f.extra_replans,
            goal_replans: f.goal_replans,
            idle_at_goal: f.idle_at_goal,
            stale_paths: f.stale_paths,
            stale_max_behind: f.stale_max_behind,
            overruns: f.overruns,
            paths_not_ok: f.paths_not_ok,
            held_paths: f.held_paths,
            paths_not_ok_pct: if f.paths == 0 {
                0.0
            } else {
                100.0 * f.paths_not_ok as f64 / f.paths as f64
            },
            paths_by_status: by_status_names(&f.by_status),
            early_paths: f.early_paths,
            early_by_status: by_status_names(&f.early_by_status),
            rejected: record.rejected,
            stop_events: record.stop_events,
            stops_stale: record.stops_by_cause[0],
            stops_unsafe: record.stops_by_cause[1],
            stops_no_path: record.stops_by_cause[2],
            collisions: last.map_or(0, |s| s.collisions),
            contacts: record.contacts.iter().map(ContactReport::from).collect(),
            min_clearance_m: last.map_or(f64::NAN, |s| s.min_clearance_m),
            states: record.states,
            trips: soak.trips.stats().clone(),
        },
        daemons,
        observer: soak.observer.figures(warmup),
        expected_planner_cpu_pct: (100.0 * cfg.system.budget_ms / cfg.period_ms).min(100.0),
        shm: ShmReport {
            roots: cfg
                .shm_roots
                .iter()
                .map(|r| r.display().to_string())
                .collect(),
            rule: format!(
                "regular files whose name starts with the prefix `{prefix}`, at any depth"
            ),
            growth_files: end.files as i64 - start.files as i64,
            growth_bytes: end.bytes as i64 - start.bytes as i64,
            new_files: end.new_since(&start),
            at_ready: ready,
            start,
            end,
            left_after_exit: left.files,
            removed_after_exit: removed,
        },
        latency_series: LatencySeries {
            bin_s: bin_ns as f64 * 1e-9,
            max_ms: f.series.max_ms(),
            mean_ms: f.series.mean_ms(),
        },
        failures: Vec::new(),
        recording: None,
    };
    report.failures = verdict(&report, &cfg.thresholds);
    match recording {
        Some(Ok(stats)) => report.recording = Some(stats),
        Some(Err(e)) => report.failures.push(format!("recording failed: {e:#}")),
        None => {}
    }
    Ok(report)
}

/// Crashes, daemons that did not exit 0 when stopped, and every broken threshold.
pub fn verdict(r: &Report, th: &Thresholds) -> Vec<String> {
    let mut out: Vec<String> = r
        .daemons
        .iter()
        .filter(|d| d.crashed || d.exit != "exit 0")
        .map(|d| {
            if d.crashed {
                format!("{} exited during the soak ({})", d.name, d.exit)
            } else {
                format!("{} did not exit 0 on SIGTERM ({})", d.name, d.exit)
            }
        })
        .collect();
    out.extend(th.check(r));
    out
}

/// Writes `soak.json`, `latency.svg` and each daemon's log (`<name>.log`) into `dir`
/// (created if missing).
pub fn write_outputs(r: &Report, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("create {}", dir.display()))?;
    let json = serde_json::to_string_pretty(r).context("serialise the report")?;
    std::fs::write(dir.join("soak.json"), json + "\n").context("write soak.json")?;
    for d in &r.daemons {
        let mut text = d.log.join("\n");
        text.push('\n');
        std::fs::write(dir.join(format!("{}.log", d.name)), text)
            .with_context(|| format!("write {}.log", d.name))?;
    }
    let end = r.run.elapsed_s.max(1.0);
    let budget = [(0.0, r.run.budget_ms), (end, r.run.budget_ms)];
    study::plots::plot_series(
        &dir.join("latency.svg"),
        &format!(
            "snapshot -> path latency (budget {} ms, period {} ms, {} obstacles)",
            r.run.budget_ms, r.run.period_ms, r.run.obstacles
        ),
        "time (s)",
        "latency (ms)",
        &[
            ("max per bin", &r.latency_series.max_ms),
            ("mean per bin", &r.latency_series.mean_ms),
            ("budget", &budget),
        ],
    )
    .context("write latency.svg")?;
    Ok(())
}

/// The 1-minute load average (NaN when unreadable).
pub fn loadavg_1m() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(f64::NAN)
}
