//! `replan/<namespace>/path`: the planner's answer for one planning cycle.
//!
//! Published by `planner-daemon` after every cycle; read by the simulator (follows it) and by
//! monitors. It names its inputs (`obstacles_*`, `state_*`, `goal_seq`) so a receiver can
//! measure end-to-end latency and tell which world the path was planned for.
//!
//! Wire layout (`#[repr(C)]`, no implicit padding, type name `"replan::PlannedPath.v2"`,
//! 2192 bytes, alignment 8). Version 2 added `phase`, `reason` and the statuses
//! [`PATH_STANDOFF`] and [`PATH_EVADE`]; a peer of version 1 (`"replan::PlannedPath"`, 2184
//! bytes) fails to connect instead of misreading.
//!
//! | offset | field | C type | unit / meaning |
//! |---|---|---|---|
//! | 0 | `header` | `ReplanHeader` | seq, `CLOCK_MONOTONIC` ns when published |
//! | 16 | `obstacles_seq`, `obstacles_stamp_ns` | `uint64_t` ×2 | header of the snapshot planned against |
//! | 32 | `state_seq`, `state_stamp_ns` | `uint64_t` ×2 | header of the robot state planned from |
//! | 48 | `goal_seq` | `uint64_t` | seq of the goal planned to (0 = the scenario goal; `NO_SEQ` is read as 0) |
//! | 56 | `cost` | `double` | objective value (+inf allowed: no feasible path) |
//! | 64 | `length_m` | `double` | polyline length, m |
//! | 72 | `duration_s` | `double` | travel time (SPEC §3), s |
//! | 80 | `min_clearance_m` | `double` | smallest clearance to the *inflated* obstacles, m (< 0: penetrates) |
//! | 88 | `planning_ns`, `budget_ns` | `uint64_t` ×2 | time from the snapshot's acceptance to the path (the cycle's decision and planning) / the budget, ns |
//! | 104 | `evals`, `iterations` | `uint64_t` ×2 | objective evaluations / optimizer iterations |
//! | 120 | `status` | `uint32_t` | [`PATH_OK`] 0, [`PATH_UNSAFE`] 1, [`PATH_NO_PATH`] 2, [`PATH_STALE`] 3, [`PATH_STANDOFF`] 4, [`PATH_EVADE`] 5 |
//! | 124 | `algorithm` | `uint32_t` | `ALGORITHM_*` code, see [`algorithm_name`] |
//! | 128 | `count` | `uint32_t` | waypoints in use, ≤ 128 (receivers clamp) |
//! | 132 | `phase` | `uint32_t` | [`PATH_PHASE_FINAL`] 0: the answer at the end of the budget; [`PATH_PHASE_EARLY`] 1: a safe path published at once because the snapshot invalidated the current one, a final one follows |
//! | 136 | `reason` | `uint32_t` | why the status is what it is, `PATH_REASON_*` (0 for OK) |
//! | 140 | `_pad` | `uint32_t` | 0 |
//! | 144 | `waypoints[128]` | `double[128][2]` | `{x, y}` m, start first, goal (or standoff / evasion point) last |
//!
//! A controller follows a path whose status is followable ([`path_is_followable`]: OK,
//! STANDOFF or EVADE), whose `goal_seq` is its goal and whose stamp is fresh; at the end of a
//! STANDOFF path it waits (the goal is covered, the planner sends the rest when it clears).
//!
//! A receiver rejects a path whose `count` exceeds 128, a non-finite waypoint or one beyond
//! ±[`crate::ranges::WORLD_LIMIT_M`], a NaN or negative
//! cost/length/duration, a NaN clearance, an unknown status, phase, reason or algorithm, a
//! followable status with fewer than 2 waypoints, or any of its three stamps in its future
//! ([`PlannedPath::validate`]).

#[cfg(feature = "iceoryx2")]
use iceoryx2::prelude::ZeroCopySend;

use crate::header::{FUTURE_TOLERANCE_NS, Header};
use crate::message::{self, CapacityError, Message, MessageError};
use crate::ranges;
use crate::robot_state::NO_SEQ;
use crate::world::Point2;

/// Capacity of [`PlannedPath::waypoints`].
pub const MAX_WAYPOINTS: usize = 128;

