//! Bad messages over IPC: this test is the publisher. It sends corrupt obstacle snapshots to
//! a running `planner-daemon` and corrupt paths to a running `robot-sim` (same iceoryx2
//! domain and namespace, `node_runtime::transport::Topic`), one at a time, and checks that the
//! daemon keeps running, keeps its last good input, and logs each kind of rejection once at
//! WARN (every further one at DEBUG).

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use ipc_types::{
    ALGORITHM_HHO_AVOA, Disc, Goal, Header, Message, ObstacleSnapshot, PATH_OK, PlannedPath,
    Point2, ROBOT_STOPPED_STALE, now_ns,
};
use node_runtime::transport::{Topic, iceoryx_config, open_node};
use tools::observer::{ObserverConfig, observe};
use tools::proc::{Proc, describe};
use tools::system::SystemConfig;

use crate::faults::{moving, secs};
use crate::support::{TempDir, exclusive, isolated, scenario_text, start_daemon};

const PLANNER: usize = 1;
const SIM: usize = 2;

/// A static, obstacle-free scenario from (0, 0) to (5, 0).
fn field(dir: &TempDir, tag: &str) -> SystemConfig {
    let file = dir.write(
        "field.toml",
        &scenario_text("field", [0.0, 0.0], [5.0, 0.0], &[], None),
    );
    let mut cfg = isolated("paper-static.toml", tag);
    cfg.scenario = file;
    cfg
}

/// True for a log line about a rejected message.
fn is_reject(line: &str) -> bool {
    line.contains("rejected") && line.contains("kind=")
}

/// The number of WARN and of all reject lines of `kind` in `out`.
fn reject_lines(out: &[String], kind: &str) -> (usize, usize) {
    let field = format!("kind=\"{kind}\"");
    let of_kind: Vec<&String> = out
        .iter()
        .filter(|l| is_reject(l) && l.contains(&field))
        .collect();
    let warns = of_kind.iter().filter(|l| l.contains(" WARN ")).count();
    (warns, of_kind.len())
}

/// Sends `bad` one message at a time, each after the daemon logged the previous rejection.
fn send_one_by_one<T: Message>(
    topic: &Topic<T>,
    daemon: &Proc,
    bad: &[(&str, T)],
) -> Result<(), String> {
    let before = daemon.output().iter().filter(|l| is_reject(l)).count();
    for (i, (kind, msg)) in bad.iter().enumerate() {
        topic.send(msg).map_err(|e| format!("send {kind}: {e}"))?;
        let seen = daemon.wait_for_lines(is_reject, before + i + 1, Duration::from_secs(2));
        if seen < before + i + 1 {
            return Err(format!(
                "{} did not reject message {i} ({kind})",
                daemon.name()
            ));
        }
    }
    Ok(())
}

/// Checks the per-kind log counts of `bad` in `out` and prints the figures.
fn assert_once_per_kind<T>(daemon: &str, out: &[String], bad: &[(&str, T)]) {
    let mut kinds: Vec<&str> = bad.iter().map(|(k, _)| *k).collect();
    kinds.dedup();
    for kind in &kinds {
        let sent = bad.iter().filter(|(k, _)| k == kind).count();
        let (warns, all) = reject_lines(out, kind);
        assert_eq!(warns, 1, "{daemon}: WARN lines for {kind}: {out:#?}");
        assert_eq!(all, sent, "{daemon}: reject lines for {kind} ({sent} sent)");
    }
    let total = out.iter().filter(|l| is_reject(l)).count();
    println!(
        "FIGURE {daemon}: {} bad messages of {} kinds rejected, {} WARN lines, {total} \
         reject lines in all",
        bad.len(),
        kinds.len(),
        out.iter()
            .filter(|l| is_reject(l) && l.contains(" WARN "))
            .count()
    );
    assert!(!out.iter().any(|l| l.contains("panicked")), "{out:?}");
}

fn observer(cfg: &SystemConfig, publish_goals: bool) -> ObserverConfig {
    ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals,
    }
}

fn snapshot(seq: u64, stamp_ns: u64) -> ObstacleSnapshot {
    let disc = Disc::new(2.5, 0.0, 0.5);
    ObstacleSnapshot::from_slice(Header { seq, stamp_ns }, &[disc]).expect("one disc fits")
}

