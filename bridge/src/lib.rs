//! The bridge: chosen topics of a namespace mirrored between this host's iceoryx2 domain and
//! Zenoh, so the planner can run on another host than the robot's controller.
//!
//! - **Export** (`--export obstacles,path`): the bridge subscribes to the topic in its
//!   iceoryx2 domain like any daemon (an [`Inbox`], woken by the topic's event service) and
//!   puts every sample's exact wire bytes on the Zenoh key `replan/<ns>/<topic>` (the iceoryx2
//!   service name). When a Zenoh subscriber appears for a key (the other bridge started or
//!   reconnected), the last sample is put again, so a rare message (a goal) is not lost.
//! - **Import** (`--import robot_state,goal`): the bridge subscribes to the key on Zenoh and
//!   publishes every message into its domain with a [`Topic`] (loan, write, send, notify with
//!   `EVENT_NEW_SAMPLE`), exactly as a local publisher would. Before that a message is checked
//!   like any IPC message: its length must be the type's size, and
//!   [`ipc_types::Message::validate`] must pass. A rejected message is counted per kind
//!   (`wrong_size` or a [`ipc_types::MessageErrorKind`] name), logged once per kind, and
//!   nothing is published. With `--restamp`, `header.stamp_ns` is replaced by this host's
//!   `CLOCK_MONOTONIC` at arrival first (two hosts do not share a monotonic clock).
//! - **No loops**: a topic is either exported or imported by one bridge, never both (a
//!   flag error), so what a bridge publishes into its domain never reaches its own exports.
//!   Run one exporting bridge per topic and domain.
//!
//! Zenoh: peer mode, TCP only, one explicit link (`--listen` on one side, `--connect` on the
//! other, retried every ≤ 1 s), multicast scouting off (nothing is sent to an address that
//! was not named; gossip only travels over the links there are). Puts are `express` (no batching) with congestion control
//! `Drop` (a real-time stream: the next message supersedes a dropped one).
//!
//! Threads: iceoryx2 ports are not `Send`, so the export side (the main thread: a `WaitSet`
//! over the exported inboxes) and the import side (a thread with its own node, fed by the
//! Zenoh subscriber callbacks through a channel) each own their ports.

pub mod args;
pub mod peer;
mod stats;

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow};
use iceoryx2::port::listener::Listener;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{Goal, Message, ObstacleSnapshot, PlannedPath, RobotState, now_ns};
use node_runtime::transport::{Inbox, Svc, Topic, iceoryx_config, open_node};
use node_runtime::{BadInput, TopicOpenError, TopicSendError};
use tools::record::wire::{Kind, Msg};
use tracing::{debug, info, warn};
use zenoh::Wait;
use zenoh::qos::CongestionControl;

pub use args::{Args, Route};
pub use stats::{Rejection, Stats};

/// The iceoryx2 node name of the export side (the import side is `bridge-import`).
pub const NODE_NAME: &str = "bridge";
/// How often the export side checks for new Zenoh subscribers, the import side refreshes its
/// topics' history for new iceoryx2 subscribers.
const TICK: Duration = Duration::from_millis(100);
/// How often the counters are logged (INFO) when they changed.
const SUMMARY_PERIOD: Duration = Duration::from_secs(10);
/// Messages from Zenoh waiting for the import thread; more are dropped (and counted): the
/// next message of a topic supersedes a dropped one, and memory stays bounded.
const IMPORT_QUEUE: usize = 256;
/// Longest wait between two attempts to reach the `--connect` endpoint.
pub const RETRY_MAX_MS: u64 = 1000;

/// The Zenoh key of a route: its iceoryx2 service name, `replan/<ns>/<topic>`.
pub fn key(route: &Route<'_>) -> String {
    format!("replan/{}/{}", route.namespace, route.kind.topic())
}

