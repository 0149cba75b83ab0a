//! Statistics for the Monte Carlo comparison (SPEC §7): MATLAB's Wilcoxon rank-sum test,
//! the paper's uncorrected Mann-Whitney U form, descriptive summaries and box-plot quartiles.
//!
//! `ranksum` follows MATLAB's `ranksum` 'approximate' method for every sample size (no exact
//! small-sample method; `reference/algorithms-notes.md` §8): mid-ranks for ties, rank sum W of the
//! smaller sample, tie-corrected variance, 0.5 continuity correction, two-sided
//! p = erfc(|z|/√2). NaN values are dropped from both samples first, as MATLAB does.
//! `erfc` is implemented here (fdlibm's rational approximations), so nothing calls into C.

use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

mod erfc;
pub use erfc::{erfc, normal_cdf};

/// Descriptive statistics of the finite values of a sample.
///
/// Non-finite values (NaN, ±∞) are skipped and counted in `non_finite`. With no finite value
/// every statistic is NaN; with one, `std` is 0 (MATLAB's `std` of a scalar).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of finite values used.
    pub n: usize,
    /// Number of non-finite values skipped.
    pub non_finite: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 denominator, like MATLAB `std`).
    pub std: f64,
    /// Median (mean of the two middle values for even n).
    pub median: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Summary {
    /// Summarises the finite values of `values`.
    pub fn of(values: &[f64]) -> Self {
        let sorted = sorted_finite(values);
        let n = sorted.len();
        let non_finite = values.len() - n;
        if n == 0 {
            let nan = f64::NAN;
            return Self {
                n,
                non_finite,
                mean: nan,
                std: nan,
                median: nan,
                min: nan,
                max: nan,
            };
        }
        let mean = sorted.iter().sum::<f64>() / n as f64;
        let std = if n == 1 {
            0.0
        } else {
            let ss: f64 = sorted.iter().map(|v| (v - mean) * (v - mean)).sum();
            (ss / (n - 1) as f64).sqrt()
        };
        let median = percentile(&sorted, 50.0);
        Self {
            n,
            non_finite,
            mean,
            std,
            median,
            min: sorted[0],
            max: sorted[n - 1],
        }
    }
}

/// The finite values of `values`, sorted ascending.
fn sorted_finite(values: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Percentile `p` (0–100) of an ascending slice, as MATLAB `prctile`/`quantile`: the i-th of n
/// sorted values is the 100·(i − 0.5)/n percentile, linear interpolation in between, clamped to
/// the extremes outside. NaN for an empty slice.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let pos = n as f64 * p / 100.0 + 0.5; // 1-based position
    if pos <= 1.0 {
        return sorted[0];
    }
    if pos >= n as f64 {
        return sorted[n - 1];
    }
    let lo = pos.floor();
    let frac = pos - lo;
    let i = lo as usize - 1;
    sorted[i] + frac * (sorted[i + 1] - sorted[i])
}

/// What a box plot draws, as MATLAB `boxplot`: quartiles by [`percentile`], whiskers at the
/// most extreme values within 1.5·IQR of the box, the values beyond them as outliers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxStats {
    /// First quartile (25th percentile).
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile (75th percentile).
    pub q3: f64,
    /// Lower whisker end: smallest value ≥ q1 − 1.5·IQR.
    pub whisker_lo: f64,
    /// Upper whisker end: largest value ≤ q3 + 1.5·IQR.
    pub whisker_hi: f64,
    /// Values outside the whiskers, ascending.
    pub outliers: Vec<f64>,
}

impl BoxStats {
    /// Box-plot statistics of the finite values of `values`; `None` if there are none.
    pub fn of(values: &[f64]) -> Option<Self> {
        let sorted = sorted_finite(values);
        if sorted.is_empty() {
            return None;
        }
        let (q1, median, q3) = (
            percentile(&sorted, 25.0),
            percentile(&sorted, 50.0),
            percentile(&sorted, 75.0),
        );
        let (fence_lo, fence_hi) = (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1));
        let inside = |v: &&f64| **v >= fence_lo && **v <= fence_hi;
        let whisker_lo = sorted.iter().find(inside).copied().unwrap_or(q1);
        let whisker_hi = sorted.iter().rev().find(inside).copied().unwrap_or(q3);
        let outliers = sorted
            .iter()
            .copied()
            .filter(|v| *v < fence_lo || *v > fence_hi)
            .collect();
        Some(Self {
            q1,
            median,
            q3,
            whisker_lo,
            whisker_hi,
            outliers,
        })
    }
}

