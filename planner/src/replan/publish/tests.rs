//! Message building and status rules, on real plans and on hand-made ones.

use std::time::Duration;

use ipc_types::{ALGORITHM_EXACT, MAX_OBSTACLES, MessageErrorKind, algorithm_name};

use super::*;
use crate::optim::Budget;
use crate::path::{PathEval, PathParams};
use crate::plan::{Planner, PlannerConfig};

const CLEARANCE: f64 = 0.3;

fn paper_static() -> Vec<Disc> {
    vec![
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ]
}

fn world(obstacles: &[Disc]) -> World<'_> {
    World {
        start: Point2::new(0.0, 2.0),
        goal: Point2::new(6.0, 6.0),
        obstacles,
    }
}

fn plan_on(world: &World<'_>) -> Plan {
    let cfg = PlannerConfig {
        path: PathParams {
            clearance: CLEARANCE,
            ..PathParams::default()
        },
        ..PlannerConfig::default()
    };
    let mut planner = Planner::new(cfg, 7).unwrap();
    planner.plan(world, Budget::Iterations(30)).unwrap()
}

/// A plan whose evaluation claims everything is fine, whatever its waypoints.
fn claimed_plan(waypoints: Vec<Point2>) -> Plan {
    Plan {
        z: vec![0.0; 6],
        eval: PathEval {
            cost: 1.0,
            length: 1.0,
            violation: 0.0,
            duration: 2.0,
            min_clearance: 1.0,
            feasible: true,
            collision_free: true,
        },
        waypoints,
        exact_length: Some(1.0),
        evals: 10,
        iterations: 1,
        elapsed: Duration::from_millis(1),
        convergence: Vec::new(),
        shortfall: None,
    }
}

fn line(from: Point2, to: Point2, n: usize) -> Vec<Point2> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            Point2::new(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y))
        })
        .collect()
}

fn provenance() -> Provenance {
    Provenance {
        obstacles: Header {
            seq: 11,
            stamp_ns: 1_000,
        },
        state: Some(Header {
            seq: 42,
            stamp_ns: 1_200,
        }),
        goal_seq: 3,
    }
}

const TIMING: Timing = Timing {
    planning_ns: 48_000_000,
    budget_ns: 50_000_000,
};

const HEADER: Header = Header {
    seq: 5,
    stamp_ns: 2_000,
};

#[test]
fn message_from_a_plan_carries_its_inputs_and_facts() {
    let obstacles = paper_static();
    let w = world(&obstacles);
    let plan = plan_on(&w);
    let sut = path_message(
        HEADER,
        &plan,
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!(sut.header, HEADER);
    assert_eq!((sut.obstacles_seq, sut.obstacles_stamp_ns), (11, 1_000));
    assert_eq!((sut.state_seq, sut.state_stamp_ns), (42, 1_200));
    assert_eq!(sut.goal_seq, 3);
    assert_eq!((sut.planning_ns, sut.budget_ns), (48_000_000, 50_000_000));
    assert_eq!(
        (sut.evals, sut.iterations),
        (plan.evals, plan.iterations as u64)
    );
    assert_eq!(sut.cost, plan.eval.cost);
    assert_eq!(sut.length_m, plan.eval.length);
    assert_eq!(sut.duration_s, plan.eval.duration);
    assert_eq!(sut.min_clearance_m, plan.eval.min_clearance);
    assert_eq!(algorithm_name(sut.algorithm), Some("HHO-AVOA"));
    assert_eq!(sut.count, 100);
    let points: Vec<Point2> = sut.points().collect();
    assert_eq!(points, plan.waypoints);
    assert_eq!(points[0], w.start);
    assert_eq!(points[99], w.goal);
    assert!(plan.eval.collision_free, "{:?}", plan.eval);
    assert_eq!(sut.status, PATH_OK);
    assert_eq!(sut.validate(HEADER.stamp_ns), Ok(()));
}

#[test]
fn without_a_state_the_path_names_no_state() {
    let plan = claimed_plan(line(Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), 5));
    let w = World {
        start: Point2::new(0.0, 0.0),
        goal: Point2::new(1.0, 0.0),
        obstacles: &[],
    };
    let provenance = Provenance {
        state: None,
        ..provenance()
    };
    let sut = path_message(
        HEADER,
        &plan,
        &w,
        CLEARANCE,
        Algorithm::Gwo,
        &provenance,
        TIMING,
    );
    assert_eq!((sut.state_seq, sut.state_stamp_ns), (NO_SEQ, 0));
    assert_eq!(sut.status, PATH_OK);
    assert_eq!(
        sut.min_clearance_m, 1.0,
        "no obstacles: the plan's own figure"
    );
}

