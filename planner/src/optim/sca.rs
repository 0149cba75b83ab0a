//! Sine Cosine Algorithm (SCA): S. Mirjalili, Knowledge-Based Systems 96 (2016) 120-133,
//! doi:10.1016/j.knosys.2015.12.022. A port of the author's MATLAB `SCA.m` v1.0; porting
//! notes (initial evaluation in `init`, the `tau` schedule one iteration earlier than
//! MATLAB's): `docs/porting-notes.md#sca--scars`.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::{Objective, Optimizer, ParamError, Rng, Swarm, algorithm::positive};

/// SCA's tunables; default from the paper and code.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScaParams {
    /// Initial amplitude `a` of the sine/cosine moves, decreasing linearly to 0.
    pub a: f64,
}

impl Default for ScaParams {
    fn default() -> Self {
        Self { a: 2.0 }
    }
}

/// Sine Cosine Algorithm.
#[derive(Debug, Clone)]
pub struct Sca {
    p: ScaParams,
    destination: Vec<f64>,
    destination_f: f64,
}

impl Sca {
    /// SCA with `p`, checked once.
    pub fn new(p: ScaParams) -> Result<Self, ParamError> {
        positive("a", p.a)?;
        Ok(Self {
            p,
            destination: Vec::new(),
            destination_f: f64::INFINITY,
        })
    }

    /// The destination update: strictly better agents replace `P`.
    fn destination_update(&mut self, s: &Swarm, i: usize) {
        if s.fx[i] < self.destination_f {
            self.destination_f = s.fx[i];
            self.destination.copy_from_slice(s.row(i));
        }
    }
}

impl Default for Sca {
    fn default() -> Self {
        Self {
            p: ScaParams::default(),
            destination: Vec::new(),
            destination_f: f64::INFINITY,
        }
    }
}

impl Optimizer for Sca {
    fn name(&self) -> &'static str {
        "SCA"
    }

    fn init(&mut self, s: &mut Swarm, f: &dyn Objective, _: &mut Rng) {
        for i in 0..s.n {
            s.evaluate(f, i);
        }
        self.destination = s.row(0).to_vec();
        self.destination_f = s.fx[0];
        for i in 1..s.n {
            self.destination_update(s, i);
        }
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        let r1 = self.p.a * (1.0 - s.tau); // amplitude, linearly from a to 0
        for i in 0..s.n {
            sine_cosine_update(s, i, &self.destination, r1, rng);
            s.clamp_agent(i);
        }
        for i in 0..s.n {
            s.evaluate(f, i);
            self.destination_update(s, i);
        }
    }
}

/// Eq 3.3: `X_j <- X_j + r1 sin(r2) |r3 P_j - X_j|` if `r4 < 0.5`, else with `cos(r2)`.
pub(crate) fn sine_cosine_update(s: &mut Swarm, i: usize, dest: &[f64], r1: f64, rng: &mut Rng) {
    for (x, &pj) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(dest) {
        let r2 = std::f64::consts::TAU * rng.random::<f64>();
        let r3 = 2.0 * rng.random::<f64>();
        let r4 = rng.random::<f64>();
        let wave = if r4 < 0.5 { r2.sin() } else { r2.cos() };
        *x += r1 * wave * (r3 * pj - *x).abs();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::testfns::Sphere;
    use rand::SeedableRng;

    #[test]
    fn init_evaluates_the_population_and_sets_the_destination() {
        let f = Sphere::new(2);
        let mut s = Swarm::new(&f, 3);
        s.x.copy_from_slice(&[3.0, 0.0, 1.0, 1.0, -2.0, 0.0]);
        let mut sca = Sca::default();
        sca.init(&mut s, &f, &mut Rng::seed_from_u64(0));
        assert_eq!(
            (s.eval.evals(), sca.destination_f, &sca.destination[..]),
            (3, 2.0, &[1.0, 1.0][..])
        );
    }

    #[test]
    fn each_move_is_bounded_by_r1_times_the_distance_term() {
        let f = Sphere::new(50);
        let mut s = Swarm::new(&f, 1);
        s.row_mut(0).fill(1.0);
        let dest = vec![2.0; 50];
        sine_cosine_update(&mut s, 0, &dest, 0.5, &mut Rng::seed_from_u64(3));
        // |r3 P - X| <= |2*2 - 1| = 3, |wave| <= 1, r1 = 0.5: each coordinate moves <= 1.5.
        assert!(s.row(0).iter().all(|v| (v - 1.0).abs() <= 1.5));
        assert!(s.row(0).iter().any(|v| (v - 1.0).abs() > 0.5)); // and it does move
    }
}
