//! Faults the system must survive, over the real binaries, each run in its own iceoryx2
//! domain: a daemon killed with SIGKILL while the robot moves, then restarted; the obstacle
//! feed paused (SIGSTOP) and resumed (SIGCONT); 21 kill/restart cycles that must not leave a
//! growing set of shared-memory files. (The walled-in goal is in `walled.rs`.)
//!
//! Each test prints the figures it measured as `FIGURE ...` lines (run with
//! `-- --nocapture` to see them); `docs/reliability.md` quotes them.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use ipc_types::{PATH_OK, PATH_STALE, ROBOT_REACHED, ROBOT_STOPPED_STALE, now_ns};
use tools::observer::{Record, STOPPED_BITS, StatusChange};
use tools::proc::{describe, unique_name};
use tools::system::System;

use crate::support::{Scripted, iox_entries, isolated, run_scripted};

/// The paper scenarios' stale-path age: 3 obstacle periods of 0.2 s.
const STALE_AGE_S: f64 = 0.6;
/// Scheduling slack on top of the stale age (the 20 ms simulator tick, a loaded machine).
const STOP_SLACK_S: f64 = 0.3;
/// How long a restarted daemon may take until the robot follows a path again.
const REJOIN_MAX_S: f64 = 5.0;

const FEED: usize = 0;
const PLANNER: usize = 1;
const SIM: usize = 2;
const NAMES: [&str; 3] = ["obstacle-feed", "planner-daemon", "robot-sim"];

/// Seconds from `from_ns` to `to_ns` (0 when `to_ns` is earlier).
pub fn secs(from_ns: u64, to_ns: u64) -> f64 {
    to_ns.saturating_sub(from_ns) as f64 * 1e-9
}

/// True while the robot follows a path and actually moves.
pub fn moving(rec: &Record) -> bool {
    rec.last_state
        .is_some_and(|s| s.status & (STOPPED_BITS | ROBOT_REACHED) == 0 && s.v_mps > 0.05)
}

/// Tracks "the robot has been moving for at least `hold`" across ticks.
#[derive(Debug, Default)]
struct MovingFor(Option<Instant>);

impl MovingFor {
    fn held(&mut self, rec: &Record, hold: Duration) -> bool {
        if moving(rec) {
            self.0.get_or_insert_with(Instant::now).elapsed() >= hold
        } else {
            self.0 = None;
            false
        }
    }
}

/// The stamp of the last path published before `t_ns`.
fn last_path_before(rec: &Record, t_ns: u64) -> Option<u64> {
    rec.paths
        .iter()
        .map(|p| p.msg.header.stamp_ns)
        .filter(|&s| s < t_ns)
        .max()
}

/// Sends SIGKILL to daemon `i` and reaps it; `Err` when it did not die by that signal.
fn kill_9(system: &mut System, i: usize) -> Result<u64, String> {
    let kill_ns = now_ns();
    system.procs[i].signal(libc::SIGKILL);
    match system.procs[i].wait_timeout(Duration::from_secs(2)) {
        Some(s) if describe(s) == "killed by signal 9" => Ok(kill_ns),
        other => Err(format!("{} after SIGKILL: {other:?}", NAMES[i])),
    }
}

/// `Err` naming the first daemon other than `down` that is no longer running.
fn others_alive(system: &mut System, down: usize) -> Result<(), String> {
    for (j, p) in system.procs.iter_mut().enumerate() {
        if j != down
            && let Some(s) = p.try_status()
        {
            return Err(format!(
                "{} exited ({}) while {} was down",
                NAMES[j],
                describe(s),
                NAMES[down]
            ));
        }
    }
    Ok(())
}

fn assert_clean_exits(run: &Scripted) {
    for (name, exit) in &run.exits {
        assert_eq!(exit, "exit 0", "{name} did not exit 0 on SIGTERM");
    }
    for (i, out) in run.outputs.iter().enumerate() {
        assert!(
            !out.iter().any(|l| l.contains("panicked")),
            "{} panicked: {out:?}",
            NAMES[i]
        );
    }
}

/// What one SIGKILL of one daemon showed.
#[derive(Debug, Clone, Copy)]
struct Kill {
    daemon: usize,
    /// SIGKILL → first stopped robot state (feed and planner kills).
    stop_s: Option<f64>,
    /// Age of the last path published before the kill, at that stopped state.
    path_age_s: Option<f64>,
    /// Paths published while the simulator was down (simulator kill).
    paths_while_down: usize,
    /// Restart → "ready".
    ready_s: f64,
    /// Restart → the robot follows a path again.
    rejoin_s: f64,
}

