//! One dynamic trial, cycle by cycle: what the replanner published and what the robot did.
//!
//! ```text
//! cargo run --release -p study --example trace -- scenarios/paper-dynamic.toml 16 [max_s]
//! ```
//! Prints one line per planning cycle (time, robot position, speed, distance driven and
//! status bits, path status, reason, the path's length and end point, clearance) and every
//! contact, for finding out why a trial of the Monte Carlo study ended as it did. Uses the study's defaults (refined hybrid, 10 000
//! evaluations per replan, the daemon's reaction to moving obstacles).

use ipc_types::scenario::Scenario;
use ipc_types::{Pose2, path_reason_name, path_status_name};
use obstacle_feed::{Dynamics, ObstacleField};
use planner::Planner;
use planner::optim::Budget;
use planner::path::PathParams;
use planner::plan::PlannerConfig;
use planner::replan::Replanner;
use robot_sim::{Motion, Sim, SimParams};
use study::closed_loop::{ClosedLoop, LoopTiming};
use study::montecarlo::DynamicParams;
use study::trial::TrialDraw;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map_or("scenarios/paper-dynamic.toml", String::as_str);
    let k: u64 = args.get(2).map_or(Ok(0), |s| s.parse())?;
    let max_s: f64 = args.get(3).map_or(Ok(60.0), |s| s.parse())?;
    let scn = Scenario::load(file)?;
    let mut params = DynamicParams::default();
    if let Ok(mp) = std::env::var("MP") {
        params.replan.motion_periods = mp.parse()?;
    }
    let dynamics = scn.dynamics.map(|d| Dynamics {
        period_s: d.period_s,
        radius: d.radius,
        max_step: d.max_step,
    });
    let field = ObstacleField::new(&scn.obstacles, dynamics, k)?;
    let (start, goal) = scn.trial_endpoints(k, params.clearance);
    let period = dynamics.map_or(0.2, |d| d.period_s);
    let sim = Sim::new(
        SimParams {
            robot_radius: params.robot_radius,
            max_path_age_ns: (params.stale_periods * period * 1e9) as u64,
            ..SimParams::default()
        },
        Pose2::new(start.x, start.y, scn.start_heading),
        goal,
    )?;
    let cfg = PlannerConfig {
        path: PathParams {
            clearance: params.clearance,
            ..PathParams::default()
        },
        bounds: [scn.lb, scn.ub],
        ..PlannerConfig::default()
    };
    let replanner = Replanner::new(
        Planner::new(cfg, k)?,
        Budget::Evaluations(10_000),
        start,
        goal,
    )
    .with_config(params.replan);
    let timing = LoopTiming {
        dt: params.dt,
        period_ticks: (period / params.dt).round() as u64,
        latency_ns: (params.latency_s * 1e9) as u64,
    };
    let mut run = ClosedLoop::new(field, replanner, sim, timing);
    println!("trial {k}: start {start:?} goal {goal:?}");
    let mut contacts = 0;
    while run.ticks() as f64 * params.dt < max_s && run.sim().motion() != Motion::Reached {
        let before = run.state().copied().unwrap_or_default();
        let cycle = run.step();
        let t = run.ticks() as f64 * params.dt;
        let s = run.state().copied().unwrap_or_default();
        if let Some(c) = cycle {
            let m = c.msg;
            let points: Vec<_> = m.points().collect();
            let len: f64 = points.windows(2).map(|w| w[0].dist(w[1])).sum();
            let end = points.last().map_or((f64::NAN, f64::NAN), |p| (p.x, p.y));
            println!(
                "{t:6.2} s  at ({:6.2}, {:6.2}) v {:5.2} driven {:6.2} m  bits {:3}  path {:8} {:15} \
                 {len:5.2} m to ({:5.2}, {:5.2}) clear {:+.3}  (before: v {:5.2} bits {})",
                s.truth.x,
                s.truth.y,
                s.v_mps,
                run.sim().distance(),
                s.status,
                path_status_name(m.status).unwrap_or("?"),
                path_reason_name(m.reason).unwrap_or("?"),
                end.0,
                end.1,
                m.min_clearance_m,
                before.v_mps,
                before.status,
            );
        }
        for c in &run.contacts()[contacts..] {
            println!("        CONTACT {}", c.describe());
        }
        contacts = run.contacts().len();
    }
    println!(
        "end: {:?} after {:.2} s, {} contacts, trapped {}",
        run.sim().motion(),
        run.ticks() as f64 * params.dt,
        run.contacts().len(),
        run.replanner().trapped()
    );
    Ok(())
}
