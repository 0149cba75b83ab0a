//! Unit tests of the recording format: MCAP round trip, schemas, bad files.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use ipc_types::{
    Disc, Goal, Header, MovingDisc, NO_SEQ, ObstacleSnapshot, PATH_STANDOFF, PlannedPath, Point2,
    ROBOT_COLLIDING, RobotState,
};

use super::TopicStats;
use super::file::parse;
use super::format::{Meta, WIRE_ENCODING};
use super::sink::Sink;
use super::wire::{Kind, Msg};

fn h(seq: u64, stamp_ns: u64) -> Header {
    Header { seq, stamp_ns }
}

/// One message of each kind, with the awkward values (+inf, NaN in a path cost, NO_SEQ).
pub(crate) fn samples() -> Vec<Msg> {
    let mut obstacles = ObstacleSnapshot::from_slice(h(3, 1_000), &[]).expect("fits");
    let moving = [
        MovingDisc::new(Disc::new(1.0, 2.0, 0.5), 0.1, -0.2),
        MovingDisc::new(Disc::new(-3.0, 0.5, 0.25), 0.0, 0.0),
    ];
    obstacles.set_moving(&moving).expect("fits");
    let obstacles = obstacles.with_motion(0.2, 0.5);
    let mut state = RobotState {
        header: h(7, 2_000),
        ..RobotState::default()
    };
    state.truth.x = 0.5;
    state.truth.theta = 1.0;
    state.status = ROBOT_COLLIDING;
    let mut path = PlannedPath::from_slice(
        h(9, 3_000),
        &[
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(2.0, 0.5),
        ],
    )
    .expect("fits");
    path.cost = f64::INFINITY;
    path.status = PATH_STANDOFF;
    path.obstacles_stamp_ns = 1_000;
    path.goal_seq = NO_SEQ;
    let goal = Goal::new(h(1, 4_000), Point2::new(8.0, 1.0));
    vec![
        Msg::Obstacles(obstacles),
        Msg::RobotState(state),
        Msg::Path(path),
        Msg::Goal(goal),
    ]
}

fn recording_bytes(meta: Meta, messages: &[(u64, Msg)]) -> Vec<u8> {
    let mut sink = Sink::new(Cursor::new(Vec::new()), meta).expect("sink");
    for (t, m) in messages {
        sink.write(*t, m).expect("write");
    }
    sink.finish().expect("finish").into_inner()
}

#[test]
fn every_message_reads_back_byte_for_byte_with_its_receive_time_and_metadata() {
    let mut meta = Meta::now("ns_a", Some("pfx_"), "record");
    meta.scenario = Some("scenarios/x.toml".into());
    let messages: Vec<(u64, Msg)> = (0..50)
        .flat_map(|i| samples().into_iter().map(move |m| (10_000 + i * 100, m)))
        .collect();
    let bytes = recording_bytes(meta.clone(), &messages);
    let rec = parse(Path::new("mem.mcap"), &bytes).expect("a valid recording");
    assert_eq!(rec.meta, meta);
    assert_eq!(rec.messages.len(), messages.len());
    for (got, (t, want)) in rec.messages.iter().zip(&messages) {
        assert_eq!(got.msg.bytes(), want.bytes(), "{:?}", want.kind());
        assert_eq!(got.recv_ns, *t);
    }
    assert_eq!(rec.counts(), [50; 4]);
    for c in [
        "/raw/obstacles",
        "/obstacles",
        "/viz/path",
        "/viz/robot_pose",
        "/viz/obstacles",
    ] {
        assert!(
            rec.channels.iter().any(|t| t == c),
            "{c} missing: {:?}",
            rec.channels
        );
    }
}

#[test]
fn a_nan_and_an_odd_bit_pattern_survive_the_byte_view() {
    let path = PlannedPath {
        cost: f64::from_bits(0x7ff8_dead_beef_0001), // a NaN with a payload
        ..PlannedPath::default()
    };
    let msg = Msg::Path(path);
    let back = Msg::from_bytes(Kind::Path, msg.bytes()).expect("right size");
    assert_eq!(back.bytes(), msg.bytes());
    assert!(Msg::from_bytes(Kind::Path, &msg.bytes()[1..]).is_none());
}

fn expect_bad(bytes: &[u8], needle: &str) {
    let err = parse(Path::new("f.mcap"), bytes)
        .expect_err("must be rejected")
        .to_string();
    assert!(err.starts_with("f.mcap: "), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert!(!err.contains('\n'), "one line: {err}");
}

#[test]
fn bad_files_are_rejected_with_one_line_saying_why() {
    let good = recording_bytes(Meta::now("ns", None, "record"), &[(5, samples()[0])]);
    expect_bad(b"hello, not a recording", "not an MCAP file");
    expect_bad(&good[..good.len() / 2], "truncated");
    expect_bad(&good[..good.len() - 1], "truncated");
    // A foreign MCAP: valid, but someone else's.
    let mut w = mcap::Writer::new(Cursor::new(Vec::new())).expect("writer");
    let id = w
        .add_channel(0, "/camera", "raw", &BTreeMap::new())
        .expect("channel");
    let header = mcap::records::MessageHeader {
        channel_id: id,
        sequence: 1,
        log_time: 1,
        publish_time: 1,
    };
    w.write_to_known_channel(&header, b"x").expect("write");
    w.finish().expect("finish");
    expect_bad(
        &w.into_inner().into_inner(),
        "not a replan recording: no `replan.recording` metadata (its channels: /camera)",
    );
    // A recording of the version-1 layout.
    let mut w = mcap::Writer::new(Cursor::new(Vec::new())).expect("writer");
    w.write_metadata(&mcap::records::Metadata {
        name: "replan.recording".into(),
        metadata: Meta::now("ns", None, "record").to_map(),
    })
    .expect("meta");
    let schema = w
        .add_schema("replan::ObstacleSnapshot", WIRE_ENCODING, b"{}")
        .expect("schema");
    let mut m = BTreeMap::new();
    m.insert("size".to_string(), "1568".to_string());
    let id = w
        .add_channel(schema, "/raw/obstacles", WIRE_ENCODING, &m)
        .expect("channel");
    let header = mcap::records::MessageHeader {
        channel_id: id,
        sequence: 1,
        log_time: 1,
        publish_time: 1,
    };
    w.write_to_known_channel(&header, &[0u8; 1568])
        .expect("write");
    w.finish().expect("finish");
    expect_bad(
        &w.into_inner().into_inner(),
        "holds `replan::ObstacleSnapshot` (1568 B), this build reads `replan::ObstacleSnapshot.v2` (2600 B)",
    );
}

#[test]
fn metadata_survives_its_map_and_names_what_is_missing() {
    let meta = Meta::now("ns_b", None, "launch");
    assert_eq!(Meta::from_map(&meta.to_map()), Ok(meta.clone()));
    assert_eq!(meta.mono(meta.wall(12_345)), 12_345);
    let mut map = meta.to_map();
    map.remove("namespace");
    assert_eq!(
        Meta::from_map(&map),
        Err("metadata lacks `namespace`".into())
    );
    map.insert("namespace".into(), "x".into());
    map.insert("format".into(), "other".into());
    assert!(Meta::from_map(&map).unwrap_err().contains("format `other`"));
}

#[test]
fn topic_stats_count_gaps_and_restarts() {
    let mut s = TopicStats::default();
    for (seq, t) in [(0, 1), (1, 2), (4, 3), (0, 4), (1, 5)] {
        s.on(h(seq, t));
    }
    assert_eq!((s.received, s.missed, s.restarts), (5, 2, 1));
}
