//! The goal walled in by a ring of overlapping discs: the planner says so with a standoff
//! path (`PATH_STANDOFF`, reason `PATH_REASON_GOAL_WALLED_IN`) to the reachable free point
//! nearest the goal, outside the ring; the robot drives there and waits (`ROBOT_WAITING`);
//! the planner plans once per snapshot instead of spinning; a goal outside the ring is
//! planned for and reached, and once the ring opens (the feed is replaced by one whose ring
//! has a gap) the walled-in goal is reached too.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use ipc_types::{
    PATH_OK, PATH_REASON_GOAL_WALLED_IN, PATH_STANDOFF, Point2, ROBOT_WAITING, now_ns,
};
use tools::observer::Record;
use tools::proc::{Proc, cpu_seconds};

use crate::faults::secs;
use crate::support::{TempDir, isolated, run_scripted, scenario_text};

const FEED: usize = 0;
const PLANNER: usize = 1;

/// The ring's centre (also the scenario goal) and the robot's start.
const CENTRE: [f64; 2] = [3.0, 0.0];
const START: [f64; 2] = [0.0, 0.0];
/// A goal outside the ring, clear of it.
const OUTSIDE: Point2 = Point2 { x: 0.0, y: 1.5 };
/// How long the planner's CPU use is measured while the goal is walled in.
const CPU_WINDOW: Duration = Duration::from_secs(3);
/// The bound on the planner's CPU share while walled in (50 ms budget per 200 ms snapshot).
const CPU_MAX: f64 = 0.6;

/// Ten discs of radius 0.6 m on a circle of radius 1.5 m around [`CENTRE`] (neighbours
/// overlap by 0.27 m), without the ones at the indices in `gap` (disc k sits at k·36°).
fn ring(gap: &[usize]) -> Vec<[f64; 3]> {
    (0..10)
        .filter(|k| !gap.contains(k))
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 10.0;
            [CENTRE[0] + 1.5 * a.cos(), CENTRE[1] + 1.5 * a.sin(), 0.6]
        })
        .collect()
}

enum Step {
    /// Waiting for the robot to wait at the end of a standoff path.
    Walled,
    /// Measuring the planner's CPU from (instant, cpu seconds, paths, snapshots).
    Cpu(Instant, f64, usize, usize),
    /// Driving to the goal outside the ring.
    Outside(u64),
    /// The ring's goal again (seq), still walled: waiting for a standoff path for it.
    Again(u64),
    /// The ring opened at (ns): waiting for PATH_OK for goal seq and arrival.
    Opened(u64, u64),
}

fn path_for(rec: &Record, goal_seq: u64, status: u32) -> Option<&tools::observer::PathSeen> {
    rec.paths
        .iter()
        .find(|p| p.msg.goal_seq == goal_seq && p.msg.status == status)
}

fn reached(rec: &Record, goal_seq: u64) -> bool {
    rec.reached() && rec.last_state.is_some_and(|s| s.goal_seq == goal_seq)
}

