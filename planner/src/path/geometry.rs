//! Polyline geometry shared by the path model, the robot simulator and the reports: polyline
//! length, travel duration (paper eq 32, SPEC §3) and exact clearance to discs.

use ipc_types::{Disc, Point2};

/// Segments shorter than this (m) have no meaningful heading; [`travel_duration`] skips them.
pub const MIN_SEGMENT: f64 = 1e-12;

/// Length of the polyline through `points` (m); 0 for fewer than two points.
pub fn polyline_length(points: &[Point2]) -> f64 {
    points.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// `angle` wrapped to (-pi, pi].
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let a = angle - TAU * (angle / TAU).round();
    if a <= -PI {
        a + TAU
    } else if a > PI {
        a - TAU
    } else {
        a
    }
}

/// Travel duration of a differential drive robot along `points` (paper eq 32, SPEC §3):
/// `T = L / v_max + sum_j |wrap(theta_{j+1} - theta_j)| / w_max` over the headings of
/// consecutive segments, the robot starting aligned with the first segment.
///
/// Segments shorter than [`MIN_SEGMENT`] are skipped: they add (almost) nothing to `L`, and
/// their heading is round-off, so the turn is taken between the segments around them.
/// Fewer than two points, or all segments shorter than that, give `T = L / v_max`.
pub fn travel_duration(points: &[Point2], v_max: f64, w_max: f64) -> f64 {
    let mut length = 0.0;
    let mut turn = 0.0;
    let mut heading: Option<f64> = None;
    for w in points.windows(2) {
        let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
        let d = dx.hypot(dy);
        length += d;
        if d < MIN_SEGMENT {
            continue;
        }
        let theta = dy.atan2(dx);
        if let Some(prev) = heading {
            turn += wrap_angle(theta - prev).abs();
        }
        heading = Some(theta);
    }
    length / v_max + turn / w_max
}

/// Distance from `p` to the segment `[a, b]` (m), exact up to rounding.
pub fn segment_distance(a: Point2, b: Point2, p: Point2) -> f64 {
    let (ex, ey) = (b.x - a.x, b.y - a.y);
    let len2 = ex * ex + ey * ey;
    let s = if len2 > 0.0 {
        (((p.x - a.x) * ex + (p.y - a.y) * ey) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = Point2::new(a.x + s * ex, a.y + s * ey);
    if s == 0.0 {
        a.dist(p)
    } else if s == 1.0 {
        b.dist(p)
    } else {
        q.dist(p)
    }
}

/// Smallest distance from the polyline through `points` to the boundary of any of `discs`
/// (m): `min over segments and discs of dist(segment, centre) - r`, negative when the
/// polyline enters a disc. A single point counts as a degenerate segment. `INFINITY` when
/// there are no points or no discs.
pub fn min_clearance(points: &[Point2], discs: &[Disc]) -> f64 {
    let mut best = f64::INFINITY;
    for disc in discs {
        let c = disc.centre();
        let d = match points {
            [] => f64::INFINITY,
            [p] => p.dist(c),
            _ => points
                .windows(2)
                .map(|w| segment_distance(w[0], w[1], c))
                .fold(f64::INFINITY, f64::min),
        };
        best = best.min(d - disc.r);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn pts(v: &[(f64, f64)]) -> Vec<Point2> {
        v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    #[test]
    fn travel_duration_counts_turns_and_skips_zero_segments() {
        // Straight: T = L / v.
        let line = pts(&[(0.0, 0.0), (1.0, 0.0), (3.0, 0.0)]);
        assert_eq!(travel_duration(&line, 0.5, 3.0), 6.0);
        // One left turn of pi/2, with a repeated point in the corner.
        let corner = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 2.0)]);
        let t = travel_duration(&corner, 0.5, 3.0);
        assert!((t - (6.0 + PI / 2.0 / 3.0)).abs() < 1e-14, "{t}");
        // Turning back: |wrap| = pi.
        let back = pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)]);
        assert!((travel_duration(&back, 1.0, 1.0) - (2.0 + PI)).abs() < 1e-14);
        assert_eq!(travel_duration(&pts(&[(1.0, 1.0)]), 0.5, 3.0), 0.0);
    }

    #[test]
    fn travel_duration_is_at_least_length_over_speed() {
        let zigzag = pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (2.5, 3.0), (-1.0, 0.0)]);
        let l = polyline_length(&zigzag);
        assert!(travel_duration(&zigzag, 0.5, 3.0) > l / 0.5);
    }

    #[test]
    fn min_clearance_of_a_passing_segment_is_distance_minus_radius() {
        let seg = pts(&[(-5.0, 0.7), (5.0, 0.7)]);
        let disc = Disc::new(0.0, 0.0, 0.3);
        assert_eq!(min_clearance(&seg, &[disc]), 0.7 - 0.3);
        // Closest to an end point.
        let short = pts(&[(2.0, 0.0), (5.0, 0.0)]);
        assert_eq!(min_clearance(&short, &[disc]), 2.0 - 0.3);
    }

    #[test]
    fn min_clearance_is_negative_for_a_crossing_segment() {
        // Both end points are outside the disc, the segment goes through it.
        let seg = pts(&[(-2.0, 0.1), (2.0, 0.1)]);
        let c = min_clearance(&seg, &[Disc::new(0.0, 0.0, 1.0)]);
        assert!((c - (0.1 - 1.0)).abs() < 1e-15, "{c}");
        assert_eq!(min_clearance(&seg, &[]), f64::INFINITY);
        assert_eq!(
            min_clearance(&[], &[Disc::new(0.0, 0.0, 1.0)]),
            f64::INFINITY
        );
    }
}
