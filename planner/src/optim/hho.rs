//! Harris Hawks Optimization (HHO).
//!
//! A. A. Heidari, S. Mirjalili, H. Faris, I. Aljarah, M. Mafarja, H. Chen, "Harris hawks
//! optimization: Algorithm and applications", Future Generation Computer Systems 97 (2019)
//! 849-872, doi:10.1016/j.future.2019.02.028.
//!
//! A port of the authors' MATLAB `HHO.m` (notes §1); "eq n" are the seed paper's numbers.
//! Each iteration: evaluate every hawk, the rabbit is the best seen (strict `<`, updated only
//! there); then every hawk moves IN PLACE, so `X_rand` and `X_m` read the matrix being
//! overwritten. The branch is on `|E|` (the seed's Alg 1 drops the bars). Random numbers are
//! one scalar per hawk per use, except the dive's `S` and Lévy vectors (per dimension).
//! Dives evaluate `Y` and `Z` UNCLAMPED as MATLAB does (`clamp_dives` clamps them first, as
//! the Python ports do) and compare with the hawk's cost from this iteration's sweep (MATLAB
//! calls the objective again on the same point: same value, one call saved; a dive costs 1
//! or 2 calls). Saturation to the box runs at the end of the step; MATLAB runs it just before
//! the next evaluation, which is the same since nothing happens in between.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::{Objective, Optimizer, ParamError, Rng, Swarm, levy::Levy};

/// HHO's tunables; defaults from the paper and code.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HhoParams {
    /// Lévy index `beta`, in (0, 2).
    pub beta: f64,
    /// Clamp the dive candidates `Y`, `Z` to the box before evaluating them.
    pub clamp_dives: bool,
}

impl Default for HhoParams {
    fn default() -> Self {
        Self {
            beta: 1.5,
            clamp_dives: false,
        }
    }
}

/// How the progressive rapid dives draw and judge their candidates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dive {
    pub(crate) levy: Levy,
    pub(crate) clamp: bool,
}

/// Harris Hawks Optimization.
#[derive(Debug, Clone)]
pub struct Hho {
    dive: Dive,
    rabbit: Vec<f64>,
    rabbit_f: f64,
    explorations: usize,
}

impl Hho {
    /// HHO with `p`, checked once.
    pub fn new(p: HhoParams) -> Result<Self, ParamError> {
        let dive = Dive {
            levy: Levy::new(p.beta)?,
            clamp: p.clamp_dives,
        };
        Ok(Self {
            dive,
            rabbit: Vec::new(),
            rabbit_f: f64::INFINITY,
            explorations: 0,
        })
    }

    /// Hawks that took the exploration phase (`|E| >= 1`) in the last step.
    pub fn last_explorations(&self) -> usize {
        self.explorations
    }
}

impl Default for Hho {
    fn default() -> Self {
        let dive = Dive {
            levy: Levy::default(),
            clamp: false,
        };
        Self {
            dive,
            rabbit: Vec::new(),
            rabbit_f: f64::INFINITY,
            explorations: 0,
        }
    }
}

impl Optimizer for Hho {
    fn name(&self) -> &'static str {
        "HHO"
    }

    fn init(&mut self, s: &mut Swarm, _: &dyn Objective, _: &mut Rng) {
        self.rabbit = vec![0.0; s.d];
        self.rabbit_f = f64::INFINITY;
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        for i in 0..s.n {
            let fi = s.evaluate(f, i);
            if fi < self.rabbit_f {
                self.rabbit_f = fi;
                self.rabbit.copy_from_slice(s.row(i));
            }
        }
        let e1 = 2.0 * (1.0 - s.tau); // E1 = 2 (1 - t/T)
        self.explorations = 0;
        for i in 0..s.n {
            let e0 = 2.0 * rng.random::<f64>() - 1.0; // eq 2: initial energy E0 in (-1, 1)
            let e = e1 * e0; // eq 3: escaping energy E
            if e.abs() >= 1.0 {
                self.explorations += 1;
                exploration(s, i, &self.rabbit, rng);
            } else {
                let r = rng.random::<f64>(); // chance r (the seed's u) of a successful escape
                exploitation(s, i, &self.rabbit, e, r, &self.dive, f, rng);
            }
        }
        s.clamp_all();
    }
}

/// Exploration phase (eq 4; MATLAB gives the `X_rand` rule to `q < 0.5`, the paper to
/// `q >= 0.5`: same distribution). The last term has no absolute value (MATLAB, HHO paper).
pub(crate) fn exploration(s: &mut Swarm, i: usize, rabbit: &[f64], rng: &mut Rng) {
    let d = s.d;
    if rng.random::<f64>() < 0.5 {
        let k = s.random_agent(rng); // X_rand, possibly already moved this sweep, possibly i
        let (r1, r2) = (rng.random::<f64>(), rng.random::<f64>());
        for j in 0..d {
            let (xr, xi) = (s.x[k * d + j], s.x[i * d + j]);
            s.x[i * d + j] = xr - r1 * (xr - 2.0 * r2 * xi).abs();
        }
    } else {
        s.update_mean(); // X_m of the current, partly updated population (eq 6)
        let (r3, r4) = (rng.random::<f64>(), rng.random::<f64>());
        for j in 0..d {
            let (lb, ub) = (s.eval.lb[j], s.eval.ub[j]);
            s.x[i * d + j] = (rabbit[j] - s.scratch.mean[j]) - r3 * ((ub - lb) * r4 + lb);
        }
    }
}

