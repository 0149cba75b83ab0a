//! The iceoryx2 plumbing every process shares, so none of them repeats it.
//!
//! - [`iceoryx_config`]: an iceoryx2 `Config` with a chosen `global.prefix` (the *domain*:
//!   processes with different prefixes never see each other). Precedence: the argument, then
//!   the environment variable [`PREFIX_ENV`] (`REPLAN_IOX2_PREFIX`), then iceoryx2's default
//!   `iox2_`. It starts from `Config::default()`, not from a config file found on disk.
//! - [`open_node`]: a node with SIGINT/SIGTERM handling installed at once (so
//!   `WaitSet::wait_and_process*` returns `Interrupt`/`TerminationRequest` instead of the
//!   process dying) and dead nodes of earlier crashed runs cleaned up.
//! - [`Topic<T>`]: publisher side, [`Inbox<T>`]: subscriber side, of one topic.
//!
//! # The event-notification convention (for every language)
//!
//! Each topic `replan/<ns>/<topic>` is two iceoryx2 services with the same name:
//! a publish-subscribe service carrying `T` and an event service. A publisher sends the
//! sample, then notifies the event service with event id [`EVENT_NEW_SAMPLE`] (1). The event
//! service announces a dead publisher's cleanup with [`EVENT_PUBLISHER_DEAD`] (2, its
//! `notifier_dead_event`). A subscriber attaches the event `Listener` to a `WaitSet`, and on
//! every wake drains the listener (`try_wait`) *first*, then every sample, keeping the newest:
//! a listener left undrained wakes the WaitSet again at once (100 % CPU).
//!
//! Both sides create the services with `open_or_create` and the same settings, so any
//! process may start first. A C/C++ process must request the same (or smaller) limits:
//!
//! | publish-subscribe | value | event | value |
//! |---|---|---|---|
//! | `history_size` | 1 ([`HISTORY_SIZE`]) | `max_notifiers` | 4 |
//! | `subscriber_max_buffer_size` | 2 ([`SUBSCRIBER_BUFFER`]) | `max_listeners` | 8 |
//! | `enable_safe_overflow` | true | `max_nodes` | 16 |
//! | `max_publishers` | 4 ([`MAX_PUBLISHERS`]) | `notifier_dead_event` | 2 |
//! | `max_subscribers` | 8 ([`MAX_SUBSCRIBERS`]) | event ids used | 1, 2 |
//! | `max_nodes` | 16 ([`MAX_NODES`]) | | |
//!
//! History: a subscriber that joins late gets the last sample, but iceoryx2 delivers history
//! from the *publisher's* side, when the publisher next sends or updates its connections.
//! A publisher that sends rarely (the goal) should call [`Topic::refresh`] on its own tick;
//! it delivers the history and wakes the new subscriber when the set of subscribers changed.
//!
//! ```no_run
//! use core::time::Duration;
//! use iceoryx2::prelude::*;
//! use node_runtime::transport::{Inbox, iceoryx_config, open_node};
//! use ipc_types::ObstacleSnapshot;
//!
//! # fn main() -> Result<(), Box<dyn core::error::Error>> {
//! let node = open_node("planner", &iceoryx_config(None)?)?;
//! let obstacles = Inbox::<ObstacleSnapshot>::open(&node, "default")?;
//! let waitset = WaitSetBuilder::new().create::<ipc::Service>()?;
//! let guard = waitset.attach_deadline(obstacles.listener(), Duration::from_millis(400))?;
//! let result = waitset.wait_and_process(|id| {
//!     if id.has_event_from(&guard) {
//!         if let Some(snapshot) = obstacles.drain_latest() { /* validate, plan */ }
//!     } else if id.has_missed_deadline(&guard) {
//!         node.try_cleanup_dead_nodes(); // the feed is late: maybe it died
//!     }
//!     CallbackProgression::Continue
//! })?; // Ok(Interrupt | TerminationRequest) on SIGINT/SIGTERM
//! # Ok(())
//! # }
//! ```

mod inbox;
mod topic;

#[cfg(test)]
mod tests;

use core::time::Duration;

use iceoryx2::config::Config;
use iceoryx2::node::NodeCreationFailure;
use iceoryx2::prelude::*;
use iceoryx2::service::service_name::ServiceNameError as IoxServiceNameError;

pub use inbox::Inbox;
pub use topic::{Topic, TopicSendError};

