//! The time-aware cost's arrival times ([`planner::path::arrival_times`]) against the
//! follower robot-sim actually drives (pure pursuit on the exact DWMR arc), on a straight
//! line, on an arc, and on a line behind the robot (a turn in place first). The model must
//! not run late: a sample the robot reaches earlier than modelled would meet an obstacle's
//! region smaller than it is by then.

use std::f64::consts::PI;

use ipc_types::{Point2, Pose2};
use planner::path::arrival_times;
use robot_sim::{DiffDrive, Follower, FollowerParams};

const DT: f64 = 0.02;
/// The follower slows down within 0.5 m of the path's end: compare before that.
const SLOW_DOWN: f64 = 0.5;

/// When the follower's robot, starting at `pose`, passes closest to each sample (`None`: it
/// never came within 5 cm). The closest approach, not the first time within a radius, so
/// the measurement itself is not early.
fn driven(path: &[Point2], pose: Pose2) -> Vec<Option<f64>> {
    let drive = DiffDrive::default();
    let mut follower = Follower::new(FollowerParams::default(), drive).expect("defaults");
    let mut closest: Vec<(f64, f64)> = vec![(f64::INFINITY, 0.0); path.len()];
    let mut at = pose;
    for step in 0..5_000 {
        let t = step as f64 * DT;
        for (k, p) in path.iter().enumerate() {
            let d = at.position().dist(*p);
            if d < closest[k].0 {
                closest[k] = (d, t);
            }
        }
        let c = follower.command(at, path, DT);
        if c.reached {
            break;
        }
        at = drive.step(at, c.v, c.w, DT);
    }
    closest
        .into_iter()
        .map(|(d, t)| (d < 0.05).then_some(t))
        .collect()
}

/// Every sample before the slow-down is reached no earlier than `early` (s) before its
/// modelled time (the model must not run late) and no later than `late` after it (nor be
/// needlessly pessimistic).
fn check(path: &[Point2], pose: Pose2, early: f64, late: f64) {
    let model = arrival_times(path, pose.theta, 0.5, 3.0);
    let real = driven(path, pose);
    let total: f64 = path.windows(2).map(|w| w[0].dist(w[1])).sum();
    let mut s = 0.0;
    let mut compared = 0;
    for k in 1..path.len() {
        s += path[k - 1].dist(path[k]);
        if s > total - SLOW_DOWN {
            break;
        }
        let Some(t) = real[k] else { continue };
        assert!(
            t - model[k] >= -early && t - model[k] <= late,
            "sample {k} at {:.2} m: model {:.3} s, driven {t:.3} s",
            s,
            model[k]
        );
        compared += 1;
    }
    assert!(
        compared >= path.len() / 2,
        "only {compared} samples reached"
    );
}

#[test]
fn arrival_times_match_the_follower_on_a_straight_line() {
    let line: Vec<Point2> = (0..60).map(|i| Point2::new(0.05 * i as f64, 0.0)).collect();
    check(&line, Pose2::new(0.0, 0.0, 0.0), DT, 0.1);
}

#[test]
fn arrival_times_match_the_follower_on_an_arc() {
    // A quarter circle of radius 2 m (curvature 0.5 /m: 0.25 rad/s at 0.5 m/s).
    let arc: Vec<Point2> = (0..80)
        .map(|i| {
            let a = PI / 2.0 * i as f64 / 79.0;
            Point2::new(2.0 * a.sin(), 2.0 * (1.0 - a.cos()))
        })
        .collect();
    check(&arc, Pose2::new(0.0, 0.0, 0.0), DT, 0.15);
}

#[test]
fn arrival_times_include_the_turn_in_place_of_a_path_behind_the_robot() {
    let line: Vec<Point2> = (0..60)
        .map(|i| Point2::new(-0.05 * i as f64, 0.0))
        .collect();
    // The follower turns a little slower than the model's 3 rad/s at the end of its turn
    // (it eases in): later than modelled, the safe side.
    check(&line, Pose2::new(0.0, 0.0, 0.0), DT, 0.5);
}
