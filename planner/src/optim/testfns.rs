//! Classic test functions with their usual boxes (Mirjalili's benchmark set F1, F5, F9)
//! and known minima. Always compiled: doctests, benches and integration tests use them.

use super::Objective;

/// Sphere `sum_j (x_j - c)^2` on `[-100, 100]^D`; minimum 0 at `x = (c, ..., c)`.
///
/// With `c` outside the box ([`Sphere::shifted`]) the constrained minimum sits on the
/// boundary, which is a good way to push every agent against the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    dim: usize,
    center: f64,
}

impl Sphere {
    /// Sphere centred at the origin.
    pub fn new(dim: usize) -> Self {
        Self { dim, center: 0.0 }
    }

    /// Sphere centred at `(c, ..., c)` (still on the box `[-100, 100]^D`).
    pub fn shifted(dim: usize, c: f64) -> Self {
        Self { dim, center: c }
    }
}

impl Objective for Sphere {
    fn dim(&self) -> usize {
        self.dim
    }
    fn lower(&self, _: usize) -> f64 {
        -100.0
    }
    fn upper(&self, _: usize) -> f64 {
        100.0
    }
    fn cost(&self, x: &[f64]) -> f64 {
        x.iter().map(|v| (v - self.center).powi(2)).sum()
    }
}

/// Rastrigin `10 D + sum_j (x_j^2 - 10 cos(2 pi x_j))` on `[-5.12, 5.12]^D`; minimum 0 at 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Rastrigin {
    dim: usize,
}

impl Rastrigin {
    /// Rastrigin in `dim` dimensions.
    pub fn new(dim: usize) -> Self {
        Self { dim }
    }
}

impl Objective for Rastrigin {
    fn dim(&self) -> usize {
        self.dim
    }
    fn lower(&self, _: usize) -> f64 {
        -5.12
    }
    fn upper(&self, _: usize) -> f64 {
        5.12
    }
    fn cost(&self, x: &[f64]) -> f64 {
        let tau = std::f64::consts::TAU;
        10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (tau * v).cos())
                .sum::<f64>()
    }
}

/// Rosenbrock `sum_j 100 (x_{j+1} - x_j^2)^2 + (x_j - 1)^2` on `[-30, 30]^D`; minimum 0 at
/// `(1, ..., 1)`, at the end of a long curved valley.
#[derive(Debug, Clone, PartialEq)]
pub struct Rosenbrock {
    dim: usize,
}

impl Rosenbrock {
    /// Rosenbrock in `dim` dimensions.
    pub fn new(dim: usize) -> Self {
        Self { dim }
    }
}

impl Objective for Rosenbrock {
    fn dim(&self) -> usize {
        self.dim
    }
    fn lower(&self, _: usize) -> f64 {
        -30.0
    }
    fn upper(&self, _: usize) -> f64 {
        30.0
    }
    fn cost(&self, x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_minima_and_values() {
        assert_eq!(Sphere::new(3).cost(&[0.0; 3]), 0.0);
        assert_eq!(Sphere::new(2).cost(&[1.0, -2.0]), 5.0);
        assert_eq!(Sphere::shifted(2, 150.0).cost(&[150.0, 150.0]), 0.0);
        assert!(Rastrigin::new(4).cost(&[0.0; 4]).abs() < 1e-12);
        assert!((Rastrigin::new(1).cost(&[0.5]) - 20.25).abs() < 1e-12);
        assert_eq!(Rosenbrock::new(5).cost(&[1.0; 5]), 0.0);
        assert_eq!(Rosenbrock::new(2).cost(&[0.0, 0.0]), 1.0);
    }
}