use ipc_types::ServiceNameError;

/// The iceoryx2 service flavour of the whole system: inter-process, ports not `Send`.
pub type Svc = ipc::Service;

/// Environment variable overriding the iceoryx2 `global.prefix` (the domain).
pub const PREFIX_ENV: &str = "REPLAN_IOX2_PREFIX";
// The service settings are part of the wire contract (a C or Python peer needs them too), so
// they live with the service names in `ipc_types::service`.
pub use ipc_types::service::{
    ENABLE_SAFE_OVERFLOW, EVENT_NEW_SAMPLE, EVENT_PUBLISHER_DEAD, HISTORY_SIZE, MAX_NODES,
    MAX_PUBLISHERS, MAX_SUBSCRIBERS, SUBSCRIBER_BUFFER,
};

/// Attempts to create a port when the service is full of (probably dead) ports.
const PORT_ATTEMPTS: usize = 4;
/// How long one dead-node cleanup may wait for another process cleaning the same node.
const CLEANUP_TIMEOUT: Duration = Duration::from_millis(10);

/// Why no node could be opened.
#[derive(Debug, thiserror::Error)]
pub enum NodeOpenError {
    /// The iceoryx2 `global.prefix` is not a valid file name.
    #[error("invalid iceoryx2 prefix `{0}` (must be a valid file name)")]
    Prefix(String),
    /// The node name is not a valid iceoryx2 node name.
    #[error("invalid node name `{name}`: {source}")]
    Name {
        /// The name.
        name: String,
        /// iceoryx2's reason.
        source: SemanticStringError,
    },
    /// iceoryx2 could not create the node.
    #[error("cannot create node `{name}`: {source}")]
    Create {
        /// The name.
        name: String,
        /// iceoryx2's reason.
        source: NodeCreationFailure,
    },
    /// SIGINT or SIGTERM arrived while starting up.
    #[error("termination requested while creating node `{0}`")]
    Terminated(String),
}

/// Why a [`Topic`] or an [`Inbox`] could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum TopicOpenError {
    /// The namespace (or topic) is invalid.
    #[error(transparent)]
    Name(#[from] ServiceNameError),
    /// iceoryx2 rejected the service name.
    #[error("invalid iceoryx2 service name `{service}`: {source}")]
    ServiceName {
        /// The service name.
        service: String,
        /// iceoryx2's reason.
        source: IoxServiceNameError,
    },
    /// The publish-subscribe or event service could not be opened or created.
    #[error("cannot open the {pattern} service `{service}`: {reason}")]
    Service {
        /// `publish-subscribe` or `event`.
        pattern: &'static str,
        /// The service name.
        service: String,
        /// iceoryx2's error, e.g. `IncompatibleTypes` or `DoesNotSupportRequestedAmountOfPublishers`.
        reason: String,
    },
    /// A port (publisher, subscriber, notifier, listener) could not be created.
    #[error("cannot create a {port} on `{service}`: {reason}")]
    Port {
        /// `publisher`, `subscriber`, `notifier` or `listener`.
        port: &'static str,
        /// The service name.
        service: String,
        /// iceoryx2's error, e.g. `ExceedsMaxSupportedPublishers` (after cleanup and retries).
        reason: String,
    },
}

/// An iceoryx2 `Config` whose `global.prefix` is `prefix`, else `$REPLAN_IOX2_PREFIX`, else
/// iceoryx2's default. Everything else is `Config::default()`.
pub fn iceoryx_config(prefix: Option<&str>) -> Result<Config, NodeOpenError> {
    let mut config = Config::default();
    let from_env = std::env::var(PREFIX_ENV).ok().filter(|p| !p.is_empty());
    if let Some(prefix) = prefix.map(str::to_owned).or(from_env) {
        config.global.prefix =
            FileName::new(prefix.as_bytes()).map_err(|_| NodeOpenError::Prefix(prefix.clone()))?;
    }
    Ok(config)
}

/// A name no other process uses: `<tag>_<pid>_<counter>` (a namespace, a directory, or with
/// a trailing `_` an iceoryx2 prefix: tests and tools get a domain each).
pub fn unique_name(tag: &str) -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tag: String = tag
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '_')
        .take(24)
        .collect();
    format!("{tag}_{}_{n}", std::process::id())
}

