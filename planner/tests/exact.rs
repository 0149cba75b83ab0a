//! The exact shortest path among discs: closed forms, hand-derived values, symmetries, an
//! independent grid-graph upper bound, the homotopy alternatives, and property tests.
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

use ipc_types::{Disc, Point2};
use planner::exact::{ExactError, ExactSolver, Piece, ShortestPath, shortest_path};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn solve(s: Point2, g: Point2, discs: &[Disc]) -> ShortestPath {
    shortest_path(s, g, discs).unwrap().expect("a path exists")
}

fn paper_static() -> Vec<Disc> {
    vec![
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ]
}

/// Distance from `c` to segment `ab`.
fn seg_dist(a: Point2, b: Point2, c: Point2) -> f64 {
    let (ux, uy) = (b.x - a.x, b.y - a.y);
    let l2 = ux * ux + uy * uy;
    let t = if l2 > 0.0 {
        (((c.x - a.x) * ux + (c.y - a.y) * uy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    c.dist(p(a.x + t * ux, a.y + t * uy))
}

fn segment_free(a: Point2, b: Point2, discs: &[Disc]) -> bool {
    discs.iter().all(|d| seg_dist(a, b, d.centre()) >= d.r)
}

fn polyline_len(pts: &[Point2]) -> f64 {
    pts.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// Checks the path is continuous from `s` to `g`, that its pieces and its polyline stay
/// outside every disc up to `1e-7`, and that its length is the sum of its pieces.
fn assert_valid(path: &ShortestPath, s: Point2, g: Point2, discs: &[Disc]) {
    let tol = 1e-7;
    assert!(path.pieces[0].start().dist(s) < 1e-9);
    assert!(path.pieces.last().unwrap().end().dist(g) < 1e-9);
    for w in path.pieces.windows(2) {
        assert!(
            w[0].end().dist(w[1].start()) < 1e-9,
            "pieces not end to end"
        );
    }
    let sum: f64 = path.pieces.iter().map(Piece::length).sum();
    assert!(
        (sum - path.length).abs() <= 1e-9 * (1.0 + path.length),
        "{sum} vs {}",
        path.length
    );
    for piece in &path.pieces {
        match *piece {
            Piece::Segment { a, b } => {
                for d in discs {
                    assert!(
                        seg_dist(a, b, d.centre()) >= d.r - tol,
                        "segment {a:?}-{b:?} hits {d:?}"
                    );
                }
            }
            Piece::Arc { radius, sweep, .. } => {
                let n = (sweep.abs() / 1e-3).ceil() as usize + 1;
                for i in 0..=n {
                    let q = piece.at(piece.length() * i as f64 / n as f64);
                    for d in discs {
                        assert!(
                            d.centre().dist(q) >= d.r - tol,
                            "arc point {q:?} inside {d:?}"
                        );
                    }
                }
                assert!(radius > 0.0);
            }
        }
    }
    // the polyline: vertices outside up to tol, chords up to tol + their sagitta
    let step = 1e-2;
    let pts = path.points(step);
    let r_min = discs.iter().map(|d| d.r).fold(f64::INFINITY, f64::min);
    let sag = step * step / (8.0 * r_min);
    for w in pts.windows(2) {
        for d in discs {
            assert!(d.centre().dist(w[0]) >= d.r - tol);
            assert!(seg_dist(w[0], w[1], d.centre()) >= d.r - tol - sag);
        }
    }
    assert!(polyline_len(&pts) <= path.length + 1e-9);
    assert!(path.length >= s.dist(g) - 1e-12);
}

/// An independent upper bound: Dijkstra on a 16-connected grid of spacing `h` whose edges
/// are checked exactly against the discs, start and goal joined to nearby grid points.
fn grid_upper_bound(s: Point2, g: Point2, discs: &[Disc], lo: Point2, hi: Point2, h: f64) -> f64 {
    let (nx, ny) = (
        ((hi.x - lo.x) / h) as i64 + 1,
        ((hi.y - lo.y) / h) as i64 + 1,
    );
    let n = (nx * ny) as usize;
    let at = |i: usize| {
        p(
            lo.x + (i as i64 % nx) as f64 * h,
            lo.y + (i as i64 / nx) as f64 * h,
        )
    };
    let (src, dst) = (n, n + 1);
    let pos = |i: usize| {
        if i == src {
            s
        } else if i == dst {
            g
        } else {
            at(i)
        }
    };
    let mut dist = vec![f64::INFINITY; n + 2];
    let mut heap = BinaryHeap::new();
    dist[src] = 0.0;
    heap.push((Reverse(0u64), src));
    let stencil = [
        (1, 0),
        (1, 1),
        (2, 1),
        (1, 2),
        (0, 1),
        (-1, 1),
        (-1, 2),
        (-2, 1),
    ];
    while let Some((Reverse(bits), u)) = heap.pop() {
        let du = f64::from_bits(bits);
        if du > dist[u] {
            continue;
        }
        if u == dst {
            return du;
        }
        let mut next: Vec<usize> = Vec::new();
        let near = |q: Point2| {
            let (cx, cy) = (
                ((q.x - lo.x) / h).round() as i64,
                ((q.y - lo.y) / h).round() as i64,
            );
            let mut v = Vec::new();
            for iy in cy - 2..=cy + 2 {
                for ix in cx - 2..=cx + 2 {
                    if (0..nx).contains(&ix) && (0..ny).contains(&iy) {
                        v.push((iy * nx + ix) as usize);
                    }
                }
            }
            v
        };
        if u == src {
            next = near(s);
        } else {
            let (ix, iy) = (u as i64 % nx, u as i64 / nx);
            for (dx, dy) in stencil.iter().flat_map(|&(a, b)| [(a, b), (-a, -b)]) {
                let (jx, jy) = (ix + dx, iy + dy);
                if (0..nx).contains(&jx) && (0..ny).contains(&jy) {
                    next.push((jy * nx + jx) as usize);
                }
            }
            if near(g).contains(&u) {
                next.push(dst);
            }
        }
        for v in next {
            let (a, b) = (pos(u), pos(v));
            if segment_free(a, b, discs) {
                let dv = du + a.dist(b);
                if dv < dist[v] {
                    dist[v] = dv;
                    heap.push((Reverse(dv.to_bits()), v));
                }
            }
        }
    }
    f64::INFINITY
}

#[test]
fn single_disc_closed_form_spec_8() {
    let (s, g) = (p(0.0, 0.0), p(10.0, 0.0));
    let discs = [Disc::new(5.0, 0.0, 1.0)];
    let path = solve(s, g, &discs);
    let (d, r) = (5.0f64, 1.0f64);
    let closed = 2.0 * (d * d - r * r).sqrt() + r * (PI - 2.0 * (r / d).acos());
    assert!(
        (path.length - 10.200674812713373).abs() < 1e-9,
        "{}",
        path.length
    );
    assert!((path.length - closed).abs() < 1e-12);
    assert_valid(&path, s, g, &discs);
}

#[test]
fn start_and_goal_on_a_boundary() {
    // the goal on the far side of the disc: tangent, then the arc down to it
    let discs = [Disc::new(5.0, 0.0, 1.0)];
    let (s, g) = (p(0.0, 0.0), p(6.0, 0.0));
    let path = solve(s, g, &discs);
    let hand = 24f64.sqrt() + (PI - 0.2f64.acos());
    assert!(
        (path.length - hand).abs() < 1e-9,
        "{} vs {hand}",
        path.length
    );
    assert_valid(&path, s, g, &discs);
    let back = solve(g, s, &discs);
    assert!((back.length - hand).abs() < 1e-9);
}

#[test]
fn no_obstacles_is_the_straight_line() {
    let (s, g) = (p(-1.0, 2.0), p(3.0, 5.0));
    let path = solve(s, g, &[]);
    assert_eq!(path.pieces, vec![Piece::Segment { a: s, b: g }]);
    assert!((path.length - 5.0).abs() < 1e-15);
    // discs off the line change nothing
    let path = solve(s, g, &[Disc::new(3.0, 0.0, 1.0), Disc::new(-3.0, 6.0, 1.5)]);
    assert_eq!(path.pieces.len(), 1);
    assert_eq!(solve(s, s, &[]).length, 0.0);
}

#[test]
fn paper_static_scenario() {
    let (s, g) = (p(0.0, 2.0), p(6.0, 6.0));
    let discs = paper_static();
    let path = solve(s, g, &discs);
    assert!(
        (path.length - 7.968500928920221).abs() < 1e-9,
        "{}",
        path.length
    );
    assert_valid(&path, s, g, &discs);
    let ub = grid_upper_bound(s, g, &discs, p(-2.0, -2.0), p(9.0, 8.0), 0.05);
    assert!(
        path.length <= ub && ub <= 1.03 * path.length,
        "exact {} grid {ub}",
        path.length
    );
}

#[test]
fn overlapping_pair_goes_around_both() {
    // two unit discs 1 m apart: the top route is tangent, arc, the outer common tangent
    // y = 1 from x = 4 to 5, arc, tangent (the arcs stop short of the cuts at +-60 deg)
    let (s, g) = (p(0.0, 0.0), p(9.0, 0.0));
    let discs = [Disc::new(4.0, 0.0, 1.0), Disc::new(5.0, 0.0, 1.0)];
    let path = solve(s, g, &discs);
    let hand = 2.0 * 15f64.sqrt() + 2.0 * (PI / 2.0 - 0.25f64.acos()) + 1.0;
    assert!(
        (path.length - hand).abs() < 1e-9,
        "{} vs {hand}",
        path.length
    );
    assert_valid(&path, s, g, &discs);

    // an asymmetric overlapping pair, against the independent grid bound
    let (s, g) = (p(0.0, 0.3), p(9.0, -0.2));
    let discs = [Disc::new(3.8, 0.0, 1.0), Disc::new(5.2, 0.4, 1.3)];
    let path = solve(s, g, &discs);
    assert_valid(&path, s, g, &discs);
    let ub = grid_upper_bound(s, g, &discs, p(-1.0, -3.0), p(10.0, 3.0), 0.05);
    assert!(
        path.length <= ub && ub <= 1.03 * path.length,
        "exact {} grid {ub}",
        path.length
    );
}

#[test]
fn start_or_goal_inside_is_an_error() {
    let discs = paper_static();
    assert_eq!(
        shortest_path(p(2.5, 0.5), p(6.0, 6.0), &discs),
        Err(ExactError::StartInside { index: 0 })
    );
    assert_eq!(
        shortest_path(p(0.0, 2.0), p(7.0, 2.5), &discs),
        Err(ExactError::GoalInside { index: 2 })
    );
    let mut solver = ExactSolver::new();
    assert!(
        solver
            .alternatives(p(1.0, 3.0), p(6.0, 6.0), &discs, 3)
            .is_err()
    );
}

fn ring(centre: Point2, radius: f64, count: usize, r: f64) -> Vec<Disc> {
    (0..count)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / count as f64;
            Disc::new(centre.x + radius * a.cos(), centre.y + radius * a.sin(), r)
        })
        .collect()
}

#[test]
fn walled_in_goal_has_no_path() {
    let mut discs = ring(p(10.0, 10.0), 3.0, 12, 1.0); // neighbours 1.55 m apart: overlapping
    discs.extend(paper_static());
    let mut solver = ExactSolver::new();
    // off-centre goals see the inner side of far ring discs: only the cuts at the ring's
    // overlaps keep the search from following an arc into the enclosure
    for goal in [p(10.0, 10.0), p(11.4, 10.3), p(9.0, 8.8), p(10.2, 11.6)] {
        assert_eq!(
            solver.solve(p(0.0, 2.0), goal, &discs),
            Ok(None),
            "goal {goal:?}"
        );
        assert_eq!(
            solver.solve(goal, p(0.0, 2.0), &discs),
            Ok(None),
            "start {goal:?}"
        );
    }
    assert_eq!(
        solver
            .solve(p(9.0, 10.5), p(10.0, 10.0), &discs)
            .map(|o| o.is_some()),
        Ok(true)
    );
    assert!(
        solver
            .alternatives(p(0.0, 2.0), p(10.0, 10.0), &discs, 4)
            .unwrap()
            .is_empty()
    );
    // a gap in the ring lets the path in
    discs.remove(3);
    let path = solver
        .solve(p(0.0, 2.0), p(10.0, 10.0), &discs)
        .unwrap()
        .unwrap();
    assert_valid(&path, p(0.0, 2.0), p(10.0, 10.0), &discs);
}

#[test]
fn reused_solver_gives_fresh_answers() {
    let mut solver = ExactSolver::new();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..20 {
        let discs = random_field(&mut rng, 12, 10.0);
        let (s, g) = (p(-1.0, -1.0), p(11.0, 11.0));
        let a = solver.solve(s, g, &discs).unwrap();
        let b = shortest_path(s, g, &discs).unwrap();
        assert_eq!(a, b);
    }
}

fn random_field(rng: &mut ChaCha8Rng, n: usize, size: f64) -> Vec<Disc> {
    (0..n)
        .map(|_| {
            let (x, y) = (rng.random_range(0.0..size), rng.random_range(0.0..size));
            Disc::new(x, y, rng.random_range(0.3..1.3))
        })
        .collect()
}

#[test]
fn alternatives_cover_both_sides() {
    // one disc: above and below, equally long, then nothing else
    let (s, g) = (p(0.0, 0.0), p(10.0, 0.0));
    let mut solver = ExactSolver::new();
    let alts = solver
        .alternatives(s, g, &[Disc::new(5.0, 0.0, 1.0)], 5)
        .unwrap();
    assert_eq!(alts.len(), 2);
    assert!(
        alts.iter()
            .all(|a| (a.length - 10.200674812713373).abs() < 1e-9)
    );
    let side = |a: &ShortestPath| a.resample(3)[1].y.signum();
    assert_eq!(side(&alts[0]) * side(&alts[1]), -1.0);

    // two discs on the line: four classes; the two straight-through ones first
    let discs = [Disc::new(3.0, 0.0, 1.0), Disc::new(7.0, 0.0, 1.0)];
    let alts = solver.alternatives(s, g, &discs, 4).unwrap();
    assert_eq!(alts.len(), 4);
    let sides: Vec<(f64, f64)> = alts
        .iter()
        .map(|a| {
            let pts = a.points(0.01);
            let y_at = |x: f64| {
                pts.iter()
                    .min_by(|u, v| (u.x - x).abs().total_cmp(&(v.x - x).abs()))
                    .unwrap()
                    .y
            };
            (y_at(3.0).signum(), y_at(7.0).signum())
        })
        .collect();
    for i in 0..4 {
        assert_valid(&alts[i], s, g, &discs);
        for j in 0..i {
            assert_ne!(
                sides[i], sides[j],
                "routes {i} and {j} pass on the same sides"
            );
        }
    }
    assert!((alts[0].length - alts[1].length).abs() < 1e-9);
    assert!((alts[2].length - alts[3].length).abs() < 1e-9);
    assert!(alts[1].length < alts[2].length);
    assert_eq!(sides[0].0, sides[0].1);
}

#[test]
fn alternatives_in_the_paper_scene() {
    let (s, g) = (p(0.0, 2.0), p(6.0, 6.0));
    let discs = paper_static();
    let mut solver = ExactSolver::new();
    let alts = solver.alternatives(s, g, &discs, 6).unwrap();
    assert_eq!(alts.len(), 6);
    assert!((alts[0].length - 7.968500928920221).abs() < 1e-9);
    for (i, alt) in alts.iter().enumerate() {
        assert_valid(alt, s, g, &discs);
        assert!(i == 0 || alts[i - 1].length <= alt.length);
    }
    assert_distinct_classes(&alts, &discs);
}

/// A random scene: 1 to 6 discs (overlaps allowed), start and goal outside them.
fn scene() -> impl Strategy<Value = (Point2, Point2, Vec<Disc>, u64)> {
    let disc = (0.0..10.0f64, 0.0..10.0f64, 0.3..2.0f64).prop_map(|(x, y, r)| Disc::new(x, y, r));
    (
        (-1.0..11.0f64, -1.0..11.0f64),
        (-1.0..11.0f64, -1.0..11.0f64),
        prop::collection::vec(disc, 1..=6),
        any::<u64>(),
    )
        .prop_map(|((sx, sy), (gx, gy), discs, seed)| (p(sx, sy), p(gx, gy), discs, seed))
        .prop_filter("start and goal outside", |(s, g, discs, _)| {
            discs
                .iter()
                .all(|d| d.centre().dist(*s) > d.r + 1e-6 && d.centre().dist(*g) > d.r + 1e-6)
        })
}

fn assert_distinct_classes(alts: &[ShortestPath], discs: &[Disc]) {
    let windings: Vec<Vec<f64>> = alts.iter().map(|a| a.winding(discs)).collect();
    for i in 0..alts.len() {
        for j in 0..i {
            let differ = windings[i]
                .iter()
                .zip(&windings[j])
                .any(|(a, b)| (a - b).abs() > PI);
            assert!(differ, "routes {i} and {j} are in the same class");
        }
    }
}

fn reflect(q: Point2) -> Point2 {
    p(-q.x, q.y)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn paths_are_valid_and_no_random_detour_is_shorter((s, g, discs, seed) in scene()) {
        let found = shortest_path(s, g, &discs).unwrap();
        if let Some(path) = &found {
            assert_valid(path, s, g, &discs);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..100 {
            let mut pts = vec![s];
            for _ in 0..rng.random_range(1..=3) {
                pts.push(p(rng.random_range(-3.0..13.0), rng.random_range(-3.0..13.0)));
            }
            pts.push(g);
            if pts.windows(2).all(|w| segment_free(w[0], w[1], &discs)) {
                let path = found.as_ref().expect("a feasible polyline exists, so a path does");
                prop_assert!(path.length <= polyline_len(&pts) + 1e-9);
            }
        }
    }

    #[test]
    fn single_disc_general_closed_form(d1 in 1.01..20.0f64, d2 in 1.01..20.0f64, r in 0.1..3.0f64, a in -PI..PI) {
        // start and goal on opposite sides of the centre, on one line through it
        let (d1, d2) = (d1 * r, d2 * r);
        let c = p(1.0, -2.0);
        let u = p(a.cos(), a.sin());
        let s = p(c.x - d1 * u.x, c.y - d1 * u.y);
        let g = p(c.x + d2 * u.x, c.y + d2 * u.y);
        let path = solve(s, g, &[Disc::new(c.x, c.y, r)]);
        let closed = (d1 * d1 - r * r).sqrt() + (d2 * d2 - r * r).sqrt()
            + r * (PI - (r / d1).acos() - (r / d2).acos());
        prop_assert!((path.length - closed).abs() < 1e-9 * closed.max(1.0), "{} vs {}", path.length, closed);
    }

    #[test]
    fn mirror_and_swap_keep_the_length((s, g, discs, _) in scene()) {
        let a = shortest_path(s, g, &discs).unwrap();
        let b = shortest_path(g, s, &discs).unwrap();
        let mirrored: Vec<Disc> = discs.iter().map(|d| Disc::new(-d.x, d.y, d.r)).collect();
        let c = shortest_path(reflect(s), reflect(g), &mirrored).unwrap();
        match (a, b, c) {
            (Some(a), Some(b), Some(c)) => {
                prop_assert!((a.length - b.length).abs() < 1e-9);
                prop_assert!((a.length - c.length).abs() < 1e-9);
            }
            (None, None, None) => {}
            other => prop_assert!(false, "existence differs: {other:?}"),
        }
    }

    #[test]
    fn alternatives_are_valid_sorted_and_distinct((s, g, discs, _) in scene(), k in 1..6usize) {
        let alts = ExactSolver::new().alternatives(s, g, &discs, k).unwrap();
        let best = shortest_path(s, g, &discs).unwrap();
        prop_assert_eq!(alts.first().map(|a| a.length), best.map(|b| b.length));
        prop_assert!(alts.len() <= k);
        for (i, alt) in alts.iter().enumerate() {
            assert_valid(alt, s, g, &discs);
            prop_assert!(i == 0 || alts[i - 1].length <= alt.length);
        }
        assert_distinct_classes(&alts, &discs);
    }
}

#[test]
fn random_overlapping_fields_match_the_grid_bound() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (s, g) = (p(-0.5, -0.5), p(10.5, 10.5));
    let mut checked = 0;
    while checked < 6 {
        let discs: Vec<Disc> = (0..8)
            .map(|_| {
                Disc::new(
                    rng.random_range(1.0..9.0),
                    rng.random_range(1.0..9.0),
                    rng.random_range(0.8..2.0),
                )
            })
            .collect();
        if discs
            .iter()
            .any(|d| d.centre().dist(s) <= d.r || d.centre().dist(g) <= d.r)
        {
            continue;
        }
        checked += 1;
        let ub = grid_upper_bound(s, g, &discs, p(-1.5, -1.5), p(11.5, 11.5), 0.1);
        match shortest_path(s, g, &discs).unwrap() {
            Some(path) => {
                assert_valid(&path, s, g, &discs);
                assert!(
                    path.length <= ub && ub <= 1.03 * path.length,
                    "exact {} grid {ub}",
                    path.length
                );
            }
            None => assert!(ub.is_infinite(), "grid found {ub}"),
        }
    }
}