/// The path is collision-free against the inflated snapshot: follow it.
pub const PATH_OK: u32 = 0;
/// The best path found is not collision-free: do not follow it blindly.
pub const PATH_UNSAFE: u32 = 1;
/// The goal is unreachable (e.g. enclosed, or start/goal inside an obstacle).
pub const PATH_NO_PATH: u32 = 2;
/// The planner has had no fresh obstacle snapshot for its stale age: the last path is
/// re-published with this status, and must not be followed.
pub const PATH_STALE: u32 = 3;
/// The goal (or the only way to it) is covered by an obstacle: the path leads, collision-free,
/// to the reachable free point nearest the goal, at a standoff; follow it and wait there.
pub const PATH_STANDOFF: u32 = 4;
/// An obstacle's predicted region will reach the robot where it stands (stopped, waiting or
/// at its goal): the path leads, collision-free, to the nearby point with the best predicted
/// clearance; follow it.
pub const PATH_EVADE: u32 = 5;
/// The largest known status.
const PATH_STATUS_MAX: u32 = PATH_EVADE;

/// True for the statuses a controller follows: OK, STANDOFF and EVADE.
pub const fn path_is_followable(status: u32) -> bool {
    matches!(status, PATH_OK | PATH_STANDOFF | PATH_EVADE)
}

/// [`PlannedPath::phase`]: the answer at the end of the planning budget.
pub const PATH_PHASE_FINAL: u32 = 0;
/// [`PlannedPath::phase`]: a safe path published early (within a few ms of the snapshot)
/// because the snapshot invalidated the current path; the final one follows.
pub const PATH_PHASE_EARLY: u32 = 1;

/// [`PlannedPath::reason`]: nothing to explain (status OK).
pub const PATH_REASON_NONE: u32 = 0;
/// The goal lies inside an (inflated) obstacle.
pub const PATH_REASON_GOAL_COVERED: u32 = 1;
/// No collision-free path to the goal exists among the obstacles (exact solver).
pub const PATH_REASON_GOAL_WALLED_IN: u32 = 2;
/// The start (the robot) lies inside an obstacle (not merely inside the margin).
pub const PATH_REASON_START_COVERED: u32 = 3;
/// A collision-free path exists, but the planner found none within its budget.
pub const PATH_REASON_NOT_FOUND: u32 = 4;
/// No fresh obstacle snapshot (status STALE).
pub const PATH_REASON_STALE: u32 = 5;
/// An obstacle's predicted region will reach the robot (status EVADE).
pub const PATH_REASON_THREATENED: u32 = 6;
/// Status OK: the planner's time budget ran out before it found a collision-free path, and
/// the current path, still collision-free on this snapshot from where the robot is, is
/// published again (from the robot on).
pub const PATH_REASON_HELD: u32 = 7;
/// The largest known reason.
const PATH_REASON_MAX: u32 = PATH_REASON_HELD;

const PATH_REASON_NAMES: [&str; 8] = [
    "none",
    "goal_covered",
    "goal_walled_in",
    "start_covered",
    "not_found",
    "stale",
    "threatened",
    "held",
];

/// The snake_case name of a `PATH_REASON_*` code (`None` for an unknown code).
pub fn path_reason_name(reason: u32) -> Option<&'static str> {
    PATH_REASON_NAMES.get(reason as usize).copied()
}

const PATH_STATUS_NAMES: [&str; 6] = ["OK", "UNSAFE", "NO_PATH", "STALE", "STANDOFF", "EVADE"];

/// The name of a `PATH_*` status (`None` for an unknown code).
pub fn path_status_name(status: u32) -> Option<&'static str> {
    PATH_STATUS_NAMES.get(status as usize).copied()
}

/// No optimizer ran (e.g. `PATH_NO_PATH` decided up front).
pub const ALGORITHM_NONE: u32 = 0;
/// The hybrid Harris Hawks / African Vulture optimizer.
pub const ALGORITHM_HHO_AVOA: u32 = 1;
/// Harris Hawks optimization.
pub const ALGORITHM_HHO: u32 = 2;
/// African Vultures optimization.
pub const ALGORITHM_AVOA: u32 = 3;
/// Whale optimization.
pub const ALGORITHM_WOA: u32 = 4;
/// Grey wolf optimizer.
pub const ALGORITHM_GWO: u32 = 5;
/// Sine cosine algorithm.
pub const ALGORITHM_SCA: u32 = 6;
/// The exact tangent-graph shortest path (SPEC §8).
pub const ALGORITHM_EXACT: u32 = 7;

const ALGORITHM_NAMES: [&str; 8] = [
    "none", "HHO-AVOA", "HHO", "AVOA", "WOA", "GWO", "SCA", "exact",
];