/// A Zenoh configuration: peer mode, `listen` or `connect` on one TCP endpoint, no scouting.
pub fn zenoh_config(listen: Option<&str>, connect: Option<&str>) -> Result<zenoh::Config> {
    let mut c = zenoh::Config::default();
    let set = |c: &mut zenoh::Config, k: &str, v: String| {
        c.insert_json5(k, &v)
            .map_err(|e| anyhow!("zenoh config {k} = {v}: {e}"))
    };
    let list = |e: Option<&str>| match e {
        Some(e) => format!("[\"{e}\"]"),
        None => "[]".into(),
    };
    set(&mut c, "mode", "\"peer\"".into())?;
    set(&mut c, "scouting/multicast/enabled", "false".into())?;
    set(&mut c, "listen/endpoints", list(listen))?;
    set(&mut c, "listen/exit_on_failure", "true".into())?;
    set(&mut c, "connect/endpoints", list(connect))?;
    set(&mut c, "connect/exit_on_failure", "false".into())?;
    set(&mut c, "connect/timeout_ms", "-1".into())?;
    set(
        &mut c,
        "connect/retry",
        format!(
            "{{ period_init_ms: 100, period_max_ms: {RETRY_MAX_MS}, period_increase_factor: 2 }}"
        ),
    )?;
    Ok(c)
}

/// Opens the Zenoh session; a `--listen` endpoint that cannot be bound is bad input.
pub fn open_session(listen: Option<&str>, connect: Option<&str>) -> Result<zenoh::Session> {
    let config = zenoh_config(listen, connect)?;
    zenoh::open(config).wait().map_err(|e| {
        let why = without_locations(&e.to_string());
        match listen {
            Some(l) => anyhow::Error::new(BadInput::new(
                "--listen",
                format!("cannot listen on {l}: {why}"),
            )),
            None => anyhow!("cannot open the Zenoh session: {why}"),
        }
    })
}

/// A Zenoh error text without the ` at /path/file.rs:LINE.` source locations it carries.
pub fn without_locations(text: &str) -> String {
    let mut s = text.to_owned();
    while let Some(at) = s.find(" at /") {
        let Some(rs) = s[at..].find(".rs:").map(|k| at + k + 4) else {
            break;
        };
        let digits = s[rs..].chars().take_while(char::is_ascii_digit).count();
        let mut end = rs + digits;
        if s[end..].starts_with('.') {
            end += 1;
        }
        s.replace_range(at..end, "");
    }
    s
}

/// The default log filter: this crate at INFO, everything else (Zenoh) at ERROR only, so a
/// bad endpoint is one line; `RUST_LOG` overrides it.
pub const DEFAULT_LOG: &str = "error,bridge=info,node_runtime=info";

/// One exported topic: its inbox and its Zenoh publisher.
trait Export {
    fn listener(&self) -> &Listener<Svc>;
    /// Puts every new sample on Zenoh; returns how many.
    fn forward(&self) -> Result<u64>;
    /// Puts the last sample again when a Zenoh subscriber appeared since the last call.
    fn on_tick(&self) -> Result<bool>;
}

struct ExportPort<T: Message> {
    inbox: Inbox<T>,
    publisher: zenoh::pubsub::Publisher<'static>,
    wrap: fn(T) -> Msg,
    last: Cell<Option<T>>,
    matching: Cell<bool>,
}

impl<T: Message> Export for ExportPort<T> {
    fn listener(&self) -> &Listener<Svc> {
        self.inbox.listener()
    }

    fn forward(&self) -> Result<u64> {
        let mut sent = 0;
        let mut failed = None;
        let (publisher, wrap) = (&self.publisher, self.wrap);
        self.inbox.drain(|m| {
            self.last.set(Some(*m));
            match publisher.put(wrap(*m).bytes().to_vec()).wait() {
                Ok(()) => sent += 1,
                Err(e) => failed = Some(e),
            }
        });
        match failed {
            Some(e) => Err(anyhow!("put on {}: {e}", publisher.key_expr())),
            None => Ok(sent),
        }
    }

