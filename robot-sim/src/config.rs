//! The simulator's command line ([`Args`]) and what it turns into ([`SimConfig`]): the
//! scenario with its overrides, the start pose and goal, the sampling time and the
//! [`SimParams`]. Pure apart from reading the scenario file.
//!
//! A [`FlagError`] (a flag value that does not fit the scenario) exits 2; clap's own range
//! checks exit 2 as well; anything else exits 1.

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;
use ipc_types::cli::{parse_namespace, parse_point, range_parser};
use ipc_types::scenario::Scenario;
use ipc_types::{Point2, Pose2, validate_namespace};

use crate::odometry::EncoderNoise;
use crate::sim::SimParams;

/// The obstacle period of a static scenario (the feed's heartbeat), s.
pub const STATIC_PERIOD_S: f64 = 0.2;

/// Simulates the differential-drive robot: follows the latest planned path at a fixed
/// sampling time, simulates wheel encoders, and publishes odometry, ground truth, status
/// and ground-truth collisions.
#[derive(Debug, Clone, Parser)]
#[command(name = "robot-sim", version)]
pub struct Args {
    /// Scenario file (TOML, SPEC §1): start pose, goal, obstacle period.
    #[arg(long, default_value = "scenarios/paper-dynamic.toml")]
    pub scenario: PathBuf,
    /// Service namespace: topics are `replan/<NS>/...` (default: the scenario's name).
    #[arg(long, value_parser = parse_namespace)]
    pub namespace: Option<String>,
    /// iceoryx2 domain prefix (default: $REPLAN_IOX2_PREFIX, else iceoryx2's `iox2_`).
    #[arg(long)]
    pub iox_prefix: Option<String>,
    /// Start position override "x,y" (m); the heading is the scenario's start_heading.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Point2>,
    /// Goal override "x,y" (m), pursued with goal_seq 0 until a Goal message arrives.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<Point2>,
    /// Sampling time (ms, 1 to 1000): one integration step and one RobotState per tick.
    #[arg(long, default_value_t = 20.0, value_parser = range_parser(1.0, 1000.0), allow_hyphen_values = true)]
    pub dt_ms: f64,
    /// Robot disc radius for the ground-truth collision judgement (m, 0 to 10).
    #[arg(long, default_value_t = 0.2, value_parser = range_parser(0.0, 10.0), allow_hyphen_values = true)]
    pub robot_radius: f64,
    /// The robot stops when the path is older than this many obstacle periods (0.001 to 1e6).
    #[arg(long, default_value_t = 3.0, value_parser = range_parser(1e-3, 1e6), allow_hyphen_values = true)]
    pub stale_periods: f64,
    /// Obstacle period override (ms, 1 to 3600000; default: the scenario's period_s, or
    /// 200 ms for a static scenario); sets the path's maximum age with --stale-periods.
    #[arg(long, value_parser = range_parser(1.0, 3_600_000.0), allow_hyphen_values = true)]
    pub period_ms: Option<f64>,
    /// Wheel slip: relative std. dev. of each wheel's measured rotation per step (0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = range_parser(0.0, 1.0), allow_hyphen_values = true)]
    pub slip: f64,
    /// Encoder tick noise: std. dev. in ticks per wheel and step (0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = range_parser(0.0, 1e6), allow_hyphen_values = true)]
    pub tick_noise: f64,
    /// Seed of the encoder noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Encoder ticks per wheel revolution (>= 1).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..))]
    pub ticks_per_rev: u32,
}

/// A flag value that does not fit the scenario (exit code 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{flag}: {message}")]
pub struct FlagError {
    /// The flag, without dashes.
    pub flag: &'static str,
    /// What is wrong.
    pub message: String,
}

