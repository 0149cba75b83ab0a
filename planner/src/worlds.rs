//! Seeded random worlds: discs scattered over a square field, start and goal near opposite
//! corners. The same `(spec, seed)` gives the same world on every machine (ChaCha8, and only
//! portable draws: `u32` counts and `f64` in `[0, 1)`).
//!
//! A world is drawn in this order: the diagonal (which corner the start is near), the start
//! and the goal (uniform in a square of side `corner` at `inset` from their corners), the
//! disc count (uniform in `discs`), then each disc: radius uniform in `radius`, centre
//! uniform over the field (the disc inside the bounds), redrawn when it covers the start or
//! the goal (grown by `keep_clear`) or, with `overlap` off, when it comes closer than `gap`
//! to a disc already placed. A disc that finds no place in [`PLACEMENT_TRIES`] draws is left
//! out, so a world can have fewer discs than drawn (never with the defaults below 32 discs).

use ipc_types::{Disc, Point2};
use rand::{Rng as _, RngCore as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Draws per disc before it is left out.
pub const PLACEMENT_TRIES: u32 = 1000;

/// What a random world looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldSpec {
    /// The square field `[lb, ub]` in x and y (m).
    pub bounds: [f64; 2],
    /// Disc count, inclusive range.
    pub discs: [usize; 2],
    /// Disc radius range (m), `0 < lo <= hi`.
    pub radius: [f64; 2],
    /// Discs may overlap one another.
    pub overlap: bool,
    /// Without overlap: smallest gap between two discs (m).
    pub gap: f64,
    /// Start and goal lie in a square of this side (m) ...
    pub corner: f64,
    /// ... at this distance from their corners of the field (m).
    pub inset: f64,
    /// No disc comes closer than this to the start or the goal (m).
    pub keep_clear: f64,
}

impl Default for WorldSpec {
    /// Issue 12's worlds: 8-20 discs of radius 0.4-1.4 m on the ±10 m field, no overlap,
    /// start and goal near opposite corners.
    fn default() -> Self {
        Self {
            bounds: [-10.0, 10.0],
            discs: [8, 20],
            radius: [0.4, 1.4],
            overlap: false,
            gap: 0.05,
            corner: 2.0,
            inset: 0.5,
            keep_clear: 0.5,
        }
    }
}

impl WorldSpec {
    /// Why the spec cannot give worlds, if it cannot.
    pub fn check(&self) -> Result<(), String> {
        let [lb, ub] = self.bounds;
        let [r0, r1] = self.radius;
        let finite = [
            lb,
            ub,
            r0,
            r1,
            self.gap,
            self.corner,
            self.inset,
            self.keep_clear,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            return Err("every number must be finite".into());
        }
        if lb >= ub {
            return Err(format!("bounds [{lb}, {ub}] need lb < ub"));
        }
        if self.discs[0] > self.discs[1] {
            return Err(format!("disc count {:?} needs lo <= hi", self.discs));
        }
        if !(r0 > 0.0 && r0 <= r1 && 2.0 * r1 < ub - lb) {
            return Err(format!(
                "radius [{r0}, {r1}] needs 0 < lo <= hi < half the field"
            ));
        }
        if self.gap < 0.0 || self.keep_clear < 0.0 || self.corner < 0.0 || self.inset < 0.0 {
            return Err("gap, keep_clear, corner and inset must be >= 0".into());
        }
        if 2.0 * (self.inset + self.corner) > ub - lb {
            return Err("the start and goal squares do not fit the field".into());
        }
        Ok(())
    }
}

/// One random world.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomWorld {
    /// The seed it was drawn from.
    pub seed: u64,
    /// Start point.
    pub start: Point2,
    /// Goal point.
    pub goal: Point2,
    /// The discs.
    pub obstacles: Vec<Disc>,
}

/// Uniform in `[a, b)` from one portable draw.
fn uniform(rng: &mut ChaCha8Rng, a: f64, b: f64) -> f64 {
    let u: f64 = rng.random();
    a + (b - a) * u
}

