//! Unit tests of [`PathProblem`]: hand-computed cases, the Yarpiz vectors of the notes §6.7,
//! and properties of the fast cost against [`PathProblem::evaluate`].

use super::*;
use proptest::prelude::*;

fn paper_static(params: PathParams) -> PathProblem {
    let obstacles = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    PathProblem::new(
        Point2::new(0.0, 2.0),
        Point2::new(6.0, 6.0),
        &obstacles,
        [-10.0, 10.0],
        params,
    )
    .unwrap()
}

fn yarpiz(obstacles: &[Disc], mu: f64) -> PathProblem {
    let params = PathParams {
        mu,
        ..PathParams::default()
    };
    PathProblem::new(
        Point2::new(0.0, 0.0),
        Point2::new(4.0, 6.0),
        obstacles,
        [-10.0, 10.0],
        params,
    )
    .unwrap()
}

const YARPIZ_OBSTACLES: [Disc; 3] = [
    Disc::new(1.5, 4.5, 1.5),
    Disc::new(4.0, 3.0, 1.0),
    Disc::new(1.2, 1.5, 0.8),
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn straight_line_of_equal_knots_is_reproduced_exactly() {
    for handles in 1..=6 {
        let sut = paper_static(PathParams {
            handles,
            ..PathParams::default()
        });
        let mut samples = Vec::new();
        sut.samples_into(&sut.straight_line(), &mut samples);
        assert_eq!(samples.len(), 100);
        for (i, p) in samples.iter().enumerate() {
            let t = i as f64 / 99.0;
            assert!(
                (p.x - 6.0 * t).abs() < 1e-13 && (p.y - (2.0 + 4.0 * t)).abs() < 1e-13,
                "{handles}: {p:?}"
            );
        }
        assert_eq!(samples[0], sut.start());
        assert_eq!(samples[99], sut.goal());
        assert!(rel(sut.evaluate(&sut.straight_line()).length, 52f64.sqrt()) < 1e-14);
    }
}

#[test]
fn empty_world_cost_is_length() {
    let sut = PathProblem::new(
        Point2::new(0.0, 0.0),
        Point2::new(3.0, 4.0),
        &[],
        [-10.0, 10.0],
        PathParams::default(),
    )
    .unwrap();
    let z = sut.straight_line();
    assert!((sut.cost(&z) - 5.0).abs() < 1e-13);
    let wiggle = [1.0, -2.0, 5.0, 3.0, 0.0, 7.0];
    let e = sut.evaluate(&wiggle);
    assert_eq!(
        (e.violation, e.feasible, e.collision_free),
        (0.0, true, true)
    );
    assert_eq!(e.min_clearance, f64::INFINITY);
    assert_eq!(e.cost, e.length);
    assert!(rel(sut.cost(&wiggle), e.length) < 1e-13);
}

#[test]
fn yarpiz_vectors_are_reproduced_by_scaling_the_sum() {
    // Yarpiz sums over obstacles with beta = 100: V_sum = n_o V, so mu = 100 n_o.
    let sut = yarpiz(&YARPIZ_OBSTACLES, 300.0);
    let e = sut.evaluate(&[1.0, 2.0, 3.0, 1.5, 3.0, 4.5]);
    assert!(rel(e.length, 7.2111025509279765) < 1e-12);
    assert!(rel(3.0 * e.violation, 0.12181161629291115) < 1e-9);
    assert!(rel(e.cost, 95.05070824917512) < 1e-9);
    let per_obstacle = [0.025117543965009374, 0.0, 0.09669407232790178];
    for (disc, want) in YARPIZ_OBSTACLES.iter().zip(per_obstacle) {
        let one = yarpiz(&[*disc], 100.0).evaluate(&[1.0, 2.0, 3.0, 1.5, 3.0, 4.5]);
        assert!(
            (one.violation - want).abs() <= 1e-9 * want,
            "{} vs {want}",
            one.violation
        );
    }
    let e = sut.evaluate(&[-1.0, 2.0, 5.0, 2.0, 7.0, 3.0]);
    assert!(rel(e.length, 20.75015306337294) < 1e-12);
    assert!(rel(3.0 * e.violation, 0.0034400718494348704) < 1e-9);
    assert!(rel(e.cost, 27.888354805850344) < 1e-9);
    assert!(
        rel(
            sut.cost(&[-1.0, 2.0, 5.0, 2.0, 7.0, 3.0]),
            27.888354805850344
        ) < 1e-9
    );
}

#[test]
fn crossing_path_is_infeasible_with_negative_clearance() {
    let sut = paper_static(PathParams::default());
    let e = sut.evaluate(&sut.straight_line());
    assert!(!e.feasible && !e.collision_free && e.min_clearance < 0.0);
    // The line 2x - 3y + 6 = 0 passes the centre (4, 4.4) of the r = 1.5 disc at 0.8 / sqrt(13).
    let d = 0.8 / 13f64.sqrt();
    assert!(
        (e.min_clearance - (d - 1.5)).abs() < 1e-12,
        "{}",
        e.min_clearance
    );
}

#[test]
fn clearance_parameter_inflates_obstacles() {
    let disc = [Disc::new(5.0, 1.0, 0.5)];
    let make = |clearance| {
        let params = PathParams {
            clearance,
            ..PathParams::default()
        };
        PathProblem::new(
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 0.0),
            &disc,
            [-10.0, 10.0],
            params,
        )
        .unwrap()
    };
    let z = make(0.0).straight_line();
    let bare = make(0.0).evaluate(&z);
    let inflated = make(0.7).evaluate(&z);
    assert!(bare.feasible && bare.collision_free && (bare.min_clearance - 0.5).abs() < 1e-12);
    assert!(!inflated.feasible && (inflated.min_clearance + 0.2).abs() < 1e-12);
    assert_eq!(make(0.7).obstacles(), &disc);
}

