//! Bad recordings given to `replay` (not MCAP, truncated, foreign, of another message layout,
//! of another namespace, missing, with nothing to replay) and bad `record` flags: exit 2, one
//! line on stderr naming the file and the problem, and nothing published.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::process::Command;

use ipc_types::{Disc, Goal, Header, ObstacleSnapshot, RobotState};
use node_runtime::transport::{Inbox, open_node};
use node_runtime::{PrivateDomain, unique_name};
use tools::proc::bin;
use tools::record::format::{Meta, WIRE_ENCODING};
use tools::record::sink::Sink;
use tools::record::wire::Msg;

use crate::support::TempDir;

/// A complete recording of namespace `ns` holding `messages`.
fn recording(path: &Path, ns: &str, messages: &[Msg]) {
    let mut sink = Sink::create(path, Meta::now(ns, None, "record")).expect("sink");
    for (i, m) in messages.iter().enumerate() {
        sink.write(1_000 + i as u64, m).expect("write");
    }
    sink.finish().expect("finish");
}

fn snapshot() -> Msg {
    let m = ObstacleSnapshot::from_slice(
        Header {
            seq: 0,
            stamp_ns: 10,
        },
        &[Disc::new(1.0, 1.0, 0.5)],
    );
    Msg::Obstacles(m.expect("fits"))
}

fn mcap_with(
    channel: &str,
    schema: Option<(&str, &str)>,
    size: &str,
    data: &[u8],
    meta: bool,
) -> Vec<u8> {
    let mut w = mcap::Writer::new(Cursor::new(Vec::new())).expect("writer");
    if meta {
        let metadata = Meta::now("ns", None, "record").to_map();
        w.write_metadata(&mcap::records::Metadata {
            name: "replan.recording".into(),
            metadata,
        })
        .expect("meta");
    }
    let schema_id = schema.map_or(0, |(name, enc)| {
        w.add_schema(name, enc, b"{}").expect("schema")
    });
    let m = BTreeMap::from([("size".to_string(), size.to_string())]);
    let id = w
        .add_channel(schema_id, channel, WIRE_ENCODING, &m)
        .expect("channel");
    let header = mcap::records::MessageHeader {
        channel_id: id,
        sequence: 1,
        log_time: 1,
        publish_time: 1,
    };
    w.write_to_known_channel(&header, data).expect("write");
    w.finish().expect("finish");
    w.into_inner().into_inner()
}

/// Runs `replay FILE --namespace NS` in `domain` and checks: exit 2, one stderr line
/// `replay: error: FILE: ...` containing `needle`, nothing on stdout.
fn rejected(domain: &PrivateDomain, file: &Path, ns: &str, needle: &str) {
    let out = Command::new(bin("replay"))
        .arg(file)
        .args(["--namespace", ns, "--iox-prefix", domain.prefix()])
        .output()
        .expect("run replay");
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(out.status.code(), Some(2), "{}: {err}", file.display());
    assert_eq!(lines.len(), 1, "one line: {err}");
    let head = format!("replay: error: {}: ", file.display());
    assert!(lines[0].starts_with(&head), "names the file: {err}");
    assert!(lines[0].contains(needle), "`{needle}` not in: {err}");
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn bad_recordings_exit_2_with_one_line_and_publish_nothing() {
    let dir = TempDir::new("bad_rec");
    let domain = PrivateDomain::new("bad_rec").expect("domain");
    let ns = unique_name("bad_rec");
    let node = open_node("bad_rec_watch", domain.config()).expect("node");
    let obstacles = Inbox::<ObstacleSnapshot>::open(&node, &ns).expect("inbox");
    let goals = Inbox::<Goal>::open(&node, &ns).expect("inbox");
    let file = |name: &str, bytes: &[u8]| -> PathBuf {
        let p = dir.0.join(name);
        std::fs::write(&p, bytes).expect("write");
        p
    };
    let good = dir.0.join("good.mcap");
    recording(&good, &ns, &[snapshot()]);
    let bytes = std::fs::read(&good).expect("read");
    let v1 = mcap_with(
        "/raw/obstacles",
        Some(("replan::ObstacleSnapshot", WIRE_ENCODING)),
        "1568",
        &[0; 1568],
        true,
    );
    let cases: Vec<(PathBuf, String, String)> = vec![
        (
            file("text.mcap", b"just text, no MCAP"),
            "not an MCAP file".into(),
            ns.clone(),
        ),
        (
            file("cut.mcap", &bytes[..bytes.len() * 3 / 5]),
            "truncated or unfinished MCAP file".into(),
            ns.clone(),
        ),
        (
            file(
                "foreign.mcap",
                &mcap_with("/camera", None, "1", b"x", false),
            ),
            "not a replan recording: no `replan.recording` metadata (its channels: /camera)".into(),
            ns.clone(),
        ),
        (
            file("v1.mcap", &v1),
            "/raw/obstacles holds `replan::ObstacleSnapshot` (1568 B), this build reads \
             `replan::ObstacleSnapshot.v2` (2600 B): recorded with another message layout"
                .into(),
            ns.clone(),
        ),
        (
            good.clone(),
            format!("holds namespace `{ns}`, not `other_ns`"),
            "other_ns".into(),
        ),
        (dir.0.join("missing.mcap"), "cannot read".into(), ns.clone()),
    ];
    for (path, needle, target) in &cases {
        rejected(&domain, path, target, needle);
    }
    let states_only = dir.0.join("states.mcap");
    recording(&states_only, &ns, &[Msg::RobotState(RobotState::default())]);
    rejected(
        &domain,
        &states_only,
        &ns,
        "holds no valid obstacle snapshot or goal to replay",
    );
    let (mut n_obstacles, mut n_goals) = (0, 0);
    obstacles.drain(|_| n_obstacles += 1);
    goals.drain(|_| n_goals += 1);
    assert_eq!(
        (n_obstacles, n_goals),
        (0, 0),
        "a rejected recording publishes nothing"
    );
    // The same checks hold for drawing.
    let out = Command::new(bin("replay"))
        .arg(&cases[1].0)
        .arg("--svg")
        .arg(dir.0.join("x.svg"))
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    assert!(!dir.0.join("x.svg").exists());
    drop((obstacles, goals, node));
}

#[test]
fn bad_record_flags_exit_2_with_one_line() {
    let dir = TempDir::new("bad_rec_flags");
    let cases: [(&[&str], &str); 3] = [
        (
            &["--namespace", "bad ns!", "--out", "x.mcap"],
            "--namespace",
        ),
        (
            &["--namespace", "ok", "--out", "/nonexistent-dir/x.mcap"],
            "--out",
        ),
        (&["--namespace", "ok"], "--out"),
    ];
    for (args, needle) in cases {
        let out = Command::new(bin("record"))
            .current_dir(&dir.0)
            .args(args)
            .output()
            .expect("run record");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
