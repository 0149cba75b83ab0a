//! HHO-AVOA, the hybrid of the seed paper (§II-D, Algorithm 3): AVOA's exploration while
//! the satiation `|F| >= 1`, HHO's besiege moves with the rabbit = BV1 once `|F| < 1`; one
//! population, composed from the [`avoa`] and [`hho`] phase functions. The reading of
//! Algorithm 3 and its sources: `docs/porting-notes.md#hho-avoa-the-hybrid--hho_avoars`.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::avoa::{self, BestVultures};
use super::hho::{self, Dive};
use super::{Objective, Optimizer, ParamError, Rng, Swarm, algorithm::probability, levy::Levy};

/// The hybrid's tunables: AVOA's for exploration and the choice of `R`, HHO's for the dives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HhoAvoaParams {
    /// Probability of AVOA exploration rule eq 21 (else eq 22).
    pub p1: f64,
    /// Probability that `R` is BV1.
    pub alpha: f64,
    /// Probability that `R` is BV2; `alpha + betha = 1`.
    pub betha: f64,
    /// Exponent `w` of AVOA's starvation schedule (eq 19).
    pub gamma: f64,
    /// Lévy index of the dives.
    pub beta: f64,
    /// Clamp HHO's dive candidates to the box before evaluating them.
    pub clamp_dives: bool,
}

impl Default for HhoAvoaParams {
    fn default() -> Self {
        Self {
            p1: 0.6,
            alpha: 0.8,
            betha: 0.2,
            gamma: 2.5,
            beta: 1.5,
            clamp_dives: false,
        }
    }
}

/// The HHO-AVOA hybrid.
#[derive(Debug, Clone)]
pub struct HhoAvoa {
    p: HhoAvoaParams,
    dive: Dive,
    bv: BestVultures,
    explorations: usize,
}

impl HhoAvoa {
    /// The hybrid with `p`, checked once.
    pub fn new(p: HhoAvoaParams) -> Result<Self, ParamError> {
        probability("p1", p.p1)?;
        avoa::check_roulette(p.alpha, p.betha, p.gamma)?;
        let dive = Dive {
            levy: Levy::new(p.beta)?,
            clamp: p.clamp_dives,
        };
        Ok(Self {
            p,
            dive,
            bv: BestVultures::default(),
            explorations: 0,
        })
    }

    /// Agents that took AVOA's exploration (`|F| >= 1`) in the last step.
    pub fn last_explorations(&self) -> usize {
        self.explorations
    }
}

impl Default for HhoAvoa {
    fn default() -> Self {
        let dive = Dive {
            levy: Levy::default(),
            clamp: false,
        };
        Self {
            p: HhoAvoaParams::default(),
            dive,
            bv: BestVultures::default(),
            explorations: 0,
        }
    }
}

