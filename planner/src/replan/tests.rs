//! The daemon's decisions on scripted message sequences (no IPC).

use ipc_types::{NO_SEQ, PATH_NO_PATH, PATH_UNSAFE, Pose2, PoseWire};

use super::*;
use crate::path::PathParams;
use crate::plan::{PlannerConfig, Variant};
use crate::replan::publish::STALE_STATUS;

/// An evaluation budget: what these tests check must not depend on the machine's speed.
const BUDGET: Budget = Budget::Evaluations(3_000);
const NOW: u64 = 1_000_000_000;

fn replanner() -> Replanner {
    replanner_with(Variant::Refined)
}

fn replanner_with(variant: Variant) -> Replanner {
    let cfg = PlannerConfig {
        variant,
        path: PathParams {
            clearance: 0.3,
            ..PathParams::default()
        },
        ..PlannerConfig::default()
    };
    Replanner::new(
        Planner::new(cfg, 1).unwrap(),
        BUDGET,
        Point2::new(0.0, 2.0),
        Point2::new(6.0, 6.0),
    )
}

fn snapshot(seq: u64) -> ObstacleSnapshot {
    let discs = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    ObstacleSnapshot::from_slice(header(seq), &discs).unwrap()
}

fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: 1_000 + seq,
    }
}

fn state(seq: u64, x: f64, y: f64, status: u32, goal_seq: u64) -> RobotState {
    RobotState {
        header: header(seq),
        odom: PoseWire::from(Pose2::new(x, y, 0.0)),
        truth: PoseWire::from(Pose2::new(x, y, 0.0)),
        goal_x: 6.0,
        goal_y: 6.0,
        goal_seq,
        status,
        ..RobotState::default()
    }
}

fn cycle(sut: &mut Replanner, seq: u64) -> Cycle {
    let attempt = sut.plan().expect("planning expected");
    sut.finish(&attempt, header(seq))
}

#[test]
fn nothing_is_planned_before_a_snapshot_then_from_the_start() {
    let mut sut = replanner();
    assert_eq!(sut.skip(), Some(Skip::NoSnapshot));
    assert!(sut.plan().is_none());
    assert_eq!(sut.accept_snapshot(&snapshot(0), NOW), Ok(false));
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.points().next(), Some(Point2::new(0.0, 2.0)));
    assert_eq!(
        (c.msg.state_seq, c.msg.goal_seq, c.msg.obstacles_seq),
        (NO_SEQ, 0, 0)
    );
    assert_eq!(c.msg.budget_ns, 0, "no time budget");
    assert_eq!(c.msg.evals, 3_000);
    assert_eq!(c.msg.status, PATH_OK);
}

#[test]
fn plans_start_at_the_latest_odometry_pose() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    sut.accept_state(&state(3, 0.5, 1.8, 0, 0), NOW).unwrap();
    sut.accept_state(&state(4, 0.6, 1.9, 0, 0), NOW).unwrap();
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.points().next(), Some(Point2::new(0.6, 1.9)));
    assert_eq!((c.msg.state_seq, c.msg.state_stamp_ns), (4, 1_004));
}

#[test]
fn rejects_are_counted_per_stream_and_kind_and_the_last_good_input_is_kept() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(5), NOW).unwrap();
    let mut bad = snapshot(6);
    bad.obstacles[0].r = -1.0;
    let first = sut.accept_snapshot(&bad, NOW).unwrap_err();
    assert_eq!((first.stream, first.count), (Stream::Obstacles, 1));
    assert_eq!(first.error.kind(), MessageErrorKind::NonPositiveRadius);
    assert_eq!(sut.accept_snapshot(&bad, NOW).unwrap_err().count, 2);
    // The bad snapshot did not advance the sequence: seq 6 is still welcome.
    assert_eq!(sut.accept_snapshot(&snapshot(6), NOW), Ok(false));
    let old = sut.accept_snapshot(&snapshot(4), NOW).unwrap_err();
    assert_eq!(old.error.kind(), MessageErrorKind::SeqRegression);
    assert_eq!(old.count, 1);
    let mut nan = state(1, f64::NAN, 0.0, 0, 0);
    assert_eq!(sut.accept_state(&nan, NOW).unwrap_err().count, 1);
    nan.odom.x = 0.1;
    nan.truth.x = 0.1;
    sut.accept_state(&nan, NOW).unwrap();
    assert_eq!(sut.rejects().total(), 4);
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.obstacles_seq, 6, "planned on the last good snapshot");
    assert_eq!(c.msg.points().next(), Some(Point2::new(0.1, 0.0)));
}

