//! The README's record → replay loop: `launch --record --svg` on the dynamic scenario, then the
//! recording replayed (`replay --compare`) into a fresh planner-daemon and robot-sim of another
//! namespace and domain, whose robot reaches the goal again; `replay --svg` draws the run.

use std::ops::ControlFlow;
use std::process::Command;
use std::time::{Duration, Instant};

use tools::observer::{ObserverConfig, observe};
use tools::proc::{Proc, bin, unique_name};
use tools::record::file::open;
use tools::record::wire::Kind;

use crate::support::{TempDir, exclusive, isolated, scenario, start_daemon};

fn svg_facts(path: &std::path::Path) -> (usize, bool) {
    let text = std::fs::read_to_string(path).expect("an SVG file");
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    (
        text.matches("<polyline").count(),
        text.contains("\ndriven\n"),
    )
}

#[test]
fn a_recorded_launch_replayed_into_a_fresh_planner_and_simulator_reaches_the_goal_again() {
    let dir = TempDir::new("replay_e2e");
    let (file, launch_svg, replay_svg) = (
        dir.0.join("run.mcap"),
        dir.0.join("launch.svg"),
        dir.0.join("replay.svg"),
    );
    let ns = unique_name("rec_launch");
    let mut cmd = Command::new(bin("launch"));
    cmd.env_remove("CARGO");
    cmd.arg("--scenario")
        .arg(scenario("paper-dynamic.toml"))
        .args(["--json", "--timeout-s", "90", "--namespace", &ns])
        .args(["--iox-prefix", &unique_name("iox_reclaunch")])
        .arg("--record")
        .arg(&file)
        .arg("--svg")
        .arg(&launch_svg);
    let _machine = exclusive();
    let mut launch = Proc::spawn("launch", cmd, false).expect("spawn launch");
    let status = launch
        .wait_timeout(Duration::from_secs(150))
        .expect("launch finished within 150 s");
    // The exit can be seen before the reader thread has taken the last line.
    launch.wait_for_line("{", Duration::from_secs(5));
    let out = launch.output();
    let line = out
        .iter()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("{out:?}"));
    let summary: serde_json::Value = serde_json::from_str(line).expect("JSON");
    assert!(
        status.success() && summary["reached"] == true,
        "the recorded run: {line}"
    );
    assert!(
        summary["recording"]["topics"][0]["received"].as_u64() > Some(50),
        "{line}"
    );
    let rec = open(&file).expect("launch wrote a valid recording");
    assert_eq!(
        (rec.meta.namespace.as_str(), rec.meta.source.as_str()),
        (ns.as_str(), "launch")
    );
    assert!(rec.of(Kind::RobotState).count() > 500 && rec.of(Kind::Path).count() > 50);
    let (lines, legend) = svg_facts(&launch_svg);
    assert!(
        legend && lines > 10,
        "launch --svg drew the run ({lines} polylines)"
    );

    // A fresh planner and simulator of another namespace and domain, fed by the replay.
    let cfg = isolated("paper-dynamic.toml", "replayed");
    let _planner = start_daemon(&cfg, 1, "info");
    let _sim = start_daemon(&cfg, 2, "info");
    let mut cmd = Command::new(bin("replay"));
    cmd.arg(&file)
        .args([
            "--namespace",
            &cfg.namespace,
            "--any-namespace",
            "--compare",
            "--json",
        ])
        .args([
            "--hold-s",
            "10",
            "--iox-prefix",
            cfg.prefix.as_deref().expect("prefix"),
        ]);
    let started = Instant::now();
    let mut replay = Proc::spawn("replay", cmd, false).expect("spawn replay");
    let obs = ObserverConfig {
        namespace: cfg.namespace.clone(),
        prefix: cfg.prefix.clone(),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let (record, _) = observe(&obs, |r, _| {
        if r.reached() || started.elapsed() > Duration::from_secs(90) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .expect("observe");
    let status = replay
        .wait_timeout(Duration::from_secs(40))
        .expect("replay ends after its hold");
    replay.wait_for_line("{", Duration::from_secs(5));
    let out = replay.output();
    assert!(status.success(), "replay {status:?}: {out:?}");
    let line = out
        .iter()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("{out:?}"));
    let v: serde_json::Value = serde_json::from_str(line).expect("JSON");
    let (state, recorded_time) = (
        record.last_state.expect("states"),
        summary["time_to_goal_s"].as_f64(),
    );
    println!(
        "FIGURE replayed run: reached {} in {:?} s (recorded {recorded_time:?} s), collisions {}, compare {}",
        record.reached(),
        record.time_to_goal_s(),
        state.collisions,
        v["summary"]
    );
    assert!(record.reached(), "the replayed robot reached the goal");
    assert!(
        out.iter()
            .any(|l| l.contains(&format!("holds namespace `{ns}`"))),
        "{out:?}"
    );
    let s = &v["summary"];
    let cycles = s["cycles"].as_u64().unwrap_or(0);
    assert_eq!(
        cycles,
        rec.of(Kind::Obstacles).count() as u64,
        "one cycle per recorded snapshot: {s}"
    );
    assert!(
        s["both"].as_u64().unwrap_or(0) * 10 >= cycles * 8,
        "most cycles planned in both runs: {s}"
    );
    assert_eq!(v["stats"]["skipped_invalid"], 0);

    let draw = Command::new(bin("replay"))
        .arg(&file)
        .arg("--svg")
        .arg(&replay_svg)
        .output()
        .expect("run replay --svg");
    assert!(
        draw.status.success(),
        "{}",
        String::from_utf8_lossy(&draw.stderr)
    );
    let (lines, legend) = svg_facts(&replay_svg);
    assert!(
        legend && lines > 10,
        "replay --svg drew the run ({lines} polylines)"
    );
}
