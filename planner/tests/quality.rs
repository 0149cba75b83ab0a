//! Issue 12: the refined planner never reports a colliding answer as collision-free, answers
//! collision-free whenever the constructive fallback can, and chooses enough handling points
//! for a world that three cannot pass; under a time budget the fallback stops at the deadline
//! (and `FALLBACK_GRACE` past it) and says so (`Shortfall::OutOfTime`).

use std::time::Duration;

use ipc_types::{Disc, Point2};
use planner::optim::{Allowance, Budget, Clock};
use planner::path::{PathParams, min_clearance};
use planner::plan::safe::construct;
use planner::plan::{Handles, Planner, PlannerConfig, Shortfall, Variant, World};
use planner::worlds::{WorldSpec, generate, slalom};
use proptest::prelude::*;

fn config(handles: Handles, n: usize, warm_start: bool) -> PlannerConfig {
    PlannerConfig {
        path: PathParams {
            handles: n,
            ..PathParams::default()
        },
        handles,
        warm_start,
        agents: 40,
        ..PlannerConfig::default()
    }
}

/// From (-9, 0) to (9, 0) among `obstacles`.
fn across(obstacles: &[Disc]) -> World<'_> {
    World {
        start: Point2::new(-9.0, 0.0),
        goal: Point2::new(9.0, 0.0),
        obstacles,
    }
}

#[test]
fn auto_handles_pass_a_slalom_that_three_cannot() {
    let discs = slalom();
    let world = across(&discs);
    // Three handling points cannot follow the route: the constructive fit needs more.
    let (p, _, _) = construct(
        &mut planner::exact::ExactSolver::default(),
        &world,
        &discs,
        [-10.0, 10.0],
        PathParams::default(),
        3,
        f64::INFINITY,
    )
    .expect("a fit exists");
    assert!(p.params().handles > 3, "{}", p.params().handles);
    let auto = Handles::Auto {
        max: planner::plan::handles::AUTO_MAX,
    };
    let plan = Planner::new(config(auto, 3, false), 1)
        .unwrap()
        .plan(&world, Budget::Evaluations(6_000))
        .unwrap();
    assert!(plan.eval.collision_free, "{:?}", plan.eval);
    assert!(plan.handles() > 3, "auto chose {}", plan.handles());
    assert_eq!(plan.shortfall, None);
    let gap = plan.eval.length / plan.exact_length.unwrap() - 1.0;
    assert!(gap < 0.05, "gap {gap}");
}

#[test]
fn the_paper_variant_keeps_three_handles_under_auto() {
    let discs = slalom();
    let world = across(&discs);
    let cfg = PlannerConfig {
        variant: Variant::Paper,
        ..config(Handles::Auto { max: 8 }, 3, false)
    };
    let plan = Planner::new(cfg, 1)
        .unwrap()
        .plan(&world, Budget::Evaluations(2_000))
        .unwrap();
    assert_eq!(plan.handles(), 3);
    if !plan.eval.collision_free {
        assert_eq!(plan.shortfall, Some(Shortfall::PaperVariant));
    }
}

#[test]
fn warm_start_survives_a_change_of_handles() {
    // An open world (three handles do) then the slalom (more are needed) then open again.
    let few = [Disc::new(0.0, 3.0, 1.0)];
    let many = slalom();
    let auto = Handles::Auto { max: 8 };
    let mut planner = Planner::new(config(auto, 3, true), 4).unwrap();
    let mut chosen = Vec::new();
    for obstacles in [&few[..], &many[..], &few[..]] {
        let world = across(obstacles);
        let plan = planner.plan(&world, Budget::Evaluations(6_000)).unwrap();
        assert!(plan.eval.collision_free, "{:?}", plan.eval);
        chosen.push(plan.handles());
    }
    assert_eq!(chosen[0], 3, "{chosen:?}");
    assert!(chosen[1] > 3, "{chosen:?}");
}

