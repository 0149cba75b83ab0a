//! The systemd units of `deploy/`: each names an installed daemon and the settings the
//! README promises, passes `systemd-analyze verify` (when the tool is there) with its
//! binary pointed at the build, and its command line, expanded from `deploy/replan.env` the
//! way systemd does, starts a working system that stops with exit 0 on SIGTERM (so
//! `Restart=on-failure` does not restart a stopped daemon), and exits 2 on a bad setting
//! (which `RestartPreventExitStatus=2` does not restart).

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use node_runtime::PrivateDomain;
use tools::observer::{ObserverConfig, observe};
use tools::proc::{DAEMONS, Proc, bin, describe, unique_name};

use crate::support::{TempDir, exclusive, scenario};

const INSTALL_DIR: &str = "/usr/local/bin/";

fn deploy(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../deploy")
        .join(file)
}

/// `KEY=VALUE` lines of a unit's `[Service]` section, or of an environment file.
fn settings(text: &str, section: Option<&str>) -> BTreeMap<String, String> {
    let mut current = None;
    let mut out = BTreeMap::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            current = Some(line.trim_matches(['[', ']']));
        } else if let Some((k, v)) = line.split_once('=')
            && !line.starts_with('#')
            && (section.is_none() || current == section)
        {
            out.insert(k.trim().to_owned(), v.trim().to_owned());
        }
    }
    out
}

fn unit(daemon: &str) -> (String, BTreeMap<String, String>) {
    let text = std::fs::read_to_string(deploy(&format!("{daemon}.service")))
        .unwrap_or_else(|e| panic!("deploy/{daemon}.service: {e}"));
    let service = settings(&text, Some("Service"));
    (text, service)
}

/// ExecStart expanded as systemd does: `${VAR}` is one word, `$VAR` splits at spaces.
fn expand(exec: &str, env: &BTreeMap<String, String>) -> Vec<String> {
    let value = |k: &str| env.get(k).cloned().unwrap_or_default();
    let mut words = Vec::new();
    for word in exec.split_whitespace() {
        if let Some(k) = word.strip_prefix("${").and_then(|w| w.strip_suffix('}')) {
            words.push(value(k));
        } else if let Some(k) = word.strip_prefix('$') {
            words.extend(value(k).split_whitespace().map(str::to_owned));
        } else {
            words.push(word.to_owned());
        }
    }
    words
}

#[test]
fn every_daemon_has_a_unit_with_the_promised_settings_that_systemd_verifies() {
    let dir = TempDir::new("deploy_verify");
    let mut users = Vec::new();
    for (daemon, _) in DAEMONS {
        let (text, s) = unit(daemon);
        let exec = s.get("ExecStart").expect("ExecStart");
        assert!(
            exec.starts_with(&format!("{INSTALL_DIR}{daemon} ")),
            "{daemon}: {exec}"
        );
        for (key, want) in [
            ("Restart", "on-failure"),
            ("RestartPreventExitStatus", "2"),
            ("RemoveIPC", "no"),
            ("PrivateTmp", "no"),
            ("KillSignal", "SIGTERM"),
            ("EnvironmentFile", "/etc/replan/replan.env"),
        ] {
            assert_eq!(
                s.get(key).map(String::as_str),
                Some(want),
                "{daemon}: {key}"
            );
        }
        users.push((s.get("User").cloned(), s.get("Group").cloned()));
        let built = text.replace(
            &format!("{INSTALL_DIR}{daemon}"),
            &bin(daemon).display().to_string(),
        );
        dir.write(&format!("{daemon}.service"), &built);
    }
    users.dedup();
    assert_eq!(users.len(), 1, "one user for the whole domain: {users:?}");
    let Ok(out) = Command::new("systemd-analyze")
        .arg("verify")
        .args(DAEMONS.map(|(d, _)| dir.0.join(format!("{d}.service"))))
        .output()
    else {
        eprintln!("SKIP: no systemd-analyze, the units were only parsed");
        return;
    };
    // verify exits 0 on a value it ignores, but says so on stderr.
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && stderr.trim().is_empty(), "{stderr}");
}

#[test]
fn the_units_command_lines_run_the_system_and_stop_with_exit_0() {
    let _machine = exclusive();
    let domain = PrivateDomain::new("deploy").expect("a private domain");
    let env_text = std::fs::read_to_string(deploy("replan.env")).expect("deploy/replan.env");
    let mut env = settings(&env_text, None);
    for key in ["REPLAN_SCENARIO", "REPLAN_NAMESPACE", "REPLAN_IOX2_PREFIX"] {
        assert!(env.contains_key(key), "replan.env lacks {key}");
    }
    let namespace = unique_name("deploy");
    let scenario_file = scenario("paper-dynamic.toml").display().to_string();
    env.insert("REPLAN_SCENARIO".into(), scenario_file);
    env.insert("REPLAN_NAMESPACE".into(), namespace.clone());
    env.insert("REPLAN_IOX2_PREFIX".into(), domain.prefix().to_owned());
    let start = |daemon: &str, env: &BTreeMap<String, String>| {
        let words = expand(&unit(daemon).1["ExecStart"], env);
        let mut cmd = Command::new(bin(daemon));
        cmd.args(&words[1..]).envs(env);
        Proc::spawn(daemon, cmd, false).expect("spawn")
    };
    let mut procs: Vec<Proc> = DAEMONS.iter().map(|(d, _)| start(d, &env)).collect();
    for p in &procs {
        assert!(
            p.wait_for_line("ready", Duration::from_secs(20)),
            "{:?}",
            p.output()
        );
    }
    let obs = ObserverConfig {
        namespace,
        prefix: Some(domain.prefix().to_owned()),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let started = Instant::now();
    let (record, _) = observe(&obs, |rec, _| {
        let moving = rec.last_state.is_some_and(|s| s.distance_m > 0.2);
        if moving || started.elapsed() > Duration::from_secs(20) {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    })
    .expect("observe");
    assert!(!record.paths.is_empty() && !record.snapshots.is_empty());
    assert!(
        record.last_state.is_some_and(|s| s.distance_m > 0.2),
        "the robot did not move"
    );
    for p in &mut procs {
        p.signal(libc::SIGTERM);
        let exit = p.wait_timeout(Duration::from_secs(5)).map(describe);
        assert_eq!(
            exit.as_deref(),
            Some("exit 0"),
            "{}: {:?}",
            p.name(),
            p.output()
        );
    }
    // A bad setting is bad input: exit 2, which the units do not restart.
    env.insert("REPLAN_NAMESPACE".into(), "not/a/namespace".into());
    let mut bad = start("planner-daemon", &env);
    let exit = bad.wait_timeout(Duration::from_secs(10)).map(describe);
    assert_eq!(exit.as_deref(), Some("exit 2"), "{:?}", bad.output());
    drop((procs, bad));
    drop(domain);
}
