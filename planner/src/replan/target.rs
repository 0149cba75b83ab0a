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
/// The farthest evasion candidate (m).
const EVASION_REACH: f64 = EVASION_DISTANCES[EVASION_DISTANCES.len() - 1];
/// Directions of the evasion candidates.
const EVASION_DIRECTIONS: usize = 24;
/// How much deeper (m) an evasive segment may go into an obstacle grown by the clearance that
/// the robot already stands in (sideways along a corridor between two such obstacles).
const DEEPER: f64 = 0.03;
/// An evasion must improve the predicted clearance by at least this much (m) ...
const EVASION_GAIN: f64 = 0.05;
/// ... or, when a directed obstacle would run the robot over, how long it stays clear by
/// at least this much (s).
const LASTING_GAIN: f64 = 0.5;
/// How long an evasion point should stay clear of the obstacles moving on with their
/// velocity estimates after the robot arrives there (s): a point ahead of an obstacle on
/// its track is safe for the short hold but is run over later, so the robot would be chased
/// down the track; a point beside the track lasts.
pub const EVASION_LASTING_S: f64 = 8.0;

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
    /// How long the point stays clear after arrival of the directed obstacles moving on in
    /// a straight line with their velocity estimates, up to [`EVASION_LASTING_S`] (s).
    pub lasting: f64,
}

/// The earliest time in `[from, from + horizon]` at which obstacle `m`, moving on in a
/// straight line with its velocity estimate, comes within `reach` (m) of `q` (the centre
/// distance); `None`: not within the horizon. Solved in closed form.
pub fn linear_reach(m: &MovingDisc, q: Point2, reach: f64, from: f64, horizon: f64) -> Option<f64> {
    let c = m.centre_at(from);
    let (dx, dy) = (c.x - q.x, c.y - q.y);
    let c0 = dx * dx + dy * dy - reach * reach;
    if c0 <= 0.0 {
        return Some(from);
    }
    let a = m.vx * m.vx + m.vy * m.vy;
    let b = dx * m.vx + dy * m.vy; // half the linear coefficient
    let disc = b * b - a * c0;
    if a <= 0.0 || b >= 0.0 || disc < 0.0 {
        return None; // still, moving away, or passing wide
    }
    let t = (-b - disc.sqrt()) / a;
    (t <= horizon).then_some(from + t)
}

