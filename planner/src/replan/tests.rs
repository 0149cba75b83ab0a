//! The daemon's decisions on scripted message sequences (no IPC).

use ipc_types::{
    Disc, MessageErrorKind, NO_SEQ, PATH_EVADE, PATH_OK, PATH_PHASE_EARLY, PATH_PHASE_FINAL,
    PATH_REASON_GOAL_COVERED, PATH_REASON_GOAL_WALLED_IN, PATH_REASON_HELD,
    PATH_REASON_START_COVERED, PATH_REASON_THREATENED, PATH_STANDOFF, PATH_UNSAFE, Pose2, PoseWire,
    ROBOT_REACHED,
};

use super::*;
use crate::path::PathParams;
use crate::plan::{PlannerConfig, Shortfall, Variant};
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

/// [`snapshot`] `seq` with a disc of 0.3 m dropped at `p`.
fn with_disc_at(seq: u64, p: Point2) -> ObstacleSnapshot {
    let mut discs: Vec<Disc> = snapshot(seq).discs().collect();
    discs.push(Disc::new(p.x, p.y, 0.3));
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
    assert_eq!(sut.plan().unwrap_err(), Skip::NoSnapshot);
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
    assert_eq!(sut.plan().unwrap_err(), Skip::Reached);
    let goal = Goal::new(header(1), Point2::new(-4.5, -2.5));
    assert_eq!(sut.accept_goal(&goal, NOW), Ok(true));
    assert_eq!(sut.goal().seq, 1);
    // REACHED for the old goal does not idle the new one.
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
    assert_eq!(sut.plan().unwrap_err(), Skip::Reached);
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
    assert_eq!(sut.plan().unwrap_err(), Skip::Outage);
    assert_eq!(sut.accept_snapshot(&snapshot(1), NOW), Ok(true));
    assert!(sut.plan().is_ok());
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
    // Without evasion, a robot inside an obstacle only gets unsafe paths.
    let mut sut = replanner().with_config(ReplanConfig {
        evade_horizon_s: 0.0,
        ..ReplanConfig::default()
    });
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    // The robot sits inside the obstacle at (1, 3) itself: every path is unsafe.
    sut.accept_state(&state(1, 1.0, 2.5, 0, 0), NOW).unwrap();
    let a = cycle(&mut sut, 0);
    let b = cycle(&mut sut, 1);
    assert_eq!((a.msg.status, a.bad_streak_started), (PATH_UNSAFE, true));
    assert_eq!(a.msg.reason, PATH_REASON_START_COVERED);
    assert_eq!((b.msg.status, b.bad_streak_started), (PATH_UNSAFE, false));
    sut.accept_state(&state(2, 0.0, 2.0, 0, 0), NOW).unwrap();
    let c = cycle(&mut sut, 2);
    assert_eq!(
        (c.msg.status, c.recovered, c.bad_streak_started),
        (PATH_OK, true, false)
    );
}

/// A ring of overlapping discs (radius `ring` around `(x, y)`).
fn ring(x: f64, y: f64, ring: f64, r: f64, n: u32) -> Vec<Disc> {
    (0..n)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::TAU / f64::from(n);
            Disc::new(x + ring * a.cos(), y + ring * a.sin(), r)
        })
        .collect()
}

#[test]
fn a_walled_in_goal_gets_a_standoff_path_outside_the_wall() {
    let mut sut = replanner();
    let walls = ring(6.0, 6.0, 1.5, 0.7, 8);
    sut.accept_snapshot(
        &ObstacleSnapshot::from_slice(header(0), &walls).unwrap(),
        NOW,
    )
    .unwrap();
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.status, PATH_STANDOFF);
    assert_eq!(c.msg.reason, PATH_REASON_GOAL_WALLED_IN);
    let end = c.msg.points().last().unwrap();
    let free = 0.3 + ReplanConfig::default().standoff_margin;
    assert!(
        walls.iter().all(|d| end.dist(d.centre()) > d.r + free),
        "{end:?}"
    );
    assert!(
        end.dist(Point2::new(6.0, 6.0)) < 1.5 + 0.7 + free + 0.5,
        "near the wall: {end:?}"
    );
}

