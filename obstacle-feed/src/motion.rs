//! Seeded obstacle motion (paper §III, SPEC §6) and reproducible extra obstacles.
//!
//! Every period each obstacle takes a random step and is then pulled back to within
//! `radius` of its home: the step direction is uniform in `[0, 2 pi)` and its length
//! uniform in `[0, max_step]` (uniform in length, not in the area of the step disc, so
//! short and long steps are equally likely); the pull-back is the projection onto the
//! home disc (the nearest point of it). Draws are made obstacle by obstacle, angle then
//! length, from one `ChaCha8Rng` seeded once, so a field replays exactly from its seed.
//! Radii never change. With `max_step = 0` or without dynamics nothing moves and no
//! random number is drawn. Pure: the caller decides when a period has passed.
//! [`Dynamics`] is the scenario's own `[dynamics]` table ([`ipc_types::Dynamics`]).

use std::f64::consts::TAU;

pub use ipc_types::Dynamics;
use ipc_types::{Disc, Header, MAX_OBSTACLES, MovingDisc, ObstacleSnapshot, Point2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Extra obstacles keep at least this gap (m) from the start and the goal.
pub const START_GOAL_MARGIN: f64 = 0.5;

/// Placement attempts per extra obstacle before [`extra_obstacles`] gives up.
const ATTEMPTS_PER_OBSTACLE: usize = 1000;

/// Why an [`ObstacleField`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// `period_s` must be finite and > 0.
    #[error("period_s must be finite and > 0, got {0}")]
    PeriodS(f64),
    /// `radius` must be finite and >= 0.
    #[error("radius must be finite and >= 0, got {0}")]
    Radius(f64),
    /// `max_step` must be finite and >= 0.
    #[error("max_step must be finite and >= 0, got {0}")]
    MaxStep(f64),
    /// A home disc must have a finite centre and a finite radius > 0.
    #[error("home obstacle {index} is invalid: {disc:?}")]
    Home {
        /// Its index in `homes`.
        index: usize,
        /// The disc.
        disc: Disc,
    },
}

/// Why [`extra_obstacles`] could not place its obstacles.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ExtraObstaclesError {
    /// `bounds = [lb, ub]` must be finite with `lb < ub`.
    #[error("bounds must be finite with lb < ub, got {0:?}")]
    Bounds([f64; 2]),
    /// `r_range = [lo, hi]` must be finite with `0 < lo <= hi` and `2 hi < ub - lb`.
    #[error("r_range must be finite with 0 < lo <= hi and 2 hi < ub - lb, got {0:?}")]
    Radii([f64; 2]),
    /// Start and goal must be finite.
    #[error("start and goal must be finite")]
    Endpoint,
    /// No free place was found (too many or too large obstacles for the area).
    #[error("placed only {placed} of {wanted} extra obstacles")]
    Crowded {
        /// Obstacles placed before giving up.
        placed: usize,
        /// Obstacles asked for.
        wanted: usize,
    },
}

/// A random step of length at most `max_step` from `p` (angle, then length).
pub fn random_step(p: Point2, max_step: f64, rng: &mut ChaCha8Rng) -> Point2 {
    let angle = rng.random_range(0.0..TAU);
    let length = rng.random_range(0.0..=max_step);
    Point2::new(p.x + length * angle.cos(), p.y + length * angle.sin())
}

/// `p` projected onto the disc of `radius` around `home` (unchanged when inside it).
pub fn pull_back(p: Point2, home: Point2, radius: f64) -> Point2 {
    let d = p.dist(home);
    if d <= radius {
        return p;
    }
    let s = radius / d;
    Point2::new(home.x + (p.x - home.x) * s, home.y + (p.y - home.y) * s)
}

/// Obstacles wandering around their homes, reproducible from a seed.
#[derive(Debug, Clone)]
pub struct ObstacleField {
    homes: Vec<Disc>,
    current: Vec<Disc>,
    /// Each obstacle with its last step over the period as its velocity estimate.
    moving: Vec<MovingDisc>,
    dynamics: Option<Dynamics>,
    rng: ChaCha8Rng,
    steps: u64,
}

