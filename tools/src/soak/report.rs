//! What a soak reports: the figures as one serialisable [`Report`] (written as `soak.json`),
//! the end-of-run table, and the threshold checks that decide the exit code.

use std::fmt::Write as _;

use hdrhistogram::Histogram;
use serde::Serialize;

use super::procfs::UsageFigures;
use super::shm::Census;
use super::trips::TripStats;

/// Log lines of each daemon kept in the report (the newest).
pub const LOG_TAIL: usize = 10_000;

/// The percentiles every histogram is exported at.
pub const PERCENTILES: [f64; 12] = [
    0.0, 10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.5, 99.9, 99.99, 100.0,
];

/// A histogram as a percentile list, in `unit`.
#[derive(Debug, Clone, Serialize)]
pub struct Dist {
    /// Unit of every value: "ms" or "us".
    pub unit: &'static str,
    /// Values recorded.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Median.
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// 99.9th percentile.
    pub p999: f64,
    /// Largest value.
    pub max: f64,
    /// `[percentile, value]` at each of [`PERCENTILES`].
    pub percentiles: Vec<(f64, f64)>,
}

impl Dist {
    /// `h` (recorded in units of `scale` of `unit`, e.g. µs with `unit` "ms", `scale` 1e-3).
    pub fn of(h: &Histogram<u64>, unit: &'static str, scale: f64) -> Dist {
        let at = |q: f64| {
            if h.is_empty() {
                f64::NAN
            } else {
                h.value_at_quantile(q / 100.0) as f64 * scale
            }
        };
        Dist {
            unit,
            count: h.len(),
            mean: if h.is_empty() {
                f64::NAN
            } else {
                h.mean() * scale
            },
            p50: at(50.0),
            p90: at(90.0),
            p99: at(99.0),
            p999: at(99.9),
            max: if h.is_empty() {
                f64::NAN
            } else {
                h.max() as f64 * scale
            },
            percentiles: PERCENTILES.iter().map(|&q| (q, at(q))).collect(),
        }
    }
}

/// How the soak was run.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    /// Scenario file.
    pub scenario: String,
    /// Service namespace.
    pub namespace: String,
    /// iceoryx2 prefix (domain).
    pub prefix: String,
    /// Requested duration (s).
    pub duration_s: f64,
    /// Observed duration (s).
    pub elapsed_s: f64,
    /// Why the soak ended.
    pub ended: String,
    /// Planner budget (ms).
    pub budget_ms: f64,
    /// Obstacle period (ms).
    pub period_ms: f64,
    /// Obstacles in the field.
    pub obstacles: usize,
    /// Largest obstacle step per period (m), when overridden.
    pub max_step: Option<f64>,
    /// Seed of the feed and the planner.
    pub seed: u64,
    /// The lean profile (`--profile lean` to the planner and the simulator).
    pub lean: bool,
    /// `planner-daemon --closing-s` (s; 0: off).
    pub closing_s: f64,
    /// CPU the planner was pinned to.
    pub pin_planner: Option<usize>,
    /// CPU the feed, the simulator and the monitor were pinned to.
    pub pin_others: Option<usize>,
    /// Online CPUs of the machine.
    pub cpus: usize,
    /// Load average (1 min) at the start and at the end.
    pub loadavg_1m: (f64, f64),
}