#[test]
fn a_covered_goal_is_waited_for_at_a_standoff_and_planned_to_once_it_clears() {
    let mut sut = replanner();
    let cover = [Disc::new(6.0, 6.2, 1.0)];
    sut.accept_snapshot(
        &ObstacleSnapshot::from_slice(header(0), &cover).unwrap(),
        NOW,
    )
    .unwrap();
    let c = cycle(&mut sut, 0);
    assert_eq!(
        (c.msg.status, c.msg.reason),
        (PATH_STANDOFF, PATH_REASON_GOAL_COVERED)
    );
    let end = c.msg.points().last().unwrap();
    assert!(end.dist(Point2::new(6.0, 6.2)) > 1.0 + 0.3, "{end:?}");
    assert!(
        end.dist(Point2::new(6.0, 6.0)) < 2.0,
        "near the goal: {end:?}"
    );
    let gone = [Disc::new(2.0, 6.0, 0.5)];
    sut.accept_snapshot(
        &ObstacleSnapshot::from_slice(header(1), &gone).unwrap(),
        NOW,
    )
    .unwrap();
    let c = cycle(&mut sut, 1);
    assert_eq!(c.msg.status, PATH_OK);
    assert_eq!(c.msg.points().last(), Some(Point2::new(6.0, 6.0)));
}

/// A snapshot of `discs` moving at up to `bound` (m/s).
fn moving(seq: u64, discs: &[Disc], bound: f64) -> ObstacleSnapshot {
    ObstacleSnapshot::from_slice(header(seq), discs)
        .unwrap()
        .with_motion(0.2, bound)
}

#[test]
fn an_obstacle_closing_on_a_standing_robot_makes_it_evade_away() {
    let mut sut = replanner();
    // The robot stands at (0, 2); an obstacle's edge is 0.5 m away on its +x side.
    let close = [Disc::new(1.5, 2.0, 1.0)];
    sut.accept_snapshot(&moving(0, &close, 0.5), NOW).unwrap();
    sut.accept_state(&state(1, 0.0, 2.0, 0, 0), NOW).unwrap();
    let c = cycle(&mut sut, 0);
    assert_eq!(
        (c.msg.status, c.msg.reason),
        (PATH_EVADE, PATH_REASON_THREATENED)
    );
    let end = c.msg.points().last().unwrap();
    assert!(end.x < 0.0, "away from the obstacle: {end:?}");
    // The same obstacle, static: no threat, a normal plan.
    let mut sut = replanner();
    sut.accept_snapshot(&moving(0, &close, 0.0), NOW).unwrap();
    sut.accept_state(&state(1, 0.0, 2.0, 0, 0), NOW).unwrap();
    assert_eq!(cycle(&mut sut, 0).msg.status, PATH_OK);
}

#[test]
fn a_robot_at_its_goal_evades_a_threat_and_idles_without_one() {
    let mut sut = replanner();
    let at_goal = state(1, 6.0, 6.0, ROBOT_REACHED, 0);
    sut.accept_snapshot(&moving(0, &[Disc::new(9.0, 9.0, 0.5)], 0.5), NOW)
        .unwrap();
    sut.accept_state(&at_goal, NOW).unwrap();
    assert_eq!(sut.plan().unwrap_err(), Skip::Reached);
    sut.accept_snapshot(&moving(1, &[Disc::new(6.0, 7.0, 0.5)], 0.5), NOW)
        .unwrap();
    let c = cycle(&mut sut, 0);
    assert_eq!(c.msg.status, PATH_EVADE, "the planner never idles blind");
}

#[test]
fn a_robot_closed_in_from_every_side_is_counted_trapped() {
    let mut sut = replanner();
    sut.accept_snapshot(&moving(0, &ring(0.0, 2.0, 1.2, 0.6, 12), 0.5), NOW)
        .unwrap();
    sut.accept_state(&state(1, 0.0, 2.0, 0, 0), NOW).unwrap();
    let attempt = sut.plan().unwrap();
    assert_ne!(
        attempt.intent,
        Intent::Evade {
            to: Point2::new(0.0, 2.0)
        }
    );
    assert!(
        !matches!(attempt.intent, Intent::Evade { .. }),
        "nowhere better to go"
    );
    assert_eq!(sut.trapped(), 1);
}

