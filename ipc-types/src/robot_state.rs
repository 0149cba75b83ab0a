//! `replan/<namespace>/robot_state`: the simulated robot's state, once per simulator step.
//!
//! Published by `robot-sim`; read by the planner (odometry pose = where to plan from) and by
//! launchers and soak monitors (ground truth, status, collisions).
//!
//! Wire layout (`#[repr(C)]`, no implicit padding, type name `"replan::RobotState.v2"`,
//! 136 bytes, alignment 8). Version 2 added the status bits 32 to 256; a peer of version 1
//! (`"replan::RobotState"`) fails to connect instead of rejecting every state.
//!
//! | offset | field | C type | unit / meaning |
//! |---|---|---|---|
//! | 0 | `header` | `ReplanHeader` | seq, `CLOCK_MONOTONIC` ns |
//! | 16 | `odom` | `ReplanPoseWire` | `{ double x, y, theta; }` m, m, rad: encoder odometry estimate |
//! | 40 | `truth` | `ReplanPoseWire` | ground-truth pose (collisions are judged on it) |
//! | 64 | `v_mps` | `double` | linear velocity m/s |
//! | 72 | `omega_radps` | `double` | angular velocity rad/s, counter-clockwise |
//! | 80 | `distance_m` | `double` | ground-truth distance travelled on the current trip (a new goal restarts it), ≥ 0 |
//! | 88 | `goal_x`, `goal_y` | `double` ×2 | current goal (m); meaningless when `goal_seq` = [`NO_SEQ`] |
//! | 104 | `goal_seq` | `uint64_t` | `Goal.header.seq` being pursued (0: the scenario's goal), or [`NO_SEQ`] |
//! | 112 | `path_seq` | `uint64_t` | `PlannedPath.header.seq` of the latest accepted path (followed unless a stop bit is set), or [`NO_SEQ`] |
//! | 120 | `status` | `uint32_t` | bit flags `ROBOT_*` below |
//! | 124 | `collisions` | `uint32_t` | ground-truth collision episodes so far |
//! | 128 | `min_clearance_m` | `double` | smallest ground-truth clearance so far (+inf: none) |
//!
//! Status bits: [`ROBOT_REACHED`] = 1, [`ROBOT_STOPPED_STALE`] = 2 (path or obstacles too
//! old), [`ROBOT_STOPPED_UNSAFE`] = 4 (the path is not collision-free), [`ROBOT_STOPPED_NO_PATH`]
//! = 8 (no path to follow), [`ROBOT_COLLIDING`] = 16 (in collision right now),
//! [`ROBOT_WAITING`] = 32 (at the end of a standoff path, waiting for the covered goal to
//! clear), [`ROBOT_SAFETY_SLOW`] = 64 and [`ROBOT_SAFETY_STOP`] = 128 (the reactive safety
//! layer slowed or stopped the robot: an obstacle's predicted position is within reach of
//! the next fraction of a second of its path), [`ROBOT_EVADING`] = 256 (following an evasive
//! path). `robot-sim` sets at most one of `ROBOT_REACHED`, `ROBOT_WAITING` and the
//! `ROBOT_STOPPED_*` bits (none of them: it is following the path), plus any of the others.
//! Other bits are
//! rejected by [`RobotState::validate`], as are non-finite poses, velocities, goal or distance,
//! a negative distance, a NaN clearance, a stamp in the future, and every value outside its
//! documented range ([`crate::ranges::MESSAGES`]: positions within ±10 km, headings within one
//! turn either way, `|v_mps|` ≤ [`crate::ranges::MAX_ROBOT_SPEED_MPS`], `|omega_radps|` ≤
//! [`crate::ranges::MAX_ROBOT_TURN_RATE_RADPS`], clearance ≥
//! [`crate::ranges::MIN_CLEARANCE_M`]).

#[cfg(feature = "iceoryx2")]
use iceoryx2::prelude::ZeroCopySend;

use crate::header::Header;
use crate::message::{self, Message, MessageError};
use crate::ranges;
use crate::world::{Point2, Pose2};

/// "No such message": the value of `goal_seq`/`path_seq` before any goal or path.
pub const NO_SEQ: u64 = u64::MAX;

/// The goal is reached (within the simulator's tolerance).
pub const ROBOT_REACHED: u32 = 1 << 0;
/// Stopped: the path or the obstacle set is older than the simulator's staleness limit.
pub const ROBOT_STOPPED_STALE: u32 = 1 << 1;
/// Stopped: the current path is marked unsafe.
pub const ROBOT_STOPPED_UNSAFE: u32 = 1 << 2;
/// Stopped: there is no path to follow.
pub const ROBOT_STOPPED_NO_PATH: u32 = 1 << 3;
/// The ground-truth disc overlaps an obstacle right now.
pub const ROBOT_COLLIDING: u32 = 1 << 4;
/// At the end of a standoff path: the goal is covered, the robot waits for it to clear.
pub const ROBOT_WAITING: u32 = 1 << 5;
/// The reactive safety layer limits the speed (an obstacle is near the path ahead).
pub const ROBOT_SAFETY_SLOW: u32 = 1 << 6;
/// The reactive safety layer stopped the robot (an obstacle would be within reach).
pub const ROBOT_SAFETY_STOP: u32 = 1 << 7;
/// Following an evasive path.
pub const ROBOT_EVADING: u32 = 1 << 8;
/// Every status bit this version knows.
pub const ROBOT_KNOWN_STATUS: u32 = ROBOT_REACHED
    | ROBOT_STOPPED_STALE
    | ROBOT_STOPPED_UNSAFE
    | ROBOT_STOPPED_NO_PATH
    | ROBOT_COLLIDING
    | ROBOT_WAITING
    | ROBOT_SAFETY_SLOW
    | ROBOT_SAFETY_STOP
    | ROBOT_EVADING;