impl ObstacleField {
    /// A field starting at `homes`, moving by `dynamics` (`None`: static) with draws from
    /// `ChaCha8Rng::seed_from_u64(seed)`.
    pub fn new(
        homes: &[Disc],
        dynamics: impl Into<Option<Dynamics>>,
        seed: u64,
    ) -> Result<Self, MotionError> {
        let dynamics = dynamics.into();
        if let Some(d) = dynamics {
            if !(d.period_s.is_finite() && d.period_s > 0.0) {
                return Err(MotionError::PeriodS(d.period_s));
            }
            if !(d.radius.is_finite() && d.radius >= 0.0) {
                return Err(MotionError::Radius(d.radius));
            }
            if !(d.max_step.is_finite() && d.max_step >= 0.0) {
                return Err(MotionError::MaxStep(d.max_step));
            }
        }
        for (index, disc) in homes.iter().enumerate() {
            if !(disc.x.is_finite() && disc.y.is_finite() && disc.r.is_finite() && disc.r > 0.0) {
                return Err(MotionError::Home { index, disc: *disc });
            }
        }
        Ok(Self {
            homes: homes.to_vec(),
            current: homes.to_vec(),
            moving: homes.iter().copied().map(MovingDisc::still).collect(),
            dynamics,
            rng: ChaCha8Rng::seed_from_u64(seed),
            steps: 0,
        })
    }

    /// Advances one period: every obstacle steps, then is pulled back to its home disc.
    pub fn step(&mut self) {
        self.steps += 1;
        let Some(d) = self.dynamics else { return };
        if d.max_step == 0.0 {
            return;
        }
        for ((now, home), m) in self
            .current
            .iter_mut()
            .zip(&self.homes)
            .zip(&mut self.moving)
        {
            let moved = random_step(now.centre(), d.max_step, &mut self.rng);
            let p = pull_back(moved, home.centre(), d.radius);
            *m = MovingDisc::new(
                Disc::new(p.x, p.y, now.r),
                (p.x - now.x) / d.period_s,
                (p.y - now.y) / d.period_s,
            );
            (now.x, now.y) = (p.x, p.y);
        }
    }

    /// The obstacles now, each with its last step over the period as its velocity estimate.
    pub fn moving(&self) -> &[MovingDisc] {
        &self.moving
    }

    /// No obstacle of the field moves faster than this (m/s): one step is at most
    /// `max_step` and, pulled back into the home disc, at most its diameter, per period. 0
    /// for a static field.
    pub fn speed_bound(&self) -> f64 {
        self.dynamics
            .map_or(0.0, |d| d.max_step.min(2.0 * d.radius) / d.period_s)
    }

    /// The obstacles now.
    pub fn current(&self) -> &[Disc] {
        &self.current
    }

    /// The home positions.
    pub fn homes(&self) -> &[Disc] {
        &self.homes
    }

    /// The dynamics, if any.
    pub fn dynamics(&self) -> Option<Dynamics> {
        self.dynamics
    }

    /// The snapshot of the field now, under `header`: each obstacle with its velocity
    /// estimate; a moving field is flagged dynamic with its period and speed bound. At most
    /// [`MAX_OBSTACLES`] obstacles (the scenario and the feed's flags keep the field within
    /// it).
    pub fn snapshot(&self, header: Header) -> ObstacleSnapshot {
        let mut msg = ObstacleSnapshot {
            header,
            ..ObstacleSnapshot::default()
        };
        let moving = &self.moving[..self.moving.len().min(MAX_OBSTACLES)];
        if msg.set_moving(moving).is_err() {
            msg.count = 0;
        }
        match self.dynamics() {
            Some(d) => msg.with_motion(d.period_s, self.speed_bound()),
            None => msg,
        }
    }

