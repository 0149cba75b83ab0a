//! The documented range of every numeric flag (issue 15), next to the scenario keys' and
//! message fields' ([`ipc_types::ranges`]): one [`Flag`] per flag and the binaries that take
//! it. The binaries parse with [`real`] / [`int`] built from these constants, so the range in
//! `--help`, in the error and in `docs/reliability.md` is the one enforced.
//!
//! `docs/reliability.md` holds the three tables between `<!-- ranges:begin -->` and
//! `<!-- ranges:end -->`, rendered by [`markdown`]; the test `the_doc_table_is_the_registry`
//! fails when they differ. Regenerate with
//! `REPLAN_WRITE_RANGES=1 cargo test --release -p node-runtime the_doc_table`.

use core::fmt::Write as _;
use std::path::PathBuf;

use ipc_types::ranges::{self as ipc_ranges, Kind, Range, WORLD_LIMIT_M};

pub mod tools;

/// The daemons.
const DAEMONS: &[&str] = &["planner-daemon", "robot-sim", "obstacle-feed"];
/// The binaries that take the world flags (`--start`, `--goal`).
const WORLD: &[&str] = &["planner-daemon", "robot-sim", "obstacle-feed", "plan"];
/// The binaries that take the planner's flags.
const PLANNERS: &[&str] = &["planner-daemon", "plan"];

/// A flag's range and the binaries that take it with that range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flag {
    /// The range (`input` is the flag, `--agents`).
    pub range: Range,
    /// The binaries.
    pub bins: &'static [&'static str],
}

const fn flag(bins: &'static [&'static str], range: Range) -> Flag {
    Flag { range, bins }
}

const fn r(input: &'static str, unit: &'static str, lo: f64, hi: f64, why: &'static str) -> Range {
    Range::real(input, unit, lo, hi, why)
}

const fn i(input: &'static str, unit: &'static str, lo: f64, hi: f64, why: &'static str) -> Range {
    r(input, unit, lo, hi, why).integer()
}

