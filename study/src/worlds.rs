//! The random-world benchmark (issue 12): plan on seeded random worlds
//! ([`planner::worlds`]) at several budgets and measure each answer against the exact
//! shortest path. What the `worlds` command runs; pure (no clock but the planner's own).
//!
//! Seeds come in two disjoint sets: [`SeedSet::Tune`] (seeds `0..n`), the only one any
//! setting is tuned on, and [`SeedSet::Holdout`] (seeds `HOLDOUT_BASE..HOLDOUT_BASE + n`),
//! the one the README reports.

use std::fmt;
use std::str::FromStr;

use planner::optim::{Algorithm, Budget};
use planner::path::PathParams;
use planner::plan::{Handles, PlanError, Planner, PlannerConfig, Variant, World};
use planner::worlds::{RandomWorld, WorldSpec, generate};

/// First seed of the holdout set.
pub const HOLDOUT_BASE: u64 = 1_000_000;

/// Which seeds a run draws its worlds from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedSet {
    /// Seeds `0..n`: tune on these.
    Tune,
    /// Seeds `HOLDOUT_BASE..HOLDOUT_BASE + n`: report these.
    Holdout,
}

impl SeedSet {
    /// Seed of world `k`.
    pub fn seed(self, k: usize) -> u64 {
        match self {
            SeedSet::Tune => k as u64,
            SeedSet::Holdout => HOLDOUT_BASE + k as u64,
        }
    }

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SeedSet::Tune => "tune",
            SeedSet::Holdout => "holdout",
        }
    }
}

impl FromStr for SeedSet {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "tune" => Ok(SeedSet::Tune),
            "holdout" => Ok(SeedSet::Holdout),
            o => Err(format!("unknown seed set '{o}' (expected tune or holdout)")),
        }
    }
}

/// One planner setting under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchVariant {
    /// The paper's hybrid HHO-AVOA, n = 3.
    Paper,
    /// The refined hybrid with its default handling points.
    Refined,
    /// The refined hybrid with a fixed number of handling points.
    RefinedFixed(usize),
}

impl fmt::Display for BenchVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BenchVariant::Paper => f.write_str("paper"),
            BenchVariant::Refined => f.write_str("refined"),
            BenchVariant::RefinedFixed(n) => write!(f, "refined-h{n}"),
        }
    }
}

impl FromStr for BenchVariant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(BenchVariant::Paper),
            "refined" => Ok(BenchVariant::Refined),
            o => match o
                .strip_prefix("refined-h")
                .and_then(|n| n.parse::<usize>().ok())
            {
                Some(n) if (1..=planner::path::MAX_HANDLES).contains(&n) => {
                    Ok(BenchVariant::RefinedFixed(n))
                }
                _ => Err(format!(
                    "unknown variant '{o}' (expected paper, refined or refined-hN, N in 1..=64)"
                )),
            },
        }
    }
}

impl BenchVariant {
    /// The planner configuration (point robot, `bounds`).
    pub fn config(self, bounds: [f64; 2], agents: usize) -> PlannerConfig {
        let base = PlannerConfig {
            algorithm: Algorithm::HhoAvoa,
            agents,
            bounds,
            warm_start: false,
            ..PlannerConfig::default()
        };
        match self {
            BenchVariant::Paper => PlannerConfig {
                variant: Variant::Paper,
                handles: Handles::Fixed,
                ..base
            },
            BenchVariant::Refined => base,
            BenchVariant::RefinedFixed(n) => PlannerConfig {
                path: PathParams {
                    handles: n,
                    ..base.path
                },
                handles: Handles::Fixed,
                ..base
            },
        }
    }
}

/// One answer on one world.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldRecord {
    /// The world's seed.
    pub seed: u64,
    /// Its disc count.
    pub discs: usize,
    /// The setting.
    pub variant: BenchVariant,
    /// The budget's label (`20ms`, `3000ev`).
    pub budget: String,
    /// The path's length (m).
    pub length: f64,
    /// The exact shortest path's length (`None`: no path exists).
    pub exact: Option<f64>,
    /// `length / exact - 1`.
    pub gap: Option<f64>,
    /// The answer's polyline clears every disc.
    pub collision_free: bool,
    /// Its smallest clearance (m).
    pub min_clearance: f64,
    /// Evaluations spent.
    pub evals: u64,
    /// Handling points of the answer.
    pub handles: usize,
    /// Wall time of the call (ms).
    pub elapsed_ms: f64,
}

/// The label of a budget.
pub fn budget_label(b: Budget) -> String {
    match b {
        Budget::Time(d) => format!("{}ms", d.as_secs_f64() * 1e3),
        Budget::Evaluations(n) => format!("{n}ev"),
        Budget::Iterations(n) => format!("{n}it"),
    }
}

/// Plans world `w` once with `variant` within `budget`, planner seed = the world's seed.
pub fn run_world(
    w: &RandomWorld,
    spec: &WorldSpec,
    variant: BenchVariant,
    budget: Budget,
    agents: usize,
) -> Result<WorldRecord, PlanError> {
    let mut planner = Planner::new(variant.config(spec.bounds, agents), w.seed)?;
    let world = World {
        start: w.start,
        goal: w.goal,
        obstacles: &w.obstacles,
    };
    let plan = planner.plan(&world, budget)?;
    Ok(WorldRecord {
        seed: w.seed,
        discs: w.obstacles.len(),
        variant,
        budget: budget_label(budget),
        length: plan.eval.length,
        exact: plan.exact_length,
        gap: plan.exact_length.map(|x| plan.eval.length / x - 1.0),
        collision_free: plan.eval.collision_free,
        min_clearance: plan.eval.min_clearance,
        evals: plan.evals,
        handles: plan.z.len() / 2,
        elapsed_ms: plan.elapsed.as_secs_f64() * 1e3,
    })
}

