//! Bad scenario files and out-of-range flags, given to the real binaries: each exits 2 (bad
//! input, the daemons' start-up input included) and prints ONE line on stderr naming the
//! file, key and value, or the flag and why. Nothing panics. Every row of the range tables
//! (`node_runtime::ranges::FLAGS`, `ipc_types::ranges::SCENARIO`, docs/reliability.md) is run
//! against the binaries that take it, and every flag of their `--help` has a row.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use ipc_types::ranges::{self as key_ranges, SAMPLE_SCENARIO, SCENARIO};
use node_runtime::ranges::{self, FLAGS, Flag, UNRANGED, sample_arg, tools as tool_ranges};
use tools::proc::{bin, unique_name};

use crate::support::{TempDir, exclusive, scenario};

/// A valid static scenario the bad files are made from: the shared sample without its
/// `[dynamics]` table.
fn base() -> String {
    let (head, _) = SAMPLE_SCENARIO
        .split_once("[dynamics]")
        .expect("the sample is dynamic");
    format!("{}\n", head.trim_end())
}

/// One bad file: its name, text, and the key and value its error must name.
struct BadFile {
    name: &'static str,
    text: String,
    key: &'static str,
    value: &'static str,
}

fn replaced(from: &str, to: &str) -> String {
    let base = base();
    assert!(base.contains(from), "{from}");
    base.replacen(from, to, 1)
}

fn bad_files() -> Vec<BadFile> {
    let many: String = (0..64)
        .map(|i| {
            format!(
                "[[obstacles]]\nx = {:?}\ny = -9.0\nr = 0.1\n",
                -9.5 + 0.29 * f64::from(i)
            )
        })
        .collect();
    let case = |name, text, key, value| BadFile {
        name,
        text,
        key,
        value,
    };
    vec![
        case(
            "missing_key",
            replaced("goal_jitter = 1.0\n", ""),
            "goal_jitter",
            "(missing)",
        ),
        case(
            "unknown_key",
            replaced(
                "goal_jitter = 1.0\n",
                "goal_jitter = 1.0\ncolour = \"red\"\n",
            ),
            "colour",
            "\"red\"",
        ),
        case(
            "wrong_type",
            replaced("start_heading = 0.0", "start_heading = \"east\""),
            "start_heading",
            "\"east\"",
        ),
        case(
            "nan",
            replaced("x = 2.5", "x = nan"),
            "obstacles[0].x",
            "NaN",
        ),
        case(
            "infinite",
            replaced("goal_jitter = 1.0", "goal_jitter = inf"),
            "goal_jitter",
            "inf",
        ),
        case(
            "zero_radius",
            replaced("\nr = 1.0", "\nr = 0.0"),
            "obstacles[0].r",
            "0",
        ),
        case(
            "negative_radius",
            replaced("\nr = 1.0", "\nr = -1.0"),
            "obstacles[0].r",
            "-1",
        ),
        case(
            "inverted_bounds",
            replaced("bounds = [-10.0, 10.0]", "bounds = [10.0, -10.0]"),
            "bounds",
            "[10, -10]",
        ),
        case(
            "start_inside_obstacle",
            replaced("start = [0.0, 2.0]", "start = [2.5, 0.2]"),
            "start",
            "[2.5, 0.2]",
        ),
        case(
            "goal_outside_bounds",
            replaced("goal = [6.0, 6.0]", "goal = [16.0, 6.0]"),
            "goal",
            "[16, 6]",
        ),
        case(
            "too_many_obstacles",
            format!("{}{many}", base()),
            "obstacles",
            "65 entries",
        ),
        case(
            "tiny_period",
            format!(
                "{}[dynamics]\nperiod_s = 1e-9\nradius = 2.0\nmax_step = 0.1\n",
                base()
            ),
            "dynamics.period_s",
            "1e-9",
        ),
        case(
            "zero_period",
            format!(
                "{}[dynamics]\nperiod_s = 0.0\nradius = 2.0\nmax_step = 0.1\n",
                base()
            ),
            "dynamics.period_s",
            "0",
        ),
    ]
}

/// How a binary exited and what it printed on stderr.
struct Ran {
    code: Option<i32>,
    stderr: String,
}

/// Runs `name args`, killing it after 20 s (a bad input must fail fast, not hang).
fn run(name: &str, args: &[&str]) -> Ran {
    let mut child = Command::new(bin(name))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("spawn {name}: {e}"));
    let deadline = Instant::now() + Duration::from_secs(20);
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{name} {args:?} still running after 20 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut stderr = String::new();
    if let Some(mut err) = child.stderr.take() {
        let _ = err.read_to_string(&mut stderr);
    }
    Ran {
        code: status.code(),
        stderr,
    }
}

