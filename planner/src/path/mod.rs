//! The paper's path model (eq 29-32, SPEC §2-3), as in the Yarpiz code the paper follows.
//!
//! A decision vector `z = [x_1, .., x_n, y_1, .., y_n]` (n handling points, default 3, so
//! D = 2n = 6), every coordinate within the scenario's scalar bounds `[lb, ub]`, places the
//! handling points. The knots start, handle 1..n, goal sit at parameters `t_k = k / (n + 1)`;
//! `x(t)` and `y(t)` are two independent MATLAB `spline`s (not-a-knot; a parabola for one
//! handle), sampled at M = 100 points `t_i = i / (M - 1)`. From the samples:
//! length `L` of their polyline; violation `V = (1/n_o) sum_obstacles mean_samples
//! max(1 - |p - c| / R, 0)` with `R = r + clearance` (`V = 0` without obstacles); cost
//! `f = L (1 + mu V)`, mu = 1000; feasible ⇔ `V == 0`. Reports also get the exact clearance
//! of the sample polyline (collision-free ⇔ it is >= 0) and the travel duration (eq 32).
//!
//! The spline is linear in the knots and the parameters are fixed, so the samples are a fixed
//! basis times the knots ([`spline::basis`]), built once per problem. [`PathProblem::cost`]
//! (the [`Objective`]) runs the fast, allocation-free kernel of the `cost` module;
//! [`PathProblem::evaluate`] computes everything the plain way, and the tests hold the two
//! to 1e-12.

mod cost;
mod fit;
pub mod geometry;
mod params;
pub mod spline;
mod surrogate;
pub mod timed;

pub use fit::resample_by_arc_length;
pub use geometry::{min_clearance, polyline_length, segment_distance, travel_duration, wrap_angle};
pub use params::{MAX_HANDLES, MAX_SAMPLES, PathError, PathParams};
pub use surrogate::SmoothCost;
pub use timed::{Motion, arrival_times};

use crate::optim::Objective;
use cost::{Blocks, Field};
use ipc_types::{Disc, Point2};

/// Everything the reports need about one decision vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathEval {
    /// `f = L (1 + mu V)` (`INFINITY` for invalid input).
    pub cost: f64,
    /// Polyline length `L` of the samples (m).
    pub length: f64,
    /// Mean violation `V` over the obstacles.
    pub violation: f64,
    /// Travel duration `T` along the samples (s, eq 32).
    pub duration: f64,
    /// Smallest distance from the sample polyline to an inflated obstacle boundary (m),
    /// negative inside, `INFINITY` without obstacles.
    pub min_clearance: f64,
    /// `V == 0`.
    pub feasible: bool,
    /// `min_clearance >= 0`.
    pub collision_free: bool,
}

/// One path planning problem: endpoints, obstacles, bounds, parameters, and the
/// precomputed sampling basis.
#[derive(Debug, Clone, PartialEq)]
pub struct PathProblem {
    start: Point2,
    goal: Point2,
    obstacles: Vec<Disc>,
    inflated: Vec<Disc>,
    prepared: Field,
    bounds: [f64; 2],
    params: PathParams,
    /// Dense basis, row-major `samples x (handles + 2)`.
    basis: Vec<f64>,
    blocks: Blocks,
    /// The obstacles the time-aware cost checks (empty without a motion).
    near: Vec<timed::Near>,
}