    fn on_tick(&self) -> Result<bool> {
        let matching = self
            .publisher
            .matching_status()
            .wait()
            .map(|s| s.matching())
            .unwrap_or(false);
        let appeared = matching && !self.matching.replace(matching);
        if let (true, Some(m)) = (appeared, self.last.get()) {
            self.publisher
                .put((self.wrap)(m).bytes().to_vec())
                .wait()
                .map_err(|e| anyhow!("put on {}: {e}", self.publisher.key_expr()))?;
            return Ok(true);
        }
        Ok(false)
    }
}

fn export_port<T: Message>(
    node: &Node<Svc>,
    session: &zenoh::Session,
    route: &Route<'_>,
    wrap: fn(T) -> Msg,
) -> Result<Box<dyn Export>> {
    let inbox = Inbox::<T>::open(node, route.namespace)?;
    let publisher = session
        .declare_publisher(key(route))
        .congestion_control(CongestionControl::Drop)
        .express(true)
        .wait()
        .map_err(|e| anyhow!("declare a Zenoh publisher on {}: {e}", key(route)))?;
    Ok(Box::new(ExportPort {
        inbox,
        publisher,
        wrap,
        last: Cell::new(None),
        matching: Cell::new(false),
    }))
}

fn open_export(
    node: &Node<Svc>,
    session: &zenoh::Session,
    route: &Route<'_>,
) -> Result<Box<dyn Export>> {
    match route.kind {
        Kind::Obstacles => export_port::<ObstacleSnapshot>(node, session, route, Msg::Obstacles),
        Kind::RobotState => export_port::<RobotState>(node, session, route, Msg::RobotState),
        Kind::Path => export_port::<PlannedPath>(node, session, route, Msg::Path),
        Kind::Goal => export_port::<Goal>(node, session, route, Msg::Goal),
    }
}

/// One imported topic: the iceoryx2 publisher it feeds.
trait Import {
    /// Publishes `msg` (already checked) into the domain.
    fn publish(&self, msg: &Msg) -> Result<(), TopicSendError>;
    /// Delivers the history to new subscribers.
    fn refresh(&self) -> Result<bool, TopicSendError>;
}

struct ImportPort<T: Message> {
    topic: Topic<T>,
    unwrap: fn(&Msg) -> Option<T>,
}

impl<T: Message> Import for ImportPort<T> {
    fn publish(&self, msg: &Msg) -> Result<(), TopicSendError> {
        match (self.unwrap)(msg) {
            Some(m) => self.topic.send(&m).map(|_| ()),
            None => Ok(()),
        }
    }

    fn refresh(&self) -> Result<bool, TopicSendError> {
        self.topic.refresh()
    }
}

fn open_import(node: &Node<Svc>, route: &Route<'_>) -> Result<Box<dyn Import>, TopicOpenError> {
    fn port<T: Message>(
        node: &Node<Svc>,
        ns: &str,
        unwrap: fn(&Msg) -> Option<T>,
    ) -> Result<Box<dyn Import>, TopicOpenError> {
        Ok(Box::new(ImportPort {
            topic: Topic::<T>::open(node, ns)?,
            unwrap,
        }))
    }
    let ns = route.namespace;
    match route.kind {
        Kind::Obstacles => port(node, ns, |m| match m {
            Msg::Obstacles(m) => Some(*m),
            _ => None,
        }),
        Kind::RobotState => port(node, ns, |m| match m {
            Msg::RobotState(m) => Some(*m),
            _ => None,
        }),
        Kind::Path => port(node, ns, |m| match m {
            Msg::Path(m) => Some(*m),
            _ => None,
        }),
        Kind::Goal => port(node, ns, |m| match m {
            Msg::Goal(m) => Some(*m),
            _ => None,
        }),
    }
}

