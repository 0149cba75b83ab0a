//! What Foxglove draws: the recording's `/viz/*` channels in Foxglove's well-known schemas
//! (JSON encoding, the JSON Schemas vendored from foxglove/schemas in `tools/schemas/foxglove/`).
//!
//! | channel | schema | content |
//! |---|---|---|
//! | `/viz/robot_pose` | `foxglove.PoseInFrame` | ground-truth pose of the robot |
//! | `/viz/robot` | `foxglove.SceneUpdate` | entity `robot` (a disc of the robot's radius with a heading arrow) and entity `goal` (a sphere) |
//! | `/viz/obstacles` | `foxglove.SceneUpdate` | entity `obstacles`: a flat cylinder per obstacle, an arrow per moving obstacle's velocity |
//! | `/viz/path` | `foxglove.SceneUpdate` | entity `path`: the current path as a line strip, coloured by status |
//!
//! Everything is in one fixed frame, [`FRAME`] (`world`), z up, the plane z = 0. Each update
//! replaces the entity of the same id (lifetime 0: shown until replaced). Every field of the
//! schemas is written, so no reader has to guess a default.

use ipc_types::{ObstacleSnapshot, PlannedPath, RobotState, path_status_name};
use serde_json::{Value, json};

/// The frame id of every message.
pub const FRAME: &str = "world";
/// The robot's disc radius drawn (robot-sim's default `--robot-radius`, m).
pub const ROBOT_RADIUS_M: f64 = 0.2;

/// `foxglove.SceneUpdate`'s JSON Schema (vendored).
pub const SCENE_UPDATE_SCHEMA: &str = include_str!("../../schemas/foxglove/SceneUpdate.json");
/// `foxglove.PoseInFrame`'s JSON Schema (vendored).
pub const POSE_IN_FRAME_SCHEMA: &str = include_str!("../../schemas/foxglove/PoseInFrame.json");

