//! The follower closing the loop on a simulated `DiffDrive`.

use std::f64::consts::PI;

use ipc_types::{Point2, Pose2};
use robot_sim::{DiffDrive, Follower, FollowerParams};

const DT: f64 = 0.05;

struct Outcome {
    steps: usize,
    reached: bool,
    max_cross_track: f64,
    final_pose: Pose2,
}

fn distance_to_path(p: Point2, path: &[Point2]) -> f64 {
    path.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.dist(Point2::new(a.x + t * dx, a.y + t * dy))
        })
        .fold(f64::INFINITY, f64::min)
}

/// Drives until reached (or `max_steps`), checking the limits and monotone progress.
fn drive(path: &[Point2], start: Pose2, max_steps: usize) -> Outcome {
    let robot = DiffDrive::default();
    let mut sut =
        Follower::new(FollowerParams::default(), robot).expect("default params are valid");
    let (mut pose, mut progress, mut max_cross_track) = (start, 0, 0.0_f64);
    for steps in 0..max_steps {
        let c = sut.command(pose, path, DT);
        assert!(c.v >= 0.0 && c.v <= 0.5 + 1e-12, "v {c:?}");
        assert!(c.w.abs() <= 3.0 + 1e-12, "w {c:?}");
        assert!(c.progress_index >= progress, "progress went back: {c:?}");
        progress = c.progress_index;
        if c.reached {
            return Outcome {
                steps,
                reached: true,
                max_cross_track,
                final_pose: pose,
            };
        }
        pose = robot.step(pose, c.v, c.w, DT);
        max_cross_track = max_cross_track.max(distance_to_path(pose.position(), path));
    }
    Outcome {
        steps: max_steps,
        reached: false,
        max_cross_track,
        final_pose: pose,
    }
}

fn report(name: &str, o: &Outcome) {
    eprintln!(
        "{name}: steps {} cross-track {:.4} m final {:?}",
        o.steps, o.max_cross_track, o.final_pose
    );
}

#[test]
fn follower_drives_a_straight_line_to_the_goal() {
    let path = [Point2::new(0.0, 0.0), Point2::new(5.0, 0.0)];
    let o = drive(&path, Pose2::new(0.0, 0.0, 0.0), 400);
    report("straight", &o);
    assert!(o.reached && o.steps <= 260, "{} steps", o.steps); // 10 s at cruise + slow-down
    assert!(o.max_cross_track < 1e-9);
    assert!(o.final_pose.position().dist(path[1]) <= 0.05);
}

#[test]
fn follower_turns_in_place_then_drives_an_l_shape() {
    let path = [
        Point2::new(0.0, 0.0),
        Point2::new(3.0, 0.0),
        Point2::new(3.0, 3.0),
    ];
    let o = drive(&path, Pose2::new(0.0, 0.0, PI), 600);
    report("L", &o);
    assert!(o.reached && o.steps <= 360, "{} steps", o.steps);
    assert!(o.max_cross_track < 0.2, "{}", o.max_cross_track); // corner cut, measured 0.139 m
}

#[test]
fn follower_tracks_a_spline_like_curve() {
    // 100 samples of a smooth S-curve, like the planner's spline paths.
    let path: Vec<Point2> = (0..100)
        .map(|i| {
            let t = i as f64 / 99.0;
            Point2::new(6.0 * t, 2.0 + 1.5 * (2.0 * PI * t).sin() + 2.0 * t)
        })
        .collect();
    let o = drive(&path, Pose2::new(0.0, 2.0, 0.9), 800);
    report("spline", &o);
    assert!(o.reached && o.steps <= 500, "{} steps", o.steps);
    assert!(o.max_cross_track < 0.1, "{}", o.max_cross_track);
}

#[test]
fn follower_joins_a_path_from_off_track() {
    let path = [Point2::new(0.0, 0.0), Point2::new(6.0, 0.0)];
    let o = drive(&path, Pose2::new(0.5, 0.6, -0.5), 600);
    report("off-track", &o);
    assert!(o.reached);
    assert!(o.max_cross_track <= 0.6 + 1e-9, "{}", o.max_cross_track);
}

/// The loop the simulator daemon runs: follow on the odometry estimate, judge on the truth.
fn closed_loop(
    path: &[Point2],
    discs: &[ipc_types::Disc],
) -> (bool, Pose2, robot_sim::CollisionCounter) {
    use robot_sim::{CollisionCounter, EncoderNoise, Encoders, Odometry};
    let robot = DiffDrive::default();
    let mut sut =
        Follower::new(FollowerParams::default(), robot).expect("default params are valid");
    let start = Pose2::new(path[0].x, path[0].y, 0.0);
    let mut encoders = Encoders::new(1024, EncoderNoise::default(), 0).expect("valid encoders");
    let mut odometry = Odometry::new(robot, 1024, start).expect("valid odometry");
    let mut counter = CollisionCounter::new(0.2).expect("valid radius");
    let mut truth = start;
    for _ in 0..2000 {
        let c = sut.command(odometry.pose(), path, DT);
        if c.reached {
            return (true, truth, counter);
        }
        let wheels = robot.wheel_speeds(robot_sim::Twist { v: c.v, w: c.w });
        truth = robot.step(truth, c.v, c.w, DT);
        counter.update(truth, discs);
        odometry.update(encoders.measure(wheels.right * DT, wheels.left * DT), DT);
    }
    (false, truth, counter)
}

#[test]
fn follower_on_odometry_reaches_goal_and_collisions_are_judged_on_truth() {
    let discs = [ipc_types::Disc::new(2.5, 1.0, 0.5)];
    let clear = [Point2::new(0.0, 0.0), Point2::new(5.0, 0.0)];
    let (reached, truth, counter) = closed_loop(&clear, &discs);
    assert!(
        reached && truth.position().dist(clear[1]) < 0.06,
        "{truth:?}"
    );
    assert_eq!(counter.collisions(), 0);
    assert!(
        (counter.min_clearance() - 0.3).abs() < 0.01,
        "{}",
        counter.min_clearance()
    );
    let through = [Point2::new(0.0, 1.0), Point2::new(5.0, 1.0)];
    let (reached, _, counter) = closed_loop(&through, &discs);
    assert!(reached);
    assert_eq!(counter.collisions(), 1);
    assert!(counter.min_clearance() < -0.6);
}
