//! The daemon's command line: the flags every node takes, the planner's flags (shared with
//! `plan`), and the replanning loop's own.

use std::time::Duration;

use clap::Parser;
use ipc_types::STATIC_PERIOD_S;
use ipc_types::scenario::Scenario;
use node_runtime::cli::{NodeArgs, ProfileArgs};
use node_runtime::ranges::{self, int, real};
use planner::optim::Budget;
use planner::plan::PlannerConfig;
use planner::replan::{Model, ReplanConfig};
use planner_daemon::flags::PlannerFlags;

/// Replanning daemon: on every obstacle snapshot (and every new goal) plans a collision-free
/// path from the robot's odometry pose to the goal with the hybrid HHO-AVOA (or a baseline) on
/// a time budget, warm-starting from its previous population, and publishes it on
/// `replan/<namespace>/path`.
#[derive(Debug, Clone, Parser)]
#[command(name = "planner-daemon", version)]
pub struct Args {
    /// Scenario, namespace and domain.
    #[command(flatten)]
    pub node: NodeArgs,
    /// The planner's configuration.
    #[command(flatten)]
    pub planner: PlannerFlags,
    /// Wall-time budget per planning cycle (ms, 0.1 to 3600000).
    #[arg(long, default_value_t = 50.0, value_parser = real(&ranges::BUDGET_MS), allow_hyphen_values = true)]
    pub budget_ms: f64,
    /// Grow each obstacle by this many times its largest step between snapshots over the
    /// last 10 (at most 0.5 m), so a path still clears an obstacle that moves before the next
    /// path replaces it (0 to 10; 0: off).
    #[arg(long, default_value_t = 1.5, value_parser = real(&ranges::MOTION_PERIODS), allow_hyphen_values = true)]
    pub motion_periods: f64,
    /// How obstacle regions are predicted: bound (around the snapshot position, growing at
    /// the snapshot's speed bound: safe whatever the obstacle does) or velocity (the centre
    /// moves with the velocity estimate).
    #[arg(long, default_value = "bound", value_parser = parse_model)]
    pub prediction: Model,
    /// Path samples the robot reaches within this time are checked against the obstacles'
    /// predicted regions at their arrival times (s, 0 to 10; 0: the still-world cost).
    #[arg(long, default_value_t = 0.6, value_parser = real(&ranges::HORIZON_S), allow_hyphen_values = true)]
    pub horizon_s: f64,
    /// Largest growth of a predicted region (m, 0 to 5).
    #[arg(long, default_value_t = 0.5, value_parser = real(&ranges::PREDICTION_CAP_M), allow_hyphen_values = true)]
    pub prediction_cap_m: f64,
    /// A standing robot (stopped, waiting, at its goal) evades when a predicted region
    /// reaches it within this horizon (s, 0 to 10; 0: never).
    #[arg(long, default_value_t = 0.6, value_parser = real(&ranges::EVADE_HORIZON_S), allow_hyphen_values = true)]
    pub evade_horizon_s: f64,
    /// A standoff point keeps this much more than the clearance and the evasion reach from
    /// every obstacle (m, 0 to 5).
    #[arg(long, default_value_t = 0.1, value_parser = real(&ranges::STANDOFF_MARGIN_M), allow_hyphen_values = true)]
    pub standoff_margin_m: f64,
    /// Evaluations of the early path published when a snapshot cuts the current path (0 to
    /// 1000000; 0: no early paths).
    #[arg(long, default_value_t = 300, value_parser = int::<u64>(&ranges::EARLY_EVALS))]
    pub early_evals: u64,
    /// Along the track of an obstacle that keeps its heading (its velocity agreed over four
    /// snapshots) this many seconds ahead are planned around, and a standing robot it would
    /// run over within them steps aside (s, 0 to 20; 0: off).
    #[arg(long, default_value_t = 4.0, value_parser = real(&ranges::LOOKAHEAD_S), allow_hyphen_values = true)]
    pub lookahead_s: f64,
    /// Obstacle periods without a snapshot before the last path is declared stale (1 to
    /// 1000000).
    #[arg(long, default_value_t = 3, value_parser = int::<u32>(&ranges::PLANNER_STALE_PERIODS))]
    pub stale_periods: u32,
    /// The dynamic safety profile (`--profile cautious|lean`, `--lean`): this daemon takes
    /// the planner's half; pair it with `robot-sim --profile`, as `launch` does.
    #[command(flatten)]
    pub profile: ProfileArgs,
    /// A moving robot on a collision course with an obstacle within this time evades too (s,
    /// 0 to 10; 0: only a standing robot evades; docs/dynamic-tuning/README.md).
    #[arg(long, default_value_t = 0.0, value_parser = real(&ranges::CLOSING_S), allow_hyphen_values = true)]
    pub closing_s: f64,
}

