//! `Handles::Auto`: the refined variant chooses its number of handling points from the world.
//!
//! The exact shortest route, grown by each of [`ROUTE_MARGINS`], is fitted (least squares)
//! with n = `min, min + 1, ..` handling points; the first n with a fit that clears every
//! obstacle and is at most [`LENGTH_TOLERANCE`] longer than the exact path wins. A route with few turns among few
//! obstacles is fitted well by three; one that weaves between ten discs needs more. When no n
//! up to the cap qualifies, the collision-free fit that is shortest wins, else the cap.
//! Hysteresis for the replanner: the previous n stays while it still qualifies and is not more
//! than [`KEEP_ABOVE`] above the new choice (no flapping between cycles).

use ipc_types::{Disc, Point2};

use crate::optim::Objective;
use crate::path::{PathParams, PathProblem};

/// Growths (m) of the obstacles for the routes the choice fits.
pub const ROUTE_MARGINS: [f64; 2] = [0.05, 0.15];
/// A fit qualifies when it clears every obstacle and is at most this much (fraction) longer
/// than the exact shortest path.
pub const LENGTH_TOLERANCE: f64 = 0.01;
/// The previous n is kept while it qualifies and is at most this much above the choice.
pub const KEEP_ABOVE: usize = 2;
/// The default cap of `Handles::Auto` (tuned on the tune seeds of the `worlds` benchmark:
/// 8 left the 64-disc worlds with a p90 gap of 25 %, 12 brought it to 9 %).
pub const AUTO_MAX: usize = 12;

/// What the choice fits: the exact route grown by each of [`ROUTE_MARGINS`] (resampled),
/// the exact path's length, and the world and path model to fit them in.
#[derive(Debug, Clone, Copy)]
pub struct Fitting<'a> {
    /// The grown routes, resampled.
    pub routes: &'a [Vec<Point2>],
    /// The exact shortest path's length.
    pub exact: f64,
    /// Start of the path.
    pub start: Point2,
    /// Goal of the path.
    pub goal: Point2,
    /// The obstacles the fits must clear.
    pub obstacles: &'a [Disc],
    /// The box of the handling points.
    pub bounds: [f64; 2],
    /// The path model (its `handles` is replaced by each n tried).
    pub params: PathParams,
}

impl Fitting<'_> {
    /// The best fit of the routes with `n` handling points: `(qualifies, collision-free
    /// length)`.
    fn try_n(&self, n: usize) -> (bool, Option<f64>) {
        // The still world's cost: a clear fit's cost is its length.
        let p = PathParams {
            handles: n,
            motion: None,
            ..self.params
        };
        let Ok(problem) = PathProblem::new(self.start, self.goal, self.obstacles, self.bounds, p)
        else {
            return (false, None);
        };
        let mut best: Option<f64> = None;
        for route in self.routes {
            let z = problem.fit(route);
            // A clear polyline has no sample inside an obstacle: its cost is its length.
            if problem.collision_free(&z) {
                let length = problem.cost(&z);
                if best.is_none_or(|l| length < l) {
                    best = Some(length);
                }
            }
        }
        (
            best.is_some_and(|l| l <= self.exact * (1.0 + LENGTH_TOLERANCE)),
            best,
        )
    }

    /// The number of handling points, between `min` and `max`; `previous` is the last
    /// call's choice.
    pub fn choose(&self, (min, max): (usize, usize), previous: Option<usize>) -> usize {
        let max = max.max(min);
        let mut fallback: Option<(usize, f64)> = None;
        let mut chosen = None;
        for n in min..=max {
            let (ok, len) = self.try_n(n);
            if let Some(l) = len
                && fallback.is_none_or(|(_, b)| l < b)
            {
                fallback = Some((n, l));
            }
            if ok {
                chosen = Some(n);
                break;
            }
        }
        let chosen = chosen.or(fallback.map(|(n, _)| n)).unwrap_or(max);
        match previous {
            Some(p) if p > chosen && p <= chosen + KEEP_ABOVE && p <= max && self.try_n(p).0 => p,
            _ => chosen,
        }
    }
}