/// The corrupt snapshots, each of a new seq, after the last good one `good`.
fn bad_snapshots(good: &ObstacleSnapshot) -> Vec<(&'static str, ObstacleSnapshot)> {
    let now = now_ns();
    let bad = |seq: u64, f: fn(&mut ObstacleSnapshot)| {
        let mut m = snapshot(seq, now);
        f(&mut m);
        m
    };
    let h = good.header;
    let back = |n: u64| snapshot(h.seq - n, h.stamp_ns - n);
    vec![
        ("count_above_capacity", bad(1000, |m| m.count = 65)),
        ("count_above_capacity", bad(1001, |m| m.count = u32::MAX)),
        ("non_finite", bad(1002, |m| m.obstacles[0].x = f64::NAN)),
        (
            "non_finite",
            bad(1003, |m| m.obstacles[0].r = f64::INFINITY),
        ),
        // Motion: a NaN velocity or speed bound.
        ("non_finite", bad(1010, |m| m.obstacles[0].vy = f64::NAN)),
        ("non_finite", bad(1011, |m| m.speed_bound_mps = f64::NAN)),
        (
            "non_positive_radius",
            bad(1004, |m| m.obstacles[0].r = -1.0),
        ),
        ("non_positive_radius", bad(1005, |m| m.obstacles[0].r = 0.0)),
        ("unknown_code", bad(1006, |m| m.flags = 0x80)),
        ("negative", bad(1007, |m| m.period_s = -0.2)),
        // Motion: a negative or absurd speed bound, an obstacle faster than its bound.
        ("out_of_range", bad(1012, |m| *m = m.with_motion(0.2, -0.5))),
        ("out_of_range", bad(1013, |m| *m = m.with_motion(0.2, 1e6))),
        // issue 15: well-formed but out of range: a period above 1 h, a disc 10⁶ km away.
        ("out_of_range", bad(1015, |m| m.period_s = 7200.0)),
        ("out_of_range", bad(1016, |m| m.obstacles[0].x = 1e9)),
        (
            "out_of_range",
            bad(1014, |m| {
                *m = m.with_motion(0.2, 0.5);
                m.obstacles[0].vx = 3.0;
            }),
        ),
        (
            "future_stamp",
            bad(1008, |m| m.header.stamp_ns += 10_000_000_000),
        ),
        ("future_stamp", bad(1009, |m| m.header.stamp_ns = u64::MAX)),
        ("seq_regression", back(1)),
        ("seq_regression", back(2)),
        ("duplicate", *good),
        ("duplicate", *good),
    ]
}

