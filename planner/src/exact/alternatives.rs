//! Locally shortest routes in different homotopy classes.
//!
//! Method (a best-first search over "walls", in the spirit of Lawler/Yen): the first route
//! is the shortest path. Popping a route `P` found under a set of walls, for every disc `i`
//! without a wall yet (nearest to `P` first, at most `k + 1` of them) we solve again with one
//! more wall: the half-line that leaves disc `i` radially through the point of `P` nearest
//! to it (the middle of the contact when `P` touches it). `P` crosses that wall, so the new
//! route passes disc `i` on the other side. A wall adds no convex corner to the free space,
//! so each new route only bends on disc boundaries: it is a locally shortest,
//! collision-free route of the real scene. Routes pop in non-decreasing length (more walls,
//! never shorter), and a route is kept only when its winding angle about some disc centre
//! differs by more than pi from that of every route kept before (a different class); a
//! route of a class already kept is still expanded, since its walls differ.
//! The number of solves is capped at [`SOLVES_PER_ROUTE`] times `k`.

use std::f64::consts::PI;

use ipc_types::{Disc, Point2};

use super::geom::{Wall, angle_of, norm_angle};
use super::path::{Piece, ShortestPath};
use super::{ExactError, ExactSolver, validate};

/// Most graph solves per requested route.
pub const SOLVES_PER_ROUTE: usize = 4;

/// A route found under a set of walls, waiting to be kept and expanded.
struct Candidate {
    path: ShortestPath,
    walls: Vec<Wall>,
    touched: Vec<(usize, f64)>,
}

impl ExactSolver {
    /// Up to `k` locally shortest collision-free routes from `start` to `goal` in different
    /// homotopy classes, sorted by length, the first being the shortest path (see the
    /// module documentation for the method). Empty when no path exists.
    pub fn alternatives(
        &mut self,
        start: Point2,
        goal: Point2,
        discs: &[Disc],
        k: usize,
    ) -> Result<Vec<ShortestPath>, ExactError> {
        validate(start, goal, discs)?;
        let mut kept: Vec<ShortestPath> = Vec::new();
        let mut windings: Vec<Vec<f64>> = Vec::new();
        if k == 0 {
            return Ok(kept);
        }
        let mut open: Vec<Candidate> = Vec::new();
        let mut solves = 1;
        if let Some(c) = self.solve_walls(start, goal, discs, Vec::new()) {
            open.push(c);
        }
        while kept.len() < k && !open.is_empty() {
            let best = (0..open.len())
                .min_by(|&a, &b| open[a].path.length.total_cmp(&open[b].path.length))
                .unwrap_or(0);
            let cand = open.swap_remove(best);
            let w = winding(&cand.path, discs);
            let new_class = windings
                .iter()
                .all(|o| o.iter().zip(&w).any(|(x, y)| (x - y).abs() > PI));
            // A repeated class is not kept, but its walls differ, so it is still expanded.
            if kept.len() + usize::from(new_class) < k {
                let sides = sides(&cand, discs);
                for &(_, disc, angle) in sides.iter().take(k + 1) {
                    if solves >= SOLVES_PER_ROUTE * k {
                        break;
                    }
                    let mut walls = cand.walls.clone();
                    walls.push(radial_wall(&discs[disc], disc, angle));
                    solves += 1;
                    if let Some(c) = self.solve_walls(start, goal, discs, walls) {
                        open.push(c);
                    }
                }
            }
            if new_class {
                kept.push(cand.path);
                windings.push(w);
            }
        }
        self.walls.clear();
        kept.sort_by(|a, b| a.length.total_cmp(&b.length));
        Ok(kept)
    }

    fn solve_walls(
        &mut self,
        start: Point2,
        goal: Point2,
        discs: &[Disc],
        walls: Vec<Wall>,
    ) -> Option<Candidate> {
        self.walls = walls;
        let path = self.run(start, goal, discs)?;
        let walls = std::mem::take(&mut self.walls);
        Some(Candidate {
            path,
            walls,
            touched: self.touched.clone(),
        })
    }
}

