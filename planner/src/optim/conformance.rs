//! The contract every optimizer keeps, written once and instantiated for all six at the
//! bottom, one line each.

use std::time::Duration;

use rand::SeedableRng;

use super::testfns::{Rastrigin, Sphere};
use super::*;

type Make<'a> = &'a dyn Fn() -> Box<dyn Optimizer>;

fn run(make: Make, f: &dyn Objective, init: Init, n: usize, budget: Budget, seed: u64) -> Outcome {
    minimize(
        &mut *make(),
        f,
        init,
        n,
        budget,
        &mut Rng::seed_from_u64(seed),
    )
}

/// After every step every agent and the best lie in the box, also when the unconstrained
/// optimum lies outside it (shifted sphere, optimum at 150 on a box [-100, 100]).
pub(crate) fn bounds_kept(make: Make) {
    let f = Sphere::shifted(6, 150.0);
    let mut steps = 0;
    let mut check = |s: &Swarm| {
        for i in 0..s.n {
            assert!(
                s.eval.contains(s.row(i)),
                "step {}: agent {i} at {:?}",
                s.t,
                s.row(i)
            );
        }
        assert!(
            s.eval.contains(s.eval.best_x()),
            "best outside at step {}",
            s.t
        );
        steps += 1;
    };
    let mut opt = make();
    let b = Allowance::new(Budget::Iterations(60), Clock::start());
    let out = minimize_observed(
        &mut *opt,
        &f,
        Init::Uniform,
        20,
        b,
        &mut Rng::seed_from_u64(1),
        &mut check,
    );
    assert_eq!(steps, 60);
    assert!(
        out.population
            .iter()
            .all(|x| x.iter().all(|v| (-100.0..=100.0).contains(v)))
    );
}

/// The best cost never rises, the curve agrees with the outcome, and the reported best
/// is a real evaluation of the reported point.
pub(crate) fn best_never_rises(make: Make) {
    let f = Rastrigin::new(6);
    let mut last = f64::INFINITY;
    let mut check = |s: &Swarm| {
        assert!(s.eval.best_f() <= last, "best rose at step {}", s.t);
        last = s.eval.best_f();
    };
    let mut opt = make();
    let b = Allowance::new(Budget::Iterations(80), Clock::start());
    let out = minimize_observed(
        &mut *opt,
        &f,
        Init::Uniform,
        30,
        b,
        &mut Rng::seed_from_u64(2),
        &mut check,
    );
    let c = &out.convergence;
    assert!(
        c.windows(2)
            .all(|w| w[1].best <= w[0].best && w[1].evals > w[0].evals)
    );
    assert!(c.windows(2).all(|w| w[1].elapsed_ms >= w[0].elapsed_ms));
    assert_eq!(
        c.last().map(|p| (p.best, p.evals)),
        Some((out.best_f, out.evals))
    );
    assert_eq!(f.cost(&out.best_x), out.best_f);
    assert!(out.best_f < c[0].best, "no progress in 80 iterations");
}

fn bits(o: &Outcome) -> (Vec<u64>, u64, u64, usize, Vec<u64>) {
    let pop = o.population.iter().flatten().map(|v| v.to_bits()).collect();
    (
        o.best_x.iter().map(|v| v.to_bits()).collect(),
        o.best_f.to_bits(),
        o.evals,
        o.iterations,
        pop,
    )
}

/// Same seed and same iteration or evaluation budget: the same bits. Different seeds differ.
pub(crate) fn reproducible(make: Make) {
    let f = Rastrigin::new(6);
    for b in [Budget::Iterations(40), Budget::Evaluations(1500)] {
        let (a, c) = (
            run(make, &f, Init::Uniform, 20, b, 7),
            run(make, &f, Init::Uniform, 20, b, 7),
        );
        assert_eq!(bits(&a), bits(&c), "{b:?}");
    }
    let b = Budget::Iterations(40);
    let (a, c) = (
        run(make, &f, Init::Uniform, 20, b, 1),
        run(make, &f, Init::Uniform, 20, b, 2),
    );
    assert_ne!(bits(&a).0, bits(&c).0);
}

/// 10-D sphere, 30 agents, 300 iterations: best below `tol`.
pub(crate) fn solves_sphere(make: Make, tol: f64) {
    let out = run(
        make,
        &Sphere::new(10),
        Init::Uniform,
        30,
        Budget::Iterations(300),
        5,
    );
    assert!(out.best_f < tol, "best {} >= tol {tol}", out.best_f);
}

