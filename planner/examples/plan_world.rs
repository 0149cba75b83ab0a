//! Tuning aid: plan one random world (tune seeds) and print the answer.
use planner::optim::Budget;
use planner::plan::{Planner, PlannerConfig, World};
use planner::worlds::{WorldSpec, generate};
use std::time::Duration;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seed: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let ms: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20.0);
    let w = generate(&WorldSpec::default(), seed);
    let cfg = PlannerConfig {
        warm_start: false,
        ..PlannerConfig::default()
    };
    let mut p = Planner::new(cfg, seed).unwrap();
    let world = World {
        start: w.start,
        goal: w.goal,
        obstacles: &w.obstacles,
    };
    let plan = p
        .plan(&world, Budget::Time(Duration::from_secs_f64(ms / 1e3)))
        .unwrap();
    let ex = plan.exact_length.unwrap_or(f64::NAN);
    println!(
        "n={} len={:.4} exact={:.4} gap={:.3}% free={} clr={:.4} evals={} conv={:?}",
        plan.handles(),
        plan.eval.length,
        ex,
        100.0 * (plan.eval.length / ex - 1.0),
        plan.eval.collision_free,
        plan.eval.min_clearance,
        plan.evals,
        plan.convergence
            .iter()
            .rev()
            .take(3)
            .map(|c| (c.evals, c.best))
            .collect::<Vec<_>>()
    );
}
