//! Shared helpers: run one trip and collect what was observed.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use tools::observer::{Control, ObserverConfig, Record, observe};
use tools::proc::{Proc, describe, unique_name};
use tools::system::{System, SystemConfig};

/// A scenario file of the repository.
pub fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name)
}

/// A system config in a fresh namespace and iceoryx2 domain.
pub fn isolated(scenario_file: &str, tag: &str) -> SystemConfig {
    let mut cfg = SystemConfig::new(scenario(scenario_file), &unique_name(tag));
    cfg.prefix = Some(unique_name(&format!("iox_{tag}")));
    cfg
}

/// What one trip left behind.
pub struct Trip {
    pub record: Record,
    pub reason: String,
    pub exits: Vec<(String, String)>,
}

/// End-to-end runs share two cores: one system at a time keeps planning times honest.
static ONE_SYSTEM_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Holds the machine for one end-to-end run (poisoning by a failed test is ignored).
pub fn exclusive() -> std::sync::MutexGuard<'static, ()> {
    ONE_SYSTEM_AT_A_TIME
        .lock()
        .unwrap_or_else(|e| e.into_inner())
}

/// Starts the system, observes until `stop` says so (or `timeout`, or a daemon exits), then
/// SIGTERMs every daemon and records how each exited.
pub fn run_trip(
    cfg: &SystemConfig,
    timeout: Duration,
    mut stop: impl FnMut(&Record) -> bool,
) -> Trip {
    let _machine = exclusive();
    let mut system = System::start(cfg).expect("start the three daemons");
    let started = Instant::now();
    let mut reason = String::from("stop condition");
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let (record, _) = observe(&obs, |rec, _| {
        if let Some((name, status)) = system.exited() {
            reason = format!("{name} exited early ({})", describe(status));
            return ControlFlow::Break(());
        }
        if started.elapsed() > timeout {
            reason = "timeout".into();
            return ControlFlow::Break(());
        }
        if stop(rec) {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    })
    .expect("observe");
    let exits = system
        .stop(Duration::from_secs(5))
        .into_iter()
        .map(|(n, s)| (n, describe(s)))
        .collect();
    Trip {
        record,
        reason,
        exits,
    }
}

/// What a scripted run left behind.
pub struct Scripted {
    /// Everything observed.
    pub record: Record,
    /// Why the run ended (the script's `Break` value, or "timeout").
    pub reason: String,
    /// How each daemon exited on the final SIGTERM (feed, planner, sim).
    pub exits: Vec<(String, String)>,
    /// Everything each daemon printed (feed, planner, sim).
    pub outputs: Vec<Vec<String>>,
}

/// Starts the system and observes it, calling `script` on every 50 ms tick with the running
/// system (to kill, pause or restart daemons), the record so far and the goal control;
/// `Break(reason)` ends the run. Then SIGTERMs every daemon and records how each exited.
pub fn run_scripted(
    cfg: &SystemConfig,
    publish_goals: bool,
    timeout: Duration,
    mut script: impl FnMut(&mut System, &Record, &mut Control) -> ControlFlow<String>,
) -> Scripted {
    let _machine = exclusive();
    let mut system = System::start(cfg).expect("start the three daemons");
    let started = Instant::now();
    let mut reason = String::from("timeout");
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals,
    };
    let (record, _) = observe(&obs, |rec, control| {
        if started.elapsed() > timeout {
            return ControlFlow::Break(());
        }
        match script(&mut system, rec, control) {
            ControlFlow::Continue(()) => ControlFlow::Continue(()),
            ControlFlow::Break(why) => {
                reason = why;
                ControlFlow::Break(())
            }
        }
    })
    .expect("observe");
    let exits = system
        .stop(Duration::from_secs(5))
        .into_iter()
        .map(|(n, s)| (n, describe(s)))
        .collect();
    let outputs = system.procs.iter().map(Proc::output).collect();
    Scripted {
        record,
        reason,
        exits,
        outputs,
    }
}

