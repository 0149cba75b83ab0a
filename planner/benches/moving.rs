//! The time-aware cost against the still-world one, on the same vectors (issue 11: an
//! evaluation with moving obstacles stays allocation-free and costs at most twice the still
//! one). paper-dynamic's obstacles at home, clearance 0.3, the start 0.35 m from the first
//! obstacle's inflated edge so the horizon holds an obstacle (the costly case), speed bound
//! 0.5 m/s, horizon 0.6 s, 50 ms latency, cap 0.5 m.
//!
//! `cargo bench -p planner --bench moving -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, black_box, criterion_main};
use ipc_types::{Disc, Point2};
use planner::optim::Objective;
use planner::path::{Motion, PathParams, PathProblem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const PAPER_DYNAMIC: [Disc; 4] = [
    Disc::new(-2.0, -4.0, 1.0),
    Disc::new(-2.0, 2.0, 1.5),
    Disc::new(1.0, 0.0, 1.2),
    Disc::new(-6.0, 0.0, 0.8),
];

fn problem(motion: Option<Motion>) -> PathProblem {
    let params = PathParams {
        clearance: 0.3,
        motion,
        ..PathParams::default()
    };
    // 0.35 m from obstacle 2's inflated edge (centre (1, 0), radius 1.2 + 0.3).
    let start = Point2::new(-0.85, 0.0);
    PathProblem::new(
        start,
        Point2::new(3.0, 1.5),
        &PAPER_DYNAMIC,
        [-10.0, 10.0],
        params,
    )
    .expect("valid problem")
}

fn moving(c: &mut Criterion) {
    let motion = Motion {
        speed_bound: 0.5,
        horizon_s: 0.6,
        latency_s: 0.05,
        cap: 0.5,
        heading: 0.0,
        weight: 1.0,
    };
    let still = problem(None);
    let timed = problem(Some(motion));
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let vectors: Vec<Vec<f64>> = (0..64)
        .map(|_| (0..6).map(|_| rng.random_range(-10.0..10.0)).collect())
        .collect();
    let line = still.straight_line();
    let mut g = c.benchmark_group("moving");
    g.bench_function("still/random", |b| {
        b.iter(|| {
            vectors
                .iter()
                .map(|z| still.cost(black_box(z)))
                .sum::<f64>()
        })
    });
    g.bench_function("timed/random", |b| {
        b.iter(|| {
            vectors
                .iter()
                .map(|z| timed.cost(black_box(z)))
                .sum::<f64>()
        })
    });
    g.bench_function("still/straight_line", |b| {
        b.iter(|| still.cost(black_box(&line)))
    });
    g.bench_function("timed/straight_line", |b| {
        b.iter(|| timed.cost(black_box(&line)))
    });
    g.finish();
}

fn benches() {
    let mut c = Criterion::default().configure_from_args();
    moving(&mut c);
}

criterion_main!(benches);