#[test]
fn new_rejects_bad_inputs() {
    let p = PathParams::default();
    let (s, g) = (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0));
    let nan = Point2::new(f64::NAN, 0.0);
    assert!(matches!(
        PathProblem::new(nan, g, &[], [0.0, 1.0], p),
        Err(PathError::Point { name: "start", .. })
    ));
    assert!(matches!(
        PathProblem::new(s, nan, &[], [0.0, 1.0], p),
        Err(PathError::Point { name: "goal", .. })
    ));
    assert!(matches!(
        PathProblem::new(s, g, &[], [1.0, 1.0], p),
        Err(PathError::Bounds(..))
    ));
    assert!(matches!(
        PathProblem::new(s, g, &[], [0.0, f64::INFINITY], p),
        Err(PathError::Bounds(..))
    ));
    for bad in [
        Disc::new(0.0, 0.0, 0.0),
        Disc::new(0.0, 0.0, -1.0),
        Disc::new(f64::NAN, 0.0, 1.0),
    ] {
        let err = PathProblem::new(s, g, &[Disc::new(3.0, 3.0, 1.0), bad], [0.0, 1.0], p);
        assert!(
            matches!(err, Err(PathError::Obstacle { index: 1, .. })),
            "{err:?}"
        );
    }
    let q = PathParams { handles: 0, ..p };
    assert_eq!(
        PathProblem::new(s, g, &[], [0.0, 1.0], q),
        Err(PathError::Handles(0))
    );
}

#[test]
fn invalid_vectors_cost_infinity() {
    let sut = paper_static(PathParams::default());
    for z in [
        vec![1.0; 5],
        vec![1.0; 7],
        vec![f64::NAN; 6],
        vec![0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0],
    ] {
        assert_eq!(sut.cost(&z), f64::INFINITY);
        let e = sut.evaluate(&z);
        assert_eq!(e.cost, f64::INFINITY);
        assert!(!e.feasible && !e.collision_free);
    }
    let mut out = vec![Point2::default()];
    sut.samples_into(&[1.0], &mut out);
    assert!(out.is_empty());
}

#[test]
fn objective_reports_dimension_and_bounds() {
    let sut = paper_static(PathParams {
        handles: 4,
        ..PathParams::default()
    });
    assert_eq!((Objective::dim(&sut), sut.dim()), (8, 8));
    assert_eq!((sut.lower(7), sut.upper(0)), (-10.0, 10.0));
    assert_eq!(sut.bounds(), [-10.0, 10.0]);
    assert_eq!(sut.straight_line().len(), 8);
}

#[test]
fn fit_recovers_handles_of_a_spline_route() {
    // The samples of a spline are matched exactly by its own handles when the route is that
    // spline's polyline (arc-length resampling is then close to the parameter sampling only
    // if speed is uniform, so use the straight line, whose speed is constant).
    let sut = paper_static(PathParams::default());
    let z = sut.fit(&[sut.start(), sut.goal()]);
    for (a, b) in z.iter().zip(sut.straight_line()) {
        assert!((a - b).abs() < 1e-12, "{z:?}");
    }
    // A detour route: the fit follows it (length close to the route's), stays in bounds.
    let route = [sut.start(), Point2::new(0.0, 6.0), sut.goal()];
    let z = sut.fit(&route);
    let e = sut.evaluate(&z);
    assert!((e.length - 10.0).abs() < 0.5, "{}", e.length);
    assert!(z.iter().all(|v| (-10.0..=10.0).contains(v)));
    assert_eq!(sut.fit(&[]), sut.straight_line());
}

#[test]
fn fit_is_clamped_to_bounds() {
    let sut = PathProblem::new(
        Point2::new(0.0, 0.0),
        Point2::new(1.0, 0.0),
        &[],
        [-0.5, 1.5],
        PathParams::default(),
    )
    .unwrap();
    let z = sut.fit(&[
        Point2::new(0.0, 0.0),
        Point2::new(0.5, 30.0),
        Point2::new(1.0, 0.0),
    ]);
    assert!(z.iter().all(|v| (-0.5..=1.5).contains(v)));
    assert_eq!(z[4], 1.5);
}

proptest! {
    #[test]
    fn fast_cost_equals_evaluate(z in prop::collection::vec(-12.0f64..12.0, 6), clearance in 0.0f64..0.5) {
        let sut = paper_static(PathParams { clearance, ..PathParams::default() });
        let (fast, full) = (sut.cost(&z), sut.evaluate(&z));
        prop_assert!(rel(fast, full.cost) <= 1e-12, "{} vs {}", fast, full.cost);
        prop_assert!(full.duration >= full.length / 0.5);
        prop_assert_eq!(full.feasible, full.violation == 0.0);
    }

    #[test]
    fn fast_cost_equals_evaluate_for_other_sizes(
        handles in 1usize..8, samples in 2usize..300, z in prop::collection::vec(-12.0f64..12.0, 16),
    ) {
        let sut = paper_static(PathParams { handles, samples, ..PathParams::default() });
        let z = &z[..2 * handles];
        let (fast, full) = (sut.cost(z), sut.evaluate(z));
        prop_assert!(rel(fast, full.cost) <= 1e-12, "{} vs {}", fast, full.cost);
    }

    #[test]
    fn cost_is_never_nan(z in prop::collection::vec(prop::num::f64::ANY, 6)) {
        let sut = paper_static(PathParams::default());
        let c = sut.cost(&z);
        prop_assert!(!c.is_nan() && c >= 0.0);
        prop_assert!(!sut.evaluate(&z).cost.is_nan());
    }
}