/// Result of [`ranksum`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RankSum {
    /// Rank sum of the smaller sample (of `x` when the sizes are equal). MATLAB's
    /// `stats.ranksum` instead always reports `x`'s rank sum; both agree when nx ≤ ny.
    pub w: f64,
    /// Normal deviate with continuity correction; negative when `x` tends to be smaller.
    pub z: f64,
    /// Two-sided p-value.
    pub p: f64,
}

/// Wilcoxon rank-sum test of `x` against `y`, MATLAB `ranksum(x, y)` 'approximate' method.
///
/// NaN values are dropped (±∞ are ranked like any value). Degenerate input never panics:
/// an empty sample (after dropping NaN) gives all fields NaN; all values tied (variance 0)
/// gives z = 0, p = 1 (MATLAB would return NaN there).
pub fn ranksum(x: &[f64], y: &[f64]) -> RankSum {
    let (x, y) = (drop_nan(x), drop_nan(y));
    if x.is_empty() || y.is_empty() {
        return RankSum {
            w: f64::NAN,
            z: f64::NAN,
            p: f64::NAN,
        };
    }
    let x_first = x.len() <= y.len();
    let (small, large) = if x_first { (&x, &y) } else { (&y, &x) };
    let (ns, nx, ny) = (small.len() as f64, x.len() as f64, y.len() as f64);
    let (ranks, tieadj) = tied_ranks(small, large);
    let w: f64 = ranks[..small.len()].iter().sum();
    let n = nx + ny;
    let mean = ns * (n + 1.0) / 2.0;
    let tiescor = 2.0 * tieadj / (n * (n - 1.0));
    let var = nx * ny * ((n + 1.0) - tiescor) / 12.0;
    if var.is_nan() || var <= 0.0 {
        // Every value tied: no evidence of a difference.
        return RankSum { w, z: 0.0, p: 1.0 };
    }
    let wc = w - mean;
    let sign = if wc > 0.0 {
        1.0
    } else if wc < 0.0 {
        -1.0
    } else {
        0.0
    };
    let z = (wc - 0.5 * sign) / var.sqrt();
    let z = if x_first { z } else { -z };
    RankSum {
        w,
        z,
        p: erfc(z.abs() / std::f64::consts::SQRT_2),
    }
}

/// Result of [`mann_whitney_u_uncorrected`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MannWhitneyU {
    /// U = min(U_x, U_y), U_x = R_x − nx(nx+1)/2.
    pub u: f64,
    /// (U − nx·ny/2) / σ, σ = √(nx·ny(nx+ny+1)/12); always ≤ 0.
    pub z: f64,
    /// Two-sided p = 2Φ(−|z|).
    pub p: f64,
}

/// The paper's Mann-Whitney U form (Section II-D): mid-ranks, but no tie correction of the
/// variance and no continuity correction. NaN dropped; an empty sample gives all fields NaN.
pub fn mann_whitney_u_uncorrected(x: &[f64], y: &[f64]) -> MannWhitneyU {
    let (x, y) = (drop_nan(x), drop_nan(y));
    if x.is_empty() || y.is_empty() {
        return MannWhitneyU {
            u: f64::NAN,
            z: f64::NAN,
            p: f64::NAN,
        };
    }
    let (nx, ny) = (x.len() as f64, y.len() as f64);
    let (ranks, _) = tied_ranks(&x, &y);
    let u_x = ranks[..x.len()].iter().sum::<f64>() - nx * (nx + 1.0) / 2.0;
    let u = u_x.min(nx * ny - u_x);
    let z = (u - nx * ny / 2.0) / (nx * ny * (nx + ny + 1.0) / 12.0).sqrt();
    MannWhitneyU {
        u,
        z,
        p: erfc(z.abs() / std::f64::consts::SQRT_2),
    }
}

