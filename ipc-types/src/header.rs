//! The header every message starts with, the one clock all processes stamp with, and the
//! receiver-side sequence check.
//!
//! `Header { seq: u64, stamp_ns: u64 }` is the first field of every message (offset 0, 16 bytes,
//! C: `struct { uint64_t seq; uint64_t stamp_ns; }`). `seq` counts the messages of one
//! publisher, starting at 0; `stamp_ns` is `CLOCK_MONOTONIC` in nanoseconds, taken by
//! [`now_ns`] when the message was built. `CLOCK_MONOTONIC` is system-wide, so the stamps of the
//! feed, the planner and the simulator are directly comparable (latency = receiver's `now_ns()`
//! minus the stamp), and a restarted publisher keeps stamping forward while its `seq`
//! restarts at 0 — which is how [`SeqTracker`] tells a restart from a regression.
//!
//! C/C++ equivalent of [`now_ns`]:
//! `struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1000000000ull + t.tv_nsec;`
//! (Rust's `std::time::Instant` reads the same clock on Linux but does not expose the value.)

#[cfg(feature = "iceoryx2")]
use iceoryx2::prelude::ZeroCopySend;

use crate::message::MessageError;

/// Sequence number and monotonic time stamp, first in every message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::Header")
)]
#[repr(C)]
pub struct Header {
    /// Per-publisher message counter, starting at 0.
    pub seq: u64,
    /// `CLOCK_MONOTONIC` (ns) when the message was built, from [`now_ns`].
    pub stamp_ns: u64,
}

impl Header {
    /// A header with sequence number `seq`, stamped now.
    pub fn now(seq: u64) -> Self {
        Self {
            seq,
            stamp_ns: now_ns(),
        }
    }

    /// Rejects a stamp more than `tolerance_ns` after `now_ns` (corrupted or foreign clock).
    pub fn check_stamp(
        field: &'static str,
        stamp_ns: u64,
        now_ns: u64,
        tolerance_ns: u64,
    ) -> Result<(), MessageError> {
        if stamp_ns > now_ns.saturating_add(tolerance_ns) {
            return Err(MessageError::FutureStamp {
                field,
                stamp_ns,
                now_ns,
            });
        }
        Ok(())
    }
}

impl Header {
    /// Rejects this header's stamp (field `header.stamp_ns`) when it is more than
    /// [`FUTURE_TOLERANCE_NS`] after `now_ns`: the first check of every message's `validate`.
    pub fn check_now(&self, now_ns: u64) -> Result<(), MessageError> {
        Self::check_stamp(
            "header.stamp_ns",
            self.stamp_ns,
            now_ns,
            FUTURE_TOLERANCE_NS,
        )
    }
}

/// How far in the future a stamp may be before a receiver rejects it (ns).
///
/// All processes read the same `CLOCK_MONOTONIC`, so a correct stamp is never in the future;
/// the tolerance only absorbs the reading order of two cores (1 ms).
pub const FUTURE_TOLERANCE_NS: u64 = 1_000_000;

/// `CLOCK_MONOTONIC` in nanoseconds: the one clock every message is stamped with.
pub fn now_ns() -> u64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut t) };
    if rc != 0 {
        return 0;
    }
    (t.tv_sec as u64)
        .saturating_mul(1_000_000_000)
        .saturating_add(t.tv_nsec as u64)
}

/// What [`SeqTracker::check`] concluded about an accepted message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeqEvent {
    /// The first message seen.
    First,
    /// The next message; `missed` messages were skipped since the last one (latest-value
    /// delivery drops intermediate samples on purpose, so this is information, not an error).
    Next {
        /// How many sequence numbers were skipped.
        missed: u64,
    },
    /// `seq` went back but the stamp went forward: the publisher restarted.
    Restarted,
}

/// Receiver-side sequence check of one publisher's stream.
///
/// Accepts a message when its `seq` grows and its stamp does not go back, or when its stamp
/// grows while `seq` does not (a restarted publisher, see [`SeqEvent::Restarted`]). Rejects a
/// repeat of the last message ([`MessageError::Duplicate`]) and anything else
/// ([`MessageError::SeqRegression`]); a rejected message leaves the tracker unchanged.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SeqTracker {
    last: Option<Header>,
}