enum KillStep {
    Settle(usize, MovingFor),
    Down(usize, u64),
    Rejoin(usize, u64, Kill),
    Arrive,
}

/// How long the simulator stays down (no robot states) before it is restarted.
const SIM_DOWN: Duration = Duration::from_secs(1);

impl KillStep {
    /// Advances the script one tick; `kills` collects the figures.
    fn tick(
        &mut self,
        system: &mut System,
        rec: &Record,
        order: &[usize],
        kills: &mut Vec<Kill>,
    ) -> ControlFlow<String> {
        let fail = |e: String| ControlFlow::Break(e);
        match self {
            KillStep::Settle(target, moving_for) => {
                if moving_for.held(rec, Duration::from_millis(1200)) {
                    let target = *target;
                    match kill_9(system, target) {
                        Ok(kill_ns) => *self = KillStep::Down(target, kill_ns),
                        Err(e) => return fail(e),
                    }
                }
            }
            KillStep::Down(target, kill_ns) => {
                let (target, kill_ns) = (*target, *kill_ns);
                if let Err(e) = others_alive(system, target) {
                    return fail(e);
                }
                let mut kill = Kill {
                    daemon: target,
                    stop_s: None,
                    path_age_s: None,
                    paths_while_down: 0,
                    ready_s: 0.0,
                    rejoin_s: 0.0,
                };
                if target == SIM {
                    if secs(kill_ns, now_ns()) < SIM_DOWN.as_secs_f64() {
                        return ControlFlow::Continue(());
                    }
                    if rec.last_state.is_some_and(|s| s.header.stamp_ns > kill_ns) {
                        return fail("a robot state stamped after the simulator's kill".into());
                    }
                    kill.paths_while_down =
                        rec.paths.iter().filter(|p| p.recv_ns > kill_ns).count();
                } else {
                    let Some(stop) = rec.change_after(kill_ns, StatusChange::stopped) else {
                        if secs(kill_ns, now_ns()) > 5.0 {
                            return fail(format!("robot still moving 5 s after {}", NAMES[target]));
                        }
                        return ControlFlow::Continue(());
                    };
                    if stop.status & ROBOT_STOPPED_STALE == 0 {
                        return fail(format!("stopped with status {:#x}, not STALE", stop.status));
                    }
                    kill.stop_s = Some(secs(kill_ns, stop.stamp_ns));
                    kill.path_age_s =
                        last_path_before(rec, kill_ns).map(|stamp| secs(stamp, stop.stamp_ns));
                }
                let spawn_ns = now_ns();
                if let Err(e) = system.spawn(target) {
                    return fail(format!("restart of {}: {e:#}", NAMES[target]));
                }
                kill.ready_s = secs(spawn_ns, now_ns());
                *self = KillStep::Rejoin(target, spawn_ns, kill);
            }
            KillStep::Rejoin(target, spawn_ns, kill) => {
                let Some(c) = rec.change_after(*spawn_ns, StatusChange::following) else {
                    if secs(*spawn_ns, now_ns()) > 10.0 {
                        return fail(format!("no following state 10 s after {}", NAMES[*target]));
                    }
                    return ControlFlow::Continue(());
                };
                kill.rejoin_s = secs(*spawn_ns, c.stamp_ns);
                kills.push(*kill);
                *self = match order.get(kills.len()) {
                    Some(&next) => KillStep::Settle(next, MovingFor::default()),
                    None => KillStep::Arrive,
                };
            }
            KillStep::Arrive => {
                if rec.reached() {
                    return ControlFlow::Break("reached".into());
                }
            }
        }
        ControlFlow::Continue(())
    }
}