#[test]
fn reached_for_the_current_goal_idles_until_a_new_goal() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    sut.accept_state(&state(1, 6.0, 6.0, ROBOT_REACHED, 0), NOW)
        .unwrap();
    assert_eq!(sut.skip(), Some(Skip::Reached));
    assert!(sut.plan().is_none());
    let goal = Goal::new(header(1), Point2::new(-4.5, -2.5));
    assert_eq!(sut.accept_goal(&goal, NOW), Ok(true));
    assert_eq!(sut.goal().seq, 1);
    assert_eq!(
        sut.skip(),
        None,
        "REACHED for the old goal does not idle the new one"
    );
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.goal_seq, 1);
    assert_eq!(c.msg.points().last(), Some(Point2::new(-4.5, -2.5)));
    // A new request for the same point is a new trip; the very same message again is a
    // duplicate; the same goal re-sent by a restarted publisher (same seq, later stamp)
    // changes nothing.
    let again = Goal {
        header: header(2),
        ..goal
    };
    assert_eq!(sut.accept_goal(&again, NOW), Ok(true));
    let duplicate = sut.accept_goal(&again, NOW).unwrap_err();
    assert_eq!(duplicate.error.kind(), MessageErrorKind::Duplicate);
    let resent = Goal {
        header: Header {
            seq: 2,
            stamp_ns: 5_000,
        },
        ..goal
    };
    assert_eq!(sut.accept_goal(&resent, NOW), Ok(false));
    assert_eq!(sut.goal().seq, 2);
    let mut reached = state(2, -4.5, -2.5, ROBOT_REACHED, 2);
    reached.goal_x = -4.5;
    reached.goal_y = -2.5;
    sut.accept_state(&reached, NOW).unwrap();
    assert_eq!(sut.skip(), Some(Skip::Reached));
}

#[test]
fn an_outage_republishes_the_last_path_once_and_ends_with_a_snapshot() {
    let mut sut = replanner();
    assert_eq!(
        sut.deadline_missed(),
        Missed::Continues,
        "no snapshot yet: nothing stale"
    );
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    let last = cycle(&mut sut, 0).msg;
    assert_eq!(sut.deadline_missed(), Missed::Started);
    assert_eq!(sut.last_path(), Some(&last));
    assert_ne!(publish::stale_message(&last, header(1)).status, PATH_OK);
    assert_eq!(
        publish::stale_message(&last, header(1)).status,
        STALE_STATUS
    );
    assert_eq!(sut.deadline_missed(), Missed::Continues);
    assert_eq!(sut.skip(), Some(Skip::Outage));
    assert!(sut.plan().is_none());
    assert_eq!(sut.accept_snapshot(&snapshot(1), NOW), Ok(true));
    assert_eq!(sut.skip(), None);
    assert_eq!(sut.deadline_missed(), Missed::Started);
}

/// The paper variant optimises the reported cost itself (the refined one optimises it with a
/// small safety margin, so its reported cost may rise by a hair while its objective falls).
#[test]
fn warm_start_never_does_worse_on_the_same_world() {
    let mut sut = replanner_with(Variant::Paper);
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    let mut last = cycle(&mut sut, 0).msg.cost;
    for seq in 1..4 {
        sut.accept_snapshot(&snapshot(seq), NOW).unwrap();
        let cost = cycle(&mut sut, seq).msg.cost;
        assert!(cost <= last + 1e-12, "cycle {seq}: {cost} after {last}");
        last = cost;
    }
}

#[test]
fn unsafe_streaks_are_flagged_once_and_recovery_is_reported() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    // The robot sits inside the obstacle at (1, 3) itself: every path is unsafe.
    sut.accept_state(&state(1, 1.0, 2.5, 0, 0), NOW).unwrap();
    let a = cycle(&mut sut, 0);
    let b = cycle(&mut sut, 1);
    assert_eq!((a.msg.status, a.bad_streak_started), (PATH_UNSAFE, true));
    assert_eq!((b.msg.status, b.bad_streak_started), (PATH_UNSAFE, false));
    sut.accept_state(&state(2, 0.0, 2.0, 0, 0), NOW).unwrap();
    let c = cycle(&mut sut, 2);
    assert_eq!(
        (c.msg.status, c.recovered, c.bad_streak_started),
        (PATH_OK, true, false)
    );
    // A goal walled in is NO_PATH, which starts a new streak.
    let ring: Vec<Disc> = (0..8)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::FRAC_PI_4;
            Disc::new(6.0 + 1.5 * a.cos(), 6.0 + 1.5 * a.sin(), 0.7)
        })
        .collect();
    sut.accept_snapshot(
        &ObstacleSnapshot::from_slice(header(9), &ring).unwrap(),
        NOW,
    )
    .unwrap();
    let d = cycle(&mut sut, 3);
    assert_eq!((d.msg.status, d.bad_streak_started), (PATH_NO_PATH, true));
}

#[test]
fn plan_times_summarise_p50_max_and_overruns() {
    let mut sut = PlanTimes::default();
    assert_eq!(sut.take(), None);
    let budget = Budget::Time(Duration::from_millis(50));
    for ms in [50, 52, 49, 56, 51] {
        sut.record(Duration::from_millis(ms), budget);
    }
    let s = sut.take().unwrap();
    assert_eq!(
        (s.replans, s.p50_ms, s.max_ms, s.overruns),
        (5, 51.0, 56.0, 1)
    );
    assert_eq!(sut.take(), None, "a new window");
    assert!(
        !sut.record(Duration::from_millis(55), budget),
        "exactly +5 ms is no overrun"
    );
}
