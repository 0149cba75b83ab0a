//! Obstacles that keep their heading: which ones, and where they are going.
//!
//! The feed's random walk turns every period, so one snapshot's velocity estimate says
//! little about where an obstacle will be in a few seconds, and the prediction bounds it
//! by the speed bound alone (the safe model). A person or a vehicle walks straight: when an
//! obstacle's velocity estimate has agreed in direction and speed over the last
//! [`STREAK`] + 1 snapshots it is *directed*, and its track ahead over the look-ahead is
//! worth planning around: [`Directed::ghosts`] lays discs of its radius along that track,
//! which the replanner treats as obstacles when it decides where to go and plans (not when
//! it judges a path against the snapshot), and the evasion of a standing robot looks at
//! when a directed obstacle would run it over. Obstacles are matched by index (the feed
//! keeps the order); a change of count forgets the history.

use ipc_types::{Disc, MovingDisc, Point2};

/// Consecutive agreeing snapshots after which an obstacle is directed.
pub const STREAK: u8 = 3;
/// Slower than this (m/s) an obstacle is not going anywhere.
const MIN_SPEED: f64 = 0.05;
/// Two estimates agree when their directions are within about 20° ...
const COS_AGREE: f64 = 0.94;
/// ... and their speeds within this ratio.
const SPEED_RATIO: f64 = 1.4;
/// At most this many ghost discs per directed obstacle.
const MAX_GHOSTS: usize = 8;

/// The directed-ness of each obstacle of the last snapshot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Directed {
    prev: Vec<(f64, f64)>,
    streak: Vec<u8>,
}

impl Directed {
    /// Takes the next snapshot's obstacles.
    pub fn observe(&mut self, obstacles: &[MovingDisc]) {
        if obstacles.len() != self.prev.len() {
            self.streak.clear();
            self.streak.resize(obstacles.len(), 0);
        } else {
            for (k, m) in obstacles.iter().enumerate() {
                let (px, py) = self.prev[k];
                let (s, ps) = (m.vx.hypot(m.vy), px.hypot(py));
                let agree = s >= MIN_SPEED
                    && ps >= MIN_SPEED
                    && (m.vx * px + m.vy * py) >= COS_AGREE * s * ps
                    && s.max(ps) <= SPEED_RATIO * s.min(ps);
                self.streak[k] = if agree {
                    self.streak[k].saturating_add(1)
                } else {
                    0
                };
            }
        }
        self.prev.clear();
        self.prev.extend(obstacles.iter().map(|m| (m.vx, m.vy)));
    }

    /// True when obstacle `k` of the last snapshot is directed.
    pub fn is_directed(&self, k: usize) -> bool {
        self.streak.get(k).is_some_and(|&s| s >= STREAK)
    }

    /// Per obstacle of the last snapshot: directed or not.
    pub fn flags(&self) -> Vec<bool> {
        (0..self.streak.len())
            .map(|k| self.is_directed(k))
            .collect()
    }

    /// Discs of each directed obstacle's radius along its track over `lookahead` seconds
    /// (spaced at most a radius apart, the obstacle itself excluded), leaving out any that
    /// comes within `clearance` of one of `keep_clear` (the robot's start: a ghost over the
    /// robot is an evasion's business, not the planner's).
    pub fn ghosts(
        &self,
        obstacles: &[MovingDisc],
        lookahead: f64,
        clearance: f64,
        keep_clear: &[Point2],
    ) -> Vec<Disc> {
        let mut out = Vec::new();
        if lookahead <= 0.0 {
            return out;
        }
        for (k, m) in obstacles.iter().enumerate() {
            if !self.is_directed(k) {
                continue;
            }
            let travel = m.speed() * lookahead;
            let n = ((travel / m.disc.r).ceil() as usize).clamp(1, MAX_GHOSTS);
            for i in 1..=n {
                let c = m.centre_at(lookahead * i as f64 / n as f64);
                let ghost = Disc::new(c.x, c.y, m.disc.r);
                if keep_clear.iter().all(|p| p.dist(c) >= ghost.r + clearance) {
                    out.push(ghost);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walker(x: f64, vx: f64, vy: f64) -> MovingDisc {
        MovingDisc::new(Disc::new(x, 0.0, 0.5), vx, vy)
    }

    #[test]
    fn a_steady_walker_becomes_directed_and_a_turn_resets_it() {
        let mut sut = Directed::default();
        for i in 0..=STREAK {
            assert!(!sut.is_directed(0), "after {i} snapshots");
            sut.observe(&[walker(i as f64, 0.4, 0.0)]);
        }
        assert!(sut.is_directed(0));
        sut.observe(&[walker(5.0, 0.0, 0.4)]);
        assert!(!sut.is_directed(0), "a 90 degree turn");
        // A change of count forgets everything.
        sut.observe(&[walker(5.0, 0.0, 0.4), walker(1.0, 0.0, 0.4)]);
        assert_eq!(sut.flags(), [false, false]);
    }

    #[test]
    fn a_random_walk_is_not_directed() {
        // Directions 0, 90, 180, 270 degrees in turn, and a still obstacle.
        let mut sut = Directed::default();
        for i in 0..20 {
            let a = std::f64::consts::FRAC_PI_2 * i as f64;
            sut.observe(&[
                walker(0.0, 0.3 * a.cos(), 0.3 * a.sin()),
                walker(3.0, 0.0, 0.0),
            ]);
            assert_eq!(sut.flags(), [false, false]);
        }
    }

    #[test]
    fn ghosts_lie_along_the_track_and_keep_off_the_robot() {
        let mut sut = Directed::default();
        let m = walker(0.0, 0.5, 0.0);
        for _ in 0..=STREAK {
            sut.observe(&[m]);
        }
        // 2 m of track over 4 s, radius 0.5: 4 ghosts at 0.5, 1.0, 1.5, 2.0 m.
        let g = sut.ghosts(&[m], 4.0, 0.3, &[]);
        let xs: Vec<f64> = g.iter().map(|d| d.x).collect();
        assert_eq!(xs, [0.5, 1.0, 1.5, 2.0]);
        assert!(g.iter().all(|d| d.y == 0.0 && d.r == 0.5));
        // A robot at (1.9, 0): the ghosts within 0.5 + 0.3 of it are left out.
        let g = sut.ghosts(&[m], 4.0, 0.3, &[Point2::new(1.9, 0.0)]);
        let xs: Vec<f64> = g.iter().map(|d| d.x).collect();
        assert_eq!(xs, [0.5, 1.0]);
        assert!(sut.ghosts(&[m], 0.0, 0.3, &[]).is_empty());
    }
}
