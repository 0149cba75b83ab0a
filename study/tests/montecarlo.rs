//! A small Monte Carlo run of both modes: every output file present and consistent, results
//! independent of `--jobs`, no collision-free static path shorter than the exact one, and
//! bad flags rejected with one line and exit code 2.

#![allow(clippy::unwrap_used)] // test helpers, like the tests, may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

use ipc_types::scenario::Scenario;
use planner::optim::Budget;
use serde_json::Value;
use study::montecarlo::{
    CSV_COLUMNS, DynamicParams, Mode, ModeRun, StudyConfig, run_study, to_csv, write_outputs,
};

fn scenario(file: &str) -> (String, Scenario) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(file);
    let scn = Scenario::load(&path).unwrap();
    (path.display().to_string(), scn)
}

const ALGS: [&str; 3] = ["hybrid", "hho", "refined"];
const TRIALS: usize = 3;

fn tiny(jobs: usize) -> StudyConfig {
    let (sf, ss) = scenario("paper-static.toml");
    let (df, ds) = scenario("paper-dynamic.toml");
    StudyConfig {
        runs: vec![
            ModeRun {
                mode: Mode::Static,
                scenario_file: sf,
                scenario: ss,
                budget: Budget::Evaluations(2_000),
            },
            ModeRun {
                mode: Mode::Dynamic,
                scenario_file: df,
                scenario: ds,
                budget: Budget::Evaluations(300),
            },
        ],
        trials: TRIALS,
        first_trial: 0,
        contenders: ALGS.iter().map(|a| a.parse().unwrap()).collect(),
        agents: 30,
        static_clearance: 0.0,
        dynamic: DynamicParams {
            time_limit_s: 60.0,
            ..DynamicParams::default()
        },
        jobs,
        figure_trial: 1,
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("montecarlo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The csv without the `elapsed_ms` column (the only one measured on the wall clock).
fn without_elapsed(csv: &str) -> Vec<String> {
    let col = CSV_COLUMNS.iter().position(|c| *c == "elapsed_ms").unwrap();
    csv.lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(col);
            f.join(",")
        })
        .collect()
}

#[test]
fn small_run_writes_consistent_files_and_does_not_depend_on_jobs() {
    let dir = temp_dir("small");
    let study = run_study(&tiny(2), &mut |_, _| {}).unwrap();
    write_outputs(&study, &dir, Some(1.0)).unwrap();

    // trials.csv: one row per mode x trial x algorithm, every field present.
    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], CSV_COLUMNS.join(","));
    assert_eq!(lines.len() - 1, 2 * TRIALS * ALGS.len());
    let col = |name: &str| CSV_COLUMNS.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == CSV_COLUMNS.len()));
    // A dynamic row's parts add up: the distances by path status make at most the length
    // driven, and the goal was blocked (within the robot's radius of an obstacle) no longer
    // than it was covered (within the larger clearance), and neither longer than the trial.
    // Static rows leave these fields empty.
    let num = |r: &Vec<&str>, name: &str| r[col(name)].parse::<f64>().ok();
    for r in &rows {
        let parts = ["driven_ok", "driven_standoff", "driven_evade"].map(|c| num(r, c));
        let cover = [num(r, "goal_blocked_s"), num(r, "goal_covered_s")];
        if r[col("mode")] == "static" {
            assert!(parts.iter().chain(&cover).all(Option::is_none), "{r:?}");
            continue;
        }
        let [ok, standoff, evade] = parts.map(|v| v.expect("dynamic rows have the split"));
        let [blocked, covered] = cover.map(|v| v.expect("dynamic rows have the cover"));
        let (length, duration) = (num(r, "length").unwrap(), num(r, "duration").unwrap());
        assert!(ok >= 0.0 && standoff >= 0.0 && evade >= 0.0, "{r:?}");
        assert!(ok + standoff + evade <= length + 1e-9, "{r:?}");
        assert!(
            0.0 <= blocked && blocked <= covered && covered <= duration + 1e-9,
            "{r:?}"
        );
    }

    // summary.json: the shape; the hybrid's mean is the mean of its rows.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for mode in ["static", "dynamic"] {
        let m = &summary[mode];
        for alg in ALGS {
            let a = &m["algorithms"][alg];
            for metric in ["length", "duration"] {
                for key in ["mean", "std", "median", "min", "max"] {
                    assert!(a[metric][key].is_number(), "{mode} {alg} {metric} {key}");
                }
            }
            assert!(a["feasible_fraction"].as_f64().unwrap() <= 1.0);
            assert!(a["mean_gap"].is_number(), "{mode} {alg} mean_gap");
        }
        let w = &m["wilcoxon_vs_hybrid"];
        assert!(w.get("hybrid").is_none());
        for alg in ["hho", "refined"] {
            for metric in ["length", "duration"] {
                let p = w[alg][metric].as_f64().unwrap();
                assert!((0.0..=1.0).contains(&p), "{mode} {alg} {metric} p = {p}");
            }
        }
        // Every statistic of every algorithm, recomputed here from trials.csv.
        for alg in ALGS {
            let mine: Vec<&Vec<&str>> = rows
                .iter()
                .filter(|r| r[col("mode")] == mode && r[col("algorithm")] == alg)
                .collect();
            assert_eq!(mine.len(), TRIALS, "{mode} {alg}");
            let values = |name: &str| -> Vec<f64> {
                mine.iter()
                    .filter_map(|r| r[col(name)].parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .collect()
            };
            let a = &m["algorithms"][alg];
            let close = |what: &str, mine: f64, json: &Value| {
                let json = json.as_f64().unwrap_or(f64::NAN);
                let same = (mine.is_nan() && json.is_nan())
                    || (mine - json).abs() <= 1e-9 * mine.abs().max(1.0);
                assert!(same, "{mode} {alg} {what}: csv {mine} vs summary {json}");
            };
            for metric in ["length", "duration"] {
                let mut v = values(metric);
                v.sort_by(f64::total_cmp);
                let n = v.len() as f64;
                let mean = v.iter().sum::<f64>() / n;
                let std =
                    (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0)).sqrt();
                let median = if v.len() % 2 == 1 {
                    v[v.len() / 2]
                } else {
                    0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
                };
                close(&format!("{metric} mean"), mean, &a[metric]["mean"]);
                close(&format!("{metric} std"), std, &a[metric]["std"]);
                close(&format!("{metric} median"), median, &a[metric]["median"]);
                close(&format!("{metric} min"), v[0], &a[metric]["min"]);
                close(&format!("{metric} max"), v[v.len() - 1], &a[metric]["max"]);
            }
            let feasible = mine.iter().filter(|r| r[col("feasible")] == "true").count();
            close(
                "feasible_fraction",
                feasible as f64 / TRIALS as f64,
                &a["feasible_fraction"],
            );
            let gaps = values("gap");
            let mean_gap = if gaps.is_empty() {
                f64::NAN
            } else {
                gaps.iter().sum::<f64>() / gaps.len() as f64
            };
            close("mean_gap", mean_gap, &a["mean_gap"]);
        }
    }

    // Static: a collision-free polyline is a path for the point robot, so never shorter than
    // the exact shortest path; a feasible one (V = 0 at the samples) may cut a disc between
    // samples, by far less than 0.1 %.
    for r in rows.iter().filter(|r| r[col("mode")] == "static") {
        let (len, exact): (f64, f64) = (
            r[col("length")].parse().unwrap(),
            r[col("exact_length")].parse().unwrap(),
        );
        if r[col("collision_free")] == "true" {
            assert!(len >= exact - 1e-9, "{len} < exact {exact}");
        }
        if r[col("feasible")] == "true" {
            assert!(len >= exact * (1.0 - 1e-3), "{len} << exact {exact}");
        }
        assert_eq!(r[col("reached")], "");
    }
    // Dynamic: the robot never beats its top speed.
    for r in rows.iter().filter(|r| r[col("mode")] == "dynamic") {
        let (len, dur): (f64, f64) = (
            r[col("length")].parse().unwrap(),
            r[col("duration")].parse().unwrap(),
        );
        assert!(dur >= len / 0.5 - 1e-9, "{dur} s for {len} m");
        assert!(["true", "false"].contains(&r[col("reached")]));
    }

    // Figures: every one a non-empty SVG, every one linked from the report.
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let figures: Vec<_> = std::fs::read_dir(dir.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(figures.len(), 18, "{figures:?}");
    for f in &figures {
        let svg = std::fs::read_to_string(f).unwrap();
        assert!(svg.contains("<svg") && svg.len() > 1000, "{f:?}");
        let name = f.file_name().unwrap().to_str().unwrap();
        assert!(
            report.contains(&format!("(figures/{name})")),
            "{name} not linked"
        );
    }
    for alg in ALGS {
        assert!(
            report.contains(&format!("| {alg} |")),
            "{alg} missing from report"
        );
    }
    assert!(report.contains("Table 3") && report.contains("Table 4"));
    let conv = std::fs::read_to_string(dir.join("convergence.csv")).unwrap();
    assert!(conv.lines().count() > 2 * ALGS.len());
    assert!(dir.join("run.json").exists());

    // The same study on one thread and on three: identical but for the wall-clock column.
    let one = run_study(&tiny(1), &mut |_, _| {}).unwrap();
    let three = run_study(&tiny(3), &mut |_, _| {}).unwrap();
    let flat = |s: &study::montecarlo::Study| {
        let recs: Vec<_> = s.modes.iter().flat_map(|m| m.records.clone()).collect();
        without_elapsed(&to_csv(&recs))
    };
    assert_eq!(flat(&one), without_elapsed(&csv));
    assert_eq!(flat(&three), without_elapsed(&csv));
    // Trajectories and convergence curves (in evaluations) are reproducible too.
    assert_eq!(one.modes[1].figures, three.modes[1].figures);
    let _ = std::fs::remove_dir_all(&dir);
}

fn run_bin(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_montecarlo"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_flags_print_one_line_and_exit_2() {
    let dir = temp_dir("bad");
    let out = dir.to_str().unwrap();
    let cases: [&[&str]; 7] = [
        &["--trials", "0"],
        &["--algorithms", "hybrid,pso"],
        &["--agents", "0"],
        &["--max-evals", "0"],
        &["--budget-ms", "-5"],
        &["--scenario", "/nonexistent/scenario.toml"],
        &["--algorithms", "hho,hho"],
    ];
    for args in cases {
        let mut all = args.to_vec();
        all.extend(["--out", out]);
        let (code, stderr) = run_bin(&all);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
    }
    assert!(!dir.exists(), "nothing is written on bad flags");
}