impl Optimizer for HhoAvoa {
    fn name(&self) -> &'static str {
        "HHO-AVOA"
    }

    fn init(&mut self, s: &mut Swarm, _: &dyn Objective, _: &mut Rng) {
        self.bv.reset(s.d);
    }

    fn step(&mut self, s: &mut Swarm, f: &dyn Objective, rng: &mut Rng) {
        for i in 0..s.n {
            let fi = s.evaluate(f, i); // Alg 3 line 4
            self.bv.offer(s.row(i), fi); // lines 5-6: BV1, BV2
        }
        let p1_iter = avoa::starvation(s.tau, self.p.gamma, rng);
        let e1 = 2.0 * (1.0 - s.tau);
        self.explorations = 0;
        for i in 0..s.n {
            let f_sat = avoa::satiation(p1_iter, rng); // line 9: F (eq 20)
            let r = self.bv.select(self.p.alpha, rng); // line 8: R (eq 17)
            if f_sat.abs() >= 1.0 {
                self.explorations += 1; // lines 10-15
                avoa::exploration(s, i, r, f_sat, self.p.p1, rng);
            } else {
                let e = e1 * (2.0 * rng.random::<f64>() - 1.0); // HHO's E (eqs 2-3)
                let u = rng.random::<f64>(); // escape chance
                hho::exploitation(s, i, &self.bv.bv1, e, u, &self.dive, f, rng); // lines 16-25
            }
        }
        s.clamp_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::testfns::Sphere;
    use rand::SeedableRng;

    /// Share of agents sent to AVOA exploration over `iters` steps at fixed `tau`, and
    /// evaluations per agent.
    fn shares(tau: f64, iters: usize) -> (f64, f64) {
        let (f, mut rng) = (Sphere::new(6), Rng::seed_from_u64(8));
        let (mut s, mut h) = (Swarm::new(&f, 100), HhoAvoa::default());
        (0..100).for_each(|i| s.place_uniform(i, &mut rng));
        h.init(&mut s, &f, &mut rng);
        s.tau = tau;
        let mut explored = 0;
        for _ in 0..iters {
            h.step(&mut s, &f, &mut rng);
            explored += h.last_explorations();
        }
        let agent_steps = (100 * iters) as f64;
        (
            explored as f64 / agent_steps,
            s.eval.evals() as f64 / agent_steps,
        )
    }

    /// P(|F| >= 1) at `tau` for AVOA's `F = P1 (2 u - 1)`, `P1 = (2 r + 1)(1 - tau) + a`,
    /// `a = h (sin^2.5(pi tau / 2) + cos(pi tau / 2) - 1)`, `r ~ U(0, 1)`, `h ~ U(-2, 2)`:
    /// given P1 it is `max(0, 1 - 1/|P1|)`; midpoint rule over (r, h).
    fn p_f_explores(tau: f64) -> f64 {
        let angle = std::f64::consts::FRAC_PI_2 * tau;
        let c = angle.sin().powf(2.5) + angle.cos() - 1.0;
        let k = 400;
        let mut sum = 0.0;
        for i in 0..k {
            for j in 0..k {
                let (r, h) = (
                    (i as f64 + 0.5) / k as f64,
                    -2.0 + 4.0 * (j as f64 + 0.5) / k as f64,
                );
                let p1 = ((2.0 * r + 1.0) * (1.0 - tau) + h * c).abs();
                sum += (1.0 - 1.0 / p1).max(0.0);
            }
        }
        sum / (k * k) as f64
    }

    #[test]
    fn explores_exactly_when_f_reaches_one() {
        // The gate is AVOA's |F| (Alg 3), not HHO's |E| = 2 (1 - tau) |2 rand - 1|; the two
        // give different shares, so each case fails for the wrong gate.
        // tau = 0: |F| gives 1 - ln(3)/2 = 0.4507, |E| would give 0.5 (400 iterations: the
        // per-iteration P1 dominates the spread, sd about 0.009; |E|'s sd is 0.0025).
        let (early, _) = shares(0.0, 400);
        assert!((p_f_explores(0.0) - (1.0 - 3f64.ln() / 2.0)).abs() < 1e-4);
        assert!((early - p_f_explores(0.0)).abs() < 0.025, "{early}");
        // tau = 0.5: |E| = |2 rand - 1| < 1 never explores; |F| still does, P = 0.0994.
        let (half, _) = shares(0.5, 400);
        assert!((p_f_explores(0.5) - 0.0994).abs() < 1e-3);
        assert!((half - p_f_explores(0.5)).abs() < 0.02, "{half}");
        // tau >= 0.9: |F| < 0.56, never exploration (|E| could reach 0.2: no difference).
        assert_eq!(shares(0.9, 50).0, 0.0);
    }

    #[test]
    fn exploitation_is_hho_besiege_with_its_greedy_dives() {
        // Only HHO's dives call the objective inside the sweep: with r < 0.5 (half the
        // agents) one or two extra calls each. AVOA's exploitation would make none.
        let (_, per_agent) = shares(0.95, 50);
        assert!((1.4..2.0).contains(&per_agent), "{per_agent}");
    }
}
