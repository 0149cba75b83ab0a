//! What a Monte Carlo study runs: the contenders, the modes with their scenario and budget,
//! the dynamic closed loop's parameters, and the checks on all of them.

use std::fmt;
use std::str::FromStr;

use ipc_types::Profile;
use ipc_types::scenario::Scenario;
use planner::optim::{Algorithm, Budget};
use planner::plan::Variant;
use planner::replan::ReplanConfig;
use robot_sim::Caution;

/// Evaluations per static plan: about 100 ms of one free core of the 2-core development
/// machine (the paper-variant hybrid does about 1000 evaluations per CPU millisecond there;
/// measured with `plan --variant paper --max-evals 300000` under `/usr/bin/time`, see
/// `docs/montecarlo.md`).
pub const DEFAULT_STATIC_EVALS: u64 = 100_000;

/// Evaluations per dynamic replan: about 10 ms of one free core. The 20 ms of issue 4 (20 000
/// evaluations) made the default study too slow for 15 minutes on 2 cores, so it was halved.
pub const DEFAULT_REPLAN_EVALS: u64 = 10_000;

/// One optimizer of the comparison: a paper-variant algorithm, or the refined hybrid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Contender {
    /// The algorithm exactly as published ([`Variant::Paper`]).
    Paper(Algorithm),
    /// The hybrid HHO-AVOA with this project's refinements ([`Variant::Refined`]).
    Refined,
}

impl Contender {
    /// All seven, in the order of the tables: the hybrid, the five baselines, the refined hybrid.
    pub const ALL: [Contender; 7] = [
        Self::Paper(Algorithm::HhoAvoa),
        Self::Paper(Algorithm::Hho),
        Self::Paper(Algorithm::Avoa),
        Self::Paper(Algorithm::Woa),
        Self::Paper(Algorithm::Gwo),
        Self::Paper(Algorithm::Sca),
        Self::Refined,
    ];

    /// The hybrid in its paper variant: the reference of every rank-sum test.
    pub const HYBRID: Contender = Self::Paper(Algorithm::HhoAvoa);

    /// The command-line and file name (`hybrid`, `hho`, ..., `refined`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper(a) => a.as_str(),
            Self::Refined => "refined",
        }
    }

    /// The optimizer that runs.
    pub fn algorithm(self) -> Algorithm {
        match self {
            Self::Paper(a) => a,
            Self::Refined => Algorithm::HhoAvoa,
        }
    }

    /// The planner variant that runs.
    pub fn variant(self) -> Variant {
        match self {
            Self::Paper(_) => Variant::Paper,
            Self::Refined => Variant::Refined,
        }
    }

    /// True for the five paper-variant baselines (HHO, AVOA, WOA, GWO, SCA).
    pub fn is_baseline(self) -> bool {
        matches!(self, Self::Paper(a) if a != Algorithm::HhoAvoa)
    }
}

impl fmt::Display for Contender {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Contender {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                format!("unknown algorithm `{s}`; valid names: hybrid, hho, avoa, woa, gwo, sca, refined")
            })
    }
}

/// Static (one plan per trial) or dynamic (a simulated closed loop per trial).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mode {
    /// One plan per trial and algorithm on the fixed obstacles.
    Static,
    /// Replanning while the DWMR drives and the obstacles move.
    Dynamic,
}

impl Mode {
    /// `static` or `dynamic`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Static => "static",
            Self::Dynamic => "dynamic",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "static" => Ok(Self::Static),
            "dynamic" => Ok(Self::Dynamic),
            other => Err(format!(
                "unknown mode `{other}` (expected static or dynamic)"
            )),
        }
    }
}

/// One mode of a study on one scenario with one budget per plan (static) or replan (dynamic).
#[derive(Debug, Clone)]
pub struct ModeRun {
    /// Which mode.
    pub mode: Mode,
    /// The scenario file it was loaded from (for the report).
    pub scenario_file: String,
    /// The scenario.
    pub scenario: Scenario,
    /// Budget of every planning call.
    pub budget: Budget,
}

