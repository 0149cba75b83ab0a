//! The population every optimizer works on, with its evaluation bookkeeping and scratch.
//!
//! Positions are stored flat, row-major (`N x D`), so an iteration touches one contiguous
//! buffer and allocates nothing. The [`Evaluator`] holds the search box, counts every call
//! of the objective and keeps the best point seen *inside the box* (a trial point evaluated
//! outside the box, like HHO's unclamped dives, never becomes the reported best). The
//! [`Scratch`] vectors are the temporaries of the papers (`X_m`, `Y`, `Z`, Lévy steps).

use rand::Rng as _;

use super::{Objective, Rng};

/// The search box plus the count of objective calls and the best in-box point seen.
#[derive(Debug, Clone)]
pub struct Evaluator {
    /// Lower bound per dimension.
    pub lb: Vec<f64>,
    /// Upper bound per dimension.
    pub ub: Vec<f64>,
    evals: u64,
    best_x: Vec<f64>,
    best_f: f64,
    has_best: bool,
}

impl Evaluator {
    /// The box of `f`, no evaluation yet, best cost `+inf`.
    pub fn new(f: &dyn Objective) -> Self {
        let d = f.dim();
        Self {
            lb: (0..d).map(|j| f.lower(j)).collect(),
            ub: (0..d).map(|j| f.upper(j)).collect(),
            evals: 0,
            best_x: vec![0.0; d],
            best_f: f64::INFINITY,
            has_best: false,
        }
    }

    /// Evaluate `x` (counted); NaN is read as `+inf`. If `x` lies in the box and beats the
    /// record strictly (or is the first in-box point), it becomes the best so far.
    pub fn cost(&mut self, f: &dyn Objective, x: &[f64]) -> f64 {
        self.evals += 1;
        let c = f.cost(x);
        let c = if c.is_nan() { f64::INFINITY } else { c };
        if (c < self.best_f || !self.has_best) && self.contains(x) {
            self.best_x.copy_from_slice(x);
            self.best_f = c;
            self.has_best = true;
        }
        c
    }

    /// Component-wise saturation into the box (NaN goes to the lower bound; never panics).
    pub fn clamp(&self, x: &mut [f64]) {
        for ((v, &lo), &hi) in x.iter_mut().zip(&self.lb).zip(&self.ub) {
            *v = v.max(lo).min(hi);
        }
    }

    /// Whether every coordinate of `x` lies in `[lb, ub]`.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.iter()
            .zip(&self.lb)
            .zip(&self.ub)
            .all(|((v, lo), hi)| lo <= v && v <= hi)
    }

    /// Objective calls so far.
    pub fn evals(&self) -> u64 {
        self.evals
    }

    /// Best in-box point so far (all zeros before the first evaluation).
    pub fn best_x(&self) -> &[f64] {
        &self.best_x
    }

    /// Whether some in-box point has been evaluated (then [`Self::best_x`] is that record).
    pub fn has_best(&self) -> bool {
        self.has_best
    }

    /// Cost of [`Self::best_x`] (`+inf` before the first in-box evaluation).
    pub fn best_f(&self) -> f64 {
        self.best_f
    }
}

/// Preallocated temporaries, each of length `D`, free for any phase function to use.
#[derive(Debug, Clone)]
pub struct Scratch {
    /// Population mean `X_m` (HHO eq 6 of the seed paper).
    pub mean: Vec<f64>,
    /// First dive candidate `Y` (HHO), or any trial point.
    pub y: Vec<f64>,
    /// Second dive candidate `Z` (HHO).
    pub z: Vec<f64>,
    /// A Lévy flight step.
    pub levy: Vec<f64>,
    /// Copy of an agent's previous position (AVOA's non-finite guard).
    pub prev: Vec<f64>,
}

/// The population, its costs, the progress of the run and the shared bookkeeping.
#[derive(Debug, Clone)]
pub struct Swarm {
    /// Number of agents `N`.
    pub n: usize,
    /// Dimension `D`.
    pub d: usize,
    /// Positions, row-major: agent `i` is `x[i*d..(i+1)*d]`.
    pub x: Vec<f64>,
    /// Cost of each agent at its last evaluation (`+inf` before it).
    pub fx: Vec<f64>,
    /// Progress in [0, 1) that replaces every `t/T`; set by the driver before each step.
    pub tau: f64,
    /// Iteration counter `t` (0 in the first step); set by the driver.
    pub t: usize,
    /// Box, evaluation count and best-so-far record.
    pub eval: Evaluator,
    /// Temporaries.
    pub scratch: Scratch,
}