/// The display name of an `ALGORITHM_*` code (`None` for an unknown code).
pub fn algorithm_name(code: u32) -> Option<&'static str> {
    ALGORITHM_NAMES.get(code as usize).copied()
}

/// The `ALGORITHM_*` code of a display name, case-insensitive (`"hho-avoa"` → 1).
pub fn algorithm_code_named(name: &str) -> Option<u32> {
    ALGORITHM_NAMES
        .iter()
        .position(|n| n.eq_ignore_ascii_case(name))
        .map(|i| i as u32)
}

/// One planning cycle's path and the facts about how it was made.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::PlannedPath.v2")
)]
#[repr(C)]
pub struct PlannedPath {
    /// Sequence number and stamp.
    pub header: Header,
    /// `seq` of the obstacle snapshot planned against.
    pub obstacles_seq: u64,
    /// `stamp_ns` of that snapshot.
    pub obstacles_stamp_ns: u64,
    /// `seq` of the robot state planned from.
    pub state_seq: u64,
    /// `stamp_ns` of that state.
    pub state_stamp_ns: u64,
    /// `seq` of the goal planned to: 0 for the scenario's own goal (until a `Goal` message
    /// with seq >= 1 arrives); receivers read [`NO_SEQ`] as 0 too.
    pub goal_seq: u64,
    /// Objective value.
    pub cost: f64,
    /// Polyline length (m).
    pub length_m: f64,
    /// Travel duration (s).
    pub duration_s: f64,
    /// Smallest clearance to the inflated obstacles (m).
    pub min_clearance_m: f64,
    /// Time from the planner's acceptance of the snapshot to this path (ns): the cycle's
    /// decision (standoff and evasion searches) and its planning call, on one clock.
    pub planning_ns: u64,
    /// Planning budget (ns).
    pub budget_ns: u64,
    /// Objective evaluations.
    pub evals: u64,
    /// Optimizer iterations.
    pub iterations: u64,
    /// `PATH_*` code.
    pub status: u32,
    /// `ALGORITHM_*` code.
    pub algorithm: u32,
    /// Waypoints in use (clamped to [`MAX_WAYPOINTS`] on read).
    pub count: u32,
    /// `PATH_PHASE_*` code: final (end of the budget) or early.
    pub phase: u32,
    /// `PATH_REASON_*` code: why the status is what it is.
    pub reason: u32,
    /// Explicit padding, 0.
    pub _pad: u32,
    /// Waypoints `[x, y]` (m), start first, goal last; only the first `count` are meaningful.
    pub waypoints: [[f64; 2]; MAX_WAYPOINTS],
}

const _: () = assert!(core::mem::size_of::<PlannedPath>() == 2192);

impl Default for PlannedPath {
    fn default() -> Self {
        Self {
            header: Header::default(),
            obstacles_seq: NO_SEQ,
            obstacles_stamp_ns: 0,
            state_seq: NO_SEQ,
            state_stamp_ns: 0,
            goal_seq: NO_SEQ,
            cost: f64::INFINITY,
            length_m: 0.0,
            duration_s: 0.0,
            min_clearance_m: f64::INFINITY,
            planning_ns: 0,
            budget_ns: 0,
            evals: 0,
            iterations: 0,
            status: PATH_NO_PATH,
            algorithm: ALGORITHM_NONE,
            count: 0,
            phase: PATH_PHASE_FINAL,
            reason: PATH_REASON_NONE,
            _pad: 0,
            waypoints: [[0.0; 2]; MAX_WAYPOINTS],
        }
    }
}

impl PlannedPath {
    /// A path through `waypoints`; every other field is the default (status `PATH_NO_PATH`
    /// until the planner sets it).
    pub fn from_slice(header: Header, waypoints: &[Point2]) -> Result<Self, CapacityError> {
        let mut sut = Self {
            header,
            ..Self::default()
        };
        sut.set_waypoints(waypoints)?;
        Ok(sut)
    }

    /// Replaces the waypoints (the rest of the array is zeroed).
    pub fn set_waypoints(&mut self, waypoints: &[Point2]) -> Result<(), CapacityError> {
        if waypoints.len() > MAX_WAYPOINTS {
            return Err(CapacityError {
                what: "waypoints",
                len: waypoints.len(),
                capacity: MAX_WAYPOINTS,
            });
        }
        self.waypoints = [[0.0; 2]; MAX_WAYPOINTS];
        for (slot, p) in self.waypoints.iter_mut().zip(waypoints) {
            *slot = [p.x, p.y];
        }
        self.count = waypoints.len() as u32;
        Ok(())
    }

