//! The foresight yardstick checked from outside the search: the trip it answers for a real
//! trial of `paper-dynamic` is replayed against the trial's obstacle field millisecond by
//! millisecond (contact-free at the clearance, no faster than the robot, from the start to
//! the goal), and it is no longer than what the study's own closed loop drives there.

use std::path::Path;

use ipc_types::Point2;
use ipc_types::scenario::Scenario;
use planner::optim::Budget;
use planner::plan::PlannerConfig;
use robot_sim::SimParams;
use study::hindsight::{Lattice, Search, TrialWorld};
use study::montecarlo::DynamicParams;
use study::montecarlo::config::Contender;
use study::montecarlo::dynamic_trial::run_dynamic;
use study::montecarlo::static_trial::TrialSetup;

const K: u64 = 0;

#[test]
fn the_foresight_trip_of_a_real_trial_is_contact_free_feasible_and_a_bound_on_the_loop() {
    let scn = Scenario::load(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/paper-dynamic.toml"),
    )
    .expect("the scenario loads");
    let params = DynamicParams::default();
    let follower = SimParams::default().follower;
    let world = TrialWorld::new(&scn, K, params.clearance, params.time_limit_s).expect("trial 0");
    let (start, goal, frames, period_s) = (world.start, world.goal, &world.frames, world.period_s);
    let lattice = Lattice::default();
    let q = world.query(
        follower.cruise_speed,
        follower.goal_tolerance,
        params.clearance,
        params.time_limit_s,
        2.0,
    );
    let mut search = Search::default();
    let trip = search
        .shortest_trip(&q, lattice)
        .expect("a valid query")
        .expect("trial 0 has a trip");
    let route = search.route();

    // From the start (snapped) at 0 s to the goal, in time.
    let (first, last) = (route[0], route[route.len() - 1]);
    assert!(first.t_s == 0.0 && first.p.dist(start) <= lattice.h / 2f64.sqrt() + 1e-12);
    assert!(last.p.dist(goal) <= follower.goal_tolerance + 1e-12);
    assert!(last.t_s <= params.time_limit_s && (last.t_s - trip.arrival_s).abs() < 1e-9);

    // Every leg no faster than the robot; the legs add up to the length.
    let mut length = 0.0;
    for leg in route.windows(2) {
        let (a, b) = (leg[0], leg[1]);
        let dt = b.t_s - a.t_s;
        assert!(dt > 0.0, "{leg:?}");
        assert!(
            a.p.dist(b.p) <= follower.cruise_speed * dt + 1e-9,
            "too fast: {leg:?}"
        );
        length += a.p.dist(b.p);
    }
    assert!(
        (length - trip.length).abs() < 1e-3,
        "{length} vs {}",
        trip.length
    );

    // Clear of every obstacle at every millisecond, against the frame of that period (both
    // frames at a period's boundary, where the obstacles jump).
    let mut worst = f64::INFINITY;
    for leg in route.windows(2) {
        let (a, b) = (leg[0], leg[1]);
        let steps = ((b.t_s - a.t_s) * 1000.0).round() as usize;
        for s in 0..=steps {
            let u = s as f64 / steps as f64;
            let p = Point2::new(a.p.x + (b.p.x - a.p.x) * u, a.p.y + (b.p.y - a.p.y) * u);
            let t = a.t_s + (b.t_s - a.t_s) * u;
            let j = (t / period_s + 1e-9).floor() as usize;
            let mut seen = vec![j.min(frames.len() - 1)];
            if (t / period_s - (t / period_s).round()).abs() < 1e-9 && j > 0 {
                seen.push(j - 1);
            }
            for f in seen {
                for disc in &frames[f] {
                    worst = worst.min(p.dist(disc.centre()) - disc.r);
                }
            }
        }
    }
    assert!(
        worst >= params.clearance - 1e-9,
        "came within {worst} m of an edge"
    );

    // The study's own closed loop on the same trial drives no shorter (beyond the lattice's
    // cost, measured below 0.7 %).
    let setup = TrialSetup {
        scenario: &scn,
        contender: Contender::Refined,
        budget: Budget::Evaluations(study::montecarlo::DEFAULT_REPLAN_EVALS),
        agents: PlannerConfig::default().agents,
        keep_figure: false,
    };
    let run = run_dynamic(&setup, K as usize, &params)
        .expect("the trial runs")
        .record;
    assert_eq!(run.reached, Some(true));
    assert!(
        trip.length <= run.length * 1.007,
        "foresight {} m against the loop's {} m",
        trip.length,
        run.length
    );
}