/// Checks the one-line, no-panic contract; returns the line.
fn one_line(what: &str, ran: &Ran, code: i32) -> String {
    assert!(!ran.stderr.contains("panicked"), "{what}: {}", ran.stderr);
    assert_eq!(
        ran.code,
        Some(code),
        "{what}: exit code; stderr: {}",
        ran.stderr
    );
    let lines: Vec<&str> = ran.stderr.trim().lines().collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {:?}", ran.stderr);
    lines[0].to_owned()
}

#[test]
fn bad_scenario_files_are_rejected_naming_file_key_and_value() {
    let dir = TempDir::new("e2e_badfiles");
    let out = dir.0.join("montecarlo-out");
    let out = out.to_str().expect("utf-8 path");
    let ns = unique_name("e2e_badfiles");
    let _machine = exclusive();
    let mut checked = 0;
    for f in bad_files() {
        let path = dir.write(&format!("{}.toml", f.name), &f.text);
        let file = path.to_str().expect("utf-8 path");
        // One exit-code convention for every binary: 2 = bad input, a bad file included.
        let runs: [(&str, Vec<&str>); 6] = [
            ("planner-daemon", vec!["--namespace", &ns]),
            ("robot-sim", vec!["--namespace", &ns]),
            ("obstacle-feed", vec!["--namespace", &ns]),
            ("plan", vec![]),
            ("launch", vec!["--namespace", &ns, "--timeout-s", "5"]),
            ("montecarlo", vec!["--out", out, "--trials", "1"]),
        ];
        for (name, extra) in runs {
            let mut args = vec!["--scenario", file];
            args.extend(extra);
            let what = format!("{name} on {}", f.name);
            let line = one_line(&what, &run(name, &args), 2);
            for needle in [file, &format!("`{}`", f.key), f.value] {
                assert!(line.contains(needle), "{what}: {needle:?} not in {line:?}");
            }
            checked += 1;
        }
    }
    assert!(
        !Path::new(out).exists(),
        "montecarlo wrote output for a bad scenario"
    );
    println!("FIGURE bad scenario files: {checked} runs (13 files x 6 binaries), each one line");
}

#[test]
fn out_of_range_flags_exit_2_with_one_line_naming_the_flag() {
    let file = scenario("paper-static.toml");
    let file = file.to_str().expect("utf-8 path");
    let dir = TempDir::new("e2e_badflags");
    let out = dir.0.join("out");
    let out = out.to_str().expect("utf-8 path");
    let cases: &[(&str, &[&str])] = &[
        ("planner-daemon", &["--agents", "0"]),
        ("planner-daemon", &["--budget-ms", "0"]),
        ("planner-daemon", &["--budget-ms", "-5"]),
        ("planner-daemon", &["--algorithm", "pso"]),
        ("planner-daemon", &["--handles", "0"]),
        ("planner-daemon", &["--stale-periods", "0"]),
        ("planner-daemon", &["--start", "2.5,0.2"]),
        ("robot-sim", &["--dt-ms", "0"]),
        ("robot-sim", &["--robot-radius", "-1"]),
        ("robot-sim", &["--stale-periods", "0"]),
        ("robot-sim", &["--goal", "1,2,3"]),
        ("robot-sim", &["--start", "2.5,0.2"]),
        ("obstacle-feed", &["--period-ms", "0"]),
        ("obstacle-feed", &["--max-step", "-1"]),
        ("obstacle-feed", &["--obstacles", "100"]),
        ("obstacle-feed", &["--start", "2.5,0.2"]),
        ("plan", &["--agents", "0"]),
        ("plan", &["--budget-ms", "0"]),
        ("plan", &["--budget-ms", "-5"]),
        ("plan", &["--max-evals", "0"]),
        ("plan", &["--algorithm", "pso"]),
        ("plan", &["--clearance", "-1"]),
        ("launch", &["--budget-ms", "0"]),
        ("launch", &["--budget-ms", "-5"]),
        ("launch", &["--timeout-s", "0"]),
        ("montecarlo", &["--robot-radius", "-1"]),
        ("montecarlo", &["--dt", "0"]),
    ];
    let _machine = exclusive();
    for (name, flag) in cases {
        let mut args = vec!["--scenario", file];
        args.extend_from_slice(flag);
        if *name == "montecarlo" {
            args.extend(["--out", out]);
        }
        let what = format!("{name} {flag:?}");
        let line = one_line(&what, &run(name, &args), 2);
        assert!(
            line.contains(flag[0]),
            "{what}: the flag is not named: {line:?}"
        );
        assert!(line.starts_with(&format!("{name}: ")), "{what}: {line:?}");
        assert!(
            line.len() > name.len() + flag[0].len() + 12,
            "{what}: no reason: {line:?}"
        );
    }
    println!(
        "FIGURE bad flags: {} cases, each exit 2 and one line",
        cases.len()
    );
}

