//! Harris Hawks Optimization (HHO): A. A. Heidari et al., "Harris hawks optimization:
//! Algorithm and applications", Future Generation Computer Systems 97 (2019) 849-872,
//! doi:10.1016/j.future.2019.02.028. A port of the authors' MATLAB `HHO.m`; what it keeps
//! and where it departs: `docs/porting-notes.md#hho--hhors`. "eq n" are the seed paper's.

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
mod tests;