/// The dynamic closed loop's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicParams {
    /// Radius of the robot disc used to judge collisions on the ground truth (m), >= 0.
    pub robot_radius: f64,
    /// Obstacle inflation used by the planner (m), >= 0; also the clearance of the trial's
    /// start/goal draw and of the exact shortest path at the start.
    pub clearance: f64,
    /// Simulated time after which a trial stops unreached (s), > 0.
    pub time_limit_s: f64,
    /// Simulation step of the DWMR and the follower (s), > 0.
    pub dt: f64,
    /// Replanning period (s); `None`: the scenario's `dynamics.period_s` (0.2 s without one).
    pub replan_period_s: Option<f64>,
    /// Start every replan from the previous final population (SPEC §4); `false`: cold replans.
    pub warm_start: bool,
    /// Time from a snapshot to the publication of the path planned on it (s): the planner
    /// daemon's budget (its default, 50 ms), which the study spends in evaluations instead.
    pub latency_s: f64,
    /// The robot stops when its path is older than this many obstacle periods (robot-sim's
    /// `--stale-periods`).
    pub stale_periods: f64,
    /// How the planner daemon reacts to moving obstacles (its defaults), before the
    /// profile's half ([`DynamicParams::replan_config`]).
    pub replan: ReplanConfig,
    /// The dynamic safety profile ([`ipc_types::profile`]): its planner's half applies to
    /// [`DynamicParams::replan`] and the refined planner
    /// ([`planner::plan::PlannerConfig::with_profile`]), its robot's half to the safety
    /// layer, as in the daemons.
    pub profile: Profile,
}

impl DynamicParams {
    /// The replanner's configuration: [`DynamicParams::replan`] with the profile's half.
    pub fn replan_config(&self) -> ReplanConfig {
        self.replan.with_profile(self.profile)
    }

    /// How far ahead the robot's safety layer grows a moving obstacle's region.
    pub fn caution(&self) -> Caution {
        Caution::from(self.profile)
    }
}

impl Default for DynamicParams {
    /// Robot radius 0.2 m, planner clearance 0.3 m, 60 s limit, dt 20 ms, replan every
    /// period with warm start, the daemons' defaults for latency (50 ms), staleness (3
    /// periods) and the reaction to moving obstacles ([`ReplanConfig::default`]).
    fn default() -> Self {
        Self {
            robot_radius: 0.2,
            clearance: 0.3,
            time_limit_s: 60.0,
            dt: 0.02,
            replan_period_s: None,
            warm_start: true,
            latency_s: 0.05,
            stale_periods: 3.0,
            replan: ReplanConfig::default(),
            profile: Profile::default(),
        }
    }
}

/// Everything a study runs.
#[derive(Debug, Clone)]
pub struct StudyConfig {
    /// One or two modes, each with its scenario and budget.
    pub runs: Vec<ModeRun>,
    /// Trials per mode (trial k has seed k).
    pub trials: usize,
    /// The first trial's index: trials `first_trial .. first_trial + trials` run (a set of
    /// seeds to tune on that the reported study, from 0, does not use).
    pub first_trial: usize,
    /// The optimizers compared, in table order.
    pub contenders: Vec<Contender>,
    /// Population size N.
    pub agents: usize,
    /// Obstacle inflation of the static plans (m); 0 = the paper's point robot.
    pub static_clearance: f64,
    /// The dynamic closed loop.
    pub dynamic: DynamicParams,
    /// Worker threads.
    pub jobs: usize,
    /// The trial drawn in the path and convergence figures.
    pub figure_trial: usize,
}

/// A study configuration that cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A field is out of range.
    #[error("{0}")]
    Invalid(String),
}

fn invalid(msg: impl Into<String>) -> ConfigError {
    ConfigError::Invalid(msg.into())
}