    /// Periods stepped so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// `k` extra obstacles placed reproducibly from `seed`: radius uniform in `r_range`, then
/// centre uniform in the square `bounds` shrunk by the radius (so each disc lies inside),
/// rejected when it comes within [`START_GOAL_MARGIN`] of `start` or `goal` or overlaps an
/// `existing` or an already placed disc. Gives up after 1000 rejections per obstacle.
pub fn extra_obstacles(
    bounds: [f64; 2],
    start: Point2,
    goal: Point2,
    existing: &[Disc],
    k: usize,
    r_range: [f64; 2],
    seed: u64,
) -> Result<Vec<Disc>, ExtraObstaclesError> {
    let [lb, ub] = bounds;
    if !(lb.is_finite() && ub.is_finite() && lb < ub) {
        return Err(ExtraObstaclesError::Bounds(bounds));
    }
    let [lo, hi] = r_range;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && 2.0 * hi < ub - lb) {
        return Err(ExtraObstaclesError::Radii(r_range));
    }
    if !(start.x.is_finite() && start.y.is_finite() && goal.x.is_finite() && goal.y.is_finite()) {
        return Err(ExtraObstaclesError::Endpoint);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut placed: Vec<Disc> = Vec::with_capacity(k);
    let mut attempts = 0;
    while placed.len() < k {
        if attempts == ATTEMPTS_PER_OBSTACLE * k {
            return Err(ExtraObstaclesError::Crowded {
                placed: placed.len(),
                wanted: k,
            });
        }
        attempts += 1;
        let r = rng.random_range(lo..=hi);
        let x = rng.random_range(lb + r..=ub - r);
        let y = rng.random_range(lb + r..=ub - r);
        let c = Disc::new(x, y, r);
        let clear_of = |p: Point2| p.dist(c.centre()) - r >= START_GOAL_MARGIN;
        let apart = |d: &Disc| d.centre().dist(c.centre()) >= d.r + r;
        if clear_of(start) && clear_of(goal) && existing.iter().chain(&placed).all(apart) {
            placed.push(c);
        }
    }
    Ok(placed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pull_back_projects_onto_the_home_disc() {
        let home = Point2::new(1.0, 1.0);
        assert_eq!(
            pull_back(Point2::new(1.5, 1.0), home, 2.0),
            Point2::new(1.5, 1.0)
        );
        let p = pull_back(Point2::new(4.0, 5.0), home, 2.0); // 3-4-5 triangle
        assert!(
            (p.x - 2.2).abs() < 1e-15 && (p.y - 2.6).abs() < 1e-15,
            "{p:?}"
        );
        assert_eq!(pull_back(Point2::new(9.0, -3.0), home, 0.0), home);
    }

    #[test]
    fn random_step_is_bounded_and_covers_all_directions() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let o = Point2::new(0.0, 0.0);
        let mut quadrants = [0; 4];
        for _ in 0..1000 {
            let p = random_step(o, 0.1, &mut rng);
            assert!(p.dist(o) <= 0.1 + 1e-15);
            quadrants[usize::from(p.x < 0.0) + 2 * usize::from(p.y < 0.0)] += 1;
        }
        assert!(quadrants.iter().all(|&q| q > 200), "{quadrants:?}");
    }

    #[test]
    fn field_rejects_bad_input() {
        let homes = [Disc::new(0.0, 0.0, 1.0)];
        let d = Dynamics {
            period_s: 0.2,
            radius: 2.0,
            max_step: 0.1,
        };
        let bad = |d: Dynamics| ObstacleField::new(&homes, d, 0).err();
        assert_eq!(
            bad(Dynamics { period_s: 0.0, ..d }),
            Some(MotionError::PeriodS(0.0))
        );
        assert_eq!(
            bad(Dynamics { radius: -1.0, ..d }),
            Some(MotionError::Radius(-1.0))
        );
        assert!(matches!(
            bad(Dynamics {
                max_step: f64::NAN,
                ..d
            }),
            Some(MotionError::MaxStep(_))
        ));
        let r = ObstacleField::new(&[Disc::new(0.0, 0.0, 0.0)], None, 0);
        assert!(matches!(r, Err(MotionError::Home { index: 0, .. })));
    }
}
