//! The documented range of every input (issue 15): one [`Range`] per scenario key
//! ([`SCENARIO`]) and per message field ([`MESSAGES`]); the flags' ranges are
//! `node_runtime::ranges::FLAGS`. The loaders and `validate` check against these very
//! constants, and `docs/reliability.md` lists them in a table rendered from them (a test in
//! `node-runtime` compares it with the doc, so the table cannot drift).
//!
//! A value is in range when `lo <= v <= hi` (`lo < v` when `lo_open`); `rule` states what
//! depends on other inputs (e.g. "inside `bounds`"), checked by the loader next to the range.

use core::f64::consts::TAU;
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

    /// `[lo, hi]` of a real number, no rule.
    pub const fn real(
        input: &'static str,
        unit: &'static str,
        lo: f64,
        hi: f64,
        why: &'static str,
    ) -> Self {
        Self::new(input, unit, Kind::Real, lo, hi, why)
    }

    /// A coordinate (or list or point of them) in metres within ±[`WORLD_LIMIT_M`].
    pub const fn world(input: &'static str, kind: Kind, why: &'static str) -> Self {
        Self::new(input, "m", kind, -WORLD_LIMIT_M, WORLD_LIMIT_M, why)
    }

    /// The same range of an integer.
    pub const fn integer(mut self) -> Self {
        self.kind = Kind::Integer;
        self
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
    Range::world("bounds", Kind::List, "±10 km: larger is a unit error (mm)").rule("lb < ub"),
    Range::world(
        "start",
        Kind::Point,
        "the robot starts in the world, not in an obstacle",
    )
    .rule("inside `bounds`, outside every obstacle"),
    Range::world("goal", Kind::Point, "a goal the planner can reach")
        .rule("inside `bounds`, outside every obstacle"),
    Range::real(
        "start_heading",
        "rad",
        -TAU,
        TAU,
        "one turn either way; larger is a value in degrees",
    ),
    Range::real(
        "start_jitter",
        "m",
        0.0,
        WORLD_LIMIT_M,
        "radius of the Monte Carlo start disc",
    )
    .rule("at most ub − lb"),
    Range::real(
        "goal_jitter",
        "m",
        0.0,
        WORLD_LIMIT_M,
        "radius of the Monte Carlo goal disc",
    )
    .rule("at most ub − lb"),
    Range::real(
        "obstacles",
        "entries",
        0.0,
        MAX_OBSTACLES as f64,
        "a snapshot holds 64",
    )
    .integer(),
    Range::world(
        "obstacles[i].x",
        Kind::Real,
        "±10 km: larger is a unit error",
    ),
    Range::world(
        "obstacles[i].y",
        Kind::Real,
        "±10 km: larger is a unit error",
    ),
    disc_radius("obstacles[i].r"),
    Range::real(
        "dynamics.period_s",
        "s",
        1e-3,
        3600.0,
        "1 ms to 1 h, as `--period-ms`: faster floods the topic",
    ),
    Range::real(
        "dynamics.radius",
        "m",
        0.0,
        WORLD_LIMIT_M,
        "how far an obstacle strays from home",
    )
    .open_lo(),
    Range::real(
        "dynamics.max_step",
        "m",
        0.0,
        WORLD_LIMIT_M,
        "longest step per period",
    )
    .rule("min(max_step, 2 radius) / period_s ≤ 50 m/s, the speed bound a snapshot carries"),
];

/// The fastest a robot may report driving (m/s): ten times the paper's `v_max` of 0.5 m/s,
/// faster than any differential-drive robot sharing a floor with people; more is a unit error
/// (mm/s) or garbage.
pub const MAX_ROBOT_SPEED_MPS: f64 = 5.0;

/// The fastest a robot may report turning (rad/s): ten times the paper's `w_max` of 3 rad/s;
/// more is a value in degrees per second or garbage.
pub const MAX_ROBOT_TURN_RATE_RADPS: f64 = 30.0;

/// The most negative clearance a robot may report (m): a robot of at most 10 m radius inside a
/// disc of at most [`WORLD_LIMIT_M`] radius overlaps it by less than twice the world limit.
pub const MIN_CLEARANCE_M: f64 = -2.0 * WORLD_LIMIT_M;

const GOAL_RULE: &str =
    "the planner and the simulator also require it inside their scenario's `bounds`";