/// Why [`SimConfig::from_args`] failed.
#[derive(Debug, thiserror::Error)]
pub enum SimConfigError {
    /// The scenario could not be loaded (exit code 1).
    #[error(transparent)]
    Scenario(#[from] ipc_types::ScenarioError),
    /// A flag does not fit (exit code 2).
    #[error(transparent)]
    Flag(#[from] FlagError),
    /// The scenario's name is not a valid namespace and none was given (exit code 1).
    #[error("the scenario name cannot be a namespace ({0}); pass --namespace")]
    Namespace(ipc_types::ServiceNameError),
}

/// Everything the simulator's node needs, validated.
#[derive(Debug, Clone)]
pub struct SimConfig {
    /// The scenario, with `--start`/`--goal` applied.
    pub scenario: Scenario,
    /// The namespace of the topics.
    pub namespace: String,
    /// Start pose: the scenario's start and start_heading.
    pub start: Pose2,
    /// The scenario goal (goal_seq 0).
    pub goal: Point2,
    /// Sampling time.
    pub dt: Duration,
    /// Obstacle period the path's maximum age is counted in.
    pub period: Duration,
    /// The simulator's parameters (drive and follower: the paper's defaults).
    pub params: SimParams,
}

impl SimConfig {
    /// Loads the scenario and applies every flag.
    pub fn from_args(args: &Args) -> Result<Self, SimConfigError> {
        let mut scenario = Scenario::load(&args.scenario)?;
        if let Some(p) = args.start {
            scenario = scenario.with_start(p).map_err(|e| FlagError {
                flag: "start",
                message: e.to_string(),
            })?;
        }
        if let Some(p) = args.goal {
            scenario = scenario.with_goal(p).map_err(|e| FlagError {
                flag: "goal",
                message: e.to_string(),
            })?;
        }
        let namespace = match &args.namespace {
            Some(ns) => ns.clone(),
            None => {
                validate_namespace(&scenario.name).map_err(SimConfigError::Namespace)?;
                scenario.name.clone()
            }
        };
        let period_s = match (args.period_ms, scenario.dynamics) {
            (Some(ms), _) => ms / 1e3,
            (None, Some(d)) => d.period_s.min(3600.0),
            (None, None) => STATIC_PERIOD_S,
        };
        let max_age_s = (args.stale_periods * period_s).min(1e9);
        let params = SimParams {
            ticks_per_rev: args.ticks_per_rev,
            noise: EncoderNoise {
                slip: args.slip,
                tick_sigma: args.tick_noise,
            },
            seed: args.seed,
            robot_radius: args.robot_radius,
            max_path_age_ns: (max_age_s * 1e9) as u64,
            ..SimParams::default()
        };
        Ok(Self {
            start: Pose2::new(scenario.start.x, scenario.start.y, scenario.start_heading),
            goal: scenario.goal,
            dt: Duration::from_secs_f64(args.dt_ms / 1e3),
            period: Duration::from_secs_f64(period_s),
            namespace,
            params,
            scenario,
        })
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    const DYNAMIC: &str = "../scenarios/paper-dynamic.toml";
    const STATIC: &str = "../scenarios/paper-static.toml";

    fn args(extra: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(["robot-sim"].iter().chain(extra))
    }

    fn config(extra: &[&str]) -> Result<SimConfig, SimConfigError> {
        SimConfig::from_args(&args(extra).unwrap())
    }

    #[test]
    fn cli_is_consistent_and_bad_values_exit_2() {
        Args::command().debug_assert();
        for bad in [
            &["--dt-ms", "0"][..],
            &["--dt-ms", "nan"],
            &["--robot-radius", "-0.1"],
            &["--stale-periods", "0"],
            &["--slip", "-1"],
            &["--tick-noise", "inf"],
            &["--ticks-per-rev", "0"],
            &["--period-ms", "0.5"],
            &["--goal", "1,2,3"],
            &["--namespace", ""],
        ] {
            assert_eq!(args(bad).unwrap_err().exit_code(), 2, "{bad:?}");
        }
    }

    #[test]
    fn defaults_come_from_the_dynamic_scenario() {
        let c = config(&["--scenario", DYNAMIC]).unwrap();
        assert_eq!(c.namespace, "paper-dynamic");
        assert_eq!(c.start, Pose2::new(-4.5, -2.5, 0.0));
        assert_eq!(c.goal, Point2::new(3.0, 1.5));
        assert_eq!(c.dt, Duration::from_millis(20));
        assert_eq!(c.period, Duration::from_millis(200));
        assert_eq!(c.params.max_path_age_ns, 600_000_000);
        assert_eq!((c.params.robot_radius, c.params.ticks_per_rev), (0.2, 1024));
        assert_eq!(c.params.noise, EncoderNoise::default());
    }

    #[test]
    fn overrides_apply_and_a_static_scenario_uses_the_heartbeat_period() {
        let c = config(&[
            "--scenario",
            STATIC,
            "--stale-periods",
            "5",
            "--dt-ms",
            "10",
            "--slip",
            "0.02",
            "--tick-noise",
            "0.5",
            "--seed",
            "4",
            "--start",
            "-1,-1",
            "--namespace",
            "x1",
        ])
        .unwrap();
        assert_eq!(c.params.max_path_age_ns, 1_000_000_000);
        assert_eq!(c.dt, Duration::from_millis(10));
        assert_eq!(c.params.noise.slip, 0.02);
        assert_eq!((c.params.noise.tick_sigma, c.params.seed), (0.5, 4));
        assert_eq!(c.start, Pose2::new(-1.0, -1.0, 0.0));
        assert_eq!(c.namespace, "x1");
        let c = config(&["--scenario", DYNAMIC, "--period-ms", "100"]).unwrap();
        assert_eq!(c.params.max_path_age_ns, 300_000_000);
    }

    #[test]
    fn a_start_inside_an_obstacle_is_a_flag_error() {
        match config(&["--scenario", STATIC, "--start", "2.5,0"]) {
            Err(SimConfigError::Flag(e)) => assert_eq!(e.flag, "start"),
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            config(&["--scenario", "missing.toml"]),
            Err(SimConfigError::Scenario(_))
        ));
    }
}
