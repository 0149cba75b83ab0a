//! The shortest contact-free trip with full foresight: a yardstick for the dynamic study.
//!
//! The exact shortest path of the static study ([`planner::exact`]) has no counterpart for a
//! moving field: what a planner that saw only the present could have driven is not known.
//! This module answers a bound on it. Given the whole future of the obstacle field (one
//! frame of discs a period, as the feed moves them: they jump at each period and stand still
//! between), it searches the shortest trip from the start to the goal that keeps the robot's
//! centre `clearance` from every obstacle's edge at every instant and drives no faster than
//! `v_max`, arriving within the time limit.
//!
//! **The search.** A* over space-time states (a point of a square lattice of spacing `h`, a
//! period boundary). A move goes from one lattice point to another in 1 to
//! [`Lattice::max_periods`] periods at constant speed (at most `v_max`; waiting is the move
//! of length 0), and each part of its straight segment is checked, exactly, against the
//! frame of the period it is driven in; a move is the shortest way to cover its displacement
//! (one that fits in fewer periods is not offered again slower: waiting does that). Its cost
//! is its length, so the answer is the shortest trip, and among equals the first found. The
//! heuristic is the straight distance to the goal less the goal tolerance (admissible), and a
//! state from which the goal cannot be reached in time at `v_max` is not expanded.
//!
//! **What it relaxes and what it restricts**, so the figure reads as a near lower bound on
//! any robot's contact-free trip and not as a plan: the robot is a point that turns at once
//! (the DWMR turns in place, which costs time but no length); it knows the future and plans
//! no latency. Against that, its positions are lattice points at the period boundaries and
//! its directions those of lattice vectors up to `max_periods · v_max · period` long (with
//! `h` = 5 cm and three periods, 72 directions: a straight line at the worst angle is 0.49 %
//! longer); the start is snapped to the nearest lattice point and the trip ends on a lattice
//! point within the goal tolerance (each up to `h / √2` from where a robot could be).
//!
//! Pure: no clock, no IPC; the buffers are allocated once per [`Search`] and reused.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use ipc_types::scenario::Scenario;
use ipc_types::{Disc, Point2};
use obstacle_feed::ObstacleField;
use planner::path::segment_distance;

use crate::trial::TrialDraw;

/// The lattice the search runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// Spacing (m), > 0.
    pub h: f64,
    /// The longest move in periods, ≥ 1: the finer the directions, the slower the search.
    pub max_periods: usize,
}

impl Default for Lattice {
    /// 5 cm, moves of up to three periods.
    fn default() -> Self {
        Self {
            h: 0.05,
            max_periods: 3,
        }
    }
}

/// One trip's question.
#[derive(Debug, Clone, Copy)]
pub struct Query<'a> {
    /// The obstacles during each period: `frames[j]` from `j · period_s` to `(j + 1) ·
    /// period_s`; the last frame holds to the time limit.
    pub frames: &'a [Vec<Disc>],
    /// The field's period (s), > 0.
    pub period_s: f64,
    /// The robot's top speed (m/s), > 0.
    pub v_max: f64,
    /// Where the robot starts at time 0.
    pub start: Point2,
    /// Where it must arrive.
    pub goal: Point2,
    /// Within this of the goal counts as arrived (m), > 0.
    pub goal_tolerance: f64,
    /// The robot's centre keeps this from every obstacle's edge (m), ≥ 0.
    pub clearance: f64,
    /// The square field `[lo, hi]²` the robot stays in.
    pub bounds: [f64; 2],
    /// The trip must end by this time (s).
    pub time_limit_s: f64,
    /// Trips longer than this are not searched (m): every trip of at most this length stays
    /// in the ellipse of foci start and goal it spans, so the answer is exact up to it, and
    /// `None` means none as short.
    pub max_length: f64,
}

/// The shortest trip found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trip {
    /// Its length (m), on the lattice.
    pub length: f64,
    /// When it arrives (s): one arrival of a shortest trip, not the earliest (waiting is
    /// free, so a shortest trip may wait longer than it must).
    pub arrival_s: f64,
}

/// A point of a trip and when the robot is there; between two, it drives the straight
/// segment at constant speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Where (m).
    pub p: Point2,
    /// When (s).
    pub t_s: f64,
}

