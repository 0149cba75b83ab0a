//! `replan/<namespace>/goal`: a request to drive to a new goal.
//!
//! Published by a launcher or an operator tool; read by the planner (plans to it) and the
//! simulator (reports it in `RobotState.goal_*`). `header.seq` increments per goal, so the
//! planner can tag each path with the goal it serves (`PlannedPath.goal_seq`).
//!
//! Wire layout (`#[repr(C)]`, no implicit padding, type name `"replan::Goal"`, 32 bytes,
//! alignment 8): `header` (`ReplanHeader`, offset 0), `x` (`double`, m, offset 16),
//! `y` (`double`, m, offset 24).
//!
//! ```c
//! typedef struct { ReplanHeader header; double x, y; } ReplanGoal;         /* "replan::Goal" */
//! ```
//! A receiver rejects a non-finite coordinate, one beyond ±[`crate::ranges::WORLD_LIMIT_M`] or a
//! stamp in its future ([`Goal::validate`]); the planner and the simulator also reject a goal
//! outside their scenario's bounds ([`Goal::validate_within`]): one WARN per kind, the last
//! good goal kept.

#[cfg(feature = "iceoryx2")]
use iceoryx2::prelude::ZeroCopySend;

use crate::header::Header;
use crate::message::{self, Message, MessageError};
use crate::ranges;
use crate::world::Point2;

/// A new goal request.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "iceoryx2", derive(ZeroCopySend), type_name("replan::Goal"))]
#[repr(C)]
pub struct Goal {
    /// Sequence number (one per goal) and stamp.
    pub header: Header,
    /// Goal x (m).
    pub x: f64,
    /// Goal y (m).
    pub y: f64,
}

const _: () = assert!(core::mem::size_of::<Goal>() == 32);

impl Goal {
    /// A goal request at `p`.
    pub fn new(header: Header, p: Point2) -> Self {
        Self {
            header,
            x: p.x,
            y: p.y,
        }
    }

    /// [`Message::validate`], and the goal inside the receiver's world `[lb, ub]²` (its
    /// scenario's `bounds`): what the planner and the simulator accept. A goal outside is an
    /// [`MessageError::OutOfRange`] naming the coordinate, the value and the bounds.
    pub fn validate_within(&self, now_ns: u64, [lb, ub]: [f64; 2]) -> Result<(), MessageError> {
        // The bounds first (they name the receiver's world), for finite coordinates (a NaN
        // stays a `NonFinite`).
        if self.x.is_finite() && self.y.is_finite() {
            message::in_range("goal.x", 0, self.x, lb, ub)?;
            message::in_range("goal.y", 0, self.y, lb, ub)?;
        }
        self.validate(now_ns)
    }

    /// The goal position.
    pub fn point(&self) -> Point2 {
        Point2::new(self.x, self.y)
    }
}

impl Message for Goal {
    const TOPIC: &'static str = crate::service::TOPIC_GOAL;

    fn header(&self) -> &Header {
        &self.header
    }

    fn validate(&self, now_ns: u64) -> Result<(), MessageError> {
        self.header.check_now(now_ns)?;
        message::finite("goal", &[self.x, self.y])?;
        message::ranged("goal.x", 0, self.x, ranges::message("Goal.x"))?;
        message::ranged("goal.y", 0, self.y, ranges::message("Goal.y"))
    }
}

#[cfg(test)]
mod tests {
    use core::mem::{align_of, offset_of, size_of};

    use super::*;
    use crate::message::MessageErrorKind;

    #[test]
    fn layout_is_the_documented_one() {
        assert_eq!(size_of::<Goal>(), 32);
        assert_eq!(align_of::<Goal>(), 8);
        assert_eq!(offset_of!(Goal, x), 16);
        assert_eq!(offset_of!(Goal, y), 24);
    }

    #[test]
    fn validate_accepts_finite_and_rejects_non_finite_or_future() {
        let sut = Goal::new(
            Header {
                seq: 2,
                stamp_ns: 10,
            },
            Point2::new(3.0, 1.5),
        );
        assert_eq!(sut.point(), Point2::new(3.0, 1.5));
        assert!(sut.validate(10).is_ok());
        let bad = Goal { y: f64::NAN, ..sut };
        assert!(matches!(
            bad.validate(10),
            Err(MessageError::NonFinite { index: 1, .. })
        ));
        let future = Goal {
            header: Header {
                seq: 2,
                stamp_ns: 10 + 2 * crate::header::FUTURE_TOLERANCE_NS,
            },
            ..sut
        };
        assert_eq!(
            future.validate(10).unwrap_err().kind(),
            MessageErrorKind::FutureStamp
        );
    }
}
