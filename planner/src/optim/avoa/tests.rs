//! Tests of AVOA's phases and memories.

use super::*;
use crate::optim::testfns::Sphere;
use rand::SeedableRng;

#[test]
fn roulette_follows_bv1_with_probability_alpha() {
    let mut bv = BestVultures::default();
    bv.reset(1);
    bv.bv1[0] = 1.0;
    let mut rng = Rng::seed_from_u64(4);
    let hits = (0..20_000)
        .filter(|_| bv.select(0.8, &mut rng)[0] == 1.0)
        .count();
    assert!((hits as f64 / 20_000.0 - 0.8).abs() < 0.01, "{hits}"); // sd 0.003
}

#[test]
fn bv2_is_a_memory_without_demotion() {
    let mut bv = BestVultures::default();
    bv.reset(1);
    for c in [5.0, 4.0, 3.0] {
        bv.offer(&[c], c); // strictly improving sweep: BV2 never set
    }
    assert_eq!(
        (bv.f1, bv.bv1[0], bv.f2, bv.bv2[0]),
        (3.0, 3.0, f64::INFINITY, 0.0)
    );
    bv.offer(&[4.5], 4.5);
    bv.offer(&[3.3], 3.0); // ties BV1: neither
    bv.offer(&[2.0], 2.0); // new BV1, the old one is not pushed down
    assert_eq!((bv.f1, bv.f2, bv.bv2[0]), (2.0, 4.5, 4.5));
}

fn exploring_share(tau: f64) -> f64 {
    let mut rng = Rng::seed_from_u64(9);
    let n =
        (0..20_000).filter(|_| satiation(starvation(tau, 2.5, &mut rng), &mut rng).abs() >= 1.0);
    n.count() as f64 / 20_000.0
}

#[test]
fn satiation_explores_early_and_never_late() {
    // tau = 0: a = 0, P1 = 2r + 1, P(|F| >= 1) = E[1 - 1/(2r+1)] = 1 - ln(3)/2.
    assert!((exploring_share(0.0) - (1.0 - 3f64.ln() / 2.0)).abs() < 0.012);
    // tau >= 0.9: |P1| <= 3 (1 - tau) + 2 |sin^2.5 + cos - 1| <= 0.56 < 1.
    assert_eq!(exploring_share(0.9), 0.0);
    assert_eq!(exploring_share(0.99), 0.0);
}

#[test]
fn accumulation_division_by_zero_is_guarded() {
    let f = Sphere::new(2);
    let mut s = Swarm::new(&f, 1);
    let mut bv = BestVultures::default();
    bv.reset(2);
    bv.bv1.copy_from_slice(&[4.0, 0.0]);
    bv.bv2.copy_from_slice(&[4.0, 0.0]);
    s.row_mut(0).copy_from_slice(&[2.0, 0.0]); // 4 - 2^2 = 0 -> -inf; 0/0 -> NaN
    s.scratch.prev.copy_from_slice(&[7.0, 7.0]);
    accumulation(&mut s, 0, &bv, 0.3);
    assert!(s.row(0)[0] == f64::NEG_INFINITY && s.row(0)[1].is_nan());
    guard_non_finite(&mut s, 0);
    assert_eq!(s.row(0), [-100.0, 7.0]);
}
