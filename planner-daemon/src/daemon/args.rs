//! The daemon's command line (clap derive). Every numeric range is checked by a value parser,
//! so a bad value exits with clap's code 2 and one line naming the flag.

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;
use ipc_types::Point2;
use ipc_types::scenario::Scenario;

use crate::optim::Algorithm;
use crate::path::{MAX_HANDLES, PathParams};
use crate::planner::{PlannerConfig, Variant};
use ipc_types::cli::{parse_namespace, parse_point, parse_prefix};

/// Replanning daemon: on every obstacle snapshot (and every new goal) plans a collision-free
/// path from the robot's odometry pose to the goal with the hybrid HHO-AVOA (or a baseline) on
/// a time budget, warm-starting from its previous population, and publishes it on
/// `replan/<namespace>/path`.
#[derive(Debug, Clone, Parser)]
#[command(name = "planner-daemon", version, about)]
pub struct Args {
    /// Scenario file (TOML): bounds, start, goal and obstacle period.
    #[arg(long, default_value = "scenarios/paper-dynamic.toml")]
    pub scenario: PathBuf,
    /// Service namespace (`replan/<NS>/...`); default: the scenario's name.
    #[arg(long, value_parser = parse_namespace)]
    pub namespace: Option<String>,
    /// iceoryx2 prefix (domain); default: $REPLAN_IOX2_PREFIX, else iceoryx2's own.
    #[arg(long, value_parser = parse_prefix)]
    pub iox_prefix: Option<String>,
    /// Start override "x,y" (m): where to plan from until a robot state arrives.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Point2>,
    /// Goal override "x,y" (m): the goal until a goal message arrives.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<Point2>,
    /// Optimizer: hybrid, hho, avoa, woa, gwo or sca.
    #[arg(long, default_value = "hybrid")]
    pub algorithm: Algorithm,
    /// paper (as published) or refined (seeded from exact routes, locally refined).
    #[arg(long, default_value = "refined")]
    pub variant: Variant,
    /// Population size N (>= 4).
    #[arg(long, default_value_t = 100, value_parser = parse_agents)]
    pub agents: usize,
    /// Handling points n (decision vector of 2n numbers), 1..=64.
    #[arg(long, default_value_t = 3, value_parser = parse_handles)]
    pub handles: usize,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Wall-time budget per planning cycle (ms, > 0).
    #[arg(long, default_value_t = 50.0, value_parser = parse_budget, allow_hyphen_values = true)]
    pub budget_ms: f64,
    /// Obstacle inflation (m, >= 0): robot radius plus margin.
    #[arg(long, default_value_t = 0.3, value_parser = parse_clearance, allow_hyphen_values = true)]
    pub clearance: f64,
    /// Grow each obstacle by this many times its largest step between snapshots over the
    /// last 10 (at most 0.5 m), so a path still clears an obstacle that moves before the next
    /// path replaces it (0 to 10; 0: off).
    #[arg(long, default_value_t = 1.5, value_parser = parse_motion_periods, allow_hyphen_values = true)]
    pub motion_periods: f64,
    /// Obstacle periods without a snapshot before the last path is declared stale (>= 1).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..))]
    pub stale_periods: u32,
}

/// The obstacle period of a static scenario (the feed's heartbeat), s.
pub const STATIC_PERIOD_S: f64 = 0.2;

impl Args {
    /// The planner configuration these flags describe, bounded by `scenario`.
    pub fn planner_config(&self, scenario: &Scenario) -> PlannerConfig {
        PlannerConfig {
            algorithm: self.algorithm,
            variant: self.variant,
            agents: self.agents,
            path: PathParams {
                handles: self.handles,
                clearance: self.clearance,
                ..PathParams::default()
            },
            bounds: [scenario.lb, scenario.ub],
            warm_start: true,
            ..PlannerConfig::default()
        }
    }

    /// The planning budget.
    pub fn budget(&self) -> Duration {
        Duration::from_secs_f64(self.budget_ms / 1e3)
    }

    /// How long without a snapshot before the path is stale: `stale_periods` obstacle periods.
    pub fn stale_after(&self, scenario: &Scenario) -> Duration {
        let period = scenario.dynamics.map_or(STATIC_PERIOD_S, |d| d.period_s);
        Duration::from_secs_f64(period * f64::from(self.stale_periods))
    }
}

fn parse_agents(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 4 => Ok(n),
        _ => Err(format!("'{s}' is not an integer >= 4")),
    }
}

fn parse_handles(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=MAX_HANDLES).contains(&n) => Ok(n),
        _ => Err(format!("'{s}' is not an integer in 1..={MAX_HANDLES}")),
    }
}

fn parse_budget(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(ms) if ms.is_finite() && ms > 0.0 && ms <= 3_600_000.0 => Ok(ms),
        _ => Err(format!("'{s}' is not a number of milliseconds > 0")),
    }
}

fn parse_motion_periods(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=10.0).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a number of periods in 0..=10")),
    }
}

fn parse_clearance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(m) if m.is_finite() && m >= 0.0 => Ok(m),
        _ => Err(format!("'{s}' is not a finite number of metres >= 0")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(extra: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(["planner-daemon"].iter().chain(extra))
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let sut = parse(&[]).unwrap();
        assert_eq!(sut.scenario, PathBuf::from("scenarios/paper-dynamic.toml"));
        assert_eq!(
            (sut.algorithm, sut.variant),
            (Algorithm::Hybrid, Variant::Refined)
        );
        assert_eq!((sut.agents, sut.handles, sut.seed), (100, 3, 0));
        assert_eq!(
            (
                sut.budget_ms,
                sut.clearance,
                sut.stale_periods,
                sut.motion_periods
            ),
            (50.0, 0.3, 3, 1.5)
        );
        assert_eq!(sut.budget(), Duration::from_millis(50));
    }

    #[test]
    fn out_of_range_values_are_rejected_naming_the_flag() {
        let cases: [&[&str]; 12] = [
            &["--motion-periods", "-1"],
            &["--motion-periods", "nan"],
            &["--budget-ms", "0"],
            &["--budget-ms", "nan"],
            &["--clearance", "-0.1"],
            &["--agents", "3"],
            &["--handles", "0"],
            &["--stale-periods", "0"],
            &["--namespace", "a/b"],
            &["--variant", "fancy"],
            &["--algorithm", "pso"],
            &["--start", "1,2,3"],
        ];
        for case in cases {
            let err = parse(case).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{case:?}");
            assert!(err.to_string().contains(case[0]), "{case:?}: {err}");
        }
    }

    #[test]
    fn negative_points_and_the_scenario_shape_the_config() {
        let sut = parse(&["--start", "-4.5,-2.5", "--handles", "5", "--clearance", "0"]).unwrap();
        assert_eq!(sut.start, Some(Point2::new(-4.5, -2.5)));
        let scenario = Scenario::parse(
            "name = \"t\"\nbounds = [-3.0, 7.0]\nstart = [0.0, 0.0]\ngoal = [1.0, 1.0]\n\
             start_heading = 0.0\nstart_jitter = 0.0\ngoal_jitter = 0.0\n",
            "inline",
        )
        .unwrap();
        let cfg = sut.planner_config(&scenario);
        assert_eq!((cfg.path.handles, cfg.path.clearance), (5, 0.0));
        assert_eq!(cfg.bounds, [-3.0, 7.0]);
        assert!(cfg.warm_start);
        assert_eq!(sut.stale_after(&scenario), Duration::from_secs_f64(0.6));
    }
}
