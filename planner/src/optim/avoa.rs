//! African Vultures Optimization Algorithm (AVOA): B. Abdollahzadeh, F. S. Gharehchopogh,
//! S. Mirjalili, Computers & Industrial Engineering 158 (2021) 107408,
//! doi:10.1016/j.cie.2021.107408. A port of the authors' MATLAB code; what it keeps and
//! where it departs: `docs/porting-notes.md#avoa--avoars`. "eq n" are the seed paper's.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::algorithm::{check, probability};
use super::{Objective, Optimizer, ParamError, Rng, Swarm, levy::Levy};

mod best;
pub(crate) use best::BestVultures;

/// AVOA's tunables; defaults from the paper and code.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AvoaParams {
    /// Probability of exploration rule eq 21 (else eq 22).
    pub p1: f64,
    /// Probability of accumulation (eq 26) when |F| < 0.5 (else aggressive, eq 27).
    pub p2: f64,
    /// Probability of siege fight (eq 23) when 0.5 <= |F| < 1 (else rotating flight, eq 24).
    pub p3: f64,
    /// Probability of following BV1 (the paper's L1 / B1).
    pub alpha: f64,
    /// Probability of following BV2 (L2 / B2); `alpha + betha = 1`.
    pub betha: f64,
    /// Exponent `w` of the starvation schedule (eq 19).
    pub gamma: f64,
    /// Lévy index `beta`, in (0, 2).
    pub beta: f64,
}

impl Default for AvoaParams {
    fn default() -> Self {
        Self {
            p1: 0.6,
            p2: 0.4,
            p3: 0.6,
            alpha: 0.8,
            betha: 0.2,
            gamma: 2.5,
            beta: 1.5,
        }
    }
}

/// Check `alpha`, `betha` (a fixed two-way roulette) and `gamma`.
pub(crate) fn check_roulette(alpha: f64, betha: f64, gamma: f64) -> Result<(), ParamError> {
    probability("alpha", alpha)?;
    probability("betha", betha)?;
    check(
        "betha",
        betha,
        (alpha + betha - 1.0).abs() < 1e-9,
        "1 - alpha",
    )?;
    check(
        "gamma",
        gamma,
        gamma.is_finite() && gamma > 0.0,
        "finite and > 0",
    )?;
    Ok(())
}

/// Rate of starvation, its once-per-iteration part (eqs 19-20 as coded): the code's `P1 =
/// (2 rand + 1)(1 - tau) + a` with `a = h (sin^w(pi/2 tau) + cos(pi/2 tau) - 1)`, `h ~ U(-2, 2)`.
pub(crate) fn starvation(tau: f64, gamma: f64, rng: &mut Rng) -> f64 {
    let h = rng.random_range(-2.0..2.0);
    let angle = std::f64::consts::FRAC_PI_2 * tau;
    let a = h * (angle.sin().powf(gamma) + angle.cos() - 1.0);
    (2.0 * rng.random::<f64>() + 1.0) * (1.0 - tau) + a
}

/// Satiation `F` of one vulture: `P1 (2 rand - 1)`.
pub(crate) fn satiation(p1_iter: f64, rng: &mut Rng) -> f64 {
    p1_iter * (2.0 * rng.random::<f64>() - 1.0)
}

/// Exploration (|F| >= 1): eq 21 with probability `p1`, else eq 22 (scalar rands).
pub(crate) fn exploration(s: &mut Swarm, i: usize, r: &[f64], f_sat: f64, p1: f64, rng: &mut Rng) {
    let d = s.d;
    if rng.random::<f64>() < p1 {
        let x2 = 2.0 * rng.random::<f64>(); // X = 2 rand, the random motion
        for j in 0..d {
            let v = &mut s.x[i * d + j];
            *v = r[j] - (x2 * r[j] - *v).abs() * f_sat;
        }
    } else {
        let (rv2, rv3) = (rng.random::<f64>(), rng.random::<f64>());
        for j in 0..d {
            let (lb, ub) = (s.eval.lb[j], s.eval.ub[j]);
            s.x[i * d + j] = r[j] - f_sat + rv2 * ((ub - lb) * rv3 + lb);
        }
    }
}

/// Exploitation (|F| < 1), the branch structure of `exploitation.m`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn exploitation(
    s: &mut Swarm,
    i: usize,
    bv: &BestVultures,
    r: &[f64],
    f_sat: f64,
    p: &AvoaParams,
    levy: &Levy,
    rng: &mut Rng,
) {
    if f_sat.abs() < 0.5 {
        if rng.random::<f64>() < p.p2 {
            accumulation(s, i, bv, f_sat);
        } else {
            aggressive_competition(s, i, r, f_sat, levy, rng);
        }
    } else if rng.random::<f64>() < p.p3 {
        siege_fight(s, i, r, f_sat, rng);
    } else {
        rotating_flight(s, i, r, rng);
    }
}