    /// The waypoints in use; a corrupted `count` is clamped to [`MAX_WAYPOINTS`].
    pub fn as_slice(&self) -> &[[f64; 2]] {
        &self.waypoints[..(self.count as usize).min(MAX_WAYPOINTS)]
    }

    /// The waypoints in use as points.
    pub fn points(&self) -> impl ExactSizeIterator<Item = Point2> + '_ {
        self.as_slice().iter().map(|&[x, y]| Point2::new(x, y))
    }
}

impl Message for PlannedPath {
    const TOPIC: &'static str = crate::service::TOPIC_PATH;

    fn header(&self) -> &Header {
        &self.header
    }

    fn validate(&self, now_ns: u64) -> Result<(), MessageError> {
        let tol = FUTURE_TOLERANCE_NS;
        self.header.check_now(now_ns)?;
        Header::check_stamp("obstacles_stamp_ns", self.obstacles_stamp_ns, now_ns, tol)?;
        Header::check_stamp("state_stamp_ns", self.state_stamp_ns, now_ns, tol)?;
        message::count_fits("count", self.count, MAX_WAYPOINTS)?;
        for (field, value, max) in [
            ("status", self.status, PATH_STATUS_MAX),
            ("phase", self.phase, PATH_PHASE_EARLY),
            ("reason", self.reason, PATH_REASON_MAX),
        ] {
            if value > max {
                return Err(MessageError::UnknownCode { field, value });
            }
        }
        if algorithm_name(self.algorithm).is_none() {
            return Err(MessageError::UnknownCode {
                field: "algorithm",
                value: self.algorithm,
            });
        }
        message::non_negative("cost", self.cost)?;
        message::non_negative("length_m", self.length_m)?;
        message::non_negative("duration_s", self.duration_s)?;
        message::not_nan("min_clearance_m", self.min_clearance_m)?;
        for (index, w) in self.as_slice().iter().enumerate() {
            if let Some(&value) = w.iter().find(|v| !v.is_finite()) {
                return Err(MessageError::NonFinite {
                    field: "waypoints",
                    index,
                    value,
                });
            }
            for v in w {
                message::ranged(
                    "waypoints",
                    index,
                    *v,
                    ranges::message("PlannedPath.waypoints"),
                )?;
            }
        }
        if path_is_followable(self.status) && self.count < 2 {
            return Err(MessageError::TooFewWaypoints { count: self.count });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use core::mem::{align_of, offset_of, size_of};

    use super::*;
    use crate::message::MessageErrorKind;

    type Case = (fn(&mut PlannedPath), MessageErrorKind);

    fn points(n: usize) -> Vec<Point2> {
        (0..n)
            .map(|i| Point2::new(i as f64 * 0.1, 2.0 - i as f64 * 0.01))
            .collect()
    }

    fn valid() -> PlannedPath {
        let mut sut = PlannedPath::from_slice(
            Header {
                seq: 3,
                stamp_ns: 900,
            },
            &points(5),
        )
        .unwrap();
        sut.status = PATH_OK;
        sut.algorithm = ALGORITHM_HHO_AVOA;
        sut.cost = 8.1;
        sut.length_m = 8.0;
        sut.duration_s = 16.5;
        sut.min_clearance_m = 0.05;
        sut.obstacles_stamp_ns = 800;
        sut.state_stamp_ns = 850;
        sut
    }

    #[test]
    fn layout_is_the_documented_one() {
        assert_eq!(size_of::<PlannedPath>(), 2192);
        assert_eq!(align_of::<PlannedPath>(), 8);
        let offsets = [
            offset_of!(PlannedPath, obstacles_seq),
            offset_of!(PlannedPath, state_seq),
            offset_of!(PlannedPath, goal_seq),
            offset_of!(PlannedPath, cost),
            offset_of!(PlannedPath, min_clearance_m),
            offset_of!(PlannedPath, planning_ns),
            offset_of!(PlannedPath, evals),
            offset_of!(PlannedPath, status),
            offset_of!(PlannedPath, algorithm),
            offset_of!(PlannedPath, count),
            offset_of!(PlannedPath, phase),
            offset_of!(PlannedPath, reason),
            offset_of!(PlannedPath, _pad),
            offset_of!(PlannedPath, waypoints),
        ];
        assert_eq!(
            offsets,
            [
                16, 32, 48, 56, 80, 88, 104, 120, 124, 128, 132, 136, 140, 144
            ]
        );
    }

    #[test]
    fn from_slice_round_trips_at_0_1_and_max() {
        for n in [0, 1, MAX_WAYPOINTS] {
            let p = points(n);
            let sut = PlannedPath::from_slice(Header::default(), &p).unwrap();
            assert_eq!(sut.as_slice().len(), n);
            assert_eq!(sut.points().collect::<Vec<_>>(), p);
        }
    }

    #[test]
    fn from_slice_above_max_is_a_capacity_error() {
        let err =
            PlannedPath::from_slice(Header::default(), &points(MAX_WAYPOINTS + 1)).unwrap_err();
        assert_eq!(err.len, MAX_WAYPOINTS + 1);
        assert_eq!(err.capacity, MAX_WAYPOINTS);
    }

    #[test]
    fn corrupted_count_is_clamped_on_read() {
        let mut sut = valid();
        sut.count = 1_000;
        assert_eq!(sut.points().len(), MAX_WAYPOINTS);
        assert_eq!(
            sut.validate(1_000).unwrap_err().kind(),
            MessageErrorKind::CountAboveCapacity
        );
    }

    #[test]
    fn validate_rejects_what_a_receiver_must_not_follow() {
        let cases: [Case; 14] = [
            (
                |s| s.waypoints[4][1] = f64::NAN,
                MessageErrorKind::NonFinite,
            ),
            (
                |s| s.waypoints[0][0] = f64::INFINITY,
                MessageErrorKind::NonFinite,
            ),
            (|s| s.cost = f64::NAN, MessageErrorKind::NonFinite),
            (|s| s.length_m = -1.0, MessageErrorKind::Negative),
            (|s| s.duration_s = f64::NAN, MessageErrorKind::NonFinite),
            (
                |s| s.min_clearance_m = f64::NAN,
                MessageErrorKind::NonFinite,
            ),
            (|s| s.status = 9, MessageErrorKind::UnknownCode),
            (|s| s.algorithm = 99, MessageErrorKind::UnknownCode),
            (|s| s.count = 1, MessageErrorKind::TooFewWaypoints),
            (
                |s| {
                    s.status = PATH_STANDOFF;
                    s.count = 0;
                },
                MessageErrorKind::TooFewWaypoints,
            ),
            (|s| s.phase = 2, MessageErrorKind::UnknownCode),
            (|s| s.reason = 99, MessageErrorKind::UnknownCode),
            (
                |s| s.state_stamp_ns = u64::MAX,
                MessageErrorKind::FutureStamp,
            ),
            (
                |s| s.obstacles_stamp_ns = u64::MAX,
                MessageErrorKind::FutureStamp,
            ),
        ];
        assert!(valid().validate(1_000).is_ok());
        for (mutate, kind) in cases {
            let mut sut = valid();
            mutate(&mut sut);
            assert_eq!(
                sut.validate(1_000).unwrap_err().kind(),
                kind,
                "{:?}",
                sut.status
            );
        }
    }

    #[test]
    fn no_path_with_infinite_cost_and_no_waypoints_is_valid() {
        let sut = PlannedPath {
            header: Header {
                seq: 0,
                stamp_ns: 5,
            },
            ..PlannedPath::default()
        };
        assert_eq!(sut.status, PATH_NO_PATH);
        assert!(sut.cost.is_infinite());
        assert!(sut.validate(5).is_ok());
    }

    #[test]
    fn status_and_reason_names_cover_every_code() {
        for status in 0..=PATH_STATUS_MAX {
            assert!(path_status_name(status).is_some());
        }
        assert_eq!(path_status_name(PATH_STATUS_MAX + 1), None);
        for reason in 0..=PATH_REASON_MAX {
            assert!(path_reason_name(reason).is_some());
        }
        assert_eq!(path_reason_name(PATH_REASON_MAX + 1), None);
        let followable: Vec<u32> = (0..=PATH_STATUS_MAX)
            .filter(|s| path_is_followable(*s))
            .collect();
        assert_eq!(followable, [PATH_OK, PATH_STANDOFF, PATH_EVADE]);
    }

    #[test]
    fn algorithm_codes_and_names_round_trip() {
        for code in ALGORITHM_NONE..=ALGORITHM_EXACT {
            let name = algorithm_name(code).unwrap();
            assert_eq!(algorithm_code_named(name), Some(code));
        }
        assert_eq!(algorithm_code_named("hho-avoa"), Some(ALGORITHM_HHO_AVOA));
        assert_eq!(algorithm_name(8), None);
        assert_eq!(algorithm_code_named("pso"), None);
    }
}
