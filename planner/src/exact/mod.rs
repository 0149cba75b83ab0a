//! Exact shortest path for a point among discs (SPEC §8): the lower bound every planned
//! path is measured against (`gap = L / L_exact - 1`).
//!
//! The shortest collision-free path is a chain of tangent segments and boundary arcs. The
//! [`ExactSolver`] searches the tangent visibility graph (nodes: start, goal, the tangent
//! points from start and goal to every disc and the four common tangents of every disc
//! pair; edges: free tangent segments and free boundary arcs) with Dijkstra/A* on a binary
//! heap, building the graph lazily around the search (`solver.rs`). Overlapping discs are
//! exact too: arcs that cross a circle–circle intersection are dropped, and those corners
//! are concave, so the optimum never uses them. [`ExactSolver::alternatives`] adds locally
//! shortest routes in other homotopy classes (method in `alternatives.rs`).
//!
//! Inflate the discs by the robot radius and clearance before calling, for a round robot.

mod alternatives;
mod geom;
mod path;
mod solver;

use ipc_types::{Disc, Point2};

pub use alternatives::SOLVES_PER_ROUTE;
pub use geom::TOUCH_EPS;
pub use path::{Piece, ShortestPath};
pub use solver::ExactSolver;

/// Why an exact solve could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExactError {
    /// The start lies strictly inside disc `index`.
    #[error("start lies inside disc {index}")]
    StartInside {
        /// Index of the disc.
        index: usize,
    },
    /// The goal lies strictly inside disc `index`.
    #[error("goal lies inside disc {index}")]
    GoalInside {
        /// Index of the disc.
        index: usize,
    },
    /// A coordinate of the start or the goal is not finite.
    #[error("{what} has a non-finite coordinate")]
    NonFinite {
        /// `"start"` or `"goal"`.
        what: &'static str,
    },
    /// A coordinate or the radius of disc `index` is not finite.
    #[error("disc {index} has a non-finite coordinate or radius")]
    NonFiniteDisc {
        /// Index of the disc.
        index: usize,
    },
    /// Disc `index` has a radius `r <= 0`.
    #[error("disc {index} has non-positive radius {r}")]
    NonPositiveRadius {
        /// Index of the disc.
        index: usize,
        /// The radius given.
        r: f64,
    },
}

impl ExactSolver {
    /// The shortest collision-free path from `start` to `goal` among `discs` (touching a disc
    /// is allowed). `Ok(None)` when none exists, e.g. the goal walled in by overlapping discs.
    pub fn solve(
        &mut self,
        start: Point2,
        goal: Point2,
        discs: &[Disc],
    ) -> Result<Option<ShortestPath>, ExactError> {
        validate(start, goal, discs)?;
        self.walls.clear();
        Ok(self.run(start, goal, discs))
    }
}

/// One-shot [`ExactSolver::solve`] with a fresh solver.
pub fn shortest_path(
    start: Point2,
    goal: Point2,
    discs: &[Disc],
) -> Result<Option<ShortestPath>, ExactError> {
    ExactSolver::new().solve(start, goal, discs)
}

/// Checks that every number is finite, every radius positive, start and goal outside.
fn validate(start: Point2, goal: Point2, discs: &[Disc]) -> Result<(), ExactError> {
    for (what, p) in [("start", start), ("goal", goal)] {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(ExactError::NonFinite { what });
        }
    }
    for (index, d) in discs.iter().enumerate() {
        if !(d.x.is_finite() && d.y.is_finite() && d.r.is_finite()) {
            return Err(ExactError::NonFiniteDisc { index });
        }
        if d.r <= 0.0 {
            return Err(ExactError::NonPositiveRadius { index, r: d.r });
        }
    }
    if let Some(index) = discs.iter().position(|d| d.contains(start)) {
        return Err(ExactError::StartInside { index });
    }
    if let Some(index) = discs.iter().position(|d| d.contains(goal)) {
        return Err(ExactError::GoalInside { index });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_disc_closed_form() {
        let path = shortest_path(
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 0.0),
            &[Disc::new(5.0, 0.0, 1.0)],
        )
        .unwrap()
        .unwrap();
        assert!(
            (path.length - 10.200674812713373).abs() < 1e-9,
            "{}",
            path.length
        );
        assert_eq!(path.pieces.len(), 3);
    }

    #[test]
    fn bad_input_is_an_error() {
        let s = Point2::new(0.0, 0.0);
        let g = Point2::new(10.0, 0.0);
        let d = Disc::new(5.0, 0.0, 1.0);
        assert_eq!(
            shortest_path(Point2::new(f64::NAN, 0.0), g, &[d]),
            Err(ExactError::NonFinite { what: "start" })
        );
        assert_eq!(
            shortest_path(s, Point2::new(0.0, f64::INFINITY), &[d]),
            Err(ExactError::NonFinite { what: "goal" })
        );
        let bad = [d, Disc::new(1.0, f64::NAN, 1.0)];
        assert_eq!(
            shortest_path(s, g, &bad),
            Err(ExactError::NonFiniteDisc { index: 1 })
        );
        let bad = [d, Disc::new(1.0, 1.0, 0.0)];
        assert_eq!(
            shortest_path(s, g, &bad),
            Err(ExactError::NonPositiveRadius { index: 1, r: 0.0 })
        );
        assert_eq!(
            shortest_path(Point2::new(5.5, 0.0), g, &[d]),
            Err(ExactError::StartInside { index: 0 })
        );
        assert_eq!(
            shortest_path(s, Point2::new(4.5, 0.2), &[d]),
            Err(ExactError::GoalInside { index: 0 })
        );
    }
}
