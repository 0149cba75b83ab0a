//! MATLAB `spline` with not-a-knot end conditions, and the sampling basis built from it.
//!
//! [`not_a_knot`] follows MATLAB's `spline.m` for same-length data: k >= 4 knots give the
//! not-a-knot cubic (the slopes solve MATLAB's tridiagonal system), k = 3 the interpolating
//! parabola, k = 2 the straight line. Because the spline is linear in the knot values, the
//! samples of any spline on fixed parameters are `W · values` with a fixed basis `W`, which
//! [`basis`] builds once by interpolating the unit vectors.

use thiserror::Error;

/// Why [`not_a_knot`] cannot interpolate the data.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SplineError {
    /// Fewer than two knots, or `x` and `y` of different lengths.
    #[error("SplineError::Shape: {x} parameters and {y} values (need the same number, >= 2)")]
    Shape {
        /// Number of parameters.
        x: usize,
        /// Number of values.
        y: usize,
    },
    /// The parameters are not finite and strictly increasing, a value is not finite, or the
    /// knot spacing is so uneven that the slope system is numerically singular.
    #[error("SplineError::Data: parameters must be finite and strictly increasing, values finite")]
    Data,
}

/// A piecewise cubic: on `[breaks[j], breaks[j + 1]]` it is `a s³ + b s² + c s + d` with
/// `s = t - breaks[j]` and `[a, b, c, d] = coefs[j]` (MATLAB's local pp form).
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseCubic {
    /// Piece boundaries, strictly increasing, `coefs.len() + 1` of them.
    pub breaks: Vec<f64>,
    /// Local coefficients `[a, b, c, d]` of each piece.
    pub coefs: Vec<[f64; 4]>,
}

impl PiecewiseCubic {
    /// Value at `t`, as MATLAB `ppval`: the piece whose left break is the last one `<= t`;
    /// the first and last pieces extrapolate.
    pub fn eval(&self, t: f64) -> f64 {
        let last = self.coefs.len() - 1;
        let j = self.breaks[1..=last].partition_point(|&b| b <= t);
        let s = t - self.breaks[j];
        let [a, b, c, d] = self.coefs[j];
        ((a * s + b) * s + c) * s + d
    }
}

/// The MATLAB `spline(x, y)` interpolant of same-length data (not-a-knot ends).
pub fn not_a_knot(x: &[f64], y: &[f64]) -> Result<PiecewiseCubic, SplineError> {
    let n = x.len();
    if n < 2 || y.len() != n {
        return Err(SplineError::Shape { x: n, y: y.len() });
    }
    let increasing = x.windows(2).all(|w| w[0] < w[1]);
    if !increasing || !x.iter().chain(y).all(|v| v.is_finite()) {
        return Err(SplineError::Data);
    }
    let dx: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let del: Vec<f64> = (0..n - 1).map(|j| (y[j + 1] - y[j]) / dx[j]).collect();
    match n {
        2 => Ok(PiecewiseCubic {
            breaks: x.to_vec(),
            coefs: vec![[0.0, 0.0, del[0], y[0]]],
        }),
        3 => {
            // The interpolating parabola, one piece on [x1, x3] (spline.m, n == 3).
            let c2 = (del[1] - del[0]) / (x[2] - x[0]);
            let c1 = del[0] - c2 * dx[0];
            Ok(PiecewiseCubic {
                breaks: vec![x[0], x[2]],
                coefs: vec![[0.0, c2, c1, y[0]]],
            })
        }
        _ => {
            let slopes = not_a_knot_slopes(&dx, &del).ok_or(SplineError::Data)?;
            let coefs = (0..n - 1)
                .map(|j| {
                    let c1 = (del[j] - slopes[j]) / dx[j];
                    let c2 = (slopes[j + 1] - del[j]) / dx[j];
                    [(c2 - c1) / dx[j], 2.0 * c1 - c2, slopes[j], y[j]]
                })
                .collect();
            Ok(PiecewiseCubic {
                breaks: x.to_vec(),
                coefs,
            })
        }
    }
}

/// Slopes at the knots: MATLAB's tridiagonal system (spline.m), n = dx.len() + 1 >= 4.
fn not_a_knot_slopes(dx: &[f64], del: &[f64]) -> Option<Vec<f64>> {
    let n = dx.len() + 1;
    let x31 = dx[0] + dx[1];
    let xn = dx[n - 3] + dx[n - 2];
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n];
    a[0] = dx[1];
    a[1] = x31;
    b[0] = ((dx[0] + 2.0 * x31) * dx[1] * del[0] + dx[0] * dx[0] * del[1]) / x31;
    for i in 1..n - 1 {
        a[i * n + i - 1] = dx[i];
        a[i * n + i] = 2.0 * (dx[i - 1] + dx[i]);
        a[i * n + i + 1] = dx[i - 1];
        b[i] = 3.0 * (dx[i] * del[i - 1] + dx[i - 1] * del[i]);
    }
    a[n * n - 2] = xn;
    a[n * n - 1] = dx[n - 3];
    b[n - 1] =
        (dx[n - 2] * dx[n - 2] * del[n - 3] + (2.0 * xn + dx[n - 2]) * dx[n - 3] * del[n - 2]) / xn;
    solve_dense(&mut a, &mut b)
}