/// Why a query could not be searched.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QueryError {
    /// A parameter is out of its range.
    #[error("{0} is out of range")]
    Range(&'static str),
    /// The lattice is too large for the state index.
    #[error("{0} lattice states are more than the search can index")]
    TooLarge(u64),
}

/// A move: a displacement in lattice steps over `periods` periods.
#[derive(Debug, Clone, Copy)]
struct Move {
    dx: i32,
    dy: i32,
    periods: usize,
    length: f64,
}

/// The search's buffers, kept between queries of the same size.
#[derive(Debug, Default)]
pub struct Search {
    /// Best length found to each state (f32: the lattice's lengths need no more).
    best: Vec<f32>,
    /// The state each state was best reached from.
    parent: Vec<u32>,
    /// The last trip found, start first.
    route: Vec<Waypoint>,
    /// (f, deeper first, state): among equal estimates the longer way done is taken first.
    heap: BinaryHeap<Reverse<(u32, u32, u32)>>,
    moves: Vec<Move>,
    /// States expanded by the last query.
    pub expanded: u64,
}

impl Search {
    /// The waypoints of the trip the last [`Search::shortest_trip`] found (empty when it
    /// found none): the lattice start at 0 s, then the end of every move, waits included.
    pub fn route(&self) -> &[Waypoint] {
        &self.route
    }

    /// The shortest contact-free trip of `q` on `lattice`; `Ok(None)`: none arrives in time.
    pub fn shortest_trip(
        &mut self,
        q: &Query<'_>,
        lattice: Lattice,
    ) -> Result<Option<Trip>, QueryError> {
        check(q, lattice)?;
        let h = lattice.h;
        let n = ((q.bounds[1] - q.bounds[0]) / h).floor() as i64 + 1;
        let periods = (q.time_limit_s / q.period_s + 1e-9).floor() as i64;
        let states = (n * n) as u64 * (periods as u64 + 1);
        if states >= u32::MAX as u64 {
            return Err(QueryError::TooLarge(states));
        }
        let (n, periods) = (n as i32, periods as usize);
        let step = q.v_max * q.period_s;
        self.moves = moves(h, step, lattice.max_periods);
        self.best.clear();
        self.best.resize(states as usize, f32::INFINITY);
        self.parent.clear();
        self.parent.resize(states as usize, u32::MAX);
        self.route.clear();
        self.heap.clear();
        self.expanded = 0;

        let cell = |p: Point2| {
            let i = ((p.x - q.bounds[0]) / h).round() as i32;
            let j = ((p.y - q.bounds[0]) / h).round() as i32;
            (i.clamp(0, n - 1), j.clamp(0, n - 1))
        };
        let at =
            |i: i32, j: i32| Point2::new(q.bounds[0] + h * i as f64, q.bounds[0] + h * j as f64);
        let frame = |t: usize| &q.frames[t.min(q.frames.len() - 1)][..];
        let to_go = |p: Point2| (p.dist(q.goal) - q.goal_tolerance).max(0.0);
        let layer = (n * n) as usize;
        let index = |i: i32, j: i32, t: usize| (t * layer + (j * n + i) as usize) as u32;
        // A state's lattice point and period.
        let decode = |s: u32| {
            let (t, c) = (s as usize / layer, s as usize % layer);
            ((c % n as usize) as i32, (c / n as usize) as i32, t)
        };

        let (si, sj) = cell(q.start);
        if !point_clear(at(si, sj), frame(0), q.clearance) {
            return Ok(None);
        }
        self.best[index(si, sj, 0) as usize] = 0.0;
        self.heap.push(Reverse((
            key(to_go(at(si, sj))),
            deeper(0.0),
            index(si, sj, 0),
        )));
        while let Some(Reverse((_, d, s))) = self.heap.pop() {
            let g = self.best[s as usize];
            if d != deeper(g) {
                // A shorter way to the state was found after this entry.
                continue;
            }
            let (i, j, t) = decode(s);
            let p = at(i, j);
            if p.dist(q.goal) <= q.goal_tolerance {
                let mut at_state = s;
                loop {
                    let (i, j, t) = decode(at_state);
                    self.route.push(Waypoint {
                        p: at(i, j),
                        t_s: t as f64 * q.period_s,
                    });
                    match self.parent[at_state as usize] {
                        u32::MAX => break,
                        from => at_state = from,
                    }
                }
                self.route.reverse();
                return Ok(Some(Trip {
                    length: f64::from(g),
                    arrival_s: t as f64 * q.period_s,
                }));
            }
            self.expanded += 1;
            for m in &self.moves {
                let t2 = t + m.periods;
                let (i2, j2) = (i + m.dx, j + m.dy);
                if t2 > periods || i2 < 0 || j2 < 0 || i2 >= n || j2 >= n {
                    continue;
                }
                let p2 = at(i2, j2);
                // Not reachable in time from there at top speed.
                let rest = to_go(p2);
                if rest > (periods - t2) as f64 * step + 1e-9 {
                    continue;
                }
                let g2 = g + m.length as f32;
                let f2 = f64::from(g2) + rest;
                let s2 = index(i2, j2, t2);
                if f2 > q.max_length || g2 >= self.best[s2 as usize] {
                    continue;
                }
                let clear = (0..m.periods).all(|k| {
                    let a = lerp(p, p2, k as f64 / m.periods as f64);
                    let b = lerp(p, p2, (k + 1) as f64 / m.periods as f64);
                    segment_clear(a, b, frame(t + k), q.clearance)
                });
                if !clear {
                    continue;
                }
                self.best[s2 as usize] = g2;
                self.parent[s2 as usize] = s;
                self.heap.push(Reverse((key(f2), deeper(g2), s2)));
            }
        }
        Ok(None)
    }
}

