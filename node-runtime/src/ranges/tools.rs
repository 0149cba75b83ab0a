//! The documented range of every numeric and path flag of the user tools (issue 15): `launch`,
//! `soak`, `hop`, `record`, `replay` (crate `tools`) and `montecarlo`, `worlds` (crate
//! `study`). Same registry style as the daemons' [`super::FLAGS`]: the binaries parse with
//! [`super::real`], [`super::int`] and [`super::path`] built from these constants, and
//! `docs/reliability.md` lists them (rendered by [`super::markdown`]).
//!
//! A flag that a tool passes on to a daemon (`--budget-ms`, `--period-ms`, `--max-step`) or
//! that means the same as the daemon's (`montecarlo --horizon-s`) keeps the daemon's range.

use ipc_types::ranges::{Kind, Range, WORLD_LIMIT_M};

use super::{Flag, flag, i, r};

/// The user tools the table covers.
pub const BINARIES: &[&str] = &[
    "launch",
    "soak",
    "hop",
    "record",
    "replay",
    "montecarlo",
    "worlds",
];

/// The longest path Linux takes (`PATH_MAX`, bytes).
pub const PATH_MAX: f64 = 4096.0;

/// A path flag: not empty, at most [`PATH_MAX`] bytes; `rule` says what the file must be.
const fn path(bins: &'static [&'static str], input: &'static str, rule: &'static str) -> Flag {
    flag(
        bins,
        Range::new(
            input,
            "bytes",
            Kind::Text,
            1.0,
            PATH_MAX,
            "a file name: not empty, at most PATH_MAX",
        )
        .rule(rule),
    )
}

/// The same range as a daemon's flag, for other binaries.
const fn same(bins: &'static [&'static str], daemon: Flag) -> Flag {
    flag(bins, daemon.range)
}

const STUDIES: &[&str] = &["montecarlo", "worlds"];
const SYSTEMS: &[&str] = &["launch", "soak"];
const DAY_S: f64 = 86_400.0;
const LISTS: &str = "montecarlo: one value; worlds: a comma-separated list, each in range";

