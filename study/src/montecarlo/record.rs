//! One row of `trials.csv`, what the figures keep of a trial, and the CSV writer.
//!
//! Numbers are written in Rust's shortest round-trip form, so a file is bit-for-bit the same
//! whenever the records are; a missing value is an empty field (`reached` in static mode,
//! `exact_length` and `gap` when no exact path exists), an infinite one `inf`.

use std::fmt::Write as _;

use ipc_types::{Disc, Point2};

use super::config::{Contender, Mode};

/// The columns of `trials.csv`, in order.
pub const CSV_COLUMNS: [&str; 30] = [
    "mode",
    "algorithm",
    "variant",
    "trial",
    "seed",
    "start_x",
    "start_y",
    "goal_x",
    "goal_y",
    "length",
    "duration",
    "cost",
    "feasible",
    "collision_free",
    "min_clearance",
    "collisions",
    "reached",
    "goal_distance",
    "goal_covered_s",
    "goal_blocked_s",
    "driven_ok",
    "driven_standoff",
    "driven_evade",
    "replans",
    "evals",
    "iterations",
    "elapsed_ms",
    "exact_length",
    "gap",
    "contacts",
];

/// Everything recorded about one trial of one algorithm.
///
/// Static mode: the planned path (`length`, `duration` by eq 32, `cost`, `feasible` ⇔ V = 0,
/// `min_clearance` of the sample polyline, `collisions` = obstacles whose inflated disc it
/// enters). Dynamic mode: the driven trajectory (`length` driven, `duration` = simulated time
/// to the goal or to the time limit, `cost` of the first replan, `min_clearance` and
/// `collisions` of the robot disc on the ground truth, `feasible` ⇔ reached without collision).
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRecord {
    /// Static or dynamic.
    pub mode: Mode,
    /// Which optimizer.
    pub contender: Contender,
    /// Trial index k.
    pub trial: usize,
    /// Seed of the planner (and of the obstacle motion): k.
    pub seed: u64,
    /// Trial start.
    pub start: Point2,
    /// Trial goal.
    pub goal: Point2,
    /// Path length (m): planned (static) or driven (dynamic).
    pub length: f64,
    /// Travel duration (s): eq 32 (static) or simulated time (dynamic).
    pub duration: f64,
    /// Cost `L (1 + mu V)` of the (first) plan.
    pub cost: f64,
    /// Static: V = 0. Dynamic: reached with no collision.
    pub feasible: bool,
    /// Static: the polyline clears every obstacle. Dynamic: no collision.
    pub collision_free: bool,
    /// Smallest clearance (m), negative inside an obstacle.
    pub min_clearance: f64,
    /// Static: obstacles entered. Dynamic: entries of the robot disc into contact.
    pub collisions: u64,
    /// Dynamic: the goal was reached within the time limit; `None` in static mode.
    pub reached: Option<bool>,
    /// Dynamic: distance from the robot's final position to the goal (m); `None` in static mode.
    pub goal_distance: Option<f64>,
    /// Dynamic mode: simulated time in which the goal lay within the planner's clearance of
    /// an obstacle (the ground truth, checked every tick; the planner waits at a standoff
    /// then) (s).
    pub goal_covered_s: Option<f64>,
    /// Dynamic mode: simulated time in which the goal lay within the robot's radius of an
    /// obstacle: no robot could have stood there (s).
    pub goal_blocked_s: Option<f64>,
    /// Dynamic mode: of `length`, the distance driven along `PATH_OK` paths (m).
    pub driven_ok: Option<f64>,
    /// Dynamic mode: of `length`, the distance driven along `PATH_STANDOFF` paths (m).
    pub driven_standoff: Option<f64>,
    /// Dynamic mode: of `length`, the distance driven along `PATH_EVADE` paths (m); the rest
    /// of `length` was driven along other paths (stopping on an unsafe or stale one).
    pub driven_evade: Option<f64>,
    /// Planning calls (1 in static mode).
    pub replans: u64,
    /// Objective evaluations over all planning calls.
    pub evals: u64,
    /// Optimizer iterations over all planning calls.
    pub iterations: u64,
    /// Wall time of the planning calls (ms); the only column that differs between runs.
    pub elapsed_ms: f64,
    /// Exact shortest path length among the inflated obstacles (at the start, dynamic).
    pub exact_length: Option<f64>,
    /// `length / exact_length - 1`.
    pub gap: Option<f64>,
    /// Dynamic: every contact explained (`robot_sim::Contact::describe`), in order; the CSV
    /// joins them with ` | ` (they hold no commas).
    pub contacts: Vec<String>,
}

