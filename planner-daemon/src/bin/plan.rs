//! `plan`: plan one path on a scenario file, or evaluate one decision vector.
//!
//! ```text
//! cargo run --release --bin plan -- --scenario scenarios/paper-static.toml --json
//! cargo run --release --bin plan -- --scenario scenarios/paper-static.toml \
//!     --evaluate 1.5,3,4.5,3,4,5
//! ```
//! Errors (bad flags, unknown algorithm, start or goal inside an obstacle or outside the
//! bounds) print one line and exit with code 2.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use ipc_types::Point2;
use ipc_types::cli::{parse_point, parse_vector};
use ipc_types::scenario::Scenario;
use planner_daemon::exact::shortest_path;
use planner_daemon::optim::{Algorithm, Budget};
use planner_daemon::path::{PathEval, PathParams, PathProblem};
use planner_daemon::planner::{Plan, Planner, PlannerConfig, Variant, World};
use serde_json::{Value, json};

/// Plan one collision-free path with the hybrid HHO-AVOA (or a baseline) on a scenario.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// Scenario file (TOML, see SPEC §1).
    #[arg(long)]
    scenario: PathBuf,
    /// Start override "x,y" (m).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    start: Option<Point2>,
    /// Goal override "x,y" (m).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    goal: Option<Point2>,
    /// Optimizer: hybrid, hho, avoa, woa, gwo or sca.
    #[arg(long, default_value = "hybrid")]
    algorithm: Algorithm,
    /// paper (as published) or refined (seeded from exact routes, locally refined).
    #[arg(long, default_value = "refined")]
    variant: Variant,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Population size N (>= 4).
    #[arg(long, default_value_t = 100)]
    agents: usize,
    /// Number of handling points n (decision vector of 2n numbers).
    #[arg(long, default_value_t = 3)]
    handles: usize,
    /// Obstacle inflation (m): robot radius plus margin; 0 = point robot as in the paper.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    clearance: f64,
    /// Wall-time budget (ms); the default when no budget is given is 100 ms.
    #[arg(long, group = "budget", allow_hyphen_values = true)]
    budget_ms: Option<f64>,
    /// Evaluation budget.
    #[arg(long, group = "budget")]
    max_evals: Option<u64>,
    /// Iteration budget.
    #[arg(long, group = "budget")]
    max_iters: Option<usize>,
    /// Evaluate this decision vector x1,..,xn,y1,..,yn instead of optimising.
    #[arg(long, value_parser = parse_decision, allow_hyphen_values = true)]
    evaluate: Option<Decision>,
    /// Print one JSON object instead of a human summary.
    #[arg(long)]
    json: bool,
}

/// A decision vector given on the command line.
#[derive(Debug, Clone)]
struct Decision(Vec<f64>);

fn parse_decision(s: &str) -> Result<Decision, String> {
    parse_vector(s).map(Decision)
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) => return ipc_types::cli::flag_error("plan", &e),
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("plan: error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let mut scenario = Scenario::load(&args.scenario).map_err(|e| e.to_string())?;
    if let Some(p) = args.start {
        scenario = scenario.with_start(p).map_err(|e| e.to_string())?;
    }
    if let Some(p) = args.goal {
        scenario = scenario.with_goal(p).map_err(|e| e.to_string())?;
    }
    let budget = budget(args)?;
    if args.handles == 0 {
        return Err("--handles must be at least 1".into());
    }
    if args.agents < 4 {
        return Err(format!("--agents must be at least 4, got {}", args.agents));
    }
    if !(args.clearance.is_finite() && args.clearance >= 0.0) {
        return Err(format!("--clearance must be >= 0, got {}", args.clearance));
    }
    let (start, goal) = (scenario.start, scenario.goal);
    for (what, p) in [("start", start), ("goal", goal)] {
        if let Some(i) = scenario
            .obstacles
            .iter()
            .position(|d| d.inflated(args.clearance).contains(p))
        {
            return Err(format!(
                "{what} ({}, {}) is inside obstacle {i} inflated by the clearance {} m",
                p.x, p.y, args.clearance
            ));
        }
    }
    let path = PathParams {
        handles: args.handles,
        clearance: args.clearance,
        ..PathParams::default()
    };
    let inflated: Vec<_> = scenario
        .obstacles
        .iter()
        .map(|d| d.inflated(args.clearance))
        .collect();
    let exact = shortest_path(start, goal, &inflated)
        .map_err(|e| e.to_string())?
        .map(|sp| sp.length);

    if let Some(Decision(z)) = &args.evaluate {
        let problem = PathProblem::new(
            start,
            goal,
            &scenario.obstacles,
            [scenario.lb, scenario.ub],
            path,
        )
        .map_err(|e| e.to_string())?;
        if z.len() != problem.dim() {
            return Err(format!(
                "--evaluate needs {} numbers (x1..x{n},y1..y{n}), got {}",
                problem.dim(),
                z.len(),
                n = args.handles
            ));
        }
        let eval = problem.evaluate(z);
        let mut waypoints = Vec::new();
        problem.samples_into(z, &mut waypoints);
        let mut out = eval_json(&eval, z, &waypoints, exact);
        out["scenario"] = json!(&scenario.name);
        return print(args.json, &out);
    }

    let cfg = PlannerConfig {
        algorithm: args.algorithm,
        variant: args.variant,
        agents: args.agents,
        path,
        bounds: [scenario.lb, scenario.ub],
        warm_start: false,
        ..PlannerConfig::default()
    };
    let mut planner = Planner::new(cfg, args.seed).map_err(|e| e.to_string())?;
    let world = World {
        start,
        goal,
        obstacles: &scenario.obstacles,
    };
    let plan = planner.plan(&world, budget).map_err(|e| e.to_string())?;
    let out = plan_json(args, &scenario.name, &plan, exact);
    print(args.json, &out)
}

