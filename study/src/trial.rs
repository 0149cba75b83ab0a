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

use ipc_types::Point2;
use ipc_types::scenario::Scenario;

/// Draws per endpoint before falling back to the nominal point.
pub const TRIAL_MAX_DRAWS: usize = 1_000;

/// 64-bit FNV-1a hash.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Trial `k`'s start and goal drawn from a [`Scenario`] (see the module docs).
pub trait TrialDraw {
    /// The RNG seed of Monte Carlo trial `k`: `k ^ fnv1a64(name)`.
    fn trial_seed(&self, k: u64) -> u64;

    /// Trial `k`'s start and goal (see the module docs for the exact draw). A negative or NaN
    /// `clearance` counts as 0.
    fn trial_endpoints(&self, k: u64, clearance: f64) -> (Point2, Point2);
}

impl TrialDraw for Scenario {
    fn trial_seed(&self, k: u64) -> u64 {
        k ^ fnv1a64(self.name.as_bytes())
    }

    fn trial_endpoints(&self, k: u64, clearance: f64) -> (Point2, Point2) {
        let clearance = if clearance > 0.0 { clearance } else { 0.0 };
        let seed = self.trial_seed(k);
        let start = draw(self, seed, 0, self.start, self.start_jitter, clearance);
        let goal = draw(self, seed, 1, self.goal, self.goal_jitter, clearance);
        (start, goal)
    }
}

/// One endpoint: uniform in the disc of radius `jitter` around `nominal`, on `stream`.
fn draw(
    scn: &Scenario,
    seed: u64,
    stream: u64,
    nominal: Point2,
    jitter: f64,
    clearance: f64,
) -> Point2 {
    if jitter <= 0.0 {
        return nominal;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    for _ in 0..TRIAL_MAX_DRAWS {
        let rho = jitter * rng.random::<f64>().sqrt();
        let phi = std::f64::consts::TAU * rng.random::<f64>();
        let p = Point2::new(nominal.x + rho * phi.cos(), nominal.y + rho * phi.sin());
        if scn.in_bounds(p)
            && !scn
                .obstacles
                .iter()
                .any(|o| o.inflated(clearance).contains(p))
        {
            return p;
        }
    }
    nominal
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "test.toml";

    const VALID: &str = r#"name = "t"
    bounds = [-10.0, 10.0]
    start = [0.0, 2.0]
    goal = [6.0, 6.0]
    start_heading = 0.0
    start_jitter = 1.0
    goal_jitter = 0.5

    [dynamics]
    period_s = 0.2
    radius = 2.0
    max_step = 0.1

    [[obstacles]]
    x = 2.5
    y = 0.0
    r = 1.0

    [[obstacles]]
    x = 4.0
    y = 4.4
    r = 1.5
    "#;

    fn scenarios_dir() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
    }

    #[test]
    fn trial_endpoints_are_deterministic_jittered_and_valid() {
        let s = Scenario::load(scenarios_dir().join("paper-static.toml")).unwrap();
        let clearance = 0.3;
        let mut distinct = std::collections::HashSet::new();
        for k in 0..200 {
            let (a, b) = s.trial_endpoints(k, clearance);
            assert_eq!(
                (a, b),
                s.trial_endpoints(k, clearance),
                "trial {k} not reproducible"
            );
            for (p, nominal, jitter) in [(a, s.start, s.start_jitter), (b, s.goal, s.goal_jitter)] {
                assert!(p.dist(nominal) <= jitter + 1e-12);
                assert!(s.in_bounds(p));
                assert!(
                    s.obstacles
                        .iter()
                        .all(|o| !o.inflated(clearance).contains(p)),
                    "trial {k}: {p:?}"
                );
            }
            distinct.insert((a.x.to_bits(), b.y.to_bits()));
        }
        assert_eq!(distinct.len(), 200);
        assert_eq!(s.trial_seed(3), 3 ^ fnv1a64(b"paper-static"));
    }

    #[test]
    fn trial_endpoints_depend_on_the_scenario_name() {
        let a = Scenario::parse(VALID, FILE).unwrap();
        let b = Scenario {
            name: "u".into(),
            ..a.clone()
        };
        assert_ne!(a.trial_endpoints(0, 0.0), b.trial_endpoints(0, 0.0));
    }

    #[test]
    fn trial_endpoints_fall_back_to_nominal_when_every_draw_is_rejected() {
        // The start disc lies entirely inside the inflated obstacle 0 (clearance 5 m).
        let s = Scenario::parse(VALID, FILE).unwrap();
        let (a, _) = s.trial_endpoints(7, 5.0);
        assert_eq!(a, s.start);
        let still = Scenario {
            start_jitter: 0.0,
            ..s.clone()
        };
        assert_eq!(still.trial_endpoints(1, f64::NAN).0, s.start);
    }

    #[test]
    fn fnv1a64_matches_the_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
