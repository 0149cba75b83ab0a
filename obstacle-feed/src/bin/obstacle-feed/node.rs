//! The feed daemon: the only code here that touches iceoryx2, the clock and signals.
//!
//! One node `obstacle-feed`, one [`Topic<ObstacleSnapshot>`](node_runtime::transport::Topic)
//! `replan/<ns>/obstacles`, one WaitSet with an `attach_interval(period)` tick. The first
//! snapshot goes out right after "ready"; every tick moves the field one period (SPEC §6)
//! and publishes it (a static field is republished unchanged: the heartbeat). Returns
//! `Ok` on SIGINT/SIGTERM.

use std::time::{Duration, Instant};

use anyhow::Context;
use iceoryx2::prelude::*;
use ipc_types::ObstacleSnapshot;
use node_runtime::transport::{Svc, Topic, iceoryx_config, open_node};
use tracing::{debug, info, warn};

use obstacle_feed::ObstacleField;

use crate::args::{Args, FeedConfig};

/// How often the feed logs its progress at INFO.
const PROGRESS_EVERY: Duration = Duration::from_secs(10);

/// Runs the feed until SIGINT/SIGTERM. Errors: bad input (exit 2) or a start-up or runtime
/// failure (exit 1).
pub fn run(args: Args) -> anyhow::Result<()> {
    let FeedConfig {
        scenario,
        namespace,
        period,
        field,
        extra,
    } = FeedConfig::from_args(&args)?;
    let config = iceoryx_config(args.node.iox_prefix.as_deref()).context("iceoryx2 config")?;
    let node = open_node("obstacle-feed", &config).context("open the iceoryx2 node")?;
    let mut topic =
        Topic::<ObstacleSnapshot>::open(&node, &namespace).context("open the obstacles topic")?;
    let waitset = WaitSetBuilder::new()
        .create::<Svc>()
        .context("create the WaitSet")?;
    let tick = waitset
        .attach_interval(period)
        .context("attach the period tick")?;
    info!(
        scenario = %scenario.name,
        service = topic.service_name(),
        obstacles = field.current().len(),
        extra,
        dynamic = field.dynamics().is_some(),
        period_ms = period.as_secs_f64() * 1e3,
        seed = args.seed,
        "ready"
    );
    let mut feed = Feed {
        field,
        published: 0,
        send_errors: 0,
        last_progress: Instant::now(),
    };
    feed.publish(&mut topic);
    node_runtime::transport::serve(&waitset, |id| {
        if id.has_event_from(&tick) {
            feed.field.step();
            feed.publish(&mut topic);
        }
    })?;
    info!(published = feed.published, "stopping on signal");
    Ok(())
}

/// The moving field and the publishing counters.
struct Feed {
    field: ObstacleField,
    published: u64,
    send_errors: u64,
    last_progress: Instant,
}

impl Feed {
    /// Sends the current snapshot; a failed send is logged (WARN the first time) and counted.
    fn publish(&mut self, topic: &mut Topic<ObstacleSnapshot>) {
        let msg = self.field.snapshot(topic.next_header());
        match topic.send(&msg) {
            Ok(receivers) => {
                self.published += 1;
                debug!(
                    seq = msg.header.seq,
                    step = self.field.steps(),
                    count = msg.count,
                    receivers,
                    "snapshot"
                );
            }
            Err(e) => {
                self.send_errors += 1;
                if self.send_errors == 1 {
                    warn!("cannot publish a snapshot (logged once, then at DEBUG): {e}");
                } else {
                    debug!(errors = self.send_errors, "cannot publish a snapshot: {e}");
                }
            }
        }
        if self.last_progress.elapsed() >= PROGRESS_EVERY {
            self.last_progress = Instant::now();
            info!(
                published = self.published,
                send_errors = self.send_errors,
                subscribers = topic.subscriber_count(),
                "progress"
            );
        }
    }
}