/// Trial `k` of a dynamic scenario as the study's closed loop meets it: the obstacle field
/// of seed `k` frame by frame, and the trial's start and goal.
#[derive(Debug, Clone)]
pub struct TrialWorld {
    /// The obstacles during each period ([`Query::frames`]).
    pub frames: Vec<Vec<Disc>>,
    /// The field's period (s).
    pub period_s: f64,
    /// The trial's start.
    pub start: Point2,
    /// The trial's goal.
    pub goal: Point2,
    /// The scenario's square field.
    pub bounds: [f64; 2],
}

impl TrialWorld {
    /// Trial `k` of `scn` over `time_limit_s`, its start and goal drawn with the study's
    /// `endpoint_clearance` (SPEC §1); an error names a scenario without `[dynamics]` or a
    /// field the feed rejects.
    pub fn new(
        scn: &Scenario,
        k: u64,
        endpoint_clearance: f64,
        time_limit_s: f64,
    ) -> Result<Self, String> {
        let d = scn
            .dynamics
            .ok_or_else(|| format!("{}: no [dynamics]: not a dynamic scenario", scn.name))?;
        let mut field =
            ObstacleField::new(&scn.obstacles, d, k).map_err(|e| format!("{}: {e}", scn.name))?;
        let periods = (time_limit_s / d.period_s).ceil().max(0.0) as usize;
        let (start, goal) = scn.trial_endpoints(k, endpoint_clearance);
        Ok(Self {
            frames: frames(&mut field, periods),
            period_s: d.period_s,
            start,
            goal,
            bounds: [scn.lb, scn.ub],
        })
    }

    /// The question of the shortest trip here for a robot of top speed `v_max` that arrives
    /// within `goal_tolerance`, keeps `clearance` and ends by `time_limit_s`, searched up to
    /// `max_factor` times the straight distance.
    pub fn query(
        &self,
        v_max: f64,
        goal_tolerance: f64,
        clearance: f64,
        time_limit_s: f64,
        max_factor: f64,
    ) -> Query<'_> {
        Query {
            frames: &self.frames,
            period_s: self.period_s,
            v_max,
            start: self.start,
            goal: self.goal,
            goal_tolerance,
            clearance,
            bounds: self.bounds,
            time_limit_s,
            max_length: max_factor * self.start.dist(self.goal),
        }
    }
}

/// The obstacles of `field` during each of its next `periods + 1` periods, as the study's
/// closed loop meets them: frame 0 as the field is now, then one step a period.
fn frames(field: &mut ObstacleField, periods: usize) -> Vec<Vec<Disc>> {
    let mut out = Vec::with_capacity(periods + 1);
    for k in 0..=periods {
        if k > 0 {
            field.step();
        }
        out.push(field.current().to_vec());
    }
    out
}

