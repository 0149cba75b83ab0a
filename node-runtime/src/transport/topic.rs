//! The publisher side of a topic: publish-subscribe publisher + event notifier.

use core::cell::Cell;

use iceoryx2::port::notifier::{Notifier, NotifierNotifyError};
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::update_connections::{ConnectionFailure, UpdateConnections};
use iceoryx2::port::{LoanError, SendError};
use iceoryx2::prelude::*;
use iceoryx2::service::builder::event::{EventOpenError, EventOpenOrCreateError};
use iceoryx2::service::builder::publish_subscribe::{
    PublishSubscribeOpenError, PublishSubscribeOpenOrCreateError,
};
use iceoryx2::service::port_factory::{event, publish_subscribe};

use super::{
    ENABLE_SAFE_OVERFLOW, EVENT_NEW_SAMPLE, EVENT_PUBLISHER_DEAD, HISTORY_SIZE, MAX_NODES,
    MAX_PUBLISHERS, MAX_SUBSCRIBERS, SUBSCRIBER_BUFFER, Svc, TopicOpenError, retry_when_full,
};
use ipc_types::Header;
use ipc_types::Message;
use ipc_types::service_name;

/// Why a sample could not be sent (or a refresh failed).
#[derive(Debug, thiserror::Error)]
pub enum TopicSendError {
    /// No sample memory could be loaned.
    #[error("cannot loan a sample on `{service}`: {source}")]
    Loan {
        /// The service name.
        service: String,
        /// iceoryx2's reason.
        source: LoanError,
    },
    /// The sample could not be delivered.
    #[error("cannot send on `{service}`: {source}")]
    Send {
        /// The service name.
        service: String,
        /// iceoryx2's reason.
        source: SendError,
    },
    /// The sample was sent but the listeners could not be notified.
    #[error("sent on `{service}` but cannot notify: {source}")]
    Notify {
        /// The service name.
        service: String,
        /// iceoryx2's reason.
        source: NotifierNotifyError,
    },
    /// Connections to new subscribers could not be established.
    #[error("cannot update the connections of `{service}`: {source}")]
    Connections {
        /// The service name.
        service: String,
        /// iceoryx2's reason.
        source: ConnectionFailure,
    },
}

/// The open publish-subscribe and event services of one topic, as both sides need them.
pub(super) struct Services<T: Message> {
    pub(super) name: String,
    pub(super) pubsub: publish_subscribe::PortFactory<Svc, T, ()>,
    pub(super) event: event::PortFactory<Svc>,
}

impl<T: Message> Services<T> {
    /// Opens (or creates) `replan/<namespace>/<T::TOPIC>` with the module's settings.
    pub(super) fn open(node: &Node<Svc>, namespace: &str) -> Result<Self, TopicOpenError> {
        let name = service_name(namespace, T::TOPIC)?;
        let iox_name = ServiceName::new(&name).map_err(|source| TopicOpenError::ServiceName {
            service: name.clone(),
            source,
        })?;
        let cleanup = || {
            node.blocking_cleanup_dead_nodes(super::CLEANUP_TIMEOUT);
        };
        let pubsub = retry_when_full(cleanup, pubsub_full, || {
            node.service_builder(&iox_name)
                .publish_subscribe::<T>()
                .history_size(HISTORY_SIZE)
                .subscriber_max_buffer_size(SUBSCRIBER_BUFFER)
                .enable_safe_overflow(ENABLE_SAFE_OVERFLOW)
                .max_publishers(MAX_PUBLISHERS)
                .max_subscribers(MAX_SUBSCRIBERS)
                .max_nodes(MAX_NODES)
                .open_or_create()
        })
        .map_err(|e| TopicOpenError::Service {
            pattern: "publish-subscribe",
            service: name.clone(),
            reason: e.to_string(),
        })?;
        let event = retry_when_full(cleanup, event_full, || {
            node.service_builder(&iox_name)
                .event()
                .max_notifiers(MAX_PUBLISHERS)
                .max_listeners(MAX_SUBSCRIBERS)
                .max_nodes(MAX_NODES)
                .notifier_dead_event(EventId::new(EVENT_PUBLISHER_DEAD))
                .open_or_create()
        })
        .map_err(|e| TopicOpenError::Service {
            pattern: "event",
            service: name.clone(),
            reason: e.to_string(),
        })?;
        Ok(Self {
            name,
            pubsub,
            event,
        })
    }

    /// Cleans up the dead nodes of these services (frees their port slots).
    pub(super) fn cleanup(&self) {
        self.pubsub
            .blocking_cleanup_dead_nodes(super::CLEANUP_TIMEOUT);
        self.event
            .blocking_cleanup_dead_nodes(super::CLEANUP_TIMEOUT);
    }

    pub(super) fn port_error(
        &self,
        port: &'static str,
        e: impl core::fmt::Display,
    ) -> TopicOpenError {
        TopicOpenError::Port {
            port,
            service: self.name.clone(),
            reason: e.to_string(),
        }
    }
}

