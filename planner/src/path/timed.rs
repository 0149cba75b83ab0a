//! The time-aware part of the cost in a moving world.
//!
//! With a [`Motion`] in the [`PathParams`](super::PathParams), each sample of the path gets
//! an arrival time from the travel model the follower actually drives ([`arrival_times`]):
//! the robot starts `latency` after the snapshot, first turns in place by whatever its
//! heading is off the first segment beyond the follower's 60°, then drives at `v_max`.
//! Within the `horizon` a sample is checked against each obstacle's predicted region at its
//! arrival time — the obstacle grown by what the snapshot's speed bound allows since the
//! snapshot, `min(V (latency + t), cap)` — instead of the obstacle inflated by the clearance
//! alone; beyond the horizon (the robot will have replanned by then) against the inflated
//! snapshot. The violation of those samples is the larger one, the extra counted
//! [`Motion::weight`] times; `V` and the cost follow.
//!
//! The weight is 1 by default (a sample in a region counts as in a collision). The lean
//! profile counts it 0.3: the region is where an obstacle *may* be, and at full weight
//! (`mu` = 1000) a path barely inside a region (mean violation 0.001, in a traced cycle)
//! costs twice its length, so the planner drives the long way round a wandering obstacle or turns between two
//! routes (docs/dynamic-tuning/README.md). The hard limit stays the inflated snapshot, which
//! every published OK path clears.
//!
//! Only obstacles that a region can bring near the start within the horizon take part
//! ([`PathProblem::near`], found once per problem), so the extra cost of an evaluation is a
//! few samples against a few discs; it allocates nothing.

use serde::{Deserialize, Serialize};

use ipc_types::{Disc, Point2};

use super::PathProblem;
use super::geometry::wrap_angle;

/// Bearing error above which the follower turns in place before driving (rad): 60°.
pub const TURN_IN_PLACE: f64 = std::f64::consts::FRAC_PI_3;

/// How obstacles move and when the robot starts: the time-aware cost's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// No obstacle moves faster than this (m/s), >= 0 (the snapshot's speed bound).
    pub speed_bound: f64,
    /// Samples arriving within this time (s) of the robot's start are checked against the
    /// predicted regions, > 0.
    pub horizon_s: f64,
    /// Time from the snapshot to the robot's start on the path (s), >= 0: the planning time.
    pub latency_s: f64,
    /// The largest growth of a region (m), >= 0.
    pub cap: f64,
    /// The robot's heading at the start (rad).
    pub heading: f64,
    /// How many times the extra violation of the predicted regions counts, in (0, 1].
    pub weight: f64,
}

impl Motion {
    /// True when every field is finite and in its range.
    pub fn is_valid(&self) -> bool {
        let finite = [
            self.speed_bound,
            self.horizon_s,
            self.latency_s,
            self.cap,
            self.heading,
            self.weight,
        ]
        .iter()
        .all(|v| v.is_finite());
        finite
            && self.speed_bound >= 0.0
            && self.horizon_s > 0.0
            && self.latency_s >= 0.0
            && self.cap >= 0.0
            && self.weight > 0.0
            && self.weight <= 1.0
    }

    /// The growth of a region at arrival time `t` (s after the robot's start).
    pub fn growth(&self, t: f64) -> f64 {
        (self.speed_bound * (self.latency_s + t)).min(self.cap)
    }
}

/// Arrival time (s after the robot's start) at each of `samples`: the turn in place the
/// first segment needs from `heading` (beyond [`TURN_IN_PLACE`], at `w_max`), then the
/// polyline at `v_max`.
pub fn arrival_times(samples: &[Point2], heading: f64, v_max: f64, w_max: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples.len());
    let mut t = match samples {
        [a, b, ..] => turn_time(*a, *b, heading, w_max),
        _ => 0.0,
    };
    let mut prev = samples.first().copied();
    for &p in samples {
        if let Some(q) = prev {
            t += q.dist(p) / v_max;
        }
        out.push(t);
        prev = Some(p);
    }
    out
}

/// The turn in place before the segment `a -> b` from `heading`.
fn turn_time(a: Point2, b: Point2, heading: f64, w_max: f64) -> f64 {
    if a.dist(b) <= 0.0 {
        return 0.0;
    }
    let off = wrap_angle((b.y - a.y).atan2(b.x - a.x) - heading).abs();
    (off - TURN_IN_PLACE).max(0.0) / w_max
}

/// An obstacle a predicted region can bring into the horizon: centre and inflated radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Near {
    x: f64,
    y: f64,
    r: f64,
}

