//! The Python controller on every path status: this test is the planner. On an empty field it
//! publishes a STANDOFF path (the controller drives to its end and waits there), an EVADE
//! path (it follows it, reporting EVADING), an UNSAFE one (it stops) and an OK one to the
//! goal (it arrives and exits 0), and reads the controller's states back.

use std::ops::ControlFlow;
use std::process::Command;
use std::time::{Duration, Instant};

use ipc_types::{
    Header, PATH_EVADE, PATH_OK, PATH_REASON_GOAL_COVERED, PATH_REASON_THREATENED, PATH_STANDOFF,
    PATH_UNSAFE, PlannedPath, Point2, ROBOT_EVADING, ROBOT_REACHED, ROBOT_STOPPED_UNSAFE,
    ROBOT_WAITING, RobotState,
};
use node_runtime::PrivateDomain;
use node_runtime::transport::{Topic, open_node};
use tools::observer::{ObserverConfig, observe};
use tools::proc::{Proc, describe, unique_name};

use crate::python::{example, venv_python};
use crate::support::{TempDir, exclusive, scenario_text};

/// A path from the robot's pose through `to`, planned for the scenario goal (seq 0).
fn path(header: Header, from: &RobotState, to: &[Point2], status: u32, reason: u32) -> PlannedPath {
    let mut points = vec![Point2::new(from.truth.x, from.truth.y)];
    points.extend_from_slice(to);
    let mut p = PlannedPath::from_slice(header, &points).expect("fits");
    (p.status, p.reason, p.goal_seq) = (status, reason, 0);
    (p.obstacles_stamp_ns, p.state_stamp_ns) = (header.stamp_ns, from.header.stamp_ns);
    (p.cost, p.length_m, p.duration_s) = (1.0, 1.0, 1.0);
    p
}

fn near(s: &RobotState, p: Point2) -> bool {
    (s.truth.x - p.x).hypot(s.truth.y - p.y) <= 0.06
}

#[test]
fn python_controller_waits_after_standoff_follows_evade_and_stops_on_unsafe() {
    let Some(python) = venv_python() else { return };
    let _machine = exclusive();
    let domain = PrivateDomain::new("e2e_pys").expect("a private domain");
    let dir = TempDir::new("e2e_pys");
    let file = dir.write(
        "field.toml",
        &scenario_text("field", [0.0, 0.0], [3.0, 0.0], &[], None),
    );
    let ns = unique_name("e2e_pys");
    let mut cmd = Command::new(&python);
    cmd.arg(example("controller.py"))
        .arg("--scenario")
        .arg(&file)
        .args(["--namespace", &ns, "--iox-prefix", domain.prefix()])
        .args(["--until-reached", "--timeout-s", "60", "--json"]);
    let mut controller = Proc::spawn("controller.py", cmd, false).expect("spawn the controller");
    let node = open_node("planner-stand-in", domain.config()).expect("node");
    let mut paths = Topic::<PlannedPath>::open(&node, &ns).expect("path topic");
    let obs = ObserverConfig {
        namespace: ns.clone(),
        prefix: Some(domain.prefix().to_owned()),
        tick: Duration::from_millis(50),
        publish_goals: false,
    };
    let (standoff_end, evade_end) = (Point2::new(1.0, 0.0), Point2::new(1.0, 1.0));
    let mut phase = 0;
    let mut evading_moving = false;
    let mut reason = String::from("timeout");
    let started = Instant::now();
    let (record, _) = observe(&obs, |rec, _| {
        if started.elapsed() > Duration::from_secs(45) || controller.try_status().is_some() {
            return ControlFlow::Break(());
        }
        let Some(s) = rec.last_state else {
            return ControlFlow::Continue(());
        };
        let moving = s.v_mps > 0.0;
        let next = match phase {
            0 if s.has(ROBOT_WAITING) && !moving && near(&s, standoff_end) => 1,
            1 if s.has(ROBOT_EVADING) && !moving && near(&s, evade_end) => 2,
            2 if s.has(ROBOT_STOPPED_UNSAFE) && !moving => 3,
            3 if s.has(ROBOT_REACHED) => {
                reason = "reached".into();
                return ControlFlow::Break(());
            }
            p => p,
        };
        evading_moving |= phase == 1 && s.has(ROBOT_EVADING) && moving;
        phase = next;
        let (to, status, why) = match phase {
            0 => (standoff_end, PATH_STANDOFF, PATH_REASON_GOAL_COVERED),
            1 => (evade_end, PATH_EVADE, PATH_REASON_THREATENED),
            2 => (Point2::new(3.0, 0.0), PATH_UNSAFE, 0),
            _ => (Point2::new(3.0, 0.0), PATH_OK, 0),
        };
        let header = paths.next_header();
        paths
            .send(&path(header, &s, &[to], status, why))
            .expect("send a path");
        ControlFlow::Continue(())
    })
    .expect("observe");
    let exit = describe(controller.terminate(Duration::from_secs(5)));
    let output = controller.output();
    assert_eq!(reason, "reached", "stuck in phase {phase}: {output:#?}");
    assert!(
        evading_moving,
        "never moved along the EVADE path reporting EVADING"
    );
    assert_eq!(record.rejected, 0, "Rust rejected Python messages");
    assert_eq!(exit, "exit 0", "{output:#?}");
    drop((paths, node, controller));
    drop(domain);
}
