//! Every documented range ([`ipc_types::ranges`]) exercised: for each row of the scenario and
//! message tables, each value just out of range is rejected by the loader or by `validate`,
//! naming the key or field; the in-range neighbours are accepted. A row without a case here
//! fails the test, so a new range cannot go unexercised.

use ipc_types::ranges::{self, Kind, MESSAGES, Range, SAMPLE_SCENARIO, SCENARIO};
use ipc_types::{
    FUTURE_TOLERANCE_NS, Goal, Header, Message, ObstacleSnapshot, PlannedPath, Point2, RobotState,
    Scenario,
};

const NOW: u64 = 1_000_000_000_000;

/// The key an error about `row` names (`obstacles[0].r` for `obstacles[i].r`).
fn named_key(row: &Range) -> String {
    row.input.replace("[i]", "[0]")
}

#[test]
fn every_scenario_range_is_enforced_by_the_loader() {
    assert!(Scenario::parse(SAMPLE_SCENARIO, "r.toml").is_ok());
    let mut checked = 0;
    for row in SCENARIO {
        for v in row.out_of_range_samples() {
            let text = ranges::scenario_with(row.input, v);
            let e = Scenario::parse(&text, "r.toml")
                .expect_err(&format!("{} = {v} accepted", row.input));
            let msg = e.to_string();
            assert_eq!(e.key(), Some(named_key(row).as_str()), "{msg}");
            assert!(msg.contains("r.toml"), "{msg}");
            assert!(!msg.contains('\n'), "{msg}");
            checked += 1;
        }
    }
    // The in-range ends are accepted where the rest of the file allows them.
    for (key, v) in [
        ("dynamics.period_s", 2e-3),
        ("dynamics.period_s", 3600.0),
        ("start_heading", -std::f64::consts::TAU),
        ("name", 64.0),
    ] {
        let text = ranges::scenario_with(key, v);
        assert!(Scenario::parse(&text, "r.toml").is_ok(), "{key} = {v}");
    }
    assert!(checked >= SCENARIO.len(), "{checked}");
}

#[test]
fn the_rules_next_to_the_ranges_are_enforced() {
    // issue 15: a tiny period made the feed publish 1.6 million snapshots a second.
    let e = Scenario::parse(&ranges::scenario_with("dynamics.period_s", 1e-9), "r.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("dynamics.period_s") && e.contains("1e-9") && e.contains("[0.001, 3600]"));
    // A step that makes the speed bound larger than a snapshot may carry.
    let fast = SAMPLE_SCENARIO.replacen("period_s = 0.2", "period_s = 0.001", 1);
    let e = Scenario::parse(&fast, "r.toml").unwrap_err();
    assert_eq!(e.key(), Some("dynamics.max_step"), "{e}");
    let wide = SAMPLE_SCENARIO.replacen("start_jitter = 1.0", "start_jitter = 25.0", 1);
    assert_eq!(
        Scenario::parse(&wide, "r.toml").unwrap_err().key(),
        Some("start_jitter")
    );
}

fn header() -> Header {
    Header {
        seq: 1,
        stamp_ns: NOW - 10,
    }
}

fn snapshot() -> ObstacleSnapshot {
    let discs = [ipc_types::Disc::new(1.0, 2.0, 0.5)];
    ObstacleSnapshot::from_slice(header(), &discs)
        .expect("fits")
        .with_motion(0.2, 1.0)
}

fn path() -> PlannedPath {
    PlannedPath::from_slice(header(), &[Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)])
        .expect("fits")
}

fn state() -> RobotState {
    RobotState {
        header: header(),
        ..RobotState::default()
    }
}

fn goal() -> Goal {
    Goal::new(header(), Point2::new(1.0, 1.0))
}