/// True when the robot at `pose`, driving straight on at `v` (m/s, negative: backwards),
/// comes within `clearance` (m) of an obstacle's edge within `within` seconds, each obstacle
/// going straight on with its velocity estimate. An obstacle faster than `cruise` (m/s, the
/// robot's top speed) is looked at that many times longer: the robot cannot outrun it, so
/// it must step aside sooner. With zero velocities (a feed that sends only a bound) only the
/// robot moves. [`linear_reach`] of the obstacle's motion relative to the robot.
pub fn on_collision_course(
    obstacles: &[MovingDisc],
    pose: Pose2,
    v: f64,
    clearance: f64,
    within: f64,
    cruise: f64,
) -> bool {
    let (rvx, rvy) = (v * pose.theta.cos(), v * pose.theta.sin());
    obstacles.iter().any(|m| {
        let stretch = if cruise > 0.0 {
            (m.speed() / cruise).max(1.0)
        } else {
            1.0
        };
        let relative = MovingDisc::new(m.disc, m.vx - rvx, m.vy - rvy);
        let reach = m.disc.r + clearance;
        linear_reach(&relative, pose.position(), reach, 0.0, within * stretch).is_some()
    })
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
    /// Per obstacle: directed ([`super::track::Directed`]), so its velocity estimate is
    /// trusted to say where it goes.
    pub directed: &'a [bool],
    /// A standing robot that a directed obstacle would run over within this time evades
    /// (s).
    pub lookahead: f64,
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
/// (`stay_gap >= 0`) and no directed obstacle would run the robot over within the
/// look-ahead. Among the candidates that are safe over the whole hold, the one that stays
/// clear longest of the directed obstacles moving on with their velocity estimates wins (up
/// to [`EVASION_LASTING_S`]: beside an obstacle's track, not ahead on it), then the one
/// nearest `goal`. `keep`, the point of the evasion under way, is kept while it is safe
/// over the hold and lasts within [`LASTING_GAIN`] of the best.
pub fn evasion(
    scene: &Scene<'_>,
    pose: Pose2,
    goal: Point2,
    agility: Agility,
    hold: f64,
    keep: Option<Point2>,
) -> Option<Evasion> {
    let Scene {
        pred,
        obstacles,
        clearance,
        bounds,
        directed,
        lookahead,
    } = *scene;
    let p = pose.position();
    // How long `q` stays clear, from `from` on, of the directed obstacles going on straight.
    let lasting_at = |q: Point2, from: f64| {
        let reached_at = obstacles
            .iter()
            .zip(directed.iter().chain(std::iter::repeat(&false)))
            .filter(|(_, d)| **d)
            .filter_map(|(m, _)| linear_reach(m, q, m.disc.r + clearance, from, EVASION_LASTING_S))
            .fold(f64::INFINITY, f64::min);
        (reached_at - from).min(EVASION_LASTING_S)
    };
    let stay_gap = pred.worst_gap(obstacles, p, clearance, 0.0, hold);
    let stay_lasting = lasting_at(p, 0.0);
    let run_over = stay_lasting < lookahead;
    if stay_gap >= 0.0 && !run_over {
        return None;
    }
    // A segment may not cross into an obstacle grown by the clearance, nor go deeper than
    // [`DEEPER`] into one the robot already stands in. (Only moves straight away from such an
    // obstacle used to pass: a robot squeezed between two had no move left but to stay,
    // although the corridor between them led out — trial 17 of paper-dynamic.) The timed
    // gaps of `judge` then rank what is left.
    let open = |q: Point2| {
        (bounds[0]..=bounds[1]).contains(&q.x)
            && (bounds[0]..=bounds[1]).contains(&q.y)
            && obstacles.iter().all(|m| {
                let (c, r) = (m.disc.centre(), m.disc.r + clearance);
                let here = p.dist(c);
                segment_distance(p, q, c) >= if here < r { here - DEEPER } else { r }
            })
    };
    // The safest candidate, unless several are safe over the whole hold: then the one
    // nearest the goal among them (an evasion should cost the trip as little as it can).
    // The candidate `q`, `d` away from the robot in direction `a`.
    let judge = |q: Point2, d: f64, a: f64| {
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
        Evasion {
            to: q,
            gap,
            stay_gap,
            lasting: lasting_at(q, arrive),
        }
    };
    let mut best: Option<Evasion> = None;
    let mut best_safe: Option<Evasion> = None;
    for d in EVASION_DISTANCES {
        for k in 0..EVASION_DIRECTIONS {
            let a = TAU * k as f64 / EVASION_DIRECTIONS as f64;
            let q = Point2::new(p.x + d * a.cos(), p.y + d * a.sin());
            if !open(q) {
                continue;
            }
            let e = judge(q, d, a);
            let (gap, lasting) = (e.gap, e.lasting);
            // Safe over the hold: the longest lasting wins, then the nearest the goal.
            let beats = |b: &Evasion| {
                lasting > b.lasting + 1e-9
                    || (lasting >= b.lasting - 1e-9 && q.dist(goal) < b.to.dist(goal))
            };
            if gap >= 0.0 && best_safe.as_ref().is_none_or(beats) {
                best_safe = Some(e.clone());
            }
            if best.as_ref().is_none_or(|b| gap > b.gap) {
                best = Some(e);
            }
        }
    }
    // The point of the evasion under way, while it is still safe over the hold and lasts
    // nearly as long as the best: a robot re-deciding from every pose on its way would
    // swing between two equally good sides of a track and stay on it.
    let kept = keep
        .filter(|&q| (1e-3..=EVASION_REACH).contains(&q.dist(p)) && open(q))
        .map(|q| judge(q, q.dist(p), (q.y - p.y).atan2(q.x - p.x)))
        .filter(|e| {
            e.gap >= 0.0
                && best_safe
                    .as_ref()
                    .is_none_or(|b| e.lasting >= b.lasting - LASTING_GAIN)
        });
    kept.or(best_safe).or(best).filter(|b| {
        b.gap > stay_gap + EVASION_GAIN
            || (run_over && b.gap >= 0.0 && b.lasting > stay_lasting + LASTING_GAIN)
    })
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
            directed: &[],
            lookahead: 4.0,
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
        let e = evasion(&scene(&bound(), &obstacles), pose, GOAL, AGILE, 1.0, None).unwrap();
        assert!(e.stay_gap < 0.0 && e.gap > e.stay_gap);
        assert!(e.to.x < 0.0, "away from the obstacle: {:?}", e.to);
        // Far from every obstacle: no evasion.
        let far = [MovingDisc::still(Disc::new(8.0, 0.0, 1.0))];
        assert_eq!(
            evasion(&scene(&bound(), &far), pose, GOAL, AGILE, 1.0, None),
            None
        );
    }

    #[test]
    fn a_robot_on_an_obstacles_track_steps_aside_instead_of_running_ahead() {
        // An obstacle comes along the x axis at 0.4 m/s; the goal lies behind the robot on
        // the track, so "nearest the goal" alone would flee down the track.
        let obstacles = [MovingDisc::new(Disc::new(1.0, 0.0, 0.5), -0.4, 0.0)];
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let goal = Point2::new(-8.0, 0.0);
        let pred = bound();
        let directed = Scene {
            directed: &[true],
            ..scene(&pred, &obstacles)
        };
        let e = evasion(&directed, pose, goal, AGILE, 0.6, None).unwrap();
        assert!(
            e.to.y.abs() >= 0.5 + 0.3,
            "off the swept corridor: {:?}",
            e.to
        );
        assert_eq!(e.lasting, EVASION_LASTING_S);
    }

    #[test]
    fn a_directed_obstacle_still_far_off_makes_a_standing_robot_step_aside_early() {
        // 2 m away at 0.4 m/s: no region reaches the robot within the hold, but the obstacle
        // would run it over in 3 s, within the 4 s look-ahead.
        let obstacles = [MovingDisc::new(Disc::new(2.0, 0.0, 0.5), -0.4, 0.0)];
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let pred = bound();
        let random = scene(&pred, &obstacles);
        assert_eq!(
            evasion(&random, pose, GOAL, AGILE, 0.6, None),
            None,
            "not directed"
        );
        let directed = Scene {
            directed: &[true],
            ..random
        };
        let e = evasion(&directed, pose, GOAL, AGILE, 0.6, None).unwrap();
        assert!(e.to.y.abs() >= 0.8, "beside the track: {:?}", e.to);
        assert!(e.gap >= 0.0);
    }

    #[test]
    fn a_collision_course_by_hand() {
        // Robot at the origin heading +x at 0.5 m/s; a disc of radius 0.5 whose edge is 1.2 m
        // ahead, coming at 0.5 m/s: the gap closes at 1 m/s, to the 0.3 m clearance in 0.9 s.
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let head_on = [MovingDisc::new(Disc::new(1.7, 0.0, 0.5), -0.5, 0.0)];
        assert!(on_collision_course(&head_on, pose, 0.5, 0.3, 1.0, 0.5));
        assert!(!on_collision_course(&head_on, pose, 0.5, 0.3, 0.8, 0.5));
        // Standing, the gap closes at 0.5 m/s only: 1.8 s.
        assert!(!on_collision_course(&head_on, pose, 0.0, 0.3, 1.0, 0.5));
        // Backing away at 0.5 m/s: never.
        assert!(!on_collision_course(&head_on, pose, -0.5, 0.3, 10.0, 0.5));
        // Passing 0.9 m wide (centre line 1.4 m off, reach 0.8 m): never.
        let wide = [MovingDisc::new(Disc::new(1.7, 1.4, 0.5), -0.5, 0.0)];
        assert!(!on_collision_course(&wide, pose, 0.5, 0.3, 10.0, 0.5));
        // A still disc the robot drives at (a feed without velocities): 1.2 m at 0.5 m/s,
        // 1.8 s to the clearance.
        let still = [MovingDisc::still(Disc::new(1.7, 0.0, 0.5))];
        assert!(on_collision_course(&still, pose, 0.5, 0.3, 1.9, 0.5));
        assert!(!on_collision_course(&still, pose, 0.5, 0.3, 1.7, 0.5));
        // An obstacle twice as fast as the robot is looked at twice as long: 3 m of gap
        // closing at 1.5 m/s is 2 s, beyond 1.2 s but within 2 x 1.2 s.
        let fast = [MovingDisc::new(Disc::new(3.8, 0.0, 0.5), -1.0, 0.0)];
        assert!(on_collision_course(&fast, pose, 0.5, 0.3, 1.2, 0.5));
        assert!(!on_collision_course(&fast, pose, 0.5, 0.3, 1.2, 0.0));
    }

    #[test]
    fn linear_reach_by_hand() {
        // Centre 3 m away closing at 1 m/s, reach 1 m: 2 s.
        let m = MovingDisc::new(Disc::new(3.0, 0.0, 0.5), -1.0, 0.0);
        let q = Point2::new(0.0, 0.0);
        assert!((linear_reach(&m, q, 1.0, 0.0, 10.0).unwrap() - 2.0).abs() < 1e-12);
        assert!((linear_reach(&m, q, 1.0, 0.5, 10.0).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(linear_reach(&m, q, 1.0, 0.0, 1.5), None);
        // Passing 1.5 m wide of q never comes within 1 m; moving away never does.
        let wide = MovingDisc::new(Disc::new(3.0, 1.5, 0.5), -1.0, 0.0);
        assert_eq!(linear_reach(&wide, q, 1.0, 0.0, 10.0), None);
        let away = MovingDisc::new(Disc::new(3.0, 0.0, 0.5), 1.0, 0.0);
        assert_eq!(linear_reach(&away, q, 1.0, 0.0, 10.0), None);
        assert_eq!(
            linear_reach(&away, Point2::new(2.5, 0.0), 1.0, 0.0, 10.0),
            Some(0.0)
        );
    }

    #[test]
    fn a_robot_inside_the_margin_leaves_by_heading_away() {
        let obstacles = [MovingDisc::still(Disc::new(1.2, 0.0, 1.0))];
        let pose = Pose2::new(0.0, 0.0, 0.0);
        let e = evasion(&scene(&bound(), &obstacles), pose, GOAL, AGILE, 1.0, None).unwrap();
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
