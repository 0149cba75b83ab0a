//! What to plan on the current snapshot: evade, stand off, the goal, or nothing (see the
//! [`super`] docs for the rules), and where the standoff point is.

use std::collections::VecDeque;

use ipc_types::{
    Disc, Point2, Pose2, ROBOT_EVADING, ROBOT_REACHED, ROBOT_SAFETY_STOP, ROBOT_STOPPED_NO_PATH,
    ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE, ROBOT_WAITING, RobotState,
};

use super::target::{Evasion, Scene, evasion, on_collision_course};
use super::{Intent, Replanner, SAME_GOAL, Skip};
use crate::plan::World;

/// Grid step of the reachability search for a standoff point (m).
const STANDOFF_GRID: f64 = 0.15;
/// Standoff points confirmed by the exact solver before giving up.
const STANDOFF_TRIES: usize = 8;
/// A robot slower than this (m/s) stands still, whatever its turn rate: turning in place
/// does not move its disc out of an obstacle's way.
const STILL: f64 = 0.02;
/// The last standoff point is kept while it is at most this much farther from the goal
/// than the best one (m), so the robot does not chase every step of the obstacle.
const STANDOFF_HYSTERESIS: f64 = 0.2;

/// True when the robot does not move along a path: stopped for any reason, waiting, at its
/// goal, or simply still, turning in place included. A route that flips from cycle to cycle
/// can keep a robot turning in place for seconds; counted as moving, it never evaded there
/// (dyn-fast trials 1155 and 1440, docs/large-sample/README.md).
pub fn standing(s: &RobotState) -> bool {
    let stopped = ROBOT_REACHED
        | ROBOT_WAITING
        | ROBOT_SAFETY_STOP
        | ROBOT_STOPPED_STALE
        | ROBOT_STOPPED_UNSAFE
        | ROBOT_STOPPED_NO_PATH;
    s.status & stopped != 0 || s.v_mps.abs() < STILL
}

impl Replanner {
    /// What to plan now, or why nothing.
    pub(super) fn decide(&mut self) -> Result<Intent, Skip> {
        if self.snapshot.is_none() {
            return Err(Skip::NoSnapshot);
        }
        if self.outage {
            return Err(Skip::Outage);
        }
        // An evasion goes on while the robot follows it and the threat lasts: planned back to
        // its goal at the first snapshot on which it moves, a robot beside its goal would
        // step aside and back in turn and never get out of a directed obstacle's way.
        if self
            .state
            .as_ref()
            .is_some_and(|s| standing(s) || self.evading(s) || self.closing(s))
            && let Some(to) = self.evasion_target()
        {
            self.last_evasion = Some(to);
            return Ok(Intent::Evade { to });
        }
        self.last_evasion = None;
        if self.reached() {
            return Err(Skip::Reached);
        }
        let pose = self.pose();
        let clearance = self.planner.config().path.clearance;
        let goal = self.goal.point;
        let start = pose.position();
        // The snapshot's discs and the tracks of directed obstacles: a goal on such a track
        // is as covered as one under an obstacle.
        let mut discs = self.real_discs();
        discs.extend(self.ghosts(&[start]));
        let inside = |p: Point2| discs.iter().any(|d| d.inflated(clearance).contains(p));
        let walled = if inside(start) {
            // The exact solver needs a free start: ask the grid instead.
            let bounds = self.planner.config().bounds;
            reachable_by_nearness(start, goal, &discs, [clearance, clearance], bounds)
                .first()
                .is_none_or(|q| q.dist(goal) > 2.0 * STANDOFF_GRID)
        } else {
            self.exact(start, goal, &discs).is_none()
        };
        let reason = if inside(goal) {
            ipc_types::PATH_REASON_GOAL_COVERED
        } else if walled {
            ipc_types::PATH_REASON_GOAL_WALLED_IN
        } else if let Some(here) = self.hold_beside_track(start, goal) {
            self.last_standoff = Some(here);
            return Ok(Intent::Standoff {
                to: here,
                reason: ipc_types::PATH_REASON_GOAL_COVERED,
            });
        } else {
            self.last_standoff = None;
            return Ok(Intent::Goal);
        };
        match self.standoff_point(start, goal, &discs) {
            Some(to) => {
                self.last_standoff = Some(to);
                Ok(Intent::Standoff { to, reason })
            }
            // No standoff point: waiting where the robot is beats driving at a covered goal,
            // while the spot is safe.
            None if self.safe_where(start, &discs) => {
                self.last_standoff = Some(start);
                Ok(Intent::Standoff { to: start, reason })
            }
            None => Ok(Intent::Goal),
        }
    }

