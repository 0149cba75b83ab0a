//! One `step` of each optimizer at N = 100, on the 6-D Rastrigin function (`step/<alg>`) and
//! on the paper-static path cost (`step_path/<alg>`, n = 3, 100 samples, 4 obstacles). `tau`
//! sweeps [0, 1) over 100 steps and then starts again, so the figure is the average over a
//! run's phases (exploration early, besiege and dives late).
//! Run: `cargo bench -p planner-daemon --bench optimizers -- --warm-up-time 1 --measurement-time 3`;
//! medians in `target/criterion/step/<alg>/new/estimates.json`.

#![allow(missing_docs)] // criterion_group! generates an undocumented `pub fn benches`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ipc_types::{Disc, Point2};
use planner::optim::testfns::Rastrigin;
use planner::optim::{Algorithm, Objective, Rng, Swarm, build, local};
use planner::path::{PathParams, PathProblem};
use rand::SeedableRng;

fn step(c: &mut Criterion) {
    step_on(c, "step", &Rastrigin::new(6));
    let discs = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    let (start, goal) = (Point2::new(0.0, 2.0), Point2::new(6.0, 6.0));
    let path = PathProblem::new(start, goal, &discs, [-10.0, 10.0], PathParams::default())
        .expect("paper-static is valid");
    step_on(c, "step_path", &path);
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

criterion_group!(benches, step, refine);
criterion_main!(benches);
