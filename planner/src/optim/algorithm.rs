//! Runtime choice of an optimizer by name, and the parameter checks they share.

use std::{fmt, str::FromStr};

use super::{Avoa, Gwo, Hho, HhoAvoa, Optimizer, Sca, Woa};

/// The six optimizers of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// HHO-AVOA, the paper's hybrid.
    HhoAvoa,
    /// Harris Hawks Optimization.
    Hho,
    /// African Vultures Optimization Algorithm.
    Avoa,
    /// Whale Optimization Algorithm.
    Woa,
    /// Grey Wolf Optimizer.
    Gwo,
    /// Sine Cosine Algorithm.
    Sca,
}

impl Algorithm {
    /// All six, the hybrid first (the order of the paper's tables).
    pub const ALL: [Algorithm; 6] = [
        Self::HhoAvoa,
        Self::Hho,
        Self::Avoa,
        Self::Woa,
        Self::Gwo,
        Self::Sca,
    ];

    /// The name accepted by [`FromStr`] and printed by [`fmt::Display`].
    pub fn as_str(self) -> &'static str {
        match self {
            Self::HhoAvoa => "hybrid",
            Self::Hho => "hho",
            Self::Avoa => "avoa",
            Self::Woa => "woa",
            Self::Gwo => "gwo",
            Self::Sca => "sca",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An algorithm name that is none of [`Algorithm::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown algorithm `{0}`; valid names: hybrid, hho, avoa, woa, gwo, sca")]
pub struct UnknownAlgorithm(pub String);

impl FromStr for Algorithm {
    type Err = UnknownAlgorithm;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|a| a.as_str().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownAlgorithm(s.to_owned()))
    }
}

/// `alg` with its paper's default parameters.
pub fn build(alg: Algorithm) -> Box<dyn Optimizer> {
    match alg {
        Algorithm::HhoAvoa => Box::new(HhoAvoa::default()),
        Algorithm::Hho => Box::new(Hho::default()),
        Algorithm::Avoa => Box::new(Avoa::default()),
        Algorithm::Woa => Box::new(Woa::default()),
        Algorithm::Gwo => Box::new(Gwo::default()),
        Algorithm::Sca => Box::new(Sca::default()),
    }
}

/// A parameter outside its valid range, rejected by an optimizer's `new`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{name}` = {value} is invalid: must be {expected}")]
pub struct ParamError {
    /// Field name in the params struct.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The valid range, in words.
    pub expected: &'static str,
}

/// `value` if it is a probability in [0, 1].
pub(crate) fn probability(name: &'static str, value: f64) -> Result<f64, ParamError> {
    check(name, value, (0.0..=1.0).contains(&value), "in [0, 1]")
}

/// `value` if it is finite and > 0.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    check(
        name,
        value,
        value.is_finite() && value > 0.0,
        "finite and > 0",
    )
}

/// `value` if `ok`, else the error naming `expected`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, ParamError> {
    if ok {
        Ok(value)
    } else {
        Err(ParamError {
            name,
            value,
            expected,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_lists_the_valid_ones() {
        for a in Algorithm::ALL {
            assert_eq!(a.to_string().parse::<Algorithm>(), Ok(a));
        }
        assert_eq!("HHO".parse::<Algorithm>(), Ok(Algorithm::Hho));
        let err = "pso".parse::<Algorithm>().unwrap_err().to_string();
        assert!(
            err.contains("`pso`") && err.contains("hybrid, hho, avoa, woa, gwo, sca"),
            "{err}"
        );
    }

    #[test]
    fn build_gives_each_algorithm_its_name() {
        let names: Vec<_> = Algorithm::ALL
            .into_iter()
            .map(|a| build(a).name())
            .collect();
        assert_eq!(names, ["HHO-AVOA", "HHO", "AVOA", "WOA", "GWO", "SCA"]);
    }

    #[test]
    fn checks_reject_out_of_range_and_nan() {
        assert!(probability("p", 0.6).is_ok());
        assert!(probability("p", f64::NAN).is_err());
        assert_eq!(
            positive("b", -1.0).unwrap_err().to_string(),
            "parameter `b` = -1 is invalid: must be finite and > 0"
        );
    }
}