/// The ranges of the message fields a receiver checks ([`crate::Message::validate`]); a
/// snapshot's obstacle fields apply to each of its `count` obstacles, a path's waypoints to
/// each of its `count`.
pub const MESSAGES: &[Range] = &[
    Range::real(
        "*.header.stamp_ns",
        "ns",
        0.0,
        f64::INFINITY,
        "CLOCK_MONOTONIC of the sender",
    )
    .integer()
    .rule(const_format_tolerance()),
    Range::world(
        "Goal.x",
        Kind::Real,
        "a goal in millimetres or garbage is no goal",
    )
    .rule(GOAL_RULE),
    Range::world(
        "Goal.y",
        Kind::Real,
        "a goal in millimetres or garbage is no goal",
    )
    .rule(GOAL_RULE),
    Range::real(
        "ObstacleSnapshot.count",
        "entries",
        0.0,
        MAX_OBSTACLES as f64,
        "the array holds 64",
    )
    .integer(),
    code(
        "ObstacleSnapshot.flags",
        "bits",
        OBSTACLES_KNOWN_FLAGS,
        "unknown bits are a newer or corrupt sender",
    ),
    Range::real(
        "ObstacleSnapshot.period_s",
        "s",
        0.0,
        3600.0,
        "0: static; at most 1 h",
    ),
    Range::real(
        "ObstacleSnapshot.speed_bound_mps",
        "m/s",
        0.0,
        MAX_SPEED_BOUND_MPS,
        "faster than anything sharing a floor with the robot is a unit error",
    ),
    Range::world("ObstacleSnapshot.obstacles.x", Kind::Real, "±10 km"),
    Range::world("ObstacleSnapshot.obstacles.y", Kind::Real, "±10 km"),
    disc_radius("ObstacleSnapshot.obstacles.r"),
    Range::real(
        "ObstacleSnapshot.obstacles.speed",
        "m/s",
        0.0,
        MAX_SPEED_BOUND_MPS,
        "the norm of (vx, vy)",
    )
    .rule("at most the snapshot's `speed_bound_mps`"),
    Range::real(
        "PlannedPath.count",
        "entries",
        0.0,
        MAX_WAYPOINTS as f64,
        "the array holds 128",
    )
    .integer()
    .rule("at least 2 when the status is followable"),
    code(
        "PlannedPath.status",
        "code",
        crate::path::PATH_EVADE,
        "OK … EVADE",
    ),
    code(
        "PlannedPath.phase",
        "code",
        crate::path::PATH_PHASE_EARLY,
        "FINAL or EARLY",
    ),
    code(
        "PlannedPath.reason",
        "code",
        crate::path::PATH_REASON_HELD,
        "NONE … HELD",
    ),
    code(
        "PlannedPath.algorithm",
        "code",
        crate::path::ALGORITHM_EXACT,
        "NONE … EXACT",
    ),
    Range::real(
        "PlannedPath.cost",
        "1",
        0.0,
        f64::INFINITY,
        "a cost is not negative",
    ),
    Range::real(
        "PlannedPath.length_m",
        "m",
        0.0,
        f64::INFINITY,
        "a length is not negative (+inf: not evaluated)",
    ),
    Range::real(
        "PlannedPath.duration_s",
        "s",
        0.0,
        f64::INFINITY,
        "a duration is not negative (+inf: not evaluated)",
    ),
    Range::world(
        "PlannedPath.waypoints",
        Kind::Point,
        "±10 km: the robot is told where to drive",
    ),
    Range::world(
        "RobotState.odom.x/y",
        Kind::Real,
        "±10 km: the planner plans from it",
    ),
    Range::world("RobotState.truth.x/y", Kind::Real, "±10 km"),
    Range::real(
        "RobotState.odom.theta",
        "rad",
        -TAU,
        TAU,
        "one turn either way, as `start_heading`; larger is degrees or garbage",
    ),
    Range::real(
        "RobotState.truth.theta",
        "rad",
        -TAU,
        TAU,
        "one turn either way, as `start_heading`",
    ),
    Range::real(
        "RobotState.v_mps",
        "m/s",
        -MAX_ROBOT_SPEED_MPS,
        MAX_ROBOT_SPEED_MPS,
        "10 × the paper's v_max of 0.5 m/s; more is mm/s or garbage",
    ),
    Range::real(
        "RobotState.omega_radps",
        "rad/s",
        -MAX_ROBOT_TURN_RATE_RADPS,
        MAX_ROBOT_TURN_RATE_RADPS,
        "10 × the paper's w_max of 3 rad/s; more is degrees/s or garbage",
    ),
    Range::real(
        "RobotState.distance_m",
        "m",
        0.0,
        f64::INFINITY,
        "odometer: finite, not negative",
    ),
    Range::world("RobotState.goal_x/y", Kind::Real, "±10 km, as `Goal.x`")
        .rule("checked only when `goal_seq` is not NO_SEQ"),
    Range::real(
        "RobotState.min_clearance_m",
        "m",
        MIN_CLEARANCE_M,
        f64::INFINITY,
        "negative: overlap, less than a 10 km disc; +inf: no obstacle yet",
    ),
    code(
        "RobotState.status",
        "bits",
        crate::robot_state::ROBOT_KNOWN_STATUS,
        "unknown bits are a newer or corrupt sender",
    ),
];