impl Swarm {
    /// A swarm of `agents` agents (at least one) for `f`, all at the origin, costs `+inf`.
    pub fn new(f: &dyn Objective, agents: usize) -> Self {
        let (n, d) = (agents.max(1), f.dim());
        let z = || vec![0.0; d];
        Self {
            n,
            d,
            x: vec![0.0; n * d],
            fx: vec![f64::INFINITY; n],
            tau: 0.0,
            t: 0,
            eval: Evaluator::new(f),
            scratch: Scratch {
                mean: z(),
                y: z(),
                z: z(),
                levy: z(),
                prev: z(),
            },
        }
    }

    /// Agent `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.x[i * self.d..(i + 1) * self.d]
    }

    /// Agent `i`, mutable.
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.x[i * self.d..(i + 1) * self.d]
    }

    /// Place agent `i` uniformly in the box, one draw per coordinate (`lb + rand (ub - lb)`).
    pub fn place_uniform(&mut self, i: usize, rng: &mut Rng) {
        for j in 0..self.d {
            let (lo, hi) = (self.eval.lb[j], self.eval.ub[j]);
            self.x[i * self.d + j] = lo + rng.random::<f64>() * (hi - lo);
        }
    }

    /// Evaluate agent `i` as it stands, store its cost in `fx[i]` and return it.
    pub fn evaluate(&mut self, f: &dyn Objective, i: usize) -> f64 {
        let c = self.eval.cost(f, &self.x[i * self.d..(i + 1) * self.d]);
        self.fx[i] = c;
        c
    }

    /// Saturate agent `i` into the box.
    pub fn clamp_agent(&mut self, i: usize) {
        let d = self.d;
        self.eval.clamp(&mut self.x[i * d..(i + 1) * d]);
    }

    /// Saturate every agent into the box.
    pub fn clamp_all(&mut self) {
        for i in 0..self.n {
            self.clamp_agent(i);
        }
    }

    /// Column mean of the population as it stands now into `scratch.mean`.
    ///
    /// Each column is summed from agent 0 to agent N-1 in a local accumulator, four columns
    /// at a time (the same sums, bit for bit, as adding into `mean` row by row; HHO calls
    /// this once per exploring or hard-diving hawk, so it is on the hot path).
    pub fn update_mean(&mut self) {
        let (d, n) = (self.d, self.n as f64);
        let mut j = 0;
        while j + 4 <= d {
            let acc = column_sums::<4>(&self.x, d, j);
            for (m, a) in self.scratch.mean[j..j + 4].iter_mut().zip(acc) {
                *m = a / n;
            }
            j += 4;
        }
        while j < d {
            let [a] = column_sums::<1>(&self.x, d, j);
            self.scratch.mean[j] = a / n;
            j += 1;
        }
    }

    /// A uniformly random agent index (MATLAB's `floor(N*rand + 1)`).
    pub fn random_agent(&self, rng: &mut Rng) -> usize {
        rng.random_range(0..self.n)
    }
}

/// The sums of columns `j..j + W` of the row-major `x` (`d` columns), each from row 0 down.
#[inline(always)]
fn column_sums<const W: usize>(x: &[f64], d: usize, j: usize) -> [f64; W] {
    let mut acc = [0.0; W];
    for row in x.chunks_exact(d) {
        if let Some(c) = row[j..].first_chunk::<W>() {
            for (a, v) in acc.iter_mut().zip(c) {
                *a += v;
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::testfns::Sphere;

    #[test]
    fn best_is_only_taken_from_points_inside_the_box() {
        let f = Sphere::shifted(2, 150.0); // box [-100, 100]^2, minimum outside it
        let mut e = Evaluator::new(&f);
        assert_eq!(e.cost(&f, &[0.0, 0.0]), 45000.0); // first in-box point: taken
        assert_eq!(e.cost(&f, &[150.0, 150.0]), 0.0); // better but outside: ignored
        assert_eq!(e.cost(&f, &[100.0, 100.0]), 5000.0); // better and inside: taken
        e.cost(&f, &[100.0, 100.5]); // better, outside
        e.cost(&f, &[99.0, 99.0]); // inside, worse
        assert_eq!(
            (e.best_x(), e.best_f(), e.evals()),
            (&[100.0, 100.0][..], 5000.0, 5)
        );
    }

    #[test]
    fn clamp_saturates_and_maps_nan_and_inf_into_the_box() {
        let f = Sphere::new(3);
        let e = Evaluator::new(&f);
        let mut x = [f64::NAN, f64::INFINITY, -1e300];
        e.clamp(&mut x);
        assert_eq!(x, [-100.0, 100.0, -100.0]);
    }

    #[test]
    fn mean_is_the_column_mean() {
        let f = Sphere::new(2);
        let mut s = Swarm::new(&f, 3);
        s.x.copy_from_slice(&[1.0, 2.0, 3.0, 4.0, 5.0, 9.0]);
        s.update_mean();
        assert_eq!(s.scratch.mean, [3.0, 5.0]);
    }
}