#[test]
fn a_snapshot_that_cuts_the_current_path_gets_an_early_path_first() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    let first = cycle(&mut sut, 0).msg;
    assert_eq!((first.status, first.phase), (PATH_OK, PATH_PHASE_FINAL));
    // The same world again: the current path is still safe, no early path.
    sut.accept_snapshot(&snapshot(1), NOW).unwrap();
    assert!(sut.plan_early().is_none());
    cycle(&mut sut, 1);
    // A disc dropped on the middle of the current path.
    let mid = first.points().nth(first.count as usize / 2).unwrap();
    sut.accept_snapshot(&with_disc_at(2, mid), NOW).unwrap();
    let early = sut.plan_early().expect("the path is cut");
    let e = sut.finish(&early, header(2)).msg;
    assert_eq!(
        (e.phase, e.evals),
        (PATH_PHASE_EARLY, ReplanConfig::default().early_evals)
    );
    assert_eq!(e.status, PATH_OK, "the early path is safe");
    let f = cycle(&mut sut, 3).msg;
    assert_eq!((f.phase, f.status), (PATH_PHASE_FINAL, PATH_OK));
    assert!(f.cost <= e.cost + 1e-9, "the final path is no worse");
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

#[test]
fn a_goal_outside_the_bounds_is_rejected_once_per_kind_and_the_last_good_goal_kept() {
    // issue 15: a goal sent in millimetres (x = 1e9) used to be planned toward.
    let mut sut = replanner();
    let before = sut.goal();
    let [_, ub] = sut.planner.config().bounds;
    for (seq, x) in [(1, 1e9), (2, ub + 1.0)] {
        let far = Goal::new(header(seq), Point2::new(x, 0.0));
        let e = sut.accept_goal(&far, NOW).unwrap_err();
        assert_eq!(e.error.kind(), MessageErrorKind::OutOfRange, "{x}");
        assert_eq!(e.count, seq, "counted per kind");
        assert_eq!(sut.goal(), before);
    }
    // The corrected goal of the same seq is then accepted.
    let good = Goal::new(header(2), Point2::new(1.0, 1.0));
    assert_eq!(sut.accept_goal(&good, NOW), Ok(true));
    assert_eq!(sut.goal().seq, 2);
}

/// [`crate::worlds::slalom`] as a snapshot.
fn slalom(seq: u64) -> ObstacleSnapshot {
    ObstacleSnapshot::from_slice(header(seq), &crate::worlds::slalom()).unwrap()
}

#[test]
fn the_handling_points_are_re_decided_when_the_world_changes() {
    let cfg = PlannerConfig {
        path: PathParams {
            clearance: 0.3,
            ..PathParams::default()
        },
        agents: 40,
        ..PlannerConfig::default()
    };
    let mut sut = Replanner::new(
        Planner::new(cfg, 2).unwrap(),
        Budget::Evaluations(6_000),
        Point2::new(-9.0, 0.0),
        Point2::new(9.0, 0.0),
    );
    let open = ObstacleSnapshot::from_slice(header(0), &[Disc::new(0.0, 4.0, 1.0)]).unwrap();
    let mut chosen = Vec::new();
    for (seq, snap) in [(0, open), (1, slalom(1)), (2, open)] {
        let snap = ObstacleSnapshot {
            header: header(seq),
            ..snap
        };
        sut.accept_snapshot(&snap, NOW).unwrap();
        let attempt = sut.plan().expect("planning expected");
        let n = attempt.result.as_ref().map(|p| p.handles()).unwrap();
        let c = sut.finish(&attempt, header(seq));
        assert_eq!(c.msg.status, PATH_OK, "snapshot {seq}, n = {n}");
        chosen.push(n);
    }
    assert_eq!(chosen[0], 3, "{chosen:?}");
    assert!(chosen[1] > 3, "{chosen:?}");
    assert!(chosen[2] <= chosen[1], "{chosen:?}");
}