/// The receiver's checks of one message from Zenoh: its length, then (restamped when asked)
/// [`Message::validate`] at `now_ns`.
pub fn admit(kind: Kind, bytes: &[u8], restamp: bool, now_ns: u64) -> Result<Msg, Rejection> {
    let mut msg = Msg::from_bytes(kind, bytes).ok_or(Rejection::WrongSize {
        len: bytes.len(),
        size: kind.size(),
    })?;
    if restamp {
        set_stamp(&mut msg, now_ns);
    }
    msg.validate(now_ns).map_err(Rejection::Invalid)?;
    Ok(msg)
}

fn set_stamp(msg: &mut Msg, stamp_ns: u64) {
    match msg {
        Msg::Obstacles(m) => m.header.stamp_ns = stamp_ns,
        Msg::RobotState(m) => m.header.stamp_ns = stamp_ns,
        Msg::Path(m) => m.header.stamp_ns = stamp_ns,
        Msg::Goal(m) => m.header.stamp_ns = stamp_ns,
    }
}

/// What the import thread is handed: the routes, in the order of the channel's indices.
struct ImportSide {
    routes: Vec<(String, Kind)>,
    prefix: Option<String>,
    restamp: bool,
    rx: mpsc::Receiver<(usize, Vec<u8>)>,
    stop: Arc<AtomicBool>,
}

/// Sends a message from Zenoh to the import thread, counting it in `dropped` when the queue is
/// full.
fn enqueue(tx: &mpsc::SyncSender<(usize, Vec<u8>)>, dropped: &AtomicU64, i: usize, bytes: Vec<u8>) {
    if let Err(mpsc::TrySendError::Full(_)) = tx.try_send((i, bytes)) {
        dropped.fetch_add(1, Ordering::Relaxed);
    }
}

