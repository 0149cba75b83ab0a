//! Scenario files (SPEC §1): a TOML file naming the world, the nominal start and goal, the
//! Monte Carlo jitter, the obstacles and, for a dynamic world, how they move.
//!
//! ```toml
//! name = "paper-static"
//! bounds = [-10.0, 10.0]      # every handling-point coordinate lies in [lb, ub] (m)
//! start = [0.0, 2.0]          # m
//! goal = [6.0, 6.0]           # m
//! start_heading = 0.0         # rad
//! start_jitter = 1.0          # m, radius of the Monte Carlo start disc (>= 0)
//! goal_jitter = 1.0           # m
//! [dynamics]                  # optional: obstacles move
//! period_s = 0.2              # s, 0.001 ..= 3600
//! radius = 2.0                # m, > 0: how far an obstacle may stray from its home
//! max_step = 0.1              # m per period, >= 0
//! [[obstacles]]               # optional, at most MAX_OBSTACLES (64)
//! x = 2.5
//! y = 0.0
//! r = 1.0                     # m, > 0
//! ```
//!
//! Loading rejects, with one message naming the file, the line, the key and the value:
//! unknown or missing keys, wrong types, arrays of the wrong length, non-finite numbers, and
//! every value outside its documented range ([`crate::ranges::SCENARIO`], listed in
//! `docs/reliability.md`): e.g. `r <= 0`, `lb >= ub`, a start or goal outside the bounds or
//! inside an obstacle, `period_s` below 1 ms, more than 64 obstacles, an empty name. Keys are written as paths: `start`, `dynamics.period_s`, `obstacles[2].r`
//! (0-based index).

mod locate;

#[cfg(test)]
mod tests;

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::obstacles::{MAX_OBSTACLES, MAX_SPEED_BOUND_MPS};
use crate::ranges;
use crate::world::{Disc, Point2};

/// The obstacle period of a static scenario (s): the feed republishes its snapshot this often
/// as a heartbeat, and the planner and the simulator judge staleness by it.
pub const STATIC_PERIOD_S: f64 = 0.2;

/// How the obstacles of a dynamic scenario move (SPEC §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Seconds between obstacle updates, > 0.
    pub period_s: f64,
    /// How far an obstacle may stray from its home position (m), > 0.
    pub radius: f64,
    /// Longest random step per period (m), >= 0.
    pub max_step: f64,
}

/// A validated scenario.
///
/// The fields are public for reading; after changing one, call [`Scenario::validate`] (or use
/// [`Scenario::with_start`] / [`Scenario::with_goal`], which do).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Where it came from (file path or the origin given to [`Scenario::parse`]); errors name it.
    pub origin: String,
    /// The scenario's name (seeds the Monte Carlo draw).
    pub name: String,
    /// Lower bound of every handling-point coordinate (m).
    pub lb: f64,
    /// Upper bound of every handling-point coordinate (m).
    pub ub: f64,
    /// Nominal start (m).
    pub start: Point2,
    /// Nominal goal (m).
    pub goal: Point2,
    /// Heading at the start (rad).
    pub start_heading: f64,
    /// Radius of the Monte Carlo start disc (m).
    pub start_jitter: f64,
    /// Radius of the Monte Carlo goal disc (m).
    pub goal_jitter: f64,
    /// The obstacles (at their home positions for a dynamic scenario).
    pub obstacles: Vec<Disc>,
    /// Obstacle motion; `None` for a static scenario.
    pub dynamics: Option<Dynamics>,
}

/// Why a scenario could not be loaded or changed.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario: {source}")]
    Read {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not valid TOML, or a key is unknown, missing or of the wrong type.
    #[error("{file}:{line}:{column}: key `{key}`, value {value}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The key path (`obstacles[1].r`), or `(document)` when there is none.
        key: String,
        /// The offending text, or `(missing)`.
        value: String,
        /// What is wrong (toml's message).
        message: String,
    },
    /// Well-formed, but a value breaks a rule.
    #[error("{file}{}: key `{key}`, value {value}: {reason}", line_suffix(*.line))]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line, when the value came from a file.
        line: Option<usize>,
        /// The key path.
        key: String,
        /// The offending value.
        value: String,
        /// The rule it breaks.
        reason: String,
    },
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

impl ScenarioError {
    /// The file (origin) the error is about.
    pub fn file(&self) -> &str {
        match self {
            Self::Read { file, .. } | Self::Parse { file, .. } | Self::Invalid { file, .. } => file,
        }
    }

