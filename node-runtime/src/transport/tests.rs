//! Two nodes in one process, one unique iceoryx2 prefix (domain) per test.

use core::time::Duration;
use std::time::Instant;

use iceoryx2::prelude::*;

use super::*;
use ipc_types::Goal;
use ipc_types::Header;
use ipc_types::Message;
use ipc_types::PlannedPath;
use ipc_types::Point2;

const WAKE_TIMEOUT: Duration = Duration::from_secs(2);

/// A domain and two nodes in it. Bind the domain first: locals drop in reverse order, so it
/// then outlives the nodes.
fn nodes(tag: &str) -> (PrivateDomain, Node<Svc>, Node<Svc>) {
    let domain = PrivateDomain::new(tag).unwrap();
    let publisher = open_node("publisher", domain.config()).unwrap();
    let subscriber = open_node("subscriber", domain.config()).unwrap();
    (domain, publisher, subscriber)
}

fn goal(seq: u64) -> Goal {
    Goal::new(Header::now(seq), Point2::new(seq as f64, -(seq as f64)))
}

/// Waits once (bounded); returns (callbacks from the inbox's listener, what drain_latest gave).
fn wait_once<T: Message>(inbox: &Inbox<T>, timeout: Duration) -> (usize, Option<T>, Duration) {
    let waitset = WaitSetBuilder::new().create::<Svc>().unwrap();
    let guard = waitset.attach_notification(inbox.listener()).unwrap();
    let mut wakes = 0;
    let mut latest = None;
    let t0 = Instant::now();
    waitset
        .wait_and_process_once_with_timeout(
            |id| {
                if id.has_event_from(&guard) {
                    wakes += 1;
                    latest = inbox.drain_latest().or(latest);
                }
                CallbackProgression::Continue
            },
            timeout,
        )
        .unwrap();
    (wakes, latest, t0.elapsed())
}

#[test]
fn send_wakes_a_waitset_and_drain_latest_returns_the_last_of_several() {
    let (_domain, pub_node, sub_node) = nodes("wake");
    let inbox = Inbox::<Goal>::open(&sub_node, "ns").unwrap();
    let mut topic = Topic::<Goal>::open(&pub_node, "ns").unwrap();
    assert_eq!(topic.service_name(), "replan/ns/goal");
    assert_eq!(topic.subscriber_count(), 1);
    let mut last = goal(0);
    for _ in 0..5 {
        last = Goal::new(topic.next_header(), Point2::new(1.0, 2.0));
        assert_eq!(topic.send(&last).unwrap(), 1);
    }
    let (wakes, latest, elapsed) = wait_once(&inbox, WAKE_TIMEOUT);
    assert_eq!(wakes, 1);
    assert!(elapsed < WAKE_TIMEOUT, "woke after {elapsed:?}");
    let latest = latest.expect("a sample");
    assert_eq!(latest, last);
    assert_eq!(latest.header.seq, 4);
    assert!(latest.validate(ipc_types::now_ns()).is_ok());
    assert_eq!(inbox.drain_latest(), None, "everything was drained");
    assert_eq!(inbox.receive_errors(), 0);
}

#[test]
fn idle_waiting_does_not_spin() {
    let (_domain, pub_node, sub_node) = nodes("idle");
    let inbox = Inbox::<Goal>::open(&sub_node, "ns").unwrap();
    let topic = Topic::<Goal>::open(&pub_node, "ns").unwrap();
    topic.send(&goal(0)).unwrap();
    let (wakes, latest, _) = wait_once(&inbox, WAKE_TIMEOUT);
    assert_eq!((wakes, latest.map(|g| g.header.seq)), (1, Some(0)));
    // Drained: the next wait must sleep until its timeout, with no callback at all.
    let timeout = Duration::from_millis(150);
    let (wakes, latest, elapsed) = wait_once(&inbox, timeout);
    assert_eq!((wakes, latest), (0, None));
    assert!(
        elapsed >= Duration::from_millis(120),
        "returned after {elapsed:?}: spinning"
    );
}