/// What the figures need of the figure trial: the path or trajectory, the convergence curve
/// (first replan in dynamic mode) and the obstacles to draw (final positions, dynamic).
#[derive(Debug, Clone, PartialEq)]
pub struct FigureData {
    /// Planned path (static) or driven trajectory (dynamic).
    pub path: Vec<Point2>,
    /// `(evaluations, best cost)` once per iteration.
    pub convergence: Vec<(f64, f64)>,
    /// The obstacles at the end of the trial.
    pub obstacles: Vec<Disc>,
    /// Simulated time at the end of the trial (s, 0 in static mode).
    pub end_time_s: f64,
}

/// A trial's record and, for the figure trial, its figure data.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialOutput {
    /// The row.
    pub record: TrialRecord,
    /// Present for the figure trial only.
    pub figure: Option<FigureData>,
}

fn num(out: &mut String, v: f64) {
    if v.is_nan() {
        out.push_str("NaN");
    } else if v.is_infinite() {
        out.push_str(if v > 0.0 { "inf" } else { "-inf" });
    } else {
        let _ = write!(out, "{v}");
    }
}

fn opt(out: &mut String, v: Option<f64>) {
    if let Some(v) = v {
        num(out, v);
    }
}

/// `trials.csv`: the header line, then one line per record in the given order.
pub fn to_csv(records: &[TrialRecord]) -> String {
    let mut out = CSV_COLUMNS.join(",");
    out.push('\n');
    for r in records {
        let _ = write!(
            out,
            "{},{},{},{},{},",
            r.mode,
            r.contender,
            r.contender.variant(),
            r.trial,
            r.seed
        );
        for v in [
            r.start.x, r.start.y, r.goal.x, r.goal.y, r.length, r.duration, r.cost,
        ] {
            num(&mut out, v);
            out.push(',');
        }
        let _ = write!(out, "{},{},", r.feasible, r.collision_free);
        num(&mut out, r.min_clearance);
        let _ = write!(out, ",{},", r.collisions);
        if let Some(reached) = r.reached {
            let _ = write!(out, "{reached}");
        }
        out.push(',');
        opt(&mut out, r.goal_distance);
        out.push(',');
        opt(&mut out, r.goal_covered_s);
        out.push(',');
        opt(&mut out, r.goal_blocked_s);
        for v in [r.driven_ok, r.driven_standoff, r.driven_evade] {
            out.push(',');
            opt(&mut out, v);
        }
        let _ = write!(out, ",{},{},{},", r.replans, r.evals, r.iterations);
        num(&mut out, r.elapsed_ms);
        out.push(',');
        opt(&mut out, r.exact_length);
        out.push(',');
        opt(&mut out, r.gap);
        out.push(',');
        out.push_str(&r.contacts.join(" | ").replace(',', ";"));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use planner::optim::Algorithm;

    #[test]
    fn csv_row_has_one_field_per_column_and_empty_missing_values() {
        let r = TrialRecord {
            mode: Mode::Static,
            contender: Contender::Paper(Algorithm::Woa),
            trial: 3,
            seed: 3,
            start: Point2::new(0.5, 2.0),
            goal: Point2::new(6.0, -1.25),
            length: 8.0,
            duration: 16.5,
            cost: 8.0,
            feasible: true,
            collision_free: false,
            min_clearance: -0.001,
            collisions: 1,
            reached: None,
            goal_distance: None,
            goal_covered_s: None,
            goal_blocked_s: None,
            driven_ok: None,
            driven_standoff: None,
            driven_evade: None,
            replans: 1,
            evals: 40_000,
            iterations: 200,
            elapsed_ms: 99.5,
            exact_length: None,
            gap: None,
            contacts: Vec::new(),
        };
        let csv = to_csv(&[r]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 2);
        let fields: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(fields.len(), CSV_COLUMNS.len());
        assert_eq!(
            lines[1],
            "static,woa,paper,3,3,0.5,2,6,-1.25,8,16.5,8,true,false,-0.001,1,,,,,,,,1,40000,200,99.5,,,"
        );
    }
}