/// The replanning figures.
#[derive(Debug, Clone, Serialize)]
pub struct Counts {
    /// Snapshots counted (from the first planned one on).
    pub snapshots: u64,
    /// Snapshots before the planner's first path (not counted).
    pub startup_snapshots: u64,
    /// Snapshots that got a path.
    pub planned: u64,
    /// `planned` / (`planned` + missed), %.
    pub planned_pct: f64,
    /// Missed while the planner was idle.
    pub skipped: u64,
    /// Missed because a newer one came while the planner was busy.
    pub superseded: u64,
    /// Unresolved at the end (not counted as missed).
    pub pending_at_end: u64,
    /// Paths published.
    pub paths: u64,
    /// Paths planned again on a snapshot that already had one, for the same goal.
    pub extra_replans: u64,
    /// First paths to a new goal (not in the latency).
    pub goal_replans: u64,
    /// Snapshots that came while the planner idled at a reached goal (not missed).
    pub idle_at_goal: u64,
    /// Paths planned on a snapshot older than the newest published before them.
    pub stale_paths: u64,
    /// Largest number of snapshots a stale path was behind.
    pub stale_max_behind: u64,
    /// Paths over budget.
    pub overruns: u64,
    /// Final paths a robot must not follow (UNSAFE, NO_PATH, STALE).
    pub paths_not_ok: u64,
    /// `paths_not_ok` / `paths`, %.
    pub paths_not_ok_pct: f64,
    /// Final OK paths that are the current path held (reason `HELD`, counted as OK): the
    /// planner ran out of time before it found a collision-free one.
    pub held_paths: u64,
    /// Final paths per status name (OK, UNSAFE, NO_PATH, STALE, STANDOFF, EVADE).
    pub paths_by_status: Vec<(String, u64)>,
    /// Early paths (a quick safe answer to a snapshot that cut the current path).
    pub early_paths: u64,
    /// Early paths per status name.
    pub early_by_status: Vec<(String, u64)>,
    /// Messages the observer rejected as invalid.
    pub rejected: u64,
    /// Robot stop events (moving → stopped: stale, unsafe or no path).
    pub stop_events: u64,
    /// Stops with a stale path (or stale obstacles).
    pub stops_stale: u64,
    /// Stops on a path flagged unsafe.
    pub stops_unsafe: u64,
    /// Stops without a path to follow (includes the wait for a new goal's first path).
    pub stops_no_path: u64,
    /// Ground-truth collision episodes.
    pub collisions: u32,
    /// Each contact explained (see [`ContactReport`]).
    pub contacts: Vec<ContactReport>,
    /// Smallest ground-truth clearance (m).
    pub min_clearance_m: f64,
    /// Robot states received.
    pub states: u64,
    /// Trips.
    pub trips: TripStats,
}

/// One ground-truth contact as the soak saw it.
#[derive(Debug, Clone, Serialize)]
pub struct ContactReport {
    /// Seconds from the first robot state.
    pub t_s: f64,
    /// Robot position (m).
    pub x: f64,
    /// Robot position (m).
    pub y: f64,
    /// Robot speed (m/s).
    pub robot_speed_mps: f64,
    /// Index of the obstacle touched in the newest snapshot.
    pub obstacle: usize,
    /// Its speed estimate (m/s).
    pub obstacle_speed_mps: f64,
    /// Overlap depth (m) against the newest snapshot.
    pub depth_m: f64,
    /// What the robot was doing (`following`, `waiting`, `stopped_stale`, …).
    pub doing: String,
    /// True when it was not moving on a path.
    pub stopped: bool,
    /// Status of the newest path then.
    pub path_status: String,
    /// The one-line explanation.
    pub line: String,
}

impl From<&robot_sim::Contact> for ContactReport {
    fn from(c: &robot_sim::Contact) -> Self {
        ContactReport {
            t_s: c.t_s,
            x: c.at.x,
            y: c.at.y,
            robot_speed_mps: c.robot_speed,
            obstacle: c.obstacle,
            obstacle_speed_mps: c.obstacle_speed,
            depth_m: c.depth,
            doing: c.doing.name().to_owned(),
            stopped: c.doing.stopped(),
            path_status: c
                .path_status
                .and_then(ipc_types::path_status_name)
                .unwrap_or("none")
                .to_owned(),
            line: c.describe(),
        }
    }
}

/// `(status name, count)` for every `PATH_*` code.
pub fn by_status_names(by: &[u64; 6]) -> Vec<(String, u64)> {
    by.iter()
        .enumerate()
        .map(|(i, &n)| {
            let name = ipc_types::path_status_name(i as u32).unwrap_or("?");
            (name.to_owned(), n)
        })
        .collect()
}

/// One daemon's resources and exit.
#[derive(Debug, Clone, Serialize)]
pub struct DaemonReport {
    /// Its last log lines (at most [`LOG_TAIL`]); all of them go to `DIR/<name>.log`.
    #[serde(skip)]
    pub log: Vec<String>,
    /// Binary name.
    pub name: String,
    /// Process id.
    pub pid: u32,
    /// CPUs it may run on (`Cpus_allowed_list`).
    pub cpus_allowed: String,
    /// CPU and memory.
    pub usage: Option<UsageFigures>,
    /// `[t s, VmRSS kB]` over the run (at most 300 evenly thinned samples).
    pub rss_series: Vec<(f64, u64)>,
    /// How it exited ("exit 0", or how it crashed).
    pub exit: String,
    /// It exited before the soak stopped it (a crash, or a signal from outside).
    pub crashed: bool,
}

