//! Tuning aid: time of one exact solve on random worlds.
use planner::exact::ExactSolver;
use planner::worlds::{WorldSpec, generate};
fn main() {
    for discs in [16usize, 32, 64] {
        let spec = WorldSpec {
            discs: [discs, discs],
            ..WorldSpec::default()
        };
        let mut ex = ExactSolver::default();
        let t = std::time::Instant::now();
        let mut k = 0;
        for seed in 0..20 {
            let w = generate(&spec, seed);
            let _ = ex.solve(w.start, w.goal, &w.obstacles);
            k += 1;
        }
        println!(
            "{discs}: {:.3} ms per solve",
            t.elapsed().as_secs_f64() * 1e3 / k as f64
        );
    }
}
