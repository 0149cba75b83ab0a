//! `replay`: publish a recording's obstacle snapshots and goals again, on their recorded
//! timing, so a fresh planner and simulator run against the recorded world.
//!
//! What is published: the raw wire bytes of every recorded `obstacles` and `goal` message
//! (not the paths and robot states: those are what the new build produces), in the order of
//! their recorded `header.stamp_ns`, message `i` at `start + (stamp_i - stamp_0) / speed`. Each
//! is published byte for byte except `header.stamp_ns` (bytes 8..16), which is replaced by
//! `CLOCK_MONOTONIC` at the moment of publishing: receivers judge freshness and latency by
//! the stamp against their own clock and reject stamps from the future, so the recorded stamps
//! (hours old, or from another boot) would be refused or read as stale. Sequence numbers are
//! kept, so a receiver sees the recorded sequence (and the recorded restarts).
//!
//! Before anything is published, every message is checked like a receiver would
//! ([`ipc_types::Message::validate`], stamps aside); a recorded message that fails is left
//! out and counted. Speeds far below 1 stretch the snapshot period past the receivers' stale
//! limit (3 periods), which they then report as stale.
//!
//! `hold_s`: after the last recorded snapshot, the last snapshot is published again every
//! recorded period (0.2 s for a static one) for that long, with the next sequence numbers: the
//! world frozen as it was last seen. This is not part of the recording, and off by default.

pub mod compare;

use std::time::Duration;

use anyhow::{Context, Result};
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{Goal, ObstacleSnapshot, PlannedPath, now_ns};
use node_runtime::BadInput;
use node_runtime::transport::{Inbox, Topic, iceoryx_config, open_node};
use serde::Serialize;

use crate::record::file::Recording;
use crate::record::wire::Msg;
use compare::Comparison;

/// How to replay.
#[derive(Debug, Clone)]
pub struct ReplayConfig {
    /// Publish into this namespace.
    pub namespace: String,
    /// The iceoryx2 prefix (domain); `None` = environment or default.
    pub prefix: Option<String>,
    /// Time factor (2 = twice as fast).
    pub speed: f64,
    /// Keep the last snapshot alive this long after the recording (s).
    pub hold_s: f64,
    /// Publish into `namespace` even though the file holds another.
    pub any_namespace: bool,
    /// Collect the new paths for a comparison, and wait this long after the last message.
    pub compare_tail: Option<Duration>,
}

/// What a replay published.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ReplayStats {
    /// Obstacle snapshots published from the recording.
    pub snapshots: u64,
    /// Goals published.
    pub goals: u64,
    /// Snapshots published by `hold_s` after the recording.
    pub held: u64,
    /// Recorded messages left out because they fail the receiver checks.
    pub skipped_invalid: u64,
    /// Seconds from the first to the last publish.
    pub elapsed_s: f64,
    /// Why the replay ended.
    pub ended: String,
}

/// The recorded messages to publish, in order, with their offsets from the first (ns).
pub fn schedule(rec: &Recording) -> Result<(Vec<(u64, Msg)>, u64), BadInput> {
    let mut items: Vec<Msg> = rec
        .messages
        .iter()
        .map(|m| m.msg)
        .filter(|m| matches!(m, Msg::Obstacles(_) | Msg::Goal(_)))
        .collect();
    let total = items.len();
    items.retain(|m| m.validate(u64::MAX).is_ok());
    let skipped = (total - items.len()) as u64;
    items.sort_by_key(|m| m.header().stamp_ns); // stable: equal stamps keep the file's order
    let Some(first) = items.first().map(|m| m.header().stamp_ns) else {
        return Err(BadInput::new(
            rec.path.display().to_string(),
            format!("holds no valid obstacle snapshot or goal to replay ({total} recorded)"),
        ));
    };
    Ok((
        items
            .into_iter()
            .map(|m| (m.header().stamp_ns - first, m))
            .collect(),
        skipped,
    ))
}

/// `Err` when the file was recorded in another namespace and `any_namespace` is off.
pub fn check_namespace(rec: &Recording, cfg: &ReplayConfig) -> Result<(), BadInput> {
    let held = &rec.meta.namespace;
    if held == &cfg.namespace || cfg.any_namespace {
        return Ok(());
    }
    Err(BadInput::new(
        rec.path.display().to_string(),
        format!(
            "holds namespace `{held}`, not `{}` (pass --namespace {held}, or --any-namespace to publish it into `{}`)",
            cfg.namespace, cfg.namespace
        ),
    ))
}

