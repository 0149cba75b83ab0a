//! The Monte Carlo draw of trial `k`'s start and goal (SPEC §1).
//!
//! Seeding, exactly: `seed = k ^ fnv1a64(name.as_bytes())` (64-bit FNV-1a: offset basis
//! `0xcbf29ce484222325`, prime `0x100000001b3`), `ChaCha8Rng::seed_from_u64(seed)`; the start
//! is drawn on stream 0 and the goal on stream 1 (`set_stream`), so the goal does not depend
//! on how many start draws were rejected. Each draw is uniform in the disc of radius
//! `start_jitter` (`goal_jitter`) around the nominal point: `ρ = J·√u₁`, `φ = 2π·u₂` with
//! `u = rng.random::<f64>()`, and is rejected when it lies outside `[lb, ub]²` or strictly
//! inside an obstacle inflated by `clearance`. After [`TRIAL_MAX_DRAWS`] rejections, or when
//! the jitter is 0, the nominal point is used (it is outside every obstacle, but may lie
//! within `clearance` of one).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Scenario;
use crate::world::Point2;

/// Draws per endpoint before falling back to the nominal point.
pub const TRIAL_MAX_DRAWS: usize = 1_000;

/// 64-bit FNV-1a hash.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl Scenario {
    /// The RNG seed of Monte Carlo trial `k`: `k ^ fnv1a64(name)`.
    pub fn trial_seed(&self, k: u64) -> u64 {
        k ^ fnv1a64(self.name.as_bytes())
    }

    /// Trial `k`'s start and goal (see the module docs for the exact draw). A negative or NaN
    /// `clearance` counts as 0.
    pub fn trial_endpoints(&self, k: u64, clearance: f64) -> (Point2, Point2) {
        let clearance = if clearance > 0.0 { clearance } else { 0.0 };
        let seed = self.trial_seed(k);
        let start = self.draw(seed, 0, self.start, self.start_jitter, clearance);
        let goal = self.draw(seed, 1, self.goal, self.goal_jitter, clearance);
        (start, goal)
    }

    fn draw(&self, seed: u64, stream: u64, nominal: Point2, jitter: f64, clearance: f64) -> Point2 {
        if jitter <= 0.0 {
            return nominal;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        for _ in 0..TRIAL_MAX_DRAWS {
            let rho = jitter * rng.random::<f64>().sqrt();
            let phi = std::f64::consts::TAU * rng.random::<f64>();
            let p = Point2::new(nominal.x + rho * phi.cos(), nominal.y + rho * phi.sin());
            if self.in_bounds(p)
                && !self
                    .obstacles
                    .iter()
                    .any(|o| o.inflated(clearance).contains(p))
            {
                return p;
            }
        }
        nominal
    }
}