/// Each message type with `field` set to `v`, validated; `None` when `v` cannot be written
/// into the field (a negative magnitude).
fn validate_with(field: &str, v: f64) -> Option<Vec<Result<(), ipc_types::MessageError>>> {
    let int = |v: f64| (v >= 0.0).then_some(v as u32);
    let one = |r| Some(vec![r]);
    match field {
        "*.header.stamp_ns" => {
            let future = Header {
                seq: 1,
                stamp_ns: NOW + 2 * FUTURE_TOLERANCE_NS,
            };
            let _ = v;
            Some(vec![
                Goal {
                    header: future,
                    ..goal()
                }
                .validate(NOW),
                ObstacleSnapshot {
                    header: future,
                    ..snapshot()
                }
                .validate(NOW),
                PlannedPath {
                    header: future,
                    ..path()
                }
                .validate(NOW),
                RobotState {
                    header: future,
                    ..state()
                }
                .validate(NOW),
            ])
        }
        "Goal.x" => one(Goal { x: v, ..goal() }.validate(NOW)),
        "Goal.y" => one(Goal { y: v, ..goal() }.validate(NOW)),
        "ObstacleSnapshot.count" => one(ObstacleSnapshot {
            count: int(v)?,
            ..snapshot()
        }
        .validate(NOW)),
        "ObstacleSnapshot.flags" => one(ObstacleSnapshot {
            flags: int(v)?,
            ..snapshot()
        }
        .validate(NOW)),
        "ObstacleSnapshot.period_s" => one(ObstacleSnapshot {
            period_s: v,
            ..snapshot()
        }
        .validate(NOW)),
        "ObstacleSnapshot.speed_bound_mps" => one(ObstacleSnapshot {
            speed_bound_mps: v,
            ..snapshot()
        }
        .validate(NOW)),
        "ObstacleSnapshot.obstacles.x"
        | "ObstacleSnapshot.obstacles.y"
        | "ObstacleSnapshot.obstacles.r"
        | "ObstacleSnapshot.obstacles.speed" => {
            let mut s = snapshot();
            let o = &mut s.obstacles[0];
            match field.rsplit('.').next() {
                Some("x") => o.x = v,
                Some("y") => o.y = v,
                Some("r") => o.r = v,
                _ if v < 0.0 => return None,
                _ => {
                    s.speed_bound_mps = s.speed_bound_mps.max(v.min(50.0));
                    s.obstacles[0].vx = v;
                }
            }
            one(s.validate(NOW))
        }
        "PlannedPath.count" => one(PlannedPath {
            count: int(v)?,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.status" => one(PlannedPath {
            status: int(v)?,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.phase" => one(PlannedPath {
            phase: int(v)?,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.reason" => one(PlannedPath {
            reason: int(v)?,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.algorithm" => one(PlannedPath {
            algorithm: int(v)?,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.cost" => one(PlannedPath { cost: v, ..path() }.validate(NOW)),
        "PlannedPath.length_m" => one(PlannedPath {
            length_m: v,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.duration_s" => one(PlannedPath {
            duration_s: v,
            ..path()
        }
        .validate(NOW)),
        "PlannedPath.waypoints" => {
            let mut p = path();
            p.waypoints[1][0] = v;
            one(p.validate(NOW))
        }
        "RobotState.odom.x/y" => {
            let mut s = state();
            s.odom.y = v;
            one(s.validate(NOW))
        }
        "RobotState.truth.x/y" => {
            let mut s = state();
            s.truth.x = v;
            one(s.validate(NOW))
        }
        "RobotState.odom.theta" => {
            let mut s = state();
            s.odom.theta = v;
            one(s.validate(NOW))
        }
        "RobotState.truth.theta" => {
            let mut s = state();
            s.truth.theta = v;
            one(s.validate(NOW))
        }
        "RobotState.v_mps" => one(RobotState {
            v_mps: v,
            ..state()
        }
        .validate(NOW)),
        "RobotState.omega_radps" => one(RobotState {
            omega_radps: v,
            ..state()
        }
        .validate(NOW)),
        "RobotState.goal_x/y" => {
            let with_goal = RobotState {
                goal_seq: 0,
                ..state()
            };
            // Without a goal (`goal_seq` = NO_SEQ) the fields are not read, so not checked.
            assert!(
                RobotState {
                    goal_x: v,
                    ..state()
                }
                .validate(NOW)
                .is_ok()
            );
            Some(vec![
                RobotState {
                    goal_x: v,
                    ..with_goal
                }
                .validate(NOW),
                RobotState {
                    goal_y: v,
                    ..with_goal
                }
                .validate(NOW),
            ])
        }
        "RobotState.min_clearance_m" => one(RobotState {
            min_clearance_m: v,
            ..state()
        }
        .validate(NOW)),
        "RobotState.distance_m" => one(RobotState {
            distance_m: v,
            ..state()
        }
        .validate(NOW)),
        "RobotState.status" => one(RobotState {
            status: int(v)?,
            ..state()
        }
        .validate(NOW)),
        other => panic!("no message case for the documented field `{other}`"),
    }
}

#[test]
fn every_message_range_is_enforced_by_validate() {
    for ok in [
        goal().validate(NOW),
        snapshot().validate(NOW),
        path().validate(NOW),
        state().validate(NOW),
    ] {
        ok.expect("the base messages are valid");
    }
    let mut checked = 0;
    for row in MESSAGES {
        let mut samples = row.out_of_range_samples();
        if row.input == "*.header.stamp_ns" {
            samples = vec![(NOW + 2 * FUTURE_TOLERANCE_NS) as f64];
        }
        assert!(!samples.is_empty(), "{row:?}");
        for v in samples {
            let Some(results) = validate_with(row.input, v) else {
                continue;
            };
            for r in results {
                let e = r.expect_err(&format!("{} = {v} accepted", row.input));
                assert!(!e.to_string().is_empty());
                checked += 1;
            }
        }
        if row.kind == Kind::Real && row.hi.is_finite() && row.lo.is_finite() {
            let mid = 0.5 * (row.lo + row.hi).min(1.0);
            if let Some(results) = validate_with(row.input, mid.max(row.lo).min(row.hi)) {
                let inside = ranges::of(MESSAGES, row.input).contains(mid);
                if inside && !row.input.ends_with(".r") {
                    for r in results {
                        assert!(r.is_ok(), "{} = {mid}: {r:?}", row.input);
                    }
                }
            }
        }
    }
    assert!(checked >= MESSAGES.len(), "{checked}");
}

#[test]
fn a_goal_outside_the_receivers_bounds_is_out_of_range() {
    // issue 15: a goal in millimetres (x = 1e9) used to be planned toward.
    let far = Goal::new(header(), Point2::new(1e9, 0.0));
    assert_eq!(
        far.validate(NOW).unwrap_err().kind(),
        ipc_types::MessageErrorKind::OutOfRange
    );
    let outside = Goal::new(header(), Point2::new(12.0, 0.0));
    assert!(outside.validate(NOW).is_ok());
    let e = outside.validate_within(NOW, [-10.0, 10.0]).unwrap_err();
    assert!(
        e.to_string().contains("12") && e.to_string().contains("[-10, 10]"),
        "{e}"
    );
    assert!(goal().validate_within(NOW, [-10.0, 10.0]).is_ok());
}
