use ipc_types::{
    Header, PATH_EVADE, PATH_OK, PATH_PHASE_EARLY, PATH_REASON_HELD, PATH_STANDOFF, PATH_UNSAFE,
    PlannedPath,
};

use super::*;

const MS: u64 = 1_000_000;

fn snap(seq: u64, at_ms: u64) -> SnapshotSeen {
    SnapshotSeen {
        seq,
        stamp_ns: at_ms * MS,
        recv_ns: at_ms * MS + 10_000,
    }
}

/// A path planned on `(seq, at_ms)` in `planning_ms` (budget 50 ms), published at `pub_ms`.
fn path(seq: u64, snap_ms: u64, pub_ms: u64, planning_ms: u64) -> PathSeen {
    let mut msg = PlannedPath {
        header: Header {
            seq: 0,
            stamp_ns: pub_ms * MS,
        },
        ..PlannedPath::default()
    };
    msg.obstacles_seq = seq;
    msg.obstacles_stamp_ns = snap_ms * MS;
    msg.planning_ns = planning_ms * MS;
    msg.budget_ns = 50 * MS;
    msg.status = PATH_OK;
    msg.goal_seq = 0;
    PathSeen {
        msg,
        recv_ns: pub_ms * MS + 10_000,
    }
}

#[test]
fn every_snapshot_planned_in_time() {
    let mut f = Figures::new(0, 1000 * MS);
    let snaps: Vec<_> = (0..10).map(|i| snap(i, 200 * i)).collect();
    let paths: Vec<_> = (0..10)
        .map(|i| path(i, 200 * i, 200 * i + 51, 50))
        .collect();
    // Delivered out of order: the figures sort by publish stamp.
    f.ingest(&[], &paths);
    f.ingest(&snaps, &[]);
    f.process_until(u64::MAX);
    assert_eq!((f.snapshots, f.planned, f.missed()), (10, 10, 0));
    assert_eq!(
        (f.paths, f.stale_paths, f.overruns, f.extra_replans),
        (10, 0, 0, 0)
    );
    assert_eq!(f.latency_us.len(), 10);
    assert_eq!(f.latency_us.max() / 1000, 51);
    assert_eq!(f.planned_pct(), 100.0);
    assert_eq!(f.series.max_ms().len(), 2);
    assert!((f.series.max_ms()[0].1 - 51.0).abs() < 0.1);
    assert_eq!(f.budget_ns, 50 * MS);
}

#[test]
fn busy_planner_supersedes_idle_planner_skips() {
    let mut f = Figures::new(0, 1000 * MS);
    // Start-up snapshot 0 never planned: not counted.
    // 1 planned; 2 and 3 come while it plans (ends at 180) -> 3 planned, 2 superseded.
    // 4 comes while idle, 5 later: the planner plans 5 only -> 4 skipped.
    let snaps = [
        snap(0, 0),
        snap(1, 100),
        snap(2, 150),
        snap(3, 170),
        snap(4, 300),
        snap(5, 400),
        snap(6, 900),
    ];
    let paths = [
        path(1, 100, 180, 80),
        path(3, 170, 240, 60),
        path(5, 400, 460, 60),
        path(5, 400, 520, 55), // replanned on the same snapshot
    ];
    f.ingest(&snaps, &paths);
    f.process_until(u64::MAX);
    assert_eq!(f.startup_snapshots, 1);
    assert_eq!((f.planned, f.superseded, f.skipped), (3, 1, 1));
    assert_eq!(f.snapshots, 5);
    assert_eq!(f.pending_at_end(), 1, "snapshot 6 is still pending");
    assert_eq!(f.extra_replans, 1);
    assert_eq!(f.latency_us.len(), 3);
    // Path on 1 published at 180 while 2 and 3 were out: stale, 2 behind.
    assert_eq!((f.stale_paths, f.stale_max_behind), (1, 2));
    // Every path is over the 50 ms budget (80, 60, 60, 55 ms).
    assert_eq!(f.overruns, 4);
    assert_eq!(f.overrun_us.max() / 1000, 30);
    assert!((f.planned_pct() - 60.0).abs() < 1e-9);
}