#[test]
fn kill_9_of_each_daemon_stops_the_robot_and_the_restarted_daemon_rejoins() {
    let cfg = isolated("paper-static.toml", "e2e_kill");
    // The simulator first: a restarted simulator starts the trip again from the start.
    let order = [SIM, FEED, PLANNER];
    let mut kills = Vec::new();
    let mut step = KillStep::Settle(order[0], MovingFor::default());
    let run = run_scripted(&cfg, false, Duration::from_secs(100), |system, rec, _| {
        step.tick(system, rec, &order, &mut kills)
    });
    for k in &kills {
        println!(
            "FIGURE kill-9 {}: robot stopped {} s after the kill (last path {} s old); {} paths \
             published while down; restarted daemon ready in {:.3} s; robot following again \
             {:.3} s after the restart",
            NAMES[k.daemon],
            k.stop_s.map_or("-".into(), |s| format!("{s:.3}")),
            k.path_age_s.map_or("-".into(), |s| format!("{s:.3}")),
            k.paths_while_down,
            k.ready_s,
            k.rejoin_s
        );
    }
    assert_eq!(run.reason, "reached", "kills so far: {kills:?}");
    assert_eq!(kills.len(), 3);
    for k in &kills {
        if let Some(age_s) = k.path_age_s {
            assert!(
                age_s <= STALE_AGE_S + STOP_SLACK_S,
                "{}: the robot stopped on a path {age_s:.3} s old",
                NAMES[k.daemon]
            );
        }
        if let Some(stop_s) = k.stop_s {
            assert!(
                stop_s <= STALE_AGE_S + STOP_SLACK_S,
                "{}: the robot stopped {stop_s:.3} s after the kill",
                NAMES[k.daemon]
            );
        }
        assert!(k.rejoin_s <= REJOIN_MAX_S, "{k:?}");
    }
    assert_clean_exits(&run);
    let state = run.record.last_state.expect("a robot state");
    assert_eq!(state.collisions, 0, "ground-truth collisions");
    assert_eq!(run.record.rejected, 0, "invalid messages on the topics");
    crate::support::write_figures(
        "kill_9_of_each_daemon",
        serde_json::json!(
            kills
                .iter()
                .map(|k| serde_json::json!({
                    "daemon": NAMES[k.daemon],
                    "robot_stopped_after_s": k.stop_s,
                    "last_path_age_at_stop_s": k.path_age_s,
                    "paths_published_while_down": k.paths_while_down,
                    "restarted_daemon_ready_s": k.ready_s,
                    "robot_following_again_after_restart_s": k.rejoin_s,
                }))
                .collect::<Vec<_>>()
        ),
    );
}

enum PauseStep {
    Settle(MovingFor),
    Paused(u64),
    Resumed { stop_ns: u64, cont_ns: u64 },
    Arrive,
}

