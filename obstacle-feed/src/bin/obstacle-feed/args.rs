//! The feed's command line ([`Args`]) and what it turns into ([`FeedConfig`]): the scenario
//! with its overrides applied, the obstacle field (scenario obstacles plus `--obstacles K`
//! extra ones) and the publishing period. Pure apart from reading the scenario file.
//!
//! Errors are split so the binary can pick its exit code: a [`FlagError`] (a flag's value
//! is out of range or does not fit the scenario) exits 2, anything else exits 1.

use std::time::Duration;

use clap::Parser;
use ipc_types::scenario::Scenario;
use ipc_types::{Disc, Dynamics, MAX_OBSTACLES, MAX_SPEED_BOUND_MPS, STATIC_PERIOD_S};
use node_runtime::BadInput;
use node_runtime::cli::NodeArgs;
use node_runtime::ranges::{self, int, real};
use obstacle_feed::{ObstacleField, extra_obstacles};

/// Radius range (m) of the `--obstacles` extra obstacles.
pub const EXTRA_RADIUS: [f64; 2] = [0.3, 1.0];
/// Mixed into `--seed` for the extra obstacles' placement, so it does not replay the motion.
pub const EXTRA_SEED_SALT: u64 = 0x0b57_ac1e_5eed_0001;

/// Publishes the obstacle snapshot of a scenario every period, moving the obstacles as
/// SPEC §6 says (seeded); a static scenario is republished unchanged as a heartbeat.
#[derive(Debug, Clone, Parser)]
#[command(name = "obstacle-feed", version)]
pub struct Args {
    /// Scenario, namespace and domain (extra obstacles keep clear of the start and goal).
    #[command(flatten)]
    pub node: NodeArgs,
    /// Seed of the obstacle motion and of the extra obstacles' placement.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Period override (ms, 1 to 3600000): the dynamics' `period_s`, or the heartbeat of a
    /// static scenario (default 200 ms).
    #[arg(long, value_parser = real(&ranges::PERIOD_MS), allow_hyphen_values = true)]
    pub period_ms: Option<f64>,
    /// Largest obstacle step per period override (m, 0 to 10000); dynamic scenarios only, and
    /// min(max_step, 2 radius) / period at most 50 m/s (the speed bound a snapshot carries).
    #[arg(long, value_parser = real(&ranges::MAX_STEP), allow_hyphen_values = true)]
    pub max_step: Option<f64>,
    /// Extra obstacles placed at random (reproducible from --seed), radius 0.3..1.0 m,
    /// clear of start, goal and each other (0 to 64; the total is capped at 64).
    #[arg(long, default_value_t = 0, value_parser = int::<usize>(&ranges::OBSTACLES))]
    pub obstacles: usize,
}

/// Everything the feed's node needs, validated.
#[derive(Debug, Clone)]
pub struct FeedConfig {
    /// The scenario, with `--start`/`--goal` applied.
    pub scenario: Scenario,
    /// The namespace of the topics.
    pub namespace: String,
    /// Time between two snapshots.
    pub period: Duration,
    /// The obstacles, ready to move (dynamics with the overrides applied).
    pub field: ObstacleField,
    /// How many of the field's obstacles are `--obstacles` extras (the last ones).
    pub extra: usize,
}

impl FeedConfig {
    /// Loads the scenario and applies every flag.
    pub fn from_args(args: &Args) -> anyhow::Result<Self> {
        let scenario = args.node.load_scenario()?;
        let namespace = args.node.namespace(&scenario)?;
        let dynamics = dynamics(&scenario, args)?;
        let period_s = dynamics
            .map_or(args.period_ms.map_or(STATIC_PERIOD_S, |ms| ms / 1e3), |d| {
                d.period_s
            });
        let homes = homes(&scenario, args)?;
        let field = ObstacleField::new(&homes, dynamics, args.seed)
            .map_err(|e| BadInput::new("--scenario", e))?;
        Ok(Self {
            period: Duration::try_from_secs_f64(period_s).map_err(|_| {
                BadInput::new("--period-ms", format!("{period_s} s is no duration"))
            })?,
            namespace,
            field,
            extra: args.obstacles,
            scenario,
        })
    }
}

