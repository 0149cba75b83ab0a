//! The system split over two iceoryx2 domains joined by two bridges over Zenoh on loopback
//! (feed + planner in one domain, the simulator in the other): a trip reaches its goal; a
//! bridge killed with SIGKILL stops the robot on its stale-path rule and, restarted, links
//! again by itself; bytes from a Zenoh peer that are the wrong size or invalid are rejected,
//! counted and never published; bad flags and a busy listen address exit 2 with one line.
//!
//! Every address is 127.0.0.1, every port a free one picked at run time (tests run in
//! parallel), every wait bounded, every process reaped by its guard.

use std::ops::ControlFlow;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use bridge::peer::Peer;
use ipc_types::{Goal, ObstacleSnapshot, ROBOT_STOPPED_STALE, now_ns};
use node_runtime::transport::{Inbox, PrivateDomain, open_node};
use tools::observer::StatusChange;
use tools::proc::{Proc, bin, describe, free_port, unique_name};
use tools::record::wire::Msg;
use tools::system::{PLANNER_BRIDGE, ROBOT_BRIDGE, Split, SystemConfig, proc_name};

use crate::faults::{moving, secs};
use crate::support::{exclusive, isolated, run_scripted, run_trip};

/// The paper scenarios' stale-path age: 3 obstacle periods of 0.2 s.
const STALE_AGE_S: f64 = 0.6;
/// Slack on top of it (the 20 ms simulator tick, two more processes on a loaded machine).
const STOP_SLACK_S: f64 = 0.4;

/// `scenario` split over two fresh domains, the Zenoh link on a free loopback port.
fn split(scenario: &str, tag: &str) -> SystemConfig {
    let mut cfg = isolated(scenario, tag);
    cfg.split = Some(Split {
        planner_prefix: unique_name(&format!("iox_{tag}_p")),
        port: free_port().expect("a free port"),
        extra: Default::default(),
    });
    cfg
}

#[test]
fn split_trip_reaches_the_goal_without_contact() {
    let cfg = split("paper-dynamic.toml", "e2e_split");
    let t = run_trip(&cfg, Duration::from_secs(120), |r| r.reached());
    let r = &t.record;
    assert!(r.reached(), "goal not reached: {} {:?}", t.reason, t.exits);
    let state = r.last_state.expect("robot state");
    assert_eq!(state.collisions, 0, "contacts across the bridge");
    assert_eq!(r.rejected, 0, "the observer rejected bridged messages");
    assert!(r.paths.len() >= 5, "only {} paths crossed", r.paths.len());
    for (name, exit) in &t.exits {
        assert_eq!(exit, "exit 0", "{name} did not exit 0 on SIGTERM");
    }
}

enum Step {
    Settle(Option<Instant>),
    Down(u64),
    Rejoin(u64),
    Moving,
}

/// kill -9 of bridge `target` while the robot moves → the robot stops (STALE) within the
/// stale age; the restarted bridge links again by itself and the robot follows paths again.
fn kill_and_restart(target: usize, tag: &str) {
    let cfg = split("paper-static.toml", tag);
    let mut step = Step::Settle(None);
    let (mut stop_s, mut rejoin_s) = (f64::NAN, f64::NAN);
    let run = run_scripted(&cfg, false, Duration::from_secs(90), |system, rec, _| {
        match &mut step {
            Step::Settle(since) => {
                if !moving(rec) {
                    *since = None;
                } else if since.get_or_insert_with(Instant::now).elapsed()
                    >= Duration::from_millis(1000)
                {
                    let kill_ns = now_ns();
                    system.procs[target].signal(libc::SIGKILL);
                    match system.procs[target].wait_timeout(Duration::from_secs(2)) {
                        Some(s) if describe(s) == "killed by signal 9" => {}
                        other => return ControlFlow::Break(format!("after SIGKILL: {other:?}")),
                    }
                    step = Step::Down(kill_ns);
                }
            }
            Step::Down(kill_ns) => {
                let kill_ns = *kill_ns;
                let Some(stop) = rec.change_after(kill_ns, StatusChange::stopped) else {
                    if secs(kill_ns, now_ns()) > 5.0 {
                        return ControlFlow::Break("robot still moving 5 s after the kill".into());
                    }
                    return ControlFlow::Continue(());
                };
                if stop.status & ROBOT_STOPPED_STALE == 0 {
                    return ControlFlow::Break(format!(
                        "stopped with {:#x}, not STALE",
                        stop.status
                    ));
                }
                stop_s = secs(kill_ns, stop.stamp_ns);
                let spawn_ns = now_ns();
                if let Err(e) = system.spawn(target) {
                    return ControlFlow::Break(format!("restart: {e:#}"));
                }
                step = Step::Rejoin(spawn_ns);
            }
            Step::Rejoin(spawn_ns) => {
                let Some(c) = rec.change_after(*spawn_ns, StatusChange::following) else {
                    if secs(*spawn_ns, now_ns()) > 15.0 {
                        return ControlFlow::Break(
                            "no following state 15 s after the restart".into(),
                        );
                    }
                    return ControlFlow::Continue(());
                };
                rejoin_s = secs(*spawn_ns, c.stamp_ns);
                step = Step::Moving;
            }
            Step::Moving => {
                if moving(rec) || rec.reached() {
                    return ControlFlow::Break("moving again".into());
                }
            }
        }
        ControlFlow::Continue(())
    });
    println!(
        "FIGURE kill-9 {}: robot stopped {stop_s:.3} s after the kill; following again \
         {rejoin_s:.3} s after the restart",
        proc_name(target)
    );
    assert_eq!(run.reason, "moving again", "{:?}", run.outputs[target]);
    assert!(
        stop_s <= STALE_AGE_S + STOP_SLACK_S,
        "the robot stopped {stop_s:.3} s after the kill"
    );
    for (name, exit) in &run.exits {
        assert_eq!(exit, "exit 0", "{name} did not exit 0 on SIGTERM");
    }
}