/// A representative few of the user tools' rows (`node_runtime::ranges::tools::FLAGS`, each
/// parser unit-tested over every row), given to the real tools: exit 2, one line naming the
/// flag, the value and the documented range.
#[test]
fn bad_input_tool_flags_exit_2_naming_flag_value_and_range() {
    let dir = TempDir::new("e2e_toolflags");
    let out = dir.0.join("out");
    let out = out.to_str().expect("utf-8 path");
    let cases: &[(&str, &Flag, &str, &[&str])] = &[
        ("launch", &tool_ranges::TIMEOUT_S, "1e9", &[]),
        ("launch", &tool_ranges::PORT, "0", &["--split"]),
        ("soak", &tool_ranges::SOAK_DURATION_S, "0", &[]),
        ("soak", &tool_ranges::MIN_PLANNED_PCT, "150", &[]),
        ("hop", &tool_ranges::RATE_HZ, "1e6", &[]),
        ("hop", &tool_ranges::PIN, "0,5000", &[]),
        (
            "record",
            &tool_ranges::RECORD_OUT,
            "",
            &["--namespace", "x"],
        ),
        ("replay", &tool_ranges::SPEED, "1000", &["x.mcap"]),
        ("montecarlo", &tool_ranges::TRIALS, "0", &["--out", out]),
        (
            "montecarlo",
            &tool_ranges::STUDY_BUDGET_MS,
            "0.0001",
            &["--out", out],
        ),
        ("worlds", &tool_ranges::DISCS, "20-8", &[]),
        ("worlds", &tool_ranges::AGENTS, "100000000", &[]),
    ];
    for (name, flag, value, extra) in cases {
        let mut args = extra.to_vec();
        args.extend([flag.range.input, value]);
        let what = format!("{name} {} {value:?}", flag.range.input);
        let line = one_line(&what, &run(name, &args), 2);
        assert!(
            line.starts_with(&format!("{name}: error: ")),
            "{what}: {line}"
        );
        for needle in [
            flag.range.input,
            &format!("'{value}'"),
            &flag.range.interval(),
        ] {
            assert!(line.contains(needle), "{what}: {needle:?} not in {line:?}");
        }
    }
    assert!(!Path::new(out).exists(), "montecarlo wrote output");
    println!(
        "FIGURE tool flag rows: {} cases of {} rows, each exit 2 and one line",
        cases.len(),
        tool_ranges::FLAGS.len()
    );
}

/// The binary's arguments for a flag sample: the scenario (the dynamic one where the flag
/// needs motion), a private namespace for the daemons, and the flag.
fn flag_args<'a>(name: &str, flag: &'a str, value: &'a str, ns: &'a str) -> Vec<String> {
    let file = if flag == "--max-step" {
        "paper-dynamic.toml"
    } else {
        "paper-static.toml"
    };
    let mut args = vec![
        "--scenario".to_owned(),
        scenario(file).to_str().expect("utf-8 path").to_owned(),
    ];
    if name != "plan" {
        args.extend(["--namespace".to_owned(), ns.to_owned()]);
    }
    args.extend([flag.to_owned(), value.to_owned()]);
    args
}

#[test]
fn bad_input_every_flag_range_row_exits_2_naming_flag_and_value() {
    let ns = unique_name("e2e_flagrows");
    let _machine = exclusive();
    let mut runs = 0;
    for f in FLAGS {
        let samples = f.range.out_of_range_samples();
        assert!(
            !samples.is_empty(),
            "{}: no out-of-range sample",
            f.range.input
        );
        for v in samples {
            let value = sample_arg(f, v);
            let number = key_ranges::num(v);
            for name in f.bins {
                let args = flag_args(name, f.range.input, &value, &ns);
                let args: Vec<&str> = args.iter().map(String::as_str).collect();
                let what = format!("{name} {} {value}", f.range.input);
                let line = one_line(&what, &run(name, &args), 2);
                assert!(
                    line.starts_with(&format!("{name}: error: ")),
                    "{what}: {line}"
                );
                assert!(
                    line.contains(f.range.input),
                    "{what}: flag not named: {line}"
                );
                assert!(line.contains(&number), "{what}: value not named: {line}");
                runs += 1;
            }
        }
    }
    println!(
        "FIGURE flag range rows: {} rows, {runs} runs, each exit 2 and one line",
        FLAGS.len()
    );
}