#[test]
fn planner_rejects_bad_snapshots_once_per_kind_and_plans_from_the_last_good_one() {
    let dir = TempDir::new("e2e_badsnap");
    let cfg = field(&dir, "e2e_badsnap");
    let _machine = exclusive();
    let mut planner = start_daemon(&cfg, PLANNER, "info,planner_daemon=debug");
    let config = iceoryx_config(cfg.prefix.as_deref()).expect("config");
    let node = open_node("bad-feed", &config).expect("node");
    let feed = Topic::<ObstacleSnapshot>::open(&node, &cfg.namespace).expect("topic");
    let mut last_good: Option<ObstacleSnapshot> = None;
    let mut last_sent = Instant::now() - Duration::from_secs(1);
    let mut bad = Vec::new();
    let mut goal_seq = None;
    let mut recovery_seq = None;
    let started = Instant::now();
    let mut reason = String::from("timeout");
    let (rec, _) = observe(&observer(&cfg, true), |rec, control| {
        if started.elapsed() > Duration::from_secs(30) {
            return ControlFlow::Break(());
        }
        let done = |r: &mut String, why: String| {
            *r = why;
            ControlFlow::Break(())
        };
        let planned = |seq: u64| rec.paths.iter().find(|p| p.msg.obstacles_seq == seq);
        match (last_good, goal_seq, recovery_seq) {
            // Warm-up: good snapshots every 200 ms until three were planned on.
            (good, None, None)
                if good.is_none_or(|g| g.header.seq < 2 || planned(g.header.seq).is_none()) =>
            {
                if last_sent.elapsed() >= Duration::from_millis(200) {
                    let seq = good.map_or(0, |g| g.header.seq + 1);
                    let m = snapshot(seq, now_ns());
                    if feed.send(&m).is_err() {
                        return done(&mut reason, "send a good snapshot".into());
                    }
                    last_good = Some(m);
                    last_sent = Instant::now();
                }
            }
            // The corrupt ones, then a new goal: planned on the last good snapshot.
            (Some(good), None, None) => {
                bad = bad_snapshots(&good);
                if let Err(e) = send_one_by_one(&feed, &planner, &bad) {
                    return done(&mut reason, e);
                }
                match control.send_goal(Point2::new(5.0, 1.0)) {
                    Ok(seq) => goal_seq = Some(seq),
                    Err(e) => return done(&mut reason, format!("{e:#}")),
                }
            }
            // Once the goal's path is in, a good snapshot again, far ahead in seq.
            (Some(good), Some(g), None) => {
                if rec.paths.iter().any(|p| p.msg.goal_seq == g) {
                    let m = snapshot(good.header.seq + 10, now_ns());
                    if feed.send(&m).is_err() {
                        return done(&mut reason, "send the recovery snapshot".into());
                    }
                    recovery_seq = Some(m.header.seq);
                }
            }
            (_, _, Some(seq)) => {
                if planned(seq).is_some() {
                    return done(&mut reason, "done".into());
                }
            }
            _ => return done(&mut reason, "unexpected state".into()),
        }
        ControlFlow::Continue(())
    })
    .expect("observe");
    let alive = planner.try_status().is_none();
    let exit = describe(planner.terminate(Duration::from_secs(5)));
    let out = planner.output();
    assert_eq!(reason, "done", "{out:#?}");
    assert!(alive, "the planner exited: {out:?}");
    assert_eq!(exit, "exit 0");
    let good = last_good.expect("a good snapshot").header.seq;
    let g = goal_seq.expect("a goal");
    let goal_path = rec
        .paths
        .iter()
        .find(|p| p.msg.goal_seq == g)
        .expect("goal path");
    assert_eq!(
        goal_path.msg.obstacles_seq, good,
        "the new goal was not planned on the last good snapshot"
    );
    assert_eq!(goal_path.msg.status, PATH_OK);
    assert!(
        rec.paths.iter().all(|p| p.msg.obstacles_seq < 1000),
        "a path planned on a rejected snapshot"
    );
    assert_once_per_kind("planner-daemon", &out, &bad);
}

fn path(seq: u64, stamp_ns: u64, to: Point2) -> PlannedPath {
    let mut m = PlannedPath::from_slice(Header { seq, stamp_ns }, &[Point2::new(0.0, 0.0), to])
        .expect("two waypoints fit");
    m.status = PATH_OK;
    m.algorithm = ALGORITHM_HHO_AVOA;
    m.goal_seq = 0;
    m.obstacles_stamp_ns = stamp_ns;
    m.state_stamp_ns = stamp_ns;
    m.cost = 5.0;
    m.length_m = 5.0;
    m.duration_s = 10.0;
    m
}

/// The corrupt paths, each leading somewhere else than the good one (south, not east).
fn bad_paths(good: &PlannedPath) -> Vec<(&'static str, PlannedPath)> {
    let now = now_ns();
    let south = Point2::new(0.0, -5.0);
    let bad = |seq: u64, f: fn(&mut PlannedPath)| {
        let mut m = path(seq, now, south);
        f(&mut m);
        m
    };
    let h = good.header;
    let back = |n: u64| path(h.seq - n, h.stamp_ns - n, south);
    vec![
        ("count_above_capacity", bad(1000, |m| m.count = 200)),
        ("non_finite", bad(1001, |m| m.waypoints[1][1] = f64::NAN)),
        (
            "non_finite",
            bad(1002, |m| m.waypoints[0][0] = f64::NEG_INFINITY),
        ),
        ("unknown_code", bad(1003, |m| m.status = 9)),
        ("unknown_code", bad(1004, |m| m.algorithm = 99)),
        ("negative", bad(1005, |m| m.length_m = -1.0)),
        ("too_few_waypoints", bad(1006, |m| m.count = 1)),
        (
            "future_stamp",
            bad(1007, |m| m.header.stamp_ns += 10_000_000_000),
        ),
        (
            "future_stamp",
            bad(1008, |m| m.obstacles_stamp_ns = u64::MAX),
        ),
        ("seq_regression", back(1)),
        ("duplicate", *good),
        ("duplicate", *good),
    ]
}

