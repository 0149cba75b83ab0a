//! The Python controller example (`examples/python`): its generated message module against the
//! Rust layout, and the controller in robot-sim's place against the real feed and planner.
//!
//! The interpreter is `$REPLAN_PYTHON`: `.ci/run` points it at a virtual environment with the
//! binding (`pip install --only-binary=:all: iceoryx2==0.10.0`). Without it the run test
//! fails when `CI` is set and skips with a message otherwise (a run by hand without the venv);
//! the layout test then falls back to `python3`, which needs no binding.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use node_runtime::PrivateDomain;
use tools::observer::{ObserverConfig, observe};
use tools::proc::{Proc, describe, unique_name};
use tools::system::SystemConfig;

use crate::support::{exclusive, scenario, start_daemon};

pub fn example(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/python")
        .join(file)
}

/// `$REPLAN_PYTHON`, or `None` after saying why (a failure under CI).
pub fn venv_python() -> Option<String> {
    if let Some(p) = std::env::var_os("REPLAN_PYTHON") {
        return Some(p.to_string_lossy().into_owned());
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "REPLAN_PYTHON is not set: .ci/run prepares a venv with iceoryx2==0.10.0 and sets it"
    );
    eprintln!("SKIP: set REPLAN_PYTHON to a python with iceoryx2==0.10.0 (README, Python)");
    None
}

/// Runs `python args...` and returns (success, stdout, stderr).
fn run_python(python: &str, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(python)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {python}: {e}"));
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.success(), text(&out.stdout), text(&out.stderr))
}

#[test]
fn generated_messages_are_fresh_and_have_the_rust_layout() {
    let python = match std::env::var("REPLAN_PYTHON") {
        Ok(p) => p,
        Err(_) if Command::new("python3").arg("-V").output().is_ok() => "python3".into(),
        Err(_) => {
            let _ = venv_python(); // fails under CI, else says it skips
            return;
        }
    };
    let generator = example("gen_messages.py");
    let (fresh, _, err) = run_python(&python, &[generator.to_str().unwrap(), "--check"]);
    assert!(fresh, "examples/python/replan_msgs.py is stale: {err}");
    let module = example("replan_msgs.py");
    let (ok, table, err) = run_python(&python, &[module.to_str().unwrap(), "--layout"]);
    assert!(ok, "replan_msgs.py --layout failed: {err}");
    let rust = ipc_types::layout::table();
    let mut py_lines: Vec<&str> = table.lines().collect();
    let mut rust_lines: Vec<&str> = rust.lines().collect();
    py_lines.sort_unstable();
    rust_lines.sort_unstable();
    let missing: Vec<_> = rust_lines
        .iter()
        .filter(|l| !py_lines.contains(l))
        .collect();
    let extra: Vec<_> = py_lines
        .iter()
        .filter(|l| !rust_lines.contains(l))
        .collect();
    assert_eq!(
        py_lines, rust_lines,
        "Rust only: {missing:#?}\nPython only: {extra:#?}"
    );
}

#[test]
fn python_controller_replaces_robot_sim_and_reaches_the_goal() {
    let Some(python) = venv_python() else { return };
    let _machine = exclusive();
    // Declared first, dropped last: removes the domain's /dev/shm global_mgmt segment, which
    // the Python binding cannot remove, once every process of the domain is gone.
    let domain = PrivateDomain::new("e2e_py").expect("a private domain");
    let mut cfg = SystemConfig::new(scenario("paper-dynamic.toml"), &unique_name("e2e_py"));
    cfg.prefix = Some(domain.prefix().to_owned());
    let mut feed = start_daemon(&cfg, 0, "info");
    let mut planner = start_daemon(&cfg, 1, "info");
    let mut cmd = Command::new(&python);
    cmd.arg(example("controller.py"))
        .arg("--scenario")
        .arg(&cfg.scenario)
        .args([
            "--namespace",
            &cfg.namespace,
            "--iox-prefix",
            domain.prefix(),
        ])
        .args(["--until-reached", "--timeout-s", "60", "--json"]);
    let mut controller = Proc::spawn("controller.py", cmd, false).expect("spawn the controller");
    // The Rust observer validates every RobotState the controller publishes.
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let started = Instant::now();
    let (record, _) = observe(&obs, |_, _| {
        if controller.try_status().is_some() || started.elapsed() > Duration::from_secs(80) {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    })
    .expect("observe");
    let exit = describe(controller.terminate(Duration::from_secs(5)));
    let output = controller.output();
    let planner_exit = describe(planner.terminate(Duration::from_secs(5)));
    let feed_exit = describe(feed.terminate(Duration::from_secs(5)));
    let planner_log = planner.output();

    assert_eq!(exit, "exit 0", "controller: {output:#?}");
    let summary: serde_json::Value = output
        .iter()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON summary: {output:#?}"));
    assert_eq!(summary["reached"], true, "{summary}");
    assert_eq!(
        summary["rejects"],
        serde_json::json!({}),
        "Python rejected Rust messages"
    );
    assert!(summary["paths_accepted"].as_u64() > Some(20), "{summary}");
    // What the Rust side saw: valid states, the last one REACHED at the scenario's goal.
    assert_eq!(record.rejected, 0, "Rust rejected Python messages");
    assert!(
        record.states > 100,
        "only {} states observed",
        record.states
    );
    let last = record.last_state.expect("a robot state");
    assert!(record.reached(), "last state {last:?}");
    assert_eq!(last.goal_seq, 0);
    let goal = ipc_types::Scenario::load(&cfg.scenario)
        .expect("scenario")
        .goal;
    let miss = (last.truth.x - goal.x).hypot(last.truth.y - goal.y);
    assert!(
        miss <= 0.06 && last.distance_m > 8.0,
        "{miss} m from the goal: {last:?}"
    );
    let idle = planner_log
        .iter()
        .any(|l| l.contains("goal reached: watching for threats"));
    let rejects: Vec<_> = planner_log
        .iter()
        .filter(|l| l.contains("rejected"))
        .collect();
    assert!(
        idle,
        "the planner never saw the goal reached: {planner_log:#?}"
    );
    assert!(
        rejects.is_empty(),
        "the planner rejected states: {rejects:#?}"
    );
    assert_eq!(
        (planner_exit.as_str(), feed_exit.as_str()),
        ("exit 0", "exit 0")
    );
    eprintln!("FIGURE python controller: {summary}");
    drop((feed, planner, controller));
    drop(domain);
}
