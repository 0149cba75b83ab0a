//! What a recording run counted, per topic and in all.

use std::path::PathBuf;

use ipc_types::Header;
use serde::Serialize;

use super::wire::Kind;

/// What was recorded of one topic.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct TopicStats {
    /// Messages received (and written).
    pub received: u64,
    /// Sequence numbers skipped (messages the publisher sent that the recorder did not get).
    pub missed: u64,
    /// Times the sequence restarted (a publisher restarted, or a second one appeared).
    pub restarts: u64,
    #[serde(skip)]
    last: Option<Header>,
}

impl TopicStats {
    pub(super) fn on(&mut self, h: Header) {
        self.received += 1;
        match self.last {
            Some(l) if h.seq > l.seq => self.missed += h.seq - l.seq - 1,
            Some(_) => self.restarts += 1,
            None => {}
        }
        self.last = Some(h);
    }
}

/// What a recording run did.
#[derive(Debug, Clone, Serialize)]
pub struct RecordStats {
    /// The file written.
    pub out: PathBuf,
    /// Per topic: obstacles, robot_state, path, goal.
    pub topics: [TopicStats; 4],
    /// Size of the file (bytes).
    pub bytes: u64,
    /// Seconds recorded.
    pub elapsed_s: f64,
    /// Why recording ended.
    pub ended: String,
}

impl RecordStats {
    /// One line: `obstacles 100 (0 missed), robot_state …, 1.2 MB in 20.0 s`.
    pub fn line(&self) -> String {
        let topics: Vec<String> = Kind::ALL
            .iter()
            .map(|k| {
                let t = &self.topics[*k as usize];
                format!(
                    "{} {} ({} missed, {} restarts)",
                    k.topic(),
                    t.received,
                    t.missed,
                    t.restarts
                )
            })
            .collect();
        format!(
            "{}: {}; {:.2} MB in {:.1} s ({})",
            self.out.display(),
            topics.join(", "),
            self.bytes as f64 / 1e6,
            self.elapsed_s,
            self.ended
        )
    }
}