impl SeqTracker {
    /// A tracker that has seen nothing.
    pub const fn new() -> Self {
        Self { last: None }
    }

    /// Checks `header` against the last accepted one and remembers it when accepted.
    pub fn check(&mut self, header: &Header) -> Result<SeqEvent, MessageError> {
        let Some(last) = self.last else {
            self.last = Some(*header);
            return Ok(SeqEvent::First);
        };
        let event = if header.seq > last.seq && header.stamp_ns >= last.stamp_ns {
            SeqEvent::Next {
                missed: header.seq - last.seq - 1,
            }
        } else if header.stamp_ns > last.stamp_ns {
            SeqEvent::Restarted
        } else if *header == last {
            return Err(MessageError::Duplicate { seq: header.seq });
        } else {
            return Err(MessageError::SeqRegression {
                last_seq: last.seq,
                last_stamp_ns: last.stamp_ns,
                seq: header.seq,
                stamp_ns: header.stamp_ns,
            });
        };
        self.last = Some(*header);
        Ok(event)
    }

    /// The last accepted header.
    pub fn last(&self) -> Option<Header> {
        self.last
    }

    /// Forgets the stream (e.g. after the receiver switched to another source).
    pub fn reset(&mut self) {
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::MessageErrorKind;

    fn h(seq: u64, stamp_ns: u64) -> Header {
        Header { seq, stamp_ns }
    }

    #[test]
    fn now_ns_is_monotonic_and_nonzero() {
        let a = now_ns();
        let b = now_ns();
        assert!(a > 0);
        assert!(b >= a);
    }

    #[test]
    fn seq_tracker_accepts_growth_and_counts_gaps() {
        let mut sut = SeqTracker::new();
        assert_eq!(sut.check(&h(5, 100)), Ok(SeqEvent::First));
        assert_eq!(sut.check(&h(6, 100)), Ok(SeqEvent::Next { missed: 0 }));
        assert_eq!(sut.check(&h(9, 200)), Ok(SeqEvent::Next { missed: 2 }));
        assert_eq!(sut.last(), Some(h(9, 200)));
    }

    #[test]
    fn seq_tracker_rejects_duplicate_and_regression_without_forgetting() {
        let mut sut = SeqTracker::new();
        sut.check(&h(3, 100)).unwrap();
        let dup = sut.check(&h(3, 100)).unwrap_err();
        assert_eq!(dup.kind(), MessageErrorKind::Duplicate);
        let back = sut.check(&h(2, 90)).unwrap_err();
        assert_eq!(back.kind(), MessageErrorKind::SeqRegression);
        let stamp_back = sut.check(&h(4, 99)).unwrap_err();
        assert_eq!(stamp_back.kind(), MessageErrorKind::SeqRegression);
        assert_eq!(sut.last(), Some(h(3, 100)));
    }

    #[test]
    fn seq_tracker_accepts_a_restarted_publisher() {
        let mut sut = SeqTracker::new();
        sut.check(&h(40, 1_000)).unwrap();
        assert_eq!(sut.check(&h(0, 2_000)), Ok(SeqEvent::Restarted));
        assert_eq!(sut.check(&h(1, 2_100)), Ok(SeqEvent::Next { missed: 0 }));
        sut.reset();
        assert_eq!(sut.check(&h(0, 0)), Ok(SeqEvent::First));
    }

    #[test]
    fn stamps_from_the_future_are_rejected_beyond_the_tolerance() {
        assert!(Header::check_stamp("header.stamp_ns", 1_500, 1_000, 500).is_ok());
        let err = Header::check_stamp("header.stamp_ns", 1_501, 1_000, 500).unwrap_err();
        assert_eq!(err.kind(), MessageErrorKind::FutureStamp);
        assert!(Header::check_stamp("x", u64::MAX, u64::MAX - 1, u64::MAX).is_ok());
    }
}
