//! The simulator's decisions, driven by a scripted clock (no IPC).

use super::*;
use crate::odometry::EncoderNoise;
use ipc_types::PATH_OK;

const DT: f64 = 0.02;
const DT_NS: u64 = 20_000_000;
const PERIOD_NS: u64 = 200_000_000;

fn start() -> Pose2 {
    Pose2::new(0.0, 0.0, 0.0)
}

fn goal() -> Point2 {
    Point2::new(3.0, 0.0)
}

fn sut() -> Sim {
    Sim::new(SimParams::default(), start(), goal()).unwrap()
}

/// A straight path from `from` to `to` (5 waypoints), stamped `stamp_ns`.
fn path(seq: u64, stamp_ns: u64, from: Point2, to: Point2, goal_seq: u64) -> PlannedPath {
    let pts: Vec<Point2> = (0..5)
        .map(|i| {
            let t = f64::from(i) / 4.0;
            Point2::new(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y))
        })
        .collect();
    let mut p = PlannedPath::from_slice(Header { seq, stamp_ns }, &pts).unwrap();
    p.status = PATH_OK;
    p.goal_seq = goal_seq;
    p
}

/// A planner that republishes a fresh straight path from the odometry pose every period.
fn drive_with_planner(sut: &mut Sim, t0: u64, steps: u64, goal_seq: u64) -> (u64, RobotState) {
    let mut now = t0;
    let mut state = RobotState::default();
    for i in 0..steps {
        if i % (PERIOD_NS / DT_NS) == 0 {
            let from = sut.odometry_pose().position();
            assert!(sut.accept_path(&path(i, now, from, sut.goal().0, goal_seq)));
        }
        state = sut.step(now, DT);
        now += DT_NS;
        if state.has(ROBOT_REACHED) {
            break;
        }
    }
    (now, state)
}

#[test]
fn waits_for_a_first_path_without_moving() {
    let mut sut = sut();
    for k in 0..10 {
        let s = sut.step(k * DT_NS, DT);
        assert_eq!(s.status, ROBOT_STOPPED_NO_PATH);
        assert_eq!((s.v_mps, s.omega_radps, s.path_seq), (0.0, 0.0, NO_SEQ));
        assert_eq!((s.goal_seq, s.header.seq), (0, k));
    }
    assert_eq!(sut.motion(), Motion::Stopped(StopReason::WaitingForPath));
    assert_eq!(sut.truth(), start());
}

#[test]
fn follows_a_straight_path_to_the_goal_and_stays_reached() {
    let mut sut = sut();
    let (now, s) = drive_with_planner(&mut sut, 1_000, 1_000, 0);
    assert!(s.has(ROBOT_REACHED), "{s:?}");
    let truth = Pose2::from(s.truth);
    assert!(truth.position().dist(goal()) <= 0.06, "{truth:?}");
    assert!((s.distance_m - 3.0).abs() < 0.06, "{}", s.distance_m);
    // 3 m at <= 0.5 m/s takes at least 6 s; with the slow-down well under 9 s.
    let secs = (now - 1_000) as f64 / 1e9;
    assert!((6.0..9.0).contains(&secs), "{secs} s");
    assert_eq!(s.collisions, 0);
    // A fresh good path does not make a reached robot move again.
    sut.accept_path(&path(99, now, goal(), Point2::new(5.0, 0.0), 0));
    let s = sut.step(now, DT);
    assert_eq!(
        (s.status, s.v_mps, s.omega_radps),
        (ROBOT_REACHED, 0.0, 0.0)
    );
    assert_eq!(sut.motion(), Motion::Reached);
}

