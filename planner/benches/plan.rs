//! Whole plans of both variants of the hybrid on paper-static (nominal start and goal) at
//! 10, 20 and 50 ms budgets (`plan/<variant>/<ms>`), and, printed before the timings, the
//! length each reaches over seeds 0..19 (median and worst gap to the exact shortest path,
//! collision-free count).
//! Run: `cargo bench -p planner --bench plan -- --warm-up-time 1 --measurement-time 5`.

#![allow(missing_docs)] // criterion_group! generates an undocumented `pub fn benches`

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ipc_types::{Disc, Point2};
use planner::optim::Budget;
use planner::plan::{Planner, PlannerConfig, Variant, World};

const DISCS: [Disc; 4] = [
    Disc::new(2.5, 0.0, 1.0),
    Disc::new(4.0, 4.4, 1.5),
    Disc::new(7.0, 2.0, 1.2),
    Disc::new(1.0, 3.0, 0.8),
];
const EXACT: f64 = 7.968500928920221;

fn planner(variant: Variant, seed: u64) -> Planner {
    let cfg = PlannerConfig {
        variant,
        warm_start: false,
        ..PlannerConfig::default()
    };
    Planner::new(cfg, seed).expect("valid configuration")
}

fn plan(c: &mut Criterion) {
    let world = World {
        start: Point2::new(0.0, 2.0),
        goal: Point2::new(6.0, 6.0),
        obstacles: &DISCS,
    };
    let mut group = c.benchmark_group("plan");
    for variant in [Variant::Paper, Variant::Refined] {
        for ms in [10u64, 20, 50] {
            let budget = Budget::Time(Duration::from_millis(ms));
            let mut gaps = Vec::new();
            let mut free = 0;
            for seed in 0..20 {
                let p = planner(variant, seed).plan(&world, budget).expect("plan");
                gaps.push(100.0 * (p.eval.length / EXACT - 1.0));
                free += usize::from(p.eval.collision_free);
            }
            gaps.sort_by(f64::total_cmp);
            eprintln!(
                "plan/{variant}/{ms} ms: median gap {:.3} %, worst {:.3} %, collision-free {free}/20",
                (gaps[9] + gaps[10]) / 2.0,
                gaps[19]
            );
            let mut sut = planner(variant, 0);
            group.bench_function(BenchmarkId::new(variant.name(), ms), |b| {
                b.iter(|| sut.plan(&world, budget).expect("plan"))
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = plan
}
criterion_main!(benches);