/// The world of `seed` under `spec` (a spec that fails [`WorldSpec::check`] still gives a
/// world, possibly with no discs).
pub fn generate(spec: &WorldSpec, seed: u64) -> RandomWorld {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let [lb, ub] = spec.bounds;
    let flip = rng.next_u32() & 1 == 1;
    let near_lo =
        |rng: &mut ChaCha8Rng| uniform(rng, lb + spec.inset, lb + spec.inset + spec.corner);
    let near_hi =
        |rng: &mut ChaCha8Rng| uniform(rng, ub - spec.inset - spec.corner, ub - spec.inset);
    // Diagonal: lower-left to upper-right, or upper-left to lower-right.
    let (start, goal) = if flip {
        let s = Point2::new(near_lo(&mut rng), near_hi(&mut rng));
        let g = Point2::new(near_hi(&mut rng), near_lo(&mut rng));
        (s, g)
    } else {
        let s = Point2::new(near_lo(&mut rng), near_lo(&mut rng));
        let g = Point2::new(near_hi(&mut rng), near_hi(&mut rng));
        (s, g)
    };
    let [lo, hi] = spec.discs;
    let span = hi.saturating_sub(lo) as u64 + 1;
    let count = lo + (u64::from(rng.next_u32()) % span) as usize;
    let mut obstacles: Vec<Disc> = Vec::with_capacity(count);
    for _ in 0..count {
        for _ in 0..PLACEMENT_TRIES {
            let r = uniform(&mut rng, spec.radius[0], spec.radius[1]);
            let x = uniform(&mut rng, lb + r, ub - r);
            let y = uniform(&mut rng, lb + r, ub - r);
            let d = Disc::new(x, y, r);
            let clear = [start, goal]
                .iter()
                .all(|p| p.dist(d.centre()) > r + spec.keep_clear);
            let apart = spec.overlap
                || obstacles
                    .iter()
                    .all(|o| o.centre().dist(d.centre()) >= o.r + r + spec.gap);
            if clear && apart {
                obstacles.push(d);
                break;
            }
        }
    }
    RandomWorld {
        seed,
        start,
        goal,
        obstacles,
    }
}

/// A fixed hard world on the ±10 m field: four walls of touching discs (radius 0.6) at
/// x = −6, −2, 2, 6, alternately from the lower and the upper edge to 1.5 m past the centre
/// line, so the exact path from (−9, 0) to (9, 0) weaves between them and a three-handle spline
/// cannot follow it (the tests of the handle choice use it).
pub fn slalom() -> Vec<Disc> {
    let mut discs = Vec::new();
    for (i, x) in [-6.0, -2.0, 2.0, 6.0].into_iter().enumerate() {
        let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
        let mut y = -10.0 + 0.6;
        while y < 1.5 {
            discs.push(Disc::new(x, sign * y, 0.6));
            y += 1.0;
        }
    }
    discs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_world_and_others_differ() {
        let spec = WorldSpec::default();
        assert_eq!(generate(&spec, 7), generate(&spec, 7));
        assert_ne!(generate(&spec, 7), generate(&spec, 8));
    }

    #[test]
    fn worlds_follow_the_spec() {
        let spec = WorldSpec::default();
        assert_eq!(spec.check(), Ok(()));
        for seed in 0..200 {
            let w = generate(&spec, seed);
            let n = w.obstacles.len();
            assert!((8..=20).contains(&n), "seed {seed}: {n} discs");
            for (i, d) in w.obstacles.iter().enumerate() {
                assert!((0.4..1.4).contains(&d.r));
                assert!(d.x - d.r >= -10.0 && d.x + d.r <= 10.0);
                assert!(d.y - d.r >= -10.0 && d.y + d.r <= 10.0);
                assert!(d.centre().dist(w.start) > d.r + spec.keep_clear);
                assert!(d.centre().dist(w.goal) > d.r + spec.keep_clear);
                for o in &w.obstacles[..i] {
                    assert!(o.centre().dist(d.centre()) >= o.r + d.r + spec.gap);
                }
            }
            // Opposite corners: the start-goal distance is at least the diagonal of the
            // field less the two squares.
            assert!(
                w.start.dist(w.goal) > (20.0 - 2.0 * 2.5) * 1.0,
                "seed {seed}"
            );
        }
    }

    #[test]
    fn a_known_world_is_pinned() {
        // Portability: these numbers must come out the same on every machine.
        let w = generate(&WorldSpec::default(), 0);
        let first = w.obstacles[0];
        assert_eq!(w.obstacles.len(), 19);
        assert_eq!(w.start, Point2::new(-8.040260288999846, -8.485270631282628));
        assert_eq!(w.goal, Point2::new(8.621933995140317, 7.890694436179554));
        assert_eq!(
            first,
            Disc::new(5.954927426617788, 7.8816278987112725, 0.9495312687894464)
        );
    }

    #[test]
    fn bad_specs_are_refused() {
        let d = WorldSpec::default();
        let bad = [
            WorldSpec {
                bounds: [1.0, 1.0],
                ..d
            },
            WorldSpec { discs: [5, 4], ..d },
            WorldSpec {
                radius: [0.0, 1.0],
                ..d
            },
            WorldSpec {
                radius: [f64::NAN, 1.0],
                ..d
            },
        ];
        for spec in bad {
            assert!(spec.check().is_err(), "{spec:?}");
        }
    }
}
