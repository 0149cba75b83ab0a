//! The README's launch command, as a user runs it.

use std::process::Command;

use tools::proc::{Proc, bin, unique_name};

use crate::support::scenario;

/// `launch --json` on `scenario` with `extra` flags: its summary, once it has finished.
fn launch(scenario_file: &str, extra: &[&str]) -> (serde_json::Value, String) {
    let mut cmd = Command::new(bin("launch"));
    // Under `cargo test` the daemons are built already; without this, launch would run its
    // own `cargo build -p ...`, whose feature set differs from the test build's and rebuilds.
    cmd.env_remove("CARGO");
    cmd.arg("--scenario")
        .arg(scenario(scenario_file))
        .args(["--json", "--timeout-s", "60"])
        .args(extra)
        .args(["--namespace", &unique_name("e2e_launch")])
        .args(["--iox-prefix", &unique_name("iox_launch")]);
    let _machine = crate::support::exclusive();
    let mut p = Proc::spawn("launch", cmd, false).expect("spawn launch");
    let status = p
        .wait_timeout(std::time::Duration::from_secs(90))
        .expect("launch finished within 90 s");
    let out = p.output();
    let line = out
        .iter()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("no JSON line in {out:?}"));
    let v: serde_json::Value = serde_json::from_str(line).expect("valid JSON");
    assert!(status.success(), "launch exit {status:?}: {out:?}");
    (v, line.clone())
}

#[test]
fn launch_json_summary_on_static_scenario() {
    let (v, line) = launch("paper-static.toml", &[]);
    for key in [
        "reached",
        "time_to_goal_s",
        "driven_length_m",
        "replans",
        "planning_ms_p50",
        "planning_ms_p99",
        "latency_ms_p50",
        "latency_ms_p99",
        "min_clearance_m",
        "collisions",
    ] {
        assert!(v.get(key).is_some(), "summary lacks {key}: {line}");
    }
    assert_eq!(v["reached"], true, "{line}");
    assert_eq!(v["collisions"], 0);
    assert!(v["driven_length_m"].as_f64().unwrap() > 7.0);
}

/// The lean profile and the closing horizon reach the daemons (each would exit 2 on a flag
/// it does not take, and launch with it), and the robot still gets there.
#[test]
fn launch_with_the_lean_profile_and_the_closing_horizon_reaches_the_goal() {
    let (v, line) = launch("paper-static.toml", &["--lean", "--closing-s", "0.3"]);
    assert_eq!(v["reached"], true, "{line}");
    assert_eq!(v["collisions"], 0, "{line}");
}