#[test]
fn a_path_through_an_inflated_obstacle_is_never_ok_whatever_the_plan_claims() {
    let obstacles = [Disc::new(0.5, 0.35, 0.2)];
    let w = World {
        start: Point2::new(0.0, 0.0),
        goal: Point2::new(1.0, 0.0),
        obstacles: &obstacles,
    };
    // 0.35 from the centre: outside the disc (r 0.2) but inside it inflated by 0.3.
    let plan = claimed_plan(line(w.start, w.goal, 50));
    let sut = path_message(
        HEADER,
        &plan,
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!(sut.status, PATH_UNSAFE);
    assert!(
        (sut.min_clearance_m - (0.35 - 0.5)).abs() < 1e-12,
        "{}",
        sut.min_clearance_m
    );
    // The same polyline with no inflation is collision-free, hence OK.
    assert_eq!(path_status(&w, 0.0, Some(1.0), &plan.waypoints), PATH_OK);
}

#[test]
fn the_status_needs_two_finite_waypoints() {
    let w = World {
        start: Point2::new(0.0, 0.0),
        goal: Point2::new(1.0, 0.0),
        obstacles: &[],
    };
    assert_eq!(
        path_status(&w, CLEARANCE, Some(1.0), &[w.start]),
        PATH_UNSAFE
    );
    let mut bad = line(w.start, w.goal, 4);
    bad[2].y = f64::NAN;
    assert_eq!(path_status(&w, CLEARANCE, Some(1.0), &bad), PATH_UNSAFE);
    let sut = path_message(
        HEADER,
        &claimed_plan(bad),
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!((sut.status, sut.count), (PATH_UNSAFE, 0));
    assert_eq!(sut.validate(HEADER.stamp_ns), Ok(()));
}

#[test]
fn a_walled_in_goal_is_no_path() {
    // Eight overlapping discs around the goal (6, 6): no way in.
    let ring: Vec<Disc> = (0..8)
        .map(|k| {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            Disc::new(6.0 + 1.5 * a.cos(), 6.0 + 1.5 * a.sin(), 0.7)
        })
        .collect();
    let w = world(&ring);
    let plan = plan_on(&w);
    assert_eq!(plan.exact_length, None);
    let sut = path_message(
        HEADER,
        &plan,
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!(sut.status, PATH_NO_PATH);
    assert_eq!(sut.validate(HEADER.stamp_ns), Ok(()));
}

#[test]
fn a_goal_inside_an_inflated_obstacle_is_no_path() {
    let obstacles = [Disc::new(6.0, 6.25, 0.1)];
    let w = world(&obstacles);
    let plan = claimed_plan(line(w.start, w.goal, 10));
    assert_eq!(
        path_status(&w, CLEARANCE, Some(8.0), &plan.waypoints),
        PATH_NO_PATH
    );
    assert_eq!(path_status(&w, 0.0, Some(8.0), &plan.waypoints), PATH_OK);
}

#[test]
fn a_start_inside_the_margin_may_leave_it_but_not_go_deeper() {
    // The robot sits 0.1 m from an obstacle's boundary: inside the 0.3 m clearance.
    let obstacles = [Disc::new(0.0, 0.9, 0.8)];
    let w = World {
        start: Point2::new(0.0, 0.0),
        goal: Point2::new(4.0, 0.0),
        obstacles: &obstacles,
    };
    let plan = plan_on(&w);
    assert_eq!(
        plan.exact_length, None,
        "the exact solver refuses the start"
    );
    assert_eq!(plan.waypoints.len(), 100, "the planner planned anyway");
    let sut = path_message(
        HEADER,
        &plan,
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!(
        sut.status, PATH_OK,
        "a path out of the margin is followable"
    );
    assert!(sut.min_clearance_m < 0.0);
    // Straight away from the obstacle: never deeper than the start.
    let away = line(w.start, w.goal, 10);
    assert_eq!(path_status(&w, CLEARANCE, None, &away), PATH_OK);
    // Towards the obstacle: deeper into the margin than the start.
    let closer = vec![w.start, Point2::new(0.0, 0.05), Point2::new(4.0, 0.0)];
    assert_eq!(path_status(&w, CLEARANCE, None, &closer), PATH_UNSAFE);
    // A start inside the obstacle itself is never OK.
    let touching = World {
        start: Point2::new(0.0, 0.2),
        ..w
    };
    let away = line(touching.start, touching.goal, 10);
    assert_eq!(path_status(&touching, CLEARANCE, None, &away), PATH_UNSAFE);
}

#[test]
fn waypoints_are_thinned_to_the_capacity_keeping_both_ends() {
    let start = Point2::new(-3.0, 1.0);
    let goal = Point2::new(5.0, 2.0);
    let many = line(start, goal, 1000);
    let sut = fit_waypoints(&many);
    assert_eq!(sut.len(), MAX_WAYPOINTS);
    assert_eq!((sut[0], sut[MAX_WAYPOINTS - 1]), (start, goal));
    assert!(
        sut.windows(2).all(|w| w[1].x > w[0].x),
        "in order, no repeats"
    );
    assert_eq!(
        fit_waypoints(&many[..MAX_WAYPOINTS]),
        &many[..MAX_WAYPOINTS]
    );
    let w = World {
        start,
        goal,
        obstacles: &[],
    };
    let msg = path_message(
        HEADER,
        &claimed_plan(many),
        &w,
        CLEARANCE,
        Algorithm::Sca,
        &provenance(),
        TIMING,
    );
    assert_eq!(msg.count as usize, MAX_WAYPOINTS);
    assert_eq!(msg.points().last(), Some(goal));
    assert_eq!(msg.validate(HEADER.stamp_ns), Ok(()));
}

#[test]
fn failed_and_stale_messages_are_never_ok() {
    let failed = failed_message(HEADER, &provenance(), TIMING);
    assert_eq!(
        (failed.status, failed.algorithm, failed.count),
        (PATH_NO_PATH, ALGORITHM_NONE, 0)
    );
    assert_eq!((failed.obstacles_seq, failed.goal_seq), (11, 3));
    assert_eq!(failed.validate(HEADER.stamp_ns), Ok(()));

    let obstacles = paper_static();
    let w = world(&obstacles);
    let last = path_message(
        HEADER,
        &plan_on(&w),
        &w,
        CLEARANCE,
        Algorithm::HhoAvoa,
        &provenance(),
        TIMING,
    );
    assert_eq!(last.status, PATH_OK);
    let header = Header {
        seq: 6,
        stamp_ns: 9_000,
    };
    let sut = stale_message(&last, header);
    assert_ne!(sut.status, PATH_OK);
    assert_eq!(sut.status, STALE_STATUS);
    assert_eq!(sut.header, header);
    assert_eq!(
        PlannedPath {
            header: last.header,
            status: last.status,
            reason: last.reason,
            ..sut
        },
        last
    );
    assert_eq!(sut.reason, ipc_types::PATH_REASON_STALE);
    assert_eq!(sut.validate(9_000), Ok(()));
}

#[test]
fn algorithm_codes_match_the_wire_names() {
    let names: Vec<_> = Algorithm::ALL
        .iter()
        .map(|a| algorithm_name(algorithm_code(*a)))
        .collect();
    assert_eq!(
        names,
        ["HHO-AVOA", "HHO", "AVOA", "WOA", "GWO", "SCA"].map(Some)
    );
    assert!(
        Algorithm::ALL
            .iter()
            .all(|a| algorithm_code(*a) != ALGORITHM_EXACT)
    );
}

#[test]
fn snapshot_conversion_keeps_valid_discs_and_rejects_invalid_snapshots() {
    let header = Header {
        seq: 1,
        stamp_ns: 100,
    };
    let good = ObstacleSnapshot::from_slice(header, &paper_static()).unwrap();
    assert_eq!(obstacle_discs(&good, 100).unwrap(), paper_static());

    let mut over = good;
    over.count = MAX_OBSTACLES as u32 + 1;
    let mut nan = good;
    nan.obstacles[2].y = f64::NAN;
    let mut flat = good;
    flat.obstacles[1].r = 0.0;
    let mut negative = good;
    negative.obstacles[3].r = -0.5;
    let future = ObstacleSnapshot {
        header: Header {
            seq: 2,
            stamp_ns: 100 + 10 * ipc_types::FUTURE_TOLERANCE_NS,
        },
        ..good
    };
    let cases = [
        (over, MessageErrorKind::CountAboveCapacity),
        (nan, MessageErrorKind::NonFinite),
        (flat, MessageErrorKind::NonPositiveRadius),
        (negative, MessageErrorKind::NonPositiveRadius),
        (future, MessageErrorKind::FutureStamp),
    ];
    for (snapshot, kind) in cases {
        assert_eq!(obstacle_discs(&snapshot, 100).unwrap_err().kind(), kind);
    }
}