impl PathProblem {
    /// The obstacles of `inflated` (radii with the clearance) whose region at the horizon
    /// reaches within `v_max · horizon` of `start`.
    pub(super) fn near(inflated: &[Disc], start: Point2, motion: &Motion, v_max: f64) -> Vec<Near> {
        let reach = v_max * motion.horizon_s + motion.growth(motion.horizon_s);
        inflated
            .iter()
            .filter(|d| start.dist(d.centre()) <= d.r + reach)
            .map(|d| Near {
                x: d.x,
                y: d.y,
                r: d.r,
            })
            .collect()
    }

    /// Sum over the near obstacles and the samples within the horizon of the extra
    /// violation the predicted regions add, computed on the fly from the basis, sample by
    /// sample (no allocation); 0 without a motion.
    pub(super) fn near_extra(&self, z: &[f64]) -> f64 {
        let Some(motion) = self.params.motion else {
            return 0.0;
        };
        if self.near.is_empty() {
            return 0.0;
        }
        let n = self.params.handles;
        let p = &self.params;
        let sample = |row: &[f64]| {
            let (mut x, mut y) = (0.0, 0.0);
            for (k, w) in row.iter().enumerate() {
                let (kx, ky) = match k {
                    0 => (self.start.x, self.start.y),
                    k if k == n + 1 => (self.goal.x, self.goal.y),
                    k => (z[k - 1], z[n + k - 1]),
                };
                x += w * kx;
                y += w * ky;
            }
            Point2::new(x, y)
        };
        // The same walk as `extra_over`: sample 0 at the turn's end, then along the polyline.
        let mut rows = self.basis.chunks_exact(n + 2);
        let (Some(r0), Some(r1)) = (rows.next(), rows.next()) else {
            return 0.0;
        };
        let (mut prev, mut q) = (sample(r0), sample(r1));
        let mut t = turn_time(prev, q, motion.heading, p.w_max);
        if t > motion.horizon_s {
            return 0.0;
        }
        let mut extra = self.extra_at(prev, t, &motion);
        loop {
            t += prev.dist(q) / p.v_max;
            if t > motion.horizon_s {
                break;
            }
            extra += self.extra_at(q, t, &motion);
            prev = q;
            match rows.next() {
                Some(row) => q = sample(row),
                None => break,
            }
        }
        motion.weight * extra
    }

    /// The extra violation of one sample at `q`, reached at `t`.
    fn extra_at(&self, q: Point2, t: f64, motion: &Motion) -> f64 {
        let grow = motion.growth(t);
        let mut extra = 0.0;
        for o in &self.near {
            let d = (q.x - o.x).hypot(q.y - o.y);
            let r = o.r + grow;
            if d < r {
                extra += (1.0 - d / r).max(0.0) - (1.0 - d / o.r).max(0.0);
            }
        }
        extra
    }

    /// [`PathProblem::near_extra`] from the samples (the plain evaluation's way).
    pub(super) fn near_extra_samples(&self, samples: &[Point2]) -> f64 {
        match self.params.motion {
            Some(m) if !self.near.is_empty() => self.extra_over(samples, &m, |d, r0, r| {
                (1.0 - d / r).max(0.0) - (1.0 - d / r0).max(0.0)
            }),
            _ => 0.0,
        }
    }

    /// The squared-penetration analogue for the smooth surrogate, obstacles grown by `more`
    /// on top of the clearance: `sum (R(t) - d)+^2 - (R - d)+^2`.
    pub(crate) fn near_extra_smooth(&self, samples: &[Point2], more: f64) -> f64 {
        let sq = |e: f64| if e > 0.0 { e * e } else { 0.0 };
        match self.params.motion {
            Some(m) if !self.near.is_empty() => {
                self.extra_over(samples, &m, |d, r0, r| sq(r + more - d) - sq(r0 + more - d))
            }
            _ => 0.0,
        }
    }

