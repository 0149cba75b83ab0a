//! Lévy flight steps (Mantegna's method), shared by HHO's dives and AVOA's aggressive
//! competition.
//!
//! As in both original MATLAB codes (`Levy` in HHO.m, `levyFlight.m` in AVOA):
//! `u = sigma * randn(1, D)`, `v = randn(1, D)`, `LF = u ./ |v|.^(1/beta)`, with
//! `sigma = [Gamma(1+beta) sin(pi beta/2) / (Gamma((1+beta)/2) beta 2^((beta-1)/2))]^(1/beta)`
//! (seed paper eq 12, whose "2(beta-1)/2" means `2^((beta-1)/2)`). There is NO 0.01 factor:
//! the seed's eq 11 and the HHO paper print one, neither code has it.

use rand_distr::{Distribution, StandardNormal};

use super::{ParamError, Rng, algorithm::check};

/// A Lévy-stable step generator of index `beta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levy {
    beta: f64,
    sigma: f64,
}

impl Levy {
    /// Steps of index `beta`, which must lie in (0, 2).
    pub fn new(beta: f64) -> Result<Self, ParamError> {
        check("beta", beta, beta > 0.0 && beta < 2.0, "in (0, 2)")?;
        Ok(Self {
            beta,
            sigma: mantegna_sigma(beta),
        })
    }

    /// Scale `sigma` of the numerator `u`.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Fill `out` with one Lévy vector: all `u` draws first, then all `v` (MATLAB order).
    pub fn fill(&self, out: &mut [f64], rng: &mut Rng) {
        for o in out.iter_mut() {
            let u: f64 = StandardNormal.sample(rng);
            *o = self.sigma * u;
        }
        for o in out.iter_mut() {
            let v: f64 = StandardNormal.sample(rng);
            *o /= v.abs().powf(1.0 / self.beta);
        }
    }
}

impl Default for Levy {
    /// `beta = 1.5`, the value of both papers.
    fn default() -> Self {
        Self {
            beta: 1.5,
            sigma: mantegna_sigma(1.5),
        }
    }
}

/// Mantegna's `sigma_u` for index `beta` (0.6965745... for 1.5).
pub fn mantegna_sigma(beta: f64) -> f64 {
    let num = gamma(1.0 + beta) * (std::f64::consts::PI * beta / 2.0).sin();
    let den = gamma((1.0 + beta) / 2.0) * beta * 2f64.powf((beta - 1.0) / 2.0);
    (num / den).powf(1.0 / beta)
}

/// Gamma function for `x > 0` (Lanczos, g = 7, nine terms; relative error ~1e-15).
fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return pi / ((pi * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let a = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |a, (k, c)| a + c / (x + k as f64 + 1.0));
    let t = x + G + 0.5;
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn gamma_matches_known_values() {
        assert!((gamma(5.0) - 24.0).abs() < 1e-12);
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-14);
        assert!((gamma(2.5) - 1.329_340_388_179_137).abs() < 1e-14);
    }

    #[test]
    fn sigma_for_beta_1_5() {
        // Python math.gamma gives 0.6965745025576967.
        assert!((Levy::new(1.5).unwrap().sigma() - 0.696_574_502_557_696_7).abs() < 1e-13);
    }

    #[test]
    fn beta_outside_0_2_is_rejected() {
        for b in [0.0, 2.0, -1.0, f64::NAN] {
            assert!(Levy::new(b).is_err(), "{b}");
        }
    }

    #[test]
    fn steps_have_the_heavy_tail_of_the_unscaled_flight() {
        // Reference from 2e6 Python draws: P(|LF| > 5) = 0.0356, median |LF| = 0.631.
        // A 0.01 factor or a wrong sigma would move both far outside these bands.
        let levy = Levy::new(1.5).unwrap();
        let mut rng = Rng::seed_from_u64(11);
        let mut v = vec![0.0; 200_000];
        for chunk in v.chunks_mut(8) {
            levy.fill(chunk, &mut rng);
        }
        let tail = v.iter().filter(|x| x.abs() > 5.0).count() as f64 / v.len() as f64;
        let mut a: Vec<f64> = v.iter().map(|x| x.abs()).collect();
        a.sort_by(f64::total_cmp);
        assert!((0.032..0.039).contains(&tail), "{tail}");
        assert!((a[a.len() / 2] - 0.631).abs() < 0.02, "{}", a[a.len() / 2]);
    }
}