fn pubsub_full(e: &PublishSubscribeOpenOrCreateError) -> bool {
    matches!(
        e,
        PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(
            PublishSubscribeOpenError::ExceedsMaxNumberOfNodes
        )
    )
}

fn event_full(e: &EventOpenOrCreateError) -> bool {
    matches!(
        e,
        EventOpenOrCreateError::EventOpenError(EventOpenError::ExceedsMaxNumberOfNodes)
    )
}

/// Publisher side of topic `T` in a namespace: sends a copy of `T`, then notifies.
pub struct Topic<T: Message> {
    services: Services<T>,
    publisher: Publisher<Svc, T, ()>,
    notifier: Notifier<Svc>,
    next_seq: u64,
    /// (count, xor of ids) of the subscribers seen at the last refresh.
    subscribers_seen: Cell<(usize, u128)>,
}

impl<T: Message> Topic<T> {
    /// Opens `replan/<namespace>/<T::TOPIC>` and creates the publisher and the notifier,
    /// cleaning up dead nodes and retrying when the service is full.
    pub fn open(node: &Node<Svc>, namespace: &str) -> Result<Self, TopicOpenError> {
        let services = Services::<T>::open(node, namespace)?;
        let publisher = retry_when_full(
            || services.cleanup(),
            |e: &iceoryx2::port::publisher::PublisherCreateError| {
                *e == iceoryx2::port::publisher::PublisherCreateError::ExceedsMaxSupportedPublishers
            },
            || services.pubsub.publisher_builder().create(),
        )
        .map_err(|e| services.port_error("publisher", e))?;
        let notifier = retry_when_full(
            || services.cleanup(),
            |e: &iceoryx2::port::notifier::NotifierCreateError| {
                *e == iceoryx2::port::notifier::NotifierCreateError::ExceedsMaxSupportedNotifiers
            },
            || {
                services
                    .event
                    .notifier_builder()
                    .default_event_id(EventId::new(EVENT_NEW_SAMPLE))
                    .create()
            },
        )
        .map_err(|e| services.port_error("notifier", e))?;
        let sut = Self {
            services,
            publisher,
            notifier,
            next_seq: 0,
            subscribers_seen: Cell::new((0, 0)),
        };
        sut.subscribers_seen.set(sut.subscriber_fingerprint());
        Ok(sut)
    }

    /// The iceoryx2 service name, `replan/<namespace>/<topic>`.
    pub fn service_name(&self) -> &str {
        &self.services.name
    }

    /// A header with the next sequence number of this topic (0, 1, 2, …), stamped now.
    pub fn next_header(&mut self) -> Header {
        let header = Header::now(self.next_seq);
        self.next_seq += 1;
        header
    }

    /// Sends a copy of `msg` (loan, write, send), then notifies the listeners with
    /// [`EVENT_NEW_SAMPLE`]. Returns how many subscribers received it.
    pub fn send(&self, msg: &T) -> Result<usize, TopicSendError> {
        let service = || self.services.name.clone();
        let sample = self
            .publisher
            .loan_uninit()
            .map_err(|source| TopicSendError::Loan {
                service: service(),
                source,
            })?;
        let receivers =
            sample
                .write_payload(*msg)
                .send()
                .map_err(|source| TopicSendError::Send {
                    service: service(),
                    source,
                })?;
        self.notifier
            .notify()
            .map_err(|source| TopicSendError::Notify {
                service: service(),
                source,
            })?;
        self.subscribers_seen.set(self.subscriber_fingerprint());
        Ok(receivers)
    }

    /// Delivers the history (the last sample) to subscribers that joined since the last send
    /// or refresh, and notifies them. Returns true when the set of subscribers changed.
    /// Cheap: call it on every tick of a publisher that sends rarely.
    pub fn refresh(&self) -> Result<bool, TopicSendError> {
        let now = self.subscriber_fingerprint();
        if now == self.subscribers_seen.get() {
            return Ok(false);
        }
        self.publisher
            .update_connections()
            .map_err(|source| TopicSendError::Connections {
                service: self.services.name.clone(),
                source,
            })?;
        self.notifier
            .notify()
            .map_err(|source| TopicSendError::Notify {
                service: self.services.name.clone(),
                source,
            })?;
        self.subscribers_seen.set(now);
        Ok(true)
    }

    /// How many subscribers the service has now (all processes).
    pub fn subscriber_count(&self) -> usize {
        self.services
            .pubsub
            .dynamic_config()
            .number_of_subscribers()
    }

    fn subscriber_fingerprint(&self) -> (usize, u128) {
        let mut fingerprint = (0, 0);
        self.services.pubsub.dynamic_config().list_subscribers(|s| {
            fingerprint.0 += 1;
            fingerprint.1 ^= s.subscriber_id.value();
            CallbackProgression::Continue
        });
        fingerprint
    }
}
