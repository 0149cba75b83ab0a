//! `record` and `replay` over IPC: what the test publishes is recorded byte for byte and
//! replayed byte for byte (but for the fresh stamp) on its timing; `record` keeps recording
//! across a publisher's kill -9 and restart.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use ipc_types::{
    Disc, Goal, Header, MovingDisc, ObstacleSnapshot, PATH_OK, PlannedPath, Point2, RobotState,
    now_ns,
};
use node_runtime::transport::{Inbox, Topic, open_node};
use node_runtime::{PrivateDomain, unique_name};
use tools::proc::{Proc, bin};
use tools::record::file::open;
use tools::record::wire::{Kind, Msg};

use crate::support::{TempDir, exclusive, isolated, start_daemon};

/// Starts `record` on `ns` in domain `prefix`, writing `out`; waits until it is subscribed.
pub fn start_record(ns: &str, prefix: &str, out: &Path) -> Proc {
    let mut cmd = Command::new(bin("record"));
    cmd.args(["--namespace", ns, "--iox-prefix", prefix, "--json", "--out"])
        .arg(out);
    let mut p = Proc::spawn("record", cmd, false).expect("spawn record");
    let ready = p.wait_for_line("ready", Duration::from_secs(20));
    assert!(
        ready,
        "record not ready ({:?}): {:?}",
        p.try_status(),
        p.output()
    );
    p
}

/// SIGTERMs `record`, checks it exits 0 and returns its JSON stats.
pub fn stop_record(mut p: Proc) -> serde_json::Value {
    p.signal(libc::SIGTERM);
    let status = p
        .wait_timeout(Duration::from_secs(10))
        .expect("record exits on SIGTERM");
    assert!(status.success(), "record: {status:?} {:?}", p.output());
    // The exit can be seen before the reader thread has taken the last line.
    p.wait_for_line("{", Duration::from_secs(5));
    let out = p.output();
    let line = out
        .iter()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("{out:?}"));
    serde_json::from_str(line).expect("JSON stats")
}

/// Messages of every topic with distinct contents, valid for a receiver.
fn message(i: u64, kind: Kind) -> Msg {
    let x = i as f64 * 0.1;
    match kind {
        Kind::Obstacles => {
            let mut m = ObstacleSnapshot::from_slice(Header::now(i), &[]).expect("fits");
            let discs = [
                MovingDisc::new(Disc::new(x, 1.0, 0.5), 0.2, -0.1),
                MovingDisc::still(Disc::new(-x, 2.0, 0.3)),
            ];
            m.set_moving(&discs).expect("fits");
            Msg::Obstacles(m.with_motion(0.2, 0.5))
        }
        Kind::RobotState => {
            let mut m = RobotState {
                header: Header::now(i),
                ..RobotState::default()
            };
            (m.truth.x, m.odom.x, m.distance_m) = (x, x + 0.01, x);
            Msg::RobotState(m)
        }
        Kind::Path => {
            let pts = [
                Point2::new(0.0, 0.0),
                Point2::new(x, 1.0),
                Point2::new(5.0, 5.0),
            ];
            let mut m = PlannedPath::from_slice(Header::now(i), &pts).expect("fits");
            (m.status, m.algorithm, m.length_m, m.obstacles_seq) = (PATH_OK, 1, 7.0 + x, i);
            Msg::Path(m)
        }
        Kind::Goal => Msg::Goal(Goal::new(Header::now(i / 8 + 1), Point2::new(x, -x))),
    }
}

