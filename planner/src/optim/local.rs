//! A small deterministic local refinement: Hooke-Jeeves pattern search inside the box.
//!
//! R. Hooke, T. A. Jeeves, "'Direct search' solution of numerical and statistical problems",
//! J. ACM 8 (1961) 212-229. Exploratory moves try `+step` then `-step` on each coordinate
//! and keep any strict improvement; a successful exploration is followed by pattern moves
//! `x + (x - x_prev)` for as long as they keep improving; a failed one halves every step.
//! Trial points are clamped to the box. The planner polishes the best agent with it at the
//! end of a time budget. No randomness, no allocation after [`LocalScratch::new`].

use super::Objective;

/// Buffers and step sizes for [`refine`].
#[derive(Debug, Clone)]
pub struct LocalScratch {
    prev: Vec<f64>,
    trial: Vec<f64>,
    step: Vec<f64>,
    /// Initial step per coordinate, as a fraction of that coordinate's range (default 0.01).
    pub initial_step: f64,
    /// Stop once every step is below this fraction of its range (default 1e-10).
    pub min_step: f64,
}

impl LocalScratch {
    /// Buffers for `dim`-dimensional problems, default step sizes.
    pub fn new(dim: usize) -> Self {
        let z = vec![0.0; dim];
        Self {
            prev: z.clone(),
            trial: z.clone(),
            step: z,
            initial_step: 0.01,
            min_step: 1e-10,
        }
    }
}

/// Polish `x` (cost `fx`) with at most `max_evals` calls of `f`; returns the calls used.
///
/// `x` and `fx` only ever change to a strictly better point, so `fx` never rises (a NaN
/// `fx` is never improved upon). A `x` or scratch of the wrong length is left untouched.
pub fn refine(
    f: &dyn Objective,
    x: &mut [f64],
    fx: &mut f64,
    max_evals: u64,
    sc: &mut LocalScratch,
) -> u64 {
    let d = f.dim();
    if x.len() != d || sc.trial.len() != d {
        return 0;
    }
    let range = |j: usize| {
        let r = f.upper(j) - f.lower(j);
        if r.is_finite() && r > 0.0 { r } else { 1.0 }
    };
    for j in 0..d {
        sc.step[j] = sc.initial_step * range(j);
    }
    let mut probe = Probe {
        f,
        evals: 0,
        max: max_evals,
    };
    loop {
        sc.trial.copy_from_slice(x);
        let mut ft = *fx;
        let mut more = probe.explore(&mut sc.trial, &mut ft, &sc.step);
        if ft < *fx {
            while ft < *fx {
                sc.prev.copy_from_slice(x);
                x.copy_from_slice(&sc.trial);
                *fx = ft;
                if !more {
                    break;
                }
                for j in 0..d {
                    sc.trial[j] = probe.clamp(j, 2.0 * x[j] - sc.prev[j]); // pattern move
                }
                match probe.cost(&sc.trial) {
                    Some(c) => ft = c,
                    None => break,
                }
                more = probe.explore(&mut sc.trial, &mut ft, &sc.step);
            }
        } else {
            sc.step.iter_mut().for_each(|s| *s *= 0.5);
            if (0..d).all(|j| sc.step[j] < sc.min_step * range(j)) {
                break;
            }
        }
        if !more || probe.evals >= probe.max {
            break;
        }
    }
    probe.evals
}

/// Counted, capped evaluation.
struct Probe<'a> {
    f: &'a dyn Objective,
    evals: u64,
    max: u64,
}

impl Probe<'_> {
    /// Cost of `x`, or `None` once the cap is reached.
    fn cost(&mut self, x: &[f64]) -> Option<f64> {
        (self.evals < self.max).then(|| {
            self.evals += 1;
            let c = self.f.cost(x);
            if c.is_nan() { f64::INFINITY } else { c }
        })
    }

    fn clamp(&self, j: usize, v: f64) -> f64 {
        v.max(self.f.lower(j)).min(self.f.upper(j))
    }

    /// Exploratory moves around `t` (cost `ft`), updated in place; false once out of budget.
    fn explore(&mut self, t: &mut [f64], ft: &mut f64, step: &[f64]) -> bool {
        for j in 0..t.len() {
            let orig = t[j];
            let mut improved = false;
            for cand in [orig + step[j], orig - step[j]] {
                t[j] = self.clamp(j, cand);
                if t[j] == orig {
                    continue;
                }
                let Some(c) = self.cost(t) else {
                    t[j] = orig;
                    return false;
                };
                if c < *ft {
                    *ft = c;
                    improved = true;
                    break;
                }
            }
            if !improved {
                t[j] = orig;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::testfns::{Rosenbrock, Sphere};

    #[test]
    fn polishes_rosenbrock_from_the_classic_start() {
        let f = Rosenbrock::new(2);
        let (mut x, mut sc) = ([-1.2, 1.0], LocalScratch::new(2));
        let mut fx = f.cost(&x);
        let used = refine(&f, &mut x, &mut fx, 20_000, &mut sc);
        assert!(used <= 20_000 && fx < 1e-6, "f = {fx} after {used}");
        assert_eq!(fx, f.cost(&x));
    }

    #[test]
    fn solves_a_shifted_sphere_and_respects_the_cap() {
        let f = Sphere::shifted(6, 3.7);
        let mut sc = LocalScratch::new(6);
        let mut x = [10.0, -20.0, 5.0, 0.0, 50.0, -3.0];
        let mut fx = f.cost(&x);
        let used = refine(&f, &mut x, &mut fx, 5_000, &mut sc);
        assert!(fx < 1e-12 && used <= 5_000, "{fx} {used}");
        let (mut y, mut fy) = ([10.0; 6], f.cost(&[10.0; 6]));
        assert_eq!(refine(&f, &mut y, &mut fy, 7, &mut sc), 7);
        assert!(fy < f.cost(&[10.0; 6]));
    }

    #[test]
    fn never_worsens_and_stays_in_the_box() {
        let f = Sphere::shifted(3, 150.0); // optimum outside the box: ends on the boundary
        let mut sc = LocalScratch::new(3);
        let mut x = [99.0, 0.0, -100.0];
        let mut fx = f.cost(&x);
        let before = fx;
        refine(&f, &mut x, &mut fx, 3_000, &mut sc);
        assert!(fx < before && x.iter().all(|v| (-100.0..=100.0).contains(v)));
        assert!(x.iter().all(|v| (v - 100.0).abs() < 1e-6), "{x:?}");
        let mut fake = -1.0; // a caller's fx below every cost: nothing can be accepted
        let mut z = [0.0; 3];
        refine(&f, &mut z, &mut fake, 100, &mut sc);
        assert_eq!((z, fake), ([0.0; 3], -1.0));
    }
}
