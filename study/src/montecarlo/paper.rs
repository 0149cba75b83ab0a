//! The paper's Tables 3 and 4 (Table 3: mean path length and travel duration; Table 4:
//! rank-sum p-values of the hybrid against each baseline), for the report's comparison.

use planner::optim::Algorithm;

use super::config::Mode;

/// One cell row of the paper's Table 3 or 4 for one mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRow {
    /// Algorithm and value, the hybrid first.
    pub values: [(Algorithm, f64); 6],
}

impl PaperRow {
    /// The value for `alg`.
    pub fn get(&self, alg: Algorithm) -> Option<f64> {
        self.values.iter().find(|(a, _)| *a == alg).map(|(_, v)| *v)
    }
}

const fn row(hybrid: f64, hho: f64, avoa: f64, woa: f64, gwo: f64, sca: f64) -> PaperRow {
    PaperRow {
        values: [
            (Algorithm::HhoAvoa, hybrid),
            (Algorithm::Hho, hho),
            (Algorithm::Avoa, avoa),
            (Algorithm::Woa, woa),
            (Algorithm::Gwo, gwo),
            (Algorithm::Sca, sca),
        ],
    }
}

/// Table 3, mean path length (m).
pub fn length(mode: Mode) -> PaperRow {
    match mode {
        Mode::Static => row(7.67, 10.79, 8.92, 9.8, 10.67, 15.92),
        Mode::Dynamic => row(7.75, 10.18, 9.19, 10.71, 10.65, 16.91),
    }
}

/// Table 3, mean travel duration (s).
pub fn duration(mode: Mode) -> PaperRow {
    match mode {
        Mode::Static => row(16.85, 19.46, 20.31, 18.81, 21.95, 3.83),
        Mode::Dynamic => row(17.08, 25.18, 22.68, 23.46, 30.12, 26.85),
    }
}

/// Table 3, the stated improvement (%) of the hybrid over "its strongest competitor, AVOA":
/// `(length, duration)`. The dynamic pair is in fact against WOA (notes §9 item 24).
pub fn improvement(mode: Mode) -> (f64, f64) {
    match mode {
        Mode::Static => (14.01, 17.04),
        Mode::Dynamic => (27.64, 27.20),
    }
}

/// Table 4, p-values of the hybrid against each baseline (the hybrid's own entry is NaN).
pub fn p_values(mode: Mode) -> PaperRow {
    match mode {
        Mode::Static => row(f64::NAN, 0.00016, 0.00016, 0.00010, 0.00634, 0.00008),
        Mode::Dynamic => row(f64::NAN, 0.00016, 0.00016, 0.00010, 0.00006, 0.00008),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn improvement_matches_the_paper_arithmetic_noted_in_item_24() {
        // Static: vs AVOA. Dynamic: vs WOA, not AVOA.
        let pct = |h: f64, b: f64| (b - h) / b * 100.0;
        let (l, d) = (length(Mode::Static), duration(Mode::Static));
        let avoa = Algorithm::Avoa;
        assert!((pct(7.67, l.get(avoa).unwrap()) - improvement(Mode::Static).0).abs() < 0.01);
        assert!((pct(16.85, d.get(avoa).unwrap()) - improvement(Mode::Static).1).abs() < 0.01);
        let (l, d) = (length(Mode::Dynamic), duration(Mode::Dynamic));
        let woa = Algorithm::Woa;
        assert!((pct(7.75, l.get(woa).unwrap()) - improvement(Mode::Dynamic).0).abs() < 0.01);
        assert!((pct(17.08, d.get(woa).unwrap()) - improvement(Mode::Dynamic).1).abs() < 0.01);
    }
}