#[test]
fn hold_back_keeps_late_messages_in_place() {
    let mut f = Figures::new(0, 1000 * MS);
    f.ingest(&[snap(1, 0)], &[path(1, 0, 50, 50)]);
    f.process_until(40 * MS);
    assert_eq!(f.paths, 0, "the path is after the cutoff");
    // Snapshot 2 arrives late although it was published before the path.
    f.ingest(&[snap(2, 30)], &[]);
    f.process_until(u64::MAX);
    assert_eq!(f.stale_paths, 1);
    assert_eq!(f.pending_at_end(), 1);
    assert_eq!(f.planned, 1);
}

#[test]
fn unsafe_paths_and_repeats_are_counted() {
    let mut f = Figures::new(0, 1000 * MS);
    let mut bad = path(1, 0, 40, 40);
    bad.msg.status = PATH_UNSAFE;
    f.ingest(&[snap(1, 0), snap(1, 0)], &[bad]);
    f.process_until(u64::MAX);
    assert_eq!(f.paths_not_ok, 1);
    assert_eq!(f.planned, 1);
    assert_eq!(f.snapshots, 1, "the repeated snapshot counts once");
    assert_eq!(f.overruns, 0);
}

#[test]
fn a_new_goal_path_is_no_latency_and_idle_snapshots_are_not_missed() {
    let mut f = Figures::new(0, 1000 * MS);
    let mut to_new_goal = path(3, 400, 450, 45);
    to_new_goal.msg.goal_seq = 1;
    let mut again = path(3, 400, 520, 50);
    again.msg.goal_seq = 1;
    let mut next = path(4, 600, 640, 40);
    next.msg.goal_seq = 1;
    // 1 planned; the robot reaches its goal, the planner idles through 2; the new goal
    // comes at 410 and is planned on 3 (latency 50 ms would be the wait, not replanning).
    f.ingest(
        &[snap(1, 0), snap(2, 200), snap(3, 400), snap(4, 600)],
        &[path(1, 0, 45, 45), to_new_goal, again, next],
    );
    f.process_until(u64::MAX);
    assert_eq!((f.goal_replans, f.extra_replans), (1, 1));
    assert_eq!((f.planned, f.idle_at_goal, f.missed()), (3, 1, 0));
    assert_eq!(f.latency_us.len(), 2, "only the snapshot-triggered paths");
    assert_eq!(f.planned_pct(), 100.0);
}

#[test]
fn early_paths_have_their_own_latency_and_do_not_count_as_the_snapshots_answer() {
    let mut f = Figures::new(0, 1000 * MS);
    let mut early = path(1, 0, 4, 3);
    early.msg.phase = PATH_PHASE_EARLY;
    early.msg.status = PATH_EVADE;
    let final_path = path(1, 0, 51, 50);
    f.ingest(&[snap(1, 0)], &[early, final_path]);
    f.process_until(u64::MAX);
    assert_eq!((f.early_paths, f.paths, f.extra_replans), (1, 1, 0));
    assert_eq!(f.early_latency_us.max() / 1000, 4);
    assert_eq!(f.latency_us.len(), 1);
    assert_eq!(f.latency_us.max() / 1000, 51, "latency is the final path's");
    assert_eq!(f.early_by_status[PATH_EVADE as usize], 1);
    assert_eq!(f.by_status[PATH_OK as usize], 1);
}

#[test]
fn standoff_and_evade_paths_are_counted_by_status_but_are_not_not_ok() {
    let mut f = Figures::new(0, 1000 * MS);
    let mut standoff = path(1, 0, 50, 50);
    standoff.msg.status = PATH_STANDOFF;
    let mut evade = path(2, 200, 250, 50);
    evade.msg.status = PATH_EVADE;
    let mut bad = path(3, 400, 450, 50);
    bad.msg.status = PATH_UNSAFE;
    f.ingest(
        &[snap(1, 0), snap(2, 200), snap(3, 400)],
        &[standoff, evade, bad],
    );
    f.process_until(u64::MAX);
    assert_eq!(f.paths_not_ok, 1);
    assert_eq!(f.by_status, [0, 1, 0, 0, 1, 1]);
}

#[test]
fn a_held_path_is_ok_and_counted_apart() {
    let mut f = Figures::new(0, 1000 * MS);
    let mut held = path(1, 0, 51, 51);
    held.msg.reason = PATH_REASON_HELD;
    let fresh = path(2, 200, 250, 50);
    f.ingest(&[snap(1, 0), snap(2, 200)], &[held, fresh]);
    f.process_until(u64::MAX);
    assert_eq!((f.held_paths, f.paths_not_ok), (1, 0));
    assert_eq!(f.by_status[PATH_OK as usize], 2);
}