enum SimStep {
    /// Good paths every 200 ms until the robot drives on one.
    Warm,
    /// The bad paths were sent after the last good one: waiting for the STALE stop.
    Watch,
    /// A good path (seq) again: waiting for the robot to follow it.
    Recover(u64),
}

#[test]
fn simulator_rejects_bad_paths_once_per_kind_and_is_not_driven_by_them() {
    let dir = TempDir::new("e2e_badpath");
    let cfg = field(&dir, "e2e_badpath");
    let _machine = exclusive();
    let mut sim = start_daemon(&cfg, SIM, "info,robot_sim=debug");
    let config = iceoryx_config(cfg.prefix.as_deref()).expect("config");
    let node = open_node("bad-planner", &config).expect("node");
    let planner = Topic::<PlannedPath>::open(&node, &cfg.namespace).expect("topic");
    let east = Point2::new(5.0, 0.0);
    let mut good = path(0, now_ns(), east);
    let mut sent_good = 0;
    let mut last_sent = Instant::now() - Duration::from_secs(1);
    let mut bad = Vec::new();
    let mut step = SimStep::Warm;
    let (mut max_seq, mut min_y, mut stale_after_s) = (0, f64::INFINITY, f64::NAN);
    let started = Instant::now();
    let mut reason = String::from("timeout");
    let (_rec, _) = observe(&observer(&cfg, false), |rec, _| {
        if started.elapsed() > Duration::from_secs(30) {
            return ControlFlow::Break(());
        }
        let mut done = |why: String| {
            reason = why;
            ControlFlow::Break(())
        };
        let Some(state) = rec.last_state else {
            return ControlFlow::Continue(());
        };
        if state.path_seq != ipc_types::NO_SEQ {
            max_seq = max_seq.max(state.path_seq);
        }
        min_y = min_y.min(state.truth.y);
        match step {
            SimStep::Warm if moving(rec) && state.path_seq == good.header.seq => {
                bad = bad_paths(&good);
                if let Err(e) = send_one_by_one(&planner, &sim, &bad) {
                    return done(e);
                }
                step = SimStep::Watch;
            }
            SimStep::Warm => {
                if last_sent.elapsed() >= Duration::from_millis(200) {
                    good = path(sent_good, now_ns(), east);
                    if planner.send(&good).is_err() {
                        return done("send a good path".into());
                    }
                    sent_good += 1;
                    last_sent = Instant::now();
                }
            }
            SimStep::Watch => {
                let stop = rec.change_after(good.header.stamp_ns, |c| {
                    c.status & ROBOT_STOPPED_STALE != 0
                });
                if let Some(stop) = stop {
                    stale_after_s = secs(good.header.stamp_ns, stop.stamp_ns);
                    good = path(good.header.seq + 10, now_ns(), east);
                    if planner.send(&good).is_err() {
                        return done("send the recovery path".into());
                    }
                    step = SimStep::Recover(good.header.seq);
                } else if secs(good.header.stamp_ns, now_ns()) > 3.0 {
                    return done("no STALE stop 3 s after the last good path".into());
                }
            }
            SimStep::Recover(seq) => {
                if state.path_seq == seq && moving(rec) {
                    return done("done".into());
                }
            }
        }
        ControlFlow::Continue(())
    })
    .expect("observe");
    let alive = sim.try_status().is_none();
    let exit = describe(sim.terminate(Duration::from_secs(5)));
    let out = sim.output();
    assert_eq!(reason, "done", "{out:#?}");
    assert!(alive, "the simulator exited: {out:?}");
    assert_eq!(exit, "exit 0");
    assert!(
        max_seq < 1000,
        "the robot took a rejected path (path_seq {max_seq})"
    );
    assert!(min_y > -0.05, "the robot turned south to y = {min_y:.3}");
    println!(
        "FIGURE robot-sim: with only bad paths after the last good one, the robot stopped as \
         STALE {stale_after_s:.3} s after that good path's stamp"
    );
    assert!(
        stale_after_s <= 0.6 + 0.3,
        "stopped {stale_after_s:.3} s after"
    );
    assert_once_per_kind("robot-sim", &out, &bad);
}

