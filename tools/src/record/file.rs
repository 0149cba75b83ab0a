//! Reading a recording back: [`open`] checks that a file is a complete MCAP recording of this
//! build's message layout and returns every raw message, decoded.
//!
//! Every way a file can be wrong is a [`BadInput`] naming the file (exit 2): not MCAP at all,
//! truncated or unfinished (no footer: the recorder was killed), corrupt, foreign (an MCAP
//! without the `replan.recording` metadata), of another recording format, or of another
//! message layout (a raw channel whose type name or size is not this build's, or a message
//! whose length is not its type's size).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::records::Record;
use node_runtime::BadInput;

use super::format::{METADATA_NAME, Meta, WIRE_ENCODING};
use super::wire::{Kind, Msg};

/// One message of a raw channel.
#[derive(Debug, Clone, Copy)]
pub struct Recorded {
    /// When the recorder received it (CLOCK_MONOTONIC ns of the recording machine).
    pub recv_ns: u64,
    /// The message, decoded from its wire bytes.
    pub msg: Msg,
}

/// A recording read back.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The file.
    pub path: PathBuf,
    /// Its `replan.recording` metadata.
    pub meta: Meta,
    /// Every raw message, in the order recorded.
    pub messages: Vec<Recorded>,
    /// Every channel's topic, sorted.
    pub channels: Vec<String>,
}

impl Recording {
    /// The messages of one topic.
    pub fn of(&self, kind: Kind) -> impl Iterator<Item = &Recorded> + '_ {
        self.messages.iter().filter(move |m| m.msg.kind() == kind)
    }

    /// How many messages of each topic (index = `Kind as usize`).
    pub fn counts(&self) -> [usize; 4] {
        let mut n = [0; 4];
        for m in &self.messages {
            n[m.msg.kind() as usize] += 1;
        }
        n
    }
}

/// Reads and checks `path`.
pub fn open(path: &Path) -> Result<Recording, BadInput> {
    let buf = std::fs::read(path)
        .map_err(|e| BadInput::new(path.display().to_string(), format!("cannot read: {e}")))?;
    parse(path, &buf)
}

/// Checks the bytes `buf` of the file `path`.
pub fn parse(path: &Path, buf: &[u8]) -> Result<Recording, BadInput> {
    let what = path.display().to_string();
    let bad = |why: String| BadInput::new(what.clone(), why);
    if !buf.starts_with(mcap::MAGIC) {
        return Err(bad(
            "not an MCAP file (it does not start with the MCAP magic)".into(),
        ));
    }
    if let Err(e) = mcap::read::footer(buf) {
        return Err(bad(format!(
            "truncated or unfinished MCAP file ({e}): its footer is missing, was the recorder killed?"
        )));
    }
    let mut meta_map = None;
    let mut channels: BTreeMap<u16, Arc<mcap::Channel<'static>>> = BTreeMap::new();
    if let Some(summary) =
        mcap::Summary::read(buf).map_err(|e| bad(format!("corrupt MCAP summary: {e}")))?
    {
        channels.extend(summary.channels.iter().map(|(k, v)| (*k, Arc::clone(v))));
    }
    let reader =
        mcap::read::LinearReader::new(buf).map_err(|e| bad(format!("corrupt MCAP: {e}")))?;
    for record in reader {
        match record.map_err(|e| bad(format!("corrupt MCAP: {e}")))? {
            Record::Metadata(m) if m.name == METADATA_NAME => meta_map = Some(m.metadata),
            _ => {}
        }
    }
    let topics = |channels: &BTreeMap<u16, Arc<mcap::Channel<'static>>>| {
        let mut t: Vec<String> = channels.values().map(|c| c.topic.clone()).collect();
        t.sort();
        t
    };
    let Some(meta_map) = meta_map else {
        let list = topics(&channels);
        return Err(bad(format!(
            "not a replan recording: no `{METADATA_NAME}` metadata (its channels: {})",
            if list.is_empty() {
                "none".to_string()
            } else {
                list.join(", ")
            }
        )));
    };
    let meta = Meta::from_map(&meta_map)
        .map_err(|e| bad(format!("not a recording this build reads: {e}")))?;
    let mut kinds = BTreeMap::new();
    for (id, c) in &channels {
        if let Some(kind) = raw_kind(c).map_err(&bad)? {
            kinds.insert(*id, kind);
        }
    }
    let stream = mcap::MessageStream::new(buf).map_err(|e| bad(format!("corrupt MCAP: {e}")))?;
    let mut messages = Vec::new();
    for m in stream {
        let m = m.map_err(|e| bad(format!("corrupt MCAP: {e}")))?;
        let kind = match kinds.get(&m.channel.id) {
            Some(k) => *k,
            None => match raw_kind(&m.channel).map_err(&bad)? {
                Some(k) => {
                    channels.insert(m.channel.id, Arc::clone(&m.channel));
                    *kinds.entry(m.channel.id).or_insert(k)
                }
                None => continue,
            },
        };
        let msg = Msg::from_bytes(kind, &m.data).ok_or_else(|| {
            bad(format!(
                "message {} on {} is {} bytes, `{}` is {} bytes: recorded with another message layout",
                m.sequence, m.channel.topic, m.data.len(), kind.type_name(), kind.size()
            ))
        })?;
        messages.push(Recorded {
            recv_ns: meta.mono(m.log_time),
            msg,
        });
    }
    Ok(Recording {
        path: path.to_path_buf(),
        meta,
        messages,
        channels: topics(&channels),
    })
}

/// The kind of a raw channel (`None` for other channels); `Err` when it is a raw channel of
/// another layout.
fn raw_kind(c: &mcap::Channel<'_>) -> Result<Option<Kind>, String> {
    let Some(topic) = c.topic.strip_prefix("/raw/") else {
        return Ok(None);
    };
    let Some(kind) = Kind::from_topic(topic) else {
        return Err(format!("unknown raw channel {}", c.topic));
    };
    if c.message_encoding != WIRE_ENCODING {
        return Err(format!(
            "{} has message encoding `{}`, not `{WIRE_ENCODING}`",
            c.topic, c.message_encoding
        ));
    }
    let recorded = c.schema.as_ref().map_or("(no schema)", |s| s.name.as_str());
    let size = c.metadata.get("size").map_or("?", String::as_str);
    if recorded != kind.type_name() || size != kind.size().to_string() {
        return Err(format!(
            "{} holds `{recorded}` ({size} B), this build reads `{}` ({} B): recorded with another message layout",
            c.topic,
            kind.type_name(),
            kind.size()
        ));
    }
    Ok(Some(kind))
}