#[test]
fn a_directed_obstacle_makes_the_robot_at_its_goal_step_aside_four_seconds_ahead() {
    // The robot stands at its goal (6, 6); a disc of radius 0.5 comes along y = 6 at
    // 0.4 m/s. Once directed (four agreeing snapshots), the robot evades when the disc would
    // reach it within the 4 s look-ahead, long before its region does.
    let mut sut = replanner();
    sut.accept_state(&state(1, 6.0, 6.0, ROBOT_REACHED, 0), NOW)
        .unwrap();
    let mut evaded_at = None;
    for seq in 0..30u64 {
        let x = 9.5 - 0.08 * seq as f64;
        let mut snap = ObstacleSnapshot::from_slice(header(seq), &[])
            .unwrap()
            .with_motion(0.2, 0.5);
        snap.set_moving(&[MovingDisc::new(Disc::new(x, 6.0, 0.5), -0.4, 0.0)])
            .unwrap();
        sut.accept_snapshot(&snap, NOW).unwrap();
        if let Ok(a) = sut.plan()
            && matches!(a.intent, Intent::Evade { .. })
        {
            evaded_at = Some(x);
            break;
        }
    }
    let x = evaded_at.expect("the robot evades");
    // Reach 0.5 + 0.3 m: the centre 2.4 m away is reached in 4 s at 0.4 m/s.
    assert!(x > 6.0 + 2.3, "evaded only with the disc at x = {x}");
}

#[test]
fn a_robot_turning_in_place_stands_for_the_evasion_rule() {
    // The robot at (0, 2) turns in place (no speed, 1 rad/s); an obstacle's edge is 0.5 m
    // away on its +x side, close enough for its bound to reach it within the evasion horizon.
    let close = [Disc::new(1.5, 2.0, 1.0)];
    let turning = RobotState {
        omega_radps: 1.0,
        ..state(1, 0.0, 2.0, 0, 0)
    };
    let intent = |s: &RobotState| {
        let mut sut = replanner();
        sut.accept_snapshot(&moving(0, &close, 0.5), NOW).unwrap();
        sut.accept_state(s, NOW).unwrap();
        sut.plan().unwrap().intent
    };
    let Intent::Evade { to } = intent(&turning) else {
        panic!("a robot turning in place stands for the evasion rule");
    };
    assert!(to.x < 0.0, "away from the obstacle: {to:?}");
    // A robot that drives does not stand: its path is the planner's business.
    let driving = RobotState {
        v_mps: 0.5,
        ..turning
    };
    assert!(!matches!(intent(&driving), Intent::Evade { .. }));
}

#[test]
fn a_moving_robot_on_a_collision_course_evades_only_with_the_closing_horizon() {
    // The robot drives +x at 0.5 m/s from (0, 2); a disc of radius 0.5 has its edge 0.5 m
    // ahead, within the clearance and the 0.3 m its bound covers over the evasion horizon.
    let snap = |vx: f64| {
        let mut snap = ObstacleSnapshot::from_slice(header(0), &[])
            .unwrap()
            .with_motion(0.2, 0.5);
        snap.set_moving(&[MovingDisc::new(Disc::new(1.0, 2.0, 0.5), vx, 0.0)])
            .unwrap();
        snap
    };
    let driving = RobotState {
        v_mps: 0.5,
        ..state(1, 0.0, 2.0, 0, 0)
    };
    let intent = |closing_s: f64, vx: f64| {
        let mut sut = replanner().with_config(ReplanConfig {
            closing_s,
            ..ReplanConfig::default()
        });
        sut.accept_snapshot(&snap(vx), NOW).unwrap();
        sut.accept_state(&driving, NOW).unwrap();
        sut.plan().unwrap().intent
    };
    // Coming at the robot at 0.5 m/s: 0.2 m to the clearance at 1 m/s, 0.2 s.
    let Intent::Evade { to } = intent(0.3, -0.5) else {
        panic!("a robot on a collision course evades");
    };
    assert!(to.x < 0.5, "not on into the obstacle: {to:?}");
    // Going away as fast as the robot follows: no collision course, no evasion.
    assert!(!matches!(intent(0.3, 0.5), Intent::Evade { .. }));
    // Without the horizon a moving robot is left to the planner's path.
    assert!(!matches!(intent(0.0, -0.5), Intent::Evade { .. }));
}