/// Starts daemon `index` of `cfg` alone (0 feed, 1 planner, 2 sim) with `RUST_LOG=log` and
/// waits for its "ready" line.
pub fn start_daemon(cfg: &SystemConfig, index: usize, log: &str) -> Proc {
    let mut cmd = cfg.command(index);
    cmd.env("RUST_LOG", log);
    let name = tools::proc::DAEMONS[index].0;
    let mut p = Proc::spawn(name, cmd, cfg.echo).expect("spawn the daemon");
    let ready = p.wait_for_line("ready", cfg.ready_timeout);
    assert!(
        ready,
        "{name} not ready ({:?}): {:?}",
        p.try_status(),
        p.output()
    );
    p
}

/// A directory under the system temp dir, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// A fresh, empty directory named after `tag`.
    pub fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(unique_name(tag));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create a temp dir");
        TempDir(dir)
    }

    /// Writes `text` to `name` in the directory and returns the file's path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).expect("write a temp file");
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A scenario file's text: `name`, bounds [-10, 10], `start` heading 0, `goal`, no jitter,
/// the `obstacles`, static unless `period_s` is given.
pub fn scenario_text(
    name: &str,
    start: [f64; 2],
    goal: [f64; 2],
    obstacles: &[[f64; 3]],
    period_s: Option<f64>,
) -> String {
    let mut s = format!(
        "name = \"{name}\"\nbounds = [-10.0, 10.0]\nstart = [{:?}, {:?}]\ngoal = [{:?}, {:?}]\n\
         start_heading = 0.0\nstart_jitter = 0.0\ngoal_jitter = 0.0\n",
        start[0], start[1], goal[0], goal[1]
    );
    if let Some(p) = period_s {
        s += &format!("[dynamics]\nperiod_s = {p:?}\nradius = 0.5\nmax_step = 0.05\n");
    }
    for [x, y, r] in obstacles {
        s += &format!("[[obstacles]]\nx = {x:?}\ny = {y:?}\nr = {r:?}\n");
    }
    s
}

/// Every file and node directory of iceoryx2 prefix `prefix`: `/dev/shm` entries and files
/// under `/tmp/iceoryx2` whose name starts with the prefix, plus the node directories that
/// hold such files. (A prefix should end in a character that cannot follow another prefix
/// of the same run, e.g. `z`, so `p_1z` does not also match `p_12z...`.)
pub fn iox_entries(prefix: &str) -> Vec<String> {
    fn walk(dir: &std::path::Path, prefix: &str, out: &mut Vec<String>) -> bool {
        let mut holds = false;
        let Ok(entries) = std::fs::read_dir(dir) else {
            return false;
        };
        for e in entries.flatten() {
            let path = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            if path.is_dir() {
                let node_dir = dir.file_name().is_some_and(|n| n == "nodes");
                if walk(&path, prefix, out) && node_dir {
                    out.push(path.display().to_string());
                }
            } else if name.starts_with(prefix) {
                out.push(path.display().to_string());
                holds = true;
            }
        }
        holds
    }
    let mut out = Vec::new();
    walk(std::path::Path::new("/dev/shm"), prefix, &mut out);
    walk(std::path::Path::new("/tmp/iceoryx2"), prefix, &mut out);
    out.sort();
    out
}

/// Writes the figures a test measured to `$REPLAN_FIGURES_DIR/<test>.json` when that variable
/// is set (`docs/soak-results/faults.sh` sets it; the tests' `FIGURE` lines say the same in
/// words). Without it nothing is written. A write error fails the test: a figures run that
/// leaves no file must not pass silently. Call it after the test's assertions, so only the
/// figures of a run that passed are written.
pub fn write_figures(test: &str, figures: serde_json::Value) {
    let Some(dir) = std::env::var_os("REPLAN_FIGURES_DIR") else {
        return;
    };
    let dir = PathBuf::from(dir);
    std::fs::create_dir_all(&dir).expect("create $REPLAN_FIGURES_DIR");
    let doc = serde_json::json!({ "test": test, "figures": figures });
    let text = serde_json::to_string_pretty(&doc).expect("figures as JSON");
    std::fs::write(dir.join(format!("{test}.json")), text + "\n").expect("write the figures");
}