#[test]
fn paused_feed_marks_the_path_stale_stops_the_robot_and_both_recover() {
    let cfg = isolated("paper-static.toml", "e2e_pause");
    let mut step = PauseStep::Settle(MovingFor::default());
    let mut figures = Vec::new();
    let pause = Duration::from_secs(2);
    let run = run_scripted(&cfg, false, Duration::from_secs(80), |system, rec, _| {
        let fail = |e: &str| ControlFlow::Break(e.to_string());
        match &mut step {
            PauseStep::Settle(moving_for) => {
                if moving_for.held(rec, Duration::from_millis(1500)) {
                    let stop_ns = now_ns();
                    system.procs[FEED].signal(libc::SIGSTOP);
                    step = PauseStep::Paused(stop_ns);
                }
            }
            PauseStep::Paused(stop_ns) => {
                let stop_ns = *stop_ns;
                if secs(stop_ns, now_ns()) < pause.as_secs_f64() {
                    return ControlFlow::Continue(());
                }
                let Some(stale) = rec
                    .paths
                    .iter()
                    .find(|p| p.recv_ns > stop_ns && p.msg.status == PATH_STALE)
                else {
                    return fail("no PATH_STALE path while the feed was paused");
                };
                let Some(stop) = rec.change_after(stop_ns, StatusChange::stopped) else {
                    return fail("the robot did not stop while the feed was paused");
                };
                if stop.status & ROBOT_STOPPED_STALE == 0 {
                    return fail("the robot stopped, but not as STALE");
                }
                // Planned on a snapshot that arrived before the pause: at most one budget late.
                let late_ok = rec.paths.iter().any(|p| {
                    p.msg.status == PATH_OK && p.msg.header.stamp_ns > stop_ns + 200_000_000
                });
                if late_ok {
                    return fail("a PATH_OK path was published while the feed was paused");
                }
                figures.push((
                    "SIGSTOP → PATH_STALE published",
                    secs(stop_ns, stale.msg.header.stamp_ns),
                ));
                figures.push((
                    "SIGSTOP → robot stopped (STALE)",
                    secs(stop_ns, stop.stamp_ns),
                ));
                let last_ok = rec
                    .paths
                    .iter()
                    .filter(|p| p.msg.status == PATH_OK && p.msg.header.stamp_ns < stop.stamp_ns)
                    .map(|p| p.msg.header.stamp_ns)
                    .max();
                if let Some(t) = last_ok {
                    figures.push((
                        "age of the last PATH_OK path at the stop",
                        secs(t, stop.stamp_ns),
                    ));
                }
                let cont_ns = now_ns();
                system.procs[FEED].signal(libc::SIGCONT);
                step = PauseStep::Resumed { stop_ns, cont_ns };
            }
            PauseStep::Resumed { stop_ns, cont_ns } => {
                let (stop_ns, cont_ns) = (*stop_ns, *cont_ns);
                let path = rec
                    .paths
                    .iter()
                    .find(|p| p.msg.status == PATH_OK && p.msg.obstacles_stamp_ns > cont_ns);
                let following = rec.change_after(cont_ns, StatusChange::following);
                if let (Some(path), Some(following)) = (path, following) {
                    figures.push((
                        "SIGCONT → fresh PATH_OK",
                        secs(cont_ns, path.msg.header.stamp_ns),
                    ));
                    figures.push((
                        "SIGCONT → robot following",
                        secs(cont_ns, following.stamp_ns),
                    ));
                    figures.push((
                        "SIGSTOP → robot following again",
                        secs(stop_ns, following.stamp_ns),
                    ));
                    step = PauseStep::Arrive;
                } else if secs(cont_ns, now_ns()) > 10.0 {
                    return fail("no recovery 10 s after SIGCONT");
                }
            }
            PauseStep::Arrive => {
                if rec.reached() {
                    return ControlFlow::Break("reached".into());
                }
            }
        }
        ControlFlow::Continue(())
    });
    for (what, s) in &figures {
        println!("FIGURE feed paused for {pause:?}: {what} {s:.3} s");
    }
    assert_eq!(run.reason, "reached", "figures so far: {figures:?}");
    let stopped = figures[1].1;
    assert!(
        stopped <= STALE_AGE_S + STOP_SLACK_S,
        "the robot stopped {stopped:.3} s after SIGSTOP"
    );
    assert_clean_exits(&run);
    let planner = &run.outputs[PLANNER];
    let count = |needle: &str| planner.iter().filter(|l| l.contains(needle)).count();
    assert_eq!(count("no obstacle snapshot in time"), 1, "{planner:?}");
    assert_eq!(count("obstacle snapshots are back"), 1, "{planner:?}");
    assert_eq!(run.record.rejected, 0);
    crate::support::write_figures(
        "paused_feed",
        serde_json::json!({
            "pause_s": pause.as_secs_f64(),
            "after_s": figures.iter().map(|(what, s)| (what.to_string(), serde_json::json!(*s)))
                .collect::<serde_json::Map<String, serde_json::Value>>(),
        }),
    );
}

/// Cycles of SIGKILL and restart, rotating over the three daemons.
const CYCLES: usize = 21;

