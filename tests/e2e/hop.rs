//! The `hop` tool: one IPC hop measured alone between two processes, as a user runs it.

use std::process::Command;
use std::time::Duration;

use tools::proc::Proc;

const FIGURES: [&str; 4] = ["ping_hop", "pong_hop", "round_trip", "echo_turnaround"];

fn hop() -> Command {
    Command::new(tools::proc::bin("hop"))
}

fn us(f: &serde_json::Value, key: &str) -> f64 {
    f[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {f}"))
}

#[test]
fn hop_json_reports_both_wait_modes() {
    let mut cmd = hop();
    cmd.args(["--count", "200", "--json"]);
    // The spinning mode takes a whole CPU: run alone, like the system tests.
    let _machine = crate::support::exclusive();
    let mut p = Proc::spawn("hop", cmd, false).expect("spawn hop");
    let status = p
        .wait_timeout(Duration::from_secs(60))
        .expect("hop finished within 60 s");
    let out = p.output();
    assert!(status.success(), "hop failed: {out:?}");
    let line = out
        .iter()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("no JSON line in {out:?}"));
    let v: serde_json::Value = serde_json::from_str(line).expect("valid JSON");
    assert_eq!(v["message"], "state");
    assert_eq!(v["count"], 200);
    assert!(v["bytes"].as_u64().unwrap() >= 16, "{v}");
    let modes = v["modes"].as_array().expect("modes");
    let waits: Vec<_> = modes.iter().map(|m| m["wait"].as_str().unwrap()).collect();
    assert_eq!(waits, ["waitset", "spin"]);
    for m in modes {
        assert_eq!(m["lost"], 0, "{m}");
        let figures = m["figures"].as_array().expect("figures");
        let names: Vec<_> = figures
            .iter()
            .map(|f| f["figure"].as_str().unwrap())
            .collect();
        assert_eq!(names, FIGURES);
        for f in figures {
            assert_eq!(f["count"], 200, "{f}");
            let q: Vec<f64> = ["p50_us", "p90_us", "p99_us", "p999_us", "max_us"]
                .iter()
                .map(|k| us(f, k))
                .collect();
            assert!(q[0] > 0.0, "{f}");
            assert!(q.windows(2).all(|w| w[0] <= w[1]), "not ordered: {f}");
        }
        // Per ping, round trip = ping hop + turnaround + pong hop, so each of its
        // percentiles is at least the same percentile of either hop.
        let [ping, pong, trip, _] = [0, 1, 2, 3].map(|i| &figures[i]);
        for k in ["p50_us", "p99_us", "max_us"] {
            assert!(us(trip, k) >= us(ping, k).max(us(pong, k)), "{k}: {m}");
        }
    }
    // How fast a hop is, is the `hop` tool's figure to report, not a test's to assert on a
    // shared machine.
}

#[test]
fn hop_rejects_bad_flags_with_exit_2_and_one_line() {
    for bad in [
        &["--pin", "0"][..],
        &["--count", "0"],
        &["--rate-hz", "-1"],
        &["--wait", "x"],
    ] {
        let out = hop().args(bad).output().expect("run hop");
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{bad:?}: {err}");
        assert!(err.starts_with("hop: "), "{err}");
        assert!(out.stdout.is_empty(), "{bad:?}");
    }
}