/// Solves `a x = b` (`a` row-major `n x n`, `n = b.len()`) by Gaussian elimination with
/// partial pivoting; `None` when a pivot vanishes (relative to the matrix scale).
pub(crate) fn solve_dense(a: &mut [f64], b: &mut [f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if a.len() != n * n || scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..n {
        let piv =
            (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[piv * n + col].abs() <= scale * 1e-13 {
            return None;
        }
        if piv != col {
            for k in 0..n {
                a.swap(piv * n + k, col * n + k);
            }
            b.swap(piv, col);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            if f != 0.0 {
                for k in col..n {
                    a[row * n + k] -= f * a[col * n + k];
                }
                b[row] -= f * b[col];
            }
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let tail: f64 = (row + 1..n).map(|k| a[row * n + k] * x[k]).sum();
        x[row] = (b[row] - tail) / a[row * n + row];
    }
    Some(x)
}

/// The sampling basis, row-major `samples x knots`: sample `i` (at `t = i / (samples - 1)`) of
/// the spline through values `v` at `t_k = k / (knots - 1)` is `sum_k W[i * knots + k] * v[k]`.
/// The first and last rows are exactly the unit vectors (the curve ends exactly at its end
/// knots). Needs `knots >= 2` and `samples >= 2`.
pub fn basis(knots: usize, samples: usize) -> Vec<f64> {
    let t: Vec<f64> = (0..knots).map(|k| k as f64 / (knots - 1) as f64).collect();
    let mut w = vec![0.0; samples * knots];
    let mut unit = vec![0.0; knots];
    for k in 0..knots {
        unit.fill(0.0);
        unit[k] = 1.0;
        // Parameters are uniform and values finite, so interpolation cannot fail.
        let Ok(pp) = not_a_knot(&t, &unit) else {
            continue;
        };
        for i in 0..samples {
            w[i * knots + k] = pp.eval(i as f64 / (samples - 1) as f64);
        }
    }
    let last = (samples - 1) * knots;
    w[..knots].fill(0.0);
    w[0] = 1.0;
    w[last..].fill(0.0);
    w[last + knots - 1] = 1.0;
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_a_knot_reproduces_matlab_published_example() {
        // answers/323656: x = [0 .5 1 2 3], y = [0 .5 1 2 1.5], coefficients to 4 decimals.
        let sut = not_a_knot(&[0.0, 0.5, 1.0, 2.0, 3.0], &[0.0, 0.5, 1.0, 2.0, 1.5]).unwrap();
        let want = [
            [0.1667, -0.25, 1.0833, 0.0],
            [0.1667, 0.0, 0.9583, 0.5],
            [-0.3333, 0.25, 1.0833, 1.0],
            [-0.3333, -0.75, 0.5833, 2.0],
        ];
        assert_eq!(sut.coefs.len(), 4);
        for (got, want) in sut.coefs.iter().zip(want) {
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 5e-5, "{got:?} vs {want:?}");
            }
        }
        // Exact fractions behind the rounded figures: a = 1/6 and -1/3, c = 13/12.
        assert!((sut.coefs[0][0] - 1.0 / 6.0).abs() < 1e-14);
        assert!((sut.coefs[0][2] - 13.0 / 12.0).abs() < 1e-14);
    }

    #[test]
    fn not_a_knot_is_one_cubic_across_the_second_and_penultimate_knots() {
        let x = [0.0, 0.3, 1.0, 1.2, 2.5, 3.0];
        let sut = not_a_knot(&x, &[1.0, -2.0, 0.5, 4.0, 3.0, -1.0]).unwrap();
        // Third derivative (6a) continuous at x[1] and x[n-2].
        assert!((sut.coefs[0][0] - sut.coefs[1][0]).abs() < 1e-9);
        assert!((sut.coefs[3][0] - sut.coefs[4][0]).abs() < 1e-9);
        for (k, &xk) in x.iter().enumerate() {
            let y = [1.0, -2.0, 0.5, 4.0, 3.0, -1.0][k];
            assert!((sut.eval(xk) - y).abs() < 1e-12);
        }
    }

    #[test]
    fn not_a_knot_reproduces_a_cubic_exactly() {
        let f = |t: f64| 2.0 * t * t * t - t * t + 0.5 * t - 3.0;
        let x = [0.0, 0.25, 0.5, 0.75, 1.0];
        let y = x.map(f);
        let sut = not_a_knot(&x, &y).unwrap();
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            assert!((sut.eval(t) - f(t)).abs() < 1e-13);
        }
    }

    #[test]
    fn three_knots_give_the_parabola_and_two_the_line() {
        let sut = not_a_knot(&[0.0, 1.0, 3.0], &[1.0, 2.0, 10.0]).unwrap();
        let f = |t: f64| t * t + 1.0; // through (0,1), (1,2), (3,10)
        for t in [0.0, 0.5, 1.0, 2.2, 3.0] {
            assert!((sut.eval(t) - f(t)).abs() < 1e-13);
        }
        let line = not_a_knot(&[1.0, 2.0], &[3.0, 5.0]).unwrap();
        assert!((line.eval(1.5) - 4.0).abs() < 1e-15);
    }

    #[test]
    fn not_a_knot_rejects_bad_data() {
        assert!(matches!(
            not_a_knot(&[0.0], &[1.0]),
            Err(SplineError::Shape { .. })
        ));
        assert!(matches!(
            not_a_knot(&[0.0, 1.0], &[1.0]),
            Err(SplineError::Shape { .. })
        ));
        assert_eq!(
            not_a_knot(&[0.0, 0.0, 1.0], &[1.0, 2.0, 3.0]),
            Err(SplineError::Data)
        );
        assert_eq!(
            not_a_knot(&[0.0, 1.0], &[f64::NAN, 2.0]),
            Err(SplineError::Data)
        );
    }

    #[test]
    fn basis_rows_sum_to_one_and_end_exactly() {
        for knots in 2..8 {
            let w = basis(knots, 37);
            for row in w.chunks(knots) {
                let s: f64 = row.iter().sum();
                assert!((s - 1.0).abs() < 1e-13, "knots {knots}: {s}");
            }
            assert_eq!(w[0], 1.0);
            assert_eq!(w[w.len() - 1], 1.0);
        }
    }
}
