//! What every message type shares: the [`Message`] trait (topic, header, validation) and the
//! errors a receiver reports, with a small [`MessageErrorKind`] so daemons can count and log
//! once per kind instead of once per bad sample.

use core::fmt::Debug;

use crate::header::Header;

/// What a message type must be to travel over iceoryx2: `ZeroCopySend` (with the `iceoryx2`
/// feature, which the `node-runtime` crate turns on), nothing without it, so that the pure
/// libraries can use the message types without depending on iceoryx2.
#[cfg(feature = "iceoryx2")]
pub trait Wire: iceoryx2::prelude::ZeroCopySend {}
#[cfg(feature = "iceoryx2")]
impl<T: iceoryx2::prelude::ZeroCopySend> Wire for T {}
/// What a message type must be to travel over iceoryx2 (nothing without the `iceoryx2`
/// feature).
#[cfg(not(feature = "iceoryx2"))]
pub trait Wire {}
#[cfg(not(feature = "iceoryx2"))]
impl<T> Wire for T {}

/// A message type that travels on one topic of a namespace.
pub trait Message: Debug + Copy + Wire + 'static {
    /// The topic (last service-name component), e.g. `"obstacles"`.
    const TOPIC: &'static str;

    /// The header (first field).
    fn header(&self) -> &Header;

    /// Everything a receiver must reject: counts above capacity, NaN/inf where a finite
    /// number is required, non-positive radii, unknown codes, stamps later than
    /// `now_ns` + [`crate::FUTURE_TOLERANCE_NS`]. Sequence regressions are the receiver's
    /// business ([`crate::SeqTracker`]).
    fn validate(&self, now_ns: u64) -> Result<(), MessageError>;
}

/// A slice did not fit the fixed capacity of a message array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{what}: {len} entries exceed the capacity of {capacity}")]
pub struct CapacityError {
    /// The array that overflowed, e.g. `"waypoints"`.
    pub what: &'static str,
    /// The slice length offered.
    pub len: usize,
    /// The array capacity.
    pub capacity: usize,
}

/// Why a received message (or stream of messages) was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MessageError {
    /// The count field is above the array capacity (only the clamped part is readable).
    #[error("{field} = {count} exceeds the capacity of {capacity}")]
    CountAboveCapacity {
        /// The count field.
        field: &'static str,
        /// Its value.
        count: u32,
        /// The array capacity.
        capacity: usize,
    },
    /// A number that must be finite (or at least not NaN) is not.
    #[error("{field}[{index}] = {value} is not finite")]
    NonFinite {
        /// The field.
        field: &'static str,
        /// Index into the array, 0 for scalars.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A radius is zero or negative.
    #[error("{field}[{index}] radius {value} is not > 0")]
    NonPositiveRadius {
        /// The field.
        field: &'static str,
        /// Index of the obstacle.
        index: usize,
        /// The radius.
        value: f64,
    },
    /// A quantity that cannot be negative is.
    #[error("{field} = {value} is negative")]
    Negative {
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A code or flag word has a value this version does not know.
    #[error("{field} = {value:#x} is not a known code")]
    UnknownCode {
        /// The field.
        field: &'static str,
        /// The value.
        value: u32,
    },
    /// A number lies outside the range this field allows (see the field's documentation).
    #[error("{field}[{index}] = {value} is outside [{lo}, {hi}]")]
    OutOfRange {
        /// The field.
        field: &'static str,
        /// Index into the array, 0 for scalars.
        index: usize,
        /// The value.
        value: f64,
        /// Smallest allowed value.
        lo: f64,
        /// Largest allowed value.
        hi: f64,
    },
    /// A path reported as followable has fewer than two waypoints.
    #[error("status OK with {count} waypoints (need at least 2)")]
    TooFewWaypoints {
        /// The waypoint count.
        count: u32,
    },
    /// A stamp lies in the future of the receiver's clock.
    #[error("{field} = {stamp_ns} ns is in the future (now {now_ns} ns)")]
    FutureStamp {
        /// The stamp field.
        field: &'static str,
        /// Its value.
        stamp_ns: u64,
        /// The receiver's `now_ns()`.
        now_ns: u64,
    },
    /// The same message (same seq and stamp) was received again.
    #[error("duplicate message seq {seq}")]
    Duplicate {
        /// Its sequence number.
        seq: u64,
    },
    /// The sequence went back without the stamp going forward.
    #[error("seq {seq} at {stamp_ns} ns after seq {last_seq} at {last_stamp_ns} ns")]
    SeqRegression {
        /// The last accepted seq.
        last_seq: u64,
        /// The last accepted stamp.
        last_stamp_ns: u64,
        /// The rejected seq.
        seq: u64,
        /// The rejected stamp.
        stamp_ns: u64,
    },
}

/// The kind of a [`MessageError`], to count and log once per kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MessageErrorKind {
    /// [`MessageError::CountAboveCapacity`].
    CountAboveCapacity,
    /// [`MessageError::NonFinite`].
    NonFinite,
    /// [`MessageError::NonPositiveRadius`].
    NonPositiveRadius,
    /// [`MessageError::Negative`].
    Negative,
    /// [`MessageError::UnknownCode`].
    UnknownCode,
    /// [`MessageError::OutOfRange`].
    OutOfRange,
    /// [`MessageError::TooFewWaypoints`].
    TooFewWaypoints,
    /// [`MessageError::FutureStamp`].
    FutureStamp,
    /// [`MessageError::Duplicate`].
    Duplicate,
    /// [`MessageError::SeqRegression`].
    SeqRegression,
}

