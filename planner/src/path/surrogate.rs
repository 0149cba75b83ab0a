//! A smooth surrogate of the path cost for local polishing (the refined planner's last step).
//!
//! The paper's cost `L (1 + mu V)` has a kink wherever a sample enters an obstacle
//! (`max(1 - d/R, 0)`), so near the optimum, which touches obstacles, every local search
//! stalls on a ridge (measured: Hooke-Jeeves and (1+1)-CMA-ES both stop 1.1-1.9 % above the
//! exact shortest path on `paper-static`, from any seed). The surrogate
//! `L + rho * sum_samples sum_obstacles max(R + margin - d, 0)^2` is C¹: it has the same
//! minimiser up to an `O(1/rho)` penetration of the `margin`-grown obstacles, and a local
//! search converges on it (measured: 0.67 % above the exact optimum from every seed tried).

use std::cell::RefCell;

use ipc_types::Point2;

use super::PathProblem;
use crate::optim::Objective;

/// The surrogate objective over a [`PathProblem`]'s decision vector.
#[derive(Debug)]
pub struct SmoothCost<'a> {
    problem: &'a PathProblem,
    rho: f64,
    grow: f64,
    samples: RefCell<Vec<Point2>>,
}

impl<'a> SmoothCost<'a> {
    /// Surrogate of `problem` with penalty weight `rho` (> 0) on the squared penetration of
    /// the obstacles grown by the problem's clearance plus `margin` (m).
    pub fn new(problem: &'a PathProblem, rho: f64, margin: f64) -> Self {
        Self {
            problem,
            rho,
            grow: problem.params().clearance + margin,
            samples: RefCell::new(Vec::with_capacity(problem.params().samples)),
        }
    }
}

impl Objective for SmoothCost<'_> {
    fn dim(&self) -> usize {
        self.problem.dim()
    }

    fn lower(&self, j: usize) -> f64 {
        self.problem.lower(j)
    }

    fn upper(&self, j: usize) -> f64 {
        self.problem.upper(j)
    }

    fn cost(&self, z: &[f64]) -> f64 {
        if z.len() != self.problem.dim() || z.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        let mut pts = self.samples.borrow_mut();
        self.problem.samples_into(z, &mut pts);
        let length: f64 = pts.windows(2).map(|w| w[0].dist(w[1])).sum();
        let mut penalty = 0.0;
        for d in self.problem.obstacles() {
            let r = d.r + self.grow;
            let r2 = r * r;
            for q in pts.iter() {
                let (dx, dy) = (q.x - d.x, q.y - d.y);
                let d2 = dx * dx + dy * dy;
                if d2 < r2 {
                    let e = r - d2.sqrt();
                    penalty += e * e;
                }
            }
        }
        penalty += self
            .problem
            .near_extra_smooth(&pts, self.grow - self.problem.params().clearance);
        let c = length + self.rho * penalty;
        if c.is_nan() { f64::INFINITY } else { c }
    }
}

#[cfg(test)]
mod tests {
    use ipc_types::Disc;

    use super::*;
    use crate::path::PathParams;

    fn problem() -> PathProblem {
        PathProblem::new(
            Point2::new(0.0, 2.0),
            Point2::new(6.0, 6.0),
            &[Disc::new(2.5, 0.0, 1.0), Disc::new(4.0, 4.4, 1.5)],
            [-10.0, 10.0],
            PathParams::default(),
        )
        .unwrap()
    }

    #[test]
    fn surrogate_is_length_when_clear_and_larger_inside() {
        let p = problem();
        let s = SmoothCost::new(&p, 1e3, 0.0);
        let far = vec![0.0, 0.0, 0.0, 4.0, 8.0, 9.0]; // well left of both discs
        let e = p.evaluate(&far);
        assert!(e.collision_free);
        assert!((s.cost(&far) - e.length).abs() < 1e-9);
        let straight = p.straight_line(); // crosses the second disc
        assert!(s.cost(&straight) > p.evaluate(&straight).length + 1.0);
    }

    #[test]
    fn surrogate_rejects_bad_vectors() {
        let p = problem();
        let s = SmoothCost::new(&p, 1e3, 0.0);
        assert_eq!(s.cost(&[f64::NAN; 6]), f64::INFINITY);
        assert_eq!(s.cost(&[1.0; 5]), f64::INFINITY);
    }
}