impl PathProblem {
    /// A problem from validated inputs: finite start and goal, finite `lb < ub`, obstacles
    /// with finite centres and `r > 0`, valid `params`.
    pub fn new(
        start: Point2,
        goal: Point2,
        obstacles: &[Disc],
        bounds: [f64; 2],
        params: PathParams,
    ) -> Result<Self, PathError> {
        params.validate()?;
        for (name, point) in [("start", start), ("goal", goal)] {
            if !(point.x.is_finite() && point.y.is_finite()) {
                return Err(PathError::Point { name, point });
            }
        }
        let [lb, ub] = bounds;
        if !(lb.is_finite() && ub.is_finite() && lb < ub) {
            return Err(PathError::Bounds(lb, ub));
        }
        for (index, d) in obstacles.iter().enumerate() {
            if !(d.x.is_finite() && d.y.is_finite() && d.r.is_finite() && d.r > 0.0) {
                return Err(PathError::Obstacle { index, disc: *d });
            }
        }
        let basis = spline::basis(params.handles + 2, params.samples);
        let inflated: Vec<Disc> = obstacles
            .iter()
            .map(|d| d.inflated(params.clearance))
            .collect();
        let near = params
            .motion
            .map_or_else(Vec::new, |m| Self::near(&inflated, start, &m, params.v_max));
        Ok(Self {
            start,
            goal,
            obstacles: obstacles.to_vec(),
            inflated,
            prepared: Field::new(obstacles, params.clearance),
            bounds,
            params,
            blocks: Blocks::new(&basis, params.handles, start, goal),
            basis,
            near,
        })
    }

    /// Start point.
    pub fn start(&self) -> Point2 {
        self.start
    }

    /// Goal point.
    pub fn goal(&self) -> Point2 {
        self.goal
    }

    /// Obstacles as given (radii without the clearance).
    pub fn obstacles(&self) -> &[Disc] {
        &self.obstacles
    }

    /// Parameters.
    pub fn params(&self) -> &PathParams {
        &self.params
    }

    /// Decision dimension `2n`.
    pub fn dim(&self) -> usize {
        2 * self.params.handles
    }

    /// Scalar bounds `[lb, ub]` of every coordinate.
    pub fn bounds(&self) -> [f64; 2] {
        self.bounds
    }

    /// True when `z` has the right length and only finite entries.
    fn is_valid(&self, z: &[f64]) -> bool {
        z.len() == 2 * self.params.handles && z.iter().all(|v| v.is_finite())
    }

    /// `L (1 + mu V)`, NaN mapped to `INFINITY`.
    fn combine(&self, length: f64, violation: f64) -> f64 {
        let f = length * (1.0 + self.params.mu * violation);
        if f.is_nan() { f64::INFINITY } else { f }
    }

    /// The M curve samples of `z` into `out` (cleared first); `out` stays empty when `z` has
    /// the wrong length. Sample `i` is `sum_k W_ik knot_k`, knots in order.
    pub fn samples_into(&self, z: &[f64], out: &mut Vec<Point2>) {
        out.clear();
        let n = self.params.handles;
        if z.len() != 2 * n {
            return;
        }
        let knot = |k: usize| match k {
            0 => self.start,
            k if k == n + 1 => self.goal,
            k => Point2::new(z[k - 1], z[n + k - 1]),
        };
        for row in self.basis.chunks_exact(n + 2) {
            let (mut x, mut y) = (0.0, 0.0);
            for (k, w) in row.iter().enumerate() {
                let p = knot(k);
                x += w * p.x;
                y += w * p.y;
            }
            out.push(Point2::new(x, y));
        }
    }

