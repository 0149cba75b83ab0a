//! The refined variant's guarantee: never a colliding answer when a collision-free one can be
//! had. Every answer is judged by the exact clearance of its sample polyline
//! ([`crate::path::min_clearance`], what `collision_free` means), not by the sampled
//! violation. The best collision-free candidate (the swarm's best, the polish winner, the
//! seeds, the previous best, then the whole final population) is kept apart from the
//! best-cost one; when none is collision-free, [`construct`] builds one: the exact shortest
//! route grown by a margin, fitted with enough handling points. Only when that fails too is
//! the answer not collision-free, and [`Shortfall`] says why.

use std::fmt;

use ipc_types::{Disc, Point2};

use crate::exact::ExactSolver;
use crate::optim::Objective;
use crate::path::{PathEval, PathParams, PathProblem};

use super::World;

/// Extra inflations (m) of the exact route the constructive fallback tries, smallest first.
pub const FALLBACK_MARGINS: [f64; 5] = [0.01, 0.03, 0.08, 0.2, 0.4];
/// Largest number of handling points the constructive fallback fits.
pub const FALLBACK_MAX_HANDLES: usize = 24;
/// Candidates [`best_free`] costs before it asks whether to go on (the swarm's best and the
/// previous best, when the fallback passes them first).
pub const ALWAYS_CHECKED: usize = 2;
/// A swarm answer longer than this many times the exact length (plus [`DETOUR_SLACK`]) is
/// a detour worth checking against [`construct`] ([`super::RefinedOptions::detour_check`]).
pub const DETOUR_RATIO: f64 = 1.1;
/// See [`DETOUR_RATIO`] (m).
pub const DETOUR_SLACK: f64 = 0.1;

/// The longest path (m) that is no detour against the exact length `exact`.
pub fn detour_limit(exact: f64) -> f64 {
    DETOUR_RATIO * exact + DETOUR_SLACK
}

/// True when a path of `length` is a detour against the exact `exact` length.
pub fn is_detour(length: f64, exact: f64) -> bool {
    length > detour_limit(exact)
}

/// Why an answer is not collision-free.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shortfall {
    /// No collision-free path exists: the exact solver found none (the goal walled in, or
    /// the start or goal inside an inflated obstacle).
    NoPath,
    /// The paper variant returns its swarm's best as it is (no fallback).
    PaperVariant,
    /// A path exists, but neither the swarm nor a spline of up to
    /// [`FALLBACK_MAX_HANDLES`] handling points along the exact route (grown by each of
    /// [`FALLBACK_MARGINS`]) clears every obstacle.
    NoFit,
    /// A straight segment (an evasion, or the last bit to a standoff point) that crosses an
    /// obstacle.
    Segment,
    /// A path exists, but the time budget ran out before the fallback found a collision-free
    /// candidate among those it had checked (it did not build one from the exact route).
    OutOfTime,
}

impl Shortfall {
    /// The snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Shortfall::NoPath => "no_path",
            Shortfall::PaperVariant => "paper_variant",
            Shortfall::NoFit => "no_fit",
            Shortfall::Segment => "segment",
            Shortfall::OutOfTime => "out_of_time",
        }
    }

    /// One sentence for a person.
    pub fn describe(self) -> &'static str {
        match self {
            Shortfall::NoPath => {
                "no collision-free path exists (goal walled in, or start or goal inside an obstacle)"
            }
            Shortfall::PaperVariant => {
                "the paper variant returns its swarm's best without a collision-free fallback"
            }
            Shortfall::NoFit => {
                "a path exists, but no spline of up to 24 handling points along it clears every obstacle"
            }
            Shortfall::Segment => {
                "the straight segment to the evasion or standoff point crosses an obstacle"
            }
            Shortfall::OutOfTime => {
                "the time budget ran out before the fallback found a collision-free candidate"
            }
        }
    }
}

impl fmt::Display for Shortfall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.name(), self.describe())
    }
}