/// The parameters in range.
fn check(q: &Query<'_>, lattice: Lattice) -> Result<(), QueryError> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    let tests = [
        (positive(lattice.h), "the lattice spacing"),
        (
            (1..=8).contains(&lattice.max_periods),
            "the longest move (1 to 8 periods)",
        ),
        (!q.frames.is_empty(), "the frames (none)"),
        (positive(q.period_s), "the period"),
        (positive(q.v_max), "the top speed"),
        (positive(q.goal_tolerance), "the goal tolerance"),
        (
            q.clearance.is_finite() && q.clearance >= 0.0,
            "the clearance",
        ),
        (
            q.bounds[0].is_finite() && q.bounds[1].is_finite() && q.bounds[1] > q.bounds[0],
            "the bounds",
        ),
        (
            q.time_limit_s.is_finite() && q.time_limit_s >= 0.0,
            "the time limit",
        ),
        (q.start.x.is_finite() && q.start.y.is_finite(), "the start"),
        (q.goal.x.is_finite() && q.goal.y.is_finite(), "the goal"),
    ];
    match tests.iter().find(|(ok, _)| !ok) {
        Some((_, what)) => Err(QueryError::Range(what)),
        None => Ok(()),
    }
}

/// The moves: every lattice displacement, in the fewest periods that cover it at `step` m a
/// period (up to `max_periods`), with waiting as the move of length 0 over one period.
fn moves(h: f64, step: f64, max_periods: usize) -> Vec<Move> {
    let reach = (max_periods as f64 * step / h + 1e-9).floor() as i32;
    let mut out = Vec::new();
    for dx in -reach..=reach {
        for dy in -reach..=reach {
            let length = h * f64::from(dx * dx + dy * dy).sqrt();
            let periods = ((length / step) - 1e-9).ceil().max(1.0) as usize;
            if periods <= max_periods {
                out.push(Move {
                    dx,
                    dy,
                    periods,
                    length,
                });
            }
        }
    }
    out
}

/// A heap key: the positive f32's bits order as the value does.
fn key(f: f64) -> u32 {
    (f as f32).to_bits()
}

/// The second heap key: the longer the way done (a positive f32), the smaller.
fn deeper(g: f32) -> u32 {
    u32::MAX - g.to_bits()
}

fn lerp(a: Point2, b: Point2, s: f64) -> Point2 {
    Point2::new(a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s)
}

/// `p` keeps `clearance` from every edge of `discs`.
fn point_clear(p: Point2, discs: &[Disc], clearance: f64) -> bool {
    segment_clear(p, p, discs, clearance)
}