fn drop_nan(v: &[f64]) -> Vec<f64> {
    v.iter().copied().filter(|v| !v.is_nan()).collect()
}

/// Mid-ranks (1-based) of `a` followed by `b` (NaN-free), and MATLAB `tiedrank`'s tie
/// adjustment Σ (t³ − t)/2 over the groups of t equal values.
fn tied_ranks(a: &[f64], b: &[f64]) -> (Vec<f64>, f64) {
    let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
    let n = pooled.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| pooled[i].partial_cmp(&pooled[j]).unwrap_or(Ordering::Equal));
    let mut ranks = vec![0.0; n];
    let mut tieadj = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && pooled[order[j]] == pooled[order[i]] {
            j += 1;
        }
        let mid = (i + 1 + j) as f64 / 2.0; // mean of ranks i+1 ..= j
        for &k in &order[i..j] {
            ranks[k] = mid;
        }
        let t = (j - i) as f64;
        tieadj += (t * t * t - t) / 2.0;
        i = j;
    }
    (ranks, tieadj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// MATLAB's weather data, from the Octave statistics package test of `ranksum.m`.
    const YEAR1: [f64; 30] = [
        51., 52., 62., 62., 52., 52., 51., 53., 59., 63., 59., 56., 63., 74., 68., 86., 82., 70.,
        69., 75., 73., 49., 47., 50., 60., 59., 60., 62., 61., 71.,
    ];
    const YEAR2: [f64; 30] = [
        54., 53., 64., 66., 57., 53., 54., 54., 62., 66., 59., 59., 67., 76., 75., 86., 82., 67.,
        74., 80., 75., 54., 50., 53., 62., 62., 62., 72., 60., 67.,
    ];

    #[test]
    fn ranksum_reproduces_matlab_weather_vector() {
        let sut = ranksum(&YEAR1, &YEAR2);
        assert_eq!(sut.w, 837.5);
        assert!((sut.z - -1.140287483634606).abs() < 1e-12, "z = {}", sut.z);
        assert!((sut.p - 0.254166550590121).abs() < 1e-12, "p = {}", sut.p);
        // Octave/MATLAB left tail: Φ(z) = 0.1270832752950605.
        assert!((normal_cdf(sut.z) - 0.1270832752950605).abs() < 1e-14);
    }

    #[test]
    fn ranksum_hand_case_with_unequal_sizes() {
        // Ranks of x = 1, 2, 3 → W = 6, mean = 12, var = 3·4·8/12 = 8, z = (−6 + 0.5)/√8.
        let x = [1.0, 2.0, 3.0];
        let y = [4.0, 5.0, 6.0, 7.0];
        let z = -5.5 / 8f64.sqrt();
        let sut = ranksum(&x, &y);
        assert_eq!(sut.w, 6.0);
        assert!((sut.z - z).abs() < 1e-15);
        assert!((sut.p - 2.0 * normal_cdf(z)).abs() < 1e-15);
        // Larger sample first: W still of the smaller sample, z from x's side.
        let swapped = ranksum(&y, &x);
        assert_eq!(swapped.w, 6.0);
        assert_eq!(swapped.z, -sut.z);
    }

    #[test]
    fn ranksum_degenerate_input_does_not_panic() {
        let empty = ranksum(&[], &[1.0, 2.0]);
        assert!(empty.w.is_nan() && empty.z.is_nan() && empty.p.is_nan());
        assert!(ranksum(&[f64::NAN], &[1.0]).p.is_nan());
        let tied = ranksum(&[3.0; 5], &[3.0; 7]);
        assert_eq!((tied.z, tied.p), (0.0, 1.0));
        let one_each = ranksum(&[1.0], &[2.0]);
        assert_eq!((one_each.z, one_each.p), (0.0, 1.0)); // |w - mean| = 0.5: corrected to 0
    }

    #[test]
    fn ranksum_detects_a_clear_shift() {
        let x: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let y: Vec<f64> = (0..50).map(|i| i as f64 + 30.0).collect();
        let sut = ranksum(&x, &y);
        assert!(sut.p < 1e-6 && sut.z < 0.0, "{sut:?}");
    }

    #[test]
    fn mann_whitney_uncorrected_matches_hand_values() {
        // U_x = 6 − 6 = 0, σ = √(3·4·8/12) = √8, z = −6/√8.
        let sut = mann_whitney_u_uncorrected(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0, 7.0]);
        assert_eq!(sut.u, 0.0);
        assert!((sut.z - -6.0 / 8f64.sqrt()).abs() < 1e-15);
        // On the weather data the two forms differ only a little (ties, 0.5 correction).
        let mw = mann_whitney_u_uncorrected(&YEAR1, &YEAR2);
        assert_eq!(mw.u, 837.5 - 465.0);
        let rs = ranksum(&YEAR1, &YEAR2);
        assert!(mw.p < rs.p && (mw.p - rs.p).abs() < 0.01, "{mw:?} {rs:?}");
    }

    #[test]
    fn summary_matches_hand_values_and_skips_non_finite() {
        let sut = Summary::of(&[4.0, f64::NAN, 1.0, 3.0, f64::INFINITY, 2.0]);
        assert_eq!((sut.n, sut.non_finite), (4, 2));
        assert_eq!(
            (sut.mean, sut.median, sut.min, sut.max),
            (2.5, 2.5, 1.0, 4.0)
        );
        assert!((sut.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(Summary::of(&[7.0]).std, 0.0);
        let none = Summary::of(&[f64::NAN]);
        assert!(none.n == 0 && none.mean.is_nan() && none.std.is_nan());
    }

    #[test]
    fn percentile_follows_matlab_prctile() {
        // MATLAB: prctile(1:4, [25 50 75]) = [1.5 2.5 3.5]; prctile(1:5, [25 75]) = [1.75 4.25].
        assert_eq!(percentile(&[1., 2., 3., 4.], 25.0), 1.5);
        assert_eq!(percentile(&[1., 2., 3., 4.], 50.0), 2.5);
        assert_eq!(percentile(&[1., 2., 3., 4.], 75.0), 3.5);
        assert_eq!(percentile(&[1., 2., 3., 4., 5.], 25.0), 1.75);
        assert_eq!(percentile(&[1., 2., 3., 4., 5.], 75.0), 4.25);
        assert_eq!(percentile(&[1., 2., 3., 4., 5.], 5.0), 1.0); // clamped below 100·0.5/n
        assert_eq!(percentile(&[9.0], 75.0), 9.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

    #[test]
    fn box_stats_whiskers_and_outliers() {
        // 1..=9 and 30: q1 = 3, q3 = 8, IQR = 5, fences −4.5 and 15.5 → 30 is an outlier.
        let v = [1., 2., 3., 4., 5., 6., 7., 8., 9., 30.];
        let sut = BoxStats::of(&v).unwrap();
        assert_eq!((sut.q1, sut.median, sut.q3), (3.0, 5.5, 8.0));
        assert_eq!((sut.whisker_lo, sut.whisker_hi), (1.0, 9.0));
        assert_eq!(sut.outliers, vec![30.0]);
        assert!(BoxStats::of(&[f64::NAN]).is_none());
    }

    fn sample() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec((-20i32..20).prop_map(f64::from), 1..40)
    }

    proptest! {
        #[test]
        fn ranksum_p_is_a_probability(x in sample(), y in sample()) {
            let p = ranksum(&x, &y).p;
            prop_assert!((0.0..=1.0).contains(&p), "p = {}", p);
        }

        #[test]
        fn ranksum_is_symmetric(x in sample(), y in sample()) {
            let (a, b) = (ranksum(&x, &y), ranksum(&y, &x));
            prop_assert_eq!(a.p, b.p);
            prop_assert_eq!(a.z, -b.z);
        }

        #[test]
        fn ranksum_is_invariant_under_monotone_maps(x in sample(), y in sample()) {
            let f = |v: &Vec<f64>| v.iter().map(|t| (t / 7.0).exp() + t.powi(3)).collect::<Vec<_>>();
            prop_assert_eq!(ranksum(&x, &y), ranksum(&f(&x), &f(&y)));
        }

        #[test]
        fn ranksum_of_identical_samples_is_one(x in sample()) {
            prop_assert!((ranksum(&x, &x).p - 1.0).abs() < 1e-12);
        }
    }
}