/// The scenario's dynamics with `--period-ms` / `--max-step` applied.
fn dynamics(scenario: &Scenario, args: &Args) -> Result<Option<Dynamics>, BadInput> {
    let Some(mut d) = scenario.dynamics else {
        if let Some(m) = args.max_step {
            return Err(BadInput::new(
                "--max-step",
                format!("{m} given, but scenario `{}` is static", scenario.name),
            ));
        }
        return Ok(None);
    };
    if let Some(ms) = args.period_ms {
        d.period_s = ms / 1e3;
    }
    if let Some(m) = args.max_step {
        d.max_step = m;
    }
    let speed = d.max_step.min(2.0 * d.radius) / d.period_s;
    if speed > MAX_SPEED_BOUND_MPS {
        let flag = if args.max_step.is_some() {
            "--max-step"
        } else {
            "--period-ms"
        };
        return Err(BadInput::new(
            flag,
            format!(
                "max_step {} m per period {} s is {speed} m/s, above the {MAX_SPEED_BOUND_MPS} m/s \
                 a snapshot's speed bound may carry",
                d.max_step, d.period_s
            ),
        ));
    }
    Ok(Some(d))
}

/// The scenario's obstacles plus `--obstacles` extra ones.
fn homes(scenario: &Scenario, args: &Args) -> Result<Vec<Disc>, BadInput> {
    let k = args.obstacles;
    let have = scenario.obstacles.len();
    if have + k > MAX_OBSTACLES {
        return Err(BadInput::new(
            "--obstacles",
            format!(
                "{k} extra + {have} in the scenario = {} obstacles, more than the {MAX_OBSTACLES} a snapshot holds (at most {} extra)",
                have + k,
                MAX_OBSTACLES - have
            ),
        ));
    }
    let mut homes = scenario.obstacles.clone();
    if k > 0 {
        let extra = extra_obstacles(
            [scenario.lb, scenario.ub],
            scenario.start,
            scenario.goal,
            &scenario.obstacles,
            k,
            EXTRA_RADIUS,
            args.seed ^ EXTRA_SEED_SALT,
        )
        .map_err(|e| BadInput::new("--obstacles", e))?;
        homes.extend(extra);
    }
    Ok(homes)
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;
    use ipc_types::{Header, Point2};

    const DYNAMIC: &str = "../scenarios/paper-dynamic.toml";
    const STATIC: &str = "../scenarios/paper-static.toml";

    fn args(extra: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(["obstacle-feed"].iter().chain(extra))
    }

    fn config(extra: &[&str]) -> anyhow::Result<FeedConfig> {
        FeedConfig::from_args(&args(extra).unwrap())
    }

    #[test]
    fn cli_is_consistent_and_defaults_are_the_documented_ones() {
        Args::command().debug_assert();
        let a = args(&[]).unwrap();
        assert_eq!(
            a.node.world.scenario,
            std::path::PathBuf::from("scenarios/paper-dynamic.toml")
        );
        assert_eq!((a.seed, a.obstacles), (0, 0));
        assert!(a.period_ms.is_none() && a.max_step.is_none() && a.node.namespace.is_none());
        let a = args(&["--start", "-4.5,-2.5", "--goal", " 3, 1.5"]).unwrap();
        assert_eq!(a.node.world.start, Some(Point2::new(-4.5, -2.5)));
        assert_eq!(a.node.world.goal, Some(Point2::new(3.0, 1.5)));
    }

    #[test]
    fn bad_flag_values_are_rejected_by_clap_with_exit_code_2() {
        for bad in [
            &["--period-ms", "0"][..],
            &["--period-ms", "0.5"],
            &["--period-ms", "1e300"],
            &["--period-ms", "nan"],
            &["--max-step", "-0.1"],
            &["--namespace", "a/b"],
            &["--start", "1"],
            &["--obstacles", "-1"],
            &["--obstacles", "65"],
            &["--max-step", "1e9"],
        ] {
            let err = args(bad).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{bad:?}");
        }
    }

    #[test]
    fn dynamic_scenario_with_overrides() {
        let c = config(&["--scenario", DYNAMIC]).unwrap();
        assert_eq!(c.namespace, "paper-dynamic");
        assert_eq!(c.period, Duration::from_millis(200));
        assert_eq!(c.field.current().len(), 4);
        let c = config(&[
            "--scenario",
            DYNAMIC,
            "--period-ms",
            "50",
            "--max-step",
            "0.3",
            "--namespace",
            "t1",
        ])
        .unwrap();
        assert_eq!(c.period, Duration::from_millis(50));
        let d = c.field.dynamics().unwrap();
        assert_eq!((d.period_s, d.max_step, d.radius), (0.05, 0.3, 2.0));
        assert_eq!(c.namespace, "t1");
        let s = c.field.snapshot(Header {
            seq: 3,
            stamp_ns: 9,
        });
        assert!(s.is_dynamic());
        assert_eq!((s.period_s, s.count, s.header.seq), (0.05, 4, 3));
    }

    #[test]
    fn static_scenario_heartbeats_and_refuses_max_step() {
        let c = config(&["--scenario", STATIC]).unwrap();
        assert_eq!(c.period, Duration::from_millis(200));
        assert!(c.field.dynamics().is_none());
        let s = c.field.snapshot(Header::default());
        assert!(!s.is_dynamic() && s.period_s == 0.0 && s.count == 4);
        let c = config(&["--scenario", STATIC, "--period-ms", "500"]).unwrap();
        assert_eq!(c.period, Duration::from_millis(500));
        assert_eq!(
            bad_input(&["--scenario", STATIC, "--max-step", "0.1"]).what,
            "--max-step"
        );
    }

    #[test]
    fn extra_obstacles_are_reproducible_and_capped() {
        let a = config(&["--scenario", DYNAMIC, "--obstacles", "10", "--seed", "7"]).unwrap();
        let b = config(&["--scenario", DYNAMIC, "--obstacles", "10", "--seed", "7"]).unwrap();
        let c = config(&["--scenario", DYNAMIC, "--obstacles", "10", "--seed", "8"]).unwrap();
        assert_eq!(a.field.current().len(), 14);
        assert_eq!(a.extra, 10);
        assert_eq!(a.field.current(), b.field.current());
        assert_ne!(a.field.current(), c.field.current());
        assert_eq!(&a.field.current()[..4], a.scenario.obstacles.as_slice());
        let e = bad_input(&["--scenario", DYNAMIC, "--obstacles", "61"]);
        assert_eq!(e.what, "--obstacles");
        assert!(e.reason.contains("at most 60 extra"), "{e}");
    }

    #[test]
    fn start_goal_overrides_are_checked_and_a_missing_file_is_bad_input() {
        // The goal lies inside an obstacle.
        assert_eq!(
            bad_input(&["--scenario", STATIC, "--goal", "2.5,0"]).what,
            "--goal"
        );
        let c = config(&["--scenario", STATIC, "--start", "-1,-1"]).unwrap();
        assert_eq!(c.scenario.start, Point2::new(-1.0, -1.0));
        let e = config(&["--scenario", "no/such/file.toml"]).unwrap_err();
        assert_eq!(node_runtime::exit_code(&e), std::process::ExitCode::from(2));
    }

    fn bad_input(extra: &[&str]) -> BadInput {
        let e = config(extra).unwrap_err();
        e.downcast_ref::<BadInput>()
            .cloned()
            .unwrap_or_else(|| panic!("{e:#}"))
    }
}