/// A planar pose on the wire (m, m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::PoseWire")
)]
#[repr(C)]
pub struct PoseWire {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad, counter-clockwise from +x).
    pub theta: f64,
}

impl From<Pose2> for PoseWire {
    fn from(p: Pose2) -> Self {
        Self {
            x: p.x,
            y: p.y,
            theta: p.theta,
        }
    }
}

impl From<PoseWire> for Pose2 {
    fn from(p: PoseWire) -> Self {
        Pose2::new(p.x, p.y, p.theta)
    }
}

/// The robot's state after one simulator step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::RobotState.v2")
)]
#[repr(C)]
pub struct RobotState {
    /// Sequence number and stamp.
    pub header: Header,
    /// Odometry estimate (what the planner plans from).
    pub odom: PoseWire,
    /// Ground truth.
    pub truth: PoseWire,
    /// Linear velocity (m/s).
    pub v_mps: f64,
    /// Angular velocity (rad/s).
    pub omega_radps: f64,
    /// Ground-truth distance travelled on the current trip (m).
    pub distance_m: f64,
    /// Goal x (m).
    pub goal_x: f64,
    /// Goal y (m).
    pub goal_y: f64,
    /// Seq of the goal pursued (0: the scenario goal), or [`NO_SEQ`].
    pub goal_seq: u64,
    /// Seq of the latest accepted path, or [`NO_SEQ`].
    pub path_seq: u64,
    /// `ROBOT_*` bit flags.
    pub status: u32,
    /// Collision episodes so far (ground truth).
    pub collisions: u32,
    /// Smallest ground-truth clearance so far (m); +inf before any obstacle is known.
    pub min_clearance_m: f64,
}

const _: () = assert!(core::mem::size_of::<RobotState>() == 136);

impl Default for RobotState {
    fn default() -> Self {
        Self {
            header: Header::default(),
            odom: PoseWire::default(),
            truth: PoseWire::default(),
            v_mps: 0.0,
            omega_radps: 0.0,
            distance_m: 0.0,
            goal_x: 0.0,
            goal_y: 0.0,
            goal_seq: NO_SEQ,
            path_seq: NO_SEQ,
            status: 0,
            collisions: 0,
            min_clearance_m: f64::INFINITY,
        }
    }
}

impl RobotState {
    /// The goal being pursued, if any.
    pub fn goal(&self) -> Option<Point2> {
        (self.goal_seq != NO_SEQ).then(|| Point2::new(self.goal_x, self.goal_y))
    }

    /// True when every bit of `flags` is set in `status`.
    pub fn has(&self, flags: u32) -> bool {
        self.status & flags == flags
    }
}

impl Message for RobotState {
    const TOPIC: &'static str = crate::service::TOPIC_ROBOT_STATE;

    fn header(&self) -> &Header {
        &self.header
    }

    fn validate(&self, now_ns: u64) -> Result<(), MessageError> {
        self.header.check_now(now_ns)?;
        message::finite("odom", &[self.odom.x, self.odom.y, self.odom.theta])?;
        message::finite("truth", &[self.truth.x, self.truth.y, self.truth.theta])?;
        message::finite("velocity", &[self.v_mps, self.omega_radps])?;
        let ranged = [
            ("odom", 0, self.odom.x, "RobotState.odom.x/y"),
            ("odom", 1, self.odom.y, "RobotState.odom.x/y"),
            ("odom", 2, self.odom.theta, "RobotState.odom.theta"),
            ("truth", 0, self.truth.x, "RobotState.truth.x/y"),
            ("truth", 1, self.truth.y, "RobotState.truth.x/y"),
            ("truth", 2, self.truth.theta, "RobotState.truth.theta"),
            ("velocity", 0, self.v_mps, "RobotState.v_mps"),
            ("velocity", 1, self.omega_radps, "RobotState.omega_radps"),
        ];
        for (field, index, v, range) in ranged {
            message::ranged(field, index, v, ranges::message(range))?;
        }
        message::finite("distance_m", &[self.distance_m])?;
        message::non_negative("distance_m", self.distance_m)?;
        if self.goal_seq != NO_SEQ {
            message::finite("goal", &[self.goal_x, self.goal_y])?;
            for (index, v) in [self.goal_x, self.goal_y].into_iter().enumerate() {
                message::ranged("goal", index, v, ranges::message("RobotState.goal_x/y"))?;
            }
        }
        if self.status & !ROBOT_KNOWN_STATUS != 0 {
            return Err(MessageError::UnknownCode {
                field: "status",
                value: self.status,
            });
        }
        message::not_nan("min_clearance_m", self.min_clearance_m)?;
        message::ranged(
            "min_clearance_m",
            0,
            self.min_clearance_m,
            ranges::message("RobotState.min_clearance_m"),
        )
    }
}

