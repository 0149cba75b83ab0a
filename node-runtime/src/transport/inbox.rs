//! The subscriber side of a topic: publish-subscribe subscriber + event listener.

use core::cell::Cell;

use iceoryx2::port::listener::{Listener, ListenerCreateError};
use iceoryx2::port::subscriber::{Subscriber, SubscriberCreateError};
use iceoryx2::prelude::*;

use super::topic::Services;
use super::{EVENT_PUBLISHER_DEAD, Svc, TopicOpenError, retry_when_full};
use ipc_types::Message;

/// Subscriber side of topic `T` in a namespace, for latest-value consumers.
///
/// Attach [`Inbox::listener`] to a `WaitSet`; on every wake call [`Inbox::drain_latest`],
/// which empties the listener and the sample queue and returns the newest sample. The
/// methods take `&self` so they can be called inside the WaitSet callback while the
/// attachment guard borrows the listener.
pub struct Inbox<T: Message> {
    services: Services<T>,
    subscriber: Subscriber<Svc, T, ()>,
    listener: Listener<Svc>,
    receive_errors: Cell<u64>,
    publisher_died: Cell<bool>,
    received: Cell<u64>,
}

impl<T: Message> Inbox<T> {
    /// Opens `replan/<namespace>/<T::TOPIC>` and creates the subscriber (requesting the
    /// history of 1) and the listener, cleaning up dead nodes and retrying when full.
    pub fn open(node: &Node<Svc>, namespace: &str) -> Result<Self, TopicOpenError> {
        let services = Services::<T>::open(node, namespace)?;
        let subscriber = retry_when_full(
            || services.cleanup(),
            |e: &SubscriberCreateError| *e == SubscriberCreateError::ExceedsMaxSupportedSubscribers,
            || services.pubsub.subscriber_builder().create(),
        )
        .map_err(|e| services.port_error("subscriber", e))?;
        let listener = retry_when_full(
            || services.cleanup(),
            |e: &ListenerCreateError| *e == ListenerCreateError::ExceedsMaxSupportedListeners,
            || services.event.listener_builder().create(),
        )
        .map_err(|e| services.port_error("listener", e))?;
        Ok(Self {
            services,
            subscriber,
            listener,
            receive_errors: Cell::new(0),
            publisher_died: Cell::new(false),
            received: Cell::new(0),
        })
    }

    /// The iceoryx2 service name, `replan/<namespace>/<topic>`.
    pub fn service_name(&self) -> &str {
        &self.services.name
    }

    /// The event listener, to attach to a `WaitSet` (`attach_notification`/`attach_deadline`).
    pub fn listener(&self) -> &Listener<Svc> {
        &self.listener
    }

    /// Drains the listener (`try_wait`), then every queued sample; returns a copy of the
    /// newest sample, or `None` when nothing new arrived. Never blocks.
    ///
    /// The listener is drained first, so a sample that arrives during the call is either
    /// returned now or announced by a notification that wakes the WaitSet again.
    pub fn drain_latest(&self) -> Option<T> {
        let mut latest = None;
        self.drain(|sample| latest = Some(*sample));
        latest
    }

    /// Like [`Inbox::drain_latest`], but hands every queued sample, oldest first, to `f`
    /// (for observers that must see each message, not only the newest). Returns how many.
    pub fn drain(&self, mut f: impl FnMut(&T)) -> usize {
        let died = Cell::new(false);
        let drained = self.listener.try_wait(|activation| {
            if activation.id == EventId::new(EVENT_PUBLISHER_DEAD) {
                died.set(true);
            }
        });
        if drained.is_err() {
            self.receive_errors.set(self.receive_errors.get() + 1);
        }
        if died.get() {
            self.publisher_died.set(true);
        }
        let mut count = 0;
        loop {
            match self.subscriber.receive() {
                Ok(Some(sample)) => {
                    f(sample.payload());
                    count += 1;
                    self.received.set(self.received.get() + 1);
                }
                Ok(None) => break,
                Err(_) => {
                    self.receive_errors.set(self.receive_errors.get() + 1);
                    break;
                }
            }
        }
        count
    }

    /// Samples received so far (including the ones `drain_latest` skipped as not newest).
    pub fn received(&self) -> u64 {
        self.received.get()
    }

    /// Failed `try_wait`/`receive` calls so far (each stops one drain early).
    pub fn receive_errors(&self) -> u64 {
        self.receive_errors.get()
    }

    /// True (once) when a dead publisher was cleaned up since the last call: its last
    /// sample may be the last one for a while.
    pub fn take_publisher_died(&self) -> bool {
        self.publisher_died.replace(false)
    }

    /// How many publishers the service has now (all processes).
    pub fn publisher_count(&self) -> usize {
        self.services.pubsub.dynamic_config().number_of_publishers()
    }
}
