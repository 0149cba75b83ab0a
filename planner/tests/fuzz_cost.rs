//! Property tests over random worlds: random decision vectors (NaN, ±inf, huge, the wrong
//! length) into the path cost of random worlds (0 to 64 obstacles, tiny and huge radii,
//! start = goal, endpoints out of bounds or inside obstacles, extreme `mu` and clearance):
//! never NaN, never negative; and `Planner::plan` on such worlds with every optimizer and
//! both variants: never panics, never reports a NaN, stays within its evaluation budget
//! (plus one swarm iteration) and within a wall-time bound (no hang).
//!
//! Complements `src/path/tests.rs` (`cost_is_never_nan` on the paper's static world).

use std::time::Duration;

use ipc_types::{Disc, Point2};
use planner::optim::{Algorithm, Budget, Objective};
use planner::path::{PathParams, PathProblem};
use planner::plan::{Planner, PlannerConfig, Variant, World};
use proptest::prelude::*;

const BOUNDS: [f64; 2] = [-10.0, 10.0];

/// A point: mostly in the bounds, sometimes far out.
fn point() -> impl Strategy<Value = Point2> {
    let coord = prop_oneof![8 => -10.0..10.0f64, 1 => -1e6..1e6f64];
    (coord.clone(), coord).prop_map(|(x, y)| Point2::new(x, y))
}

/// A disc with an ordinary, a tiny or a huge radius.
fn disc() -> impl Strategy<Value = Disc> {
    let r = prop_oneof![
        8 => 0.05..3.0f64,
        1 => Just(1e-12),
        1 => 1e-6..1e-3f64,
        1 => 5.0..100.0f64,
    ];
    (-12.0..12.0f64, -12.0..12.0f64, r).prop_map(|(x, y, r)| Disc::new(x, y, r))
}

/// Start, goal (sometimes the start itself, sometimes inside the first disc), obstacles.
fn world(max_obstacles: usize) -> impl Strategy<Value = (Point2, Point2, Vec<Disc>)> {
    (
        point(),
        point(),
        prop::collection::vec(disc(), 0..=max_obstacles),
        0u8..4,
    )
        .prop_map(|(start, goal, discs, shape)| {
            let goal = match (shape, discs.first()) {
                (0, _) => start,
                (1, Some(d)) => d.centre(),
                _ => goal,
            };
            (start, goal, discs)
        })
}

fn params() -> impl Strategy<Value = PathParams> {
    (
        1usize..=8,
        2usize..=200,
        prop_oneof![Just(0.0), Just(1000.0), Just(1e12), 0.0..1e4f64],
        prop_oneof![Just(0.0), 0.0..1.0f64, Just(50.0)],
    )
        .prop_map(|(handles, samples, mu, clearance)| PathParams {
            handles,
            samples,
            mu,
            clearance,
            ..PathParams::default()
        })
}

/// A decision vector of the right length (usually) with some hostile entries.
fn decision(dim: usize) -> impl Strategy<Value = Vec<f64>> {
    let v = prop_oneof![
        8 => -12.0..12.0f64,
        1 => prop::num::f64::ANY,
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::MAX), Just(-1e300)],
    ];
    let len = prop_oneof![8 => Just(dim), 1 => 0..2 * dim + 2];
    len.prop_flat_map(move |n| prop::collection::vec(v.clone(), n))
}

fn algorithm() -> impl Strategy<Value = Algorithm> {
    prop::sample::select(Algorithm::ALL.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn cost_of_random_vectors_in_random_worlds_is_never_nan(
        (start, goal, discs) in world(64),
        params in params(),
        seed_z in decision(16),
    ) {
        let sut = PathProblem::new(start, goal, &discs, BOUNDS, params).expect("valid inputs");
        // The right length most of the time: the first 2n entries when there are enough.
        let z = if seed_z.len() >= sut.dim() { &seed_z[..sut.dim()] } else { &seed_z[..] };
        let cost = sut.cost(z);
        prop_assert!(!cost.is_nan() && cost >= 0.0, "cost {}", cost);
        let eval = sut.evaluate(z);
        prop_assert!(!eval.cost.is_nan() && eval.cost >= 0.0, "{:?}", eval);
        prop_assert!(!eval.length.is_nan() && !eval.duration.is_nan(), "{:?}", eval);
        prop_assert!(!eval.violation.is_nan() && !eval.min_clearance.is_nan(), "{:?}", eval);
        prop_assert_eq!(eval.feasible, eval.violation == 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn plan_on_random_worlds_never_panics_and_keeps_its_evaluation_budget(
        (start, goal, discs) in world(24),
        algorithm in algorithm(),
        refined in any::<bool>(),
        agents in 4usize..40,
        handles in 1usize..6,
        max_evals in 50u64..4000,
        seed in any::<u64>(),
    ) {
        let cfg = PlannerConfig {
            algorithm,
            variant: if refined { Variant::Refined } else { Variant::Paper },
            agents,
            path: PathParams { handles, clearance: 0.3, ..PathParams::default() },
            bounds: BOUNDS,
            warm_start: true,
            ..PlannerConfig::default()
        };
        let mut sut = Planner::new(cfg, seed).expect("valid config");
        let world = World { start, goal, obstacles: &discs };
        // Twice: the second call warm-starts from the first one's population.
        for _ in 0..2 {
            let plan = sut.plan(&world, Budget::Evaluations(max_evals)).expect("valid world");
            // The swarm stops at the first iteration boundary past its share of the budget;
            // an iteration costs at most 3 evaluations per agent (HHO's dives).
            let allowed = max_evals + 3 * agents as u64 + 2;
            prop_assert!(plan.evals <= allowed, "{} evaluations for a budget of {}", plan.evals, max_evals);
            prop_assert!(plan.elapsed < Duration::from_secs(5), "took {:?}", plan.elapsed);
            let e = plan.eval;
            prop_assert!(!e.cost.is_nan() && !e.length.is_nan() && !e.min_clearance.is_nan(), "{:?}", e);
            // The paper variant keeps n; the refined one chooses n >= the configured one
            // (auto handles, or the collision-free fallback's fit).
            let n = plan.handles();
            if refined {
                prop_assert!((handles..=planner::plan::safe::FALLBACK_MAX_HANDLES).contains(&n), "n = {n}");
            } else {
                prop_assert_eq!(n, handles);
            }
            prop_assert!(plan.z.len() == 2 * n && plan.z.iter().all(|v| v.is_finite()));
            prop_assert!(plan.waypoints.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
            prop_assert!(plan.exact_length.is_none_or(|l| l.is_finite() && l >= 0.0));
        }
    }
}
