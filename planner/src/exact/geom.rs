//! Plane-geometry kernels of the tangent graph: angles, common tangents of two circles,
//! circle–circle and ray–circle cuts, and the exact segment tests against discs and rays.

use std::f64::consts::TAU;

use ipc_types::Point2;

/// How far (m) a tangent segment may dip into a disc and still count as touching it.
pub const TOUCH_EPS: f64 = 1e-9;

/// A circle with a radius that may be zero (the start and the goal are zero-radius circles).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Circle {
    pub c: Point2,
    pub r: f64,
}

impl Circle {
    #[cfg(test)]
    /// The point of the circle at polar angle `theta`.
    pub fn at(&self, theta: f64) -> Point2 {
        Point2::new(
            self.c.x + self.r * theta.cos(),
            self.c.y + self.r * theta.sin(),
        )
    }
}

/// A half-line obstacle from `origin` along the unit vector `dir`, rooted on disc `disc`
/// at polar angle `angle` (used by the homotopy alternatives).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wall {
    pub origin: Point2,
    pub dir: Point2,
    pub disc: usize,
    pub angle: f64,
}

/// `a` reduced to `[0, 2 pi)` (cheap for `a` in `[-2 pi, 4 pi)`).
pub(crate) fn norm_angle(a: f64) -> f64 {
    let t = if a < 0.0 {
        a + TAU
    } else if a >= TAU {
        a - TAU
    } else {
        return a;
    };
    if (0.0..TAU).contains(&t) {
        t
    } else {
        let t = a.rem_euclid(TAU);
        if t >= TAU { 0.0 } else { t }
    }
}

/// Counter-clockwise turn from angle `from` to angle `to`, in `[0, 2 pi)`.
pub(crate) fn ccw_delta(from: f64, to: f64) -> f64 {
    norm_angle(to - from)
}

/// Polar angle of `p` seen from `c`.
pub(crate) fn angle_of(c: Point2, p: Point2) -> f64 {
    norm_angle((p.y - c.y).atan2(p.x - c.x))
}

/// Euclidean distance (plain `sqrt`, faster than `hypot` on the hot path).
pub(crate) fn dist(a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (a.x - b.x, a.y - b.y);
    (dx * dx + dy * dy).sqrt()
}

/// One common tangent: polar angle and point of its tangent point on each circle.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Tangent {
    pub ta: f64,
    pub pa: Point2,
    pub tb: f64,
    pub pb: Point2,
}

/// The common tangents of two circles: two outer ones when neither circle contains the
/// other, two inner ones when they are disjoint, one segment when both are points.
/// Returns how many were written. Points come from rotating the centre line (no sin/cos).
pub(crate) fn common_tangents(a: Circle, b: Circle, out: &mut [Tangent; 4]) -> usize {
    let (dx, dy) = (b.c.x - a.c.x, b.c.y - a.c.y);
    let d = (dx * dx + dy * dy).sqrt();
    if d == 0.0 {
        return 0;
    }
    if a.r == 0.0 && b.r == 0.0 {
        out[0] = Tangent {
            ta: 0.0,
            pa: a.c,
            tb: 0.0,
            pb: b.c,
        };
        return 1;
    }
    let (ex, ey) = (dx / d, dy / d);
    let phi = dy.atan2(dx);
    let on = |c: Circle, r: f64, nx: f64, ny: f64| Point2::new(c.c.x + r * nx, c.c.y + r * ny);
    let mut n = 0;
    let outer = (a.r - b.r) / d;
    // a point on the other circle: one tangent, touching at the point itself
    let on_circle = (a.r == 0.0 || b.r == 0.0) && outer.abs() == 1.0;
    if outer.abs() < 1.0 || on_circle {
        let alpha = outer.acos();
        let sin = (1.0 - outer * outer).sqrt();
        for s in if on_circle {
            &[1.0][..]
        } else {
            &[1.0, -1.0][..]
        } {
            let (nx, ny) = (ex * outer - s * ey * sin, ey * outer + s * ex * sin);
            let t = norm_angle(phi + s * alpha);
            out[n] = Tangent {
                ta: t,
                pa: on(a, a.r, nx, ny),
                tb: t,
                pb: on(b, b.r, nx, ny),
            };
            n += 1;
        }
    }
    let inner = (a.r + b.r) / d;
    if a.r > 0.0 && b.r > 0.0 && inner <= 1.0 {
        let beta = inner.acos();
        let sin = (1.0 - inner * inner).sqrt();
        for s in [1.0, -1.0] {
            let (nx, ny) = (ex * inner - s * ey * sin, ey * inner + s * ex * sin);
            let t = norm_angle(phi + s * beta);
            let tb = norm_angle(t + std::f64::consts::PI);
            out[n] = Tangent {
                ta: t,
                pa: on(a, a.r, nx, ny),
                tb,
                pb: on(b, -b.r, nx, ny),
            };
            n += 1;
        }
    }
    n
}

/// How circle `b` cuts circle `a`.
pub(crate) enum Cut {
    /// No point of `a` lies strictly inside `b`.
    Clear,
    /// All of `a` lies inside `b`.
    Swallowed,
    /// The part of `a` inside `b` is the ccw arc between these two polar angles.
    Between(f64, f64),
}

/// The part of circle `a` that lies inside disc `b`.
pub(crate) fn circle_cut(a: Circle, b: Circle) -> Cut {
    let d = dist(a.c, b.c);
    if d + a.r <= b.r {
        return Cut::Swallowed;
    }
    if d >= a.r + b.r || d + b.r <= a.r {
        return Cut::Clear;
    }
    let phi = angle_of(a.c, b.c);
    let half = ((d * d + a.r * a.r - b.r * b.r) / (2.0 * d * a.r))
        .clamp(-1.0, 1.0)
        .acos();
    Cut::Between(norm_angle(phi - half), norm_angle(phi + half))
}