/// The worlds `0..n` of `set` under `spec`.
pub fn worlds(spec: &WorldSpec, set: SeedSet, n: usize) -> Vec<RandomWorld> {
    (0..n).map(|k| generate(spec, set.seed(k))).collect()
}

/// The summary of one setting at one budget.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The setting.
    pub variant: BenchVariant,
    /// The budget's label.
    pub budget: String,
    /// Worlds planned.
    pub worlds: usize,
    /// Worlds with an exact path (the gaps are over these).
    pub solvable: usize,
    /// Median, 90th percentile and largest gap (fractions).
    pub gap: [f64; 3],
    /// Collision-free answers among the solvable worlds, as a fraction.
    pub collision_free: f64,
    /// Median evaluations.
    pub evals: f64,
    /// Median handling points.
    pub handles: f64,
}

/// The nearest-rank `q`-quantile of sorted `v` (`NaN` for none).
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[k - 1]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    quantile(&v, 0.5)
}

/// One row per `(variant, budget)` of `records`, in first-seen order.
pub fn summarise(records: &[WorldRecord]) -> Vec<Row> {
    let mut keys: Vec<(BenchVariant, String)> = Vec::new();
    for r in records {
        let k = (r.variant, r.budget.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(variant, budget)| {
            let mine: Vec<&WorldRecord> = records
                .iter()
                .filter(|r| r.variant == variant && r.budget == budget)
                .collect();
            let solvable: Vec<&&WorldRecord> = mine.iter().filter(|r| r.gap.is_some()).collect();
            let mut gaps: Vec<f64> = solvable.iter().filter_map(|r| r.gap).collect();
            gaps.sort_by(f64::total_cmp);
            let free = solvable.iter().filter(|r| r.collision_free).count();
            Row {
                variant,
                budget,
                worlds: mine.len(),
                solvable: solvable.len(),
                gap: [
                    quantile(&gaps, 0.5),
                    quantile(&gaps, 0.9),
                    gaps.last().copied().unwrap_or(f64::NAN),
                ],
                collision_free: if solvable.is_empty() {
                    f64::NAN
                } else {
                    free as f64 / solvable.len() as f64
                },
                evals: median(mine.iter().map(|r| r.evals as f64).collect()),
                handles: median(mine.iter().map(|r| r.handles as f64).collect()),
            }
        })
        .collect()
}

/// The rows as a Markdown table.
pub fn table_md(rows: &[Row]) -> String {
    let mut s = String::from(
        "| variant | budget | worlds (solvable) | median gap | p90 gap | worst gap | collision-free | median evals | median n |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} ({}) | {:.2} % | {:.2} % | {:.2} % | {:.1} % | {:.0} | {} |\n",
            r.variant,
            r.budget,
            r.worlds,
            r.solvable,
            100.0 * r.gap[0],
            100.0 * r.gap[1],
            100.0 * r.gap[2],
            100.0 * r.collision_free,
            r.evals,
            r.handles
        ));
    }
    s
}

/// The records as CSV (one line per answer).
pub fn to_csv(records: &[WorldRecord]) -> String {
    let mut s = String::from(
        "seed,discs,variant,budget,length,exact,gap,collision_free,min_clearance,evals,handles,elapsed_ms\n",
    );
    let opt = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{x:.9}"));
    for r in records {
        s.push_str(&format!(
            "{},{},{},{},{:.9},{},{},{},{:.6},{},{},{:.3}\n",
            r.seed,
            r.discs,
            r.variant,
            r.budget,
            r.length,
            opt(r.exact),
            opt(r.gap),
            r.collision_free,
            r.min_clearance,
            r.evals,
            r.handles,
            r.elapsed_ms
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_sets_are_disjoint() {
        assert_eq!(SeedSet::Tune.seed(3), 3);
        assert_eq!(SeedSet::Holdout.seed(3), HOLDOUT_BASE + 3);
        assert!(SeedSet::Tune.seed(999_999) < SeedSet::Holdout.seed(0));
    }

    #[test]
    fn variants_parse_and_print() {
        for s in ["paper", "refined", "refined-h5"] {
            assert_eq!(
                s.parse::<BenchVariant>().map(|v| v.to_string()),
                Ok(s.into())
            );
        }
        assert!("refined-h0".parse::<BenchVariant>().is_err());
        assert!("fancy".parse::<BenchVariant>().is_err());
    }

    #[test]
    fn quantiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 5.0);
        assert_eq!(quantile(&v, 0.9), 9.0);
        assert_eq!(quantile(&v, 1.0), 10.0);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn a_small_run_is_summarised() {
        let spec = WorldSpec::default();
        let ws = worlds(&spec, SeedSet::Tune, 2);
        let records: Vec<WorldRecord> = ws
            .iter()
            .map(|w| run_world(w, &spec, BenchVariant::Paper, Budget::Evaluations(500), 20))
            .collect::<Result<_, _>>()
            .expect("plans");
        let rows = summarise(&records);
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].worlds, 2);
        assert!(rows[0].gap.iter().all(|g| g.is_nan() || *g >= -1e-9));
        assert!(table_md(&rows).contains("| paper | 500ev |"));
        assert_eq!(to_csv(&records).lines().count(), 3);
    }
}