/// A run warm-started from a previous outcome's population is never worse than it, even
/// after one iteration, and the population handed back carries the best as agent 0.
pub(crate) fn warm_start_never_worse(make: Make) {
    let f = Rastrigin::new(6);
    let first = run(make, &f, Init::Uniform, 20, Budget::Iterations(15), 3);
    assert_eq!(first.population[0], first.best_x);
    assert_eq!(first.population.len(), 20);
    for (t, seed) in [(1, 4), (10, 5)] {
        let next = run(
            make,
            &f,
            Init::Population(&first.population),
            20,
            Budget::Iterations(t),
            seed,
        );
        assert!(
            next.best_f <= first.best_f,
            "{} > {}",
            next.best_f,
            first.best_f
        );
    }
}

/// Iteration budgets are exact; evaluation and time budgets are overshot by at most one
/// iteration, and the run stopped at the first check after the budget was used.
pub(crate) fn stops_within_budget(make: Make) {
    let f = Sphere::new(6);
    let out = run(make, &f, Init::Uniform, 20, Budget::Iterations(17), 0);
    assert_eq!(
        (out.iterations, out.convergence.len(), out.stop),
        (17, 17, StopReason::Iterations)
    );

    let out = run(make, &f, Init::Uniform, 20, Budget::Evaluations(1000), 0);
    let c = &out.convergence;
    let before_last = if c.len() >= 2 {
        c[c.len() - 2].evals
    } else {
        0
    };
    assert_eq!(out.stop, StopReason::Evaluations);
    assert!(
        out.evals >= 1000 && before_last < 1000,
        "{} {before_last}",
        out.evals
    );
    assert!(
        out.evals - before_last <= 3 * 20,
        "one iteration costs at most 3N calls"
    );

    let budget = Duration::from_millis(30);
    let out = run(make, &f, Init::Uniform, 20, Budget::Time(budget), 0);
    let c = &out.convergence;
    assert_eq!(out.stop, StopReason::Time);
    assert!(
        out.elapsed >= budget && out.elapsed < budget + Duration::from_secs(2),
        "{:?}",
        out.elapsed
    );
    assert!(c.len() < 2 || c[c.len() - 2].elapsed_ms < 30.0);
}

macro_rules! conformance {
    ($module:ident, $make:expr, sphere_tol = $tol:expr) => {
        mod $module {
            use super::*;
            fn make() -> Box<dyn Optimizer> {
                Box::new($make)
            }
            #[test]
            fn bounds_kept() {
                super::bounds_kept(&make)
            }
            #[test]
            fn best_never_rises() {
                super::best_never_rises(&make)
            }
            #[test]
            fn reproducible() {
                super::reproducible(&make)
            }
            #[test]
            fn solves_sphere() {
                super::solves_sphere(&make, $tol)
            }
            #[test]
            fn warm_start_never_worse() {
                super::warm_start_never_worse(&make)
            }
            #[test]
            fn stops_within_budget() {
                super::stops_within_budget(&make)
            }
            #[test]
            fn is_send() {
                fn send<T: Send>(_: &T) {}
                send(&$make)
            }
        }
    };
}

// Sphere tolerances (seed 5, 30 agents, 300 iterations): the worst best cost over seeds 0..20
// measured in release was hybrid 7.5e-41, HHO 3.2e-59, AVOA 1.2e-169, WOA 9.1e-43,
// GWO 6.1e-32, SCA 9.8e-5. Each tolerance sits >= 10 orders of magnitude above that worst case
// (SCA, whose amplitude decays linearly and converges far more slowly: 100x), so it flags a
// broken operator, not an unlucky seed. The sphere's optimum is the origin, which these
// methods are known to favour; on a sphere shifted to 37.3 the same budget gives medians of
// 2e-1 (hybrid), 3e-2 (HHO), 2e-7 (AVOA), 5 (WOA), 5e-2 (GWO), 2e3 (SCA).
conformance!(hybrid, HhoAvoa::default(), sphere_tol = 1e-30);
conformance!(hho, Hho::default(), sphere_tol = 1e-40);
conformance!(
    hho_clamped_dives,
    Hho::new(HhoParams {
        clamp_dives: true,
        ..HhoParams::default()
    })
    .unwrap(),
    sphere_tol = 1e-40
);
conformance!(avoa, Avoa::default(), sphere_tol = 1e-100);
conformance!(woa, Woa::default(), sphere_tol = 1e-30);
conformance!(gwo, Gwo::default(), sphere_tol = 1e-20);
conformance!(sca, Sca::default(), sphere_tol = 1e-2);
