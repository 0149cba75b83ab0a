//! Unit tests: every JSON and Foxglove message matches its schema.

use serde_json::Value;

use super::foxglove::{self, POSE_IN_FRAME_SCHEMA, SCENE_UPDATE_SCHEMA};
use super::tests::samples;
use super::wire::{Kind, Msg};
use super::{json, schema};

/// A small JSON Schema check: types (with `null`), objects' properties (each value's key must
/// be declared; with `all` every declared property must be present), arrays' items, `oneOf`
/// of consts (Foxglove's enums).
fn check(schema: &Value, v: &Value, at: &str, all: bool) -> Result<(), String> {
    if let Some(Value::Array(options)) = schema.get("oneOf") {
        return options
            .iter()
            .any(|o| o.get("const") == Some(v))
            .then_some(())
            .ok_or(format!("{at}: {v} not one of the consts"));
    }
    let types: Vec<&str> = match schema.get("type") {
        Some(Value::String(s)) => vec![s.as_str()],
        Some(Value::Array(a)) => a.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    };
    let ty = match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(n) if n.is_f64() => "number",
        Value::Number(_) => "integer",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    };
    let ok =
        types.is_empty() || types.contains(&ty) || (ty == "integer" && types.contains(&"number"));
    if !ok {
        return Err(format!("{at}: {ty} where the schema says {types:?}"));
    }
    match v {
        Value::Object(map) => {
            let props = schema
                .get("properties")
                .and_then(Value::as_object)
                .ok_or(format!("{at}: no properties"))?;
            for (k, x) in map {
                let s = props.get(k).ok_or(format!("{at}.{k}: not in the schema"))?;
                check(s, x, &format!("{at}.{k}"), all)?;
            }
            let required: Vec<&str> = match schema.get("required") {
                Some(Value::Array(r)) => r.iter().filter_map(Value::as_str).collect(),
                _ if all => props.keys().map(String::as_str).collect(),
                _ => Vec::new(),
            };
            if let Some(k) = required.iter().find(|k| !map.contains_key(**k)) {
                return Err(format!("{at}.{k}: missing"));
            }
            Ok(())
        }
        Value::Array(items) => items
            .iter()
            .enumerate()
            .try_for_each(|(i, x)| check(&schema["items"], x, &format!("{at}[{i}]"), all)),
        _ => Ok(()),
    }
}

#[test]
fn every_json_message_matches_its_generated_schema_exactly() {
    for msg in samples() {
        let schema = schema::schema(msg.kind());
        check(
            &schema,
            &json::encode(&msg),
            schema::schema_name(msg.kind()),
            true,
        )
        .unwrap();
    }
    // The checker itself rejects what it should.
    let schema = schema::schema(Kind::Goal);
    let mut v = json::encode(&samples()[3]);
    v["extra"] = Value::from(1);
    assert!(check(&schema, &v, "goal", true).is_err());
    let mut v = json::encode(&samples()[3]);
    v.as_object_mut().expect("object").remove("x");
    assert!(check(&schema, &v, "goal", true).is_err());
    v["x"] = Value::from("text");
    assert!(check(&schema, &v, "goal", true).is_err());
}

#[test]
fn non_finite_numbers_and_no_seq_are_null_in_json() {
    let v = json::encode(&samples()[2]);
    assert_eq!(v["cost"], Value::Null);
    assert_eq!(v["goal_seq"], Value::Null);
    assert_eq!(v["status_name"], "STANDOFF");
    assert_eq!(v["waypoints"].as_array().map(Vec::len), Some(3));
    assert_eq!(v["latency_ms"], 0.002);
    let s = json::encode(&samples()[1]);
    assert_eq!(s["min_clearance_m"], Value::Null);
    assert_eq!(s["status_bits"], serde_json::json!(["COLLIDING"]));
}

#[test]
fn foxglove_messages_fill_every_field_of_the_vendored_schemas() {
    let scene: Value = serde_json::from_str(SCENE_UPDATE_SCHEMA).expect("schema JSON");
    let pose: Value = serde_json::from_str(POSE_IN_FRAME_SCHEMA).expect("schema JSON");
    assert_eq!(scene["title"], "foxglove.SceneUpdate");
    assert_eq!(pose["title"], "foxglove.PoseInFrame");
    let [Msg::Obstacles(o), Msg::RobotState(s), Msg::Path(p), _] = samples()[..] else {
        panic!("samples changed");
    };
    let t = 1_765_000_000_123_456_789;
    check(&scene, &foxglove::obstacles_scene(&o, t), "obstacles", true).unwrap();
    check(&scene, &foxglove::path_scene(&p, t), "path", true).unwrap();
    check(&scene, &foxglove::robot_scene(&s, t), "robot", true).unwrap();
    check(&pose, &foxglove::robot_pose(&s, t), "pose", true).unwrap();
    let v = foxglove::obstacles_scene(&o, t);
    let e = &v["entities"][0];
    assert_eq!(e["cylinders"].as_array().map(Vec::len), Some(2));
    assert_eq!(
        e["arrows"].as_array().map(Vec::len),
        Some(1),
        "only the moving one"
    );
    assert_eq!(e["cylinders"][0]["size"]["x"], 1.0);
    assert_eq!(
        e["timestamp"],
        serde_json::json!({"sec": 1_765_000_000u64, "nsec": 123_456_789u64})
    );
    let q = &foxglove::robot_pose(&s, t)["pose"]["orientation"];
    assert!((q["z"].as_f64().unwrap_or(0.0) - 0.5f64.sin()).abs() < 1e-12);
}