/// `--start`, `--goal`.
pub const START: Flag = flag(
    WORLD,
    Range::new(
        "--start",
        "m",
        Kind::Point,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "the scenario's start override",
    )
    .rule("x,y inside the scenario's `bounds`, outside every obstacle (`plan`: inflated by the clearance)"),
);
/// `--goal`.
pub const GOAL: Flag = flag(
    WORLD,
    Range::new(
        "--goal",
        "m",
        Kind::Point,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "the scenario's goal override",
    )
    .rule("x,y inside the scenario's `bounds`, outside every obstacle (`plan`: inflated by the clearance)"),
);
/// `--agents`.
pub const AGENTS: Flag = flag(
    PLANNERS,
    i(
        "--agents",
        "agents",
        4.0,
        10_000.0,
        "the optimizers need 4; above 10 000 a population costs minutes and gigabytes",
    ),
);
/// `--handles`.
pub const HANDLES: Flag = flag(
    PLANNERS,
    i(
        "--handles",
        "points",
        1.0,
        64.0,
        "the spline model holds 64 handling points",
    ),
);
/// `--clearance`.
pub const CLEARANCE: Flag = flag(
    PLANNERS,
    r(
        "--clearance",
        "m",
        0.0,
        100.0,
        "robot radius plus margin; more blocks any world",
    ),
);
/// `--budget-ms` of the planners.
pub const BUDGET_MS: Flag = flag(
    PLANNERS,
    r(
        "--budget-ms",
        "ms",
        0.1,
        3_600_000.0,
        "below 0.1 ms not even the first population is evaluated; above 1 h is a unit error",
    ),
);
/// `plan --max-evals`.
pub const MAX_EVALS: Flag = flag(
    &["plan"],
    i(
        "--max-evals",
        "evaluations",
        1.0,
        1e12,
        "the initial population alone costs --agents evaluations",
    )
    .rule(
        "at least --agents; checked between iterations, so a run may end up to one iteration (a few evaluations per agent) later",
    ),
);
/// `plan --max-iters`.
pub const MAX_ITERS: Flag = flag(
    &["plan"],
    i(
        "--max-iters",
        "iterations",
        1.0,
        10_000_000.0,
        "at least one step; 10⁷ is days of work",
    ),
);
/// `plan --evaluate`.
pub const EVALUATE: Flag = flag(
    &["plan"],
    Range::new(
        "--evaluate",
        "m",
        Kind::List,
        -WORLD_LIMIT_M,
        WORLD_LIMIT_M,
        "handling points outside the world have no path",
    )
    .rule("2 × --handles numbers x1..xn,y1..yn, each inside the scenario's `bounds`"),
);
/// `planner-daemon --motion-periods`.
pub const MOTION_PERIODS: Flag = flag(
    &["planner-daemon"],
    r(
        "--motion-periods",
        "periods",
        0.0,
        10.0,
        "growth by the last steps; 0 off",
    ),
);
/// `planner-daemon --horizon-s`.
pub const HORIZON_S: Flag = flag(
    &["planner-daemon"],
    r(
        "--horizon-s",
        "s",
        0.0,
        10.0,
        "time-aware cost horizon; 0 the still-world cost",
    ),
);
/// `planner-daemon --prediction-cap-m`.
pub const PREDICTION_CAP_M: Flag = flag(
    &["planner-daemon"],
    r(
        "--prediction-cap-m",
        "m",
        0.0,
        5.0,
        "largest growth of a predicted region",
    ),
);
/// `planner-daemon --evade-horizon-s`.
pub const EVADE_HORIZON_S: Flag = flag(
    &["planner-daemon"],
    r(
        "--evade-horizon-s",
        "s",
        0.0,
        10.0,
        "a standing robot evades threats this close; 0 never",
    ),
);
/// `planner-daemon --closing-s`.
pub const CLOSING_S: Flag = flag(
    &["planner-daemon"],
    r(
        "--closing-s",
        "s",
        0.0,
        10.0,
        "a moving robot's collision-course horizon, 0 = off",
    ),
);
/// `planner-daemon --standoff-margin-m`.
pub const STANDOFF_MARGIN_M: Flag = flag(
    &["planner-daemon"],
    r(
        "--standoff-margin-m",
        "m",
        0.0,
        5.0,
        "extra distance of a standoff point",
    ),
);
/// `planner-daemon --lookahead-s`.
pub const LOOKAHEAD_S: Flag = flag(
    &["planner-daemon"],
    r(
        "--lookahead-s",
        "s",
        0.0,
        20.0,
        "track of a steady obstacle planned around; 0 off",
    ),
);
/// `planner-daemon --early-evals`.
pub const EARLY_EVALS: Flag = flag(
    &["planner-daemon"],
    i(
        "--early-evals",
        "evaluations",
        0.0,
        1_000_000.0,
        "an early path must come at once; 0 none",
    ),
);
/// `planner-daemon --stale-periods`.
pub const PLANNER_STALE_PERIODS: Flag = flag(
    &["planner-daemon"],
    i(
        "--stale-periods",
        "periods",
        1.0,
        1_000_000.0,
        "obstacle periods without a snapshot before the path is stale",
    ),
);
/// `robot-sim --dt-ms`.
pub const DT_MS: Flag = flag(
    &["robot-sim"],
    r(
        "--dt-ms",
        "ms",
        1.0,
        1000.0,
        "one integration step; coarser than 1 s is no control loop",
    ),
);
/// `robot-sim --robot-radius`.
pub const ROBOT_RADIUS: Flag = flag(
    &["robot-sim"],
    r(
        "--robot-radius",
        "m",
        0.0,
        10.0,
        "the disc judged for collisions",
    ),
);
/// `robot-sim --stale-periods`.
pub const SIM_STALE_PERIODS: Flag = flag(
    &["robot-sim"],
    r(
        "--stale-periods",
        "periods",
        1e-3,
        1e6,
        "the robot stops on a path older than this",
    ),
);
/// `--period-ms` of the simulator and the feed.
pub const PERIOD_MS: Flag = flag(
    &["robot-sim", "obstacle-feed"],
    r(
        "--period-ms",
        "ms",
        1.0,
        3_600_000.0,
        "1 ms to 1 h, as `dynamics.period_s`: faster floods the topic",
    ),
);
/// `robot-sim --slip`.
pub const SLIP: Flag = flag(
    &["robot-sim"],
    r(
        "--slip",
        "1",
        0.0,
        1.0,
        "relative std. dev. of a wheel's rotation",
    ),
);
/// `robot-sim --tick-noise`.
pub const TICK_NOISE: Flag = flag(
    &["robot-sim"],
    r(
        "--tick-noise",
        "ticks",
        0.0,
        1e6,
        "std. dev. per wheel and step",
    ),
);
/// `robot-sim --ticks-per-rev`.
pub const TICKS_PER_REV: Flag = flag(
    &["robot-sim"],
    i(
        "--ticks-per-rev",
        "ticks",
        1.0,
        1_000_000.0,
        "encoder resolution",
    ),
);
/// `obstacle-feed --max-step`.
pub const MAX_STEP: Flag = flag(
    &["obstacle-feed"],
    r(
        "--max-step",
        "m",
        0.0,
        WORLD_LIMIT_M,
        "as `dynamics.max_step`",
    )
    .rule("dynamic scenarios only; min(max_step, 2 radius) / period ≤ 50 m/s"),
);
/// `obstacle-feed --obstacles`.
pub const OBSTACLES: Flag = flag(
    &["obstacle-feed"],
    i("--obstacles", "obstacles", 0.0, 64.0, "a snapshot holds 64")
        .rule("plus the scenario's at most 64"),
);