/// Publishes the schedule (checked first: a bad recording publishes nothing) and returns what
/// was published, with the comparison when `compare_tail` is set.
pub fn run(rec: &Recording, cfg: &ReplayConfig) -> Result<(ReplayStats, Option<Comparison>)> {
    check_namespace(rec, cfg)?;
    let (items, skipped) = schedule(rec)?;
    let config = iceoryx_config(cfg.prefix.as_deref()).context("iceoryx2 config")?;
    let node = open_node("replay", &config).context("open the replay node")?;
    let ns = cfg.namespace.as_str();
    let obstacles = Topic::<ObstacleSnapshot>::open(&node, ns).context("open obstacles")?;
    let goals = Topic::<Goal>::open(&node, ns).context("open goal")?;
    let paths = match cfg.compare_tail {
        Some(_) => Some(Inbox::<PlannedPath>::open(&node, ns).context("open path")?),
        None => None,
    };
    let waitset = WaitSetBuilder::new()
        .create::<ipc::Service>()
        .context("create waitset")?;
    let _heartbeat = waitset.attach_interval(Duration::from_secs(1))?;
    let _guard = match &paths {
        Some(p) => Some(waitset.attach_notification(p.listener())?),
        None => None,
    };
    let mut comparison = paths.as_ref().map(|_| Comparison::new(rec));
    let mut stats = ReplayStats {
        skipped_invalid: skipped,
        ..ReplayStats::default()
    };
    let start = now_ns();
    // Sleeps until `due` (CLOCK_MONOTONIC ns), draining the new paths; false on SIGINT/SIGTERM.
    let wait_until = |due: u64, comparison: &mut Option<Comparison>| -> Result<bool> {
        loop {
            let now = now_ns();
            if now >= due {
                return Ok(true);
            }
            let result = waitset
                .wait_and_process_once_with_timeout(
                    |_| {
                        if let (Some(p), Some(c)) = (&paths, comparison.as_mut()) {
                            p.drain(|m| c.observe(m));
                        }
                        CallbackProgression::Continue
                    },
                    Duration::from_nanos(due - now),
                )
                .context("wait")?;
            if result == WaitSetRunResult::TerminationRequest {
                return Ok(false);
            }
        }
    };
    let mut last_snapshot = None;
    let mut alive = true;
    for (offset, msg) in &items {
        let due = start + (*offset as f64 / cfg.speed) as u64;
        if !wait_until(due, &mut comparison)? {
            alive = false;
            break;
        }
        let stamp = now_ns();
        match *msg {
            Msg::Obstacles(mut m) => {
                if let Some(c) = comparison.as_mut() {
                    c.published(m.header, stamp);
                }
                m.header.stamp_ns = stamp;
                obstacles.send(&m).context("publish a snapshot")?;
                stats.snapshots += 1;
                last_snapshot = Some(m);
            }
            Msg::Goal(mut m) => {
                m.header.stamp_ns = stamp;
                goals.send(&m).context("publish a goal")?;
                stats.goals += 1;
            }
            _ => {}
        }
    }
    if let (true, Some(mut m)) = (alive && cfg.hold_s > 0.0, last_snapshot) {
        let period = if m.period_s > 0.0 { m.period_s } else { 0.2 };
        let end = now_ns() + (cfg.hold_s * 1e9) as u64;
        let mut due = now_ns() + (period * 1e9 / cfg.speed) as u64;
        while due <= end {
            if !wait_until(due, &mut comparison)? {
                alive = false;
                break;
            }
            m.header.seq += 1;
            m.header.stamp_ns = now_ns();
            obstacles.send(&m).context("publish a held snapshot")?;
            stats.held += 1;
            due += (period * 1e9 / cfg.speed) as u64;
        }
    }
    stats.elapsed_s = now_ns().saturating_sub(start) as f64 * 1e-9;
    if let (true, Some(tail)) = (alive, cfg.compare_tail) {
        alive = wait_until(now_ns() + tail.as_nanos() as u64, &mut comparison)?;
    }
    stats.ended = if alive {
        "end of recording"
    } else {
        "interrupted"
    }
    .into();
    Ok((stats, comparison))
}
