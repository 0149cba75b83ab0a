//! Encoder odometry against the ground-truth kinematics over long runs.

use ipc_types::Pose2;
use robot_sim::kinematics::wrap_angle;
use robot_sim::{DiffDrive, EncoderNoise, Encoders, Odometry, Twist};

const TICKS: u32 = 2048;
const DT: f64 = 0.02;

/// A varied, saturated command sequence: arcs both ways, straights, turns in place.
fn command(k: usize, drive: &DiffDrive) -> Twist {
    let t = k as f64 * DT;
    drive.saturate(
        0.35 + 0.2 * (0.13 * t).sin(),
        2.5 * (0.31 * t).sin() * (0.07 * t).cos(),
    )
}

struct Run {
    truth: Vec<Pose2>,
    estimate: Vec<Pose2>,
}

fn run(noise: EncoderNoise, seed: u64, steps: usize) -> Run {
    let drive = DiffDrive::new(0.05, 0.3).expect("valid drive");
    let start = Pose2::new(1.0, -1.0, 0.5);
    let mut encoders = Encoders::new(TICKS, noise, seed).expect("valid encoders");
    let mut odometry = Odometry::new(drive, TICKS, start).expect("valid odometry");
    let (mut truth, mut estimate) = (vec![start], vec![start]);
    let mut pose = start;
    for k in 0..steps {
        let c = command(k, &drive);
        let wheels = drive.wheel_speeds(c);
        pose = drive.step(pose, c.v, c.w, DT);
        let ticks = encoders.measure(wheels.right * DT, wheels.left * DT);
        truth.push(pose);
        estimate.push(odometry.update(ticks, DT));
    }
    Run { truth, estimate }
}

fn errors(run: &Run) -> (f64, f64) {
    let (mut pos, mut head) = (0.0_f64, 0.0_f64);
    for (t, e) in run.truth.iter().zip(&run.estimate) {
        pos = pos.max(t.position().dist(e.position()));
        head = head.max(wrap_angle(t.theta - e.theta).abs());
    }
    (pos, head)
}

#[test]
fn noiseless_odometry_tracks_truth_within_a_tick() {
    let steps = 50_000; // 1000 s, about 350 m of travel
    let sut = run(EncoderNoise::default(), 7, steps);
    let (pos, head) = errors(&sut);
    let drive = DiffDrive::new(0.05, 0.3).unwrap();
    let tick_rad = std::f64::consts::TAU / f64::from(TICKS);
    // Each wheel's count is within half a tick, so the heading within one tick's worth.
    let tick_heading = tick_rad * drive.wheel_radius() / drive.track();
    assert!(
        head <= tick_heading * (1.0 + 1e-6),
        "heading error {head} > {tick_heading}"
    );
    // Position: the within-a-tick heading error makes a slow random walk (measured 0.42 mm,
    // 2.7 ticks of wheel travel, after 350 m); quantisation drift would be metres.
    let tick_travel = tick_rad * drive.wheel_radius();
    assert!(
        pos <= 8.0 * tick_travel,
        "position error {pos} > 8 ticks ({tick_travel} m)"
    );
    let travelled: f64 = sut
        .truth
        .windows(2)
        .map(|w| w[0].position().dist(w[1].position()))
        .sum();
    assert!(travelled > 300.0, "{travelled}");
}

#[test]
fn noisy_odometry_drifts_reproducibly_per_seed() {
    let noise = EncoderNoise {
        slip: 0.02,
        tick_sigma: 0.5,
    };
    let a = run(noise, 11, 20_000);
    let b = run(noise, 11, 20_000);
    let c = run(noise, 12, 20_000);
    for (p, q) in a.estimate.iter().zip(&b.estimate) {
        assert_eq!(
            (p.x.to_bits(), p.y.to_bits(), p.theta.to_bits()),
            (q.x.to_bits(), q.y.to_bits(), q.theta.to_bits())
        );
    }
    assert_ne!(a.estimate.last(), c.estimate.last());
    let (pos, _) = errors(&a);
    assert!(pos > 0.05, "noisy odometry should drift, max error {pos} m");
    // The truth does not depend on the encoders.
    assert_eq!(a.truth, c.truth);
}