/// Every ranged flag.
pub const FLAGS: &[Flag] = &[
    START,
    GOAL,
    AGENTS,
    HANDLES,
    CLEARANCE,
    BUDGET_MS,
    MAX_EVALS,
    MAX_ITERS,
    EVALUATE,
    MOTION_PERIODS,
    HORIZON_S,
    PREDICTION_CAP_M,
    EVADE_HORIZON_S,
    CLOSING_S,
    STANDOFF_MARGIN_M,
    LOOKAHEAD_S,
    EARLY_EVALS,
    PLANNER_STALE_PERIODS,
    DT_MS,
    ROBOT_RADIUS,
    SIM_STALE_PERIODS,
    PERIOD_MS,
    SLIP,
    TICK_NOISE,
    TICKS_PER_REV,
    MAX_STEP,
    OBSTACLES,
];

/// The flags of [`DAEMONS`] and `plan` without a numeric range, and what checks them instead.
pub const UNRANGED: &[(&str, &str)] = &[
    (
        "--scenario",
        "a readable scenario file (its keys: the scenario table)",
    ),
    ("--namespace", "a valid service-name component"),
    ("--iox-prefix", "a valid file name"),
    ("--seed", "any 64-bit unsigned integer"),
    ("--algorithm", "one of hybrid, hho, avoa, woa, gwo, sca"),
    ("--variant", "paper or refined"),
    ("--prediction", "bound or velocity"),
    ("--profile", "cautious or lean"),
    ("--lean", "a switch"),
    ("--json", "a switch"),
    ("--help", "a switch"),
    ("--version", "a switch"),
];

/// The binaries the tables cover: the daemons and `plan`.
pub const BINARIES: &[&str] = &["planner-daemon", "robot-sim", "obstacle-feed", "plan"];

const _: () = assert!(DAEMONS.len() + 1 == BINARIES.len());

/// A clap value parser of a real number in `flag`'s range.
pub fn real(flag: &'static Flag) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    move |s: &str| match s.trim().parse::<f64>() {
        Ok(v) => flag.range.check(v).map_err(|_| flag.range.outside(s)),
        Err(_) => Err(format!(
            "'{s}' is not a number in {}",
            flag.range.describe()
        )),
    }
}

