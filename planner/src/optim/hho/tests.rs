//! Tests of HHO's phases and memories.

use super::*;
use crate::optim::testfns::Sphere;
use rand::SeedableRng;

fn exploring_share(tau: f64) -> f64 {
    let (f, mut rng) = (Sphere::new(6), Rng::seed_from_u64(5));
    let (mut s, mut hho) = (Swarm::new(&f, 100), Hho::default());
    (0..100).for_each(|i| s.place_uniform(i, &mut rng));
    hho.init(&mut s, &f, &mut rng);
    s.tau = tau;
    let mut n = 0;
    for _ in 0..50 {
        hho.step(&mut s, &f, &mut rng);
        n += hho.last_explorations();
    }
    n as f64 / 5000.0
}

#[test]
fn no_hawk_explores_once_tau_passes_one_half() {
    // |E| < 2 (1 - tau) <= 1: exploitation only.
    assert_eq!(exploring_share(0.5), 0.0);
    assert_eq!(exploring_share(0.8), 0.0);
    // At tau = 0, |E| = 2 |E0| >= 1 with probability 1/2 (5000 draws: sd 0.007).
    assert!((exploring_share(0.0) - 0.5).abs() < 0.03);
    // At tau = 0.25, P(|E0| >= 2/3) = 1/3.
    assert!((exploring_share(0.25) - 1.0 / 3.0).abs() < 0.03);
}

#[test]
fn dives_are_greedy_and_count_their_calls() {
    let (f, mut rng) = (Sphere::new(3), Rng::seed_from_u64(1));
    let mut s = Swarm::new(&f, 2);
    let dive = Dive {
        levy: Levy::new(1.5).unwrap(),
        clamp: false,
    };
    s.row_mut(0).copy_from_slice(&[0.5, 0.0, 0.0]);
    s.evaluate(&f, 0);
    s.scratch.y.copy_from_slice(&[0.1, 0.0, 0.0]); // Y better: taken, one call
    progressive_rapid_dives(&mut s, 0, &dive, &f, &mut rng);
    assert_eq!(
        (s.row(0), s.fx[0], s.eval.evals()),
        (&[0.1, 0.0, 0.0][..], 0.1 * 0.1, 2)
    );
    s.row_mut(1).fill(0.0); // at the optimum: neither Y nor Z can beat it
    s.evaluate(&f, 1);
    s.scratch.y.copy_from_slice(&[3.0, -2.0, 1.0]);
    progressive_rapid_dives(&mut s, 1, &dive, &f, &mut rng);
    assert_eq!((s.row(1), s.eval.evals()), (&[0.0; 3][..], 5));
}

#[test]
fn dives_leave_the_box_only_when_not_clamped() {
    use std::cell::Cell;
    struct Outside(Sphere, Cell<u32>); // counts evaluations outside [-100, 100]
    impl Objective for Outside {
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn lower(&self, j: usize) -> f64 {
            self.0.lower(j)
        }
        fn upper(&self, j: usize) -> f64 {
            self.0.upper(j)
        }
        fn cost(&self, x: &[f64]) -> f64 {
            self.1
                .set(self.1.get() + u32::from(x.iter().any(|v| v.abs() > 100.0)));
            self.0.cost(x)
        }
    }
    for (clamp, outside) in [(false, true), (true, false)] {
        let f = Outside(Sphere::shifted(6, 150.0), Cell::new(0));
        let mut hho = Hho::new(HhoParams {
            clamp_dives: clamp,
            ..HhoParams::default()
        })
        .unwrap();
        let b = crate::optim::Budget::Iterations(30);
        crate::optim::minimize(
            &mut hho,
            &f,
            crate::optim::Init::Uniform,
            20,
            b,
            &mut Rng::seed_from_u64(2),
        );
        assert_eq!(f.1.get() > 0, outside, "clamp_dives = {clamp}");
    }
}