#[test]
fn stops_on_a_stale_path_and_resumes_on_a_fresh_one() {
    let mut sut = sut();
    let max_age = SimParams::default().max_path_age_ns;
    sut.accept_path(&path(0, 0, start().position(), goal(), 0));
    let mut now = 0;
    while now <= max_age {
        let s = sut.step(now, DT);
        assert_eq!(s.status, 0, "fresh at {now}");
        now += DT_NS;
    }
    let s = sut.step(now, DT);
    assert_eq!(s.status, ROBOT_STOPPED_STALE);
    assert_eq!((s.v_mps, s.omega_radps, s.path_seq), (0.0, 0.0, 0));
    let parked = sut.truth();
    assert!(parked.x > 0.1, "it drove first: {parked:?}");
    for _ in 0..20 {
        now += DT_NS;
        assert_eq!(sut.step(now, DT).status, ROBOT_STOPPED_STALE);
    }
    assert_eq!(sut.truth(), parked, "a stale path does not move the robot");
    assert_eq!(sut.motion(), Motion::Stopped(StopReason::Stale));
    sut.accept_path(&path(1, now, parked.position(), goal(), 0));
    let s = sut.step(now + DT_NS, DT);
    assert_eq!((s.status, s.path_seq), (0, 1));
    assert!(s.v_mps > 0.0);
    assert_eq!(sut.motion(), Motion::Following);
}

#[test]
fn stops_on_an_unsafe_path_and_on_a_no_path_answer() {
    for (status, bit, reason) in [
        (PATH_UNSAFE, ROBOT_STOPPED_UNSAFE, StopReason::Unsafe),
        (
            ipc_types::PATH_NO_PATH,
            ROBOT_STOPPED_NO_PATH,
            StopReason::NoPath,
        ),
    ] {
        let mut sut = sut();
        let mut p = path(0, 0, start().position(), goal(), 0);
        p.status = status;
        sut.accept_path(&p);
        for k in 0..10 {
            let s = sut.step(k * DT_NS, DT);
            assert_eq!((s.status, s.v_mps, s.omega_radps), (bit, 0.0, 0.0));
        }
        assert_eq!(sut.truth(), start());
        assert_eq!(sut.motion(), Motion::Stopped(reason));
    }
}

#[test]
fn ignores_a_path_for_an_old_goal_and_waits_for_one_for_the_new_goal() {
    let mut sut = sut();
    let g1 = Point2::new(0.0, 2.0);
    assert!(sut.set_goal(1, g1));
    assert!(
        !sut.set_goal(1, g1),
        "a repeated goal seq is not a new trip"
    );
    assert!(!sut.accept_path(&path(0, 0, start().position(), goal(), 0)));
    assert!(!sut.accept_path(&path(1, 0, start().position(), goal(), NO_SEQ)));
    assert!(sut.path().is_none());
    let s = sut.step(0, DT);
    assert_eq!(
        (s.status, s.goal_seq, s.path_seq),
        (ROBOT_STOPPED_NO_PATH, 1, NO_SEQ)
    );
    assert_eq!((s.goal_x, s.goal_y), (0.0, 2.0));
    // A path for a goal not received yet is kept, not followed, until that goal arrives.
    assert!(sut.accept_path(&path(2, 0, start().position(), goal(), 2)));
    sut.step(DT_NS, DT);
    assert_eq!(sut.motion(), Motion::Stopped(StopReason::OtherGoal));
    assert!(sut.set_goal(2, goal()));
    let s = sut.step(2 * DT_NS, DT);
    assert_eq!((s.status, s.goal_seq, s.path_seq), (0, 2, 2));
}

#[test]
fn a_new_goal_starts_a_new_trip_from_the_current_pose() {
    let mut sut = sut();
    let (now, s) = drive_with_planner(&mut sut, 0, 1_000, 0);
    assert!(s.has(ROBOT_REACHED));
    let here = sut.truth();
    assert!(sut.set_goal(1, Point2::new(3.0, 2.0)));
    let s = sut.step(now, DT);
    assert_eq!(
        s.status, ROBOT_STOPPED_NO_PATH,
        "the old path is for goal 0"
    );
    assert_eq!((s.distance_m, s.goal_seq), (0.0, 1));
    assert_eq!(Pose2::from(s.truth), here);
    let (_, s) = drive_with_planner(&mut sut, now + DT_NS, 2_000, 1);
    assert!(s.has(ROBOT_REACHED), "{s:?}");
    assert!(Pose2::from(s.truth).position().dist(Point2::new(3.0, 2.0)) <= 0.06);
    assert!(
        s.distance_m >= 2.0 - 0.06 && s.distance_m < 2.6,
        "{}",
        s.distance_m
    );
}