/// Polar angles (on `circle`) of the points where `wall` meets it, pushed onto `out`.
pub(crate) fn wall_cuts(wall: &Wall, circle: Circle, out: &mut Vec<f64>) {
    let (ox, oy) = (wall.origin.x - circle.c.x, wall.origin.y - circle.c.y);
    let b = wall.dir.x * ox + wall.dir.y * oy;
    let c = ox * ox + oy * oy - circle.r * circle.r;
    let disc = b * b - c;
    if disc < 0.0 {
        return;
    }
    let q = disc.sqrt();
    for t in [-b - q, -b + q] {
        if t >= 0.0 {
            let p = Point2::new(
                wall.origin.x + t * wall.dir.x,
                wall.origin.y + t * wall.dir.y,
            );
            out.push(angle_of(circle.c, p));
        }
    }
}

/// True when segment `ab` keeps at least `r - TOUCH_EPS` away from `c` (bounding test first).
pub(crate) fn segment_clears(a: Point2, b: Point2, c: Point2, r: f64) -> bool {
    let r_in = (r - TOUCH_EPS).max(0.0);
    if c.x + r_in < a.x.min(b.x)
        || c.x - r_in > a.x.max(b.x)
        || c.y + r_in < a.y.min(b.y)
        || c.y - r_in > a.y.max(b.y)
    {
        return true;
    }
    segment_dist_sq(a, b, c) >= r_in * r_in
}

/// Squared distance from `c` to segment `ab`.
pub(crate) fn segment_dist_sq(a: Point2, b: Point2, c: Point2) -> f64 {
    let (ux, uy) = (b.x - a.x, b.y - a.y);
    let (wx, wy) = (c.x - a.x, c.y - a.y);
    let len_sq = ux * ux + uy * uy;
    let t = if len_sq > 0.0 {
        ((wx * ux + wy * uy) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (wx - t * ux, wy - t * uy);
    ex * ex + ey * ey
}

/// True when segment `ab` touches or crosses `wall` (a collinear overlap counts).
pub(crate) fn segment_hits_wall(a: Point2, b: Point2, wall: &Wall) -> bool {
    let cross = |px: f64, py: f64, qx: f64, qy: f64| px * qy - py * qx;
    let (ux, uy) = (b.x - a.x, b.y - a.y);
    let (d, o) = (wall.dir, wall.origin);
    let (wx, wy) = (o.x - a.x, o.y - a.y);
    let denom = cross(ux, uy, d.x, d.y);
    let eps = 1e-12;
    if denom.abs() <= eps * ux.hypot(uy) {
        // Parallel: only a collinear overlap touches.
        if cross(wx, wy, d.x, d.y).abs() > TOUCH_EPS {
            return false;
        }
        let ta = -(wx * d.x + wy * d.y);
        let tb = ta + ux * d.x + uy * d.y;
        return ta.max(tb) >= -TOUCH_EPS;
    }
    let s = cross(wx, wy, d.x, d.y) / denom;
    let t = cross(wx, wy, ux, uy) / denom;
    (-eps..=1.0 + eps).contains(&s) && t >= -TOUCH_EPS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outer_and_inner_tangents_touch_both_circles() {
        let a = Circle {
            c: Point2::new(0.0, 0.0),
            r: 1.0,
        };
        let b = Circle {
            c: Point2::new(5.0, 1.0),
            r: 2.0,
        };
        let mut out = [Tangent::default(); 4];
        assert_eq!(common_tangents(a, b, &mut out), 4);
        for t in &out {
            let (ta, tb, p, q) = (t.ta, t.tb, t.pa, t.pb);
            assert!(p.dist(a.at(ta)) < 1e-14 && q.dist(b.at(tb)) < 1e-14);
            // the segment direction is perpendicular to both radii
            let (ux, uy) = (q.x - p.x, q.y - p.y);
            assert!((ux * ta.cos() + uy * ta.sin()).abs() < 1e-12);
            assert!((ux * tb.cos() + uy * tb.sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn overlapping_circles_have_only_outer_tangents() {
        let a = Circle {
            c: Point2::new(0.0, 0.0),
            r: 1.0,
        };
        let b = Circle {
            c: Point2::new(1.0, 0.0),
            r: 1.0,
        };
        let mut out = [Tangent::default(); 4];
        assert_eq!(common_tangents(a, b, &mut out), 2);
        match circle_cut(a, b) {
            Cut::Between(lo, hi) => {
                assert!((lo - norm_angle(-std::f64::consts::FRAC_PI_3)).abs() < 1e-12);
                assert!((hi - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
            }
            _ => panic!("expected a cut"),
        }
    }

    #[test]
    fn wall_tests() {
        let wall = Wall {
            origin: Point2::new(0.0, 1.0),
            dir: Point2::new(0.0, 1.0),
            disc: 0,
            angle: 0.0,
        };
        assert!(segment_hits_wall(
            Point2::new(-1.0, 3.0),
            Point2::new(1.0, 3.0),
            &wall
        ));
        assert!(!segment_hits_wall(
            Point2::new(-1.0, 0.5),
            Point2::new(1.0, 0.5),
            &wall
        ));
        assert!(!segment_hits_wall(
            Point2::new(0.5, 0.0),
            Point2::new(0.5, 9.0),
            &wall
        ));
        let c = Circle {
            c: Point2::new(0.0, 5.0),
            r: 1.0,
        };
        let mut cuts = Vec::new();
        wall_cuts(&wall, c, &mut cuts);
        assert_eq!(cuts.len(), 2);
    }
}