#[test]
fn kill_9_of_the_listening_bridge_stops_the_robot_and_the_restart_links_again() {
    kill_and_restart(PLANNER_BRIDGE, "e2e_bkill_p");
}

#[test]
fn kill_9_of_the_connecting_bridge_stops_the_robot_and_the_restart_links_again() {
    kill_and_restart(ROBOT_BRIDGE, "e2e_bkill_r");
}

/// A bridge alone, importing `topics` into `prefix`, listening on `port`; waits for "ready".
fn lone_bridge(prefix: &str, ns: &str, port: u16, topics: &str) -> Proc {
    let mut cmd = Command::new(bin("bridge"));
    cmd.args(["--namespace", ns, "--iox-prefix", prefix])
        .args(["--listen", &format!("tcp/127.0.0.1:{port}")])
        .args(["--import", topics]);
    let p = Proc::spawn("bridge", cmd, false).expect("spawn the bridge");
    assert!(
        p.wait_for_line("ready", Duration::from_secs(20)),
        "bridge not ready: {:?}",
        p.output()
    );
    p
}

#[test]
fn bad_bytes_from_a_zenoh_peer_are_rejected_counted_and_not_published() {
    let _machine = exclusive();
    let domain = PrivateDomain::new("e2e_bbad").expect("domain");
    let ns = unique_name("e2e_bbad");
    let port = free_port().expect("a free port");
    let node = open_node("bad-bytes-test", domain.config()).expect("node");
    let inbox = Inbox::<ObstacleSnapshot>::open(&node, &ns).expect("inbox");
    let goals = Inbox::<Goal>::open(&node, &ns).expect("goal inbox");
    let mut bridge = lone_bridge(domain.prefix(), &ns, port, "obstacles,goal");
    let peer = Peer::connect(&format!("tcp/127.0.0.1:{port}"), Duration::from_secs(10))
        .expect("connect a test peer");
    let key = format!("replan/{ns}/obstacles");
    let put = |bytes: Vec<u8>| peer.put(&key, bytes, Duration::from_secs(10)).expect("put");

    let good = ObstacleSnapshot {
        header: ipc_types::Header::now(1),
        count: 1,
        period_s: 0.2,
        ..ObstacleSnapshot::default()
    };
    let mut good = good;
    good.obstacles[0].r = 0.5;
    let bytes = |m: ObstacleSnapshot| Msg::Obstacles(m).bytes().to_vec();
    put(vec![0u8; 17]); // too short
    let mut long = bytes(good);
    long.push(0);
    put(long); // one byte too long
    let mut nan = good;
    nan.obstacles[0].x = f64::NAN;
    put(bytes(nan));
    let mut over = good;
    over.count = 65;
    put(bytes(over));
    let mut future = good;
    future.header.stamp_ns = now_ns() + 60_000_000_000;
    put(bytes(future));
    put(vec![1u8; 3]); // wrong size again: counted, not logged again
    // A goal of the wrong size on the other key.
    peer.put(
        &format!("replan/{ns}/goal"),
        vec![0u8; 8],
        Duration::from_secs(10),
    )
    .expect("put a goal");
    // Then one valid snapshot: the path works, and only that one is published.
    good.header = ipc_types::Header::now(2);
    put(bytes(good));

    let deadline = Instant::now() + Duration::from_secs(10);
    let mut received = Vec::new();
    while received.is_empty() && Instant::now() < deadline {
        inbox.drain(|m| received.push(*m));
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    inbox.drain(|m| received.push(*m));
    assert_eq!(received.len(), 1, "published: {received:?}");
    assert_eq!(received[0].header.seq, 2);
    assert!(goals.drain_latest().is_none(), "a bad goal was published");

    drop(peer);
    bridge.signal(libc::SIGTERM);
    let status = bridge.wait_timeout(Duration::from_secs(5));
    let out = bridge.output();
    assert_eq!(status.map(describe).as_deref(), Some("exit 0"), "{out:?}");
    let warned = |kind: &str| {
        out.iter()
            .filter(|l| l.contains("rejected a message") && l.contains(kind))
            .count()
    };
    assert_eq!(warned("wrong_size"), 1, "logged once per kind: {out:?}");
    assert_eq!(warned("non_finite"), 1, "{out:?}");
    assert_eq!(warned("count_above_capacity"), 1, "{out:?}");
    assert_eq!(warned("future_stamp"), 1, "{out:?}");
    let stopped = out
        .iter()
        .find(|l| l.contains("stopped"))
        .unwrap_or_else(|| panic!("no final counts: {out:?}"));
    for part in [
        "wrong_size=4", // 17 B, size + 1, 3 B on obstacles; 8 B on goal
        "non_finite=1",
        "count_above_capacity=1",
        "future_stamp=1",
    ] {
        assert!(stopped.contains(part), "{part} not in {stopped}");
    }
    assert!(stopped.contains(&format!("{ns}/obstacles=1")), "{stopped}");
    println!("FIGURE bridge final line: {stopped}");
    drop(inbox);
    drop(goals);
    drop(node);
}

/// Runs the bridge with `args`; its exit code and stderr, within 20 s.
fn run_bridge(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(bin("bridge"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the bridge");
    let deadline = Instant::now() + Duration::from_secs(20);
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if Instant::now() >= deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut e, &mut err);
    }
    (status.and_then(|s| s.code()), err)
}

#[test]
fn bad_flags_and_a_busy_listen_address_exit_2_with_one_line() {
    let prefix = unique_name("iox_e2e_bflags");
    let ns = unique_name("e2e_bflags");
    let port = free_port().expect("a free port");
    let listen = format!("tcp/127.0.0.1:{port}");
    let base = ["--namespace", &ns, "--iox-prefix", &prefix];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--export", "path"], "--listen"),
        (
            vec!["--listen", "udp/127.0.0.1:7447", "--export", "path"],
            "--listen",
        ),
        (
            vec!["--listen", "tcp/127.0.0.1", "--export", "path"],
            "--listen",
        ),
        (
            vec![
                "--listen",
                &listen,
                "--connect",
                &listen,
                "--export",
                "path",
            ],
            "--connect",
        ),
        (vec!["--listen", &listen, "--export", "paths"], "paths"),
        (
            vec!["--listen", &listen, "--export", "path", "--import", "path"],
            "both exported and imported",
        ),
        (vec!["--listen", &listen], "--export/--import"),
    ];
    for (extra, needle) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra.iter().copied());
        let (code, err) = run_bridge(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {err}"
        );
        assert!(
            err.contains(needle),
            "{args:?}: {err} does not name {needle}"
        );
    }
    let bad_ns = run_bridge(&[
        "--namespace",
        "a b",
        "--listen",
        &listen,
        "--export",
        "path",
    ]);
    assert_eq!(bad_ns.0, Some(2), "{}", bad_ns.1);

    // The port is taken by a listener of ours: the bridge cannot listen there.
    let taken = std::net::TcpListener::bind(("127.0.0.1", 0)).expect("bind");
    let busy = format!("tcp/127.0.0.1:{}", taken.local_addr().expect("addr").port());
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--listen", busy.as_str(), "--export", "path"]);
    let (code, err) = run_bridge(&args);
    assert_eq!(code, Some(2), "busy port: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(err.contains("--listen") && err.contains(&busy), "{err}");
}
