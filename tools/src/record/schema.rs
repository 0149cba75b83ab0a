//! The JSON Schemas of the recording's JSON channels (`/<topic>`, see [`super::json`]),
//! generated here: every property required, no other allowed; `null` wherever the encoder
//! writes `null` for a non-finite number or `NO_SEQ`.

use serde_json::{Value, json};

use super::wire::Kind;

fn s_num(d: &str) -> Value {
    json!({ "type": ["number", "null"], "description": d })
}
fn s_int(d: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": d })
}
fn s_seq(d: &str) -> Value {
    json!({ "type": ["integer", "null"], "minimum": 0, "description": d })
}
fn s_str(d: &str) -> Value {
    json!({ "type": ["string", "null"], "description": d })
}
fn s_obj(title: &str, d: &str, fields: &[(&str, Value)]) -> Value {
    let props: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    let required: Vec<&str> = fields.iter().map(|(k, _)| *k).collect();
    json!({ "title": title, "description": d, "type": "object", "properties": props,
            "required": required, "additionalProperties": false })
}
fn s_arr(items: Value, d: &str) -> Value {
    json!({ "type": "array", "items": items, "description": d })
}

fn s_header() -> Value {
    s_obj(
        "replan.Header",
        "sequence number and CLOCK_MONOTONIC stamp",
        &[
            ("seq", s_int("per-publisher message counter from 0")),
            (
                "stamp_ns",
                s_int("CLOCK_MONOTONIC ns when the message was built"),
            ),
        ],
    )
}

fn s_pose(d: &str) -> Value {
    s_obj(
        "replan.PoseWire",
        d,
        &[
            ("x", s_num("m")),
            ("y", s_num("m")),
            ("theta", s_num("rad, counter-clockwise from +x")),
        ],
    )
}

/// The schema name of a kind's JSON channel, e.g. `replan.ObstacleSnapshot`.
pub fn schema_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Obstacles => "replan.ObstacleSnapshot",
        Kind::RobotState => "replan.RobotState",
        Kind::Path => "replan.PlannedPath",
        Kind::Goal => "replan.Goal",
    }
}

/// The JSON Schema of a kind's JSON channel (draft 2020-12 keywords).
pub fn schema(kind: Kind) -> Value {
    let title = schema_name(kind);
    let n = s_num;
    let mut s = match kind {
        Kind::Obstacles => s_obj(
            title,
            "the obstacle feed's current obstacle set",
            &[
                ("header", s_header()),
                ("count", s_int("obstacles in use")),
                ("flags", s_int("bit 0: the obstacles move")),
                ("period_s", n("s between updates, 0 = static")),
                ("speed_bound_mps", n("no obstacle moves faster, m/s")),
                (
                    "obstacles",
                    s_arr(
                        s_obj(
                            "replan.ObstacleWire",
                            "one disc",
                            &[
                                ("x", n("centre x, m")),
                                ("y", n("centre y, m")),
                                ("r", n("radius, m")),
                                ("vx", n("velocity estimate x, m/s")),
                                ("vy", n("velocity estimate y, m/s")),
                            ],
                        ),
                        "the obstacles in use",
                    ),
                ),
            ],
        ),
        Kind::RobotState => s_obj(
            title,
            "the simulated robot's state",
            &[
                ("header", s_header()),
                ("odom", s_pose("encoder odometry estimate")),
                ("truth", s_pose("ground-truth pose")),
                ("v_mps", n("linear velocity, m/s")),
                ("omega_radps", n("angular velocity, rad/s")),
                (
                    "distance_m",
                    n("ground-truth distance driven on this trip, m"),
                ),
                ("goal_x", n("current goal x, m")),
                ("goal_y", n("current goal y, m")),
                (
                    "goal_seq",
                    s_seq("goal being pursued (0 = the scenario's), null = none"),
                ),
                ("path_seq", s_seq("latest accepted path, null = none")),
                ("status", s_int("ROBOT_* bit flags")),
                (
                    "status_bits",
                    s_arr(json!({"type": "string"}), "derived: names of the set bits"),
                ),
                (
                    "collisions",
                    s_int("ground-truth collision episodes so far"),
                ),
                (
                    "min_clearance_m",
                    n("smallest ground-truth clearance so far, m (null: +inf)"),
                ),
            ],
        ),
        Kind::Path => s_obj(
            title,
            "the planner's answer for one planning cycle",
            &[
                ("header", s_header()),
                ("obstacles_seq", s_int("snapshot planned against")),
                ("obstacles_stamp_ns", s_int("its stamp")),
                ("state_seq", s_seq("robot state planned from, null = none")),
                ("state_stamp_ns", s_int("its stamp")),
                ("goal_seq", s_seq("goal planned to")),
                ("cost", n("objective (null: +inf)")),
                ("length_m", n("polyline length, m")),
                ("duration_s", n("travel time, s")),
                (
                    "min_clearance_m",
                    n("clearance to the inflated obstacles, m"),
                ),
                ("planning_ns", s_int("time spent planning")),
                ("budget_ns", s_int("the budget")),
                ("evals", s_int("objective evaluations")),
                ("iterations", s_int("iterations")),
                ("status", s_int("PATH_* status code")),
                ("status_name", s_str("derived")),
                ("algorithm", s_int("ALGORITHM_* code")),
                ("algorithm_name", s_str("derived")),
                ("count", s_int("waypoints in use")),
                ("phase", s_int("0 FINAL, 1 EARLY")),
                ("phase_name", s_str("derived")),
                ("reason", s_int("PATH_REASON_* code")),
                ("reason_name", s_str("derived")),
                ("_pad", s_int("0")),
                (
                    "waypoints",
                    s_arr(
                        s_obj("replan.Waypoint", "m", &[("x", n("m")), ("y", n("m"))]),
                        "start first, goal last",
                    ),
                ),
                ("latency_ms", n("derived: snapshot stamp -> path stamp, ms")),
                ("planning_ms", n("derived: planning_ns in ms")),
            ],
        ),
        Kind::Goal => s_obj(
            title,
            "a request to drive to a new goal",
            &[
                ("header", s_header()),
                ("x", n("goal x, m")),
                ("y", n("goal y, m")),
            ],
        ),
    };
    s["$schema"] = json!("https://json-schema.org/draft/2020-12/schema");
    s
}
