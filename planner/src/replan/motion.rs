//! The obstacle motion margin: each obstacle is grown by `periods` times the largest step it
//! made between consecutive snapshots over the last [`WINDOW`] snapshots, so a path planned on
//! one snapshot still clears an obstacle that moves before the next path replaces it (the
//! path is followed for about one period plus the planning latency). Obstacles are matched
//! by their index in the snapshot (the feed keeps the order); a change of count forgets the
//! history. A static field gets no margin, and no obstacle is grown over the robot or the
//! goal (the margin stops short of them, so the exact solver still sees both outside).
//!
//! Optionally ([`MotionMargin::new`]'s `gap_left`, the lean profile's 0.5) the margin is
//! room to prefer, not a wall: two obstacles whose clearance-inflated discs leave a gap
//! between them keep at least that share of the gap open, their margins shrunk in
//! proportion. Grown in full (the default), every gap narrower than the two margins closes,
//! and the planner drives the long way round a wandering obstacle while the gap it closed
//! is open to the robot; left open, the robot passes with less room
//! (docs/dynamic-tuning/README.md).
//! Pure: no clock; allocates only when the count grows.

use ipc_types::{Disc, Point2};

/// Snapshots over which the largest step is remembered.
pub const WINDOW: usize = 10;
/// The margin of one obstacle never exceeds this (m): a jump (a restarted feed, the
/// "anywhere in the disc" motion) is not a speed to extrapolate.
pub const MAX_MARGIN: f64 = 0.5;

/// What a grown disc leaves between itself (inflated) and the start or the goal (m).
const ROOM_LEFT: f64 = 1e-3;

/// Recent steps of every obstacle and the grown discs of the last snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionMargin {
    periods: f64,
    gap_left: f64,
    prev: Vec<Disc>,
    /// `steps[k * WINDOW + w]`: obstacle k's step into ring slot w.
    steps: Vec<f64>,
    next: usize,
    grown: Vec<Disc>,
}

impl MotionMargin {
    /// Margins of `periods` (>= 0, finite) times the largest recent step; 0 disables them.
    /// `gap_left` in [0, 1]: the share of a gap between two clearance-inflated discs their
    /// margins leave open (0: margins fill gaps; out of range or NaN counts as 0).
    pub fn new(periods: f64, gap_left: f64) -> Self {
        let clean = |v: f64, hi: f64| if v.is_finite() { v.clamp(0.0, hi) } else { 0.0 };
        Self {
            periods: clean(periods, f64::INFINITY),
            gap_left: clean(gap_left, 1.0),
            prev: Vec::new(),
            steps: Vec::new(),
            next: 0,
            grown: Vec::new(),
        }
    }

    /// Takes the next snapshot's discs (validated: finite, positive radii).
    pub fn observe(&mut self, discs: &[Disc]) {
        if discs.len() == self.prev.len() {
            for (k, (d, p)) in discs.iter().zip(&self.prev).enumerate() {
                // A growing radius moves the boundary like a step of its centre.
                let step = d.centre().dist(p.centre()) + (d.r - p.r).max(0.0);
                self.steps[k * WINDOW + self.next] = step;
            }
            self.next = (self.next + 1) % WINDOW;
        } else {
            self.steps.clear();
            self.steps.resize(discs.len() * WINDOW, 0.0);
            self.next = 0;
        }
        self.prev.clear();
        self.prev.extend_from_slice(discs);
    }

    /// The margin of obstacle `k` of the last snapshot (m; 0 for an unknown index).
    pub fn margin(&self, k: usize) -> f64 {
        let recent = self.steps.get(k * WINDOW..(k + 1) * WINDOW).unwrap_or(&[]);
        let largest = recent.iter().copied().fold(0.0, f64::max);
        (self.periods * largest).min(MAX_MARGIN)
    }

    /// The last snapshot's discs, each grown by its margin, but never so far that `start`
    /// or `goal` comes within `clearance` of it (a disc that already holds one is not grown).
    pub fn grown(&mut self, start: Point2, goal: Point2, clearance: f64) -> &[Disc] {
        self.grown.clear();
        for (k, d) in self.prev.iter().enumerate() {
            let room = |p: Point2| p.dist(d.centre()) - d.r - clearance - ROOM_LEFT;
            let margin = self.margin(k).min(room(start)).min(room(goal)).max(0.0);
            self.grown.push(Disc::new(d.x, d.y, d.r + margin));
        }
        if self.gap_left > 0.0 {
            self.keep_gaps_open(clearance);
        }
        &self.grown
    }