/// The iceoryx2 file census.
#[derive(Debug, Clone, Serialize)]
pub struct ShmReport {
    /// Directories searched.
    pub roots: Vec<String>,
    /// Which files count.
    pub rule: String,
    /// Census at the first tick, right after every daemon said ready.
    pub at_ready: Census,
    /// Census after the warm-up (the baseline: lazily made connections exist by then).
    pub start: Census,
    /// Census at the last sample before the daemons were stopped.
    pub end: Census,
    /// `end.files - start.files`.
    pub growth_files: i64,
    /// `end.bytes - start.bytes`.
    pub growth_bytes: i64,
    /// Files at the end that were not there at the start.
    pub new_files: Vec<String>,
    /// Files of the prefix left after every process exited.
    pub left_after_exit: usize,
    /// Of those, removed by the soak (only in a domain of its own).
    pub removed_after_exit: usize,
}

/// Everything a soak measured (`soak.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// How it was run.
    pub run: RunInfo,
    /// Snapshot published → final path published (ms).
    pub latency_ms: Dist,
    /// Snapshot published → early path published (ms), for the snapshots that cut the
    /// current path and got an early answer.
    pub early_latency_ms: Dist,
    /// Planning time per cycle (ms).
    pub planning_ms: Dist,
    /// Amount over budget of the overrunning cycles (ms).
    pub overrun_ms: Dist,
    /// Publish → receive at the observer, per topic (µs).
    pub hop_us: Hops,
    /// Counters.
    pub counts: Counts,
    /// Each daemon: feed, planner, sim.
    pub daemons: Vec<DaemonReport>,
    /// The soak process itself (the observer).
    pub observer: Option<UsageFigures>,
    /// Planner CPU to expect: budget / period (% of one core).
    pub expected_planner_cpu_pct: f64,
    /// The iceoryx2 files of the run's prefix.
    pub shm: ShmReport,
    /// Latency over time: `[t s, max ms]` and `[t s, mean ms]` per bin.
    pub latency_series: LatencySeries,
    /// Thresholds broken and crashes (empty: the soak passed).
    pub failures: Vec<String>,
    /// What `--record` recorded (messages and gaps per topic, file size).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<crate::record::RecordStats>,
}

/// One IPC hop per topic.
#[derive(Debug, Clone, Serialize)]
pub struct Hops {
    /// `obstacles`.
    pub obstacles: Dist,
    /// `path`.
    pub path: Dist,
    /// `robot_state`.
    pub robot_state: Dist,
}

/// Latency over time.
#[derive(Debug, Clone, Serialize)]
pub struct LatencySeries {
    /// Bin width (s).
    pub bin_s: f64,
    /// Largest latency per bin.
    pub max_ms: Vec<(f64, f64)>,
    /// Mean latency per bin.
    pub mean_ms: Vec<(f64, f64)>,
}

/// Limits given by flag; `None` = not checked.
#[derive(Debug, Clone, Default)]
pub struct Thresholds {
    /// Replanning latency p99 at most (ms).
    pub max_p99_ms: Option<f64>,
    /// Overrunning cycles at most.
    pub max_overruns: Option<u64>,
    /// RSS growth of any daemon after the warm-up at most (kB).
    pub max_rss_growth_kb: Option<i64>,
    /// Snapshots that got a path at least (%).
    pub min_planned_pct: Option<f64>,
    /// Growth of the prefix's iceoryx2 files at most.
    pub max_shm_growth: Option<i64>,
    /// Ground-truth contacts at most.
    pub max_contacts: Option<u32>,
    /// Final paths not OK (UNSAFE, NO_PATH, STALE) at most (%).
    pub max_not_ok_pct: Option<f64>,
    /// Early-path latency p99 at most (ms).
    pub max_early_p99_ms: Option<f64>,
}

/// How a figure is held against its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    /// Broken above the limit.
    Most,
    /// Broken above the limit, and when the figure is NaN (nothing was measured).
    MostMeasured,
    /// Broken below the limit, and when the figure is NaN.
    LeastMeasured,
}