#[test]
fn a_late_inbox_gets_the_last_sample_from_history() {
    let (_domain, pub_node, sub_node) = nodes("late");
    let topic = Topic::<PlannedPath>::open(&pub_node, "ns").unwrap();
    let mut last = PlannedPath::default();
    for seq in 0..3 {
        last = PlannedPath::from_slice(
            Header::now(seq),
            &[Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)],
        )
        .unwrap();
        assert_eq!(topic.send(&last).unwrap(), 0, "nobody listens yet");
    }
    let inbox = Inbox::<PlannedPath>::open(&sub_node, "ns").unwrap();
    assert!(topic.refresh().unwrap(), "a new subscriber joined");
    assert!(!topic.refresh().unwrap(), "nothing changed since");
    let (wakes, latest, _) = wait_once(&inbox, WAKE_TIMEOUT);
    assert_eq!(wakes, 1, "refresh wakes the new subscriber");
    assert_eq!(latest, Some(last));
    assert_eq!(inbox.received(), 1, "history holds only the last sample");
}

#[test]
fn without_refresh_history_waits_for_the_next_send() {
    // iceoryx2 delivers history from the publisher's side only.
    let (_domain, pub_node, sub_node) = nodes("norefresh");
    let topic = Topic::<Goal>::open(&pub_node, "ns").unwrap();
    topic.send(&goal(3)).unwrap();
    let inbox = Inbox::<Goal>::open(&sub_node, "ns").unwrap();
    assert_eq!(inbox.drain_latest(), None);
    topic.send(&goal(4)).unwrap();
    assert_eq!(inbox.drain_latest().map(|g| g.header.seq), Some(4));
    assert_eq!(inbox.received(), 2, "the history sample 3, then 4");
}

#[test]
fn namespaces_isolate() {
    let (_domain, pub_node, sub_node) = nodes("iso");
    let inbox_a = Inbox::<Goal>::open(&sub_node, "a").unwrap();
    let inbox_b = Inbox::<Goal>::open(&sub_node, "b").unwrap();
    let topic_b = Topic::<Goal>::open(&pub_node, "b").unwrap();
    assert_eq!(topic_b.send(&goal(7)).unwrap(), 1);
    let (wakes, latest, _) = wait_once(&inbox_a, Duration::from_millis(100));
    assert_eq!((wakes, latest), (0, None));
    assert_eq!(inbox_b.drain_latest().map(|g| g.header.seq), Some(7));
}

#[test]
fn prefixes_isolate() {
    let (_domain1, pub_node, _) = nodes("pfx1");
    let (_domain2, _, sub_node) = nodes("pfx2");
    let inbox = Inbox::<Goal>::open(&sub_node, "ns").unwrap();
    let topic = Topic::<Goal>::open(&pub_node, "ns").unwrap();
    assert_eq!(topic.send(&goal(1)).unwrap(), 0);
    assert_eq!(inbox.drain_latest(), None);
}

#[test]
fn a_full_service_is_an_error_naming_the_port_and_the_limit() {
    let (_domain, node, _) = nodes("full");
    let topics: Vec<_> = (0..MAX_PUBLISHERS)
        .map(|_| Topic::<Goal>::open(&node, "ns").unwrap())
        .collect();
    let err = Topic::<Goal>::open(&node, "ns")
        .err()
        .expect("one publisher too many");
    let msg = err.to_string();
    assert!(
        msg.contains("publisher") && msg.contains("replan/ns/goal"),
        "{msg}"
    );
    assert!(msg.contains("ExceedsMaxSupportedPublishers"), "{msg}");
    drop(topics);
    assert!(
        Topic::<Goal>::open(&node, "ns").is_ok(),
        "slots are free again"
    );
}

#[test]
fn bad_names_and_prefixes_are_errors() {
    let domain = PrivateDomain::new("names").unwrap();
    let config = domain.config().clone();
    assert!(matches!(
        iceoryx_config(Some("a/b")),
        Err(NodeOpenError::Prefix(_))
    ));
    let too_long = "n".repeat(NodeName::max_len() + 1);
    assert!(matches!(
        open_node(&too_long, &config),
        Err(NodeOpenError::Name { .. })
    ));
    let node = open_node("ok", &config).unwrap();
    let err = Inbox::<Goal>::open(&node, "no/slash")
        .err()
        .expect("bad namespace");
    assert!(matches!(err, TopicOpenError::Name(_)), "{err}");
}

#[test]
fn a_dropped_test_domain_leaves_no_global_segment() {
    let prefix = {
        let (domain, _, _) = nodes("leftover");
        domain.prefix().to_owned()
    };
    let left: Vec<_> = std::fs::read_dir("/dev/shm")
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn config_takes_the_given_prefix() {
    let prefix = format!("{}_", unique_name("cfg"));
    let config = iceoryx_config(Some(&prefix)).unwrap();
    assert_eq!(config.global.prefix.as_bytes(), prefix.as_bytes());
    assert_ne!(format!("{}_", unique_name("cfg")), prefix);
}