/// A throwaway iceoryx2 domain (a test, one `hop` run): a [`unique_name`] prefix.
///
/// iceoryx2 0.10 keeps one 16-byte global-management segment per prefix in `/dev/shm`
/// (`<prefix>…_node.0_10_0.global_mgmt`) after every node is gone; dropping the domain
/// removes it, so runs leave nothing behind. Declare it *before* the nodes (it must be
/// dropped after them) and drop it only when no process uses the prefix any more.
pub struct PrivateDomain {
    prefix: String,
    config: Config,
}

impl PrivateDomain {
    /// A new domain named after `tag`.
    pub fn new(tag: &str) -> Result<Self, NodeOpenError> {
        let prefix = format!("{}_", unique_name(tag));
        let config = iceoryx_config(Some(&prefix))?;
        Ok(Self { prefix, config })
    }

    /// The config to create nodes with.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The prefix, e.g. for `REPLAN_IOX2_PREFIX` of child processes.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }
}

impl Drop for PrivateDomain {
    fn drop(&mut self) {
        // SAFETY: the prefix is unique to this process (pid + counter) and, per the type's
        // contract, no node of the domain is alive any more.
        let _ = unsafe { iceoryx2::testing::remove_global_mgmt_segment::<Svc>(&self.config) };
    }
}

/// Creates node `name` with SIGINT/SIGTERM handling installed now, then removes the
/// resources of dead nodes left by earlier runs (`try_cleanup_dead_nodes`).
pub fn open_node(name: &str, config: &Config) -> Result<Node<Svc>, NodeOpenError> {
    let node_name = NodeName::new(name).map_err(|source| NodeOpenError::Name {
        name: name.to_owned(),
        source,
    })?;
    let node = NodeBuilder::new()
        .name(&node_name)
        .config(config)
        .signal_handling_mode(SignalHandlingMode::HandleTerminationRequests)
        .create::<Svc>()
        .map_err(|source| NodeOpenError::Create {
            name: name.to_owned(),
            source,
        })?;
    // iceoryx2 installs its SIGINT/SIGTERM handlers lazily, on the first wait; a zero wait
    // installs them now (and reports a signal that already arrived).
    if node.wait(Duration::ZERO).is_err() {
        return Err(NodeOpenError::Terminated(name.to_owned()));
    }
    node.try_cleanup_dead_nodes();
    Ok(node)
}

/// Why [`serve`] ended other than on a signal.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The WaitSet failed.
    #[error("wait in the WaitSet: {0:?}")]
    Wait(iceoryx2::waitset::WaitSetRunError),
    /// The WaitSet stopped for another reason than a signal.
    #[error("the WaitSet stopped unexpectedly: {0:?}")]
    Stopped(iceoryx2::waitset::WaitSetRunResult),
}

/// A daemon's event loop: runs `on_event` for every wake of `waitset` until SIGINT or
/// SIGTERM (`Ok`). `epoll_wait` also fails with EINTR when the process is stopped and
/// continued (SIGSTOP/SIGTSTP, then SIGCONT), which iceoryx2 reports as `Interrupt`: the loop
/// waits again. A real SIGINT/SIGTERM is still pending then, and the next call returns
/// `TerminationRequest`.
pub fn serve<F>(waitset: &WaitSet<Svc>, mut on_event: F) -> Result<(), ServeError>
where
    F: FnMut(WaitSetAttachmentId<Svc>),
{
    use iceoryx2::waitset::WaitSetRunResult;
    loop {
        let result = waitset
            .wait_and_process(|id| {
                on_event(id);
                CallbackProgression::Continue
            })
            .map_err(ServeError::Wait)?;
        match result {
            WaitSetRunResult::Interrupt => continue,
            WaitSetRunResult::TerminationRequest => return Ok(()),
            other => return Err(ServeError::Stopped(other)),
        }
    }
}

/// Runs `create` until it succeeds or fails with something other than `is_full`, cleaning
/// up dead nodes between attempts (the restart race of the iceoryx2 FAQ).
fn retry_when_full<R, E>(
    cleanup: impl Fn(),
    is_full: impl Fn(&E) -> bool,
    mut create: impl FnMut() -> Result<R, E>,
) -> Result<R, E> {
    let mut result = create();
    for _ in 1..PORT_ATTEMPTS {
        match &result {
            Err(e) if is_full(e) => {
                cleanup();
                result = create();
            }
            _ => break,
        }
    }
    result
}