/// Exploitation phase: one of the four besiege moves, by escape chance `r` and `|E|`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn exploitation(
    s: &mut Swarm,
    i: usize,
    rabbit: &[f64],
    e: f64,
    r: f64,
    dive: &Dive,
    f: &dyn Objective,
    rng: &mut Rng,
) {
    match (r >= 0.5, e.abs() >= 0.5) {
        (true, true) => soft_besiege(s, i, rabbit, e, rng),
        (true, false) => hard_besiege(s, i, rabbit, e),
        (false, true) => soft_besiege_with_progressive_rapid_dives(s, i, rabbit, e, dive, f, rng),
        (false, false) => hard_besiege_with_progressive_rapid_dives(s, i, rabbit, e, dive, f, rng),
    }
}

/// Soft besiege (eq 7): `X <- (X_rab - X) - E |J X_rab - X|`, jump strength `J = 2(1 - r5)`.
pub(crate) fn soft_besiege(s: &mut Swarm, i: usize, rabbit: &[f64], e: f64, rng: &mut Rng) {
    let jump = 2.0 * (1.0 - rng.random::<f64>());
    for (x, &xr) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(rabbit) {
        *x = (xr - *x) - e * (jump * xr - *x).abs();
    }
}

/// Hard besiege (eq 8): `X <- X_rab - E |X_rab - X|`.
pub(crate) fn hard_besiege(s: &mut Swarm, i: usize, rabbit: &[f64], e: f64) {
    for (x, &xr) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(rabbit) {
        *x = xr - e * (xr - *x).abs();
    }
}

/// Soft besiege with progressive rapid dives (eqs 9, 10, 13): `Y = X_rab - E |J X_rab - X|`.
pub(crate) fn soft_besiege_with_progressive_rapid_dives(
    s: &mut Swarm,
    i: usize,
    rabbit: &[f64],
    e: f64,
    dive: &Dive,
    f: &dyn Objective,
    rng: &mut Rng,
) {
    let jump = 2.0 * (1.0 - rng.random::<f64>());
    for j in 0..s.d {
        s.scratch.y[j] = rabbit[j] - e * (jump * rabbit[j] - s.x[i * s.d + j]).abs();
    }
    progressive_rapid_dives(s, i, dive, f, rng);
}

/// Hard besiege with progressive rapid dives (eqs 14-16): `Y = X_rab - E |J X_rab - X_m|`.
pub(crate) fn hard_besiege_with_progressive_rapid_dives(
    s: &mut Swarm,
    i: usize,
    rabbit: &[f64],
    e: f64,
    dive: &Dive,
    f: &dyn Objective,
    rng: &mut Rng,
) {
    let jump = 2.0 * (1.0 - rng.random::<f64>());
    s.update_mean();
    for j in 0..s.d {
        s.scratch.y[j] = rabbit[j] - e * (jump * rabbit[j] - s.scratch.mean[j]).abs();
    }
    progressive_rapid_dives(s, i, dive, f, rng);
}

/// The greedy dive with `Y` in `scratch.y`: take `Y` if it beats the hawk, else try
/// `Z = Y + S . LF(D)` (`S` uniform per dimension), else stay.
fn progressive_rapid_dives(s: &mut Swarm, i: usize, dive: &Dive, f: &dyn Objective, rng: &mut Rng) {
    let (d, current) = (s.d, s.fx[i]);
    let sc = &mut s.scratch;
    sc.z.copy_from_slice(&sc.y);
    if dive.clamp {
        s.eval.clamp(&mut sc.z);
    }
    let fy = s.eval.cost(f, &sc.z);
    if fy < current {
        s.x[i * d..(i + 1) * d].copy_from_slice(&sc.z);
        s.fx[i] = fy;
        return;
    }
    sc.z.iter_mut().for_each(|v| *v = rng.random::<f64>()); // S
    dive.levy.fill(&mut sc.levy, rng);
    for ((z, y), lf) in sc.z.iter_mut().zip(&sc.y).zip(&sc.levy) {
        *z = y + *z * lf;
    }
    if dive.clamp {
        s.eval.clamp(&mut sc.z);
    }
    let fz = s.eval.cost(f, &sc.z);
    if fz < current {
        s.x[i * d..(i + 1) * d].copy_from_slice(&sc.z);
        s.fx[i] = fz;
    }
}

#[cfg(test)]
mod tests {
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
}