    /// Where to evade to, when an obstacle's region reaches the robot where it stands within
    /// the evasion horizon and a nearby point is safer; counts the snapshots on which none is
    /// ([`Replanner::trapped`]).
    pub(super) fn evasion_target(&mut self) -> Option<Point2> {
        let snap = self.snapshot.as_ref()?;
        if self.cfg.evade_horizon_s <= 0.0 {
            return None;
        }
        let pred = self.prediction()?;
        let pose = self.pose();
        let clearance = self.planner.config().path.clearance;
        let bounds = self.planner.config().bounds;
        let horizon = self.cfg.evade_horizon_s;
        let directed = self.directed.flags();
        let scene = Scene {
            pred: &pred,
            obstacles: &snap.obstacles,
            clearance,
            bounds,
            directed: &directed,
            lookahead: self.cfg.lookahead_s,
        };
        let keep = self.last_evasion;
        match evasion(
            &scene,
            pose,
            self.goal.point,
            self.cfg.agility,
            horizon,
            keep,
        ) {
            Some(Evasion { to, .. }) => Some(to),
            None => {
                let gap = pred.worst_gap(&snap.obstacles, pose.position(), clearance, 0.0, horizon);
                let seq = Some(snap.header.seq);
                if gap < 0.0 && self.trapped_on != seq {
                    self.trapped += 1;
                    self.trapped_on = seq;
                }
                None
            }
        }
    }

    /// Where the robot stands, when the goal lies on a directed obstacle's track within the
    /// look-ahead and the robot beside it is clear of the track and of every predicted region
    /// over the evasion horizon: it waits there until the obstacle has gone by. (The ghosts
    /// near the robot are left out of what is planned around — the planner needs a free
    /// start — so a robot that has just stepped aside would otherwise be planned straight
    /// back onto the track in front of the obstacle.)
    fn hold_beside_track(&self, start: Point2, goal: Point2) -> Option<Point2> {
        let clearance = self.planner.config().path.clearance;
        let track = self.ghosts(&[]);
        if !track.iter().any(|g| g.inflated(clearance).contains(goal)) {
            return None;
        }
        self.safe_where(start, &track).then_some(start)
    }

    /// True when `p` is outside every disc of `discs` grown by the clearance and no
    /// obstacle's predicted region reaches it within the evasion horizon: a robot can wait
    /// there.
    fn safe_where(&self, p: Point2, discs: &[Disc]) -> bool {
        let (Some(snap), Some(pred)) = (self.snapshot.as_ref(), self.prediction()) else {
            return false;
        };
        let clearance = self.planner.config().path.clearance;
        let horizon = self.cfg.evade_horizon_s;
        discs.iter().all(|d| !d.inflated(clearance).contains(p))
            && pred.worst_gap(&snap.obstacles, p, clearance, 0.0, horizon) >= 0.0
    }

    /// True when the robot moves on a collision course with an obstacle of the snapshot
    /// within [`super::ReplanConfig::closing_s`] (never when that is 0).
    fn closing(&self, s: &RobotState) -> bool {
        let Some(snap) = self.snapshot.as_ref() else {
            return false;
        };
        self.cfg.closing_s > 0.0
            && on_collision_course(
                &snap.obstacles,
                Pose2::from(s.odom),
                s.v_mps,
                self.planner.config().path.clearance,
                self.cfg.closing_s,
                self.cfg.agility.v,
            )
    }

