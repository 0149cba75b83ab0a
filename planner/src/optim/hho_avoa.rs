//! HHO-AVOA, the hybrid of the seed paper.
//!
//! "A Hybrid HHO-AVOA for Path Planning of a Differential Wheeled Mobile Robot in Static and
//! Dynamic Environments" (the seed paper of this project, `paper-hho-avoa.txt`), §II-D and
//! Algorithm 3: "AVOA for global exploration, and when the value of F falls below 1, the
//! algorithm seamlessly transitions to the HHO strategy for local exploitation".
//!
//! The "recommended reading" of Algorithm 3 (notes §9 items 16-19, §11), composed from the
//! [`avoa`] and [`hho`] phase functions, none copied:
//! ONE population (Alg 3 initialises hawks too but never uses them); each iteration
//! evaluates every agent and updates the AVOA memories BV1/BV2; draws AVOA's per-iteration
//! starvation term; then per agent `F` and `R`: `|F| >= 1` -> AVOA exploration (eqs 21/22);
//! `|F| < 1` -> HHO's four besiege moves (eqs 7, 8, 13, 14) with the rabbit = BV1, an
//! escaping energy `E = 2 (1 - tau)(2 rand - 1)` drawn per agent (Alg 3 never defines E),
//! thresholds on `|E|`, `X_m` = current population mean, greedy dives. Because the gate is
//! `F`, besieging agents may have `|E|` up to 2 early on (soft moves). Saturation to the
//! box at the end of the iteration, dives as in HHO (unclamped unless `clamp_dives`).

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

    /// Share of agents sent to AVOA exploration, and evaluations per agent, at fixed `tau`.
    fn shares(tau: f64) -> (f64, f64) {
        let (f, mut rng) = (Sphere::new(6), Rng::seed_from_u64(8));
        let (mut s, mut h) = (Swarm::new(&f, 100), HhoAvoa::default());
        (0..100).for_each(|i| s.place_uniform(i, &mut rng));
        h.init(&mut s, &f, &mut rng);
        s.tau = tau;
        let mut explored = 0;
        for _ in 0..50 {
            h.step(&mut s, &f, &mut rng);
            explored += h.last_explorations();
        }
        (explored as f64 / 5000.0, s.eval.evals() as f64 / 5000.0)
    }

    #[test]
    fn explores_exactly_when_f_reaches_one() {
        // tau = 0: P(|F| >= 1) = 1 - ln(3)/2 = 0.4507 (F as in AVOA; sd over 50 iterations
        // is dominated by the per-iteration P1, about 0.02).
        let (early, _) = shares(0.0);
        assert!((early - (1.0 - 3f64.ln() / 2.0)).abs() < 0.08, "{early}");
        // tau >= 0.9: |F| < 0.56, never exploration.
        assert_eq!(shares(0.9).0, 0.0);
    }

    #[test]
    fn exploitation_is_hho_besiege_with_its_greedy_dives() {
        // Only HHO's dives call the objective inside the sweep: with r < 0.5 (half the
        // agents) one or two extra calls each. AVOA's exploitation would make none.
        let (_, per_agent) = shares(0.95);
        assert!((1.4..2.0).contains(&per_agent), "{per_agent}");
    }
}