/// The message fields without a checked range, and why any value is acceptable.
pub const UNRANGED_FIELDS: &[(&str, &str)] = &[
    (
        "*.header.seq",
        "any 64-bit counter; repeats and regressions are dropped by the receiver's sequence check, a restart is told by the stamp",
    ),
    (
        "*_seq (goal, path, obstacles, state)",
        "any 64-bit sequence number of another topic, or NO_SEQ",
    ),
    (
        "PlannedPath.obstacles_stamp_ns / state_stamp_ns",
        "the stamp rule of `*.header.stamp_ns`",
    ),
    (
        "PlannedPath.min_clearance_m",
        "any number but NaN: −inf when the planner could not measure it",
    ),
    (
        "PlannedPath.planning_ns / evals / iterations",
        "counters for the record, not read to act",
    ),
    ("RobotState.collisions", "a counter, any 32-bit value"),
    (
        "ObstacleSnapshot.obstacles.vx/vy",
        "ranged through their norm, `ObstacleSnapshot.obstacles.speed`",
    ),
];

/// `(0, WORLD_LIMIT_M]` m of a disc's radius.
const fn disc_radius(input: &'static str) -> Range {
    Range::real(
        input,
        "m",
        0.0,
        WORLD_LIMIT_M,
        "a disc has a positive radius",
    )
    .open_lo()
}

/// `[0, hi]` of a code or bit set (`unit` "code" or "bits").
const fn code(input: &'static str, unit: &'static str, hi: u32, why: &'static str) -> Range {
    Range::real(input, unit, 0.0, hi as f64, why).integer()
}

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

/// A valid dynamic scenario with one obstacle: what the tests write out-of-range values into
/// ([`scenario_with`]; `ipc-types`' range tests and the end-to-end `bad_input` tests).
pub const SAMPLE_SCENARIO: &str = "\
name = \"r\"
bounds = [-10.0, 10.0]
start = [0.0, 2.0]
goal = [6.0, 6.0]
start_heading = 0.0
start_jitter = 1.0
goal_jitter = 1.0

[[obstacles]]
x = 2.5
y = 0.0
r = 1.0

[dynamics]
period_s = 0.2
radius = 2.0
max_step = 0.1
";

/// [`SAMPLE_SCENARIO`] with the scenario key `key` (a row of [`SCENARIO`]) set to `v`: for
/// `name` a name of `v` characters, for `obstacles` `v` obstacles, for `bounds` the bound
/// on `v`'s side, for `start` / `goal` the x coordinate. Panics on a key it has no case for
/// (a new row must get one).
pub fn scenario_with(key: &str, v: f64) -> String {
    let set = |start: &str, line: String| {
        let old = SAMPLE_SCENARIO
            .lines()
            .find(|l| l.starts_with(start))
            .unwrap_or_else(|| panic!("{start}"));
        let text = format!("\n{SAMPLE_SCENARIO}");
        text.replacen(&format!("\n{old}\n"), &format!("\n{line}\n"), 1)[1..].to_owned()
    };
    let n = |v: f64| format!("{v:?}");
    match key {
        "name" => set(
            "name",
            format!("name = {:?}", "n".repeat(v.max(0.0) as usize)),
        ),
        "bounds" if v < 0.0 => set("bounds", format!("bounds = [{}, 10.0]", n(v))),
        "bounds" => set("bounds", format!("bounds = [-10.0, {}]", n(v))),
        "start" => set("start ", format!("start = [{}, 2.0]", n(v))),
        "goal" => set("goal ", format!("goal = [{}, 6.0]", n(v))),
        "start_heading" | "start_jitter" | "goal_jitter" => {
            set(&format!("{key} "), format!("{key} = {}", n(v)))
        }
        "obstacles" => {
            let one = "[[obstacles]]\nx = -9.0\ny = -9.0\nr = 0.1\n";
            let (head, dynamics) = SAMPLE_SCENARIO
                .split_once("[dynamics]")
                .unwrap_or((SAMPLE_SCENARIO, ""));
            let extra = one.repeat((v.max(1.0) as usize) - 1);
            format!("{head}{extra}[dynamics]{dynamics}")
        }
        "obstacles[i].x" => set("x =", format!("x = {}", n(v))),
        "obstacles[i].y" => set("y =", format!("y = {}", n(v))),
        "obstacles[i].r" => set("r =", format!("r = {}", n(v))),
        "dynamics.period_s" => set("period_s", format!("period_s = {}", n(v))),
        "dynamics.radius" => set("radius", format!("radius = {}", n(v))),
        "dynamics.max_step" => set("max_step", format!("max_step = {}", n(v))),
        other => panic!("no sample case for the documented scenario key `{other}`"),
    }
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