    /// True when the robot reports following an evasive path for the current goal.
    fn evading(&self, s: &RobotState) -> bool {
        s.has(ROBOT_EVADING) && s.goal_seq == self.goal.seq
    }

    /// True when the robot reports the current goal reached.
    fn reached(&self) -> bool {
        self.state.is_some_and(|s| {
            s.has(ROBOT_REACHED)
                && s.goal_seq == self.goal.seq
                && s.goal()
                    .is_some_and(|g| g.dist(self.goal.point) <= SAME_GOAL)
        })
    }

    /// The exact shortest path's length from `a` to `b` among `discs` (inflated by the
    /// planner's clearance).
    fn exact(&mut self, a: Point2, b: Point2, discs: &[Disc]) -> Option<f64> {
        let world = World {
            start: a,
            goal: b,
            obstacles: discs,
        };
        self.planner.exact_length(&world)
    }

    /// The free point nearest `goal` that the robot at `start` can reach: free means more
    /// than the clearance, plus what the speed bound covers within the evasion horizon (so a
    /// robot waiting there does not evade at once), plus the standoff margin from every
    /// obstacle; reachable is found on a grid, then confirmed by the exact solver. The last standoff point is kept while
    /// it is still free and nearly as near.
    fn standoff_point(&mut self, start: Point2, goal: Point2, discs: &[Disc]) -> Option<Point2> {
        // Beyond the reach that would make a robot standing there evade, plus the margin.
        let reach = self.prediction().map_or(0.0, |p| {
            (p.speed_bound * self.cfg.evade_horizon_s).min(p.cap)
        });
        let clearance = self.planner.config().path.clearance;
        let free = clearance + reach + self.cfg.standoff_margin;
        let bounds = self.planner.config().bounds;
        let mut candidates = reachable_by_nearness(start, goal, discs, [clearance, free], bounds);
        // Of the points nearly as near the goal as the nearest, the one nearest the robot.
        if let Some(best) = candidates.first().map(|b| b.dist(goal)) {
            let near = candidates.partition_point(|q| q.dist(goal) <= best + STANDOFF_HYSTERESIS);
            candidates[..near].sort_by(|a, b| a.dist(start).total_cmp(&b.dist(start)));
        }
        if let (Some(last), Some(best)) = (self.last_standoff, candidates.first())
            && discs.iter().all(|d| last.dist(d.centre()) >= d.r + free)
            && last.dist(goal) <= best.dist(goal) + STANDOFF_HYSTERESIS
        {
            candidates.insert(0, last);
        }
        candidates
            .into_iter()
            .take(STANDOFF_TRIES)
            .find(|&q| self.exact(start, q, discs).is_some())
    }
}