/// `--scenario` of launch, soak and montecarlo.
pub const SCENARIO: Flag = path(
    &["launch", "soak", "montecarlo"],
    "--scenario",
    "a readable scenario file (its keys: the scenario table); exit 2 naming file, key and value otherwise",
);
/// `--budget-ms` of launch and soak: passed to the planner, its range.
pub const BUDGET_MS: Flag = same(SYSTEMS, super::BUDGET_MS);
/// `--budget-ms` of the studies: the planner's range.
pub const STUDY_BUDGET_MS: Flag = flag(STUDIES, super::BUDGET_MS.range.rule(LISTS));
/// `montecarlo --replan-budget-ms`.
pub const REPLAN_BUDGET_MS: Flag = flag(
    &["montecarlo"],
    Range {
        input: "--replan-budget-ms",
        ..super::BUDGET_MS.range
    }
    .rule(""),
);
/// `--max-evals` of the studies.
pub const MAX_EVALS: Flag = flag(
    STUDIES,
    i(
        "--max-evals",
        "evaluations",
        1.0,
        1e12,
        "at least one evaluation; checked between iterations",
    )
    .rule(LISTS),
);
/// `montecarlo --replan-max-evals`.
pub const REPLAN_MAX_EVALS: Flag = flag(
    &["montecarlo"],
    Range {
        input: "--replan-max-evals",
        ..MAX_EVALS.range
    }
    .rule(""),
);
/// `--agents` of the studies: the planner's range.
pub const AGENTS: Flag = same(STUDIES, super::AGENTS);
/// `launch --timeout-s`.
pub const TIMEOUT_S: Flag = flag(
    &["launch"],
    r(
        "--timeout-s",
        "s",
        0.0,
        DAY_S,
        "give up after this long; a day is longer than any trip",
    )
    .open_lo(),
);
/// `--record` of launch and soak.
pub const RECORD: Flag = path(SYSTEMS, "--record", "an MCAP file, created or truncated");
/// `launch --svg`, `replay --svg`.
pub const SVG: Flag = path(
    &["launch", "replay"],
    "--svg",
    "an SVG file, created or truncated",
);
/// `--port` of launch and soak.
pub const PORT: Flag = flag(
    SYSTEMS,
    i(
        "--port",
        "port",
        1.0,
        65_535.0,
        "a TCP port on loopback; 0 is none",
    )
    .rule("with --split only"),
);
/// `soak --duration-s`.
pub const SOAK_DURATION_S: Flag = flag(
    &["soak"],
    r(
        "--duration-s",
        "s",
        0.0,
        30.0 * DAY_S,
        "how long to soak; longer than 30 days is a unit error (ms)",
    )
    .open_lo(),
);
/// `soak --period-ms`: passed to the feed and the simulator, their range.
pub const PERIOD_MS: Flag = same(&["soak"], super::PERIOD_MS);
/// `soak --obstacles`.
pub const OBSTACLES: Flag = flag(
    &["soak"],
    i("--obstacles", "obstacles", 0.0, 64.0, "a snapshot holds 64")
        .rule("in total: at least the scenario's"),
);
/// `soak --max-step`: passed to the feed, its range.
pub const MAX_STEP: Flag = same(&["soak"], super::MAX_STEP);
/// `soak --out`, `montecarlo --out`, `worlds --out`.
pub const OUT: Flag = path(
    &["soak", "montecarlo", "worlds"],
    "--out",
    "a directory, created if missing",
);
/// `soak --max-p99-ms`.
pub const MAX_P99_MS: Flag = flag(
    &["soak"],
    r(
        "--max-p99-ms",
        "ms",
        0.0,
        3_600_000.0,
        "a latency threshold; above 1 h is a unit error",
    )
    .open_lo(),
);
/// `soak --max-early-p99-ms`.
pub const MAX_EARLY_P99_MS: Flag = flag(
    &["soak"],
    Range {
        input: "--max-early-p99-ms",
        ..MAX_P99_MS.range
    },
);
/// `soak --max-overruns`.
pub const MAX_OVERRUNS: Flag = flag(
    &["soak"],
    i(
        "--max-overruns",
        "cycles",
        0.0,
        1e12,
        "a count threshold: more cycles than a year at 1 kHz",
    ),
);
/// `soak --max-rss-growth-kb`.
pub const MAX_RSS_GROWTH_KB: Flag = flag(
    &["soak"],
    i(
        "--max-rss-growth-kb",
        "kB",
        0.0,
        1e9,
        "growth threshold; 1 TB is more than any machine",
    ),
);
/// `soak --min-planned-pct`.
pub const MIN_PLANNED_PCT: Flag = flag(
    &["soak"],
    r("--min-planned-pct", "%", 0.0, 100.0, "a share"),
);
/// `soak --max-not-ok-pct`.
pub const MAX_NOT_OK_PCT: Flag = flag(&["soak"], r("--max-not-ok-pct", "%", 0.0, 100.0, "a share"));
/// `soak --max-shm-growth`.
pub const MAX_SHM_GROWTH: Flag = flag(
    &["soak"],
    i(
        "--max-shm-growth",
        "files",
        0.0,
        1e6,
        "growth threshold of the iceoryx2 files",
    ),
);
/// `soak --max-contacts`.
pub const MAX_CONTACTS: Flag = flag(
    &["soak"],
    i("--max-contacts", "contacts", 0.0, 1e6, "a count threshold"),
);
/// `soak --pin-planner`.
pub const PIN_PLANNER: Flag = flag(
    &["soak"],
    i(
        "--pin-planner",
        "CPU",
        0.0,
        1023.0,
        "a CPU number (CPU_SETSIZE 1024)",
    )
    .rule("below this machine's CPU count"),
);
/// `soak --pin-others`.
pub const PIN_OTHERS: Flag = flag(
    &["soak"],
    Range {
        input: "--pin-others",
        ..PIN_PLANNER.range
    },
);
/// `soak --live-s`.
pub const LIVE_S: Flag = flag(
    &["soak"],
    r(
        "--live-s",
        "s",
        0.0,
        DAY_S,
        "seconds between live lines; 0 none",
    ),
);
/// `hop --rate-hz`.
pub const RATE_HZ: Flag = flag(
    &["hop"],
    r(
        "--rate-hz",
        "Hz",
        0.0,
        100_000.0,
        "pings per second; faster than 10 µs apart measures the queue, not a hop",
    )
    .open_lo(),
);
/// `hop --count`.
pub const COUNT: Flag = flag(
    &["hop"],
    i(
        "--count",
        "pings",
        1.0,
        1e8,
        "measured pings per wait mode; 10⁸ is hours even at the top rate",
    ),
);
/// `hop --warmup`.
pub const WARMUP: Flag = flag(
    &["hop"],
    i("--warmup", "pings", 0.0, 1e8, "unmeasured pings first"),
);
/// `hop --pin`.
pub const PIN: Flag = flag(
    &["hop"],
    Range::new(
        "--pin",
        "CPU",
        Kind::List,
        0.0,
        1023.0,
        "CPU numbers (CPU_SETSIZE 1024)",
    )
    .rule("CPU_A,CPU_B, each below this machine's CPU count"),
);
/// `hop --timeout-ms`.
pub const TIMEOUT_MS: Flag = flag(
    &["hop"],
    i(
        "--timeout-ms",
        "ms",
        1.0,
        3_600_000.0,
        "a pong later than this is lost; above 1 h is a unit error",
    ),
);
/// `record --out`.
pub const RECORD_OUT: Flag = path(&["record"], "--out", "an MCAP file, created or truncated");
/// `record --duration-s`.
pub const RECORD_DURATION_S: Flag = flag(
    &["record"],
    r(
        "--duration-s",
        "s",
        1e-3,
        1e7,
        "stop after this long; 10⁷ s is four months",
    ),
);
/// `replay FILE`.
pub const FILE: Flag = path(
    &["replay"],
    "FILE",
    "an MCAP recording of this system (record, launch --record, soak --record)",
);
/// `replay --speed`.
pub const SPEED: Flag = flag(
    &["replay"],
    r(
        "--speed",
        "1",
        0.1,
        100.0,
        "time factor; beyond, the schedule is no longer the recorded one",
    ),
);
/// `replay --hold-s`.
pub const HOLD_S: Flag = flag(
    &["replay"],
    r(
        "--hold-s",
        "s",
        0.0,
        DAY_S,
        "keep publishing the last snapshot this long",
    ),
);
/// `replay --tail-s`.
pub const TAIL_S: Flag = flag(
    &["replay"],
    r(
        "--tail-s",
        "s",
        0.0,
        60.0,
        "wait for the last paths of --compare",
    ),
);
/// `montecarlo --trials`.
pub const TRIALS: Flag = flag(
    &["montecarlo"],
    i(
        "--trials",
        "trials",
        1.0,
        1e6,
        "trials per mode; 10⁶ is weeks of work",
    ),
);
/// `montecarlo --jobs`.
pub const JOBS: Flag = flag(
    &["montecarlo"],
    i(
        "--jobs",
        "threads",
        1.0,
        1024.0,
        "parallel work items; more than CPU_SETSIZE only queues",
    ),
);
/// `montecarlo --static-clearance`: the planner's `--clearance` range.
pub const STATIC_CLEARANCE: Flag = flag(
    &["montecarlo"],
    Range {
        input: "--static-clearance",
        ..super::CLEARANCE.range
    },
);
/// `montecarlo --clearance`: the planner's range.
pub const CLEARANCE: Flag = same(&["montecarlo"], super::CLEARANCE);
/// `montecarlo --robot-radius`: the simulator's range.
pub const ROBOT_RADIUS: Flag = same(&["montecarlo"], super::ROBOT_RADIUS);
/// `montecarlo --time-limit-s`.
pub const TIME_LIMIT_S: Flag = flag(
    &["montecarlo"],
    r(
        "--time-limit-s",
        "s",
        0.0,
        DAY_S,
        "simulated time per trial",
    )
    .open_lo(),
);
/// `montecarlo --dt`.
pub const DT: Flag = flag(
    &["montecarlo"],
    r(
        "--dt",
        "s",
        1e-3,
        1.0,
        "simulation step, as robot-sim's --dt-ms",
    ),
);
/// `montecarlo --replan-period-s`.
pub const REPLAN_PERIOD_S: Flag = flag(
    &["montecarlo"],
    r(
        "--replan-period-s",
        "s",
        1e-3,
        3600.0,
        "as `dynamics.period_s`",
    )
    .rule("at least --dt"),
);
/// `montecarlo --latency-ms`.
pub const LATENCY_MS: Flag = flag(
    &["montecarlo"],
    r(
        "--latency-ms",
        "ms",
        0.0,
        10_000.0,
        "snapshot to path, the daemon's budget",
    ),
);
/// `montecarlo --horizon-s`: the planner daemon's range.
pub const HORIZON_S: Flag = same(&["montecarlo"], super::HORIZON_S);
/// `montecarlo --motion-periods`: the planner daemon's range.
pub const MOTION_PERIODS: Flag = same(&["montecarlo"], super::MOTION_PERIODS);
/// `montecarlo --evade-horizon-s`: the planner daemon's range.
pub const EVADE_HORIZON_S: Flag = same(&["montecarlo"], super::EVADE_HORIZON_S);
/// `montecarlo --closing-s`, `launch --closing-s`, `soak --closing-s`: the planner daemon's
/// range.
pub const CLOSING_S: Flag = same(&["montecarlo", "launch", "soak"], super::CLOSING_S);
/// `montecarlo --early-evals`: the planner daemon's range.
pub const EARLY_EVALS: Flag = same(&["montecarlo"], super::EARLY_EVALS);
/// `montecarlo --lookahead-s`: the planner daemon's range.
pub const LOOKAHEAD_S: Flag = same(&["montecarlo"], super::LOOKAHEAD_S);
/// `montecarlo --standoff-margin-m`: the planner daemon's range.
pub const STANDOFF_MARGIN_M: Flag = same(&["montecarlo"], super::STANDOFF_MARGIN_M);
/// `montecarlo --first-trial`.
pub const FIRST_TRIAL: Flag = flag(
    &["montecarlo"],
    i(
        "--first-trial",
        "trial",
        0.0,
        999_999.0,
        "the first trial's index (its seed and start/goal draw)",
    ),
);
/// `montecarlo --figure-trial`.
pub const FIGURE_TRIAL: Flag = flag(
    &["montecarlo"],
    i(
        "--figure-trial",
        "trial",
        0.0,
        999_999.0,
        "the trial drawn in the figures",
    )
    .rule("among the trials run"),
);
/// `worlds --worlds`.
pub const WORLDS: Flag = flag(
    &["worlds"],
    i(
        "--worlds",
        "worlds",
        1.0,
        1e6,
        "seeded random worlds; 10⁶ is days of work",
    ),
);
/// `worlds --discs`.
pub const DISCS: Flag = flag(
    &["worlds"],
    Range::new(
        "--discs",
        "discs",
        Kind::List,
        0.0,
        256.0,
        "discs per world",
    )
    .rule("LO-HI, integers, LO ≤ HI"),
);
/// `worlds --radius`.
pub const RADIUS: Flag = flag(
    &["worlds"],
    Range::new(
        "--radius",
        "m",
        Kind::List,
        0.0,
        WORLD_LIMIT_M,
        "disc radii; a disc has a positive radius",
    )
    .open_lo()
    .rule("LO-HI, LO ≤ HI"),
);
/// `worlds --name`.
pub const NAME: Flag = flag(
    &["worlds"],
    Range::new(
        "--name",
        "characters",
        Kind::Text,
        1.0,
        64.0,
        "the file stem of the outputs",
    )
    .rule("no `/`"),
);