#[test]
fn counts_a_collision_when_an_obstacle_is_placed_on_the_robot() {
    let mut sut = sut();
    let s = sut.step(0, DT);
    assert_eq!(s.min_clearance_m, f64::INFINITY, "no obstacles known yet");
    sut.set_obstacles([Disc::new(5.0, 0.0, 1.0)]);
    let s = sut.step(DT_NS, DT);
    assert!(
        (s.min_clearance_m - 3.8).abs() < 1e-12,
        "{}",
        s.min_clearance_m
    );
    sut.set_obstacles([Disc::new(0.1, 0.0, 0.5)]);
    for k in 2..5 {
        let s = sut.step(k * DT_NS, DT);
        assert_eq!(s.collisions, 1, "one episode, not one per step");
        assert!(s.has(ROBOT_COLLIDING | ROBOT_STOPPED_NO_PATH), "{s:?}");
        assert!((s.min_clearance_m + 0.6).abs() < 1e-12);
    }
    sut.set_obstacles([]);
    let s = sut.step(5 * DT_NS, DT);
    assert!(!s.has(ROBOT_COLLIDING));
    sut.set_obstacles([Disc::new(0.0, 0.3, 0.2)]);
    let s = sut.step(6 * DT_NS, DT);
    assert_eq!(s.collisions, 2);
}

#[test]
fn encoder_noise_makes_odometry_drift_from_truth_reproducibly() {
    let noisy = SimParams {
        noise: EncoderNoise {
            slip: 0.05,
            tick_sigma: 0.0,
        },
        seed: 11,
        ..SimParams::default()
    };
    let run = |params: SimParams| {
        let mut sut = Sim::new(params, start(), Point2::new(5.0, 0.0)).unwrap();
        sut.accept_path(&path(0, 0, start().position(), Point2::new(5.0, 0.0), 0));
        for k in 0..300 {
            sut.step(k * DT_NS / 100, DT); // stays fresh: the clock barely moves
        }
        (sut.truth(), sut.odometry_pose())
    };
    let (truth, odom) = run(SimParams::default());
    assert!(
        truth.position().dist(odom.position()) < 1e-3,
        "{truth:?} {odom:?}"
    );
    let (truth, odom) = run(noisy);
    assert!(
        truth.position().dist(odom.position()) > 1e-3,
        "{truth:?} {odom:?}"
    );
    assert_eq!(run(noisy), (truth, odom), "same seed, same run");
}

#[test]
fn bad_input_is_rejected_or_harmless() {
    assert_eq!(
        Sim::new(SimParams::default(), Pose2::new(f64::NAN, 0.0, 0.0), goal()).err(),
        Some(SimError::NonFinite)
    );
    let bad_radius = SimParams {
        robot_radius: -1.0,
        ..SimParams::default()
    };
    assert!(matches!(
        Sim::new(bad_radius, start(), goal()),
        Err(SimError::Collision(_))
    ));
    let mut sut = sut();
    assert!(!sut.set_goal(1, Point2::new(f64::INFINITY, 0.0)));
    assert!(!sut.set_goal(NO_SEQ, goal()));
    sut.accept_path(&path(0, 0, start().position(), goal(), 0));
    let s = sut.step(0, f64::NAN);
    assert_eq!(Pose2::from(s.truth), start());
    // An OK path with a single waypoint is not followable.
    let mut one = path(1, 0, start().position(), goal(), 0);
    one.count = 1;
    sut.accept_path(&one);
    assert_eq!(sut.step(0, DT).status, ROBOT_STOPPED_NO_PATH);
}
