//! The replanning system's vocabulary.
//!
//! - [`world`]: plain world types shared by every crate (`Point2`, `Disc`, `Pose2`);
//! - [`scenario`]: scenario files (SPEC §1);
//! - [`profile`]: the dynamic safety profiles that the planner and the robot share by name;
//! - the `#[repr(C)]` iceoryx2 messages, one module per family — [`obstacles`],
//!   [`robot_state`], [`goal`], [`path`] — each starting with the [`header::Header`]
//!   `{ seq, stamp_ns }` stamped by [`now_ns`] (`CLOCK_MONOTONIC`), each with a
//!   `validate(now_ns)` for receivers ([`message`]);
//! - [`service`]: the service names `replan/<namespace>/<topic>` and the service settings;
//! - [`layout`]: all of the above as a table, which the C header (`include/replan.h`) and the
//!   Python example are checked against.
//!
//! The iceoryx2 plumbing (nodes, ports, wake-ups) is the `node-runtime` crate's; this crate
//! uses iceoryx2 only for the `ZeroCopySend` derive of its messages.
//!
//! The module docs of the message modules are written for C/C++ authors: field order,
//! offsets, units, sizes and type names, enough to mirror the structs in a header file.
#![allow(unsafe_code)] // the ZeroCopySend derive expands to an `unsafe impl`; now_ns calls libc

pub mod goal;
pub mod header;
pub mod layout;
pub mod message;
pub mod obstacles;
pub mod path;
pub mod profile;
pub mod ranges;
pub mod robot_state;
pub mod scenario;
pub mod service;
pub mod world;

pub use goal::Goal;
pub use header::{FUTURE_TOLERANCE_NS, Header, SeqEvent, SeqTracker, now_ns};
pub use message::{CapacityError, Message, MessageError, MessageErrorKind};
pub use obstacles::{
    MAX_OBSTACLES, MAX_SPEED_BOUND_MPS, OBSTACLES_DYNAMIC, ObstacleSnapshot, ObstacleWire,
};
pub use path::{
    ALGORITHM_AVOA, ALGORITHM_EXACT, ALGORITHM_GWO, ALGORITHM_HHO, ALGORITHM_HHO_AVOA,
    ALGORITHM_NONE, ALGORITHM_SCA, ALGORITHM_WOA, MAX_WAYPOINTS, PATH_EVADE, PATH_NO_PATH, PATH_OK,
    PATH_PHASE_EARLY, PATH_PHASE_FINAL, PATH_REASON_GOAL_COVERED, PATH_REASON_GOAL_WALLED_IN,
    PATH_REASON_HELD, PATH_REASON_NONE, PATH_REASON_NOT_FOUND, PATH_REASON_STALE,
    PATH_REASON_START_COVERED, PATH_REASON_THREATENED, PATH_STALE, PATH_STANDOFF, PATH_UNSAFE,
    PlannedPath, algorithm_code_named, algorithm_name, path_is_followable, path_reason_name,
    path_status_name,
};
pub use profile::Profile;
pub use robot_state::{
    NO_SEQ, PoseWire, ROBOT_COLLIDING, ROBOT_EVADING, ROBOT_REACHED, ROBOT_SAFETY_SLOW,
    ROBOT_SAFETY_STOP, ROBOT_STOPPED_NO_PATH, ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE,
    ROBOT_WAITING, RobotState,
};
pub use scenario::{Dynamics, STATIC_PERIOD_S, Scenario, ScenarioError};
pub use service::{ServiceNameError, service_name, validate_namespace};
pub use world::{Disc, MovingDisc, Point2, Pose2};
