//! Cost of one decision vector (SPEC §2: n = 3, 100 samples): the fast `Objective::cost` on
//! paper-static, the full `evaluate`, the kernel with 4 and 64 obstacles, and one evaluation
//! on random worlds of 4 and 64 discs (issue 12).
//!
//! `cargo bench -p planner --bench cost -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, black_box, criterion_main};
use ipc_types::{Disc, Point2};
use planner::optim::Objective;
use planner::path::{PathParams, PathProblem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const PAPER_STATIC: [Disc; 4] = [
    Disc::new(2.5, 0.0, 1.0),
    Disc::new(4.0, 4.4, 1.5),
    Disc::new(7.0, 2.0, 1.2),
    Disc::new(1.0, 3.0, 0.8),
];
/// Near-optimal vector of paper-static (vectors.json, L = 8.019).
const NEAR_OPTIMAL: [f64; 6] = [0.9048, 2.6381, 3.5706, 4.0928, 5.2715, 5.8378];

fn problem(obstacles: &[Disc]) -> PathProblem {
    PathProblem::new(
        Point2::new(0.0, 2.0),
        Point2::new(6.0, 6.0),
        obstacles,
        [-10.0, 10.0],
        PathParams::default(),
    )
    .expect("valid problem")
}

/// `count` discs of radius 0.3..1.5 with centres uniform in the box, from a fixed seed.
fn random_discs(count: usize) -> Vec<Disc> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..count)
        .map(|_| {
            Disc::new(
                rng.random_range(-10.0..10.0),
                rng.random_range(-10.0..10.0),
                rng.random_range(0.3..1.5),
            )
        })
        .collect()
}

fn cost(c: &mut Criterion) {
    let sut = problem(&PAPER_STATIC);
    let line = sut.straight_line();
    let mut g = c.benchmark_group("cost");
    g.bench_function("straight_line", |b| b.iter(|| sut.cost(black_box(&line))));
    g.bench_function("near_optimal", |b| {
        b.iter(|| sut.cost(black_box(&NEAR_OPTIMAL)))
    });
    g.finish();
}

fn evaluate(c: &mut Criterion) {
    let sut = problem(&PAPER_STATIC);
    c.bench_function("evaluate/near_optimal", |b| {
        b.iter(|| sut.evaluate(black_box(&NEAR_OPTIMAL)))
    });
}

fn obstacles(c: &mut Criterion) {
    let mut g = c.benchmark_group("samples100");
    for count in [4, 64] {
        let sut = problem(&random_discs(count));
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let zs: Vec<Vec<f64>> = (0..64)
            .map(|_| (0..6).map(|_| rng.random_range(-10.0..10.0)).collect())
            .collect();
        let mut k = 0;
        g.bench_function(format!("obstacles{count}"), |b| {
            b.iter(|| {
                k = (k + 1) % zs.len();
                sut.cost(black_box(&zs[k]))
            })
        });
    }
    g.finish();
}

/// Issue 12's figures: one evaluation on a random world (planner::worlds, holdout seed
/// 1000000) with 4 and 64 discs, n = 3, at the fit of the exact route (what the swarm
/// evaluates near the end) and at the straight line.
fn random_worlds(c: &mut Criterion) {
    use planner::exact::shortest_path;
    use planner::worlds::{WorldSpec, generate};
    let mut g = c.benchmark_group("world");
    for count in [4usize, 64] {
        let spec = WorldSpec {
            discs: [count, count],
            ..WorldSpec::default()
        };
        let w = generate(&spec, 1_000_000);
        let sut = PathProblem::new(
            w.start,
            w.goal,
            &w.obstacles,
            [-10.0, 10.0],
            PathParams::default(),
        )
        .expect("valid problem");
        let route = shortest_path(w.start, w.goal, &w.obstacles)
            .expect("valid world")
            .expect("a path exists");
        let fitted = sut.fit(&route.resample(100));
        let line = sut.straight_line();
        g.bench_function(format!("discs{count}/route_fit"), |b| {
            b.iter(|| sut.cost(black_box(&fitted)))
        });
        g.bench_function(format!("discs{count}/straight_line"), |b| {
            b.iter(|| sut.cost(black_box(&line)))
        });
    }
    g.finish();
}

/// The group (in a private module: the macro's `pub fn` needs no docs there).
mod group {
    use super::{cost, evaluate, obstacles, random_worlds};
    criterion::criterion_group!(benches, cost, evaluate, obstacles, random_worlds);
}
criterion_main!(group::benches);
