//! Pure conversions between the `ipc_types` messages and the planner's types, and the one
//! place that builds the [`PlannedPath`] a planning cycle publishes and decides its status.
//!
//! Status rules ([`path_status`]), checked on the waypoints actually published:
//! - [`PATH_NO_PATH`] when the goal lies inside an inflated obstacle, or when the exact solver
//!   found no path although the start is free (the goal is walled in);
//! - [`PATH_OK`] only when the published polyline has at least two finite waypoints and its
//!   clearance to the *inflated* obstacles is `>= 0` (collision-free) — or, when the robot
//!   has drifted into the margin (its start is inside an inflated obstacle but outside the
//!   obstacle itself), when the path never goes deeper into the margin than its start, so the
//!   robot can always leave;
//! - [`PATH_UNSAFE`] otherwise, e.g. a path that enters the margin, or a start inside an
//!   obstacle itself.
//!
//! A path that is not collision-free is never published as OK. Nothing here reads the clock,
//! logs or touches iceoryx2: the daemon passes stamps and measured times in.

use ipc_types::{
    ALGORITHM_AVOA, ALGORITHM_GWO, ALGORITHM_HHO, ALGORITHM_HHO_AVOA, ALGORITHM_NONE,
    ALGORITHM_SCA, ALGORITHM_WOA, Disc, Header, MAX_WAYPOINTS, Message, MessageError, NO_SEQ,
    ObstacleSnapshot, PATH_NO_PATH, PATH_OK, PATH_REASON_GOAL_COVERED, PATH_REASON_GOAL_WALLED_IN,
    PATH_REASON_NONE, PATH_REASON_NOT_FOUND, PATH_REASON_STALE, PATH_REASON_START_COVERED,
    PATH_UNSAFE, PlannedPath, Point2,
};

use crate::optim::Algorithm;
use crate::path::min_clearance;
use crate::plan::{Plan, World};

/// Status of the last path re-published when the obstacle feed went silent (the robot stops).
///
/// The re-published path keeps its `obstacles_seq`, so receivers also see which snapshot it
/// was planned on.
pub const STALE_STATUS: u32 = ipc_types::PATH_STALE;

/// The obstacles of a received snapshot as discs, after [`ObstacleSnapshot::validate`].
pub fn obstacle_discs(snapshot: &ObstacleSnapshot, now_ns: u64) -> Result<Vec<Disc>, MessageError> {
    snapshot.validate(now_ns)?;
    Ok(snapshot.discs().collect())
}

/// The wire code (`ALGORITHM_*`) of an optimizer.
pub fn algorithm_code(algorithm: Algorithm) -> u32 {
    match algorithm {
        Algorithm::HhoAvoa => ALGORITHM_HHO_AVOA,
        Algorithm::Hho => ALGORITHM_HHO,
        Algorithm::Avoa => ALGORITHM_AVOA,
        Algorithm::Woa => ALGORITHM_WOA,
        Algorithm::Gwo => ALGORITHM_GWO,
        Algorithm::Sca => ALGORITHM_SCA,
    }
}

/// Which inputs a path was planned from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Provenance {
    /// Header of the obstacle snapshot planned against.
    pub obstacles: Header,
    /// Header of the robot state planned from; `None` before any state (scenario start).
    pub state: Option<Header>,
    /// Seq of the goal planned to (0 for the scenario's goal).
    pub goal_seq: u64,
}

/// How long the planning call took and what it was allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timing {
    /// The cycle's clock at the end of the planning call: from the snapshot's acceptance,
    /// the decision included (ns).
    pub planning_ns: u64,
    /// The time budget (ns).
    pub budget_ns: u64,
}

/// The `PATH_*` status of `waypoints` planned on `world` with obstacles inflated by
/// `clearance`; `exact_length` is the exact solver's answer (`None`: no path, or the start or
/// goal is inside an inflated obstacle). See the module docs for the rules.
pub fn path_status(
    world: &World<'_>,
    clearance: f64,
    exact_length: Option<f64>,
    waypoints: &[Point2],
) -> u32 {
    path_verdict(world, clearance, exact_length, waypoints).0
}

/// The `PATH_*` status of [`path_status`] and its `PATH_REASON_*`.
pub fn path_verdict(
    world: &World<'_>,
    clearance: f64,
    exact_length: Option<f64>,
    waypoints: &[Point2],
) -> (u32, u32) {
    let inside = |p: Point2| {
        world
            .obstacles
            .iter()
            .any(|d| d.inflated(clearance).contains(p))
    };
    if inside(world.goal) {
        return (PATH_NO_PATH, PATH_REASON_GOAL_COVERED);
    }
    if exact_length.is_none() && !inside(world.start) {
        return (PATH_NO_PATH, PATH_REASON_GOAL_WALLED_IN);
    }
    let finite = waypoints.iter().all(|p| p.x.is_finite() && p.y.is_finite());
    // A robot that has drifted into the margin (start closer than `clearance` to an
    // obstacle, but not touching it) may follow a path that never goes deeper into the
    // margin than where it stands; otherwise it could never leave.
    let start = start_clearance(world, clearance);
    let allowed = if start >= 0.0 {
        0.0
    } else if start > -clearance {
        start - START_DEPTH_TOLERANCE
    } else {
        return (PATH_UNSAFE, PATH_REASON_START_COVERED);
    };
    if waypoints.len() >= 2 && finite && inflated_clearance(world, clearance, waypoints) >= allowed
    {
        (PATH_OK, PATH_REASON_NONE)
    } else {
        (PATH_UNSAFE, PATH_REASON_NOT_FOUND)
    }
}