/// Every ranged flag of the user tools.
pub const FLAGS: &[Flag] = &[
    SCENARIO,
    BUDGET_MS,
    STUDY_BUDGET_MS,
    REPLAN_BUDGET_MS,
    MAX_EVALS,
    REPLAN_MAX_EVALS,
    AGENTS,
    TIMEOUT_S,
    RECORD,
    SVG,
    PORT,
    SOAK_DURATION_S,
    PERIOD_MS,
    OBSTACLES,
    MAX_STEP,
    OUT,
    MAX_P99_MS,
    MAX_EARLY_P99_MS,
    MAX_OVERRUNS,
    MAX_RSS_GROWTH_KB,
    MIN_PLANNED_PCT,
    MAX_NOT_OK_PCT,
    MAX_SHM_GROWTH,
    MAX_CONTACTS,
    PIN_PLANNER,
    PIN_OTHERS,
    LIVE_S,
    RATE_HZ,
    COUNT,
    WARMUP,
    PIN,
    TIMEOUT_MS,
    RECORD_OUT,
    RECORD_DURATION_S,
    FILE,
    SPEED,
    HOLD_S,
    TAIL_S,
    TRIALS,
    FIRST_TRIAL,
    JOBS,
    STATIC_CLEARANCE,
    CLEARANCE,
    ROBOT_RADIUS,
    TIME_LIMIT_S,
    DT,
    REPLAN_PERIOD_S,
    LATENCY_MS,
    HORIZON_S,
    MOTION_PERIODS,
    EVADE_HORIZON_S,
    CLOSING_S,
    EARLY_EVALS,
    LOOKAHEAD_S,
    STANDOFF_MARGIN_M,
    FIGURE_TRIAL,
    WORLDS,
    DISCS,
    RADIUS,
    NAME,
];

/// The tools' flags without a numeric range, and what checks them instead (beside the
/// daemons' [`super::UNRANGED`], which names `--seed`, `--namespace`, ... once for all).
pub const UNRANGED: &[(&str, &str)] = &[
    ("--verbose", "a switch"),
    ("--split", "a switch"),
    ("--bridge", "a switch"),
    ("--any-namespace", "a switch"),
    ("--compare", "a switch"),
    ("--cold-replans", "a switch"),
    ("--lean", "a switch"),
    ("--overlap", "a switch"),
    ("--message", "state, obstacles or path"),
    ("--wait", "waitset, spin or both"),
    ("--mode", "static or dynamic"),
    ("--set", "tune or holdout"),
    (
        "--algorithms",
        "distinct names of hybrid, hho, avoa, woa, gwo, sca, refined",
    ),
    ("--variants", "paper, refined or refined-hN"),
    (
        "--echo, --echo-cpu",
        "hop internal (hidden): the echo process's domain and CPU",
    ),
];