    /// Shrinks the margins of every pair of grown discs that would fill more than
    /// `1 - gap_left` of the gap their clearance-inflated discs leave (never grows one).
    fn keep_gaps_open(&mut self, clearance: f64) {
        let n = self.grown.len();
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.prev[i], self.prev[j]);
                let gap = a.centre().dist(b.centre()) - a.r - b.r - 2.0 * clearance;
                let (mi, mj) = (self.grown[i].r - a.r, self.grown[j].r - b.r);
                let allowed = (1.0 - self.gap_left) * gap;
                if gap > 0.0 && mi + mj > allowed {
                    let s = allowed / (mi + mj);
                    self.grown[i].r = a.r + mi * s;
                    self.grown[j].r = b.r + mj * s;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(dx: f64) -> Vec<Disc> {
        vec![Disc::new(dx, 0.0, 1.0), Disc::new(5.0, 5.0, 0.5)]
    }

    const FAR: Point2 = Point2::new(-20.0, -20.0);

    fn grown(sut: &mut MotionMargin) -> Vec<Disc> {
        sut.grown(FAR, FAR, 0.0).to_vec()
    }

    #[test]
    fn a_static_field_gets_no_margin() {
        let mut sut = MotionMargin::new(1.5, 0.0);
        for _ in 0..3 {
            sut.observe(&field(0.0));
        }
        assert_eq!(grown(&mut sut), field(0.0));
    }

    #[test]
    fn a_moving_obstacle_is_grown_by_its_largest_recent_step_only() {
        let mut sut = MotionMargin::new(1.5, 0.0);
        sut.observe(&field(0.0));
        sut.observe(&field(0.1));
        sut.observe(&field(0.12));
        let g = grown(&mut sut);
        assert!((g[0].r - (1.0 + 1.5 * 0.1)).abs() < 1e-12, "{g:?}");
        assert_eq!(g[0].centre(), field(0.12)[0].centre());
        assert_eq!(g[1], field(0.0)[1]);
        // The step leaves the window after WINDOW more snapshots.
        for _ in 0..WINDOW {
            sut.observe(&field(0.12));
        }
        assert_eq!(grown(&mut sut)[0].r, 1.0);
    }

    #[test]
    fn no_disc_is_grown_over_the_start_or_the_goal() {
        let mut sut = MotionMargin::new(1.5, 0.0);
        sut.observe(&field(0.0));
        sut.observe(&field(0.2));
        // Start 1.35 m from the first centre: with clearance 0.3 only 0.05 m of room.
        let start = Point2::new(1.55, 0.0);
        let g = sut.grown(start, FAR, 0.3).to_vec();
        assert!((g[0].r - (1.0 + 0.05 - ROOM_LEFT)).abs() < 1e-12, "{g:?}");
        // A goal already inside the inflated disc: not grown at all.
        let g = sut.grown(FAR, Point2::new(1.3, 0.0), 0.3).to_vec();
        assert_eq!(g[0].r, 1.0);
    }

    #[test]
    fn margins_leave_half_of_a_gap_open() {
        // Two unit discs 3 m apart, both stepping 0.1 m: at clearance 0.3 the gap between
        // them is 0.4 m; margins of 0.15 m each would leave 0.1 m, so they shrink to 0.1 m
        // and leave 0.2 m. A far third disc keeps its whole margin.
        let at = |dx: f64| {
            vec![
                Disc::new(dx, 0.0, 1.0),
                Disc::new(3.0 + dx, 0.0, 1.0),
                Disc::new(dx, 9.0, 1.0),
            ]
        };
        let mut sut = MotionMargin::new(1.5, 0.5);
        sut.observe(&at(0.0));
        sut.observe(&at(0.1));
        let g = sut.grown(FAR, FAR, 0.3).to_vec();
        assert!(
            (g[0].r - 1.1).abs() < 1e-12 && (g[1].r - 1.1).abs() < 1e-12,
            "{g:?}"
        );
        assert!((g[2].r - 1.15).abs() < 1e-12, "{g:?}");
        let left = g[0].centre().dist(g[1].centre()) - g[0].r - g[1].r - 0.6;
        assert!((left - 0.5 * 0.4).abs() < 1e-12, "{left}");
        // Discs whose inflated discs overlap already keep their margins.
        let touching = |dx: f64| vec![Disc::new(dx, 0.0, 1.0), Disc::new(2.2 + dx, 0.0, 1.0)];
        let mut sut = MotionMargin::new(1.5, 0.5);
        sut.observe(&touching(0.0));
        sut.observe(&touching(0.1));
        let g = sut.grown(FAR, FAR, 0.3).to_vec();
        assert!(
            (g[0].r - 1.15).abs() < 1e-12 && (g[1].r - 1.15).abs() < 1e-12,
            "{g:?}"
        );
    }

    #[test]
    fn jumps_are_capped_and_a_new_count_forgets_the_history() {
        let mut sut = MotionMargin::new(1.5, 0.0);
        sut.observe(&field(0.0));
        sut.observe(&field(3.0));
        assert_eq!(sut.margin(0), MAX_MARGIN);
        sut.observe(&field(3.0)[..1]);
        assert_eq!(sut.margin(0), 0.0);
        assert_eq!(sut.margin(7), 0.0);
    }

    #[test]
    fn zero_periods_disable_it() {
        let mut sut = MotionMargin::new(0.0, 0.0);
        sut.observe(&field(0.0));
        sut.observe(&field(0.3));
        assert_eq!(grown(&mut sut), field(0.3));
    }
}