/// Grid points (step [`STANDOFF_GRID`]) within `bounds`, more than `free` from every disc,
/// connected to `start` through points more than `pass` from every disc (`[pass, free]`, m:
/// a standoff point keeps more room than the robot needs on its way there), nearest `goal`
/// first.
pub fn reachable_by_nearness(
    start: Point2,
    goal: Point2,
    discs: &[Disc],
    [pass, free]: [f64; 2],
    bounds: [f64; 2],
) -> Vec<Point2> {
    let [lb, ub] = bounds;
    let n = (((ub - lb) / STANDOFF_GRID).floor() as usize + 1).min(4096);
    let at = |i: usize| lb + i as f64 * STANDOFF_GRID;
    // Squared distances: this runs over every cell of the field (no hypot in the loop).
    let farther = |i: usize, j: usize, by: f64| {
        let (x, y) = (at(i), at(j));
        discs.iter().all(|d| {
            let (dx, dy, r) = (x - d.x, y - d.y, d.r + by);
            dx * dx + dy * dy > r * r
        })
    };
    let is_free = |i: usize, j: usize| farther(i, j, free);
    let passable = |i: usize, j: usize| farther(i, j, pass.min(free));
    let cell = |v: f64| (((v - lb) / STANDOFF_GRID).round().max(0.0) as usize).min(n - 1);
    // Each cell is tested once: `seen` cells are queued (passable, or the start's own cell);
    // a queued cell is kept when it is free as well.
    let mut seen = vec![false; n * n];
    let mut queue = VecDeque::new();
    let first = (cell(start.x), cell(start.y));
    seen[first.1 * n + first.0] = true;
    queue.push_back((first.0, first.1));
    let mut out: Vec<(f64, Point2)> = Vec::new();
    let d2 = |p: Point2| (p.x - goal.x) * (p.x - goal.x) + (p.y - goal.y) * (p.y - goal.y);
    let same = pass >= free;
    while let Some((i, j)) = queue.pop_front() {
        // A passable cell is free when both distances are one (the start's cell is tested).
        let queued_free = same && (i, j) != first;
        if queued_free || is_free(i, j) {
            let p = Point2::new(at(i), at(j));
            out.push((d2(p), p));
        }
        for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            let (a, b) = (i as i64 + di, j as i64 + dj);
            if a < 0 || b < 0 || a >= n as i64 || b >= n as i64 {
                continue;
            }
            let (a, b) = (a as usize, b as usize);
            if !seen[b * n + a] {
                seen[b * n + a] = true;
                if passable(a, b) {
                    queue.push_back((a, b));
                }
            }
        }
    }
    // Nearest the goal first; ties keep the search order (a stable sort on the key).
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|(_, p)| p).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_reachable_point_of_a_covered_goal_is_outside_its_disc() {
        let discs = [Disc::new(5.0, 5.0, 1.0)];
        let c = reachable_by_nearness(
            Point2::new(0.0, 0.0),
            Point2::new(5.0, 5.0),
            &discs,
            [0.5, 0.5],
            [-10.0, 10.0],
        );
        let d = c[0].dist(Point2::new(5.0, 5.0));
        assert!((1.5..1.5 + 0.15).contains(&d), "{d}");
    }

    #[test]
    fn a_start_with_less_room_than_a_standoff_still_reaches_the_free_points() {
        // The start 0.4 m from the disc's edge: passable (0.3), not free (0.7); its
        // neighbours are no freer, yet the search goes on through them.
        let discs = [Disc::new(0.0, 0.0, 1.0)];
        let start = Point2::new(1.4, 0.0);
        let goal = Point2::new(-1.5, 0.0);
        let c = reachable_by_nearness(start, goal, &discs, [0.3, 0.7], [-10.0, 10.0]);
        assert!(!c.is_empty());
        assert!(c.iter().all(|p| p.dist(discs[0].centre()) > 1.7));
        // The old rule (one distance for both) finds nothing from there.
        assert!(reachable_by_nearness(start, goal, &discs, [0.7, 0.7], [-10.0, 10.0]).is_empty());
    }

    #[test]
    fn a_walled_in_goal_is_approached_from_outside_the_wall() {
        // A ring of overlapping discs (radius 2.5 around (5, 5)) walls the goal in.
        let ring: Vec<Disc> = (0..16)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 16.0;
                Disc::new(5.0 + 2.5 * a.cos(), 5.0 + 2.5 * a.sin(), 0.8)
            })
            .collect();
        let goal = Point2::new(5.0, 5.0);
        let c = reachable_by_nearness(
            Point2::new(-5.0, -5.0),
            goal,
            &ring,
            [0.3, 0.3],
            [-10.0, 10.0],
        );
        // Outside the ring (in a notch between two discs at worst), and free.
        let d = c[0].dist(goal);
        assert!(d > 2.5 && d < 2.5 + 0.8 + 0.3 + 0.3, "{d}");
        assert!(ring.iter().all(|r| c[0].dist(r.centre()) > r.r + 0.3));
    }
}
