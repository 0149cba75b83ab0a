//! The wire contract as data, for checking mirrors in other languages.
//!
//! [`structs`] lists every message struct with its size, alignment, iceoryx2 type name and
//! every field's offset (`core::mem::offset_of!`) and size; [`constants`] lists every public
//! constant of the message and service modules. [`table`] renders both as text, one item a
//! line, and the mirrors print the same table from their own definitions: the C header's test
//! (`ipc-types/tests/c_header.rs`, a C program compiled against `include/replan.h`) and the
//! Python example's generated module (`examples/python/replan_msgs.py --layout`). A field
//! that moves on either side changes a line, and the comparison fails.
//!
//! ```text
//! struct <Name> size <bytes> align <bytes> type <iceoryx2 type name>
//! field <Name> <field> <offset> <size>
//! const <NAME> <decimal value>          (integers; a bool is 0 or 1)
//! float <NAME> 0x<IEEE-754 bits, 16 hex digits>
//! string <NAME> <text>
//! ```
//!
//! Naming in the mirrors: struct `Name` is `ReplanName` in C, `Name` in Python; constant
//! `NAME` is `REPLAN_NAME` in C, `NAME` in Python.

use core::fmt::Write as _;
use core::mem::{align_of, offset_of, size_of};

use crate::{Goal, Header, ObstacleSnapshot, ObstacleWire, PlannedPath, PoseWire, RobotState};
use crate::{header, obstacles, path, robot_state, service};

/// One message struct.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StructLayout {
    /// The Rust name (C: `Replan<name>`).
    pub name: &'static str,
    /// The iceoryx2 type name (`#[type_name]`), which peers must use.
    pub type_name: &'static str,
    /// `size_of` (bytes).
    pub size: usize,
    /// `align_of` (bytes).
    pub align: usize,
    /// Every field, in declaration order.
    pub fields: Vec<FieldLayout>,
}

/// One field of a [`StructLayout`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldLayout {
    /// The field name (the same in C and Python).
    pub name: &'static str,
    /// `offset_of!` (bytes).
    pub offset: usize,
    /// The field's `size_of` (bytes).
    pub size: usize,
}

/// A constant's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// An integer (or a bool as 0/1).
    Int(u64),
    /// A float.
    Float(f64),
    /// A string.
    Str(&'static str),
}

/// The size of the field `get` reads (a helper of `layout!`).
fn field<T, F>(name: &'static str, offset: usize, _get: fn(&T) -> F) -> FieldLayout {
    FieldLayout {
        name,
        offset,
        size: size_of::<F>(),
    }
}

macro_rules! layout {
    ($t:ident, $type_name:literal, [$($f:ident),+ $(,)?]) => {
        StructLayout {
            name: stringify!($t),
            type_name: $type_name,
            size: size_of::<$t>(),
            align: align_of::<$t>(),
            fields: vec![$(field::<$t, _>(stringify!($f), offset_of!($t, $f), |s: &$t| s.$f)),+],
        }
    };
}

/// Every message struct, the building blocks first.
pub fn structs() -> Vec<StructLayout> {
    vec![
        layout!(Header, "replan::Header", [seq, stamp_ns]),
        layout!(ObstacleWire, "replan::ObstacleWire.v2", [x, y, r, vx, vy]),
        layout!(
            ObstacleSnapshot,
            "replan::ObstacleSnapshot.v2",
            [header, count, flags, period_s, speed_bound_mps, obstacles]
        ),
        layout!(PoseWire, "replan::PoseWire", [x, y, theta]),
        layout!(
            RobotState,
            "replan::RobotState.v2",
            [
                header,
                odom,
                truth,
                v_mps,
                omega_radps,
                distance_m,
                goal_x,
                goal_y,
                goal_seq,
                path_seq,
                status,
                collisions,
                min_clearance_m
            ]
        ),
        layout!(Goal, "replan::Goal", [header, x, y]),
        layout!(
            PlannedPath,
            "replan::PlannedPath.v2",
            [
                header,
                obstacles_seq,
                obstacles_stamp_ns,
                state_seq,
                state_stamp_ns,
                goal_seq,
                cost,
                length_m,
                duration_s,
                min_clearance_m,
                planning_ns,
                budget_ns,
                evals,
                iterations,
                status,
                algorithm,
                count,
                phase,
                reason,
                _pad,
                waypoints
            ]
        ),
    ]
}

