//! A short soak (about 30 s) of the real daemons through the `soak` binary, with limits loose
//! enough for a shared 2-core machine; the 10-minute figures are in the README.

use std::time::Duration;

use tools::proc::{Proc, bin, unique_name};

use crate::support::{exclusive, scenario};

/// Planner budget (the default).
const BUDGET_MS: f64 = 50.0;
/// Slack on the latency p99 over the budget (shared machine; the README target is 2 ms).
const LATENCY_SLACK_MS: f64 = 25.0;
/// RSS growth any daemon may show after the warm-up (kB).
const RSS_GROWTH_KB: i64 = 8 * 1024;

#[test]
fn short_soak_holds_its_thresholds() {
    // A system test like every other: one system on the machine at a time.
    let _machine = exclusive();
    let out = std::env::temp_dir().join(unique_name("e2e_soak"));
    // Build the daemons here if missing, so the soak itself never runs cargo (it would
    // when CARGO is set) and its 30 s are spent soaking.
    let _ = bin("planner-daemon");
    let mut cmd = std::process::Command::new(bin("soak"));
    cmd.env_remove("CARGO")
        .arg("--scenario")
        .arg(scenario("paper-dynamic.toml"))
        .args(["--duration-s", "30", "--live-s", "0"])
        .args(["--budget-ms", &BUDGET_MS.to_string()])
        .args(["--max-p99-ms", &(BUDGET_MS + LATENCY_SLACK_MS).to_string()])
        .args(["--min-planned-pct", "90"])
        .args(["--max-rss-growth-kb", &RSS_GROWTH_KB.to_string()])
        .args(["--max-shm-growth", "0"])
        .args(["--max-contacts", "0"])
        .arg("--out")
        .arg(&out);
    let mut p = Proc::spawn("soak", cmd, false).expect("spawn soak");
    let status = p
        .wait_timeout(Duration::from_secs(120))
        .expect("soak finished within 120 s");
    let printed = p.output().join("\n");
    let json = std::fs::read_to_string(out.join("soak.json"))
        .unwrap_or_else(|e| panic!("no soak.json ({e}); soak printed:\n{printed}"));
    let r: serde_json::Value = serde_json::from_str(&json).expect("soak.json parses");
    for key in [
        "run",
        "latency_ms",
        "planning_ms",
        "overrun_ms",
        "hop_us",
        "counts",
        "daemons",
        "observer",
        "shm",
        "latency_series",
        "failures",
    ] {
        assert!(r.get(key).is_some(), "soak.json lacks {key}");
    }
    for key in ["p50", "p90", "p99", "p999", "max", "percentiles"] {
        assert!(r["latency_ms"].get(key).is_some(), "latency_ms lacks {key}");
    }
    assert!(out.join("latency.svg").exists(), "no latency.svg");
    // No crash; every daemon exits 0 on SIGTERM.
    let daemons = r["daemons"].as_array().expect("daemons");
    assert_eq!(daemons.len(), 3);
    for d in daemons {
        assert_eq!(d["exit"], "exit 0", "{d}\n{printed}");
        assert_eq!(d["crashed"], false, "{d}");
        assert!(d["usage"]["rss_growth_kb"].as_i64().unwrap() <= RSS_GROWTH_KB);
    }
    let c = &r["counts"];
    assert!(c["planned"].as_u64().unwrap() >= 50, "too few plans: {c}");
    assert!(c["planned_pct"].as_f64().unwrap() >= 90.0, "{c}");
    // A snapshot's own plan ends within the budget, long before the next snapshot; a new
    // goal due within a budget of the next snapshot waits for it (planner-daemon's cadence,
    // which expects the next snapshot one interval after the last). On a loaded machine the
    // feed's interval jitters, a goal's plan can start just before a snapshot that came
    // early (seen once in CI: 1 stale path, 1 behind), so only a goal's first path may be
    // stale, and by one snapshot at most.
    let stale = c["stale_paths"].as_u64().unwrap();
    assert!(stale <= c["goal_replans"].as_u64().unwrap(), "{c}");
    assert!(c["stale_max_behind"].as_u64().unwrap() <= 1, "{c}");
    let p99 = r["latency_ms"]["p99"].as_f64().unwrap();
    assert!(p99 <= BUDGET_MS + LATENCY_SLACK_MS, "latency p99 {p99} ms");
    assert_eq!(r["shm"]["growth_files"], 0, "{}", r["shm"]);
    assert!(
        r["shm"]["start"]["files"].as_u64().unwrap() > 0,
        "census found no files"
    );
    assert_eq!(r["failures"].as_array().unwrap().len(), 0, "{printed}");
    assert!(status.success(), "soak exit {status:?}\n{printed}");
    let _ = std::fs::remove_dir_all(out);
}