    /// Everything about `z`, computed the plain way from [`Self::samples_into`]. Invalid `z`
    /// (wrong length, NaN, inf, or so huge that the curve overflows to non-finite samples)
    /// gives infinite cost, length and duration, and is neither feasible nor collision-free.
    pub fn evaluate(&self, z: &[f64]) -> PathEval {
        const INVALID: PathEval = PathEval {
            cost: f64::INFINITY,
            length: f64::INFINITY,
            violation: f64::INFINITY,
            duration: f64::INFINITY,
            min_clearance: f64::NEG_INFINITY,
            feasible: false,
            collision_free: false,
        };
        if !self.is_valid(z) {
            return INVALID;
        }
        let mut samples = Vec::with_capacity(self.params.samples);
        self.samples_into(z, &mut samples);
        if !samples.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
            return INVALID;
        }
        let length = polyline_length(&samples);
        let violation = if self.inflated.is_empty() {
            0.0
        } else {
            let per_obstacle = self.inflated.iter().map(|d| {
                let s: f64 = samples
                    .iter()
                    .map(|p| (1.0 - p.dist(d.centre()) / d.r).max(0.0))
                    .sum();
                s / samples.len() as f64
            });
            let extra = self.near_extra_samples(&samples) / samples.len() as f64;
            (per_obstacle.sum::<f64>() + extra) / self.inflated.len() as f64
        };
        let clearance = min_clearance(&samples, &self.inflated);
        PathEval {
            cost: self.combine(length, violation),
            length,
            violation,
            duration: travel_duration(&samples, self.params.v_max, self.params.w_max),
            min_clearance: clearance,
            feasible: violation == 0.0,
            collision_free: clearance >= 0.0,
        }
    }

    /// True when the sample polyline of `z` clears every inflated obstacle (what
    /// [`PathEval::collision_free`] says, without the rest of [`Self::evaluate`]).
    pub fn collision_free(&self, z: &[f64]) -> bool {
        if !self.is_valid(z) {
            return false;
        }
        let mut samples = Vec::with_capacity(self.params.samples);
        self.samples_into(z, &mut samples);
        samples.iter().all(|p| p.x.is_finite() && p.y.is_finite())
            && min_clearance(&samples, &self.inflated) >= 0.0
    }

    /// Handles evenly spaced on the segment start-goal (Yarpiz's first agent), clamped to
    /// the bounds.
    pub fn straight_line(&self) -> Vec<f64> {
        let n = self.params.handles;
        let at = |j: usize, a: f64, b: f64| a + (b - a) * (j as f64 / (n + 1) as f64);
        let xs = (1..=n).map(|j| at(j, self.start.x, self.goal.x));
        let ys = (1..=n).map(|j| at(j, self.start.y, self.goal.y));
        let [lb, ub] = self.bounds;
        xs.chain(ys).map(|v| v.clamp(lb, ub)).collect()
    }

    /// Handles whose spline samples best match (least squares) `route` resampled uniformly
    /// by arc length at the M sample parameters, clamped to the bounds. An empty or
    /// non-finite route, or a degenerate system, gives [`Self::straight_line`].
    pub fn fit(&self, route: &[Point2]) -> Vec<f64> {
        match resample_by_arc_length(route, self.params.samples) {
            Some(q) => self.fit_samples(&q),
            None => self.straight_line(),
        }
    }

    /// Handles whose spline samples best match (least squares) `targets`, target `i` for
    /// sample `i` (`targets.len()` must equal the sample count), clamped to the bounds.
    /// A wrong length or a degenerate system gives [`Self::straight_line`].
    pub fn fit_samples(&self, targets: &[Point2]) -> Vec<f64> {
        let n = self.params.handles;
        let fitted = (targets.len() == self.params.samples)
            .then(|| fit::least_squares_handles(&self.basis, n, self.start, self.goal, targets))
            .flatten();
        let [lb, ub] = self.bounds;
        match fitted {
            Some(h) if h.iter().all(|v| v.is_finite()) => {
                h.into_iter().map(|v| v.clamp(lb, ub)).collect()
            }
            _ => self.straight_line(),
        }
    }
}

impl Objective for PathProblem {
    fn dim(&self) -> usize {
        2 * self.params.handles
    }

    fn lower(&self, _j: usize) -> f64 {
        self.bounds[0]
    }

    fn upper(&self, _j: usize) -> f64 {
        self.bounds[1]
    }

    /// `f = L (1 + mu V)` by the allocation-free kernel; `INFINITY` for a wrong length, a
    /// non-finite entry, or overflow to NaN.
    fn cost(&self, z: &[f64]) -> f64 {
        if !self.is_valid(z) {
            return f64::INFINITY;
        }
        let (length, mut violation) = self.blocks.length_violation(z, &self.prepared);
        if !self.near.is_empty() {
            let m = self.params.samples as f64;
            violation += self.near_extra(z) / (m * self.prepared.len() as f64);
        }
        self.combine(length, violation)
    }
}

#[cfg(test)]
mod tests;
