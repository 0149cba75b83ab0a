//! `Handles::Auto`: the refined variant chooses its number of handling points from the world.
//!
//! The exact shortest route, grown by [`ROUTE_MARGIN`], is fitted (least squares) with n =
//! `min, min + 1, ..` handling points; the first n whose fit clears every obstacle and is at
//! most [`LENGTH_TOLERANCE`] longer than the route wins. A route with few turns among few
//! obstacles is fitted well by three; one that weaves between ten discs needs more. When no n
//! up to the cap qualifies, the collision-free fit that is shortest wins, else the cap.
//! Hysteresis for the replanner: the previous n stays while it still qualifies and is not more
//! than [`KEEP_ABOVE`] above the new choice (no flapping between cycles).

use ipc_types::Point2;

use crate::path::{PathEval, PathParams, PathProblem};

/// Growth (m) of the obstacles for the route the choice fits.
pub const ROUTE_MARGIN: f64 = 0.05;
/// A fit qualifies when it is at most this much (fraction) longer than its route.
pub const LENGTH_TOLERANCE: f64 = 0.01;
/// The previous n is kept while it qualifies and is at most this much above the choice.
pub const KEEP_ABOVE: usize = 2;
/// The default cap of `Handles::Auto`.
pub const AUTO_MAX: usize = 8;

/// Whether the fit `e` of a route of length `route_len` qualifies.
fn qualifies(e: &PathEval, route_len: f64) -> bool {
    e.collision_free && e.length <= route_len * (1.0 + LENGTH_TOLERANCE)
}

/// The number of handling points for `route` (the grown exact route, resampled), between
/// `min` and `max`; `previous` is the last call's choice.
#[allow(clippy::too_many_arguments)]
pub fn choose(
    route: &[Point2],
    start: Point2,
    goal: Point2,
    obstacles: &[ipc_types::Disc],
    bounds: [f64; 2],
    params: PathParams,
    (min, max): (usize, usize),
    previous: Option<usize>,
) -> usize {
    let route_len = crate::path::polyline_length(route);
    let max = max.max(min);
    let mut fallback: Option<(usize, f64)> = None;
    let mut chosen = None;
    for n in min..=max {
        let p = PathParams {
            handles: n,
            ..params
        };
        let Ok(problem) = PathProblem::new(start, goal, obstacles, bounds, p) else {
            continue;
        };
        let e = problem.evaluate(&problem.fit(route));
        let ok = qualifies(&e, route_len);
        if e.collision_free && fallback.is_none_or(|(_, l)| e.length < l) {
            fallback = Some((n, e.length));
        }
        if ok {
            chosen = Some(n);
            break;
        }
    }
    let chosen = chosen.or(fallback.map(|(n, _)| n)).unwrap_or(max);
    match previous {
        Some(p) if p > chosen && p <= chosen + KEEP_ABOVE && p <= max => {
            let p_params = PathParams {
                handles: p,
                ..params
            };
            match PathProblem::new(start, goal, obstacles, bounds, p_params) {
                Ok(problem) if qualifies(&problem.evaluate(&problem.fit(route)), route_len) => p,
                _ => chosen,
            }
        }
        _ => chosen,
    }
}
