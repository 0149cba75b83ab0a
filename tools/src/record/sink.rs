//! Writing a recording: [`Sink`] owns the MCAP writer, declares every channel up front and
//! writes each received message to its raw, JSON and (for valid messages) Foxglove channels.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use anyhow::{Context, Result};
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};

use super::format::{METADATA_NAME, Meta, WIRE_ENCODING, json_channel, raw_channel, wire_schema};
use super::foxglove::{self, POSE_IN_FRAME_SCHEMA, SCENE_UPDATE_SCHEMA};
use super::wire::{Kind, Msg};
use super::{json, schema};

/// The Foxglove channels.
const VIZ_ROBOT_POSE: &str = "/viz/robot_pose";
const VIZ_ROBOT: &str = "/viz/robot";
const VIZ_OBSTACLES: &str = "/viz/obstacles";
const VIZ_PATH: &str = "/viz/path";

/// Channel ids of one recording.
struct Channels {
    raw: [u16; 4],
    json: [u16; 4],
    pose: u16,
    robot: u16,
    obstacles: u16,
    path: u16,
}

/// An open recording.
pub struct Sink<W: Write + Seek> {
    writer: Writer<W>,
    channels: Channels,
    sequence: BTreeMap<u16, u32>,
    meta: Meta,
    /// Messages written per topic (index = `Kind as usize`).
    pub written: [u64; 4],
}

impl Sink<BufWriter<File>> {
    /// Creates (or truncates) `path` and writes the header, channels and metadata.
    pub fn create(path: &Path, meta: Meta) -> Result<Self> {
        let file = File::create(path).with_context(|| format!("create {}", path.display()))?;
        Sink::new(BufWriter::new(file), meta)
    }
}

impl<W: Write + Seek> Sink<W> {
    /// A recording written to `w`: zstd chunks compressed on the writing thread.
    pub fn new(w: W, meta: Meta) -> Result<Self> {
        let options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .compression_threads(0)
            .profile("");
        let mut writer = options.create(w).context("start the MCAP file")?;
        let scene = writer.add_schema(
            "foxglove.SceneUpdate",
            "jsonschema",
            SCENE_UPDATE_SCHEMA.as_bytes(),
        )?;
        let pose = writer.add_schema(
            "foxglove.PoseInFrame",
            "jsonschema",
            POSE_IN_FRAME_SCHEMA.as_bytes(),
        )?;
        let none = BTreeMap::new();
        let mut raw = [0; 4];
        let mut json_ids = [0; 4];
        for kind in Kind::ALL {
            let i = kind as usize;
            let wire = writer.add_schema(
                kind.type_name(),
                WIRE_ENCODING,
                wire_schema(kind).as_bytes(),
            )?;
            let mut m = BTreeMap::new();
            m.insert("type_name".to_string(), kind.type_name().to_string());
            m.insert("size".to_string(), kind.size().to_string());
            m.insert(
                "service".to_string(),
                format!("replan/{}/{}", meta.namespace, kind.topic()),
            );
            raw[i] = writer.add_channel(wire, &raw_channel(kind), WIRE_ENCODING, &m)?;
            let text = serde_json::to_vec(&schema::schema(kind))?;
            let id = writer.add_schema(schema::schema_name(kind), "jsonschema", &text)?;
            json_ids[i] = writer.add_channel(id, &json_channel(kind), "json", &none)?;
        }
        let channels = Channels {
            raw,
            json: json_ids,
            pose: writer.add_channel(pose, VIZ_ROBOT_POSE, "json", &none)?,
            robot: writer.add_channel(scene, VIZ_ROBOT, "json", &none)?,
            obstacles: writer.add_channel(scene, VIZ_OBSTACLES, "json", &none)?,
            path: writer.add_channel(scene, VIZ_PATH, "json", &none)?,
        };
        writer.write_metadata(&mcap::records::Metadata {
            name: METADATA_NAME.to_string(),
            metadata: meta.to_map(),
        })?;
        Ok(Self {
            writer,
            channels,
            sequence: BTreeMap::new(),
            meta,
            written: [0; 4],
        })
    }

    /// The recording's metadata.
    pub fn meta(&self) -> &Meta {
        &self.meta
    }

    fn put(&mut self, channel: u16, recv_ns: u64, stamp_ns: u64, data: &[u8]) -> Result<()> {
        let sequence = self.sequence.entry(channel).or_insert(0);
        *sequence = sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id: channel,
            sequence: *sequence,
            log_time: self.meta.wall(recv_ns),
            publish_time: self.meta.wall(stamp_ns),
        };
        self.writer
            .write_to_known_channel(&header, data)
            .context("write an MCAP message")
    }

    /// Writes `msg`, received at `recv_ns` (CLOCK_MONOTONIC): its wire bytes and its JSON
    /// object always, its Foxglove drawing only when it passes the receiver checks (a drawing
    /// of a NaN is no drawing).
    pub fn write(&mut self, recv_ns: u64, msg: &Msg) -> Result<()> {
        let kind = msg.kind();
        let i = kind as usize;
        let stamp = msg.header().stamp_ns;
        self.put(self.channels.raw[i], recv_ns, stamp, msg.bytes())?;
        let text = serde_json::to_vec(&json::encode(msg))?;
        self.put(self.channels.json[i], recv_ns, stamp, &text)?;
        self.written[i] += 1;
        if msg.validate(u64::MAX).is_err() {
            return Ok(());
        }
        let wall = self.meta.wall(stamp);
        let c = &self.channels;
        let viz: Vec<(u16, serde_json::Value)> = match msg {
            Msg::Obstacles(m) => vec![(c.obstacles, foxglove::obstacles_scene(m, wall))],
            Msg::Path(m) => vec![(c.path, foxglove::path_scene(m, wall))],
            Msg::RobotState(m) => vec![
                (c.pose, foxglove::robot_pose(m, wall)),
                (c.robot, foxglove::robot_scene(m, wall)),
            ],
            Msg::Goal(_) => Vec::new(),
        };
        for (channel, value) in viz {
            let text = serde_json::to_vec(&value)?;
            self.put(channel, recv_ns, stamp, &text)?;
        }
        Ok(())
    }

    /// Writes the summary, the footer and flushes; the file is complete afterwards.
    pub fn finish(mut self) -> Result<W> {
        self.writer.finish().context("finish the MCAP file")?;
        let mut inner = self.writer.into_inner();
        inner.flush().context("flush the MCAP file")?;
        Ok(inner)
    }
}
