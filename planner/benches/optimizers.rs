//! One `step` of each optimizer at N = 100, on the 6-D Rastrigin function (`step/<alg>`) and
//! on the paper-static path cost (`step_path/<alg>`, n = 3, 100 samples, 4 obstacles). `tau`
//! sweeps [0, 1) over 100 steps and then starts again, so the figure is the average over a
//! run's phases (exploration early, besiege and dives late).
//!
//! Issue 12's loop overhead: `loop_path/<alg>` is a whole `minimize` on the paper-static path
//! cost (N = 100, 3000 evaluations, seed 1) per evaluation (criterion's throughput), and
//! `replay_path/<alg>` evaluates the very points that run evaluated, in its order, with
//! nothing else: the ratio of the two is what the optimizer loop adds to the bare
//! evaluation on the same inputs.
//!
//! Run: `cargo bench -p planner --bench optimizers -- --warm-up-time 1 --measurement-time 3`;
//! medians in `target/criterion/<group>/<alg>/new/estimates.json`.

#![allow(missing_docs)] // criterion_group! generates an undocumented `pub fn benches`

use std::cell::RefCell;

use criterion::{BenchmarkId, Criterion, Throughput, black_box, criterion_group, criterion_main};
use ipc_types::{Disc, Point2};
use planner::optim::testfns::Rastrigin;
use planner::optim::{Algorithm, Budget, Init, Objective, Rng, Swarm, build, local, minimize};
use planner::path::{PathParams, PathProblem};
use rand::SeedableRng;

fn paper_static() -> PathProblem {
    let discs = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    let (start, goal) = (Point2::new(0.0, 2.0), Point2::new(6.0, 6.0));
    PathProblem::new(start, goal, &discs, [-10.0, 10.0], PathParams::default())
        .expect("paper-static is valid")
}

fn step(c: &mut Criterion) {
    step_on(c, "step", &Rastrigin::new(6));
    step_on(c, "step_path", &paper_static());
}

/// `f` that records every point it is asked to evaluate.
struct Recording<'a> {
    f: &'a dyn Objective,
    points: RefCell<Vec<f64>>,
}

impl Objective for Recording<'_> {
    fn dim(&self) -> usize {
        self.f.dim()
    }
    fn lower(&self, j: usize) -> f64 {
        self.f.lower(j)
    }
    fn upper(&self, j: usize) -> f64 {
        self.f.upper(j)
    }
    fn cost(&self, x: &[f64]) -> f64 {
        self.points.borrow_mut().extend_from_slice(x);
        self.f.cost(x)
    }
}

const LOOP_EVALS: u64 = 3000;

fn run(alg: Algorithm, f: &dyn Objective) -> u64 {
    let mut opt = build(alg);
    let mut rng = Rng::seed_from_u64(1);
    let budget = Budget::Evaluations(LOOP_EVALS);
    minimize(&mut *opt, f, Init::Uniform, 100, budget, &mut rng).evals
}

fn optimizer_loop(c: &mut Criterion) {
    let path = paper_static();
    for alg in Algorithm::ALL {
        let rec = Recording {
            f: &path,
            points: RefCell::new(Vec::new()),
        };
        let evals = run(alg, &rec);
        let points = rec.points.into_inner();
        assert_eq!(points.len() as u64, evals * path.dim() as u64);
        let mut group = c.benchmark_group("loop_path");
        group.throughput(Throughput::Elements(evals));
        group.bench_function(BenchmarkId::from_parameter(alg), |b| {
            b.iter(|| run(alg, &path))
        });
        group.finish();
        let mut group = c.benchmark_group("replay_path");
        group.throughput(Throughput::Elements(evals));
        group.bench_function(BenchmarkId::from_parameter(alg), |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for x in points.chunks_exact(path.dim()) {
                    sum += path.cost(black_box(x));
                }
                sum
            })
        });
        group.finish();
    }
}

fn step_on(c: &mut Criterion, name: &str, f: &dyn Objective) {
    let mut group = c.benchmark_group(name);
    for alg in Algorithm::ALL {
        let mut opt = build(alg);
        let mut rng = Rng::seed_from_u64(1);
        let mut s = Swarm::new(f, 100);
        (0..s.n).for_each(|i| s.place_uniform(i, &mut rng));
        opt.init(&mut s, f, &mut rng);
        let mut t = 0usize;
        group.bench_function(BenchmarkId::from_parameter(alg), |b| {
            b.iter(|| {
                (s.t, s.tau) = (t, (t % 100) as f64 / 100.0);
                opt.step(&mut s, f, &mut rng);
                t += 1;
            })
        });
    }
    group.finish();
}

fn refine(c: &mut Criterion) {
    let f = Rastrigin::new(6);
    let mut scratch = local::LocalScratch::new(6);
    c.bench_function("local/refine_500_evals", |b| {
        b.iter(|| {
            let mut x = [0.31, -0.42, 0.25, 0.11, -0.29, 0.07];
            let mut fx = planner::optim::Objective::cost(&f, &x);
            local::refine(&f, &mut x, &mut fx, 500, &mut scratch)
        })
    });
}

criterion_group!(benches, step, optimizer_loop, refine);
criterion_main!(benches);
