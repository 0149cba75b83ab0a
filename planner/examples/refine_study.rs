//! What the refined variant's local polish buys, and why it polishes a smooth surrogate.
//!
//! From seeds fitted to the exact shortest route (the obstacles grown by 0, 0.05 and 0.1 m),
//! it polishes with three local searches and prints the gap to the exact optimum:
//! Hooke-Jeeves on the paper's cost, (1+1)-CMA-ES on the paper's cost, and (1+1)-CMA-ES on
//! the smooth surrogate ([`planner::path::SmoothCost`]).
//!
//! ```text
//! cargo run --release -p planner-daemon --example refine_study -- scenarios/paper-static.toml
//! ```

use std::error::Error;

use ipc_types::scenario::Scenario;
use planner::exact::ExactSolver;
use planner::optim::cma::{CmaScratch, polish};
use planner::optim::local::{LocalScratch, refine};
use planner::optim::{Allowance, Budget, Clock, Objective, Rng};
use planner::path::{PathParams, PathProblem, SmoothCost};
use rand::SeedableRng;

/// Evaluations each polish may spend.
const EVALS: u64 = 6_000;
/// The refined planner's safety margin and surrogate weight.
const MARGIN: f64 = 0.005;
const RHO: f64 = 1e3;

fn main() -> Result<(), Box<dyn Error>> {
    let file = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/paper-static.toml".into());
    let sc = Scenario::load(&file)?;
    let bounds = [sc.lb, sc.ub];
    let report = PathProblem::new(
        sc.start,
        sc.goal,
        &sc.obstacles,
        bounds,
        PathParams::default(),
    )?;
    let margin = PathParams {
        clearance: MARGIN,
        ..PathParams::default()
    };
    let guarded = PathProblem::new(sc.start, sc.goal, &sc.obstacles, bounds, margin)?;
    let smooth = SmoothCost::new(&report, RHO, MARGIN);
    let mut exact = ExactSolver::new();
    let optimum = exact
        .solve(sc.start, sc.goal, &sc.obstacles)?
        .ok_or("no collision-free path exists")?
        .length;
    println!("{}: exact shortest path {optimum:.4} m", sc.name);
    println!("seed (route margin)  fit gap   HJ on cost   CMA on cost   CMA on surrogate");
    let gap = |z: &[f64]| {
        let e = report.evaluate(z);
        let mark = if e.collision_free { ' ' } else { '*' };
        format!("{:+7.3} %{mark}", 100.0 * (e.length / optimum - 1.0))
    };
    for grow in [0.0, 0.05, 0.1] {
        let grown: Vec<_> = sc.obstacles.iter().map(|d| d.inflated(grow)).collect();
        let Some(route) = exact.solve(sc.start, sc.goal, &grown)? else {
            continue;
        };
        let seed = report.fit(&route.resample(report.params().samples));
        let mut hj = seed.clone();
        let mut f_hj = guarded.cost(&hj);
        let mut hj_scratch = LocalScratch::new(hj.len());
        refine(&guarded, &mut hj, &mut f_hj, EVALS, &mut hj_scratch);
        let polished = |f: &dyn Objective| {
            let mut z = seed.clone();
            let mut fz = f.cost(&z);
            let mut rng = Rng::seed_from_u64(0);
            let mut scratch = CmaScratch::new(z.len());
            let allowance = Allowance::new(Budget::Evaluations(EVALS), Clock::start());
            polish(f, &mut z, &mut fz, &allowance, &mut scratch, &mut rng);
            z
        };
        println!(
            "  fit ({grow:.2} m)       {}  {}  {}  {}",
            gap(&seed),
            gap(&hj),
            gap(&polished(&guarded)),
            gap(&polished(&smooth))
        );
    }
    println!("(* = not collision-free)");
    Ok(())
}