fn import_loop(side: ImportSide, ready: mpsc::Sender<Result<()>>) -> Stats {
    let mut stats = Stats::new(
        side.routes
            .iter()
            .map(|(ns, k)| format!("{ns}/{}", k.topic())),
    );
    let opened = (|| -> Result<_> {
        let config = iceoryx_config(side.prefix.as_deref())?;
        let node = open_node("bridge-import", &config)?;
        let ports = side
            .routes
            .iter()
            .map(|(ns, kind)| {
                open_import(
                    &node,
                    &Route {
                        namespace: ns,
                        kind: *kind,
                    },
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok((node, ports))
    })();
    let (_node, ports) = match opened {
        Ok(p) => {
            let _ = ready.send(Ok(()));
            p
        }
        Err(e) => {
            let _ = ready.send(Err(e));
            return stats;
        }
    };
    let mut last_refresh = Instant::now();
    while !side.stop.load(Ordering::Relaxed) {
        match side.rx.recv_timeout(TICK) {
            Ok((i, bytes)) => {
                let kind = side.routes[i].1;
                match admit(kind, &bytes, side.restamp, now_ns()) {
                    Ok(msg) => match ports[i].publish(&msg) {
                        Ok(()) => stats.passed(i),
                        Err(e) => stats.failed(i, &e.to_string()),
                    },
                    Err(r) => stats.rejected(i, r),
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        if last_refresh.elapsed() >= TICK {
            last_refresh = Instant::now();
            for p in &ports {
                if let Err(e) = p.refresh() {
                    debug!("refresh: {e}");
                }
            }
            stats.maybe_log("imported", SUMMARY_PERIOD);
        }
    }
    stats
}

/// Runs the bridge until SIGINT/SIGTERM (`Ok`), or fails: bad flags or an endpoint that
/// cannot be listened on (exit 2), iceoryx2 or Zenoh errors (exit 1).
pub fn run(args: Args) -> Result<()> {
    let (export, import) = args.check()?;
    let endpoint = args.listen.as_deref().or(args.connect.as_deref());
    let session = open_session(args.listen.as_deref(), args.connect.as_deref())?;

    // The import side: its own thread and node, fed by the subscriber callbacks.
    let (tx, rx) = mpsc::sync_channel::<(usize, Vec<u8>)>(IMPORT_QUEUE);
    let dropped = Arc::new(AtomicU64::new(0));
    let stop = Arc::new(AtomicBool::new(false));
    let side = ImportSide {
        routes: import
            .iter()
            .map(|r| (r.namespace.to_string(), r.kind))
            .collect(),
        prefix: args.iox_prefix.clone(),
        restamp: args.restamp,
        rx,
        stop: Arc::clone(&stop),
    };
    let (ready_tx, ready_rx) = mpsc::channel();
    let importer = std::thread::Builder::new()
        .name("import".into())
        .spawn(move || import_loop(side, ready_tx))
        .context("start the import thread")?;
    ready_rx
        .recv()
        .map_err(|_| anyhow!("the import thread died at start-up"))??;
    let mut subscribers = Vec::with_capacity(import.len());
    for (i, route) in import.iter().enumerate() {
        let (tx, dropped) = (tx.clone(), Arc::clone(&dropped));
        let sub = session
            .declare_subscriber(key(route))
            .callback(move |sample| {
                enqueue(&tx, &dropped, i, sample.payload().to_bytes().into_owned());
            })
            .wait()
            .map_err(|e| anyhow!("declare a Zenoh subscriber on {}: {e}", key(route)))?;
        subscribers.push(sub);
    }
    drop(tx);

    // The export side: this thread.
    let config = iceoryx_config(args.iox_prefix.as_deref())?;
    let node = open_node(NODE_NAME, &config)?;
    let exports = export
        .iter()
        .map(|r| open_export(&node, &session, r))
        .collect::<Result<Vec<_>>>()?;
    let mut stats = Stats::new(
        export
            .iter()
            .map(|r| format!("{}/{}", r.namespace, r.kind.topic())),
    );
    let waitset = WaitSetBuilder::new()
        .create::<Svc>()
        .context("cannot create the WaitSet")?;
    let guards = exports
        .iter()
        .map(|e| waitset.attach_notification(e.listener()))
        .collect::<Result<Vec<_>, _>>()
        .context("cannot attach a listener")?;
    let tick = waitset
        .attach_interval(TICK)
        .context("cannot attach the tick")?;
    let names = |routes: &[Route<'_>]| {
        routes
            .iter()
            .map(|r| r.kind.topic())
            .collect::<Vec<_>>()
            .join(",")
    };
    info!(
        namespace = args.namespace,
        endpoint,
        role = if args.listen.is_some() { "listen" } else { "connect" },
        export = names(&export),
        import = names(&import),
        restamp = args.restamp,
        zid = %session.zid(),
        "ready"
    );
    let mut peers = 0usize;
    loop {
        let mut ticked = false;
        let result = waitset
            .wait_and_process_once(|id| {
                ticked |= id.has_event_from(&tick);
                CallbackProgression::Continue
            })
            .context("WaitSet failed")?;
        for (i, e) in exports.iter().enumerate() {
            // Drain on every wake: a listener left undrained wakes the WaitSet again at once.
            match e.forward() {
                Ok(n) => (0..n).for_each(|_| stats.passed(i)),
                Err(err) => {
                    stats.failed(i, &err.to_string());
                }
            }
            if ticked {
                match e.on_tick() {
                    Ok(true) => debug!(
                        topic = stats.name(i),
                        "a subscriber appeared: resent the last sample"
                    ),
                    Ok(false) => {}
                    Err(err) => stats.failed(i, &err.to_string()),
                }
            }
        }
        if ticked {
            let now = session.info().peers_zid().wait().count();
            if now != peers {
                if now > peers {
                    info!(peers = now, "linked");
                } else {
                    warn!(peers = now, "link lost: retrying");
                }
                peers = now;
            }
            stats.maybe_log("exported", SUMMARY_PERIOD);
        }
        match result {
            WaitSetRunResult::TerminationRequest => {
                info!("stopping on signal");
                break;
            }
            WaitSetRunResult::Interrupt => debug!("WaitSet interrupted: waiting again"),
            _ => {}
        }
    }
    stop.store(true, Ordering::Relaxed);
    drop(subscribers);
    let imported = importer
        .join()
        .map_err(|_| anyhow!("the import thread panicked"))?;
    info!(
        exported = %stats.line(),
        imported = %imported.line(),
        rejected = %imported.rejected_line(),
        queue_full = dropped.load(Ordering::Relaxed),
        "stopped"
    );
    drop(guards);
    let _ = session.close().wait();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipc_types::{Header, MessageErrorKind};

    fn snapshot(stamp_ns: u64) -> ObstacleSnapshot {
        let mut m = ObstacleSnapshot {
            header: Header { seq: 3, stamp_ns },
            count: 1,
            period_s: 0.2,
            ..ObstacleSnapshot::default()
        };
        m.obstacles[0].r = 0.5;
        m
    }

    #[test]
    fn admit_checks_the_size_then_validates() {
        let now = 10_000_000_000;
        let good = Msg::Obstacles(snapshot(now - 1000));
        let ok = admit(Kind::Obstacles, good.bytes(), false, now).unwrap();
        assert_eq!(ok.bytes(), good.bytes(), "exact bytes");
        let short = admit(Kind::Obstacles, &good.bytes()[1..], false, now).unwrap_err();
        assert_eq!(short.kind(), "wrong_size");
        // The same bytes on the goal key are the wrong size for a goal.
        assert_eq!(
            admit(Kind::Goal, good.bytes(), false, now)
                .unwrap_err()
                .kind(),
            "wrong_size"
        );
        let mut nan = snapshot(now);
        nan.obstacles[0].y = f64::NAN;
        let e = admit(Kind::Obstacles, Msg::Obstacles(nan).bytes(), false, now).unwrap_err();
        assert_eq!(e.kind(), MessageErrorKind::NonFinite.name());
    }

    #[test]
    fn restamp_replaces_only_the_stamp_before_the_checks() {
        let now = 10_000_000_000;
        // A stamp from another host's clock, far in this host's future.
        let foreign = Msg::Obstacles(snapshot(now * 50));
        assert_eq!(
            admit(Kind::Obstacles, foreign.bytes(), false, now)
                .unwrap_err()
                .kind(),
            "future_stamp"
        );
        let m = admit(Kind::Obstacles, foreign.bytes(), true, now).unwrap();
        assert_eq!(m.header().stamp_ns, now);
        assert_eq!(m.header().seq, 3);
        assert_eq!(
            m.bytes()[16..],
            foreign.bytes()[16..],
            "the rest is unchanged"
        );
    }

    #[test]
    fn zenoh_error_texts_lose_their_source_locations() {
        let text =
            "Can not bind [127.0.0.1:1: in use (os error 98) at /x/y/tcp.rs:61.] at /a/b.rs:338.";
        assert_eq!(
            without_locations(text),
            "Can not bind [127.0.0.1:1: in use (os error 98)]"
        );
    }

    #[test]
    fn a_full_queue_drops_and_counts() {
        let (tx, rx) = mpsc::sync_channel(1);
        let dropped = AtomicU64::new(0);
        enqueue(&tx, &dropped, 0, vec![1]);
        enqueue(&tx, &dropped, 0, vec![2]);
        assert_eq!(dropped.load(Ordering::Relaxed), 1);
        assert_eq!(rx.try_recv().unwrap(), (0, vec![1]));
    }

    #[test]
    fn keys_are_the_service_names() {
        let r = Route {
            namespace: "r1",
            kind: Kind::RobotState,
        };
        assert_eq!(key(&r), "replan/r1/robot_state");
        assert_eq!(
            key(&r),
            ipc_types::service_name("r1", "robot_state").unwrap()
        );
    }
}