#[test]
fn a_profile_changes_only_its_own_settings() {
    let base = ReplanConfig {
        closing_s: 0.3,
        ..ReplanConfig::default()
    };
    assert_eq!(base.with_profile(Profile::Cautious), base);
    let lean = base.with_profile(Profile::Lean);
    assert_eq!(
        (lean.timed_weight, lean.gap_left),
        (LEAN_TIMED_WEIGHT, LEAN_GAP_LEFT)
    );
    assert_eq!(
        ReplanConfig {
            timed_weight: base.timed_weight,
            gap_left: base.gap_left,
            ..lean
        },
        base,
        "nothing else changes"
    );
    let refined = crate::plan::RefinedOptions::default();
    assert!(!refined.clone().with_profile(Profile::Cautious).detour_check);
    assert!(refined.with_profile(Profile::Lean).detour_check);
}

#[test]
fn a_final_plan_out_of_time_keeps_the_current_path_while_that_is_clear() {
    let mut sut = replanner();
    sut.accept_snapshot(&snapshot(0), NOW).unwrap();
    let first = cycle(&mut sut, 0).msg;
    assert_eq!(first.status, PATH_OK);
    // The robot five waypoints on; the plan's answer made to cut the disc at (2.5, 0) and to
    // have run out of time (what a time budget does to a hard world, without the sleep).
    let here = first.points().nth(5).unwrap();
    sut.accept_state(&state(1, here.x, here.y, 0, 0), NOW)
        .unwrap();
    let cut_short = |sut: &mut Replanner, shortfall| {
        let mut attempt = sut.plan().expect("planning expected");
        let plan = attempt.result.as_mut().unwrap();
        plan.waypoints = vec![here, Point2::new(2.5, 0.0), Point2::new(6.0, 6.0)];
        plan.shortfall = Some(shortfall);
        assert_eq!(
            sut.message(&attempt, header(0), Duration::ZERO).status,
            PATH_UNSAFE
        );
        attempt
    };
    sut.accept_snapshot(&snapshot(1), NOW).unwrap();
    // Out of time: the current path from the robot on, as OK, reason HELD.
    let kept = cut_short(&mut sut, Shortfall::OutOfTime);
    let kept = sut.settle(kept, Clock::start());
    assert!(kept.held());
    let msg = sut.finish(&kept, header(1)).msg;
    assert_eq!(
        (msg.status, msg.reason, msg.phase),
        (PATH_OK, PATH_REASON_HELD, PATH_PHASE_FINAL)
    );
    let expected: Vec<Point2> = std::iter::once(here)
        .chain(first.points().skip(6))
        .collect();
    assert_eq!(msg.points().collect::<Vec<_>>(), expected);
    // A plan that found none for another reason is not replaced (nor explained).
    let no_fit = cut_short(&mut sut, Shortfall::NoFit);
    let no_fit = sut.settle(no_fit, Clock::start());
    assert!(!no_fit.held());
    assert_eq!(no_fit.not_held(), None);
    // A disc dropped on the path ahead: nothing to keep, the answer stays UNSAFE.
    let ahead = first.points().nth(first.count as usize * 3 / 4).unwrap();
    sut.accept_snapshot(&with_disc_at(2, ahead), NOW).unwrap();
    let cut = cut_short(&mut sut, Shortfall::OutOfTime);
    let answer = sut.settle(cut, Clock::start());
    assert!(!answer.held());
    assert_eq!(
        answer.not_held(),
        Some(NotHeld::NotClear {
            status: PATH_UNSAFE
        })
    );
    assert_eq!(sut.finish(&answer, header(2)).msg.status, PATH_UNSAFE);
    // After that UNSAFE path there is no current path to keep.
    let again = cut_short(&mut sut, Shortfall::OutOfTime);
    assert_eq!(
        sut.settle(again, Clock::start()).not_held(),
        Some(NotHeld::NoCurrentPath)
    );
}