/// The cheapest collision-free candidate on `report`, with its evaluation: the candidates in
/// the order of their cost (the fast kernel), the first whose polyline clears. Candidates
/// are costed in the order given, then checked in the order of their cost, while `more()`
/// says so (the first [`ALWAYS_CHECKED`] of each pass in any case): under a time budget the
/// caller stops it at the deadline, since costing a whole population among 64 obstacles
/// takes longer than the slack a budget leaves.
pub fn best_free<'a>(
    report: &PathProblem,
    candidates: impl IntoIterator<Item = &'a Vec<f64>>,
    mut more: impl FnMut() -> bool,
) -> Option<(Vec<f64>, PathEval)> {
    let mut ranked: Vec<(f64, &Vec<f64>)> = candidates
        .into_iter()
        .enumerate()
        .take_while(|(i, _)| *i < ALWAYS_CHECKED || more())
        .map(|(_, z)| (report.cost(z), z))
        .filter(|(c, _)| c.is_finite())
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    ranked
        .into_iter()
        .enumerate()
        .take_while(|(i, _)| *i < ALWAYS_CHECKED || more())
        .map(|(_, c)| c)
        .find(|(_, z)| report.collision_free(z))
        .map(|(_, z)| (z.clone(), report.evaluate(z)))
        .filter(|(_, e)| e.collision_free)
}

/// A collision-free answer on `world` built from the exact route: for each margin of
/// [`FALLBACK_MARGINS`], the exact shortest path among `inflated` (the world's obstacles grown
/// by the clearance) grown by it; for n from
/// `from` up to [`FALLBACK_MAX_HANDLES`], the least-squares fit of each route with n handling
/// points; the first fit whose polyline clears `inflated` wins (the fewest handling points,
/// then the smallest margin). Routes longer than `longest` (m) are left out (the detour
/// check wants the short way only; the fallback passes infinity). Returns the problem of
/// that n, the fit and its evaluation.
pub fn construct(
    exact: &mut ExactSolver,
    world: &World<'_>,
    inflated: &[Disc],
    bounds: [f64; 2],
    params: PathParams,
    from: usize,
    longest: f64,
) -> Option<(PathProblem, Vec<f64>, PathEval)> {
    let (start, goal, obstacles) = (world.start, world.goal, world.obstacles);
    let routes: Vec<Vec<Point2>> = FALLBACK_MARGINS
        .iter()
        .filter_map(|&m| {
            let grown: Vec<Disc> = inflated.iter().map(|d| d.inflated(m)).collect();
            let route = exact.solve(start, goal, &grown).ok().flatten()?;
            (route.length <= longest).then(|| route.resample(params.samples))
        })
        .collect();
    if routes.is_empty() {
        return None;
    }
    let mut n = from.max(1);
    while n <= FALLBACK_MAX_HANDLES {
        let p = PathParams {
            handles: n,
            ..params
        };
        let problem = PathProblem::new(start, goal, obstacles, bounds, p).ok()?;
        for route in &routes {
            let z = problem.fit(route);
            if problem.collision_free(&z) {
                let e = problem.evaluate(&z);
                return Some((problem, z, e));
            }
        }
        n += if n < 8 { 1 } else { 4 };
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::PathParams;

    #[test]
    fn best_free_stops_costing_when_told_but_checks_the_first_candidates() {
        // A disc across the straight line: the straight handles collide, a detour above
        // clears it.
        let discs = [Disc::new(0.0, 0.0, 1.0)];
        let params = PathParams {
            handles: 3,
            ..PathParams::default()
        };
        let (s, g) = (Point2::new(-5.0, 0.0), Point2::new(5.0, 0.0));
        let p = PathProblem::new(s, g, &discs, [-10.0, 10.0], params).unwrap();
        let straight = p.straight_line();
        let above = p.fit(&[s, Point2::new(0.0, 3.0), g]);
        assert!(!p.collision_free(&straight) && p.collision_free(&above));
        let asked = std::cell::Cell::new(0);
        let stop = || {
            asked.set(asked.get() + 1);
            false
        };
        // Third in line: never costed once told to stop.
        let late = [straight.clone(), straight.clone(), above.clone()];
        assert_eq!(best_free(&p, &late, stop), None);
        assert_eq!(asked.get(), 1, "asked once, after costing the first two");
        // Within the first two: found although told to stop.
        let early = [straight.clone(), above.clone(), straight];
        assert_eq!(
            best_free(&p, &early, || false).map(|(z, _)| z),
            Some(above.clone())
        );
        assert_eq!(best_free(&p, &late, || true).map(|(z, _)| z), Some(above));
    }
}
