//! The planner's flags (clap derive), shared by `planner-daemon` and `plan`. Every numeric
//! range is checked by a value parser, so a bad value exits with code 2 and one line naming
//! the flag.

use clap::Args;
use ipc_types::scenario::Scenario;
use node_runtime::ranges::{self, int, real};
use planner::optim::Algorithm;
use planner::path::{MAX_HANDLES, PathParams};
use planner::plan::{Handles, PlannerConfig, Variant};

/// The clearance of the daemon when `--clearance` is not given (m): robot radius 0.2 plus a
/// margin of 0.1.
pub const ROBOT_CLEARANCE: f64 = 0.3;
/// The clearance of `plan` when `--clearance` is not given (m): a point robot, as in the
/// paper (SPEC §2: offline experiments).
pub const POINT_ROBOT_CLEARANCE: f64 = 0.0;

/// `--handles`: `auto` or a fixed count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandlesArg {
    /// Chosen from the world (refined), 3 (paper).
    Auto,
    /// This many.
    Fixed(usize),
}

/// How the planner plans: which optimizer, which variant, how many agents and handling
/// points, which seed, how far from the obstacles.
#[derive(Debug, Clone, Args)]
pub struct PlannerFlags {
    /// Optimizer: hybrid, hho, avoa, woa, gwo or sca.
    #[arg(long, default_value = "hybrid")]
    pub algorithm: Algorithm,
    /// paper (as published) or refined (seeded from exact routes, locally refined).
    #[arg(long, default_value = "refined")]
    pub variant: Variant,
    /// Population size N (4 to 10000).
    #[arg(long, default_value_t = 100, value_parser = int::<usize>(&ranges::AGENTS))]
    pub agents: usize,
    /// Handling points n (decision vector of 2n numbers): `auto` (the refined variant chooses
    /// n in 3..=12 from the world, re-deciding as it changes; the paper variant uses 3) or a
    /// number in 1..=64.
    #[arg(long, default_value = "auto", value_parser = parse_handles)]
    pub handles: HandlesArg,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Obstacle inflation (m, 0 to 100): robot radius plus margin. Default: 0.3 for the daemon
    /// (robot radius 0.2 + margin 0.1), 0 for `plan` (a point robot, as in the paper).
    #[arg(long, value_parser = real(&ranges::CLEARANCE), allow_hyphen_values = true)]
    pub clearance: Option<f64>,
}

impl PlannerFlags {
    /// `--clearance`, else `default` ([`ROBOT_CLEARANCE`] or [`POINT_ROBOT_CLEARANCE`]).
    pub fn clearance_or(&self, default: f64) -> f64 {
        self.clearance.unwrap_or(default)
    }

    /// The planner configuration these flags describe, bounded by `scenario`.
    pub fn config(&self, scenario: &Scenario, clearance: f64, warm_start: bool) -> PlannerConfig {
        let (handles, mode) = match self.handles {
            HandlesArg::Auto => (
                PathParams::default().handles,
                Handles::Auto {
                    max: planner::plan::handles::AUTO_MAX,
                },
            ),
            HandlesArg::Fixed(n) => (n, Handles::Fixed),
        };
        PlannerConfig {
            algorithm: self.algorithm,
            variant: self.variant,
            agents: self.agents,
            path: PathParams {
                handles,
                clearance,
                ..PathParams::default()
            },
            bounds: [scenario.lb, scenario.ub],
            warm_start,
            handles: mode,
            ..PlannerConfig::default()
        }
    }
}

fn parse_handles(s: &str) -> Result<HandlesArg, String> {
    match s.parse::<usize>() {
        _ if s == "auto" => Ok(HandlesArg::Auto),
        Ok(n) if (1..=MAX_HANDLES).contains(&n) => Ok(HandlesArg::Fixed(n)),
        _ => Err(format!(
            "'{s}' is not auto or an integer in 1..={MAX_HANDLES}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[test]
    fn the_robots_safety_layer_never_holds_a_path_planned_at_the_default_clearance() {
        // One margin rule (robot_sim::safety): the layer's reach stays below the clearance.
        let sim = robot_sim::SimParams::default();
        let layer = sim
            .safety
            .expect("the simulator's safety layer is on by default");
        assert!(
            layer.reach(sim.robot_radius) < ROBOT_CLEARANCE,
            "reach {} >= clearance {ROBOT_CLEARANCE}",
            layer.reach(sim.robot_radius)
        );
    }

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        planner: PlannerFlags,
    }

    fn scenario() -> Scenario {
        Scenario::parse(
            "name = \"t\"\nbounds = [-3.0, 7.0]\nstart = [0.0, 0.0]\ngoal = [1.0, 1.0]\n\
             start_heading = 0.0\nstart_jitter = 0.0\ngoal_jitter = 0.0\n",
            "inline",
        )
        .unwrap()
    }

    fn parse(extra: &[&str]) -> Result<PlannerFlags, clap::Error> {
        Cli::try_parse_from(["plan"].iter().chain(extra)).map(|c| c.planner)
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let sut = parse(&[]).unwrap();
        assert_eq!(
            (sut.algorithm, sut.variant),
            (Algorithm::HhoAvoa, Variant::Refined)
        );
        assert_eq!(
            (sut.agents, sut.handles, sut.seed),
            (100, HandlesArg::Auto, 0)
        );
        let cfg = sut.config(&scenario(), 0.0, false);
        assert_eq!(cfg.path.handles, 3);
        assert!(matches!(cfg.handles, Handles::Auto { .. }));
        assert_eq!(sut.clearance_or(ROBOT_CLEARANCE), 0.3);
        assert_eq!(sut.clearance_or(POINT_ROBOT_CLEARANCE), 0.0);
    }

    #[test]
    fn out_of_range_values_are_rejected_naming_the_flag() {
        let cases: [&[&str]; 8] = [
            &["--agents", "100000000"],
            &["--clearance", "1e9"],
            &["--clearance", "-0.1"],
            &["--clearance", "nan"],
            &["--agents", "3"],
            &["--handles", "0"],
            &["--variant", "fancy"],
            &["--algorithm", "pso"],
        ];
        for case in cases {
            let err = parse(case).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{case:?}");
            assert!(err.to_string().contains(case[0]), "{case:?}: {err}");
        }
    }

    #[test]
    fn the_handles_range_is_the_path_models() {
        assert_eq!(ranges::HANDLES.range.hi, planner::path::MAX_HANDLES as f64);
    }

    #[test]
    fn the_scenario_shapes_the_config() {
        let sut = parse(&["--handles", "5", "--clearance", "0"]).unwrap();
        let cfg = sut.config(&scenario(), sut.clearance_or(ROBOT_CLEARANCE), true);
        assert_eq!((cfg.path.handles, cfg.path.clearance), (5, 0.0));
        assert_eq!(cfg.handles, Handles::Fixed);
        assert_eq!(cfg.bounds, [-3.0, 7.0]);
        assert!(cfg.warm_start);
    }
}