#[test]
fn recorded_messages_read_back_byte_for_byte_and_replay_byte_for_byte_on_their_timing() {
    let domain = PrivateDomain::new("rec_rt").expect("domain");
    let ns = unique_name("rec_rt");
    let dir = TempDir::new("rec_rt");
    let file = dir.0.join("rt.mcap");
    let recorder = start_record(&ns, domain.prefix(), &file);
    let mut sent: Vec<Msg> = Vec::new();
    {
        let node = open_node("rt_pub", domain.config()).expect("node");
        let obstacles = Topic::<ObstacleSnapshot>::open(&node, &ns).expect("topic");
        let states = Topic::<RobotState>::open(&node, &ns).expect("topic");
        let paths = Topic::<PlannedPath>::open(&node, &ns).expect("topic");
        let goals = Topic::<Goal>::open(&node, &ns).expect("topic");
        for i in 0..40u64 {
            for kind in Kind::ALL {
                if kind == Kind::Goal && i % 8 != 0 {
                    continue;
                }
                let m = message(i, kind);
                match m {
                    Msg::Obstacles(m) => obstacles.send(&m).map(drop),
                    Msg::RobotState(m) => states.send(&m).map(drop),
                    Msg::Path(m) => paths.send(&m).map(drop),
                    Msg::Goal(m) => goals.send(&m).map(drop),
                }
                .expect("send");
                sent.push(m);
            }
            std::thread::sleep(Duration::from_millis(25));
        }
        std::thread::sleep(Duration::from_millis(300));
    }
    let stats = stop_record(recorder);
    let rec = open(&file).expect("a valid recording");
    assert_eq!(rec.meta.namespace, ns);
    for kind in Kind::ALL {
        let want: Vec<&[u8]> = sent
            .iter()
            .filter(|m| m.kind() == kind)
            .map(Msg::bytes)
            .collect();
        let got: Vec<&[u8]> = rec.of(kind).map(|r| r.msg.bytes()).collect();
        assert_eq!(
            got.len(),
            want.len(),
            "{kind:?}: recorded {} of {} ({stats})",
            got.len(),
            want.len()
        );
        assert!(
            got == want,
            "{kind:?}: the recorded bytes differ from the sent ones"
        );
        assert_eq!(stats["topics"][kind as usize]["missed"], 0, "{stats}");
    }
    // Replay into a second domain: obstacles and goals only, bytes equal but for the stamp.
    let target = PrivateDomain::new("rec_rt2").expect("domain");
    let node = open_node("rt_sub", target.config()).expect("node");
    let obstacles = Inbox::<ObstacleSnapshot>::open(&node, &ns).expect("inbox");
    let goals = Inbox::<Goal>::open(&node, &ns).expect("inbox");
    let paths = Inbox::<PlannedPath>::open(&node, &ns).expect("inbox");
    let mut cmd = Command::new(bin("replay"));
    cmd.arg(&file).args([
        "--namespace",
        &ns,
        "--iox-prefix",
        target.prefix(),
        "--json",
    ]);
    let started = now_ns();
    let mut replay = Proc::spawn("replay", cmd, false).expect("spawn replay");
    let mut got: Vec<(u64, Msg)> = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    let mut exit = None;
    while Instant::now() < deadline {
        obstacles.drain(|m| got.push((now_ns(), Msg::Obstacles(*m))));
        goals.drain(|m| got.push((now_ns(), Msg::Goal(*m))));
        paths.drain(|_| panic!("replay must not publish paths"));
        if exit.is_some() {
            break; // one drain after the exit
        }
        exit = replay.try_status();
        std::thread::sleep(Duration::from_millis(2));
    }
    let ended = now_ns();
    assert!(
        exit.is_some_and(|s| s.success()),
        "replay: {exit:?} {:?}",
        replay.output()
    );
    let want: Vec<Msg> = sent
        .iter()
        .copied()
        .filter(|m| matches!(m.kind(), Kind::Obstacles | Kind::Goal))
        .collect();
    assert_eq!(
        got.len(),
        want.len(),
        "replayed {} of {}",
        got.len(),
        want.len()
    );
    for ((_, g), w) in got.iter().zip(&want) {
        let (g, w) = (g.bytes(), w.bytes());
        assert_eq!(
            (&g[..8], &g[16..]),
            (&w[..8], &w[16..]),
            "all but the stamp byte for byte"
        );
        let stamp = u64::from_le_bytes(g[8..16].try_into().expect("8 bytes"));
        assert!(
            (started..=ended).contains(&stamp),
            "restamped with the replay's clock"
        );
    }
    let span = |v: &[u64]| (v[v.len() - 1] - v[0]) as f64 * 1e-9;
    let recorded: Vec<u64> = want.iter().map(|m| m.header().stamp_ns).collect();
    let replayed: Vec<u64> = got.iter().map(|(_, m)| m.header().stamp_ns).collect();
    let (a, b) = (span(&recorded), span(&replayed));
    println!("FIGURE replay span {b:.3} s against recorded {a:.3} s");
    assert!(
        (b - a).abs() < 0.1 + 0.1 * a,
        "recorded timing kept: {b:.3} s vs {a:.3} s"
    );
    drop((obstacles, goals, paths, node));
}

#[test]
fn record_keeps_recording_across_a_publisher_kill_9_and_restart() {
    let cfg = isolated("paper-dynamic.toml", "rec_restart");
    let prefix = cfg.prefix.clone().expect("isolated prefix");
    let dir = TempDir::new("rec_restart");
    let file = dir.0.join("restart.mcap");
    let _machine = exclusive();
    let recorder = start_record(&cfg.namespace, &prefix, &file);
    let mut feed = start_daemon(&cfg, 0, "info");
    std::thread::sleep(Duration::from_millis(1500));
    feed.signal(libc::SIGKILL);
    assert!(
        feed.wait_timeout(Duration::from_secs(5)).is_some(),
        "feed killed"
    );
    let killed_at = now_ns();
    std::thread::sleep(Duration::from_millis(500));
    let feed2 = start_daemon(&cfg, 0, "info");
    std::thread::sleep(Duration::from_millis(2000));
    drop(feed2);
    let stats = stop_record(recorder);
    let rec = open(&file).expect("a valid recording");
    let seqs: Vec<(u64, u64)> = rec
        .of(Kind::Obstacles)
        .map(|r| (r.msg.header().seq, r.msg.header().stamp_ns))
        .collect();
    let restarts = seqs.windows(2).filter(|w| w[1].0 < w[0].0).count();
    let after = seqs.iter().filter(|(_, t)| *t > killed_at).count();
    println!(
        "FIGURE snapshots {} ({after} after the restart), {stats}",
        seqs.len()
    );
    assert_eq!(restarts, 1, "one restart of the feed's sequence: {seqs:?}");
    assert!(
        after >= 5,
        "the restarted feed was recorded: {after} snapshots after the kill"
    );
    assert!(seqs.len() >= 12, "{} snapshots", seqs.len());
    assert_eq!(stats["topics"][0]["restarts"], 1, "{stats}");
}