/// Siege fight (eq 23): `X <- |2 rand R - X| (F + rand) - (R - X)`.
pub(crate) fn siege_fight(s: &mut Swarm, i: usize, r: &[f64], f_sat: f64, rng: &mut Rng) {
    let (x2, rv4) = (2.0 * rng.random::<f64>(), rng.random::<f64>());
    for (x, &rj) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(r) {
        *x = (x2 * rj - *x).abs() * (f_sat + rv4) - (rj - *x);
    }
}

/// Rotating flight (eq 24 as coded: cos for S1, sin for S2, of the current position).
pub(crate) fn rotating_flight(s: &mut Swarm, i: usize, r: &[f64], rng: &mut Rng) {
    let (rv5, rv6) = (rng.random::<f64>(), rng.random::<f64>());
    let tau = std::f64::consts::TAU;
    for (x, &rj) in s.x[i * s.d..(i + 1) * s.d].iter_mut().zip(r) {
        let s1 = rj * (rv5 * *x / tau) * x.cos();
        let s2 = rj * (rv6 * *x / tau) * x.sin();
        *x = rj - (s1 + s2);
    }
}

/// Accumulation of vultures around the food (eq 26, element-wise, no epsilon).
pub(crate) fn accumulation(s: &mut Swarm, i: usize, bv: &BestVultures, f_sat: f64) {
    for ((x, &b1), &b2) in s.x[i * s.d..(i + 1) * s.d]
        .iter_mut()
        .zip(&bv.bv1)
        .zip(&bv.bv2)
    {
        let a1 = b1 - (b1 * *x) / (b1 - *x * *x) * f_sat;
        let a2 = b2 - (b2 * *x) / (b2 - *x * *x) * f_sat;
        *x = (a1 + a2) / 2.0;
    }
}

/// Aggressive competition for food (eq 27): `X <- R - |R - X| F LF(D)`.
pub(crate) fn aggressive_competition(
    s: &mut Swarm,
    i: usize,
    r: &[f64],
    f_sat: f64,
    levy: &Levy,
    rng: &mut Rng,
) {
    levy.fill(&mut s.scratch.levy, rng);
    let row = &mut s.x[i * s.d..(i + 1) * s.d];
    for ((x, &rj), &lf) in row.iter_mut().zip(r).zip(&s.scratch.levy) {
        *x = rj - (rj - *x).abs() * f_sat * lf;
    }
}

/// The documented guard: NaN -> previous coordinate (`scratch.prev`), +-inf -> the bound.
pub(crate) fn guard_non_finite(s: &mut Swarm, i: usize) {
    for j in 0..s.d {
        let v = &mut s.x[i * s.d + j];
        if v.is_nan() {
            *v = s.scratch.prev[j];
        } else if v.is_infinite() {
            *v = if *v > 0.0 { s.eval.ub[j] } else { s.eval.lb[j] };
        }
    }
}

/// African Vultures Optimization Algorithm.
#[derive(Debug, Clone, Default)]
pub struct Avoa {
    p: AvoaParams,
    levy: Levy,
    bv: BestVultures,
}

impl Avoa {
    /// AVOA with `p`, checked once.
    pub fn new(p: AvoaParams) -> Result<Self, ParamError> {
        for (name, v) in [("p1", p.p1), ("p2", p.p2), ("p3", p.p3)] {
            probability(name, v)?;
        }
        check_roulette(p.alpha, p.betha, p.gamma)?;
        Ok(Self {
            p,
            levy: Levy::new(p.beta)?,
            bv: BestVultures::default(),
        })
    }
}

impl Optimizer for Avoa {
    fn name(&self) -> &'static str {
        "AVOA"
    }

    fn init(&mut self, s: &mut Swarm, _: &dyn Objective, _: &mut Rng) {
        self.bv.reset(s.d);
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        for i in 0..s.n {
            let fi = s.evaluate(f, i);
            self.bv.offer(s.row(i), fi);
        }
        let p1_iter = starvation(s.tau, self.p.gamma, rng);
        for i in 0..s.n {
            s.scratch.prev.copy_from_slice(&s.x[i * s.d..(i + 1) * s.d]);
            let f_sat = satiation(p1_iter, rng); // F, the satiation rate
            let r = self.bv.select(self.p.alpha, rng); // R, one of the two best vultures
            if f_sat.abs() >= 1.0 {
                exploration(s, i, r, f_sat, self.p.p1, rng);
            } else {
                exploitation(s, i, &self.bv, r, f_sat, &self.p, &self.levy, rng);
            }
            guard_non_finite(s, i);
        }
        s.clamp_all();
    }
}

#[cfg(test)]
mod tests;
