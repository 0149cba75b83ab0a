//! African Vultures Optimization Algorithm (AVOA).
//!
//! B. Abdollahzadeh, F. S. Gharehchopogh, S. Mirjalili, "African vultures optimization
//! algorithm: A new nature-inspired metaheuristic algorithm for global optimization
//! problems", Computers & Industrial Engineering 158 (2021) 107408,
//! doi:10.1016/j.cie.2021.107408.
//!
//! A port of the authors' MATLAB code (`AVOA.m`, `exploration.m`, `exploitation.m`, after
//! the Aug 2021 `|2 rand R - X|` fixes; notes §2); "eq n" are the seed paper's numbers.
//! Each iteration: evaluate, update the MEMORIES BV1/BV2 (strict comparisons, BV2 only takes
//! a point strictly worse than BV1, the old BV1 is never demoted, so BV2 may stay at the zero
//! vector with cost inf); draw `h` and `2 rand + 1` once for the iteration; per vulture
//! `F = P1 (2 rand - 1)` and `R` = BV1 with the FIXED probability `alpha` (not eq 18's
//! fitness roulette); `|F| >= 1` explores, else exploits (|F| >= 0.5: siege fight with
//! probability `p3`, else rotating flight; |F| < 0.5: accumulation with probability `p2`,
//! else aggressive competition). Vultures move in place; the population is saturated to the
//! box at the end of the iteration. Deviation, documented: MATLAB lets the accumulation rule
//! divide by zero and keeps the NaN it may produce; here a non-finite coordinate falls back
//! to the vulture's previous value (NaN) or to the bound (+-inf).

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::algorithm::{check, probability};
use super::{Objective, Optimizer, ParamError, Rng, Swarm, levy::Levy};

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

/// The two best vultures, memories kept across iterations (phase "determining the best
/// vulture in any group").
#[derive(Debug, Clone, Default)]
pub(crate) struct BestVultures {
    pub(crate) bv1: Vec<f64>,
    pub(crate) f1: f64,
    pub(crate) bv2: Vec<f64>,
    pub(crate) f2: f64,
}

impl BestVultures {
    /// Zero vectors with cost inf, as MATLAB initialises them.
    pub(crate) fn reset(&mut self, d: usize) {
        *self = Self {
            bv1: vec![0.0; d],
            f1: f64::INFINITY,
            bv2: vec![0.0; d],
            f2: f64::INFINITY,
        };
    }

    /// MATLAB's two separate `if`s, the second one against the possibly updated BV1.
    pub(crate) fn offer(&mut self, x: &[f64], fx: f64) {
        if fx < self.f1 {
            self.f1 = fx;
            self.bv1.copy_from_slice(x);
        }
        if fx > self.f1 && fx < self.f2 {
            self.f2 = fx;
            self.bv2.copy_from_slice(x);
        }
    }

    /// `R` (eq 17): BV1 if `rand <= alpha` (cumulative roulette over `[alpha, betha]`).
    pub(crate) fn select(&self, alpha: f64, rng: &mut Rng) -> &[f64] {
        if rng.random::<f64>() <= alpha {
            &self.bv1
        } else {
            &self.bv2
        }
    }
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
mod tests {
    use super::*;
    use crate::optim::testfns::Sphere;
    use rand::SeedableRng;

    #[test]
    fn roulette_follows_bv1_with_probability_alpha() {
        let mut bv = BestVultures::default();
        bv.reset(1);
        bv.bv1[0] = 1.0;
        let mut rng = Rng::seed_from_u64(4);
        let hits = (0..20_000)
            .filter(|_| bv.select(0.8, &mut rng)[0] == 1.0)
            .count();
        assert!((hits as f64 / 20_000.0 - 0.8).abs() < 0.01, "{hits}"); // sd 0.003
    }

    #[test]
    fn bv2_is_a_memory_without_demotion() {
        let mut bv = BestVultures::default();
        bv.reset(1);
        for c in [5.0, 4.0, 3.0] {
            bv.offer(&[c], c); // strictly improving sweep: BV2 never set
        }
        assert_eq!(
            (bv.f1, bv.bv1[0], bv.f2, bv.bv2[0]),
            (3.0, 3.0, f64::INFINITY, 0.0)
        );
        bv.offer(&[4.5], 4.5);
        bv.offer(&[3.3], 3.0); // ties BV1: neither
        bv.offer(&[2.0], 2.0); // new BV1, the old one is not pushed down
        assert_eq!((bv.f1, bv.f2, bv.bv2[0]), (2.0, 4.5, 4.5));
    }

    fn exploring_share(tau: f64) -> f64 {
        let mut rng = Rng::seed_from_u64(9);
        let n = (0..20_000)
            .filter(|_| satiation(starvation(tau, 2.5, &mut rng), &mut rng).abs() >= 1.0);
        n.count() as f64 / 20_000.0
    }

    #[test]
    fn satiation_explores_early_and_never_late() {
        // tau = 0: a = 0, P1 = 2r + 1, P(|F| >= 1) = E[1 - 1/(2r+1)] = 1 - ln(3)/2.
        assert!((exploring_share(0.0) - (1.0 - 3f64.ln() / 2.0)).abs() < 0.012);
        // tau >= 0.9: |P1| <= 3 (1 - tau) + 2 |sin^2.5 + cos - 1| <= 0.56 < 1.
        assert_eq!(exploring_share(0.9), 0.0);
        assert_eq!(exploring_share(0.99), 0.0);
    }

    #[test]
    fn accumulation_division_by_zero_is_guarded() {
        let f = Sphere::new(2);
        let mut s = Swarm::new(&f, 1);
        let mut bv = BestVultures::default();
        bv.reset(2);
        bv.bv1.copy_from_slice(&[4.0, 0.0]);
        bv.bv2.copy_from_slice(&[4.0, 0.0]);
        s.row_mut(0).copy_from_slice(&[2.0, 0.0]); // 4 - 2^2 = 0 -> -inf; 0/0 -> NaN
        s.scratch.prev.copy_from_slice(&[7.0, 7.0]);
        accumulation(&mut s, 0, &bv, 0.3);
        assert!(s.row(0)[0] == f64::NEG_INFINITY && s.row(0)[1].is_nan());
        guard_non_finite(&mut s, 0);
        assert_eq!(s.row(0), [-100.0, 7.0]);
    }
}
