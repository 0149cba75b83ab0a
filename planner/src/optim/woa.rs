//! Whale Optimization Algorithm (WOA): S. Mirjalili, A. Lewis, Advances in Engineering
//! Software 95 (2016) 51-67, doi:10.1016/j.advengsoft.2016.01.008. A port of the author's
//! MATLAB `WOA.m`; porting notes: `docs/porting-notes.md#woa--woars`.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::{Objective, Optimizer, ParamError, Rng, Swarm, algorithm::positive};

/// WOA's tunables; default from the paper and code.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WoaParams {
    /// Shape `b` of the logarithmic spiral.
    pub b: f64,
}

impl Default for WoaParams {
    fn default() -> Self {
        Self { b: 1.0 }
    }
}

/// Whale Optimization Algorithm.
#[derive(Debug, Clone)]
pub struct Woa {
    p: WoaParams,
    leader: Vec<f64>,
    leader_f: f64,
}

impl Woa {
    /// WOA with `p`, checked once.
    pub fn new(p: WoaParams) -> Result<Self, ParamError> {
        positive("b", p.b)?;
        Ok(Self {
            p,
            leader: Vec::new(),
            leader_f: f64::INFINITY,
        })
    }
}

impl Default for Woa {
    fn default() -> Self {
        Self {
            p: WoaParams::default(),
            leader: Vec::new(),
            leader_f: f64::INFINITY,
        }
    }
}

impl Optimizer for Woa {
    fn name(&self) -> &'static str {
        "WOA"
    }

    fn init(&mut self, s: &mut Swarm, _: &dyn Objective, _: &mut Rng) {
        self.leader = vec![0.0; s.d];
        self.leader_f = f64::INFINITY;
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        for i in 0..s.n {
            let fi = s.evaluate(f, i);
            if fi < self.leader_f {
                self.leader_f = fi;
                self.leader.copy_from_slice(s.row(i));
            }
        }
        let a = 2.0 - 2.0 * s.tau; // linearly from 2 to 0
        let a2 = -1.0 - s.tau; // linearly from -1 to -2, the lower end of l
        for i in 0..s.n {
            let (r1, r2) = (rng.random::<f64>(), rng.random::<f64>());
            let big_a = 2.0 * a * r1 - a; // A
            let c = 2.0 * r2; // C
            let l = (a2 - 1.0) * rng.random::<f64>() + 1.0; // l in [a2, 1]
            let p = rng.random::<f64>();
            if p >= 0.5 {
                bubble_net_attack(s, i, &self.leader, self.p.b, l);
            } else if big_a.abs() >= 1.0 {
                search_for_prey(s, i, big_a, c, rng);
            } else {
                encircling_prey(s, i, &self.leader, big_a, c);
            }
        }
        s.clamp_all();
    }
}

/// Search for prey (exploration): `X_j <- Xrand_j - A |C Xrand_j - X_j|`, a random whale
/// per dimension.
pub(crate) fn search_for_prey(s: &mut Swarm, i: usize, big_a: f64, c: f64, rng: &mut Rng) {
    let d = s.d;
    for j in 0..d {
        let k = s.random_agent(rng);
        let xr = s.x[k * d + j];
        let x = &mut s.x[i * d + j];
        *x = xr - big_a * (c * xr - *x).abs();
    }
}

/// Encircling prey: `X_j <- X*_j - A |C X*_j - X_j|`.
pub(crate) fn encircling_prey(s: &mut Swarm, i: usize, leader: &[f64], big_a: f64, c: f64) {
    for (x, &xl) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(leader) {
        *x = xl - big_a * (c * xl - *x).abs();
    }
}

/// Bubble-net attack, the spiral: `X_j <- |X*_j - X_j| e^(b l) cos(2 pi l) + X*_j`.
pub(crate) fn bubble_net_attack(s: &mut Swarm, i: usize, leader: &[f64], b: f64, l: f64) {
    let k = (b * l).exp() * (std::f64::consts::TAU * l).cos();
    for (x, &xl) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(leader) {
        *x = (xl - *x).abs() * k + xl;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::testfns::Sphere;
    use rand::SeedableRng;

    #[test]
    fn search_for_prey_draws_a_whale_per_dimension() {
        let f = Sphere::new(40);
        let mut s = Swarm::new(&f, 3);
        for i in 0..3 {
            s.row_mut(i).fill(i as f64 + 1.0); // whale i sits at (i+1, ..., i+1)
        }
        // C = 0: X_j <- Xrand_j - A |X_j|; whale 0 (at 1) with A = 0 copies Xrand_j.
        search_for_prey(&mut s, 0, 0.0, 0.0, &mut Rng::seed_from_u64(1));
        let row = s.row(0);
        for v in [1.0, 2.0, 3.0] {
            assert!(row.contains(&v), "{row:?}"); // one whale per vector would give one value
        }
    }

    #[test]
    fn spiral_scales_the_distance_to_the_leader() {
        let f = Sphere::new(1);
        let mut s = Swarm::new(&f, 1);
        s.row_mut(0)[0] = 3.0;
        bubble_net_attack(&mut s, 0, &[1.0], 1.0, 0.5); // |1 - 3| e^0.5 cos(pi) + 1
        assert!((s.row(0)[0] - (1.0 - 2.0 * 0.5f64.exp())).abs() < 1e-12);
    }
}
