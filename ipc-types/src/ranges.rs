//! The documented range of every input (issue 15): one [`Range`] per scenario key
//! ([`SCENARIO`]) and per message field ([`MESSAGES`]); the flags' ranges are
//! `node_runtime::ranges::FLAGS`. The loaders and `validate` check against these very
//! constants, and `docs/reliability.md` lists them in a table rendered from them (a test in
//! `node-runtime` compares it with the doc, so the table cannot drift).
//!
//! A value is in range when `lo <= v <= hi` (`lo < v` when `lo_open`); `rule` states what
//! depends on other inputs (e.g. "inside `bounds`"), checked by the loader next to the range.

use core::fmt::Write as _;

use crate::obstacles::{MAX_OBSTACLES, MAX_SPEED_BOUND_MPS, OBSTACLES_KNOWN_FLAGS};
use crate::path::MAX_WAYPOINTS;

/// The largest coordinate magnitude anywhere (m): a world of ±10 km is larger than any floor a
/// ground robot plans on; a larger value is a unit error (millimetres) or garbage.
pub const WORLD_LIMIT_M: f64 = 1e4;

/// What kind of value an input is, for parsing and for generating out-of-range samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Real,
    /// An integer (count, code, sequence).
    Integer,
    /// A text whose length (in characters) is ranged.
    Text,
    /// A point `x,y` (each coordinate ranged).
    Point,
    /// A list of numbers (each ranged).
    List,
}

/// The documented range of one input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The input: a flag (`--agents`), a scenario key (`dynamics.period_s`) or a message
    /// field (`Goal.x`).
    pub input: &'static str,
    /// Unit (`m`, `s`, `ms`, `1` for a pure number).
    pub unit: &'static str,
    /// What is ranged.
    pub kind: Kind,
    /// Lower bound.
    pub lo: f64,
    /// True when `lo` itself is out of range (`lo < v`).
    pub lo_open: bool,
    /// Upper bound (inclusive; may be `+inf`).
    pub hi: f64,
    /// A rule depending on other inputs, checked next to the range ("" when none).
    pub rule: &'static str,
    /// Why these bounds.
    pub why: &'static str,
}

impl Range {
    /// `[lo, hi]` of `kind`, no rule.
    pub const fn new(
        input: &'static str,
        unit: &'static str,
        kind: Kind,
        lo: f64,
        hi: f64,
        why: &'static str,
    ) -> Self {
        Self {
            input,
            unit,
            kind,
            lo,
            lo_open: false,
            hi,
            rule: "",
            why,
        }
    }

    /// The same range with `lo` excluded.
    pub const fn open_lo(mut self) -> Self {
        self.lo_open = true;
        self
    }

    /// The same range with a rule that depends on other inputs.
    pub const fn rule(mut self, rule: &'static str) -> Self {
        self.rule = rule;
        self
    }

    /// True when `v` is in range (NaN never is).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        above && v <= self.hi
    }

    /// The interval as written in errors and the doc: `[0.001, 3600]`, `(0, 10000]`.
    pub fn interval(&self) -> String {
        format!(
            "{}{}, {}]",
            if self.lo_open { "(" } else { "[" },
            num(self.lo),
            num(self.hi)
        )
    }

    /// The range with its unit and rule: `[0.001, 3600] s`, `[-10000, 10000] m, inside bounds`.
    pub fn describe(&self) -> String {
        let mut s = self.interval();
        if self.unit != "1" {
            let _ = write!(s, " {}", self.unit);
        }
        if !self.rule.is_empty() {
            let _ = write!(s, "; {}", self.rule);
        }
        s
    }

    /// `Ok(v)` in range, else the one-line reason naming the value and the range.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(self.outside(&num(v)))
        }
    }

    /// The reason of a value (as given) out of this range.
    pub fn outside(&self, value: &str) -> String {
        format!("{value} is outside {} ({})", self.describe(), self.why)
    }

    /// Values just out of range, for tests: below `lo` (or `lo` itself when open) and above
    /// `hi` (none where the bound is infinite, or below 0 for an integer that cannot be
    /// negative).
    pub fn out_of_range_samples(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let step = |v: f64| match self.kind {
            Kind::Integer | Kind::Text => 1.0,
            _ if v == 0.0 => 1.0,
            _ => v.abs() * 0.5,
        };
        if self.lo_open {
            out.push(self.lo);
        } else if self.lo.is_finite() && !(self.kind == Kind::Integer && self.lo <= 0.0) {
            out.push(self.lo - step(self.lo));
        }
        if self.hi.is_finite() {
            out.push(self.hi + step(self.hi).max(self.hi.abs()));
        }
        out
    }
}