/// Every point of the segment `a`–`b` keeps `clearance` from every edge of `discs`.
fn segment_clear(a: Point2, b: Point2, discs: &[Disc], clearance: f64) -> bool {
    discs
        .iter()
        .all(|d| segment_distance(a, b, d.centre()) >= d.r + clearance)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn query<'a>(frames: &'a [Vec<Disc>], start: Point2, goal: Point2) -> Query<'a> {
        Query {
            frames,
            period_s: 0.2,
            v_max: 0.5,
            start,
            goal,
            goal_tolerance: 0.05,
            clearance: 0.3,
            bounds: [-5.0, 5.0],
            time_limit_s: 60.0,
            max_length: 2.0 * start.dist(goal),
        }
    }

    #[test]
    fn an_empty_field_is_crossed_straight_at_top_speed() {
        let frames = vec![vec![]];
        let (a, b) = (Point2::new(-3.0, -1.0), Point2::new(3.0, 1.2));
        let trip = Search::default()
            .shortest_trip(&query(&frames, a, b), Lattice::default())
            .unwrap()
            .unwrap();
        let d = a.dist(b);
        // The lattice's directions make it at most 0.5 % longer, less the tolerance.
        assert!(
            trip.length >= d - 0.05 - 0.08 && trip.length <= d * 1.005,
            "{trip:?} vs {d}"
        );
        assert!(
            trip.arrival_s >= (d - 0.1) / 0.5,
            "no faster than top speed: {trip:?}"
        );
    }

    #[test]
    fn a_still_disc_is_passed_at_the_clearance_like_the_exact_path() {
        // A disc of radius 1 at the origin, clearance 0.3: the exact path from (-3, 0) to
        // (3, 0) runs on the tangents to the circle of radius R = 1.3 and the arc between
        // them: 2 √(9 − R²) + R (π − 2 acos(R / 3)).
        let frames = vec![vec![Disc::new(0.0, 0.0, 1.0)]];
        let (a, b) = (Point2::new(-3.0, 0.0), Point2::new(3.0, 0.0));
        let r: f64 = 1.3;
        let exact =
            2.0 * (9.0 - r * r).sqrt() + r * (std::f64::consts::PI - 2.0 * (r / 3.0).acos());
        let trip = Search::default()
            .shortest_trip(&query(&frames, a, b), Lattice::default())
            .unwrap()
            .unwrap();
        assert!(
            trip.length >= exact - 0.1 && trip.length <= exact * 1.01,
            "{trip:?} vs exact {exact}"
        );
    }

    #[test]
    fn a_disc_parked_on_the_goal_is_waited_out_and_a_permanent_one_is_not_reachable() {
        let (a, b) = (Point2::new(-2.0, 0.0), Point2::new(2.0, 0.0));
        let on_goal = Disc::new(2.0, 0.0, 0.5);
        let away = Disc::new(4.5, 4.5, 0.1);
        // On the goal for 10 s (50 periods), then gone.
        let mut frames = vec![vec![on_goal]; 50];
        frames.push(vec![away]);
        let trip = Search::default()
            .shortest_trip(&query(&frames, a, b), Lattice::default())
            .unwrap()
            .unwrap();
        assert!(trip.arrival_s >= 10.0, "{trip:?}");
        assert!(
            (trip.length - 4.0).abs() < 0.06,
            "waiting costs no length: {trip:?}"
        );
        let always = vec![vec![on_goal]];
        let short = Query {
            time_limit_s: 12.0,
            max_length: 5.0,
            ..query(&always, a, b)
        };
        let none = Search::default()
            .shortest_trip(&short, Lattice::default())
            .unwrap();
        assert_eq!(none, None);
    }

    #[test]
    fn an_obstacle_crossing_the_way_is_let_by_rather_than_driven_round() {
        // A long wall of discs sweeps across the straight line for the first 4 s, far
        // faster than the robot; after it has gone by the way is open. Driving round the
        // wall is long; waiting for it is free.
        let (a, b) = (Point2::new(-2.0, 0.0), Point2::new(2.0, 0.0));
        let mut frames = Vec::new();
        for k in 0..20 {
            let y = -4.0 + 0.4 * k as f64;
            frames.push(
                (0..9)
                    .map(|i| Disc::new(-0.8 + 0.2 * i as f64, y, 0.3))
                    .collect(),
            );
        }
        frames.push(vec![]);
        let trip = Search::default()
            .shortest_trip(&query(&frames, a, b), Lattice::default())
            .unwrap()
            .unwrap();
        assert!(trip.length < 4.1, "{trip:?}");
    }

    #[test]
    fn the_default_moves_cover_72_directions_with_a_worst_angle_below_half_a_percent() {
        let l = Lattice::default();
        let mut angles: Vec<f64> = moves(l.h, 0.5 * 0.2, l.max_periods)
            .iter()
            .filter(|m| m.length > 0.0)
            .map(|m| f64::from(m.dy).atan2(f64::from(m.dx)))
            .collect();
        angles.sort_by(f64::total_cmp);
        angles.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        assert_eq!(angles.len(), 72);
        let gaps = angles.windows(2).map(|w| w[1] - w[0]);
        let wrap = angles[0] + std::f64::consts::TAU - angles[angles.len() - 1];
        let widest = gaps.fold(wrap, f64::max);
        // A straight line between two neighbouring directions costs 1 / cos(gap / 2) at worst.
        let worst = 1.0 / (widest / 2.0).cos() - 1.0;
        assert!(worst > 0.0048 && worst < 0.005, "{worst}");
    }

    #[test]
    fn bad_parameters_are_named() {
        let frames = vec![vec![]];
        let mut q = query(&frames, Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
        q.v_max = f64::NAN;
        assert_eq!(
            Search::default().shortest_trip(&q, Lattice::default()),
            Err(QueryError::Range("the top speed"))
        );
        let q = query(&[], Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
        assert_eq!(
            Search::default().shortest_trip(&q, Lattice::default()),
            Err(QueryError::Range("the frames (none)"))
        );
    }
}
