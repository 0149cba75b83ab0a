//! The exact shortest path is a lower bound: no collision-free path that any optimizer
//! returns, in either variant, is ever shorter (SPEC §8).

use ipc_types::{Disc, Point2};
use planner::optim::{Algorithm, Budget};
use planner::plan::{Planner, PlannerConfig, Variant, World};
use proptest::prelude::*;

fn scene() -> impl Strategy<Value = (Point2, Point2, Vec<Disc>)> {
    let disc = (-6.0..6.0f64, -6.0..6.0f64, 0.3..2.0f64).prop_map(|(x, y, r)| Disc::new(x, y, r));
    (
        (-9.0..-6.0f64, -9.0..9.0f64),
        (6.0..9.0f64, -9.0..9.0f64),
        prop::collection::vec(disc, 0..7),
    )
        .prop_map(|((sx, sy), (gx, gy), discs)| (Point2::new(sx, sy), Point2::new(gx, gy), discs))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn no_optimizer_beats_the_exact_shortest_path((start, goal, discs) in scene(), seed in 0u64..1000) {
        let world = World { start, goal, obstacles: &discs };
        let runs = Algorithm::ALL
            .iter()
            .map(|&a| (a, Variant::Paper))
            .chain([(Algorithm::HhoAvoa, Variant::Refined)]);
        for (algorithm, variant) in runs {
            let cfg = PlannerConfig { algorithm, variant, agents: 20, warm_start: false, ..PlannerConfig::default() };
            let plan = Planner::new(cfg, seed).unwrap().plan(&world, Budget::Evaluations(1_500)).unwrap();
            if plan.eval.collision_free {
                let exact = plan.exact_length.expect("a collision-free path exists, so the exact one does");
                prop_assert!(
                    plan.eval.length >= exact - 1e-9,
                    "{algorithm} {variant}: length {} < exact {exact}", plan.eval.length
                );
            }
        }
    }
}