/// A number as the doc and the errors write it: integers without a fraction, `inf`.
pub fn num(v: f64) -> String {
    if v == f64::INFINITY {
        "+inf".to_owned()
    } else if v == f64::NEG_INFINITY {
        "-inf".to_owned()
    } else if v.fract() == 0.0 && v.abs() < 1e16 {
        format!("{v}")
    } else {
        format!("{v:?}")
    }
}

/// The ranges of the scenario keys (SPEC §1); `obstacles[i].*` stands for every obstacle.
pub const SCENARIO: &[Range] = &[
    Range::new(
        "name",
        "characters",
        Kind::Text,
        1.0,
        64.0,
        "names the namespace and seeds the Monte Carlo draw",
    ),
    Range::new(
        "bounds",
        "m",
        Kind::List,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km: larger is a unit error (mm)",
    )
    .rule("lb < ub"),
    Range::new(
        "start",
        "m",
        Kind::Point,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "the robot starts in the world, not in an obstacle",
    )
    .rule("inside `bounds`, outside every obstacle"),
    Range::new(
        "goal",
        "m",
        Kind::Point,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "a goal the planner can reach",
    )
    .rule("inside `bounds`, outside every obstacle"),
    Range::new(
        "start_heading",
        "rad",
        Kind::Real,
        -core::f64::consts::TAU,
        core::f64::consts::TAU,
        "one turn either way; larger is a value in degrees",
    ),
    Range::new(
        "start_jitter",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "radius of the Monte Carlo start disc",
    )
    .rule("at most ub − lb"),
    Range::new(
        "goal_jitter",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "radius of the Monte Carlo goal disc",
    )
    .rule("at most ub − lb"),
    Range::new(
        "obstacles",
        "entries",
        Kind::Integer,
        0.0,
        MAX_OBSTACLES as f64,
        "a snapshot holds 64",
    ),
    Range::new(
        "obstacles[i].x",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km: larger is a unit error",
    ),
    Range::new(
        "obstacles[i].y",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km: larger is a unit error",
    ),
    Range::new(
        "obstacles[i].r",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "a disc has a positive radius",
    )
    .open_lo(),
    Range::new(
        "dynamics.period_s",
        "s",
        Kind::Real,
        1e-3,
        3600.0,
        "1 ms to 1 h, as `--period-ms`: faster floods the topic",
    ),
    Range::new(
        "dynamics.radius",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "how far an obstacle strays from home",
    )
    .open_lo(),
    Range::new(
        "dynamics.max_step",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "longest step per period",
    )
    .rule("min(max_step, 2 radius) / period_s ≤ 50 m/s, the speed bound a snapshot carries"),
];

