//! The feed's command line ([`Args`]) and what it turns into ([`FeedConfig`]): the scenario
//! with its overrides applied, the obstacle field (scenario obstacles plus `--obstacles K`
//! extra ones) and the publishing period. Pure apart from reading the scenario file.
//!
//! Errors are split so the binary can pick its exit code: a [`FlagError`] (a flag's value
//! is out of range or does not fit the scenario) exits 2, anything else exits 1.

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;
use ipc_types::cli::{parse_namespace, parse_point};
use ipc_types::scenario::Scenario;
use ipc_types::{
    Disc, Dynamics, Header, MAX_OBSTACLES, ObstacleSnapshot, Point2, validate_namespace,
};

use crate::motion::{ObstacleField, extra_obstacles};

/// The publishing period of a static scenario (its heartbeat), s.
pub const STATIC_PERIOD_S: f64 = 0.2;
/// Radius range (m) of the `--obstacles` extra obstacles.
pub const EXTRA_RADIUS: [f64; 2] = [0.3, 1.0];
/// Mixed into `--seed` for the extra obstacles' placement, so it does not replay the motion.
pub const EXTRA_SEED_SALT: u64 = 0x0b57_ac1e_5eed_0001;

/// Publishes the obstacle snapshot of a scenario every period, moving the obstacles as
/// SPEC §6 says (seeded); a static scenario is republished unchanged as a heartbeat.
#[derive(Debug, Clone, Parser)]
#[command(name = "obstacle-feed", version)]
pub struct Args {
    /// Scenario file (TOML, SPEC §1).
    #[arg(long, default_value = "scenarios/paper-dynamic.toml")]
    pub scenario: PathBuf,
    /// Service namespace: topics are `replan/<NS>/...` (default: the scenario's name).
    #[arg(long, value_parser = parse_namespace)]
    pub namespace: Option<String>,
    /// iceoryx2 domain prefix (default: $REPLAN_IOX2_PREFIX, else iceoryx2's `iox2_`).
    #[arg(long)]
    pub iox_prefix: Option<String>,
    /// Start override "x,y" (m): extra obstacles keep clear of it.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Point2>,
    /// Goal override "x,y" (m): extra obstacles keep clear of it.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<Point2>,
    /// Seed of the obstacle motion and of the extra obstacles' placement.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Period override (ms, 1 to 3600000): the dynamics' `period_s`, or the heartbeat of a
    /// static scenario (default 200 ms).
    #[arg(long, value_parser = parse_period_ms, allow_hyphen_values = true)]
    pub period_ms: Option<f64>,
    /// Largest obstacle step per period override (m, >= 0); dynamic scenarios only.
    #[arg(long, value_parser = parse_non_negative, allow_hyphen_values = true)]
    pub max_step: Option<f64>,
    /// Extra obstacles placed at random (reproducible from --seed), radius 0.3..1.0 m,
    /// clear of start, goal and each other; the total is capped at 64.
    #[arg(long, default_value_t = 0)]
    pub obstacles: usize,
}

/// A flag value that is out of range or does not fit the scenario (exit code 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--{flag}: {message}")]
pub struct FlagError {
    /// The flag, without dashes.
    pub flag: &'static str,
    /// What is wrong.
    pub message: String,
}

impl FlagError {
    fn new(flag: &'static str, message: impl Into<String>) -> Self {
        Self {
            flag,
            message: message.into(),
        }
    }
}

