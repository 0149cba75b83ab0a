//! The robot drives to its goal on the paper's two scenarios.

use std::time::Duration;

use crate::support::{Trip, isolated, run_trip};

/// Planning slack on top of the budget (release build, shared 2-core machine).
const PLANNING_SLACK_MS: f64 = 15.0;

fn trip(scenario: &str, tag: &str, timeout_s: u64) -> (Trip, f64) {
    let cfg = isolated(scenario, tag);
    let trip = run_trip(&cfg, Duration::from_secs(timeout_s), |r| r.reached());
    (trip, cfg.budget_ms)
}

fn assert_common(t: &Trip, budget_ms: f64) {
    let r = &t.record;
    assert!(r.reached(), "goal not reached: {}", t.reason);
    for (name, exit) in &t.exits {
        assert_eq!(exit, "exit 0", "{name} did not exit 0 on SIGTERM");
    }
    assert_eq!(r.rejected, 0, "observer rejected messages");
    // The planner keeps its budget: the median planning time is within the budget plus a
    // small slack. (Single paths may overrun when the shared machine preempts the planner;
    // the soak counts those as overruns. A planner that ignored its budget fails here.)
    let mut times: Vec<f64> = r
        .paths
        .iter()
        .map(|p| p.msg.planning_ns as f64 * 1e-6)
        .collect();
    times.sort_by(f64::total_cmp);
    assert!(!times.is_empty(), "no path was published");
    let median = times[times.len() / 2];
    assert!(
        median <= budget_ms + PLANNING_SLACK_MS,
        "median planning time {median:.2} ms, budget {budget_ms} ms (max {:.2} ms)",
        times.last().copied().unwrap_or(f64::NAN)
    );
    // Every snapshot published between the first path and arrival was planned from.
    let first = r
        .paths
        .first()
        .expect("at least one path")
        .msg
        .obstacles_seq;
    let reached = r.reached_stamp_ns.expect("reached stamp");
    let planned: std::collections::HashSet<u64> =
        r.paths.iter().map(|p| p.msg.obstacles_seq).collect();
    let due: Vec<u64> = r
        .snapshots
        .iter()
        .filter(|s| s.seq >= first && s.stamp_ns + 100_000_000 < reached)
        .map(|s| s.seq)
        .collect();
    assert!(due.len() >= 5, "too few snapshots observed: {}", due.len());
    let missed: Vec<u64> = due
        .iter()
        .copied()
        .filter(|s| !planned.contains(s))
        .collect();
    assert!(missed.is_empty(), "snapshots without a path: {missed:?}");
}

#[test]
fn static_scenario_goal_reached_without_collision() {
    let (t, budget) = trip("paper-static.toml", "e2e_static", 60);
    assert_common(&t, budget);
    let state = t.record.last_state.expect("robot state");
    assert_eq!(
        state.collisions, 0,
        "ground-truth collisions in the static case"
    );
    assert!(state.min_clearance_m >= 0.0);
}

#[test]
fn dynamic_scenario_goal_reached() {
    let (t, budget) = trip("paper-dynamic.toml", "e2e_dynamic", 90);
    assert_common(&t, budget);
}