/// A clap value parser of an integer in `flag`'s range (`u32`, `u64`, `usize`).
pub fn int<T>(flag: &'static Flag) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync
where
    T: TryFrom<u64>,
{
    move |s: &str| {
        let not = || format!("'{s}' is not an integer in {}", flag.range.describe());
        let v = s.trim().parse::<u64>().map_err(|_| not())?;
        // Exact for every bound of the table (all below 2^53).
        if !flag.range.contains(v as f64) {
            return Err(flag.range.outside(s));
        }
        T::try_from(v).map_err(|_| not())
    }
}

/// A clap value parser of a path whose length (bytes) is in `flag`'s range (a [`Kind::Text`]
/// row): what the file must be is checked where it is opened or created.
pub fn path(flag: &'static Flag) -> impl Fn(&str) -> Result<PathBuf, String> + Clone + Send + Sync {
    move |s: &str| {
        if flag.range.contains(s.len() as f64) {
            Ok(PathBuf::from(s))
        } else {
            Err(flag.range.outside(&format!("'{s}' ({} bytes)", s.len())))
        }
    }
}

/// A clap value parser of a text whose length (characters) is in `flag`'s range.
pub fn text(flag: &'static Flag) -> impl Fn(&str) -> Result<String, String> + Clone + Send + Sync {
    move |s: &str| {
        let n = s.chars().count();
        if flag.range.contains(n as f64) {
            Ok(s.to_owned())
        } else {
            Err(flag.range.outside(&format!("'{s}' ({n} characters)")))
        }
    }
}

/// The value written on a command line for `v`, an out-of-range sample of `flag` (a text of
/// `v` characters for a [`Kind::Text`] row).
pub fn sample_arg(flag: &Flag, v: f64) -> String {
    let n = ipc_ranges::num(v);
    match flag.range.kind {
        Kind::Point => format!("{n},0"),
        Kind::List => vec![n; 6].join(","),
        Kind::Text => "p".repeat(v.max(0.0) as usize),
        _ => n,
    }
}

/// The three tables of `docs/reliability.md` (flags, scenario keys, message fields).
pub fn markdown() -> String {
    let mut out = String::new();
    out.push_str(
        "**Flags** (`node_runtime::ranges::FLAGS`): out of range, the binary prints one line \
         naming the flag, the value and the range and exits 2.\n\n\
         | flag | binaries | unit | range | why | what happens |\n|---|---|---|---|---|---|\n",
    );
    out.push_str(&flag_rows(FLAGS));
    out.push_str("\nFlags without a numeric range: ");
    out.push_str(&listed(UNRANGED));
    out.push_str(".\n\n");
    out.push_str(
        "**Tool flags** (`node_runtime::ranges::tools::FLAGS`: launch, soak, hop, record, \
         replay, montecarlo, worlds): out of range, the tool prints one line naming the flag, \
         the value and the range and exits 2. A path is ranged by its length; what the file \
         must be is its rule.\n\n\
         | flag | binaries | unit | range | why | what happens |\n|---|---|---|---|---|---|\n",
    );
    out.push_str(&flag_rows(tools::FLAGS));
    out.push_str("\nTool flags without a numeric range (beside the ones above): ");
    out.push_str(&listed(tools::UNRANGED));
    out.push_str(".\n\n");
    out.push_str(
        "**Scenario keys** (`ipc_types::ranges::SCENARIO`): out of range, loading fails with \
         one line naming the file, line, key, value and range; every binary that reads the file \
         exits 2.\n\n| key | unit | range | why | what happens |\n|---|---|---|---|---|\n",
    );
    out.push_str(&ipc_ranges::markdown_rows(ipc_ranges::SCENARIO, "exit 2"));
    out.push_str(
        "\n**Message fields** (`ipc_types::ranges::MESSAGES`, checked by every receiver's \
         `validate`): out of range, the message is rejected, the first rejection of its kind \
         and topic is logged at WARN (the rest at DEBUG) and the last good message is kept.\n\n\
         | field | unit | range | why | what happens |\n|---|---|---|---|---|\n",
    );
    out.push_str(&ipc_ranges::markdown_rows(
        ipc_ranges::MESSAGES,
        "rejected, last good kept",
    ));
    out.push_str("\nMessage fields without a range (`ipc_types::ranges::UNRANGED_FIELDS`): ");
    out.push_str(&listed(ipc_ranges::UNRANGED_FIELDS));
    out.push_str(".\n");
    out
}

/// Markdown rows `| flag | binaries | unit | range | why | exit 2 |` of `flags`.
fn flag_rows(flags: &[Flag]) -> String {
    let mut out = String::new();
    for f in flags {
        let r = &f.range;
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | exit 2 |",
            r.input,
            f.bins.join(", "),
            r.unit,
            r.describe().replace('|', "\\|"),
            r.why
        );
    }
    out
}