/// Rounding allowance (m) when a path starts inside the margin: its first segment may not
/// be measurably deeper than its start.
const START_DEPTH_TOLERANCE: f64 = 1e-6;

/// Clearance of the path's start to the obstacles inflated by `clearance` (negative inside).
fn start_clearance(world: &World<'_>, clearance: f64) -> f64 {
    world
        .obstacles
        .iter()
        .map(|d| d.centre().dist(world.start) - d.r - clearance)
        .fold(f64::INFINITY, f64::min)
}

/// Clearance of the polyline through `waypoints` to the obstacles inflated by `clearance`.
fn inflated_clearance(world: &World<'_>, clearance: f64, waypoints: &[Point2]) -> f64 {
    let inflated: Vec<Disc> = world
        .obstacles
        .iter()
        .map(|d| d.inflated(clearance))
        .collect();
    min_clearance(waypoints, &inflated)
}

/// At most [`MAX_WAYPOINTS`] of `points`, evenly spaced by index, first and last kept.
pub fn fit_waypoints(points: &[Point2]) -> Vec<Point2> {
    let n = points.len();
    if n <= MAX_WAYPOINTS {
        return points.to_vec();
    }
    (0..MAX_WAYPOINTS)
        .map(|i| points[(i * (n - 1) + (MAX_WAYPOINTS - 1) / 2) / (MAX_WAYPOINTS - 1)])
        .collect()
}

/// The message for `plan`, planned on `world` (obstacles inflated by `clearance`) by
/// `algorithm`. `header` is the path topic's next header, taken just before publishing.
pub fn path_message(
    header: Header,
    plan: &Plan,
    world: &World<'_>,
    clearance: f64,
    algorithm: Algorithm,
    provenance: &Provenance,
    timing: Timing,
) -> PlannedPath {
    let waypoints = fit_waypoints(&plan.waypoints);
    let (status, reason) = path_verdict(world, clearance, plan.exact_length, &waypoints);
    let published = inflated_clearance(world, clearance, &waypoints);
    let mut msg = base_message(header, provenance, timing);
    msg.status = status;
    msg.reason = reason;
    msg.algorithm = algorithm_code(algorithm);
    msg.cost = non_negative_or_inf(plan.eval.cost);
    msg.length_m = non_negative_or_inf(plan.eval.length);
    msg.duration_s = non_negative_or_inf(plan.eval.duration);
    // The smaller of the curve's and the published polyline's clearance (equal unless the
    // samples had to be thinned out to fit).
    msg.min_clearance_m = match plan.eval.min_clearance.min(published) {
        c if c.is_nan() => f64::NEG_INFINITY,
        c => c,
    };
    msg.evals = plan.evals;
    msg.iterations = plan.iterations as u64;
    if waypoints.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
        // Cannot fail: `fit_waypoints` returns at most MAX_WAYPOINTS points. Non-finite
        // waypoints are left out (count 0, status UNSAFE): the wire forbids them.
        let _ = msg.set_waypoints(&waypoints);
    }
    msg
}

/// The message when the planning call failed: [`PATH_NO_PATH`], no waypoints, no algorithm.
pub fn failed_message(header: Header, provenance: &Provenance, timing: Timing) -> PlannedPath {
    let mut msg = base_message(header, provenance, timing);
    msg.status = PATH_NO_PATH;
    msg.reason = PATH_REASON_GOAL_WALLED_IN;
    msg.algorithm = ALGORITHM_NONE;
    msg
}

/// `last` re-published under `header` with [`STALE_STATUS`]; every other field (what the
/// path was planned from and how) is unchanged.
pub fn stale_message(last: &PlannedPath, header: Header) -> PlannedPath {
    PlannedPath {
        header,
        status: STALE_STATUS,
        reason: PATH_REASON_STALE,
        ..*last
    }
}

fn base_message(header: Header, provenance: &Provenance, timing: Timing) -> PlannedPath {
    PlannedPath {
        header,
        obstacles_seq: provenance.obstacles.seq,
        obstacles_stamp_ns: provenance.obstacles.stamp_ns,
        state_seq: provenance.state.map_or(NO_SEQ, |h| h.seq),
        state_stamp_ns: provenance.state.map_or(0, |h| h.stamp_ns),
        goal_seq: provenance.goal_seq,
        planning_ns: timing.planning_ns,
        budget_ns: timing.budget_ns,
        ..PlannedPath::default()
    }
}

/// `v` when it is `>= 0` (or +inf), else +inf (the wire forbids NaN and negatives).
fn non_negative_or_inf(v: f64) -> f64 {
    if v >= 0.0 { v } else { f64::INFINITY }
}

#[cfg(test)]
mod tests;
