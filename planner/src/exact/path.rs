//! The answer of the exact solver: a chain of straight segments and circular arcs, with its
//! polyline discretisation and its uniform resampling in arc length.

use ipc_types::Point2;

/// Most points one arc contributes to [`ShortestPath::points`].
const MAX_ARC_POINTS: usize = 4096;

/// One piece of a shortest path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// A straight segment from `a` to `b`.
    Segment {
        /// First end.
        a: Point2,
        /// Second end.
        b: Point2,
    },
    /// An arc of an obstacle boundary, from polar angle `start_angle` (rad) turning by
    /// `sweep` (rad; positive counter-clockwise).
    Arc {
        /// Centre of the circle.
        centre: Point2,
        /// Radius of the circle (m).
        radius: f64,
        /// Polar angle of the first end (rad).
        start_angle: f64,
        /// Signed turn (rad), positive counter-clockwise.
        sweep: f64,
    },
}

impl Piece {
    /// Length of the piece (m).
    pub fn length(&self) -> f64 {
        match *self {
            Piece::Segment { a, b } => a.dist(b),
            Piece::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    /// First end.
    pub fn start(&self) -> Point2 {
        self.at(0.0)
    }

    /// Second end.
    pub fn end(&self) -> Point2 {
        self.at(self.length())
    }

    /// The point at arc length `s` from the first end (clamped to the piece).
    pub fn at(&self, s: f64) -> Point2 {
        let len = self.length();
        let u = if len > 0.0 {
            (s / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        match *self {
            Piece::Segment { a, b } => {
                if u >= 1.0 {
                    b
                } else {
                    Point2::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y))
                }
            }
            Piece::Arc {
                centre,
                radius,
                start_angle,
                sweep,
            } => {
                let t = start_angle + u * sweep;
                Point2::new(centre.x + radius * t.cos(), centre.y + radius * t.sin())
            }
        }
    }
}

/// A collision-free path: its length and its pieces, end to end, from start to goal.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    /// Length (m), as found by the graph search.
    pub length: f64,
    /// The pieces, each starting where the previous one ends; never empty.
    pub pieces: Vec<Piece>,
}

impl ShortestPath {
    /// The polyline through the path: every piece end, plus points along each arc no more
    /// than `max_arc_step` (m of arc) apart (at most 4096 per arc; one chord per arc when
    /// `max_arc_step` is not positive). The points lie on the path; a chord of radius `r`
    /// and arc length `h` cuts `r (1 - cos(h / 2r))` into its own disc.
    pub fn points(&self, max_arc_step: f64) -> Vec<Point2> {
        let mut out = Vec::new();
        let Some(first) = self.pieces.first() else {
            return out;
        };
        out.push(first.start());
        for piece in &self.pieces {
            if let Piece::Arc { .. } = piece {
                let len = piece.length();
                let n = if max_arc_step > 0.0 {
                    (len / max_arc_step).ceil() as usize
                } else {
                    1
                };
                let n = n.clamp(1, MAX_ARC_POINTS);
                out.extend((1..n).map(|i| piece.at(len * i as f64 / n as f64)));
            }
            out.push(piece.end());
        }
        out
    }

    /// `n` points uniformly spaced in arc length along the path, both ends included
    /// (`n = 1`: the start only; `n = 0`: none).
    pub fn resample(&self, n: usize) -> Vec<Point2> {
        let mut out = Vec::with_capacity(n);
        let (Some(first), Some(last)) = (self.pieces.first(), self.pieces.last()) else {
            return out;
        };
        if n == 0 {
            return out;
        }
        out.push(first.start());
        if n == 1 {
            return out;
        }
        let total: f64 = self.pieces.iter().map(Piece::length).sum();
        let (mut k, mut before) = (0, 0.0);
        for i in 1..n - 1 {
            let s = total * i as f64 / (n - 1) as f64;
            while k + 1 < self.pieces.len() && before + self.pieces[k].length() < s {
                before += self.pieces[k].length();
                k += 1;
            }
            out.push(self.pieces[k].at(s - before));
        }
        out.push(last.end());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn half_circle_path() -> ShortestPath {
        let pieces = vec![
            Piece::Segment {
                a: Point2::new(-2.0, 1.0),
                b: Point2::new(0.0, 1.0),
            },
            Piece::Arc {
                centre: Point2::new(0.0, 0.0),
                radius: 1.0,
                start_angle: PI / 2.0,
                sweep: -PI,
            },
            Piece::Segment {
                a: Point2::new(0.0, -1.0),
                b: Point2::new(-2.0, -1.0),
            },
        ];
        ShortestPath {
            length: 4.0 + PI,
            pieces,
        }
    }

    #[test]
    fn arc_ends_and_points_lie_on_the_path() {
        let path = half_circle_path();
        let arc = path.pieces[1];
        assert!(arc.start().dist(Point2::new(0.0, 1.0)) < 1e-15);
        assert!(arc.end().dist(Point2::new(0.0, -1.0)) < 1e-15);
        let pts = path.points(0.1);
        assert_eq!(pts.len(), 1 + 1 + 32 + 1); // start, segment end, 31 inner + arc end, end
        assert!(
            pts.iter()
                .skip(2)
                .take(31)
                .all(|p| (p.x.hypot(p.y) - 1.0).abs() < 1e-12)
        );
        assert!(pts.iter().all(|p| p.x <= 1.0 + 1e-12));
    }

    #[test]
    fn resample_is_uniform_in_arc_length() {
        let path = half_circle_path();
        let pts = path.resample(101);
        assert_eq!(pts.len(), 101);
        assert_eq!(pts[0], Point2::new(-2.0, 1.0));
        assert_eq!(pts[100], Point2::new(-2.0, -1.0));
        let step = path.length / 100.0;
        // consecutive points on one piece are `step` apart along it; chords are shorter
        for w in pts.windows(2) {
            let d = w[0].dist(w[1]);
            assert!(d <= step + 1e-12 && d > 0.95 * step, "{d} vs {step}");
        }
        // the middle sample is the arc's midpoint (1, 0)
        assert!(pts[50].dist(Point2::new(1.0, 0.0)) < 1e-12);
        assert!(path.resample(0).is_empty());
        assert_eq!(path.resample(1), vec![Point2::new(-2.0, 1.0)]);
    }
}
