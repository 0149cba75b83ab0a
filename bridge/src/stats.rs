//! Counters per route, and the rejections of messages from Zenoh (logged once per kind).

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use ipc_types::MessageError;
use tracing::{info, warn};

/// Why a message from Zenoh was not published.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Rejection {
    /// The payload is not the type's size.
    #[error("{len} bytes, not the {size} of the message type")]
    WrongSize {
        /// Payload length.
        len: usize,
        /// The type's size.
        size: usize,
    },
    /// The receiver checks failed.
    #[error(transparent)]
    Invalid(MessageError),
}

impl Rejection {
    /// The counter name: `wrong_size` or the [`ipc_types::MessageErrorKind`] name.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::WrongSize { .. } => "wrong_size",
            Self::Invalid(e) => e.kind().name(),
        }
    }
}

/// Messages passed per route, rejections per kind, failures.
#[derive(Debug, Clone, Default)]
pub struct Stats {
    names: Vec<String>,
    passed: Vec<u64>,
    rejected: BTreeMap<&'static str, u64>,
    failures: u64,
    failure_logged: bool,
    logged_total: u64,
    last_log: Option<Instant>,
}

impl Stats {
    /// Zero counters for the routes named `names`.
    pub fn new(names: impl Iterator<Item = String>) -> Self {
        let names: Vec<String> = names.collect();
        Self {
            passed: vec![0; names.len()],
            names,
            ..Self::default()
        }
    }

    /// The name of route `i`.
    pub fn name(&self, i: usize) -> &str {
        &self.names[i]
    }

    /// Route `i` passed one message.
    pub fn passed(&mut self, i: usize) {
        self.passed[i] += 1;
    }

    /// Route `i` rejected one message: counted, logged (WARN) the first time of its kind.
    pub fn rejected(&mut self, i: usize, why: Rejection) {
        let count = self.rejected.entry(why.kind()).or_insert(0);
        *count += 1;
        if *count == 1 {
            warn!(
                topic = self.names[i],
                kind = why.kind(),
                "rejected a message from Zenoh: {why} (logged once per kind, counted)"
            );
        }
    }

    /// Route `i` failed to send (logged once).
    pub fn failed(&mut self, i: usize, why: &str) {
        self.failures += 1;
        if !self.failure_logged {
            self.failure_logged = true;
            warn!(topic = self.names[i], "{why} (logged once, counted)");
        }
    }

    /// Total rejections.
    pub fn rejected_total(&self) -> u64 {
        self.rejected.values().sum()
    }

    /// `topic=count ...`.
    pub fn line(&self) -> String {
        let mut parts: Vec<String> = self
            .names
            .iter()
            .zip(&self.passed)
            .map(|(n, c)| format!("{n}={c}"))
            .collect();
        if self.failures > 0 {
            parts.push(format!("send_failures={}", self.failures));
        }
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join(" ")
        }
    }

    /// `kind=count ...` of the rejections, `0` when none.
    pub fn rejected_line(&self) -> String {
        if self.rejected.is_empty() {
            return "0".into();
        }
        self.rejected
            .iter()
            .map(|(k, c)| format!("{k}={c}"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Logs the counters (INFO) at most once per `period`, and only when they changed.
    pub fn maybe_log(&mut self, what: &str, period: Duration) {
        let total = self.passed.iter().sum::<u64>() + self.rejected_total() + self.failures;
        let due = self.last_log.is_none_or(|t| t.elapsed() >= period);
        if due && total != self.logged_total {
            self.logged_total = total;
            self.last_log = Some(Instant::now());
            info!(
                counts = %self.line(),
                rejected = %self.rejected_line(),
                "{what}"
            );
        } else if self.last_log.is_none() {
            self.last_log = Some(Instant::now());
        }
    }
}