fn parse_model(s: &str) -> Result<Model, String> {
    match s {
        "bound" => Ok(Model::Bound),
        "velocity" => Ok(Model::Velocity),
        other => Err(format!(
            "unknown prediction '{other}' (expected bound or velocity)"
        )),
    }
}

impl Args {
    /// How the replanner reacts to moving obstacles.
    pub fn replan_config(&self) -> ReplanConfig {
        let config = ReplanConfig {
            latency_s: self.budget_ms / 1e3,
            model: self.prediction,
            cap: self.prediction_cap_m,
            evade_horizon_s: self.evade_horizon_s,
            horizon_s: self.horizon_s,
            standoff_margin: self.standoff_margin_m,
            motion_periods: self.motion_periods,
            early_evals: self.early_evals,
            lookahead_s: self.lookahead_s,
            closing_s: self.closing_s,
            ..ReplanConfig::default()
        };
        config.with_profile(self.profile.profile())
    }

    /// The planner's configuration for `scenario` at `clearance`: the planner flags', with
    /// the refined planner's half of the profile (the lean one's detour check).
    pub fn planner_config(&self, scenario: &Scenario, clearance: f64) -> PlannerConfig {
        self.planner
            .config(scenario, clearance, true)
            .with_profile(self.profile.profile())
    }

    /// The planning budget of one cycle.
    pub fn budget(&self) -> Budget {
        Budget::Time(Duration::from_secs_f64(self.budget_ms / 1e3))
    }

    /// How long without a snapshot before the path is stale: `stale_periods` obstacle periods.
    pub fn stale_after(&self, scenario: &Scenario) -> Duration {
        let period = scenario.dynamics.map_or(STATIC_PERIOD_S, |d| d.period_s);
        Duration::from_secs_f64(period * f64::from(self.stale_periods))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipc_types::Profile;
    use std::path::PathBuf;

    fn parse(extra: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(["planner-daemon"].iter().chain(extra))
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let sut = parse(&[]).unwrap();
        assert_eq!(
            sut.node.world.scenario,
            PathBuf::from("scenarios/paper-dynamic.toml")
        );
        assert_eq!(
            (sut.budget_ms, sut.stale_periods, sut.motion_periods),
            (50.0, 3, 1.5)
        );
        assert_eq!(sut.budget(), Budget::Time(Duration::from_millis(50)));
        assert_eq!(
            sut.replan_config(),
            ReplanConfig::default(),
            "the flags' defaults are the library's"
        );
    }

    #[test]
    fn out_of_range_values_are_rejected_naming_the_flag() {
        let cases: [&[&str]; 13] = [
            &["--motion-periods", "-1"],
            &["--motion-periods", "nan"],
            &["--budget-ms", "0"],
            &["--budget-ms", "nan"],
            &["--stale-periods", "0"],
            &["--namespace", "a/b"],
            &["--start", "1,2,3"],
            &["--agents", "3"],
            &["--prediction", "psychic"],
            &["--evade-horizon-s", "-1"],
            &["--early-evals", "2000000"],
            &["--closing-s", "-0.1"],
            &["--closing-s", "inf"],
        ];
        for case in cases {
            let err = parse(case).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{case:?}");
            assert!(err.to_string().contains(case[0]), "{case:?}: {err}");
        }
    }

    #[test]
    fn lean_and_the_closing_horizon_are_the_librarys() {
        let sut = parse(&["--lean", "--closing-s", "0.3"]).unwrap();
        assert_eq!(
            sut.replan_config(),
            ReplanConfig {
                closing_s: 0.3,
                ..ReplanConfig::default()
            }
            .with_profile(Profile::Lean)
        );
        assert_eq!(
            parse(&["--profile", "lean", "--closing-s", "0.3"])
                .unwrap()
                .replan_config(),
            sut.replan_config()
        );
        let scenario = Scenario::load("../scenarios/paper-dynamic.toml").expect("it loads");
        let lean = sut.planner_config(&scenario, 0.3);
        assert!(lean.refined.detour_check, "--lean checks for detours");
        let default = parse(&[]).unwrap().planner_config(&scenario, 0.3);
        assert!(!default.refined.detour_check);
        assert_eq!(
            PlannerConfig {
                refined: default.refined.clone(),
                ..lean
            },
            default,
            "nothing else changes"
        );
    }

    #[test]
    fn stale_age_is_counted_in_obstacle_periods() {
        let sut = parse(&["--start", "-4.5,-2.5"]).unwrap();
        assert_eq!(
            sut.node.world.start,
            Some(ipc_types::Point2::new(-4.5, -2.5))
        );
        let scenario = Scenario::parse(
            "name = \"t\"\nbounds = [-3.0, 7.0]\nstart = [0.0, 0.0]\ngoal = [1.0, 1.0]\n\
             start_heading = 0.0\nstart_jitter = 0.0\ngoal_jitter = 0.0\n",
            "inline",
        )
        .unwrap();
        assert_eq!(sut.stale_after(&scenario), Duration::from_secs_f64(0.6));
    }
}