#[test]
fn bad_input_every_flag_in_help_has_a_documented_range() {
    for name in ranges::BINARIES.iter().chain(tool_ranges::BINARIES) {
        let out = Command::new(bin(name))
            .arg("--help")
            .output()
            .expect("run --help");
        assert!(out.status.success(), "{name} --help");
        let help = String::from_utf8_lossy(&out.stdout);
        let flags: Vec<&str> = help
            .lines()
            .map(str::trim_start)
            .filter_map(|l| l.strip_prefix("-h, ").or(Some(l)))
            .filter_map(|l| l.strip_prefix("-V, ").or(Some(l)))
            .filter(|l| l.starts_with("--"))
            .filter_map(|l| l.split([' ', '=', '<']).next())
            .collect();
        assert!(flags.len() >= 5, "{name}: {help}");
        for flag in flags {
            let ranged = FLAGS
                .iter()
                .chain(tool_ranges::FLAGS)
                .any(|f| f.range.input == flag && f.bins.contains(name));
            let unranged = UNRANGED
                .iter()
                .chain(tool_ranges::UNRANGED)
                .any(|(u, _)| *u == flag);
            assert!(
                ranged || unranged,
                "{name} {flag}: no row in node_runtime::ranges (FLAGS, tools::FLAGS or an UNRANGED)"
            );
        }
    }
}

#[test]
fn bad_input_every_scenario_range_row_exits_2_in_every_daemon_and_plan() {
    let dir = TempDir::new("e2e_keyrows");
    let ns = unique_name("e2e_keyrows");
    let _machine = exclusive();
    let mut runs = 0;
    for row in SCENARIO {
        let samples = row.out_of_range_samples();
        assert!(!samples.is_empty(), "{}", row.input);
        for (k, v) in samples.into_iter().enumerate() {
            let name = format!("{}_{k}.toml", row.input.replace(['[', ']', '.'], "_"));
            let path = dir.write(&name, &key_ranges::scenario_with(row.input, v));
            let file = path.to_str().expect("utf-8 path");
            let key = format!("`{}`", row.input.replace("[i]", "[0]"));
            for bin_name in ranges::BINARIES {
                let mut args = vec!["--scenario", file];
                if *bin_name != "plan" {
                    args.extend(["--namespace", &ns]);
                }
                let what = format!("{bin_name} with {} = {v}", row.input);
                let line = one_line(&what, &run(bin_name, &args), 2);
                assert!(line.contains(file) && line.contains(&key), "{what}: {line}");
                runs += 1;
            }
        }
    }
    println!(
        "FIGURE scenario range rows: {} keys, {runs} runs, each exit 2",
        SCENARIO.len()
    );
}

/// The five holes of issue 15 that `plan` had, by name.
#[test]
fn bad_input_plan_rejects_the_absurd_values_of_issue_15() {
    let file = scenario("paper-static.toml");
    let file = file.to_str().expect("utf-8 path");
    let cases: &[(&[&str], &str)] = &[
        (
            &["--evaluate", "1e308,1e308,1e308,1e308,1e308,1e308"],
            "bounds",
        ),
        (&["--agents", "100000000", "--max-iters", "1"], "[4, 10000]"),
        (&["--max-evals", "1"], "below one population"),
        (&["--budget-ms", "0.0001"], "[0.1, 3600000] ms"),
    ];
    for (flags, needle) in cases {
        let mut args = vec!["--scenario", file];
        args.extend_from_slice(flags);
        let what = format!("plan {flags:?}");
        let line = one_line(&what, &run("plan", &args), 2);
        assert!(
            line.contains(flags[0]) && line.contains(needle),
            "{what}: {line}"
        );
    }
    // The smallest budget plans (exit 0) but says it was too small.
    let ran = run(
        "plan",
        &["--scenario", file, "--budget-ms", "0.1", "--json"],
    );
    assert_eq!(ran.code, Some(0), "{}", ran.stderr);
    if !ran.stderr.is_empty() {
        assert!(ran.stderr.contains("too small to plan"), "{}", ran.stderr);
    }
}