    /// The key path, when the error is about one key.
    pub fn key(&self) -> Option<&str> {
        match self {
            Self::Read { .. } => None,
            Self::Parse { key, .. } | Self::Invalid { key, .. } => Some(key),
        }
    }
}

/// A rule violation before the file and line are attached.
#[derive(Debug, Clone, PartialEq)]
struct Problem {
    key: String,
    value: String,
    reason: String,
}

impl Problem {
    fn new(key: impl Into<String>, value: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
            reason: reason.into(),
        }
    }

    fn into_error(self, file: &str, line: Option<usize>) -> ScenarioError {
        ScenarioError::Invalid {
            file: file.to_owned(),
            line,
            key: self.key,
            value: self.value,
            reason: self.reason,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Spanned<String>,
    bounds: Spanned<Vec<f64>>,
    start: Spanned<Vec<f64>>,
    goal: Spanned<Vec<f64>>,
    start_heading: Spanned<f64>,
    start_jitter: Spanned<f64>,
    goal_jitter: Spanned<f64>,
    #[serde(default)]
    obstacles: Vec<Spanned<Disc>>,
    #[serde(default)]
    dynamics: Option<RawDynamics>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDynamics {
    period_s: Spanned<f64>,
    radius: Spanned<f64>,
    max_step: Spanned<f64>,
}

fn pair(key: &str, v: &Spanned<Vec<f64>>) -> Result<[f64; 2], Problem> {
    match v.get_ref().as_slice() {
        &[a, b] => Ok([a, b]),
        other => Err(Problem::new(
            key,
            format!("{other:?}"),
            "expected two numbers [x, y]",
        )),
    }
}

impl RawScenario {
    /// Byte spans of every key path, for the line of a [`Problem`].
    fn spans(&self) -> Vec<(String, Range<usize>)> {
        let mut spans = vec![
            ("name".to_owned(), self.name.span()),
            ("bounds".to_owned(), self.bounds.span()),
            ("start".to_owned(), self.start.span()),
            ("goal".to_owned(), self.goal.span()),
            ("start_heading".to_owned(), self.start_heading.span()),
            ("start_jitter".to_owned(), self.start_jitter.span()),
            ("goal_jitter".to_owned(), self.goal_jitter.span()),
        ];
        for (i, o) in self.obstacles.iter().enumerate() {
            spans.push((format!("obstacles[{i}]"), o.span()));
        }
        if let Some(d) = &self.dynamics {
            spans.push(("dynamics.period_s".to_owned(), d.period_s.span()));
            spans.push(("dynamics.radius".to_owned(), d.radius.span()));
            spans.push(("dynamics.max_step".to_owned(), d.max_step.span()));
        }
        spans
    }

    fn into_scenario(self, origin: &str) -> Result<Scenario, Problem> {
        let [lb, ub] = pair("bounds", &self.bounds)?;
        let [sx, sy] = pair("start", &self.start)?;
        let [gx, gy] = pair("goal", &self.goal)?;
        Ok(Scenario {
            origin: origin.to_owned(),
            name: self.name.into_inner(),
            lb,
            ub,
            start: Point2::new(sx, sy),
            goal: Point2::new(gx, gy),
            start_heading: self.start_heading.into_inner(),
            start_jitter: self.start_jitter.into_inner(),
            goal_jitter: self.goal_jitter.into_inner(),
            obstacles: self
                .obstacles
                .into_iter()
                .map(Spanned::into_inner)
                .collect(),
            dynamics: self.dynamics.map(|d| Dynamics {
                period_s: d.period_s.into_inner(),
                radius: d.radius.into_inner(),
                max_step: d.max_step.into_inner(),
            }),
        })
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, &file)
    }

    /// Parses and validates scenario text; `origin` names it in errors (e.g. the file path).
    pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let raw: RawScenario =
            toml::from_str(text).map_err(|e| locate::parse_error(text, origin, &e))?;
        let spans = raw.spans();
        let line_of = |key: &str| locate::line_of_key(text, &spans, key);
        let scenario = raw.into_scenario(origin).map_err(|p| {
            let line = line_of(&p.key);
            p.into_error(origin, line)
        })?;
        scenario.check().map_err(|p| {
            let line = line_of(&p.key);
            p.into_error(origin, line)
        })?;
        Ok(scenario)
    }

    /// Checks every rule of the module docs.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.check().map_err(|p| p.into_error(&self.origin, None))
    }

    /// The same scenario with another nominal start (e.g. `--start x,y`), re-validated.
    pub fn with_start(mut self, p: Point2) -> Result<Scenario, ScenarioError> {
        self.start = p;
        self.validate()?;
        Ok(self)
    }

    /// The same scenario with another nominal goal (e.g. `--goal x,y`), re-validated.
    pub fn with_goal(mut self, p: Point2) -> Result<Scenario, ScenarioError> {
        self.goal = p;
        self.validate()?;
        Ok(self)
    }

    /// True when the obstacles move.
    pub fn is_dynamic(&self) -> bool {
        self.dynamics.is_some()
    }

    /// True when `p` lies in the bounds square `[lb, ub]²`.
    pub fn in_bounds(&self, p: Point2) -> bool {
        (self.lb..=self.ub).contains(&p.x) && (self.lb..=self.ub).contains(&p.y)
    }

    fn check(&self) -> Result<(), Problem> {
        let name_len = self.name.trim().chars().count() as f64;
        if !ranges::scenario("name").contains(name_len) {
            let value = format!("{:?}", self.name);
            let reason = ranges::scenario("name").outside(&format!("{name_len} characters"));
            return Err(Problem::new("name", value, reason));
        }
        finite("bounds", &[self.lb, self.ub])?;
        let value = format!("[{}, {}]", self.lb, self.ub);
        for v in [self.lb, self.ub] {
            ranges::scenario("bounds")
                .check(v)
                .map_err(|reason| Problem::new("bounds", value.clone(), reason))?;
        }
        if self.lb >= self.ub {
            return Err(Problem::new("bounds", value, "lb must be < ub"));
        }
        in_range("start_heading", "start_heading", self.start_heading)?;
        for (key, v) in [
            ("start_jitter", self.start_jitter),
            ("goal_jitter", self.goal_jitter),
        ] {
            in_range(key, key, v)?;
            if v > self.ub - self.lb {
                let reason = format!("must be at most ub − lb = {}", self.ub - self.lb);
                return Err(Problem::new(key, v.to_string(), reason));
            }
        }
        if self.obstacles.len() > MAX_OBSTACLES {
            let value = format!("{} entries", self.obstacles.len());
            return Err(Problem::new(
                "obstacles",
                value,
                ranges::scenario("obstacles").outside(&self.obstacles.len().to_string()),
            ));
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            for (field, v) in [("x", o.x), ("y", o.y), ("r", o.r)] {
                in_range(
                    &format!("obstacles[{i}].{field}"),
                    &format!("obstacles[i].{field}"),
                    v,
                )?;
            }
        }
        self.check_endpoint("start", self.start)?;
        self.check_endpoint("goal", self.goal)?;
        if let Some(d) = &self.dynamics {
            for (key, v) in [
                ("dynamics.period_s", d.period_s),
                ("dynamics.radius", d.radius),
                ("dynamics.max_step", d.max_step),
            ] {
                in_range(key, key, v)?;
            }
            let speed = d.max_step.min(2.0 * d.radius) / d.period_s;
            if speed > MAX_SPEED_BOUND_MPS {
                return Err(Problem::new(
                    "dynamics.max_step",
                    d.max_step.to_string(),
                    format!(
                        "min(max_step, 2 radius) / period_s = {speed} m/s is above the \
                         {MAX_SPEED_BOUND_MPS} m/s a snapshot's speed bound may carry"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn check_endpoint(&self, key: &str, p: Point2) -> Result<(), Problem> {
        finite(key, &[p.x, p.y])?;
        let value = format!("[{}, {}]", p.x, p.y);
        if !self.in_bounds(p) {
            let reason = format!("outside the bounds [{}, {}]", self.lb, self.ub);
            return Err(Problem::new(key, value, reason));
        }
        if let Some((i, o)) = self
            .obstacles
            .iter()
            .enumerate()
            .find(|(_, o)| o.contains(p))
        {
            let reason = format!(
                "inside obstacles[{i}] (x = {}, y = {}, r = {})",
                o.x, o.y, o.r
            );
            return Err(Problem::new(key, value, reason));
        }
        Ok(())
    }
}

/// `value` of `key` non-finite or outside the documented range of `range_key`
/// ([`ranges::SCENARIO`]).
fn in_range(key: &str, range_key: &str, value: f64) -> Result<(), Problem> {
    finite(key, &[value])?;
    ranges::scenario(range_key)
        .check(value)
        .map(|_| ())
        .map_err(|reason| Problem::new(key, ranges::num(value), reason))
}

fn finite(key: &str, values: &[f64]) -> Result<(), Problem> {
    if values.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let value = match values {
        [v] => v.to_string(),
        vs => format!("{vs:?}"),
    };
    Err(Problem::new(key, value, "must be a finite number"))
}
