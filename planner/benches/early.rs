//! Snapshot → early path (issue 11: p99 ≤ 10 ms after a snapshot that cuts the current path).
//! The Replanner as the daemon runs it (refined hybrid, clearance 0.3, the default
//! `ReplanConfig`, a 50 ms final budget): it has planned a path across paper-dynamic's field
//! with the obstacles moving, the robot is on its way, and a new snapshot drops a disc on the
//! path ahead. Timed: `plan_early()` (the decision, the warm-started repair, the checks), and
//! for comparison the same snapshot's `decide`-and-plan at a 300-evaluation budget with no
//! early phase. Setup (the first final plan) is not timed.
//!
//! `cargo bench -p planner --bench early -- --warm-up-time 1 --measurement-time 5`

use criterion::{BatchSize, Criterion, criterion_main};
use ipc_types::{Disc, Header, MovingDisc, ObstacleSnapshot, Point2, Pose2, PoseWire, RobotState};
use planner::optim::Budget;
use planner::path::PathParams;
use planner::plan::{Planner, PlannerConfig};
use planner::replan::Replanner;

const NOW: u64 = 1_000_000_000;
const START: Point2 = Point2::new(-8.0, -8.0);
const GOAL: Point2 = Point2::new(8.0, 8.0);

/// paper-dynamic's four obstacles, each with a velocity estimate.
fn paper() -> Vec<MovingDisc> {
    vec![
        MovingDisc::new(Disc::new(-2.0, -4.0, 1.0), 0.1, 0.05),
        MovingDisc::new(Disc::new(-2.0, 2.0, 1.5), -0.05, 0.1),
        MovingDisc::new(Disc::new(1.0, 0.0, 1.2), 0.0, -0.1),
        MovingDisc::new(Disc::new(-6.0, 0.0, 0.8), 0.1, 0.0),
    ]
}

/// The 24 obstacles of `scenarios/dyn-obst24.toml` (the soak's `--obstacles 24` field),
/// with velocity estimates of 0.1 m/s in turning directions.
fn obst24() -> Vec<MovingDisc> {
    let scenario = ipc_types::scenario::Scenario::load("../scenarios/dyn-obst24.toml")
        .expect("scenarios/dyn-obst24.toml loads");
    scenario
        .obstacles
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let a = k as f64;
            MovingDisc::new(*d, 0.1 * a.cos(), 0.1 * a.sin())
        })
        .collect()
}

fn snapshot(seq: u64, field: &[MovingDisc], extra: Option<Disc>) -> ObstacleSnapshot {
    let mut discs = field.to_vec();
    discs.extend(extra.map(MovingDisc::still));
    let header = Header {
        seq,
        stamp_ns: NOW + seq * 200_000_000,
    };
    let mut m = ObstacleSnapshot::from_slice(header, &[])
        .expect("empty")
        .with_motion(0.2, 0.25);
    m.set_moving(&discs).expect("fits");
    m
}

fn state(seq: u64, at: Point2) -> RobotState {
    let pose = PoseWire::from(Pose2::new(at.x, at.y, std::f64::consts::FRAC_PI_4));
    RobotState {
        header: Header {
            seq,
            stamp_ns: NOW + seq * 200_000_000,
        },
        odom: pose,
        truth: pose,
        goal_x: GOAL.x,
        goal_y: GOAL.y,
        ..RobotState::default()
    }
}

/// A replanner that has planned on snapshot 0, with the robot 1.5 m along the path and a
/// snapshot that drops a disc of radius 0.5 on the path 3 m further on.
fn cut() -> Replanner {
    cut_with(&paper(), |block| Disc::new(block.x, block.y, 0.5))
}

/// The same, but the new disc (radius 1) covers the goal: the early path is a standoff.
fn covered() -> Replanner {
    cut_with(&paper(), |_| Disc::new(GOAL.x, GOAL.y, 1.0))
}

/// [`covered`] among the 24 obstacles of the soak's `--obstacles 24` field.
fn covered24(field: &[MovingDisc]) -> Replanner {
    cut_with(field, |_| Disc::new(GOAL.x, GOAL.y, 1.0))
}

fn cut_with(field: &[MovingDisc], new_disc: impl Fn(Point2) -> Disc) -> Replanner {
    let cfg = PlannerConfig {
        path: PathParams {
            clearance: 0.3,
            ..PathParams::default()
        },
        ..PlannerConfig::default()
    };
    let planner = Planner::new(cfg, 7).expect("planner");
    let mut sut = Replanner::new(planner, Budget::Evaluations(3_000), START, GOAL);
    sut.accept_snapshot(&snapshot(0, field, None), NOW)
        .expect("snapshot");
    let attempt = sut.plan().expect("a first plan");
    let header = Header {
        seq: 0,
        stamp_ns: NOW,
    };
    let path = sut.finish(&attempt, header).msg;
    let points: Vec<Point2> = path.points().collect();
    let along = |d: f64| {
        let mut left = d;
        for w in points.windows(2) {
            let l = w[0].dist(w[1]);
            if l >= left {
                let s = left / l;
                return Point2::new(
                    w[0].x + s * (w[1].x - w[0].x),
                    w[0].y + s * (w[1].y - w[0].y),
                );
            }
            left -= l;
        }
        points[points.len() - 1]
    };
    let robot = along(1.5);
    let block = along(4.5);
    let now = NOW + 200_000_000;
    sut.accept_state(&state(1, robot), now).expect("state");
    sut.accept_snapshot(&snapshot(1, field, Some(new_disc(block))), now)
        .expect("snapshot");
    sut
}

fn early(c: &mut Criterion) {
    let mut g = c.benchmark_group("early");
    g.sample_size(30);
    g.bench_function("plan_early", |b| {
        b.iter_batched(
            cut,
            |mut sut| {
                let early = sut.plan_early().expect("the path is cut");
                assert!(early.result.is_ok());
                sut
            },
            BatchSize::PerIteration,
        )
    });
    g.bench_function("plan_early_standoff", |b| {
        b.iter_batched(
            covered,
            |mut sut| {
                let early = sut.plan_early().expect("the path is cut");
                assert!(early.result.is_ok());
                sut
            },
            BatchSize::PerIteration,
        )
    });
    let field = obst24();
    g.bench_function("plan_early_standoff_24", |b| {
        b.iter_batched(
            || covered24(&field),
            |mut sut| {
                let early = sut.plan_early().expect("the path is cut");
                assert!(early.result.is_ok());
                sut
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

fn benches() {
    let mut c = Criterion::default().configure_from_args();
    early(&mut c);
}

criterion_main!(benches);