impl StudyConfig {
    /// Checks every field; the message names the offending flag.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.runs.is_empty() {
            return Err(invalid("no mode to run"));
        }
        if self.trials == 0 {
            return Err(invalid("--trials must be at least 1"));
        }
        if self.contenders.is_empty() {
            return Err(invalid("--algorithms names no algorithm"));
        }
        for (i, c) in self.contenders.iter().enumerate() {
            if self.contenders[..i].contains(c) {
                return Err(invalid(format!("--algorithms names `{c}` twice")));
            }
        }
        if self.agents < 4 {
            return Err(invalid(format!(
                "--agents must be at least 4, got {}",
                self.agents
            )));
        }
        if self.jobs == 0 {
            return Err(invalid("--jobs must be at least 1"));
        }
        let last = self.first_trial.saturating_add(self.trials);
        if self.figure_trial < self.first_trial || self.figure_trial >= last {
            return Err(invalid(format!(
                "--figure-trial {} is not among the trials run ({} to {})",
                self.figure_trial,
                self.first_trial,
                last - 1
            )));
        }
        for run in &self.runs {
            check_budget(run.budget)?;
        }
        let non_negative = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(invalid(format!("{name} must be finite and >= 0, got {v}")))
            }
        };
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(format!("{name} must be finite and > 0, got {v}")))
            }
        };
        let d = &self.dynamic;
        non_negative("--static-clearance", self.static_clearance)?;
        non_negative("--robot-radius", d.robot_radius)?;
        non_negative("--clearance", d.clearance)?;
        positive("--time-limit-s", d.time_limit_s)?;
        positive("--dt", d.dt)?;
        if let Some(p) = d.replan_period_s {
            positive("--replan-period-s", p)?;
            if p < d.dt {
                return Err(invalid(format!(
                    "--replan-period-s {p} is shorter than --dt {}",
                    d.dt
                )));
            }
        }
        Ok(())
    }
}

/// A budget must be positive: at least one evaluation or iteration, a time > 0.
pub fn check_budget(budget: Budget) -> Result<(), ConfigError> {
    match budget {
        Budget::Evaluations(0) | Budget::Iterations(0) => {
            Err(invalid("the budget must be at least 1 evaluation"))
        }
        Budget::Time(d) if d.is_zero() => Err(invalid("--budget-ms must be > 0")),
        _ => Ok(()),
    }
}

/// A human description of a budget ("40000 evaluations", "100 ms").
pub fn describe_budget(budget: Budget) -> String {
    match budget {
        Budget::Evaluations(e) => format!("{e} evaluations"),
        Budget::Iterations(t) => format!("{t} iterations"),
        Budget::Time(d) => format!("{} ms wall time", d.as_secs_f64() * 1e3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planner::plan::RefinedOptions;

    #[test]
    fn contender_names_round_trip_and_unknown_is_an_error() {
        for c in Contender::ALL {
            assert_eq!(c.name().parse::<Contender>(), Ok(c));
        }
        assert_eq!(
            Contender::Refined.algorithm(),
            Algorithm::HhoAvoa,
            "refined runs the hybrid"
        );
        assert_eq!(Contender::Refined.variant(), Variant::Refined);
        assert_eq!(Contender::HYBRID.variant(), Variant::Paper);
        let baselines = Contender::ALL.iter().filter(|c| c.is_baseline()).count();
        assert_eq!(baselines, 5);
        assert!("pso".parse::<Contender>().unwrap_err().contains("refined"));
        assert_eq!("Dynamic".parse::<Mode>(), Ok(Mode::Dynamic));
        assert!("both".parse::<Mode>().is_err());
    }

    #[test]
    fn the_study_applies_each_half_of_the_profile_as_the_daemons_do() {
        let cautious = DynamicParams::default();
        assert_eq!(cautious.profile, Profile::Cautious);
        assert_eq!(cautious.replan_config(), ReplanConfig::default());
        assert_eq!(cautious.caution(), Caution::Ahead);
        let detour = |p: &DynamicParams| {
            RefinedOptions::default()
                .with_profile(p.profile)
                .detour_check
        };
        assert!(!detour(&cautious));
        let lean = DynamicParams {
            profile: Profile::Lean,
            ..cautious
        };
        assert_eq!(
            lean.replan_config(),
            ReplanConfig::default().with_profile(Profile::Lean)
        );
        assert_ne!(lean.replan_config(), ReplanConfig::default());
        assert_eq!(lean.caution(), Caution::Now);
        assert!(detour(&lean));
    }

    #[test]
    fn budgets_must_be_positive() {
        assert!(check_budget(Budget::Evaluations(0)).is_err());
        assert!(check_budget(Budget::Time(std::time::Duration::ZERO)).is_err());
        assert!(check_budget(Budget::Evaluations(1)).is_ok());
    }
}
