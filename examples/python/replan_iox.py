"""The replan transport over the iceoryx2 Python binding (0.10): what node_runtime::transport
does in Rust.

Every topic `replan/<ns>/<topic>` is a publish-subscribe service plus an event service of
the same name, both opened or created with the settings of ipc_types::service (mirrored in
replan_msgs): a peer that asks for other limits cannot open the daemons' services, and a
service it created first with the binding's defaults locks the daemons out. A publisher
sends, then notifies event id EVENT_NEW_SAMPLE; a subscriber drains the listener first, then
every sample, keeping the newest.
"""

from __future__ import annotations

import ctypes
import os

import iceoryx2 as iox2

import replan_msgs as msg

PREFIX_ENV = "REPLAN_IOX2_PREFIX"
PORT_ATTEMPTS = 4


def iceoryx_config(prefix: str | None):
    """A Config whose global.prefix (the domain) is `prefix`, else $REPLAN_IOX2_PREFIX."""
    config = iox2.config.default()
    prefix = prefix or os.environ.get(PREFIX_ENV) or None
    if prefix:
        config.global_cfg.prefix = iox2.FileName.new(prefix)
    return config


def open_node(name: str, config):
    """A node that handles SIGINT/SIGTERM from now on, dead nodes of earlier runs removed."""
    node = (
        iox2.NodeBuilder.new()
        .name(iox2.NodeName.new(name))
        .config(config)
        .signal_handling_mode(iox2.SignalHandlingMode.HandleTerminationRequests)
        .create(iox2.ServiceType.Ipc)
    )
    # The binding installs its signal handlers lazily, on the first wait: wait 0 s now
    # (raises NodeWaitFailure when a signal already arrived).
    node.wait(iox2.Duration.from_secs(0))
    node.try_cleanup_dead_nodes()
    return node


def _retry(node, create):
    """`create()`, retried after a dead-node cleanup (a service full of dead ports). The
    binding's errors carry only a string, so every failure is retried."""
    for attempt in range(PORT_ATTEMPTS):
        try:
            return create()
        except Exception:
            if attempt + 1 == PORT_ATTEMPTS:
                raise
            node.try_cleanup_dead_nodes()
    raise AssertionError("unreachable")


class Services:
    """Both services of `replan/<ns>/<topic>`; keep it alive (a service lives while held)."""

    def __init__(self, node, namespace: str, topic: str, payload):
        self.name = f"replan/{namespace}/{topic}"
        name = iox2.ServiceName.new(self.name)
        self.pubsub = _retry(
            node,
            lambda: node.service_builder(name)
            .publish_subscribe(payload)  # type details: type_name(), sizeof, alignment
            .history_size(msg.HISTORY_SIZE)
            .subscriber_max_buffer_size(msg.SUBSCRIBER_BUFFER)
            .enable_safe_overflow(msg.ENABLE_SAFE_OVERFLOW)
            .max_publishers(msg.MAX_PUBLISHERS)
            .max_subscribers(msg.MAX_SUBSCRIBERS)
            .max_nodes(msg.MAX_NODES)
            .open_or_create(),
        )
        self.event = _retry(
            node,
            lambda: node.service_builder(name)
            .event()
            .max_notifiers(msg.MAX_PUBLISHERS)
            .max_listeners(msg.MAX_SUBSCRIBERS)
            .max_nodes(msg.MAX_NODES)
            .notifier_dead_event(iox2.EventId.new(msg.EVENT_PUBLISHER_DEAD))
            .open_or_create(),
        )


class Topic:
    """Publisher side of one topic."""

    def __init__(self, node, namespace: str, topic: str, payload):
        self.services = Services(node, namespace, topic, payload)
        self.publisher = _retry(node, lambda: self.services.pubsub.publisher_builder().create())
        self.notifier = _retry(
            node,
            lambda: self.services.event.notifier_builder()
            .default_event_id(iox2.EventId.new(msg.EVENT_NEW_SAMPLE))
            .create(),
        )

    def send(self, message) -> int:
        """Sends a copy of the ctypes struct `message` (a loan would hand out a recycled
        chunk with old contents), then notifies; returns how many subscribers got it."""
        receivers = self.publisher.send_copy(message)
        self.notifier.notify()
        return receivers


class Inbox:
    """Subscriber side of one topic: attach `listener` to a WaitSet, `drain_latest` on wake."""

    def __init__(self, node, namespace: str, topic: str, payload):
        self.services = Services(node, namespace, topic, payload)
        self.payload = payload
        self.subscriber = _retry(node, lambda: self.services.pubsub.subscriber_builder().create())
        self.listener = _retry(node, lambda: self.services.event.listener_builder().create())
        self.received = 0

    def drain_latest(self):
        """Drains the listener (an undrained one wakes the WaitSet again at once), then every
        sample; returns a copy of the newest, or None."""
        self.listener.try_wait()
        latest = None
        while (sample := self.subscriber.receive()) is not None:
            latest = latest or self.payload()
            # payload() is a view into shared memory: copy it, then return the chunk now.
            ctypes.memmove(ctypes.addressof(latest), sample.payload_ptr, ctypes.sizeof(latest))
            sample.delete()
            self.received += 1
        return latest