#[test]
fn a_walled_in_goal_is_reported_as_no_path() {
    // A ring of overlapping discs around the goal.
    let ring: Vec<Disc> = (0..16)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            Disc::new(5.0 + 2.0 * a.cos(), 2.0 * a.sin(), 0.6)
        })
        .collect();
    let world = World {
        start: Point2::new(-5.0, 0.0),
        goal: Point2::new(5.0, 0.0),
        obstacles: &ring,
    };
    let plan = Planner::new(PlannerConfig::default(), 0)
        .unwrap()
        .plan(&world, Budget::Evaluations(1_000))
        .unwrap();
    assert!(!plan.eval.collision_free);
    assert_eq!(plan.exact_length, None);
    assert_eq!(plan.shortfall, Some(Shortfall::NoPath));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Over random worlds (8-32 discs, overlap on or off): `collision_free` is the exact
    /// polyline clearance of what is returned, and the answer is collision-free whenever
    /// the constructive fallback alone gives one.
    #[test]
    fn no_colliding_answer_when_a_collision_free_one_exists(
        seed in 0u64..1_000_000, overlap in any::<bool>(), dense in any::<bool>(),
        fixed in prop::option::of(1usize..6),
    ) {
        let spec = WorldSpec {
            discs: if dense { [24, 32] } else { [8, 20] },
            overlap,
            ..WorldSpec::default()
        };
        let w = generate(&spec, seed);
        let world = World { start: w.start, goal: w.goal, obstacles: &w.obstacles };
        let cfg = match fixed {
            Some(n) => config(Handles::Fixed, n, false),
            None => config(Handles::Auto { max: 8 }, 3, false),
        };
        let params = cfg.path;
        let plan = Planner::new(cfg, seed).unwrap().plan(&world, Budget::Evaluations(1_500)).unwrap();
        let clear = min_clearance(&plan.waypoints, &w.obstacles) >= 0.0;
        prop_assert_eq!(plan.eval.collision_free, clear);
        prop_assert_eq!(plan.shortfall.is_none(), clear);
        let fallback = construct(
            &mut planner::exact::ExactSolver::default(),
            &world, &w.obstacles, [-10.0, 10.0], params, params.handles, f64::INFINITY,
        );
        if let Some((_, _, e)) = fallback {
            prop_assert!(e.collision_free);
            prop_assert!(clear, "the fallback clears ({}), the answer does not: {:?}", e.min_clearance, plan.eval);
        }
        if plan.exact_length.is_none() {
            prop_assert_eq!(plan.shortfall, if clear { None } else { Some(Shortfall::NoPath) });
        }
    }
}

#[test]
fn a_time_budget_past_its_deadline_stops_the_collision_free_fallback() {
    // Three fixed handling points cannot pass the slalom; only the fallback's fit with more
    // handling points clears it.
    let discs = slalom();
    let world = across(&discs);
    let cfg = config(Handles::Fixed, 3, false);
    let no_fallback = PlannerConfig {
        refined: planner::RefinedOptions {
            collision_free_fallback: false,
            ..cfg.refined.clone()
        },
        ..cfg.clone()
    };
    let plan = |cfg: &PlannerConfig, call: Allowance| {
        Planner::new(cfg.clone(), 1)
            .unwrap()
            .plan_within(&world, call)
            .unwrap()
    };
    let evals = || Allowance::new(Budget::Evaluations(1_000), Clock::start());
    let swarm = plan(&no_fallback, evals());
    assert!(!swarm.eval.collision_free, "{:?}", swarm.eval);
    let full = plan(&cfg, evals());
    assert!(full.eval.collision_free, "{:?}", full.eval);
    assert_eq!(full.shortfall, None);
    // A clock started 5 ms ago and a 1 ms budget: the deadline and the fallback's 1 ms of
    // grace have passed before the call, so the fallback must not run.
    let clock = Clock::start();
    std::thread::sleep(Duration::from_millis(5));
    let late = plan(
        &cfg,
        Allowance::from_start(Budget::Time(Duration::from_millis(1)), clock),
    );
    assert!(!late.eval.collision_free, "{:?}", late.eval);
    assert_eq!(late.shortfall, Some(Shortfall::OutOfTime));
}
