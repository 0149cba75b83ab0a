//! The planner on paper-static: quality, determinism, warm start, the variants.

use super::*;

const STATIC: [Disc; 4] = [
    Disc::new(2.5, 0.0, 1.0),
    Disc::new(4.0, 4.4, 1.5),
    Disc::new(7.0, 2.0, 1.2),
    Disc::new(1.0, 3.0, 0.8),
];
/// The exact shortest path of paper-static (SPEC §2).
const EXACT: f64 = 7.968500928920221;

fn world() -> World<'static> {
    World {
        start: Point2::new(0.0, 2.0),
        goal: Point2::new(6.0, 6.0),
        obstacles: &STATIC,
    }
}

fn planner(variant: Variant, seed: u64) -> Planner {
    let cfg = PlannerConfig {
        variant,
        warm_start: false,
        ..PlannerConfig::default()
    };
    Planner::new(cfg, seed).unwrap()
}

#[test]
fn planner_refined_is_within_one_percent_of_exact() {
    let mut gaps: Vec<f64> = (0..5)
        .map(|seed| {
            let plan = planner(Variant::Refined, seed)
                .plan(&world(), Budget::Evaluations(5_000))
                .unwrap();
            assert!(plan.eval.collision_free, "seed {seed} not collision-free");
            assert!(plan.eval.length >= EXACT, "shorter than the exact optimum");
            plan.eval.length / EXACT - 1.0
        })
        .collect();
    gaps.sort_by(f64::total_cmp);
    assert!(gaps[2] < 0.01, "median gap {:.4}", gaps[2]);
}

#[test]
fn planner_same_seed_same_plan_under_evaluation_budget() {
    let run = |seed| {
        planner(Variant::Refined, seed)
            .plan(&world(), Budget::Evaluations(3_000))
            .unwrap()
    };
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!(a.z, b.z);
    assert_eq!(a.evals, b.evals);
    assert_ne!(a.z, c.z);
}

#[test]
fn planner_warm_start_never_worsens_cost() {
    for variant in [Variant::Paper, Variant::Refined] {
        let cfg = PlannerConfig {
            variant,
            ..PlannerConfig::default()
        };
        let mut sut = Planner::new(cfg, 1).unwrap();
        let mut last = f64::INFINITY;
        for _ in 0..4 {
            let plan = sut.plan(&world(), Budget::Evaluations(1_500)).unwrap();
            assert!(
                plan.eval.cost <= last + 1e-12,
                "{variant}: {} > {last}",
                plan.eval.cost
            );
            last = plan.eval.cost;
        }
    }
}

#[test]
fn planner_refined_with_every_option_off_is_the_paper_variant() {
    let off = RefinedOptions {
        seed_exact_routes: false,
        seed_straight_line: false,
        local_refine: false,
        safety_margin: 0.0,
        collision_free_fallback: false,
        ..RefinedOptions::default()
    };
    let mk = |variant, refined| {
        let cfg = PlannerConfig {
            variant,
            warm_start: false,
            refined,
            handles: Handles::Fixed,
            ..PlannerConfig::default()
        };
        Planner::new(cfg, 9)
            .unwrap()
            .plan(&world(), Budget::Iterations(20))
            .unwrap()
    };
    let paper = mk(Variant::Paper, RefinedOptions::default());
    let refined_off = mk(Variant::Refined, off);
    assert_eq!(paper.z, refined_off.z);
    assert_eq!(paper.evals, refined_off.evals);
}

#[test]
fn planner_rejects_bad_configuration() {
    let bad = |cfg: PlannerConfig| Planner::new(cfg, 0).is_err();
    assert!(bad(PlannerConfig {
        agents: 3,
        ..PlannerConfig::default()
    }));
    let mut cfg = PlannerConfig::default();
    cfg.refined.refine_share = 1.0;
    assert!(bad(cfg));
    let mut cfg = PlannerConfig::default();
    cfg.refined.safety_margin = f64::NAN;
    assert!(bad(cfg));
}

#[test]
fn planner_reports_exact_length_and_no_path() {
    let plan = planner(Variant::Paper, 0)
        .plan(&world(), Budget::Iterations(3))
        .unwrap();
    assert!((plan.exact_length.unwrap() - EXACT).abs() < 1e-9);
    // A goal walled in by a ring of overlapping discs has no exact path.
    let ring: Vec<Disc> = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 12.0;
            Disc::new(5.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin(), 0.7)
        })
        .collect();
    let walled = World {
        start: Point2::new(0.0, 0.0),
        goal: Point2::new(5.0, 5.0),
        obstacles: &ring,
    };
    let plan = planner(Variant::Refined, 0)
        .plan(&walled, Budget::Iterations(3))
        .unwrap();
    assert_eq!(plan.exact_length, None);
    assert!(!plan.eval.collision_free);
}

#[test]
fn a_narrow_gap_on_the_exact_route_is_not_driven_round() {
    // Two discs leave a 0.2 m gap (0.1 m at the 0.05 m clearance) on the exact route, which
    // bends through it; two handling points cannot thread it, and the swarm alone answers
    // with the long way round on most seeds. The detour check answers with the exact route
    // fitted with more handling points, collision-free, on every seed.
    const GAP: [Disc; 2] = [Disc::new(0.0, 1.3, 1.2), Disc::new(0.0, -1.3, 1.2)];
    let world = World {
        start: Point2::new(-2.0, 1.5),
        goal: Point2::new(2.0, -1.5),
        obstacles: &GAP,
    };
    let run = |detour_check: bool, seed: u64| {
        let mut cfg = PlannerConfig {
            warm_start: false,
            ..PlannerConfig::default()
        };
        cfg.path.clearance = 0.05;
        cfg.path.handles = 2;
        cfg.handles = Handles::Fixed;
        cfg.refined.detour_check = detour_check;
        Planner::new(cfg, seed)
            .unwrap()
            .plan(&world, Budget::Evaluations(400))
            .unwrap()
    };
    let mut helped = 0;
    for seed in 0..8 {
        let (with, without) = (run(true, seed), run(false, seed));
        let exact = with.exact_length.expect("the gap is open");
        assert!(with.eval.collision_free, "seed {seed}");
        assert!(
            !safe::is_detour(with.eval.length, exact),
            "seed {seed}: {} against the exact {exact}",
            with.eval.length
        );
        helped += usize::from(safe::is_detour(without.eval.length, exact));
    }
    assert!(
        helped > 0,
        "the swarm alone always found the gap: no case for the check"
    );
}