/// `{sec, nsec}` of a time in ns.
pub fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn finite(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Value {
    let h = finite(yaw) / 2.0;
    json!({
        "position": { "x": finite(x), "y": finite(y), "z": z },
        "orientation": { "x": 0.0, "y": 0.0, "z": h.sin(), "w": h.cos() },
    })
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

fn arrow(x: f64, y: f64, yaw: f64, length: f64, colour: Value) -> Value {
    json!({
        "pose": pose(x, y, 0.12, yaw), "shaft_length": length * 0.7, "shaft_diameter": 0.04,
        "head_length": length * 0.3, "head_diameter": 0.1, "color": colour,
    })
}

/// One scene entity with every primitive list present.
fn entity(stamp_ns: u64, id: &str, meta: &[(&str, String)], prims: &[(&str, Vec<Value>)]) -> Value {
    let mut e = json!({
        "timestamp": time(stamp_ns), "frame_id": FRAME, "id": id,
        "lifetime": { "sec": 0, "nsec": 0 }, "frame_locked": false,
        "metadata": meta.iter().map(|(k, v)| json!({ "key": k, "value": v })).collect::<Vec<_>>(),
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
        "triangles": [], "texts": [], "models": [],
    });
    for (kind, list) in prims {
        e[*kind] = Value::Array(list.clone());
    }
    e
}

fn update(entities: Vec<Value>) -> Value {
    json!({ "deletions": [], "entities": entities })
}

/// `/viz/robot_pose`: the ground-truth pose, stamped `stamp_ns` (wall-clock anchored).
pub fn robot_pose(m: &RobotState, stamp_ns: u64) -> Value {
    json!({ "timestamp": time(stamp_ns), "frame_id": FRAME,
            "pose": pose(m.truth.x, m.truth.y, 0.0, m.truth.theta) })
}

/// `/viz/robot`: the robot's disc and heading, and its goal.
pub fn robot_scene(m: &RobotState, stamp_ns: u64) -> Value {
    let t = &m.truth;
    let colliding = m.has(ipc_types::ROBOT_COLLIDING);
    let colour = if colliding {
        rgba(0.9, 0.1, 0.1, 0.9)
    } else {
        rgba(0.1, 0.4, 0.9, 0.9)
    };
    let disc = json!({
        "pose": pose(t.x, t.y, 0.05, t.theta),
        "size": { "x": 2.0 * ROBOT_RADIUS_M, "y": 2.0 * ROBOT_RADIUS_M, "z": 0.1 },
        "bottom_scale": 1.0, "top_scale": 1.0, "color": colour,
    });
    let heading = arrow(t.x, t.y, t.theta, 0.35, rgba(1.0, 1.0, 1.0, 1.0));
    let status = format!("{:#x}", m.status);
    let robot = entity(
        stamp_ns,
        "robot",
        &[("status", status)],
        &[("cylinders", vec![disc]), ("arrows", vec![heading])],
    );
    let mut entities = vec![robot];
    if let Some(g) = m.goal() {
        let sphere = json!({ "pose": pose(g.x, g.y, 0.1, 0.0),
            "size": { "x": 0.2, "y": 0.2, "z": 0.2 }, "color": rgba(0.0, 0.7, 0.2, 1.0) });
        let seq = m.goal_seq.to_string();
        entities.push(entity(
            stamp_ns,
            "goal",
            &[("goal_seq", seq)],
            &[("spheres", vec![sphere])],
        ));
    }
    update(entities)
}

/// `/viz/obstacles`: a flat cylinder per obstacle, an arrow along each non-zero velocity.
pub fn obstacles_scene(m: &ObstacleSnapshot, stamp_ns: u64) -> Value {
    let mut cylinders = Vec::new();
    let mut arrows = Vec::new();
    for o in m.as_slice() {
        cylinders.push(json!({
            "pose": pose(o.x, o.y, 0.05, 0.0),
            "size": { "x": 2.0 * finite(o.r), "y": 2.0 * finite(o.r), "z": 0.1 },
            "bottom_scale": 1.0, "top_scale": 1.0, "color": rgba(0.5, 0.0, 0.0, 0.8),
        }));
        let speed = o.vx.hypot(o.vy);
        if speed.is_finite() && speed > 1e-6 {
            arrows.push(arrow(
                o.x,
                o.y,
                o.vy.atan2(o.vx),
                speed,
                rgba(1.0, 0.6, 0.0, 1.0),
            ));
        }
    }
    let seq = m.header.seq.to_string();
    update(vec![entity(
        stamp_ns,
        "obstacles",
        &[("seq", seq)],
        &[("cylinders", cylinders), ("arrows", arrows)],
    )])
}

/// The drawing colour of a path status, 0..1 per channel (the run picture's colours).
pub fn status_rgb(status: u32) -> (f64, f64, f64) {
    let c = study::plots::status_colour(status);
    (
        f64::from(c.0) / 255.0,
        f64::from(c.1) / 255.0,
        f64::from(c.2) / 255.0,
    )
}

/// `/viz/path`: the path as a line strip coloured by its status.
pub fn path_scene(m: &PlannedPath, stamp_ns: u64) -> Value {
    let points: Vec<Value> = m
        .as_slice()
        .iter()
        .map(|p| json!({ "x": finite(p[0]), "y": finite(p[1]), "z": 0.02 }))
        .collect();
    let (r, g, b) = status_rgb(m.status);
    let line = json!({
        "type": 0, "pose": pose(0.0, 0.0, 0.0, 0.0), "thickness": 0.05,
        "scale_invariant": false, "points": points, "color": rgba(r, g, b, 1.0),
        "colors": [], "indices": [],
    });
    let status = path_status_name(m.status).unwrap_or("unknown").to_string();
    let meta = [("status", status), ("seq", m.header.seq.to_string())];
    update(vec![entity(
        stamp_ns,
        "path",
        &meta,
        &[("lines", vec![line])],
    )])
}
