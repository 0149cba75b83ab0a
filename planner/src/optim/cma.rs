//! (1+1)-CMA-ES: a local polisher that learns the direction of a narrow valley.
//!
//! C. Igel, T. Suttorp, N. Hansen, "A computational efficient covariance matrix update and a
//! (1+1)-CMA for evolution strategies", GECCO 2006, doi:10.1145/1143997.1144082 (the
//! success-rule step size and the rank-one covariance update of its Fig. 1 and 2; the
//! Cholesky factor is recomputed from the covariance after each success, which costs
//! O(D³) ≈ 100 flops at D = 6, far below one path evaluation).
//!
//! The path cost's penalty term makes the optimum sit on a curved ridge where coordinate
//! searches stall; an adapted covariance follows it. Trial points are clamped to the box.
//! Deterministic for a given RNG; no allocation after [`CmaScratch::new`].

use rand::Rng as _;
use rand_distr::StandardNormal;

use super::{Allowance, Budget, Objective, Rng};

/// Buffers and state of the polisher.
#[derive(Debug, Clone)]
pub struct CmaScratch {
    d: usize,
    cov: Vec<f64>,
    chol: Vec<f64>,
    pc: Vec<f64>,
    z: Vec<f64>,
    y: Vec<f64>,
    trial: Vec<f64>,
    /// Initial step size as a fraction of each coordinate's range (default 0.005).
    pub initial_sigma: f64,
    /// Stop when the step size falls below this fraction of the range (default 1e-9).
    pub min_sigma: f64,
}

impl CmaScratch {
    /// Buffers for `dim`-dimensional problems.
    pub fn new(dim: usize) -> Self {
        Self {
            d: dim,
            cov: vec![0.0; dim * dim],
            chol: vec![0.0; dim * dim],
            pc: vec![0.0; dim],
            z: vec![0.0; dim],
            y: vec![0.0; dim],
            trial: vec![0.0; dim],
            initial_sigma: 0.005,
            min_sigma: 1e-9,
        }
    }
}

/// How many evaluations pass between two clock checks of [`polish`] under a time budget.
pub const CHECK_EVERY: u64 = 16;

/// Polishes `x` (cost `fx`) until `allowance` is used (an evaluation budget is met exactly,
/// a time budget is checked every [`CHECK_EVERY`] evaluations, an iteration budget counts
/// evaluations) or the step size has collapsed; returns the calls of `f` used. `x`/`fx` only
/// change to a point at least as good (ties accepted, as the paper does).
pub fn polish(
    f: &dyn Objective,
    x: &mut [f64],
    fx: &mut f64,
    allowance: &Allowance,
    s: &mut CmaScratch,
    rng: &mut Rng,
) -> u64 {
    let d = s.d;
    if x.len() != d || f.dim() != d || d == 0 {
        return 0;
    }
    let n = d as f64;
    // Strategy parameters of Igel et al. (2006), Table 1.
    let damping = 1.0 + n / 2.0;
    let p_target = 2.0 / 11.0;
    let c_p = 1.0 / 12.0;
    let c_c = 2.0 / (n + 2.0);
    let c_cov = 2.0 / (n * n + 6.0);
    let p_thresh = 0.44;

    let range = (0..d)
        .map(|j| f.upper(j) - f.lower(j))
        .fold(0.0_f64, |a, r| if r.is_finite() { a.max(r) } else { a })
        .max(1e-12);
    let mut sigma = s.initial_sigma * range;
    let mut p_succ = p_target;
    s.cov.iter_mut().for_each(|c| *c = 0.0);
    s.chol.iter_mut().for_each(|c| *c = 0.0);
    for j in 0..d {
        s.cov[j * d + j] = 1.0;
        s.chol[j * d + j] = 1.0;
    }
    s.pc.iter_mut().for_each(|v| *v = 0.0);

    let max_evals = match allowance.budget() {
        Budget::Evaluations(e) => e,
        Budget::Iterations(t) => t as u64,
        Budget::Time(_) => u64::MAX,
    };
    let mut evals = 0;
    while evals < max_evals && sigma > s.min_sigma * range {
        if evals % CHECK_EVERY == 0 && allowance.exhausted(evals) {
            break;
        }
        for zj in s.z.iter_mut() {
            *zj = rng.sample(StandardNormal);
        }
        for i in 0..d {
            let row = &s.chol[i * d..i * d + i + 1];
            s.y[i] = row.iter().zip(&s.z).map(|(a, z)| a * z).sum();
            s.trial[i] = (x[i] + sigma * s.y[i]).clamp(f.lower(i), f.upper(i));
        }
        let ft = f.cost(&s.trial);
        evals += 1;
        let success = ft <= *fx;
        p_succ = (1.0 - c_p) * p_succ + if success { c_p } else { 0.0 };
        sigma *= ((p_succ - p_target) / (damping * (1.0 - p_target))).exp();
        if !success {
            continue;
        }
        x.copy_from_slice(&s.trial);
        *fx = ft;
        // Covariance update (rank one along the evolution path).
        if p_succ < p_thresh {
            let k = (c_c * (2.0 - c_c)).sqrt();
            for i in 0..d {
                s.pc[i] = (1.0 - c_c) * s.pc[i] + k * s.y[i];
            }
            for i in 0..d {
                for j in 0..d {
                    s.cov[i * d + j] = (1.0 - c_cov) * s.cov[i * d + j] + c_cov * s.pc[i] * s.pc[j];
                }
            }
        } else {
            for i in 0..d {
                s.pc[i] *= 1.0 - c_c;
            }
            let keep = 1.0 - c_cov + c_cov * c_c * (2.0 - c_c);
            for i in 0..d {
                for j in 0..d {
                    s.cov[i * d + j] = keep * s.cov[i * d + j] + c_cov * s.pc[i] * s.pc[j];
                }
            }
        }
        if !cholesky(&s.cov, &mut s.chol, d) {
            // Numerically broken covariance: restart the shape, keep the point and step.
            for i in 0..d {
                for j in 0..d {
                    let v = if i == j { 1.0 } else { 0.0 };
                    s.cov[i * d + j] = v;
                    s.chol[i * d + j] = v;
                }
            }
        }
    }
    evals
}

