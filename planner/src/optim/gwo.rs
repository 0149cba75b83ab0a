//! Grey Wolf Optimizer (GWO): S. Mirjalili, S. M. Mirjalili, A. Lewis, Advances in
//! Engineering Software 69 (2014) 46-61, doi:10.1016/j.advengsoft.2013.12.007. A port of the
//! author's MATLAB `GWO.m`; porting notes: `docs/porting-notes.md#gwo--gwors`.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::{Objective, Optimizer, ParamError, Rng, Swarm};

/// GWO has no tunable parameter besides the population size and the budget.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GwoParams {}

/// The three best wolves seen, with the MATLAB update rules (social hierarchy).
#[derive(Debug, Clone, Default)]
struct Leaders {
    pos: [Vec<f64>; 3],
    score: [f64; 3],
}

impl Leaders {
    fn reset(&mut self, d: usize) {
        self.pos = [vec![0.0; d], vec![0.0; d], vec![0.0; d]];
        self.score = [f64::INFINITY; 3];
    }

    /// Social hierarchy: three separate `if`s, each against the possibly updated scores.
    fn offer(&mut self, x: &[f64], fx: f64) {
        let [alpha, beta, delta] = &mut self.score;
        if fx < *alpha {
            *alpha = fx;
            self.pos[0].copy_from_slice(x);
        }
        if fx > *alpha && fx < *beta {
            *beta = fx;
            self.pos[1].copy_from_slice(x);
        }
        if fx > *alpha && fx > *beta && fx < *delta {
            *delta = fx;
            self.pos[2].copy_from_slice(x);
        }
    }
}

/// Grey Wolf Optimizer.
#[derive(Debug, Clone, Default)]
pub struct Gwo {
    leaders: Leaders,
}

impl Gwo {
    /// GWO (nothing to check).
    pub fn new(_: GwoParams) -> Result<Self, ParamError> {
        Ok(Self::default())
    }
}

impl Optimizer for Gwo {
    fn name(&self) -> &'static str {
        "GWO"
    }

    fn init(&mut self, s: &mut Swarm, _: &dyn Objective, _: &mut Rng) {
        self.leaders.reset(s.d);
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        for i in 0..s.n {
            let fi = s.evaluate(f, i);
            self.leaders.offer(s.row(i), fi);
        }
        let a = 2.0 - 2.0 * s.tau; // linearly from 2 to 0
        for i in 0..s.n {
            hunting(s, i, &self.leaders, a, rng);
        }
        s.clamp_all();
    }
}

/// Encircling and attacking the prey, guided by alpha, beta and delta.
fn hunting(s: &mut Swarm, i: usize, leaders: &Leaders, a: f64, rng: &mut Rng) {
    for j in 0..s.d {
        let x = &mut s.x[i * s.d + j];
        let mut sum = 0.0;
        for leader in &leaders.pos {
            let (r1, r2) = (rng.random::<f64>(), rng.random::<f64>());
            let big_a = 2.0 * a * r1 - a; // A
            let c = 2.0 * r2; // C
            let dist = (c * leader[j] - *x).abs(); // D
            sum += leader[j] - big_a * dist; // X_1, X_2, X_3
        }
        *x = sum / 3.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaders_are_memories_without_demotion() {
        let mut l = Leaders::default();
        l.reset(1);
        for c in [5.0, 4.0, 3.0] {
            l.offer(&[c], c); // strictly improving: only alpha moves
        }
        assert_eq!(l.score, [3.0, f64::INFINITY, f64::INFINITY]);
        l.offer(&[4.5], 4.5); // beta
        l.offer(&[4.8], 4.8); // worse than beta: delta
        l.offer(&[4.0], 4.0); // new beta; the old beta is not pushed to delta
        l.offer(&[1.0], 1.0); // new alpha; nothing demoted
        assert_eq!(l.score, [1.0, 4.0, 4.8]);
        assert_eq!([l.pos[0][0], l.pos[1][0], l.pos[2][0]], [1.0, 4.0, 4.8]);
    }

    #[test]
    fn with_a_zero_wolves_jump_onto_the_leaders_mean() {
        use crate::optim::testfns::Sphere;
        use rand::SeedableRng;
        let f = Sphere::new(2);
        let mut s = Swarm::new(&f, 1);
        let mut l = Leaders::default();
        l.reset(2);
        l.pos = [vec![1.0, 2.0], vec![4.0, 2.0], vec![7.0, 5.0]];
        hunting(&mut s, 0, &l, 0.0, &mut crate::optim::Rng::seed_from_u64(0)); // A = 0
        assert_eq!(s.row(0), [4.0, 3.0]);
    }
}