macro_rules! ints {
    ($($m:ident::$c:ident),+ $(,)?) => { [$((stringify!($c), Value::Int($m::$c as u64))),+] };
}

/// Every public constant of the header, obstacles, robot_state, path and service modules
/// (the goal module has none; the topic list `TOPICS` aside: its entries are the `TOPIC_*`
/// strings).
pub fn constants() -> Vec<(&'static str, Value)> {
    let mut out = Vec::new();
    out.extend(ints!(
        header::FUTURE_TOLERANCE_NS,
        obstacles::MAX_OBSTACLES,
        obstacles::OBSTACLES_DYNAMIC,
        obstacles::OBSTACLES_KNOWN_FLAGS,
    ));
    out.push((
        "MAX_SPEED_BOUND_MPS",
        Value::Float(obstacles::MAX_SPEED_BOUND_MPS),
    ));
    out.extend(ints!(
        robot_state::NO_SEQ,
        robot_state::ROBOT_REACHED,
        robot_state::ROBOT_STOPPED_STALE,
        robot_state::ROBOT_STOPPED_UNSAFE,
        robot_state::ROBOT_STOPPED_NO_PATH,
        robot_state::ROBOT_COLLIDING,
        robot_state::ROBOT_WAITING,
        robot_state::ROBOT_SAFETY_SLOW,
        robot_state::ROBOT_SAFETY_STOP,
        robot_state::ROBOT_EVADING,
        robot_state::ROBOT_KNOWN_STATUS,
    ));
    out.extend(ints!(
        path::MAX_WAYPOINTS,
        path::PATH_OK,
        path::PATH_UNSAFE,
        path::PATH_NO_PATH,
        path::PATH_STALE,
        path::PATH_STANDOFF,
        path::PATH_EVADE,
        path::PATH_PHASE_FINAL,
        path::PATH_PHASE_EARLY,
        path::PATH_REASON_NONE,
        path::PATH_REASON_GOAL_COVERED,
        path::PATH_REASON_GOAL_WALLED_IN,
        path::PATH_REASON_START_COVERED,
        path::PATH_REASON_NOT_FOUND,
        path::PATH_REASON_STALE,
        path::PATH_REASON_THREATENED,
        path::PATH_REASON_HELD,
        path::ALGORITHM_NONE,
        path::ALGORITHM_HHO_AVOA,
        path::ALGORITHM_HHO,
        path::ALGORITHM_AVOA,
        path::ALGORITHM_WOA,
        path::ALGORITHM_GWO,
        path::ALGORITHM_SCA,
        path::ALGORITHM_EXACT,
    ));
    for (name, text) in [
        ("TOPIC_OBSTACLES", service::TOPIC_OBSTACLES),
        ("TOPIC_ROBOT_STATE", service::TOPIC_ROBOT_STATE),
        ("TOPIC_PATH", service::TOPIC_PATH),
        ("TOPIC_GOAL", service::TOPIC_GOAL),
        ("DEFAULT_NAMESPACE", service::DEFAULT_NAMESPACE),
    ] {
        out.push((name, Value::Str(text)));
    }
    out.extend(ints!(
        service::MAX_NAMESPACE_LEN,
        service::HISTORY_SIZE,
        service::SUBSCRIBER_BUFFER,
        service::ENABLE_SAFE_OVERFLOW,
        service::MAX_PUBLISHERS,
        service::MAX_SUBSCRIBERS,
        service::MAX_NODES,
        service::EVENT_NEW_SAMPLE,
        service::EVENT_PUBLISHER_DEAD,
    ));
    out
}

/// [`structs`] and [`constants`] as the text table of the module docs.
pub fn table() -> String {
    let mut out = String::new();
    for s in structs() {
        let _ = writeln!(
            out,
            "struct {} size {} align {} type {}",
            s.name, s.size, s.align, s.type_name
        );
        for f in &s.fields {
            let _ = writeln!(out, "field {} {} {} {}", s.name, f.name, f.offset, f.size);
        }
    }
    for (name, value) in constants() {
        let _ = match value {
            Value::Int(v) => writeln!(out, "const {name} {v}"),
            Value::Float(v) => writeln!(out, "float {name} 0x{:016x}", v.to_bits()),
            Value::Str(v) => writeln!(out, "string {name} {v}"),
        };
    }
    out
}

#[cfg(test)]
mod tests;