/// `` `name` (what), `name` (what) `` of an unranged list.
fn listed(items: &[(&str, &str)]) -> String {
    let items: Vec<String> = items
        .iter()
        .map(|(f, what)| format!("`{f}` ({what})"))
        .collect();
    items.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const BEGIN: &str = "<!-- ranges:begin (generated: REPLAN_WRITE_RANGES=1 cargo test --release -p node-runtime the_doc_table) -->\n";
    const END: &str = "<!-- ranges:end -->";

    #[test]
    fn the_doc_table_is_the_registry() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/reliability.md");
        let doc = std::fs::read_to_string(path).expect("docs/reliability.md");
        let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
            panic!("docs/reliability.md has no `{BEGIN}` … `{END}` section");
        };
        let have = &doc[b + BEGIN.len()..e];
        let want = markdown();
        if std::env::var_os("REPLAN_WRITE_RANGES").is_some() {
            let new = format!("{}{want}{}", &doc[..b + BEGIN.len()], &doc[e..]);
            std::fs::write(path, new).expect("write docs/reliability.md");
            return;
        }
        assert!(
            have == want,
            "docs/reliability.md's range tables differ from the registry; regenerate with \
             REPLAN_WRITE_RANGES=1 cargo test --release -p node-runtime the_doc_table"
        );
    }

    #[test]
    fn flags_are_unique_per_binary_and_parsers_keep_the_bounds() {
        let mut seen = std::collections::BTreeSet::new();
        for f in FLAGS {
            for b in f.bins {
                assert!(BINARIES.contains(b), "{b}");
                assert!(seen.insert((*b, f.range.input)), "{b} {}", f.range.input);
            }
            assert!(!UNRANGED.iter().any(|(u, _)| *u == f.range.input));
        }
        assert_eq!(real(&BUDGET_MS)("0.1"), Ok(0.1));
        let e = real(&BUDGET_MS)("0.0001").unwrap_err();
        assert!(
            e.contains("0.0001") && e.contains("[0.1, 3600000] ms"),
            "{e}"
        );
        assert_eq!(int::<usize>(&AGENTS)("10000"), Ok(10_000));
        let e = int::<usize>(&AGENTS)("100000000").unwrap_err();
        assert!(e.contains("100000000") && e.contains("[4, 10000]"), "{e}");
        assert!(int::<u32>(&AGENTS)("-1").is_err());
        assert!(real(&SLIP)("nan").is_err());
    }

    #[test]
    fn every_scalar_flag_rejects_its_out_of_range_samples() {
        for f in FLAGS.iter().chain(tools::FLAGS) {
            let samples = f.range.out_of_range_samples();
            match f.range.kind {
                Kind::Real => {
                    for v in samples {
                        let arg = sample_arg(f, v);
                        let e = real(f)(&arg).unwrap_err();
                        assert!(e.contains(&arg), "{e}");
                    }
                    let lo = if f.range.lo_open {
                        f.range.hi
                    } else {
                        f.range.lo
                    };
                    assert!(real(f)(&ipc_ranges::num(lo)).is_ok());
                }
                Kind::Integer => {
                    for v in samples {
                        assert!(int::<u64>(f)(&sample_arg(f, v)).is_err());
                    }
                    assert!(int::<u64>(f)(&ipc_ranges::num(f.range.hi)).is_ok());
                }
                Kind::Text => {
                    for v in samples {
                        let arg = sample_arg(f, v);
                        assert!(path(f)(&arg).is_err() && text(f)(&arg).is_err());
                    }
                    assert!(path(f)("p").is_ok() && text(f)("p").is_ok());
                }
                _ => assert!(!samples.is_empty()),
            }
        }
    }

    #[test]
    fn tool_flags_are_unique_per_tool_and_named_once() {
        let mut seen = std::collections::BTreeSet::new();
        for f in tools::FLAGS {
            for b in f.bins {
                assert!(tools::BINARIES.contains(b), "{b}");
                assert!(seen.insert((*b, f.range.input)), "{b} {}", f.range.input);
            }
            assert!(!tools::UNRANGED.iter().any(|(u, _)| *u == f.range.input));
            assert!(f.range.lo < f.range.hi && !f.range.why.is_empty(), "{f:?}");
        }
        // The tools' copies of a daemon's range are that range.
        assert_eq!(
            tools::BUDGET_MS.range.interval(),
            BUDGET_MS.range.interval()
        );
        assert_eq!(tools::HORIZON_S.range, HORIZON_S.range);
        let e = path(&tools::OUT)("").unwrap_err();
        assert!(e.contains("''") && e.contains("[1, 4096] bytes"), "{e}");
        let e = real(&tools::TIMEOUT_S)("0").unwrap_err();
        assert!(e.contains('0') && e.contains("(0, 86400] s"), "{e}");
        let e = int::<u16>(&tools::PORT)("65536").unwrap_err();
        assert!(e.contains("65536") && e.contains("[1, 65535]"), "{e}");
        assert_eq!(int::<u16>(&tools::PORT)("65535"), Ok(65_535));
    }
}
