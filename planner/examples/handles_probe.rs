//! Probe (tuning aid, tune seeds only): for each world, which n fits the grown exact route.
use planner::exact::shortest_path;
use planner::path::{PathParams, PathProblem, polyline_length};
use planner::worlds::{WorldSpec, generate};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let lo: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(8);
    let hi: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    let spec = WorldSpec {
        discs: [lo, hi],
        ..WorldSpec::default()
    };
    for seed in 0..30u64 {
        let w = generate(&spec, seed);
        let mut line = format!("{seed:3} {:2}", w.obstacles.len());
        for m in [0.05, 0.15, 0.3] {
            let grown: Vec<_> = w.obstacles.iter().map(|d| d.inflated(m)).collect();
            let Ok(Some(r)) = shortest_path(w.start, w.goal, &grown) else {
                continue;
            };
            let route = r.resample(100);
            let rl = polyline_length(&route);
            line += &format!(" | m{m}:");
            for n in 3..=12 {
                let p = PathParams {
                    handles: n,
                    ..PathParams::default()
                };
                let pr = PathProblem::new(w.start, w.goal, &w.obstacles, [-10.0, 10.0], p).unwrap();
                let e = pr.evaluate(&pr.fit(&route));
                line += &format!(
                    " {}{:.1}",
                    if e.collision_free { "+" } else { "-" },
                    100.0 * (e.length / rl - 1.0)
                );
            }
        }
        println!("{line}");
    }
}
