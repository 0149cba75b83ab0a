//! Shared helpers: run one trip and collect what was observed.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use harness::observer::{ObserverConfig, Record, observe};
use harness::proc::{describe, unique_name};
use harness::system::{System, SystemConfig};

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