/// Why [`FeedConfig::from_args`] failed.
#[derive(Debug, thiserror::Error)]
pub enum FeedConfigError {
    /// The scenario could not be loaded (exit code 1).
    #[error(transparent)]
    Scenario(#[from] ipc_types::ScenarioError),
    /// A flag does not fit (exit code 2).
    #[error(transparent)]
    Flag(#[from] FlagError),
    /// The obstacle field rejected its input (exit code 1; the scenario should prevent it).
    #[error("cannot build the obstacle field: {0}")]
    Field(#[from] crate::motion::MotionError),
    /// The period (s) is not representable as a duration (exit code 1).
    #[error("period {0} s is not a usable duration")]
    Period(f64),
    /// The scenario's name is not a valid namespace and none was given (exit code 1).
    #[error("the scenario name cannot be a namespace ({0}); pass --namespace")]
    Namespace(ipc_types::ServiceNameError),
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
    pub fn from_args(args: &Args) -> Result<Self, FeedConfigError> {
        let mut scenario = Scenario::load(&args.scenario)?;
        if let Some(p) = args.start {
            scenario = scenario
                .with_start(p)
                .map_err(|e| FlagError::new("start", e.to_string()))?;
        }
        if let Some(p) = args.goal {
            scenario = scenario
                .with_goal(p)
                .map_err(|e| FlagError::new("goal", e.to_string()))?;
        }
        let namespace = match &args.namespace {
            Some(ns) => ns.clone(),
            None => {
                validate_namespace(&scenario.name).map_err(FeedConfigError::Namespace)?;
                scenario.name.clone()
            }
        };
        let dynamics = dynamics(&scenario, args)?;
        let period_s = dynamics
            .map_or(args.period_ms.map_or(STATIC_PERIOD_S, |ms| ms / 1e3), |d| {
                d.period_s
            });
        let homes = homes(&scenario, args)?;
        let field = ObstacleField::new(&homes, dynamics, args.seed)?;
        Ok(Self {
            period: Duration::try_from_secs_f64(period_s)
                .map_err(|_| FeedConfigError::Period(period_s))?,
            namespace,
            field,
            extra: args.obstacles,
            scenario,
        })
    }

    /// The snapshot of the field now, under `header` (dynamic: flagged, with its period).
    pub fn snapshot(&self, header: Header) -> ObstacleSnapshot {
        snapshot(&self.field, header)
    }
}

/// The snapshot of `field` under `header`; a moving field is flagged dynamic with its period.
pub fn snapshot(field: &ObstacleField, header: Header) -> ObstacleSnapshot {
    let mut msg = ObstacleSnapshot {
        header,
        ..ObstacleSnapshot::default()
    };
    // The field never holds more than MAX_OBSTACLES (checked in `homes`); clamp anyway.
    let discs = field.current();
    let discs = &discs[..discs.len().min(MAX_OBSTACLES)];
    if msg.set_obstacles(discs).is_err() {
        msg.count = 0;
    }
    match field.dynamics() {
        Some(d) => msg.with_period(d.period_s),
        None => msg,
    }
}

/// The scenario's dynamics with `--period-ms` / `--max-step` applied.
fn dynamics(scenario: &Scenario, args: &Args) -> Result<Option<Dynamics>, FlagError> {
    let Some(mut d) = scenario.dynamics else {
        if let Some(m) = args.max_step {
            return Err(FlagError::new(
                "max-step",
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
    Ok(Some(d))
}

/// The scenario's obstacles plus `--obstacles` extra ones.
fn homes(scenario: &Scenario, args: &Args) -> Result<Vec<Disc>, FlagError> {
    let k = args.obstacles;
    let have = scenario.obstacles.len();
    if have + k > MAX_OBSTACLES {
        return Err(FlagError::new(
            "obstacles",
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
        .map_err(|e| FlagError::new("obstacles", e.to_string()))?;
        homes.extend(extra);
    }
    Ok(homes)
}

/// Longest accepted `--period-ms` (one hour).
const MAX_PERIOD_MS: f64 = 3_600_000.0;

fn parse_period_ms(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if (1.0..=MAX_PERIOD_MS).contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not a number of ms in [1, {MAX_PERIOD_MS}]"
        )),
    }
}

fn parse_non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a finite number >= 0")),
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    const DYNAMIC: &str = "../scenarios/paper-dynamic.toml";
    const STATIC: &str = "../scenarios/paper-static.toml";

    fn args(extra: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(["obstacle-feed"].iter().chain(extra))
    }

    fn config(extra: &[&str]) -> Result<FeedConfig, FeedConfigError> {
        FeedConfig::from_args(&args(extra).unwrap())
    }

    #[test]
    fn cli_is_consistent_and_defaults_are_the_documented_ones() {
        Args::command().debug_assert();
        let a = args(&[]).unwrap();
        assert_eq!(a.scenario, PathBuf::from("scenarios/paper-dynamic.toml"));
        assert_eq!((a.seed, a.obstacles), (0, 0));
        assert!(a.period_ms.is_none() && a.max_step.is_none() && a.namespace.is_none());
        let a = args(&["--start", "-4.5,-2.5", "--goal", " 3, 1.5"]).unwrap();
        assert_eq!(a.start, Some(Point2::new(-4.5, -2.5)));
        assert_eq!(a.goal, Some(Point2::new(3.0, 1.5)));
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
        let s = c.snapshot(Header {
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
        let s = c.snapshot(Header::default());
        assert!(!s.is_dynamic() && s.period_s == 0.0 && s.count == 4);
        let c = config(&["--scenario", STATIC, "--period-ms", "500"]).unwrap();
        assert_eq!(c.period, Duration::from_millis(500));
        match config(&["--scenario", STATIC, "--max-step", "0.1"]) {
            Err(FeedConfigError::Flag(e)) => assert_eq!(e.flag, "max-step"),
            other => panic!("{other:?}"),
        }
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
        match config(&["--scenario", DYNAMIC, "--obstacles", "61"]) {
            Err(FeedConfigError::Flag(e)) => {
                assert_eq!(e.flag, "obstacles");
                assert!(e.message.contains("at most 60 extra"), "{e}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn start_goal_overrides_are_checked_and_scenario_errors_are_not_flag_errors() {
        match config(&["--scenario", STATIC, "--goal", "2.5,0"]) {
            Err(FeedConfigError::Flag(e)) => assert_eq!(e.flag, "goal"), // inside an obstacle
            other => panic!("{other:?}"),
        }
        let c = config(&["--scenario", STATIC, "--start", "-1,-1"]).unwrap();
        assert_eq!(c.scenario.start, Point2::new(-1.0, -1.0));
        assert!(matches!(
            config(&["--scenario", "no/such/file.toml"]),
            Err(FeedConfigError::Scenario(_))
        ));
    }
}