/// One row of [`Thresholds::check`]: the figure, its value and how it is written, the limit
/// (`None`: not checked), the flag that set it, and the rule.
type Limit = (String, f64, String, Option<f64>, &'static str, Rule);

impl Thresholds {
    /// The limits `r` breaks, each naming its figure.
    pub fn check(&self, r: &Report) -> Vec<String> {
        let (c, p99, early_p99) = (&r.counts, r.latency_ms.p99, r.early_latency_ms.p99);
        // Every count and limit here is below 2^53, so exact as f64.
        let n = |v: Option<i64>| v.map(|v| v as f64);
        let ms = |v: f64| format!("{v:.2} ms");
        let mut limits: Vec<Limit> = vec![
            (
                "latency_ms.p99".into(),
                p99,
                ms(p99),
                self.max_p99_ms,
                "--max-p99-ms",
                Rule::MostMeasured,
            ),
            (
                "counts.overruns".into(),
                c.overruns as f64,
                c.overruns.to_string(),
                self.max_overruns.map(|v| v as f64),
                "--max-overruns",
                Rule::Most,
            ),
        ];
        for d in &r.daemons {
            if let Some(u) = &d.usage {
                let kb = u.rss_growth_kb;
                limits.push((
                    format!("{}: rss_growth_kb", d.name),
                    kb as f64,
                    kb.to_string(),
                    n(self.max_rss_growth_kb),
                    "--max-rss-growth-kb",
                    Rule::Most,
                ));
            }
        }
        let files = r.shm.growth_files;
        limits.extend([
            (
                "counts.planned_pct".into(),
                c.planned_pct,
                format!("{:.1} %", c.planned_pct),
                self.min_planned_pct,
                "--min-planned-pct",
                Rule::LeastMeasured,
            ),
            (
                "shm.growth_files".into(),
                files as f64,
                files.to_string(),
                n(self.max_shm_growth),
                "--max-shm-growth",
                Rule::Most,
            ),
            (
                "counts.collisions".into(),
                c.collisions.into(),
                c.collisions.to_string(),
                self.max_contacts.map(f64::from),
                "--max-contacts",
                Rule::Most,
            ),
            (
                "counts.paths_not_ok_pct".into(),
                c.paths_not_ok_pct,
                format!("{:.2} %", c.paths_not_ok_pct),
                self.max_not_ok_pct,
                "--max-not-ok-pct",
                Rule::Most,
            ),
            (
                "early_latency_ms.p99".into(),
                early_p99,
                ms(early_p99),
                self.max_early_p99_ms,
                "--max-early-p99-ms",
                Rule::Most,
            ),
        ]);
        limits.into_iter().filter_map(broken).collect()
    }
}

/// The line of a broken limit, `None` when it holds or is not checked.
fn broken((figure, value, shown, limit, flag, rule): Limit) -> Option<String> {
    let limit = limit?;
    let (is_broken, op) = match rule {
        Rule::Most => (value > limit, ">"),
        Rule::MostMeasured => (value.is_nan() || value > limit, ">"),
        Rule::LeastMeasured => (value.is_nan() || value < limit, "<"),
    };
    is_broken.then(|| format!("{figure} = {shown} {op} {flag} {limit}"))
}

/// The end-of-run table.
pub fn table(r: &Report) -> String {
    let mut s = String::new();
    let run = &r.run;
    let _ = writeln!(
        s,
        "soak {} ({}): {:.0} s, {}; budget {} ms, period {} ms, {} obstacles{}{}",
        run.namespace,
        run.scenario,
        run.elapsed_s,
        run.ended,
        run.budget_ms,
        run.period_ms,
        run.obstacles,
        match (run.lean, run.closing_s > 0.0) {
            (false, false) => String::new(),
            (true, false) => ", lean profile".into(),
            (false, true) => format!(", closing horizon {} s", run.closing_s),
            (true, true) => format!(", lean profile, closing horizon {} s", run.closing_s),
        },
        run.pin_planner
            .map_or(String::new(), |c| format!(", planner pinned to CPU {c}"))
            + &run
                .pin_others
                .map_or(String::new(), |c| format!(", others pinned to CPU {c}"))
    );
    let _ = writeln!(
        s,
        "{:<26} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "figure", "count", "p50", "p90", "p99", "p99.9", "max"
    );
    let rows = [
        ("latency snapshot->path", &r.latency_ms),
        ("snapshot->early path", &r.early_latency_ms),
        ("planning time", &r.planning_ms),
        ("overrun (over budget)", &r.overrun_ms),
        ("IPC hop obstacles", &r.hop_us.obstacles),
        ("IPC hop path", &r.hop_us.path),
        ("IPC hop robot_state", &r.hop_us.robot_state),
    ];
    for (name, d) in rows {
        let v = |x: f64| format!("{x:.3}");
        let _ = writeln!(
            s,
            "{:<26} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9}",
            format!("{name} ({})", d.unit),
            d.count,
            v(d.p50),
            v(d.p90),
            v(d.p99),
            v(d.p999),
            v(d.max)
        );
    }
    let c = &r.counts;
    let _ = writeln!(
        s,
        "snapshots {} | planned {} ({:.1} %) | superseded {} | skipped {} | idle at goal {} | goal replans {} | stale paths {} (max {} behind) | overruns {} | not OK {}",
        c.snapshots,
        c.planned,
        c.planned_pct,
        c.superseded,
        c.skipped,
        c.idle_at_goal,
        c.goal_replans,
        c.stale_paths,
        c.stale_max_behind,
        c.overruns,
        c.paths_not_ok
    );
    let names = |v: &[(String, u64)]| {
        v.iter()
            .filter(|(_, n)| *n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "final paths {} ({}) | not OK {:.2} % | held {} | early paths {} ({})",
        c.paths,
        names(&c.paths_by_status),
        c.paths_not_ok_pct,
        c.held_paths,
        c.early_paths,
        names(&c.early_by_status),
    );
    let _ = writeln!(
        s,
        "trips {} reached, {} timed out | stops {} (stale {}, unsafe {}, no path {}) | collisions {} | min clearance {:.3} m | rejected {}",
        c.trips.reached,
        c.trips.timed_out,
        c.stop_events,
        c.stops_stale,
        c.stops_unsafe,
        c.stops_no_path,
        c.collisions,
        c.min_clearance_m,
        c.rejected
    );
    for t in &c.trips.timed_out_trips {
        let _ = writeln!(
            s,
            "timed out: the trip to ({:.2}, {:.2}) from t = {:.0} s: goal blocked (within the robot's radius of an obstacle) {:.0} % and covered (within the planner's clearance) {:.0} % of the trip, longest free stretch {:.1} s{}, robot {:.2} m from it at the end",
            t.goal[0],
            t.goal[1],
            t.started_s,
            t.goal_blocked_pct,
            t.goal_covered_pct,
            t.longest_free_s,
            if t.longest_free_s > 0.0 {
                format!(" (from {:.1} s into the trip)", t.longest_free_from_s)
            } else {
                String::new()
            },
            t.end_distance_m
        );
    }
    for contact in &c.contacts {
        let _ = writeln!(s, "contact: {}", contact.line);
    }
    let _ = writeln!(
        s,
        "{:<15} {:>8} {:>9} {:>10} {:>10} {:>10} {:>10}  exit",
        "process", "cpu %", "peak %", "rss0 kB", "rss kB", "growth kB", "peak kB"
    );
    let observer = r.observer.as_ref().map(|u| ("soak (observer)", u, "-"));
    let daemons = r.daemons.iter().filter_map(|d| {
        d.usage
            .as_ref()
            .map(|u| (d.name.as_str(), u, d.exit.as_str()))
    });
    for (name, u, exit) in daemons.chain(observer) {
        let _ = writeln!(
            s,
            "{:<15} {:>8.2} {:>9.1} {:>10} {:>10} {:>10} {:>10}  {exit}",
            name,
            u.cpu_pct,
            u.cpu_peak_interval_pct,
            u.rss_baseline_kb,
            u.rss_end_kb,
            u.rss_growth_kb,
            u.peak_rss_kb
        );
    }
    let _ = writeln!(
        s,
        "expected planner CPU ~ budget/period = {:.1} % | iceoryx2 files {} -> {} ({:+} files, {:+} B), {} left after exit",
        r.expected_planner_cpu_pct,
        r.shm.start.files,
        r.shm.end.files,
        r.shm.growth_files,
        r.shm.growth_bytes,
        r.shm.left_after_exit
    );
    if r.failures.is_empty() {
        let _ = writeln!(s, "result: ok");
    } else {
        for f in &r.failures {
            let _ = writeln!(s, "FAILED: {f}");
        }
    }
    s
}

#[cfg(test)]
mod tests;