/// Lower Cholesky factor `l` of the symmetric `a` (row-major, d × d); false if not positive.
fn cholesky(a: &[f64], l: &mut [f64], d: usize) -> bool {
    for i in 0..d {
        for j in 0..=i {
            let mut sum = a[i * d + j];
            for k in 0..j {
                sum -= l[i * d + k] * l[j * d + k];
            }
            if i == j {
                if !(sum > 0.0 && sum.is_finite()) {
                    return false;
                }
                l[i * d + i] = sum.sqrt();
            } else {
                l[i * d + j] = sum / l[j * d + j];
            }
        }
        for j in i + 1..d {
            l[i * d + j] = 0.0;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;
    use crate::optim::Clock;
    use crate::optim::testfns::{Rosenbrock, Sphere};

    fn evals(n: u64) -> Allowance {
        Allowance::new(Budget::Evaluations(n), Clock::start())
    }

    #[test]
    fn polish_solves_rosenbrock_valley() {
        let f = Rosenbrock::new(6);
        let mut x = vec![-1.0; 6];
        let mut fx = f.cost(&x);
        let mut s = CmaScratch::new(6);
        s.initial_sigma = 0.05;
        let mut rng = Rng::seed_from_u64(1);
        let used = polish(&f, &mut x, &mut fx, &evals(60_000), &mut s, &mut rng);
        assert!(used <= 60_000);
        assert!(fx < 1e-8, "rosenbrock 6-D after {used} evals: {fx}");
    }

    #[test]
    fn polish_never_worsens_and_respects_cap() {
        let f = Sphere::shifted(6, 3.0);
        let mut x = vec![0.5; 6];
        let before = f.cost(&x);
        let mut fx = before;
        let mut s = CmaScratch::new(6);
        let mut rng = Rng::seed_from_u64(2);
        assert_eq!(
            polish(&f, &mut x, &mut fx, &evals(37), &mut s, &mut rng),
            37
        );
        assert!(fx <= before);
        assert_eq!(fx, f.cost(&x));
    }

    #[test]
    fn polish_is_deterministic_per_seed() {
        let f = Rosenbrock::new(4);
        let run = |seed| {
            let mut x = vec![0.0; 4];
            let mut fx = f.cost(&x);
            let mut s = CmaScratch::new(4);
            polish(
                &f,
                &mut x,
                &mut fx,
                &evals(2000),
                &mut s,
                &mut Rng::seed_from_u64(seed),
            );
            (x, fx)
        };
        assert_eq!(run(7).1.to_bits(), run(7).1.to_bits());
        assert_ne!(run(7).0, run(8).0);
    }

    #[test]
    fn polish_stops_when_its_time_is_up() {
        let f = Sphere::shifted(6, 3.0);
        let mut x = vec![0.5; 6];
        let mut fx = f.cost(&x);
        let mut s = CmaScratch::new(6);
        let mut rng = Rng::seed_from_u64(3);
        let none = Allowance::new(Budget::Time(std::time::Duration::ZERO), Clock::start());
        assert_eq!(polish(&f, &mut x, &mut fx, &none, &mut s, &mut rng), 0);
        let hour = Allowance::new(
            Budget::Time(std::time::Duration::from_secs(3600)),
            Clock::start(),
        );
        let used = polish(&f, &mut x, &mut fx, &hour, &mut s, &mut rng);
        // Not the clock: the step size collapsed on the sphere.
        assert!(used > 0 && fx < 1e-12, "{used} {fx}");
    }

    #[test]
    fn cholesky_of_identity_and_a_known_matrix() {
        let mut l = vec![0.0; 4];
        assert!(cholesky(&[4.0, 2.0, 2.0, 3.0], &mut l, 2));
        assert!((l[0] - 2.0).abs() < 1e-15 && (l[2] - 1.0).abs() < 1e-15);
        assert!((l[3] - 2f64.sqrt()).abs() < 1e-15 && l[1] == 0.0);
        assert!(!cholesky(&[1.0, 2.0, 2.0, 1.0], &mut l, 2));
    }
}
