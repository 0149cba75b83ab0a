//! Least-squares handling points that make the spline follow a given route (used to seed
//! agents from the exact shortest path).
//!
//! The route is resampled uniformly by arc length at the M sample parameters, `q_i`; the
//! spline samples are `p_i = W_i0 start + sum_j W_ij h_j + W_i,n+1 goal`, linear in the
//! handles `h`, so minimising `sum_i |p_i - q_i|²` is one n x n normal-equation system
//! `(HᵀH) h = Hᵀ r` (H = the handle columns of W), the same matrix for x and y.

use super::spline::solve_dense;
use ipc_types::Point2;

/// `route` resampled at `count >= 2` points evenly spaced in arc length, both ends
/// included. A route of zero length gives `count` copies of its first point; an empty or
/// non-finite route gives `None`.
pub fn resample_by_arc_length(route: &[Point2], count: usize) -> Option<Vec<Point2>> {
    if route.is_empty() || count < 2 || !route.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
        return None;
    }
    let mut cum = Vec::with_capacity(route.len());
    let mut total = 0.0;
    cum.push(0.0);
    for w in route.windows(2) {
        total += w[0].dist(w[1]);
        cum.push(total);
    }
    if !total.is_finite() {
        return None;
    }
    let mut out = Vec::with_capacity(count);
    let mut seg = 0;
    for i in 0..count {
        let s = total * (i as f64 / (count - 1) as f64);
        while seg + 2 < route.len() && cum[seg + 1] < s {
            seg += 1;
        }
        let p = if route.len() == 1 || total == 0.0 {
            route[0]
        } else if i == count - 1 {
            route[route.len() - 1]
        } else {
            let (a, b) = (route[seg], route[seg + 1]);
            let span = cum[seg + 1] - cum[seg];
            let u = if span > 0.0 {
                ((s - cum[seg]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Point2::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y))
        };
        out.push(p);
    }
    Some(out)
}

/// Least-squares handles `[x_1..x_n, y_1..y_n]` for the target samples `q` (one per row of
/// the dense basis `w`, row-major `q.len() x (n + 2)`), or `None` when the normal matrix is
/// singular (e.g. fewer informative samples than handles).
pub fn least_squares_handles(
    w: &[f64],
    n: usize,
    start: Point2,
    goal: Point2,
    q: &[Point2],
) -> Option<Vec<f64>> {
    let knots = n + 2;
    if w.len() != q.len() * knots {
        return None;
    }
    let mut hth = vec![0.0; n * n];
    let (mut rhs_x, mut rhs_y) = (vec![0.0; n], vec![0.0; n]);
    for (row, p) in w.chunks_exact(knots).zip(q) {
        let h = &row[1..=n];
        let rx = p.x - row[0] * start.x - row[knots - 1] * goal.x;
        let ry = p.y - row[0] * start.y - row[knots - 1] * goal.y;
        for a in 0..n {
            rhs_x[a] += h[a] * rx;
            rhs_y[a] += h[a] * ry;
            for b in 0..n {
                hth[a * n + b] += h[a] * h[b];
            }
        }
    }
    let mut m = hth.clone();
    let hx = solve_dense(&mut m, &mut rhs_x)?;
    let hy = solve_dense(&mut hth, &mut rhs_y)?;
    Some(hx.into_iter().chain(hy).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_spaces_points_evenly_along_an_l() {
        let route = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 2.0),
        ];
        let q = resample_by_arc_length(&route, 5).unwrap();
        let want = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (2.0, 2.0)];
        for (p, (x, y)) in q.iter().zip(want) {
            assert!((p.x - x).abs() < 1e-15 && (p.y - y).abs() < 1e-15, "{p:?}");
        }
    }

    #[test]
    fn resample_handles_degenerate_routes() {
        let one = resample_by_arc_length(&[Point2::new(1.0, 2.0)], 3).unwrap();
        assert!(one.iter().all(|p| *p == Point2::new(1.0, 2.0)));
        let dup = [
            Point2::new(0.0, 0.0),
            Point2::new(0.0, 0.0),
            Point2::new(0.0, 4.0),
        ];
        let q = resample_by_arc_length(&dup, 3).unwrap();
        assert_eq!(q[1], Point2::new(0.0, 2.0));
        assert!(resample_by_arc_length(&[], 3).is_none());
        assert!(resample_by_arc_length(&[Point2::new(f64::NAN, 0.0)], 3).is_none());
    }
}
