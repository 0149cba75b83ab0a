//! The recording format: channel names, encodings, and the `replan.recording` metadata record.
//!
//! A recording is one MCAP file (zstd chunks, with summary and indexes) holding, per topic
//! `obstacles`, `robot_state`, `path` and `goal`:
//!
//! | channel | message encoding | schema (encoding, name) | what |
//! |---|---|---|---|
//! | `/raw/<topic>` | `replan.wire` | `replan.wire`, the iceoryx2 type name (e.g. `replan::ObstacleSnapshot.v2`) | the message's wire bytes, exactly as received (size = the type's size) |
//! | `/<topic>` | `json` | `jsonschema`, `replan.<Type>` | every field as a plain JSON object ([`super::json`]) |
//!
//! plus the `/viz/*` channels in Foxglove's schemas ([`super::foxglove`]). The raw channels'
//! schema data is a small JSON object `{type_name, size, align, byte_order, stamp_offset,
//! layout}`; the channel metadata repeats `type_name` and `size` and names the service.
//!
//! Times: an MCAP message's `log_time` is when the recorder received it and its
//! `publish_time` is the message's `header.stamp_ns`, both `CLOCK_MONOTONIC` shifted by the
//! metadata's `realtime_offset_ns` (`CLOCK_REALTIME - CLOCK_MONOTONIC` when recording began),
//! so Foxglove shows wall-clock times while the spacing stays monotonic. The raw bytes keep
//! the original monotonic stamps.

use std::collections::BTreeMap;
use std::time::{SystemTime, UNIX_EPOCH};

use ipc_types::now_ns;

use super::wire::Kind;

/// Name of the metadata record every recording holds.
pub const METADATA_NAME: &str = "replan.recording";
/// Value of its `format` key.
pub const FORMAT: &str = "replan.recording.v1";
/// Message (and schema) encoding of the raw channels.
pub const WIRE_ENCODING: &str = "replan.wire";

/// The raw channel of a topic, e.g. `/raw/obstacles`.
pub fn raw_channel(kind: Kind) -> String {
    format!("/raw/{}", kind.topic())
}

/// The JSON channel of a topic, e.g. `/obstacles`.
pub fn json_channel(kind: Kind) -> String {
    format!("/{}", kind.topic())
}

/// The schema data of a raw channel.
pub fn wire_schema(kind: Kind) -> String {
    serde_json::json!({
        "type_name": kind.type_name(),
        "size": kind.size(),
        "align": 8,
        "byte_order": "little",
        "stamp_offset": 8,
        "layout": format!("#[repr(C)], see the //! docs of ipc-types/src/{}.rs", module(kind)),
    })
    .to_string()
}

fn module(kind: Kind) -> &'static str {
    match kind {
        Kind::Obstacles => "obstacles",
        Kind::RobotState => "robot_state",
        Kind::Path => "path",
        Kind::Goal => "goal",
    }
}

/// What the `replan.recording` metadata record says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Meta {
    /// The namespace recorded.
    pub namespace: String,
    /// The iceoryx2 prefix (domain) recorded, if one was given.
    pub iox_prefix: Option<String>,
    /// Who recorded: `record`, `launch` or `soak`.
    pub source: String,
    /// The scenario file of the run, when the recorder knew it.
    pub scenario: Option<String>,
    /// `CLOCK_REALTIME - CLOCK_MONOTONIC` (ns) when recording began.
    pub realtime_offset_ns: i64,
    /// `CLOCK_MONOTONIC` (ns) when recording began.
    pub started_ns: u64,
}

impl Meta {
    /// Metadata for a recording of `namespace` starting now.
    pub fn now(namespace: &str, iox_prefix: Option<&str>, source: &str) -> Self {
        let mono = now_ns();
        let real = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as i128);
        Self {
            namespace: namespace.to_string(),
            iox_prefix: iox_prefix.map(str::to_string),
            source: source.to_string(),
            scenario: None,
            realtime_offset_ns: (real - mono as i128).clamp(0, i64::MAX as i128) as i64,
            started_ns: mono,
        }
    }

    /// A monotonic time shifted to wall-clock time.
    pub fn wall(&self, mono_ns: u64) -> u64 {
        (i128::from(mono_ns) + i128::from(self.realtime_offset_ns)).clamp(0, u64::MAX as i128)
            as u64
    }

    /// A wall-clock time of this recording shifted back to `CLOCK_MONOTONIC`.
    pub fn mono(&self, wall_ns: u64) -> u64 {
        (i128::from(wall_ns) - i128::from(self.realtime_offset_ns)).clamp(0, u64::MAX as i128)
            as u64
    }

    /// The metadata record's key-value map.
    pub fn to_map(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("format".into(), FORMAT.into());
        m.insert("namespace".into(), self.namespace.clone());
        m.insert(
            "iox_prefix".into(),
            self.iox_prefix.clone().unwrap_or_default(),
        );
        m.insert("source".into(), self.source.clone());
        m.insert("scenario".into(), self.scenario.clone().unwrap_or_default());
        m.insert(
            "realtime_offset_ns".into(),
            self.realtime_offset_ns.to_string(),
        );
        m.insert("started_ns".into(), self.started_ns.to_string());
        for kind in Kind::ALL {
            m.insert(format!("type.{}", kind.topic()), kind.type_name().into());
        }
        m
    }

    /// Reads the map back; `Err` names the missing or malformed key.
    pub fn from_map(m: &BTreeMap<String, String>) -> Result<Self, String> {
        let get = |k: &str| m.get(k).ok_or_else(|| format!("metadata lacks `{k}`"));
        let format = get("format")?;
        if format != FORMAT {
            return Err(format!("format `{format}`, this build reads `{FORMAT}`"));
        }
        let opt = |k: &str| m.get(k).filter(|v| !v.is_empty()).cloned();
        let number = |k: &str| -> Result<i128, String> {
            get(k)?
                .parse::<i128>()
                .map_err(|_| format!("metadata `{k}` = `{}` is not an integer", m[k]))
        };
        Ok(Self {
            namespace: get("namespace")?.clone(),
            iox_prefix: opt("iox_prefix"),
            source: get("source")?.clone(),
            scenario: opt("scenario"),
            realtime_offset_ns: i64::try_from(number("realtime_offset_ns")?)
                .map_err(|_| "metadata `realtime_offset_ns` is out of range".to_string())?,
            started_ns: u64::try_from(number("started_ns")?)
                .map_err(|_| "metadata `started_ns` is out of range".to_string())?,
        })
    }
}