impl MessageErrorKind {
    /// Every kind, in declaration order (index = `kind as usize`), for per-kind counters.
    pub const ALL: [MessageErrorKind; 10] = [
        Self::CountAboveCapacity,
        Self::NonFinite,
        Self::NonPositiveRadius,
        Self::Negative,
        Self::UnknownCode,
        Self::OutOfRange,
        Self::TooFewWaypoints,
        Self::FutureStamp,
        Self::Duplicate,
        Self::SeqRegression,
    ];

    /// A short snake_case name for logs and counters.
    pub const fn name(self) -> &'static str {
        match self {
            Self::CountAboveCapacity => "count_above_capacity",
            Self::NonFinite => "non_finite",
            Self::NonPositiveRadius => "non_positive_radius",
            Self::Negative => "negative",
            Self::UnknownCode => "unknown_code",
            Self::OutOfRange => "out_of_range",
            Self::TooFewWaypoints => "too_few_waypoints",
            Self::FutureStamp => "future_stamp",
            Self::Duplicate => "duplicate",
            Self::SeqRegression => "seq_regression",
        }
    }
}

impl MessageError {
    /// The kind of this error.
    pub const fn kind(&self) -> MessageErrorKind {
        match self {
            Self::CountAboveCapacity { .. } => MessageErrorKind::CountAboveCapacity,
            Self::NonFinite { .. } => MessageErrorKind::NonFinite,
            Self::NonPositiveRadius { .. } => MessageErrorKind::NonPositiveRadius,
            Self::Negative { .. } => MessageErrorKind::Negative,
            Self::UnknownCode { .. } => MessageErrorKind::UnknownCode,
            Self::OutOfRange { .. } => MessageErrorKind::OutOfRange,
            Self::TooFewWaypoints { .. } => MessageErrorKind::TooFewWaypoints,
            Self::FutureStamp { .. } => MessageErrorKind::FutureStamp,
            Self::Duplicate { .. } => MessageErrorKind::Duplicate,
            Self::SeqRegression { .. } => MessageErrorKind::SeqRegression,
        }
    }
}

/// `Err(NonFinite)` unless every value is finite.
pub(crate) fn finite(field: &'static str, values: &[f64]) -> Result<(), MessageError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(MessageError::NonFinite {
            field,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// `Err(NonFinite)` for NaN (infinities allowed, e.g. "no obstacle: clearance +inf").
pub(crate) fn not_nan(field: &'static str, value: f64) -> Result<(), MessageError> {
    if value.is_nan() {
        return Err(MessageError::NonFinite {
            field,
            index: 0,
            value,
        });
    }
    Ok(())
}

/// `Err(NonFinite)` for NaN, `Err(Negative)` below zero (+inf allowed).
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), MessageError> {
    not_nan(field, value)?;
    if value < 0.0 {
        return Err(MessageError::Negative { field, value });
    }
    Ok(())
}

/// `Err(OutOfRange)` unless `lo <= value <= hi` (NaN is out of every range).
pub(crate) fn in_range(
    field: &'static str,
    index: usize,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), MessageError> {
    if (lo..=hi).contains(&value) {
        return Ok(());
    }
    Err(MessageError::OutOfRange {
        field,
        index,
        value,
        lo,
        hi,
    })
}

/// `Err(OutOfRange)` unless `value` lies in the documented `range` ([`crate::ranges`]).
pub(crate) fn ranged(
    field: &'static str,
    index: usize,
    value: f64,
    range: &crate::ranges::Range,
) -> Result<(), MessageError> {
    if range.contains(value) {
        return Ok(());
    }
    Err(MessageError::OutOfRange {
        field,
        index,
        value,
        lo: range.lo,
        hi: range.hi,
    })
}

/// `Err(CountAboveCapacity)` when `count > capacity`.
pub(crate) fn count_fits(
    field: &'static str,
    count: u32,
    capacity: usize,
) -> Result<(), MessageError> {
    if count as usize > capacity {
        return Err(MessageError::CountAboveCapacity {
            field,
            count,
            capacity,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_indexed_in_declaration_order() {
        for (i, kind) in MessageErrorKind::ALL.iter().enumerate() {
            assert_eq!(*kind as usize, i);
        }
        let names: std::collections::BTreeSet<_> =
            MessageErrorKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(names.len(), MessageErrorKind::ALL.len());
    }

    #[test]
    fn helpers_reject_what_they_name() {
        assert_eq!(
            finite("w", &[1.0, f64::NAN]).unwrap_err().kind(),
            MessageErrorKind::NonFinite
        );
        assert!(matches!(
            finite("w", &[0.0, 1.0, f64::INFINITY]),
            Err(MessageError::NonFinite { index: 2, .. })
        ));
        assert!(not_nan("c", f64::INFINITY).is_ok());
        assert!(non_negative("d", -0.1).is_err());
        assert!(non_negative("d", f64::INFINITY).is_ok());
        assert!(count_fits("count", 65, 64).is_err());
        assert!(count_fits("count", 64, 64).is_ok());
        assert!(in_range("v", 0, 1.0, 0.0, 1.0).is_ok());
        assert_eq!(
            in_range("v", 3, f64::NAN, 0.0, 1.0).unwrap_err().kind(),
            MessageErrorKind::OutOfRange
        );
    }
}