fn budget(args: &Args) -> Result<Budget, String> {
    match (args.budget_ms, args.max_evals, args.max_iters) {
        (Some(ms), _, _) if !(ms.is_finite() && ms > 0.0) => {
            Err(format!("--budget-ms must be > 0, got {ms}"))
        }
        (Some(ms), _, _) => Ok(Budget::Time(Duration::from_secs_f64(ms / 1e3))),
        (_, Some(0), _) => Err("--max-evals must be > 0".into()),
        (_, Some(e), _) => Ok(Budget::Evaluations(e)),
        (_, _, Some(0)) => Err("--max-iters must be > 0".into()),
        (_, _, Some(t)) => Ok(Budget::Iterations(t)),
        _ => Ok(Budget::Time(Duration::from_millis(100))),
    }
}

fn points(p: &[Point2]) -> Value {
    Value::Array(p.iter().map(|p| json!([p.x, p.y])).collect())
}

fn eval_json(eval: &PathEval, z: &[f64], waypoints: &[Point2], exact: Option<f64>) -> Value {
    let n = z.len() / 2;
    let handles: Vec<Point2> = (0..n).map(|k| Point2::new(z[k], z[n + k])).collect();
    json!({
        "cost": eval.cost,
        "length": eval.length,
        "violation": eval.violation,
        "duration": eval.duration,
        "min_clearance": eval.min_clearance,
        "feasible": eval.feasible,
        "collision_free": eval.collision_free,
        "exact_length": exact,
        "gap": exact.map(|l| eval.length / l - 1.0),
        "handling_points": points(&handles),
        "waypoints": points(waypoints),
    })
}

fn plan_json(args: &Args, scenario: &str, plan: &Plan, exact: Option<f64>) -> Value {
    let mut out = eval_json(&plan.eval, &plan.z, &plan.waypoints, exact);
    out["scenario"] = json!(scenario);
    out["algorithm"] = json!(args.algorithm.to_string());
    out["variant"] = json!(args.variant.name());
    out["seed"] = json!(args.seed);
    out["agents"] = json!(args.agents);
    out["evals"] = json!(plan.evals);
    out["iterations"] = json!(plan.iterations);
    out["elapsed_ms"] = json!(plan.elapsed.as_secs_f64() * 1e3);
    out["convergence"] = Value::Array(
        plan.convergence
            .iter()
            .map(|c| json!([c.elapsed_ms, c.evals, c.best]))
            .collect(),
    );
    out
}

fn print(as_json: bool, out: &Value) -> Result<(), String> {
    if as_json {
        println!("{out}");
        return Ok(());
    }
    let f = |k: &str| out[k].as_f64().unwrap_or(f64::NAN);
    if let Some(alg) = out["algorithm"].as_str() {
        println!(
            "{} ({}) on {}: {} iterations, {} evaluations in {:.1} ms",
            alg,
            out["variant"].as_str().unwrap_or(""),
            out["scenario"].as_str().unwrap_or(""),
            out["iterations"],
            out["evals"],
            f("elapsed_ms")
        );
    }
    println!(
        "length {:.4} m, duration {:.3} s, cost {:.4}, violation {:.3e}, min clearance {:.4} m, {}",
        f("length"),
        f("duration"),
        f("cost"),
        f("violation"),
        f("min_clearance"),
        if out["collision_free"].as_bool() == Some(true) {
            "collision-free"
        } else {
            "NOT collision-free"
        }
    );
    match out["exact_length"].as_f64() {
        Some(l) => println!(
            "exact shortest path {:.4} m, gap {:+.3} %",
            l,
            100.0 * f("gap")
        ),
        None => println!("no collision-free path exists among the obstacles"),
    }
    Ok(())
}
