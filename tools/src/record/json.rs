//! Each message as a plain JSON object with every field (the recording's `/<topic>`
//! channels, so every field can be plotted), and the JSON Schema of each, generated here.
//!
//! Field names are the struct's (and the C header's). Arrays hold only the `count` entries in
//! use. JSON has no infinity or NaN: a non-finite number is written as `null` (e.g. a min
//! clearance of +inf before any obstacle was seen), and `NO_SEQ` (`u64::MAX`, "none") as `null`.
//! A few derived fields are added for reading and plotting: status, reason, phase and
//! algorithm names, the robot's status bit names, and a path's `latency_ms` / `planning_ms`.
//! The schemas ([`super::schema`]) list every property as required and allow no other, so a
//! test can check that encoder and schema agree.

use ipc_types::{
    Header, NO_SEQ, ObstacleSnapshot, PlannedPath, PoseWire, ROBOT_COLLIDING, ROBOT_EVADING,
    ROBOT_REACHED, ROBOT_SAFETY_SLOW, ROBOT_SAFETY_STOP, ROBOT_STOPPED_NO_PATH,
    ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE, ROBOT_WAITING, RobotState, algorithm_name,
    path_reason_name, path_status_name,
};
use serde_json::{Value, json};

use super::wire::Msg;

/// The name of each `ROBOT_*` status bit.
pub const ROBOT_STATUS_BITS: [(u32, &str); 9] = [
    (ROBOT_REACHED, "REACHED"),
    (ROBOT_STOPPED_STALE, "STOPPED_STALE"),
    (ROBOT_STOPPED_UNSAFE, "STOPPED_UNSAFE"),
    (ROBOT_STOPPED_NO_PATH, "STOPPED_NO_PATH"),
    (ROBOT_COLLIDING, "COLLIDING"),
    (ROBOT_WAITING, "WAITING"),
    (ROBOT_SAFETY_SLOW, "SAFETY_SLOW"),
    (ROBOT_SAFETY_STOP, "SAFETY_STOP"),
    (ROBOT_EVADING, "EVADING"),
];

fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn seq(v: u64) -> Value {
    if v == NO_SEQ { Value::Null } else { json!(v) }
}

fn name(n: Option<&str>) -> Value {
    n.map_or(Value::Null, |s| json!(s))
}

fn header(h: &Header) -> Value {
    json!({ "seq": h.seq, "stamp_ns": h.stamp_ns })
}

fn pose(p: &PoseWire) -> Value {
    json!({ "x": num(p.x), "y": num(p.y), "theta": num(p.theta) })
}

/// The JSON object of `msg`.
pub fn encode(msg: &Msg) -> Value {
    match msg {
        Msg::Obstacles(m) => obstacles(m),
        Msg::RobotState(m) => robot_state(m),
        Msg::Path(m) => path(m),
        Msg::Goal(m) => json!({ "header": header(&m.header), "x": num(m.x), "y": num(m.y) }),
    }
}

fn obstacles(m: &ObstacleSnapshot) -> Value {
    let list: Vec<Value> = m
        .as_slice()
        .iter()
        .map(|o| json!({"x": num(o.x), "y": num(o.y), "r": num(o.r), "vx": num(o.vx), "vy": num(o.vy)}))
        .collect();
    json!({
        "header": header(&m.header), "count": m.count, "flags": m.flags,
        "period_s": num(m.period_s), "speed_bound_mps": num(m.speed_bound_mps), "obstacles": list,
    })
}

fn robot_state(m: &RobotState) -> Value {
    let bits: Vec<&str> = ROBOT_STATUS_BITS
        .iter()
        .filter(|(b, _)| m.status & b != 0)
        .map(|(_, n)| *n)
        .collect();
    json!({
        "header": header(&m.header), "odom": pose(&m.odom), "truth": pose(&m.truth),
        "v_mps": num(m.v_mps), "omega_radps": num(m.omega_radps), "distance_m": num(m.distance_m),
        "goal_x": num(m.goal_x), "goal_y": num(m.goal_y), "goal_seq": seq(m.goal_seq),
        "path_seq": seq(m.path_seq), "status": m.status, "status_bits": bits,
        "collisions": m.collisions, "min_clearance_m": num(m.min_clearance_m),
    })
}

fn path(m: &PlannedPath) -> Value {
    let points: Vec<Value> = m
        .as_slice()
        .iter()
        .map(|p| json!({ "x": num(p[0]), "y": num(p[1]) }))
        .collect();
    let latency = m.header.stamp_ns.saturating_sub(m.obstacles_stamp_ns) as f64 * 1e-6;
    json!({
        "header": header(&m.header), "obstacles_seq": m.obstacles_seq,
        "obstacles_stamp_ns": m.obstacles_stamp_ns, "state_seq": seq(m.state_seq),
        "state_stamp_ns": m.state_stamp_ns, "goal_seq": seq(m.goal_seq), "cost": num(m.cost),
        "length_m": num(m.length_m), "duration_s": num(m.duration_s),
        "min_clearance_m": num(m.min_clearance_m), "planning_ns": m.planning_ns,
        "budget_ns": m.budget_ns, "evals": m.evals, "iterations": m.iterations,
        "status": m.status, "status_name": name(path_status_name(m.status)),
        "algorithm": m.algorithm, "algorithm_name": name(algorithm_name(m.algorithm)),
        "count": m.count, "phase": m.phase,
        "phase_name": match m.phase { 0 => json!("FINAL"), 1 => json!("EARLY"), _ => Value::Null },
        "reason": m.reason, "reason_name": name(path_reason_name(m.reason)), "_pad": m._pad,
        "waypoints": points, "latency_ms": latency, "planning_ms": m.planning_ns as f64 * 1e-6,
    })
}