#[test]
fn kill_restart_cycles_leave_no_growing_set_of_shared_memory_files() {
    let mut cfg = isolated("paper-static.toml", "e2e_cycles");
    // `z` ends the prefix so that it matches no other prefix of this run (`_1z` vs `_12z`).
    let prefix = format!("{}z", unique_name("iox_cycles"));
    cfg.prefix = Some(prefix.clone());
    let order = [SIM, FEED, PLANNER];
    let mut counts: Vec<usize> = Vec::new();
    let mut cycle_s: Vec<f64> = Vec::new();
    // (daemon restarted, when it was killed) of the cycle under way.
    let mut pending: Option<(usize, u64)> = None;
    let run = run_scripted(&cfg, false, Duration::from_secs(90), |system, rec, _| {
        if let Some((target, spawn_ns)) = pending {
            // Restarted: wait for one message from it.
            let heard = match target {
                FEED => rec.snapshots.last().is_some_and(|s| s.stamp_ns > spawn_ns),
                PLANNER => rec
                    .paths
                    .last()
                    .is_some_and(|p| p.msg.header.stamp_ns > spawn_ns),
                _ => rec.last_state.is_some_and(|s| s.header.stamp_ns > spawn_ns),
            };
            if !heard {
                if secs(spawn_ns, now_ns()) > 10.0 {
                    return ControlFlow::Break(format!("no message from {}", NAMES[target]));
                }
                return ControlFlow::Continue(());
            }
            cycle_s.push(secs(spawn_ns, now_ns()));
            counts.push(iox_entries(&prefix).len());
            pending = None;
            if counts.len() == CYCLES {
                return ControlFlow::Break("done".into());
            }
        }
        if rec.paths.is_empty() || rec.last_state.is_none() {
            return ControlFlow::Continue(()); // the first cycle waits for a running system
        }
        let target = order[counts.len() % order.len()];
        if let Err(e) = kill_9(system, target) {
            return ControlFlow::Break(e);
        }
        let spawn_ns = now_ns();
        if let Err(e) = system.spawn(target) {
            return ControlFlow::Break(format!("restart of {}: {e:#}", NAMES[target]));
        }
        pending = Some((target, spawn_ns));
        ControlFlow::Continue(())
    });
    let left = iox_entries(&prefix);
    let mean_cycle_s = cycle_s.iter().sum::<f64>() / cycle_s.len().max(1) as f64;
    println!(
        "FIGURE {} kill-9/restart cycles: iceoryx2 entries after each cycle {counts:?}; \
         {} left after the final SIGTERM; restart → first message {mean_cycle_s:.3} s on average",
        counts.len(),
        left.len()
    );
    assert_eq!(run.reason, "done", "counts so far: {counts:?}");
    // The count jitters by a few entries with the timing of the dead node's cleanup (a
    // restarted node's files present or not yet, 113-116 here); a leak grows it by at least
    // one per cycle, 20 over the run. So the typical (median) count of the last seven cycles
    // must not exceed the largest of the first seven.
    let median = |c: &[usize]| {
        let mut c = c.to_vec();
        c.sort_unstable();
        c[c.len() / 2]
    };
    let early = counts[..7].iter().copied().max().unwrap_or(0);
    let late = median(&counts[counts.len() - 7..]);
    assert!(
        late <= early,
        "entries grew from at most {early} (cycles 1-7) to a median of {late} (last 7 cycles): {counts:?}"
    );
    assert_clean_exits(&run);
    // After a clean shutdown only the per-prefix management file may stay.
    let stray: Vec<&String> = left
        .iter()
        .filter(|f| !f.ends_with(".global_mgmt"))
        .collect();
    assert!(stray.is_empty(), "left behind: {stray:?}");
    crate::support::write_figures(
        "kill_restart_cycles",
        serde_json::json!({
            "cycles": counts.len(),
            "iceoryx2_entries_after_each_cycle": counts,
            "left_after_final_sigterm": left.len(),
            "mean_restart_to_first_message_s": mean_cycle_s,
        }),
    );
}

/// True while `pid` exists and is not a zombie.
fn running(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rfind(')')
                .map(|i| s[i + 1..].trim_start().starts_with('Z'))
        })
        .is_some_and(|zombie| !zombie)
}

#[test]
fn killed_launch_leaves_no_daemons_behind() {
    let mut cmd = std::process::Command::new(tools::proc::bin("launch"));
    cmd.arg("--scenario")
        .arg(crate::support::scenario("paper-static.toml"))
        .args(["--verbose", "--timeout-s", "60"])
        .args(["--namespace", &unique_name("e2e_orphans")])
        .args(["--iox-prefix", &unique_name("iox_orphans")])
        // Under cargo, `launch` first rebuilds the daemons, which may take longer than the
        // start-up bound below; their age does not matter here.
        .env_remove("CARGO");
    let _machine = crate::support::exclusive();
    let launch = tools::proc::Proc::spawn("launch", cmd, false).expect("spawn launch");
    let ready = launch.wait_for_lines(|l| l.contains("ready"), 3, Duration::from_secs(30));
    assert_eq!(ready, 3, "the daemons did not start: {:?}", launch.output());
    let pid = launch.pid();
    let children: Vec<u32> = std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children"))
        .expect("the children of launch")
        .split_whitespace()
        .filter_map(|c| c.parse().ok())
        .collect();
    assert_eq!(children.len(), 3, "{children:?}");
    let kill_ns = now_ns();
    launch.signal(libc::SIGKILL);
    let deadline = Instant::now() + Duration::from_secs(5);
    while children.iter().any(|&c| running(c)) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    let left: Vec<u32> = children.iter().copied().filter(|&c| running(c)).collect();
    for &c in &left {
        tools::proc::signal_pid(c, libc::SIGKILL); // do not leave them behind either way
    }
    let gone_s = secs(kill_ns, now_ns());
    println!("FIGURE kill -9 launch: its 3 daemons gone {gone_s:.3} s later");
    assert!(
        left.is_empty(),
        "daemons still running after launch died: {left:?}"
    );
    crate::support::write_figures(
        "killed_launch",
        serde_json::json!({ "daemons_gone_after_s": gone_s, "left_running": left.len() }),
    );
}