#[cfg(test)]
mod tests {
    use core::mem::{align_of, offset_of, size_of};

    use super::*;
    use crate::message::MessageErrorKind;

    type Case = (fn(&mut RobotState), MessageErrorKind);

    fn valid() -> RobotState {
        RobotState {
            header: Header {
                seq: 7,
                stamp_ns: 500,
            },
            odom: Pose2::new(1.0, 2.0, 0.1).into(),
            truth: Pose2::new(1.01, 2.0, 0.1).into(),
            v_mps: 0.5,
            omega_radps: -0.2,
            distance_m: 3.0,
            goal_x: 6.0,
            goal_y: 6.0,
            goal_seq: 0,
            path_seq: 4,
            status: ROBOT_STOPPED_STALE,
            collisions: 0,
            min_clearance_m: 0.4,
        }
    }

    #[test]
    fn layout_is_the_documented_one() {
        assert_eq!(size_of::<RobotState>(), 136);
        assert_eq!(align_of::<RobotState>(), 8);
        assert_eq!(size_of::<PoseWire>(), 24);
        let offsets = [
            offset_of!(RobotState, odom),
            offset_of!(RobotState, truth),
            offset_of!(RobotState, v_mps),
            offset_of!(RobotState, omega_radps),
            offset_of!(RobotState, distance_m),
            offset_of!(RobotState, goal_x),
            offset_of!(RobotState, goal_y),
            offset_of!(RobotState, goal_seq),
            offset_of!(RobotState, path_seq),
            offset_of!(RobotState, status),
            offset_of!(RobotState, collisions),
            offset_of!(RobotState, min_clearance_m),
        ];
        assert_eq!(
            offsets,
            [16, 40, 64, 72, 80, 88, 96, 104, 112, 120, 124, 128]
        );
    }

    #[test]
    fn default_has_no_goal_no_path_and_validates() {
        let sut = RobotState::default();
        assert_eq!(sut.goal(), None);
        assert_eq!(sut.path_seq, NO_SEQ);
        assert!(sut.validate(0).is_ok());
        assert_eq!(valid().goal(), Some(Point2::new(6.0, 6.0)));
        assert!(valid().has(ROBOT_STOPPED_STALE));
        assert!(!valid().has(ROBOT_STOPPED_STALE | ROBOT_REACHED));
    }

    #[test]
    fn validate_rejects_what_a_receiver_must_not_use() {
        let cases: [Case; 15] = [
            (|s| s.odom.x = f64::NAN, MessageErrorKind::NonFinite),
            // Well-formed but absurd (issue 15): mm/s, degrees, a goal in mm, garbage.
            (|s| s.v_mps = 500.0, MessageErrorKind::OutOfRange),
            (|s| s.omega_radps = -180.0, MessageErrorKind::OutOfRange),
            (|s| s.odom.theta = 90.0, MessageErrorKind::OutOfRange),
            (|s| s.truth.theta = -7.0, MessageErrorKind::OutOfRange),
            (|s| s.goal_x = 6000.0e3, MessageErrorKind::OutOfRange),
            (|s| s.min_clearance_m = -1e9, MessageErrorKind::OutOfRange),
            (
                |s| s.truth.theta = f64::INFINITY,
                MessageErrorKind::NonFinite,
            ),
            (|s| s.v_mps = f64::NAN, MessageErrorKind::NonFinite),
            (|s| s.distance_m = -1.0, MessageErrorKind::Negative),
            (
                |s| s.distance_m = f64::INFINITY,
                MessageErrorKind::NonFinite,
            ),
            (|s| s.goal_y = f64::NAN, MessageErrorKind::NonFinite),
            (|s| s.status = 1 << 9, MessageErrorKind::UnknownCode),
            (
                |s| s.min_clearance_m = f64::NAN,
                MessageErrorKind::NonFinite,
            ),
            (
                |s| s.header.stamp_ns = u64::MAX,
                MessageErrorKind::FutureStamp,
            ),
        ];
        assert!(valid().validate(500).is_ok());
        for (mutate, kind) in cases {
            let mut sut = valid();
            mutate(&mut sut);
            assert_eq!(sut.validate(500).unwrap_err().kind(), kind, "{sut:?}");
        }
    }

    #[test]
    fn goal_coordinates_are_ignored_without_a_goal() {
        let mut sut = valid();
        sut.goal_seq = NO_SEQ;
        sut.goal_x = f64::NAN;
        assert!(sut.validate(500).is_ok());
    }
}
