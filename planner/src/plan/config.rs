//! What configures a [`super::Planner`]: the variant, the refined variant's switchable
//! additions, the population and the path model; validated once by [`PlannerConfig::validate`].

use std::fmt;
use std::str::FromStr;

use ipc_types::Profile;

use crate::optim::Algorithm;
use crate::path::PathParams;

use super::PlanError;

/// Which flavour of the optimizer runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Variant {
    /// The optimizer exactly as its paper (and SPEC §4) describes it.
    Paper,
    /// The optimizer plus seeding from exact routes, local refinement and a safety margin.
    #[default]
    Refined,
}

impl Variant {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Refined => "refined",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Variant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(Variant::Paper),
            "refined" => Ok(Variant::Refined),
            other => Err(format!(
                "unknown variant '{other}' (expected paper or refined)"
            )),
        }
    }
}

/// The additions of the refined variant; each can be switched off.
#[derive(Debug, Clone, PartialEq)]
pub struct RefinedOptions {
    /// Seed agents with the exact shortest path (tangent graph) and its alternative routes,
    /// fitted to the handling points by least squares. Buys: the swarm starts in the right
    /// homotopy class next to the optimum instead of searching for it.
    pub seed_exact_routes: bool,
    /// How many alternative routes (distinct homotopy classes) to seed from.
    pub routes: usize,
    /// Extra inflations (m) of the obstacles for which each route is recomputed and fitted:
    /// a fitted spline cuts the corners of its route, so slightly inflated routes give
    /// collision-free seeds.
    pub route_margins: Vec<f64>,
    /// Seed one agent with the straight line (Yarpiz's first agent).
    pub seed_straight_line: bool,
    /// Polish the best agent at the end of the budget with (1+1)-CMA-ES on the smooth
    /// surrogate of the cost. Buys: the last percent of length, which the swarm (and any local
    /// search on the kinked cost itself) reaches slowly or never.
    pub local_refine: bool,
    /// Share of the budget left for the polish (0..1).
    pub refine_share: f64,
    /// Penalty weight of the smooth surrogate.
    pub polish_rho: f64,
    /// Also polish the fitted seed of each exact route (one per homotopy class) and keep the
    /// best. Buys: robustness when the swarm's best sits in a worse class than the optimum
    /// (seen in the Monte Carlo study: +8.4 % on one start/goal pair without it).
    pub polish_routes: bool,
    /// Extra margin (m) added to the obstacles while optimising (not when reporting), so that
    /// a spline that is feasible at its samples also clears the obstacles between samples.
    pub safety_margin: f64,
    /// Never answer with a colliding path when a collision-free one can be had: the best
    /// collision-free candidate, else the exact route fitted with enough handling points
    /// (see `super::safe`). Buys: liveness in the daemon (a colliding answer stops the robot).
    pub collision_free_fallback: bool,
    /// When the swarm's best is more than [`DETOUR_RATIO`](super::safe::DETOUR_RATIO) times
    /// the exact length (plus [`DETOUR_SLACK`](super::safe::DETOUR_SLACK)), also build the
    /// exact route fitted with enough handling points (as the fallback does) and answer with
    /// it when it costs less. Buys: the short way through a narrow gap that the handling
    /// points chosen for the call cannot thread (paper-dynamic tuning seeds: the robot drove
    /// 2 m the long way round while the gap stayed open). Off by default: with the default
    /// dynamic safety logic it changed nothing that matters (docs/dynamic-tuning/README.md);
    /// the lean profile turns it on ([`RefinedOptions::with_profile`]).
    pub detour_check: bool,
}

impl Default for RefinedOptions {
    fn default() -> Self {
        Self {
            seed_exact_routes: true,
            routes: 3,
            route_margins: vec![0.0, 0.05, 0.15],
            seed_straight_line: true,
            local_refine: true,
            refine_share: 0.3,
            polish_rho: 1e3,
            polish_routes: true,
            safety_margin: 0.005,
            collision_free_fallback: true,
            detour_check: false,
        }
    }
}

impl RefinedOptions {
    /// The refined planner's half of `profile` ([`ipc_types::profile`]): the lean profile
    /// turns the detour check on; the cautious one keeps `self`.
    pub fn with_profile(self, profile: Profile) -> Self {
        Self {
            detour_check: self.detour_check || profile == Profile::Lean,
            ..self
        }
    }
}

/// How many handling points a planning call uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handles {
    /// Always `path.handles` (the paper variant always uses this).
    Fixed,
    /// The refined variant chooses n from the world (see `super::handles`), from
    /// `path.handles` up to `max`.
    Auto {
        /// The largest n chosen.
        max: usize,
    },
}

/// Everything that configures a [`super::Planner`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    /// The optimizer.
    pub algorithm: Algorithm,
    /// Paper or refined.
    pub variant: Variant,
    /// Population size N.
    pub agents: usize,
    /// Path model parameters (handles, samples, mu, clearance).
    pub path: PathParams,
    /// Bounds [lb, ub] of every handling-point coordinate (m).
    pub bounds: [f64; 2],
    /// Start each call from the previous call's final population (SPEC §4 warm start).
    pub warm_start: bool,
    /// The refined variant's additions (ignored by the paper variant).
    pub refined: RefinedOptions,
    /// Fixed or automatic handling points (the paper variant always uses `path.handles`).
    pub handles: Handles,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::HhoAvoa,
            variant: Variant::Refined,
            agents: 100,
            path: PathParams::default(),
            bounds: [-10.0, 10.0],
            warm_start: true,
            refined: RefinedOptions::default(),
            handles: Handles::Auto {
                max: super::handles::AUTO_MAX,
            },
        }
    }
}

impl PlannerConfig {
    /// The planner's half of `profile` for the refined options
    /// ([`RefinedOptions::with_profile`]); the rest of `self` is kept.
    pub fn with_profile(self, profile: Profile) -> Self {
        Self {
            refined: self.refined.with_profile(profile),
            ..self
        }
    }

    /// Checks every value a planner relies on (population, shares, margins).
    pub fn validate(&self) -> Result<(), PlanError> {
        if self.agents < 4 {
            return Err(PlanError::Config(format!(
                "agents must be at least 4, got {}",
                self.agents
            )));
        }
        let r = &self.refined;
        if !(0.0..1.0).contains(&r.refine_share) {
            return Err(PlanError::Config(format!(
                "refine_share must be in [0, 1), got {}",
                r.refine_share
            )));
        }
        if !(r.safety_margin.is_finite() && r.safety_margin >= 0.0)
            || r.route_margins
                .iter()
                .any(|m| !(m.is_finite() && *m >= 0.0))
        {
            return Err(PlanError::Config(
                "margins must be finite and non-negative".into(),
            ));
        }
        Ok(())
    }
}