    /// `sum over near obstacles and samples within the horizon of term(d, r0, r(t))`.
    fn extra_over(
        &self,
        samples: &[Point2],
        motion: &Motion,
        term: impl Fn(f64, f64, f64) -> f64,
    ) -> f64 {
        let p = &self.params;
        let mut t = match samples {
            [a, b, ..] => turn_time(*a, *b, motion.heading, p.w_max),
            _ => 0.0,
        };
        let mut extra = 0.0;
        for (i, q) in samples.iter().enumerate() {
            if i > 0 {
                t += samples[i - 1].dist(*q) / p.v_max;
            }
            if t > motion.horizon_s {
                break;
            }
            let grow = motion.growth(t);
            for o in &self.near {
                let d = (q.x - o.x).hypot(q.y - o.y);
                let r = o.r + grow;
                if d < r {
                    extra += term(d, o.r, r);
                }
            }
        }
        motion.weight * extra
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrival_times_drive_the_polyline_after_the_turn_in_place() {
        let line: Vec<Point2> = (0..5).map(|i| Point2::new(0.5 * i as f64, 0.0)).collect();
        let t = arrival_times(&line, 0.0, 0.5, 3.0);
        assert_eq!(t, [0.0, 1.0, 2.0, 3.0, 4.0]);
        // Heading straight back: 180° off, 120° of it turned in place at 3 rad/s.
        let t = arrival_times(&line, std::f64::consts::PI, 0.5, 3.0);
        let turn = (std::f64::consts::PI - TURN_IN_PLACE) / 3.0;
        assert!((t[0] - turn).abs() < 1e-12 && (t[4] - 4.0 - turn).abs() < 1e-12);
        // Within 60° no turn in place.
        assert_eq!(arrival_times(&line, 0.9, 0.5, 3.0)[0], 0.0);
    }

    use crate::optim::Objective;
    use crate::path::PathParams;
    use rand::{Rng, SeedableRng};

    const MOTION: Motion = Motion {
        speed_bound: 0.5,
        horizon_s: 0.6,
        latency_s: 0.05,
        cap: 0.5,
        heading: 0.0,
        weight: 1.0,
    };

    fn problem(motion: Option<Motion>, start: Point2) -> PathProblem {
        let params = PathParams {
            clearance: 0.3,
            motion,
            ..PathParams::default()
        };
        let obstacles = [Disc::new(1.0, 0.0, 1.2), Disc::new(-2.0, 2.0, 1.5)];
        PathProblem::new(
            start,
            Point2::new(3.0, 1.5),
            &obstacles,
            [-10.0, 10.0],
            params,
        )
        .unwrap()
    }

    #[test]
    fn the_kernel_and_the_plain_evaluation_agree_in_a_moving_world() {
        let sut = problem(Some(MOTION), Point2::new(-0.85, 0.0));
        assert!(!sut.near.is_empty());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let z: Vec<f64> = (0..6).map(|_| rng.random_range(-4.0..4.0)).collect();
            let (fast, plain) = (sut.cost(&z), sut.evaluate(&z).cost);
            assert!(
                (fast - plain).abs() <= 1e-9 * plain.max(1.0),
                "{fast} vs {plain}"
            );
        }
    }

    #[test]
    fn heading_towards_a_moving_obstacle_costs_more_than_in_a_still_world() {
        let start = Point2::new(-0.85, 0.0);
        let (timed, still) = (problem(Some(MOTION), start), problem(None, start));
        // Straight at the obstacle's edge, 0.35 m ahead: within the horizon its region grows.
        let at_it = vec![-0.5, -0.3, -0.1, 0.4, 0.8, 1.2];
        let t = timed.evaluate(&at_it);
        let s = still.evaluate(&at_it);
        assert!(t.violation > s.violation && t.cost > s.cost, "{t:?} {s:?}");
        assert_eq!(
            t.min_clearance, s.min_clearance,
            "clearance is the snapshot's"
        );
        // Far from every obstacle the two worlds cost the same, bit for bit.
        let far = Point2::new(-8.0, -8.0);
        let (timed, still) = (problem(Some(MOTION), far), problem(None, far));
        let z = timed.straight_line();
        assert!(timed.near.is_empty());
        assert_eq!(timed.cost(&z).to_bits(), still.cost(&z).to_bits());
    }

    #[test]
    fn growth_is_capped_and_counts_the_latency() {
        let m = Motion {
            speed_bound: 0.5,
            horizon_s: 1.0,
            latency_s: 0.1,
            cap: 0.3,
            heading: 0.0,
            weight: 0.3,
        };
        assert!((m.growth(0.2) - 0.15).abs() < 1e-12);
        assert_eq!(m.growth(5.0), 0.3);
        assert!(m.is_valid());
        assert!(
            !Motion {
                horizon_s: 0.0,
                ..m
            }
            .is_valid()
        );
        assert!(
            !Motion {
                speed_bound: f64::NAN,
                ..m
            }
            .is_valid()
        );
        for weight in [0.0, 1.5, f64::NAN] {
            assert!(!Motion { weight, ..m }.is_valid(), "{weight}");
        }
    }

    #[test]
    fn the_weight_scales_the_extra_violation_only() {
        let start = Point2::new(-0.85, 0.0);
        let light = Motion {
            weight: 0.3,
            ..MOTION
        };
        let (full, part, still) = (
            problem(Some(MOTION), start),
            problem(Some(light), start),
            problem(None, start),
        );
        let at_it = vec![-0.5, -0.3, -0.1, 0.4, 0.8, 1.2];
        let (f, p, s) = (
            full.evaluate(&at_it),
            part.evaluate(&at_it),
            still.evaluate(&at_it),
        );
        let extra = f.violation - s.violation;
        assert!(extra > 0.0, "{f:?} {s:?}");
        assert!(
            (p.violation - s.violation - 0.3 * extra).abs() <= 1e-12,
            "{p:?} {f:?} {s:?}"
        );
        assert!(
            (part.cost(&at_it) - p.cost).abs() <= 1e-9 * p.cost,
            "kernel agrees"
        );
    }
}
