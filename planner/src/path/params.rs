//! Path model parameters (SPEC §2-3 defaults) and the errors of building a path problem.

use ipc_types::{Disc, Point2};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::timed::Motion;

/// Largest number of handling points a [`PathParams`] accepts.
pub const MAX_HANDLES: usize = 64;
/// Largest number of samples per curve a [`PathParams`] accepts.
pub const MAX_SAMPLES: usize = 100_000;

/// Parameters of the path model. `Default` is the paper's setting (SPEC §2-3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathParams {
    /// Number n of handling points (decision dimension 2n), 1..=[`MAX_HANDLES`]; 3.
    pub handles: usize,
    /// Number M of samples of each curve, both ends included, 2..=[`MAX_SAMPLES`]; 100.
    pub samples: usize,
    /// Penalty weight mu of the violation in `f = L (1 + mu V)`, >= 0; 1000.
    pub mu: f64,
    /// Margin added to every obstacle radius (m), >= 0; 0 (point robot).
    pub clearance: f64,
    /// Top linear speed for the travel duration (m/s), > 0; 0.5.
    pub v_max: f64,
    /// Top turn rate for the travel duration (rad/s), > 0; 3.
    pub w_max: f64,
    /// How obstacles move, for the time-aware cost ([`super::timed`]); `None`: a still world.
    pub motion: Option<Motion>,
}

impl Default for PathParams {
    fn default() -> Self {
        Self {
            handles: 3,
            samples: 100,
            mu: 1000.0,
            clearance: 0.0,
            v_max: 0.5,
            w_max: 3.0,
            motion: None,
        }
    }
}

impl PathParams {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), PathError> {
        if !(1..=MAX_HANDLES).contains(&self.handles) {
            return Err(PathError::Handles(self.handles));
        }
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return Err(PathError::Samples(self.samples));
        }
        let checks = [
            ("mu", self.mu, self.mu >= 0.0, ">= 0"),
            ("clearance", self.clearance, self.clearance >= 0.0, ">= 0"),
            ("v_max", self.v_max, self.v_max > 0.0, "> 0"),
            ("w_max", self.w_max, self.w_max > 0.0, "> 0"),
        ];
        for (name, value, ok, rule) in checks {
            if !ok || !value.is_finite() {
                return Err(PathError::Param { name, value, rule });
            }
        }
        if let Some(m) = self.motion
            && !m.is_valid()
        {
            return Err(PathError::Param {
                name: "motion",
                value: m.horizon_s,
                rule: "finite, horizon > 0, bound, latency and cap >= 0",
            });
        }
        Ok(())
    }
}

/// Why a [`super::PathProblem`] cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PathError {
    /// `handles` outside 1..=[`MAX_HANDLES`].
    #[error("PathError::Handles: handles = {0}, must be in 1..={MAX_HANDLES}")]
    Handles(usize),
    /// `samples` outside 2..=[`MAX_SAMPLES`].
    #[error("PathError::Samples: samples = {0}, must be in 2..={MAX_SAMPLES}")]
    Samples(usize),
    /// A real parameter is not finite or out of its range.
    #[error("PathError::Param: {name} = {value}, must be finite and {rule}")]
    Param {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// The range it must satisfy.
        rule: &'static str,
    },
    /// The start or goal is not finite.
    #[error("PathError::Point: {name} = ({}, {}) is not finite", .point.x, .point.y)]
    Point {
        /// `"start"` or `"goal"`.
        name: &'static str,
        /// Offending point.
        point: Point2,
    },
    /// The bounds are not finite with `lb < ub`.
    #[error("PathError::Bounds: bounds = [{0}, {1}], need finite lb < ub")]
    Bounds(f64, f64),
    /// An obstacle has a non-finite centre or a radius that is not finite and > 0.
    #[error("PathError::Obstacle: obstacle {index} = ({}, {}, r = {}), need finite centre and r > 0", .disc.x, .disc.y, .disc.r)]
    Obstacle {
        /// Position in the obstacle list.
        index: usize,
        /// Offending disc.
        disc: Disc,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_the_paper_setting_and_valid() {
        let p = PathParams::default();
        assert_eq!(
            (p.handles, p.samples, p.mu, p.clearance),
            (3, 100, 1000.0, 0.0)
        );
        assert_eq!((p.v_max, p.w_max), (0.5, 3.0));
        assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn validate_rejects_each_bad_field() {
        let d = PathParams::default();
        let bad = [
            (PathParams { handles: 0, ..d }, "Handles"),
            (
                PathParams {
                    handles: MAX_HANDLES + 1,
                    ..d
                },
                "Handles",
            ),
            (PathParams { samples: 1, ..d }, "Samples"),
            (PathParams { mu: -1.0, ..d }, "mu"),
            (
                PathParams {
                    mu: f64::INFINITY,
                    ..d
                },
                "mu",
            ),
            (
                PathParams {
                    clearance: f64::NAN,
                    ..d
                },
                "clearance",
            ),
            (PathParams { v_max: 0.0, ..d }, "v_max"),
            (PathParams { w_max: -3.0, ..d }, "w_max"),
        ];
        for (p, what) in bad {
            let err = p.validate().unwrap_err().to_string();
            assert!(err.contains(what), "{err} should name {what}");
        }
    }

    #[test]
    fn params_parse_from_toml_like_json_with_defaults() {
        let p: PathParams = serde_json::from_str(r#"{"handles": 5}"#).unwrap();
        assert_eq!(
            p,
            PathParams {
                handles: 5,
                ..PathParams::default()
            }
        );
        assert!(serde_json::from_str::<PathParams>(r#"{"handle": 5}"#).is_err());
    }
}
