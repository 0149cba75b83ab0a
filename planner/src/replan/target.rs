//! Where to go when the goal cannot be planned to or the robot cannot stay where it is:
//!
//! - [`standoff_candidates`]: free points around a covered (or walled-in) goal, nearest
//!   first, for the replanner to try in order (the first reachable one is the standoff);
//! - [`evasion`]: the nearby point with the best predicted clearance for a robot that
//!   stands still while an obstacle's region is about to reach it, and the straight path
//!   there.
//!
//! Pure geometry on the snapshot; the replanner decides when to use them.

use std::f64::consts::{FRAC_PI_3, PI, TAU};

use ipc_types::{Disc, MovingDisc, Point2, Pose2};

use super::predict::Prediction;
use crate::path::{segment_distance, wrap_angle};

/// Spacing of the standoff candidates, along and across the rings (m).
const STANDOFF_STEP: f64 = 0.15;
/// Farthest standoff candidate from the goal (m).
const STANDOFF_REACH: f64 = 6.0;
/// Distances of the evasion candidates from the robot (m).
const EVASION_DISTANCES: [f64; 5] = [0.25, 0.5, 0.75, 1.0, 1.5];
/// Directions of the evasion candidates.
const EVASION_DIRECTIONS: usize = 24;
/// An evasion must improve the predicted clearance by at least this much (m).
const EVASION_GAIN: f64 = 0.05;

/// Points within `bounds` outside every disc of `discs` grown by `free` (m), on rings around
/// `goal`, nearest the goal first (ties: in angle order from +x).
pub fn standoff_candidates(
    goal: Point2,
    discs: &[Disc],
    free: f64,
    bounds: [f64; 2],
) -> Vec<Point2> {
    let is_free = |p: Point2| {
        (bounds[0]..=bounds[1]).contains(&p.x)
            && (bounds[0]..=bounds[1]).contains(&p.y)
            && discs.iter().all(|d| p.dist(d.centre()) >= d.r + free)
    };
    let mut out = Vec::new();
    if is_free(goal) {
        out.push(goal);
    }
    let rings = (STANDOFF_REACH / STANDOFF_STEP) as usize;
    for k in 1..=rings {
        let rho = k as f64 * STANDOFF_STEP;
        let n = ((TAU * rho / STANDOFF_STEP).ceil() as usize).max(8);
        out.extend(
            (0..n)
                .map(|i| {
                    let a = TAU * i as f64 / n as f64;
                    Point2::new(goal.x + rho * a.cos(), goal.y + rho * a.sin())
                })
                .filter(|&p| is_free(p)),
        );
    }
    out
}

/// A place to evade to and the straight path there.
#[derive(Debug, Clone, PartialEq)]
pub struct Evasion {
    /// Where to go.
    pub to: Point2,
    /// Its predicted clearance over the hold (m, less the clearance; negative: reached).
    pub gap: f64,
    /// The predicted clearance of staying put (m), for comparison.
    pub stay_gap: f64,
}

/// The world an evasion is chosen in: the prediction, the obstacles, the clearance and the
/// bounds.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// How the obstacles' regions grow.
    pub pred: &'a Prediction,
    /// The obstacles of the snapshot.
    pub obstacles: &'a [MovingDisc],
    /// The robot's clearance (m).
    pub clearance: f64,
    /// The field's bounds.
    pub bounds: [f64; 2],
}

/// How fast the robot moves and turns, for the arrival times of [`evasion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agility {
    /// Cruise speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub w: f64,
}

/// The candidate around `pose` whose predicted clearance from `obstacles` (less
/// `clearance`) is the largest over the way there — while the robot turns in place towards it,
/// halfway, and from arrival until `hold` seconds later — reached by a straight
/// segment that enters no disc grown by `clearance` (one that already holds the robot must be
/// left: the segment heads away from its centre), within `bounds`. `None` when no candidate
/// beats staying put by [`EVASION_GAIN`] — or when staying is already safe over the hold
/// (`stay_gap >= 0`). Among the candidates that are safe over the whole hold, the one nearest
/// `goal` wins.
pub fn evasion(
    scene: &Scene<'_>,
    pose: Pose2,
    goal: Point2,
    agility: Agility,
    hold: f64,
) -> Option<Evasion> {
    let Scene {
        pred,
        obstacles,
        clearance,
        bounds,
    } = *scene;
    let p = pose.position();
    let stay_gap = pred.worst_gap(obstacles, p, clearance, 0.0, hold);
    if stay_gap >= 0.0 {
        return None;
    }
    let open = |q: Point2| {
        (bounds[0]..=bounds[1]).contains(&q.x)
            && (bounds[0]..=bounds[1]).contains(&q.y)
            && obstacles.iter().all(|m| {
                let (c, r) = (m.disc.centre(), m.disc.r + clearance);
                if p.dist(c) < r {
                    (q.x - p.x) * (p.x - c.x) + (q.y - p.y) * (p.y - c.y) > 0.0
                } else {
                    segment_distance(p, q, c) >= r
                }
            })
    };
    // The safest candidate, unless several are safe over the whole hold: then the one
    // nearest the goal among them (an evasion should cost the trip as little as it can).
    let mut best: Option<Evasion> = None;
    let mut best_safe: Option<Evasion> = None;
    for d in EVASION_DISTANCES {
        for k in 0..EVASION_DIRECTIONS {
            let a = TAU * k as f64 / EVASION_DIRECTIONS as f64;
            let q = Point2::new(p.x + d * a.cos(), p.y + d * a.sin());
            if !open(q) {
                continue;
            }
            // The robot turns in place first (exposed where it stands) by what its heading, or
            // its rear, is off beyond the follower's 60 degrees, then drives there (forwards
            // or backwards: robot-sim backs along an evasive path behind it).
            let off = wrap_angle(a - pose.theta).abs();
            let turn = (off.min(PI - off) - FRAC_PI_3).max(0.0) / agility.w;
            let arrive = turn + d / agility.v;
            let mid = Point2::new(0.5 * (p.x + q.x), 0.5 * (p.y + q.y));
            let gap = pred
                .worst_gap(obstacles, q, clearance, arrive, hold)
                .min(pred.worst_gap(obstacles, p, clearance, 0.0, turn))
                .min(pred.worst_gap(obstacles, mid, clearance, turn, 0.5 * d / agility.v));
            let e = Evasion {
                to: q,
                gap,
                stay_gap,
            };
            if gap >= 0.0
                && best_safe
                    .as_ref()
                    .is_none_or(|b| q.dist(goal) < b.to.dist(goal))
            {
                best_safe = Some(e.clone());
            }
            if best.as_ref().is_none_or(|b| gap > b.gap) {
                best = Some(e);
            }
        }
    }
    best_safe
        .or(best)
        .filter(|b| b.gap > stay_gap + EVASION_GAIN)
}

