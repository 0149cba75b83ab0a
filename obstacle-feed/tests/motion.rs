//! Obstacle motion: bounded, projected, reproducible; extra obstacles.

use ipc_types::{Disc, Point2};
use obstacle_feed::motion::{pull_back, random_step};
use obstacle_feed::{Dynamics, ExtraObstaclesError, ObstacleField, extra_obstacles};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The paper-dynamic homes.
fn homes() -> Vec<Disc> {
    vec![
        Disc::new(-2.0, -4.0, 1.0),
        Disc::new(-2.0, 2.0, 1.5),
        Disc::new(1.0, 0.0, 1.2),
        Disc::new(-6.0, 0.0, 0.8),
    ]
}

const PAPER: Dynamics = Dynamics {
    period_s: 0.2,
    radius: 2.0,
    max_step: 0.1,
};

fn field(d: Dynamics, seed: u64) -> ObstacleField {
    ObstacleField::new(&homes(), d, seed).expect("valid field")
}

#[test]
fn obstacles_stay_within_radius_of_home() {
    // A large step too, so the pull-back is exercised on most steps.
    for d in [
        PAPER,
        Dynamics {
            max_step: 3.0,
            ..PAPER
        },
    ] {
        let mut sut = field(d, 42);
        let mut farthest = 0.0_f64;
        for _ in 0..10_000 {
            sut.step();
            for (now, home) in sut.current().iter().zip(sut.homes()) {
                let off = now.centre().dist(home.centre());
                assert!(off <= d.radius * (1.0 + 1e-12), "{off}");
                assert_eq!(now.r, home.r);
                farthest = farthest.max(off);
            }
        }
        assert!(
            farthest > 0.9 * d.radius,
            "obstacles should wander, got {farthest}"
        );
        assert_eq!(sut.steps(), 10_000);
    }
}

#[test]
fn each_step_is_a_bounded_random_step_then_the_projection() {
    let mut sut = field(
        Dynamics {
            max_step: 0.8,
            ..PAPER
        },
        5,
    );
    // The documented draw order lets the test replay the field's generator.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut pulled = 0;
    for _ in 0..2_000 {
        let before: Vec<Disc> = sut.current().to_vec();
        sut.step();
        for ((b, now), home) in before.iter().zip(sut.current()).zip(sut.homes()) {
            let moved = random_step(b.centre(), 0.8, &mut rng);
            assert!(moved.dist(b.centre()) <= 0.8 + 1e-12);
            let expected = pull_back(moved, home.centre(), 2.0);
            assert_eq!(now.centre(), expected);
            assert!(now.centre().dist(b.centre()) <= 0.8 + 1e-12);
            pulled += usize::from(moved != expected);
        }
    }
    assert!(
        pulled > 100,
        "the pull-back should act, acted {pulled} times"
    );
}

#[test]
fn same_seed_same_sequence_different_seed_differs() {
    let (mut a, mut b, mut c) = (field(PAPER, 9), field(PAPER, 9), field(PAPER, 10));
    let mut differs = false;
    for _ in 0..500 {
        a.step();
        b.step();
        c.step();
        assert_eq!(a.current(), b.current());
        differs |= a.current() != c.current();
    }
    assert!(differs);
}

#[test]
fn static_fields_do_not_move() {
    for mut sut in [
        field(
            Dynamics {
                max_step: 0.0,
                ..PAPER
            },
            1,
        ),
        ObstacleField::new(&homes(), None, 1).unwrap(),
    ] {
        for _ in 0..100 {
            sut.step();
        }
        assert_eq!(sut.current(), homes().as_slice());
    }
}

#[test]
fn extra_obstacles_are_reproducible_inside_and_keep_endpoints_clear() {
    let (start, goal) = (Point2::new(-4.5, -2.5), Point2::new(3.0, 1.5));
    let existing = homes();
    let make = |seed| {
        extra_obstacles([-10.0, 10.0], start, goal, &existing, 64, [0.2, 0.6], seed).unwrap()
    };
    let a = make(1);
    assert_eq!(a.len(), 64);
    assert_eq!(a, make(1));
    assert_ne!(a, make(2));
    for (i, d) in a.iter().enumerate() {
        assert!((0.2..=0.6).contains(&d.r));
        assert!(d.x - d.r >= -10.0 && d.x + d.r <= 10.0 && d.y - d.r >= -10.0 && d.y + d.r <= 10.0);
        for p in [start, goal] {
            assert!(p.dist(d.centre()) - d.r >= 0.5, "{d:?} too close to {p:?}");
        }
        for e in existing.iter().chain(&a[..i]) {
            assert!(
                e.centre().dist(d.centre()) >= e.r + d.r,
                "{d:?} overlaps {e:?}"
            );
        }
    }
}

#[test]
fn extra_obstacles_report_bad_input_and_crowding() {
    let (s, g) = (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0));
    assert_eq!(
        extra_obstacles([1.0, 1.0], s, g, &[], 1, [0.1, 0.2], 0),
        Err(ExtraObstaclesError::Bounds([1.0, 1.0]))
    );
    assert_eq!(
        extra_obstacles([0.0, 1.0], s, g, &[], 1, [0.3, 0.2], 0),
        Err(ExtraObstaclesError::Radii([0.3, 0.2]))
    );
    assert_eq!(
        extra_obstacles([0.0, 1.0], s, g, &[], 1, [0.2, 0.5], 0),
        Err(ExtraObstaclesError::Radii([0.2, 0.5]))
    );
    let crowded = extra_obstacles([-2.0, 2.0], s, g, &[], 50, [0.4, 0.4], 0);
    assert!(
        matches!(
            crowded,
            Err(ExtraObstaclesError::Crowded { wanted: 50, .. })
        ),
        "{crowded:?}"
    );
    assert_eq!(
        extra_obstacles([-2.0, 2.0], s, g, &[], 0, [0.4, 0.4], 0),
        Ok(vec![])
    );
}