/// The ranges of the message fields a receiver checks ([`crate::Message::validate`]); a
/// snapshot's obstacle fields apply to each of its `count` obstacles, a path's waypoints to
/// each of its `count`.
pub const MESSAGES: &[Range] = &[
    Range::new(
        "*.header.stamp_ns",
        "ns",
        Kind::Integer,
        0.0,
        f64::INFINITY,
        "CLOCK_MONOTONIC of the sender",
    )
    .rule(const_format_tolerance()),
    Range::new(
        "Goal.x",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "a goal in millimetres or garbage is no goal",
    )
    .rule("the planner and the simulator also require it inside their scenario's `bounds`"),
    Range::new(
        "Goal.y",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "a goal in millimetres or garbage is no goal",
    )
    .rule("the planner and the simulator also require it inside their scenario's `bounds`"),
    Range::new(
        "ObstacleSnapshot.count",
        "entries",
        Kind::Integer,
        0.0,
        MAX_OBSTACLES as f64,
        "the array holds 64",
    ),
    Range::new(
        "ObstacleSnapshot.flags",
        "bits",
        Kind::Integer,
        0.0,
        OBSTACLES_KNOWN_FLAGS as f64,
        "unknown bits are a newer or corrupt sender",
    ),
    Range::new(
        "ObstacleSnapshot.period_s",
        "s",
        Kind::Real,
        0.0,
        3600.0,
        "0: static; at most 1 h",
    ),
    Range::new(
        "ObstacleSnapshot.speed_bound_mps",
        "m/s",
        Kind::Real,
        0.0,
        MAX_SPEED_BOUND_MPS,
        "faster than anything sharing a floor with the robot is a unit error",
    ),
    Range::new(
        "ObstacleSnapshot.obstacles.x",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km",
    ),
    Range::new(
        "ObstacleSnapshot.obstacles.y",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km",
    ),
    Range::new(
        "ObstacleSnapshot.obstacles.r",
        "m",
        Kind::Real,
        0.0,
        WORLD_LIMIT_M,
        "a disc has a positive radius",
    )
    .open_lo(),
    Range::new(
        "ObstacleSnapshot.obstacles.speed",
        "m/s",
        Kind::Real,
        0.0,
        MAX_SPEED_BOUND_MPS,
        "the norm of (vx, vy)",
    )
    .rule("at most the snapshot's `speed_bound_mps`"),
    Range::new(
        "PlannedPath.count",
        "entries",
        Kind::Integer,
        0.0,
        MAX_WAYPOINTS as f64,
        "the array holds 128",
    )
    .rule("at least 2 when the status is followable"),
    Range::new(
        "PlannedPath.status",
        "code",
        Kind::Integer,
        0.0,
        crate::path::PATH_EVADE as f64,
        "OK … EVADE",
    ),
    Range::new(
        "PlannedPath.phase",
        "code",
        Kind::Integer,
        0.0,
        crate::path::PATH_PHASE_EARLY as f64,
        "FINAL or EARLY",
    ),
    Range::new(
        "PlannedPath.reason",
        "code",
        Kind::Integer,
        0.0,
        crate::path::PATH_REASON_THREATENED as f64,
        "NONE … THREATENED",
    ),
    Range::new(
        "PlannedPath.algorithm",
        "code",
        Kind::Integer,
        0.0,
        crate::path::ALGORITHM_EXACT as f64,
        "NONE … EXACT",
    ),
    Range::new(
        "PlannedPath.cost",
        "1",
        Kind::Real,
        0.0,
        f64::INFINITY,
        "a cost is not negative",
    ),
    Range::new(
        "PlannedPath.length_m",
        "m",
        Kind::Real,
        0.0,
        f64::INFINITY,
        "a length is not negative",
    ),
    Range::new(
        "PlannedPath.duration_s",
        "s",
        Kind::Real,
        0.0,
        f64::INFINITY,
        "a duration is not negative",
    ),
    Range::new(
        "PlannedPath.waypoints",
        "m",
        Kind::Point,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km: the robot is told where to drive",
    ),
    Range::new(
        "RobotState.odom.x/y",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km: the planner plans from it",
    ),
    Range::new(
        "RobotState.truth.x/y",
        "m",
        Kind::Real,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "±10 km",
    ),
    Range::new(
        "RobotState.distance_m",
        "m",
        Kind::Real,
        0.0,
        f64::INFINITY,
        "odometer: finite, not negative",
    ),
    Range::new(
        "RobotState.status",
        "bits",
        Kind::Integer,
        0.0,
        crate::robot_state::ROBOT_KNOWN_STATUS as f64,
        "unknown bits are a newer or corrupt sender",
    ),
];

const fn const_format_tolerance() -> &'static str {
    // FUTURE_TOLERANCE_NS, written out (checked by a unit test).
    "at most the receiver's now + 1000000 ns"
}

/// The range of `input` in `table`. Panics when there is none: a bug of this crate's tables.
pub fn of(table: &'static [Range], input: &str) -> &'static Range {
    table
        .iter()
        .find(|r| r.input == input)
        .unwrap_or_else(|| panic!("no documented range for `{input}`"))
}

/// The scenario key's range.
pub fn scenario(key: &str) -> &'static Range {
    of(SCENARIO, key)
}

/// The message field's range.
pub fn message(field: &str) -> &'static Range {
    of(MESSAGES, field)
}

/// Markdown rows `| input | unit | range | why | what_happens |` of `table`.
pub fn markdown_rows(table: &[Range], what_happens: &str) -> String {
    let mut out = String::new();
    for r in table {
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} |",
            r.input,
            r.unit,
            r.describe().replace('|', "\\|"),
            r.why,
            what_happens
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::header::FUTURE_TOLERANCE_NS;

    #[test]
    fn the_written_tolerance_is_the_constant() {
        assert!(
            message("*.header.stamp_ns")
                .rule
                .contains(&FUTURE_TOLERANCE_NS.to_string())
        );
    }

    #[test]
    fn inputs_are_unique_and_bounds_ordered() {
        for table in [SCENARIO, MESSAGES] {
            let names: std::collections::BTreeSet<_> = table.iter().map(|r| r.input).collect();
            assert_eq!(names.len(), table.len());
            for r in table {
                assert!(r.lo < r.hi, "{r:?}");
                assert!(!r.why.is_empty(), "{r:?}");
            }
        }
    }

    #[test]
    fn samples_are_out_of_range_and_the_reason_names_value_and_range() {
        for r in SCENARIO.iter().chain(MESSAGES) {
            for v in r.out_of_range_samples() {
                let e = r.check(v).unwrap_err();
                assert!(e.contains(&num(v)) && e.contains(&r.interval()), "{e}");
            }
            assert!(r.check(r.hi).is_ok() || !r.hi.is_finite());
        }
        let p = scenario("dynamics.period_s");
        assert_eq!(p.out_of_range_samples(), vec![5e-4, 7200.0]);
        assert!(p.check(1e-9).unwrap_err().contains("[0.001, 3600] s"));
        assert!(scenario("obstacles[i].r").check(0.0).is_err());
    }
}