/// issue 15: a goal outside the scenario's bounds (x = 10⁹, a goal in millimetres; then one just
/// outside) is rejected by the planner and the simulator — one WARN of kind `out_of_range`
/// each, the second at DEBUG, no "new goal" — and the last good goal is kept: a good goal
/// afterwards (same seq as the rejected one) is accepted at once.
#[test]
fn bad_messages_goal_outside_the_bounds_is_rejected_by_planner_and_simulator() {
    let dir = TempDir::new("e2e_badgoal");
    let cfg = field(&dir, "e2e_badgoal");
    let _machine = exclusive();
    let mut planner = start_daemon(&cfg, PLANNER, "info,planner_daemon=debug");
    let mut sim = start_daemon(&cfg, SIM, "info,robot_sim=debug");
    let config = iceoryx_config(cfg.prefix.as_deref()).expect("config");
    let node = open_node("bad-goals", &config).expect("node");
    let goals = Topic::<Goal>::open(&node, &cfg.namespace).expect("topic");
    let out_of_range = |l: &str| is_reject(l) && l.contains("kind=\"out_of_range\"");
    let mut failure = None;
    for (i, x) in [1e9, 10.5].into_iter().enumerate() {
        let goal = Goal::new(
            Header {
                seq: 1,
                stamp_ns: now_ns(),
            },
            Point2::new(x, 0.0),
        );
        if let Err(e) = goals.send(&goal) {
            failure = Some(format!("send: {e}"));
            break;
        }
        for d in [&planner, &sim] {
            if d.wait_for_lines(out_of_range, i + 1, Duration::from_secs(3)) < i + 1 {
                failure = Some(format!("{} did not reject the goal at x = {x}", d.name()));
            }
        }
    }
    let good = Goal::new(
        Header {
            seq: 1,
            stamp_ns: now_ns(),
        },
        Point2::new(3.0, 1.0),
    );
    goals.send(&good).expect("send the good goal");
    let planner_took = planner.wait_for_line("new goal", Duration::from_secs(3));
    let sim_took = sim.wait_for_line("new goal: new trip", Duration::from_secs(3));
    let alive = planner.try_status().is_none() && sim.try_status().is_none();
    let exits = [
        describe(planner.terminate(Duration::from_secs(5))),
        describe(sim.terminate(Duration::from_secs(5))),
    ];
    let (p_out, s_out) = (planner.output(), sim.output());
    assert_eq!(failure, None, "{p_out:#?}\n{s_out:#?}");
    assert!(alive, "a daemon exited: {p_out:?} {s_out:?}");
    assert_eq!(exits, ["exit 0", "exit 0"]);
    for (name, out) in [("planner-daemon", &p_out), ("robot-sim", &s_out)] {
        let (warns, all) = reject_lines(out, "out_of_range");
        assert_eq!((warns, all), (1, 2), "{name}: {out:#?}");
        let warn = out
            .iter()
            .find(|l| out_of_range(l) && l.contains(" WARN "))
            .expect("the WARN line");
        assert!(
            warn.contains("1000000000") && warn.contains("[-10, 10]"),
            "{warn}"
        );
        let new_goals: Vec<_> = out.iter().filter(|l| l.contains("new goal")).collect();
        assert_eq!(
            new_goals.len(),
            1,
            "{name}: only the good goal: {new_goals:?}"
        );
        assert!(new_goals[0].contains('3'), "{new_goals:?}");
    }
    assert!(planner_took && sim_took, "the good goal was not taken");
    println!("FIGURE out-of-bounds goals: 2 sent, each daemon 1 WARN + 1 DEBUG, good goal taken");
}
