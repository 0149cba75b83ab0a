//! `plan`: plan one path on a scenario file, or evaluate one decision vector.
//!
//! ```text
//! cargo run --release --bin plan -- --scenario scenarios/paper-static.toml --json
//! cargo run --release --bin plan -- --scenario scenarios/paper-static.toml \
//!     --evaluate 1.5,3,4.5,3,4,5
//! ```
//! Errors (bad flags, a value outside its documented range — `docs/reliability.md` —, unknown
//! algorithm, start or goal inside an obstacle or outside the bounds, `--evaluate` handling
//! points outside the bounds, `--max-evals` below one population) print one line and exit with
//! code 2. A budget that ends before the first iteration prints a warning on stderr.

use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::Parser;
use ipc_types::Point2;
use node_runtime::BadInput;
use node_runtime::cli::{WorldArgs, parse_vector};
use node_runtime::ranges::{self, int, real};
use planner::exact::shortest_path;
use planner::optim::Budget;
use planner::path::{PathEval, PathProblem};
use planner::plan::{Plan, Planner, World};
use planner_daemon::flags::{POINT_ROBOT_CLEARANCE, PlannerFlags};
use serde_json::{Value, json};

/// Plan one collision-free path with the hybrid HHO-AVOA (or a baseline) on a scenario.
#[derive(Debug, Parser)]
#[command(version)]
struct Args {
    #[command(flatten)]
    world: WorldArgs,
    #[command(flatten)]
    planner: PlannerFlags,
    /// Wall-time budget (ms, 0.1 to 3600000); the default when no budget is given is 100 ms.
    #[arg(long, group = "budget", value_parser = real(&ranges::BUDGET_MS), allow_hyphen_values = true)]
    budget_ms: Option<f64>,
    /// Evaluation budget (at least --agents: the initial population alone costs one
    /// evaluation per agent; at most 1e12). It is checked between iterations, so a run may
    /// spend up to one iteration more (a few evaluations per agent).
    #[arg(long, group = "budget", value_parser = int::<u64>(&ranges::MAX_EVALS))]
    max_evals: Option<u64>,
    /// Iteration budget (1 to 10000000).
    #[arg(long, group = "budget", value_parser = int::<usize>(&ranges::MAX_ITERS))]
    max_iters: Option<usize>,
    /// Evaluate this decision vector x1,..,xn,y1,..,yn instead of optimising (2 × --handles
    /// numbers, each inside the scenario's bounds).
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
    node_runtime::tool_main("plan", |args: Args| run(&args).map(|()| ExitCode::SUCCESS))
}

fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = args.world.load_scenario()?;
    let budget = budget(args)?;
    let clearance = args.planner.clearance_or(POINT_ROBOT_CLEARANCE);
    let (start, goal) = (scenario.start, scenario.goal);
    for (what, p) in [("start", start), ("goal", goal)] {
        if let Some(i) = scenario
            .obstacles
            .iter()
            .position(|d| d.inflated(clearance).contains(p))
        {
            return Err(BadInput::new(
                format!("--{what}"),
                format!(
                    "({}, {}) is inside obstacle {i} inflated by the clearance {clearance} m",
                    p.x, p.y
                ),
            )
            .into());
        }
    }
    let cfg = args.planner.config(&scenario, clearance, false);
    let inflated: Vec<_> = scenario
        .obstacles
        .iter()
        .map(|d| d.inflated(clearance))
        .collect();
    let exact = shortest_path(start, goal, &inflated)
        .context("exact shortest path")?
        .map(|sp| sp.length);

    if let Some(Decision(z)) = &args.evaluate {
        let problem = PathProblem::new(start, goal, &scenario.obstacles, cfg.bounds, cfg.path)
            .map_err(|e| BadInput::new("--scenario", e))?;
        if z.len() != problem.dim() {
            return Err(BadInput::new(
                "--evaluate",
                format!(
                    "needs {} numbers (x1..x{n},y1..y{n}), got {}",
                    problem.dim(),
                    z.len(),
                    n = cfg.path.handles
                ),
            )
            .into());
        }
        let [lb, ub] = cfg.bounds;
        if let Some((k, v)) = z.iter().enumerate().find(|(_, v)| !(lb..=ub).contains(*v)) {
            return Err(BadInput::new(
                "--evaluate",
                format!(
                    "number {} ({}) is outside the scenario's bounds [{lb}, {ub}] m",
                    k + 1,
                    ipc_types::ranges::num(*v)
                ),
            )
            .into());
        }
        let eval = problem.evaluate(z);
        let mut waypoints = Vec::new();
        problem.samples_into(z, &mut waypoints);
        let mut out = eval_json(&eval, z, &waypoints, exact);
        out["scenario"] = json!(&scenario.name);
        return print(args.json, &out);
    }

    let mut planner =
        Planner::new(cfg, args.planner.seed).map_err(|e| BadInput::new("planner", e))?;
    let world = World {
        start,
        goal,
        obstacles: &scenario.obstacles,
    };
    let plan = planner
        .plan(&world, budget)
        .map_err(|e| BadInput::new("--scenario", e))?;
    let mut out = plan_json(args, &scenario.name, &plan, exact);
    let too_small = plan.iterations == 0 && !plan.eval.collision_free;
    out["budget_too_small"] = json!(too_small);
    if too_small {
        eprintln!(
            "plan: warning: the budget ({}) was too small to plan: it ended after {} evaluations, \
             before the first iteration, and the path is not collision-free",
            budget_text(args),
            plan.evals
        );
    }
    print(args.json, &out)
}

/// The budget the flags give (their ranges are checked by the value parsers).
fn budget(args: &Args) -> Result<Budget, BadInput> {
    match (args.budget_ms, args.max_evals, args.max_iters) {
        (Some(ms), _, _) => Ok(Budget::Time(Duration::from_secs_f64(ms / 1e3))),
        (_, Some(e), _) if e < args.planner.agents as u64 => Err(BadInput::new(
            "--max-evals",
            format!(
                "{e} is below one population (--agents {}): the initial population alone costs \
                 {} evaluations",
                args.planner.agents, args.planner.agents
            ),
        )),
        (_, Some(e), _) => Ok(Budget::Evaluations(e)),
        (_, _, Some(t)) => Ok(Budget::Iterations(t)),
        _ => Ok(Budget::Time(Duration::from_millis(100))),
    }
}

fn budget_text(args: &Args) -> String {
    match (args.budget_ms, args.max_evals, args.max_iters) {
        (Some(ms), _, _) => format!("--budget-ms {ms}"),
        (_, Some(e), _) => format!("--max-evals {e}"),
        (_, _, Some(t)) => format!("--max-iters {t}"),
        _ => "the default 100 ms".to_owned(),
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
    out["algorithm"] = json!(args.planner.algorithm.to_string());
    out["variant"] = json!(args.planner.variant.name());
    out["seed"] = json!(args.planner.seed);
    out["agents"] = json!(args.planner.agents);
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

fn print(as_json: bool, out: &Value) -> anyhow::Result<()> {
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
