//! Where a moving obstacle can be `t` seconds after its snapshot, and whether one can reach a
//! robot that stands still.
//!
//! The snapshot gives each obstacle a velocity estimate and the feed's speed bound `V` (no
//! obstacle moves faster). The predicted region of obstacle `(c, r, v)` at time `t` is the
//! disc of centre `c + v t` ([`Model::Velocity`]) or `c` ([`Model::Bound`]) and radius
//! `r + min(V t, cap)`. Under the bound model the region holds every place the obstacle can
//! reach, whatever it does, so it is the safe model for obstacles that change direction at
//! will (the feed's random walk does, every period); the velocity model trusts the estimate
//! to move the centre and keeps the growth as the allowance for everything else. A source
//! that sends no velocities (zero) with a bound gets the bound model either way. `cap`
//! keeps a long horizon from growing a region over the whole field.

use ipc_types::{Disc, MovingDisc, Point2};

/// How a region's centre moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// The centre stays at the snapshot's position; the region grows at the speed bound.
    #[default]
    Bound,
    /// The centre moves with the velocity estimate; the region grows at the speed bound.
    Velocity,
}

/// A prediction of the obstacles of one snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// How the centres move.
    pub model: Model,
    /// The snapshot's speed bound `V` (m/s).
    pub speed_bound: f64,
    /// The largest growth of a region (m).
    pub cap: f64,
}

/// Time step with which [`Prediction::first_reach`] scans its horizon (s).
const SCAN_STEP_S: f64 = 0.02;

impl Prediction {
    /// The region of `m` at `t` seconds after the snapshot (t < 0 counts as 0).
    pub fn region(&self, m: &MovingDisc, t: f64) -> Disc {
        let t = t.max(0.0);
        let c = match self.model {
            Model::Bound => m.disc.centre(),
            Model::Velocity => m.centre_at(t),
        };
        Disc::new(c.x, c.y, m.disc.r + (self.speed_bound * t).min(self.cap))
    }

    /// The earliest time in `[from, from + horizon]` at which the region of `m` comes
    /// within `clearance` of the fixed point `p` (`None`: not within the horizon).
    pub fn first_reach(
        &self,
        m: &MovingDisc,
        p: Point2,
        clearance: f64,
        from: f64,
        horizon: f64,
    ) -> Option<f64> {
        let gap = |t: f64| {
            let d = self.region(m, t);
            p.dist(d.centre()) - d.r - clearance
        };
        if self.model == Model::Bound {
            // The gap falls at V until the cap: solve it.
            let g0 = gap(from);
            if g0 <= 0.0 {
                return Some(from);
            }
            let grow_left = (self.cap - (self.speed_bound * from).min(self.cap)).max(0.0);
            if self.speed_bound <= 0.0 || g0 > grow_left {
                return None;
            }
            let t = from + g0 / self.speed_bound;
            return (t <= from + horizon).then_some(t);
        }
        let steps = (horizon / SCAN_STEP_S).ceil().max(1.0) as usize;
        (0..=steps)
            .map(|k| from + horizon * k as f64 / steps as f64)
            .find(|&t| gap(t) <= 0.0)
    }

    /// The smallest gap (m) between `p` and any region of `obstacles` over `[from, from +
    /// horizon]`, less `clearance` (negative: an obstacle reaches `p`); `+inf` without
    /// obstacles.
    pub fn worst_gap(
        &self,
        obstacles: &[MovingDisc],
        p: Point2,
        clearance: f64,
        from: f64,
        horizon: f64,
    ) -> f64 {
        let steps = match self.model {
            Model::Bound => 1,
            Model::Velocity => (horizon / SCAN_STEP_S).ceil().max(1.0) as usize,
        };
        let mut worst = f64::INFINITY;
        for m in obstacles {
            for k in 0..=steps {
                let d = self.region(m, from + horizon * k as f64 / steps as f64);
                worst = worst.min(p.dist(d.centre()) - d.r - clearance);
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bound(v: f64) -> Prediction {
        Prediction {
            model: Model::Bound,
            speed_bound: v,
            cap: 0.5,
        }
    }

    const TOL: f64 = 1e-12;

    #[test]
    fn a_bound_region_grows_at_the_bound_until_the_cap_around_the_snapshot() {
        let m = MovingDisc::new(Disc::new(1.0, 2.0, 0.5), 0.3, 0.0);
        let r = bound(0.5).region(&m, 0.4);
        assert_eq!(r.centre(), Point2::new(1.0, 2.0));
        assert!((r.r - 0.7).abs() < TOL);
        assert!((bound(0.5).region(&m, 10.0).r - 1.0).abs() < TOL, "capped");
        assert!((bound(0.5).region(&m, -1.0).r - 0.5).abs() < TOL);
    }

    #[test]
    fn a_velocity_region_moves_its_centre() {
        let p = Prediction {
            model: Model::Velocity,
            ..bound(0.5)
        };
        let m = MovingDisc::new(Disc::new(1.0, 2.0, 0.5), 0.3, -0.4);
        let r = p.region(&m, 0.5);
        assert!((r.x - 1.15).abs() < TOL && (r.y - 1.8).abs() < TOL);
        assert!((r.r - 0.75).abs() < TOL);
    }

    #[test]
    fn first_reach_of_a_stationary_point_by_hand() {
        // Edge 1.0 m from p, clearance 0.3: the region needs 0.7 m at 0.5 m/s = 1.4 s.
        let m = MovingDisc::still(Disc::new(2.0, 0.0, 1.0));
        let p = Point2::new(0.0, 0.0);
        let sut = Prediction {
            cap: 2.0,
            ..bound(0.5)
        };
        let t = sut.first_reach(&m, p, 0.3, 0.0, 2.0).unwrap();
        assert!((t - 1.4).abs() < 1e-12, "{t}");
        assert_eq!(sut.first_reach(&m, p, 0.3, 0.0, 1.0), None);
        // From 1 s on, the gap left is 0.2 m: 0.4 s more.
        assert!((sut.first_reach(&m, p, 0.3, 1.0, 1.0).unwrap() - 1.4).abs() < 1e-12);
        // The cap (0.5 m of growth) never covers 0.7 m.
        assert_eq!(bound(0.5).first_reach(&m, p, 0.3, 0.0, 10.0), None);
        // Already within the clearance.
        assert_eq!(
            sut.first_reach(&m, Point2::new(0.8, 0.0), 0.3, 0.0, 1.0),
            Some(0.0)
        );
        // A static field (bound 0) never reaches.
        assert_eq!(bound(0.0).first_reach(&m, p, 0.3, 0.0, 9.0), None);
    }

    #[test]
    fn worst_gap_is_the_closest_approach_over_the_horizon() {
        let obstacles = [
            MovingDisc::still(Disc::new(2.0, 0.0, 1.0)),
            MovingDisc::still(Disc::new(-5.0, 0.0, 1.0)),
        ];
        let g = bound(0.5).worst_gap(&obstacles, Point2::new(0.0, 0.0), 0.3, 0.0, 0.6);
        assert!((g - (1.0 - 0.3 - 0.3)).abs() < TOL, "{g}");
        assert_eq!(
            bound(0.5).worst_gap(&[], Point2::new(0.0, 0.0), 0.3, 0.0, 1.0),
            f64::INFINITY
        );
    }
}