#[test]
fn walled_in_goal_gives_a_standoff_the_robot_waits_and_planning_resumes_when_the_way_opens() {
    let dir = TempDir::new("e2e_walled");
    let walled = dir.write(
        "walled.toml",
        &scenario_text("walled", START, CENTRE, &ring(&[]), None),
    );
    // Without the discs at 180° and 216° the gap is 0.63 m wide between inflated discs.
    let opened = dir.write(
        "opened.toml",
        &scenario_text("opened", START, CENTRE, &ring(&[5, 6]), None),
    );
    let mut cfg = isolated("paper-static.toml", "e2e_walled");
    cfg.scenario = walled;
    let mut open_cfg = cfg.clone();
    open_cfg.scenario = opened;
    let mut figures: Vec<String> = Vec::new();
    let mut cpu_share = f64::NAN;
    let mut step = Step::Walled;
    let run = run_scripted(
        &cfg,
        true,
        Duration::from_secs(90),
        |system, rec, control| {
            let fail = |e: String| ControlFlow::Break(e);
            match step {
                Step::Walled => {
                    let Some(p) = path_for(rec, 0, PATH_STANDOFF) else {
                        return ControlFlow::Continue(());
                    };
                    if p.msg.reason != PATH_REASON_GOAL_WALLED_IN {
                        return fail(format!("standoff for reason {}", p.msg.reason));
                    }
                    let end = p.msg.points().last().unwrap_or_default();
                    let c = Point2::new(CENTRE[0], CENTRE[1]);
                    if end.dist(c) < 1.5 + 0.6 || end.dist(c) > 1.5 + 0.6 + 1.5 {
                        return fail(format!("the standoff {end:?} is not just outside the ring"));
                    }
                    let waiting = rec
                        .last_state
                        .is_some_and(|s| s.path_seq >= p.msg.header.seq && s.has(ROBOT_WAITING));
                    if waiting {
                        let pid = system.procs[PLANNER].pid();
                        let cpu = cpu_seconds(pid).unwrap_or(f64::NAN);
                        step = Step::Cpu(Instant::now(), cpu, rec.paths.len(), rec.snapshots.len());
                    }
                }
                Step::Cpu(t0, cpu0, paths0, snaps0) => {
                    if t0.elapsed() < CPU_WINDOW {
                        return ControlFlow::Continue(());
                    }
                    let cpu1 = cpu_seconds(system.procs[PLANNER].pid()).unwrap_or(f64::NAN);
                    cpu_share = (cpu1 - cpu0) / t0.elapsed().as_secs_f64();
                    let paths = rec.paths.len() - paths0;
                    let snaps = rec.snapshots.len() - snaps0;
                    figures.push(format!(
                        "walled in: planner CPU {:.1} % of a core over {CPU_WINDOW:?}, {paths} \
                     STANDOFF paths for {snaps} snapshots",
                        cpu_share * 100.0
                    ));
                    if paths > snaps + 1 {
                        return fail(format!(
                            "{paths} paths for {snaps} snapshots: not once per snapshot"
                        ));
                    }
                    if rec.paths[paths0..]
                        .iter()
                        .any(|p| p.msg.status != PATH_STANDOFF)
                    {
                        return fail("a path other than STANDOFF while walled in".into());
                    }
                    let s = rec.last_state.expect("a state");
                    if !s.has(ROBOT_WAITING) {
                        return fail("the robot stopped waiting while walled in".into());
                    }
                    match control.send_goal(OUTSIDE) {
                        Ok(seq) => step = Step::Outside(seq),
                        Err(e) => return fail(format!("{e:#}")),
                    }
                }
                Step::Outside(seq) => {
                    if reached(rec, seq) {
                        if path_for(rec, seq, PATH_OK).is_none() {
                            return fail("reached the outside goal without a PATH_OK path".into());
                        }
                        let c = Point2::new(CENTRE[0], CENTRE[1]);
                        match control.send_goal(c) {
                            Ok(seq) => step = Step::Again(seq),
                            Err(e) => return fail(format!("{e:#}")),
                        }
                    }
                }
                Step::Again(seq) => {
                    if path_for(rec, seq, PATH_STANDOFF).is_some() {
                        // The way opens: the feed now publishes the ring with a gap.
                        let open_ns = now_ns();
                        system.procs[FEED].terminate(Duration::from_secs(3));
                        let feed = Proc::spawn("obstacle-feed", open_cfg.command(FEED), cfg.echo);
                        match feed {
                            Ok(p) => system.procs[FEED] = p,
                            Err(e) => return fail(format!("spawn the opened feed: {e}")),
                        }
                        if !system.procs[FEED].wait_for_line("ready", Duration::from_secs(20)) {
                            return fail("the opened feed did not say ready".into());
                        }
                        step = Step::Opened(seq, open_ns);
                    } else if path_for(rec, seq, PATH_OK).is_some() {
                        return fail("PATH_OK for the walled-in goal".into());
                    }
                }
                Step::Opened(seq, open_ns) => {
                    if reached(rec, seq) {
                        let ok = rec.paths.iter().find(|p| {
                            p.msg.goal_seq == seq
                                && p.msg.status == PATH_OK
                                && p.msg.obstacles_stamp_ns > open_ns
                        });
                        let Some(ok) = ok else {
                            return fail(
                                "reached without a PATH_OK path on the opened ring".into(),
                            );
                        };
                        figures.push(format!(
                            "ring opened: first PATH_OK {:.3} s after the feed was replaced",
                            secs(open_ns, ok.msg.header.stamp_ns)
                        ));
                        return ControlFlow::Break("reached".into());
                    }
                }
            }
            ControlFlow::Continue(())
        },
    );
    for f in &figures {
        println!("FIGURE {f}");
    }
    assert_eq!(run.reason, "reached", "{figures:?}");
    assert!(
        cpu_share < CPU_MAX,
        "planner used {:.0} % of a core while walled in",
        cpu_share * 100.0
    );
    for (name, exit) in &run.exits {
        assert_eq!(exit, "exit 0", "{name}");
    }
    let state = run.record.last_state.expect("a state");
    assert_eq!(state.collisions, 0, "ground-truth collisions");
}