/// For every disc without a wall whose nearest route point is not an end: the distance
/// from the route to the disc, the disc, and the polar angle of that nearest point; nearest
/// first.
fn sides(cand: &Candidate, discs: &[Disc]) -> Vec<(f64, usize, f64)> {
    let pieces = &cand.path.pieces;
    let (Some(first), Some(last)) = (pieces.first(), pieces.last()) else {
        return Vec::new();
    };
    let (s, g) = (first.start(), last.end());
    let mut out = Vec::new();
    for (i, d) in discs.iter().enumerate() {
        if cand.walls.iter().any(|w| w.disc == i) {
            continue;
        }
        if let Some(&(_, angle)) = cand.touched.iter().find(|t| t.0 == i) {
            out.push((0.0, i, angle));
            continue;
        }
        let c = d.centre();
        let q = pieces
            .iter()
            .map(|piece| nearest_on(piece, c))
            .min_by(|a, b| a.dist(c).total_cmp(&b.dist(c)))
            .unwrap_or(s);
        if q.dist(s) > 1e-9 && q.dist(g) > 1e-9 {
            out.push((q.dist(c) - d.r, i, angle_of(c, q)));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The point of `piece` nearest to `c` (`c` off the piece's own circle).
fn nearest_on(piece: &Piece, c: Point2) -> Point2 {
    match *piece {
        Piece::Segment { a, b } => {
            let (ux, uy) = (b.x - a.x, b.y - a.y);
            let l2 = ux * ux + uy * uy;
            let t = if l2 > 0.0 {
                (((c.x - a.x) * ux + (c.y - a.y) * uy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Point2::new(a.x + t * ux, a.y + t * uy)
        }
        Piece::Arc {
            centre,
            start_angle,
            sweep,
            ..
        } => {
            // the circle point nearest to c is at c's polar angle; else the nearer end
            let off = if sweep >= 0.0 {
                norm_angle(angle_of(centre, c) - start_angle)
            } else {
                norm_angle(start_angle - angle_of(centre, c))
            };
            if c != centre && off <= sweep.abs() {
                piece.at(piece.length() * off / sweep.abs())
            } else {
                let (e0, e1) = (piece.start(), piece.end());
                if e0.dist(c) <= e1.dist(c) { e0 } else { e1 }
            }
        }
    }
}

/// The half-line leaving `disc` radially at polar angle `angle`.
fn radial_wall(disc: &Disc, index: usize, angle: f64) -> Wall {
    let angle = norm_angle(angle);
    let dir = Point2::new(angle.cos(), angle.sin());
    let origin = Point2::new(disc.x + disc.r * dir.x, disc.y + disc.r * dir.y);
    Wall {
        origin,
        dir,
        disc: index,
        angle,
    }
}

impl ShortestPath {
    /// Total signed angle (rad) the path turns about the centre of each disc. Two
    /// collision-free paths with the same ends wind alike about every disc (to within pi)
    /// when they are in the same homotopy class; `alternatives` keeps a route only when it
    /// differs from every kept one by more than pi about some disc.
    pub fn winding(&self, discs: &[Disc]) -> Vec<f64> {
        winding(self, discs)
    }
}

fn winding(path: &ShortestPath, discs: &[Disc]) -> Vec<f64> {
    let wrap = |a: f64| (a + PI).rem_euclid(2.0 * PI) - PI;
    discs
        .iter()
        .map(|d| {
            let c = d.centre();
            let turn = |a: Point2, b: Point2| wrap(angle_of(c, b) - angle_of(c, a));
            path.pieces
                .iter()
                .map(|piece| match *piece {
                    Piece::Segment { a, b } => turn(a, b),
                    Piece::Arc {
                        centre,
                        radius,
                        sweep,
                        ..
                    } if centre == c && radius == d.r => sweep,
                    Piece::Arc { .. } => {
                        // sub-arcs no longer than half the distance to `c` turn < pi about it
                        let n = (piece.length() / (0.5 * d.r)).ceil().clamp(1.0, 10_000.0) as usize;
                        let step = piece.length() / n as f64;
                        (0..n)
                            .map(|i| {
                                turn(piece.at(i as f64 * step), piece.at((i + 1) as f64 * step))
                            })
                            .sum()
                    }
                })
                .sum()
        })
        .collect()
}