/// `n >= 2` points evenly spaced from `a` to `b`, both included.
pub fn segment_points(a: Point2, b: Point2, n: usize) -> Vec<Point2> {
    let n = n.max(2);
    (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            Point2::new(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replan::predict::Model;

    const BOUNDS: [f64; 2] = [-10.0, 10.0];
    const AGILE: Agility = Agility { v: 0.5, w: 3.0 };
    const GOAL: Point2 = Point2::new(0.0, 8.0);

    fn scene<'a>(pred: &'a Prediction, obstacles: &'a [MovingDisc]) -> Scene<'a> {
        Scene {
            pred,
            obstacles,
            clearance: 0.3,
            bounds: BOUNDS,
        }
    }

    fn bound() -> Prediction {
        Prediction {
            model: Model::Bound,
            speed_bound: 0.5,
            cap: 0.5,
        }
    }

    #[test]
    fn standoff_candidates_start_at_a_free_goal_and_skip_covered_points() {
        let free = standoff_candidates(Point2::new(5.0, 5.0), &[], 0.3, BOUNDS);
        assert_eq!(free[0], Point2::new(5.0, 5.0));
        // A disc of radius 1 on the goal, free distance 0.3: the nearest candidates sit on
        // the first ring beyond 1.3 m, every one of them outside the grown disc.
        let disc = [Disc::new(0.0, 0.0, 1.0)];
        let c = standoff_candidates(Point2::new(0.0, 0.0), &disc, 0.3, BOUNDS);
        let first = c[0].dist(Point2::new(0.0, 0.0));
        assert!((1.3..1.3 + STANDOFF_STEP).contains(&first), "{first}");
        assert!(c.iter().all(|p| p.dist(Point2::new(0.0, 0.0)) >= 1.3));
        let d: Vec<f64> = c.iter().map(|p| p.dist(Point2::new(0.0, 0.0))).collect();
        assert!(d.windows(2).all(|w| w[0] <= w[1] + 1e-12), "nearest first");
        // Out of bounds: nothing.
        assert!(standoff_candidates(Point2::new(20.0, 20.0), &[], 0.3, BOUNDS).is_empty());
    }

    #[test]
    fn a_robot_in_the_way_of_an_obstacle_evades_away_from_it() {
        // The obstacle's edge is 0.4 m from the robot: within 0.3 + 0.5 of growth.
        let obstacles = [MovingDisc::still(Disc::new(1.4, 0.0, 1.0))];
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let e = evasion(&scene(&bound(), &obstacles), pose, GOAL, AGILE, 1.0).unwrap();
        assert!(e.stay_gap < 0.0 && e.gap > e.stay_gap);
        assert!(e.to.x < 0.0, "away from the obstacle: {:?}", e.to);
        // Far from every obstacle: no evasion.
        let far = [MovingDisc::still(Disc::new(8.0, 0.0, 1.0))];
        assert_eq!(
            evasion(&scene(&bound(), &far), pose, GOAL, AGILE, 1.0),
            None
        );
    }

    #[test]
    fn a_robot_inside_the_margin_leaves_by_heading_away() {
        let obstacles = [MovingDisc::still(Disc::new(1.2, 0.0, 1.0))];
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let e = evasion(&scene(&bound(), &obstacles), pose, GOAL, AGILE, 1.0).unwrap();
        assert!(e.to.x < 0.0, "{:?}", e.to);
    }

    #[test]
    fn segment_points_include_both_ends() {
        let p = segment_points(Point2::new(0.0, 0.0), Point2::new(1.0, 2.0), 3);
        assert_eq!(
            p,
            [
                Point2::new(0.0, 0.0),
                Point2::new(0.5, 1.0),
                Point2::new(1.0, 2.0)
            ]
        );
        assert_eq!(
            segment_points(Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), 0).len(),
            2
        );
    }
}
