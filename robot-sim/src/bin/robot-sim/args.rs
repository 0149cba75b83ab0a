//! The simulator's command line ([`Args`]) and what it turns into ([`SimConfig`]): the
//! scenario with its overrides, the start pose and goal, the sampling time and the
//! [`SimParams`]. Pure apart from reading the scenario file.
//!
//! A bad scenario file, a flag value that does not fit the scenario and clap's own range
//! checks all exit 2 (`node_runtime::exit`); anything else exits 1.

use std::time::Duration;

use clap::Parser;
use ipc_types::scenario::Scenario;
use ipc_types::{Point2, Pose2, STATIC_PERIOD_S};
use node_runtime::cli::{NodeArgs, ProfileArgs};
use node_runtime::ranges::{self, int, real};
use robot_sim::{Caution, EncoderNoise, SafetyParams, SimParams};

/// Simulates the differential-drive robot: follows the latest planned path at a fixed
/// sampling time, simulates wheel encoders, and publishes odometry, ground truth, status
/// and ground-truth collisions.
#[derive(Debug, Clone, Parser)]
#[command(name = "robot-sim", version)]
pub struct Args {
    /// Scenario (start pose, goal, obstacle period), namespace and domain.
    #[command(flatten)]
    pub node: NodeArgs,
    /// Sampling time (ms, 1 to 1000): one integration step and one RobotState per tick.
    #[arg(long, default_value_t = 20.0, value_parser = real(&ranges::DT_MS), allow_hyphen_values = true)]
    pub dt_ms: f64,
    /// Robot disc radius for the ground-truth collision judgement (m, 0 to 10).
    #[arg(long, default_value_t = 0.2, value_parser = real(&ranges::ROBOT_RADIUS), allow_hyphen_values = true)]
    pub robot_radius: f64,
    /// The robot stops when the path is older than this many obstacle periods (0.001 to 1e6).
    #[arg(long, default_value_t = 3.0, value_parser = real(&ranges::SIM_STALE_PERIODS), allow_hyphen_values = true)]
    pub stale_periods: f64,
    /// Obstacle period override (ms, 1 to 3600000; default: the scenario's period_s, or
    /// 200 ms for a static scenario); sets the path's maximum age with --stale-periods.
    #[arg(long, value_parser = real(&ranges::PERIOD_MS), allow_hyphen_values = true)]
    pub period_ms: Option<f64>,
    /// Wheel slip: relative std. dev. of each wheel's measured rotation per step (0 to 1; 0 =
    /// off).
    #[arg(long, default_value_t = 0.0, value_parser = real(&ranges::SLIP), allow_hyphen_values = true)]
    pub slip: f64,
    /// Encoder tick noise: std. dev. in ticks per wheel and step (0 to 1000000; 0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = real(&ranges::TICK_NOISE), allow_hyphen_values = true)]
    pub tick_noise: f64,
    /// Seed of the encoder noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Encoder ticks per wheel revolution (1 to 1000000).
    #[arg(long, default_value_t = 1024, value_parser = int::<u32>(&ranges::TICKS_PER_REV))]
    pub ticks_per_rev: u32,
    /// The dynamic safety profile (`--profile cautious|lean`, `--lean`): this simulator
    /// takes the robot's half, how far ahead its safety layer grows a moving obstacle's
    /// region (cautious: by each step of its look-ahead; lean: only where the speed bound
    /// reaches since the snapshot). Pair it with `planner-daemon --profile`, as `launch` does.
    #[command(flatten)]
    pub profile: ProfileArgs,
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
    /// The simulator's parameters (drive and follower: the paper's defaults).
    pub params: SimParams,
}

impl SimConfig {
    /// Loads the scenario and applies every flag.
    pub fn from_args(args: &Args) -> anyhow::Result<Self> {
        let scenario = args.node.load_scenario()?;
        let namespace = args.node.namespace(&scenario)?;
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
        let params = SimParams {
            safety: params.safety.map(|s| SafetyParams {
                caution: Caution::from(args.profile.profile()),
                ..s
            }),
            ..params
        };
        Ok(Self {
            start: Pose2::new(scenario.start.x, scenario.start.y, scenario.start_heading),
            goal: scenario.goal,
            dt: Duration::from_secs_f64(args.dt_ms / 1e3),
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

    fn config(extra: &[&str]) -> anyhow::Result<SimConfig> {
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
            &["--profile", "sideways"],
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
        assert_eq!(c.params.max_path_age_ns, 600_000_000);
        assert_eq!((c.params.robot_radius, c.params.ticks_per_rev), (0.2, 1024));
        assert_eq!(c.params.noise, EncoderNoise::default());
        assert_eq!(c.params.safety, SimParams::default().safety);
        let lean = config(&["--scenario", DYNAMIC, "--profile", "lean"]).unwrap();
        let layer = lean.params.safety.expect("the layer stays on");
        assert_eq!(layer.caution, Caution::Now);
        assert_eq!(
            SafetyParams {
                caution: Caution::Ahead,
                ..layer
            },
            SafetyParams::default(),
            "only the caution changes"
        );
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
    fn a_start_inside_an_obstacle_and_a_missing_file_are_bad_input() {
        let e = config(&["--scenario", STATIC, "--start", "2.5,0"]).unwrap_err();
        assert_eq!(
            e.downcast_ref::<node_runtime::BadInput>().unwrap().what,
            "--start"
        );
        let e = config(&["--scenario", "missing.toml"]).unwrap_err();
        assert_eq!(node_runtime::exit_code(&e), std::process::ExitCode::from(2));
    }
}
