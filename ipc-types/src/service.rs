//! Service names: `replan/<namespace>/<topic>`.
//!
//! Every topic is both a publish-subscribe service (the data) and an event service of the
//! same name (the wake-up, see [`crate::transport`]):
//!
//! | service name | payload type name | publisher |
//! |---|---|---|
//! | `replan/<ns>/obstacles` | `replan::ObstacleSnapshot` | obstacle-feed |
//! | `replan/<ns>/robot_state` | `replan::RobotState` | robot-sim |
//! | `replan/<ns>/path` | `replan::PlannedPath` | planner-daemon |
//! | `replan/<ns>/goal` | `replan::Goal` | launcher / operator |
//!
//! A namespace is 1 to 64 characters of `[A-Za-z0-9_-]`; two systems with different
//! namespaces on one machine never see each other's samples.
//!
//! Every process creates both services with `open_or_create` and the settings below
//! ([`HISTORY_SIZE`] ... [`EVENT_PUBLISHER_DEAD`]), so any process may start first; a peer in
//! another language must request the same (or smaller) limits, or it cannot open a service
//! the daemons created, and a service it created first locks the daemons out. The
//! `node-runtime` crate applies them (`node_runtime::transport`).

/// Topic of [`crate::ObstacleSnapshot`].
pub const TOPIC_OBSTACLES: &str = "obstacles";
/// Topic of [`crate::RobotState`].
pub const TOPIC_ROBOT_STATE: &str = "robot_state";
/// Topic of [`crate::PlannedPath`].
pub const TOPIC_PATH: &str = "path";
/// Topic of [`crate::Goal`].
pub const TOPIC_GOAL: &str = "goal";
/// Every topic.
pub const TOPICS: [&str; 4] = [TOPIC_OBSTACLES, TOPIC_ROBOT_STATE, TOPIC_PATH, TOPIC_GOAL];

/// The namespace used when none is given.
pub const DEFAULT_NAMESPACE: &str = "default";

/// Longest accepted namespace.
pub const MAX_NAMESPACE_LEN: usize = 64;

/// Publish-subscribe `history_size`: a late subscriber gets the last sample.
pub const HISTORY_SIZE: usize = 1;
/// Publish-subscribe `subscriber_max_buffer_size` (safe overflow drops the oldest).
pub const SUBSCRIBER_BUFFER: usize = 2;
/// Publish-subscribe `enable_safe_overflow`: a full subscriber buffer drops its oldest sample.
pub const ENABLE_SAFE_OVERFLOW: bool = true;
/// Publishers per topic (and the event service's `max_notifiers`): the owner, a restarted
/// owner not yet cleaned up, a launcher or test injecting, one spare.
pub const MAX_PUBLISHERS: usize = 4;
/// Subscribers per topic (and the event service's `max_listeners`): feed, planner, sim,
/// launcher, soak monitor, a restarted instance, two spare.
pub const MAX_SUBSCRIBERS: usize = 8;
/// Nodes per service (publish-subscribe and event).
pub const MAX_NODES: usize = 16;
/// Event id a publisher notifies after every sample.
pub const EVENT_NEW_SAMPLE: usize = 1;
/// Event id iceoryx2 notifies when a dead publisher's node is cleaned up (the event
/// service's `notifier_dead_event`).
pub const EVENT_PUBLISHER_DEAD: usize = 2;

/// A namespace or topic that cannot be part of a service name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ServiceNameError {
    /// The namespace is empty.
    #[error("namespace is empty")]
    Empty,
    /// The namespace is longer than [`MAX_NAMESPACE_LEN`].
    #[error("namespace `{0}` is longer than {MAX_NAMESPACE_LEN} characters")]
    TooLong(String),
    /// The namespace contains a character outside `[A-Za-z0-9_-]`.
    #[error("namespace `{namespace}` contains `{bad}` (allowed: A-Z a-z 0-9 _ -)")]
    BadCharacter {
        /// The namespace.
        namespace: String,
        /// The first offending character.
        bad: char,
    },
    /// The topic is not one of [`TOPICS`].
    #[error("unknown topic `{0}` (known: obstacles, robot_state, path, goal)")]
    UnknownTopic(String),
}

/// Checks a namespace: non-empty, at most [`MAX_NAMESPACE_LEN`] characters of `[A-Za-z0-9_-]`.
pub fn validate_namespace(namespace: &str) -> Result<(), ServiceNameError> {
    if namespace.is_empty() {
        return Err(ServiceNameError::Empty);
    }
    if let Some(bad) = namespace
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '-'))
    {
        return Err(ServiceNameError::BadCharacter {
            namespace: namespace.to_owned(),
            bad,
        });
    }
    if namespace.len() > MAX_NAMESPACE_LEN {
        return Err(ServiceNameError::TooLong(namespace.to_owned()));
    }
    Ok(())
}

/// `replan/<namespace>/<topic>` after checking both parts.
pub fn service_name(namespace: &str, topic: &str) -> Result<String, ServiceNameError> {
    validate_namespace(namespace)?;
    if !TOPICS.contains(&topic) {
        return Err(ServiceNameError::UnknownTopic(topic.to_owned()));
    }
    Ok(format!("replan/{namespace}/{topic}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_replan_namespace_topic() {
        assert_eq!(
            service_name("lab-1", TOPIC_OBSTACLES).unwrap(),
            "replan/lab-1/obstacles"
        );
        assert_eq!(
            service_name("a_B9", TOPIC_ROBOT_STATE).unwrap(),
            "replan/a_B9/robot_state"
        );
        assert_eq!(service_name("x", TOPIC_PATH).unwrap(), "replan/x/path");
        assert_eq!(
            service_name(DEFAULT_NAMESPACE, TOPIC_GOAL).unwrap(),
            "replan/default/goal"
        );
    }

    #[test]
    fn bad_namespaces_are_rejected_with_the_reason() {
        assert_eq!(service_name("", TOPIC_PATH), Err(ServiceNameError::Empty));
        for (ns, bad) in [("a/b", '/'), ("a b", ' '), ("ü", 'ü'), ("a.b", '.')] {
            assert_eq!(
                validate_namespace(ns),
                Err(ServiceNameError::BadCharacter {
                    namespace: ns.to_owned(),
                    bad
                })
            );
        }
        let long = "n".repeat(MAX_NAMESPACE_LEN + 1);
        assert!(matches!(
            validate_namespace(&long),
            Err(ServiceNameError::TooLong(_))
        ));
        assert!(validate_namespace(&long[1..]).is_ok());
    }

    #[test]
    fn unknown_topics_are_rejected() {
        let err = service_name("ns", "odometry").unwrap_err();
        assert_eq!(err, ServiceNameError::UnknownTopic("odometry".into()));
        assert!(err.to_string().contains("odometry"));
    }
}
