//! Property tests over random input: random bytes and TOML-shaped noise as scenario text
//! (`Scenario::parse` never panics, what it accepts obeys every rule, what it rejects is one
//! line naming the file), random messages with arbitrary field values (NaN, ±inf, huge counts)
//! into every `validate` (never panics, accepts nothing a receiver would read as NaN or out
//! of range), well-formed but out-of-range values (beyond every documented range of
//! `ipc_types::ranges`, each robot-state field beyond its own range too) into the loader and
//! `validate`, and random header streams into
//! `SeqTracker`.
//!
//! Complements `src/scenario/tests.rs` (random strings, mutations of one valid file) and the
//! per-message unit tests (one hand-made case per rule).

use ipc_types::obstacles::OBSTACLES_KNOWN_FLAGS;
use ipc_types::ranges::{self, MESSAGES, SCENARIO, WORLD_LIMIT_M};
use ipc_types::robot_state::ROBOT_KNOWN_STATUS;
use ipc_types::{
    FUTURE_TOLERANCE_NS, Goal, Header, MAX_OBSTACLES, MAX_SPEED_BOUND_MPS, MAX_WAYPOINTS, Message,
    NO_SEQ, ObstacleSnapshot, ObstacleWire, PATH_EVADE, PlannedPath, Point2, PoseWire, RobotState,
    Scenario, SeqTracker, algorithm_name, path_is_followable,
};
use proptest::prelude::*;

const FILE: &str = "fuzz.toml";
/// The receiver's clock in these tests.
const NOW: u64 = 1_000_000_000_000;

/// The numbers a receiver must not trip on.
fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(-f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(0.0),
        Just(-0.0),
        -1e9..0.0f64,
        prop::num::f64::ANY,
    ]
}

/// Well-formed numbers outside some documented range (issue 15): beyond the world limit, tiny
/// periods, the out-of-range samples of every table row, just outside a bound.
fn out_of_range() -> impl Strategy<Value = f64> {
    let samples: Vec<f64> = SCENARIO
        .iter()
        .chain(MESSAGES)
        .flat_map(|r| r.out_of_range_samples())
        .collect();
    prop_oneof![
        prop::sample::select(samples),
        WORLD_LIMIT_M..1e12f64,
        -1e12..-WORLD_LIMIT_M,
        1e-12..1e-3f64,
        3600.0..1e7f64,
    ]
}

/// Well-formed numbers just or far beyond a bound of the message field `field`'s documented
/// range (issue 15: a velocity in mm/s, a heading in degrees, a goal in millimetres).
fn beyond(field: &'static str) -> impl Strategy<Value = f64> {
    let r = *ranges::message(field);
    (
        any::<bool>(),
        prop_oneof![1e-9..1e-3f64, 1e-3..1.0f64, 1.0..1e9f64],
    )
        .prop_map(move |(below, excess)| {
            if (below || !r.hi.is_finite()) && r.lo.is_finite() {
                r.lo - excess * r.lo.abs().max(1.0)
            } else {
                r.hi + excess * r.hi.abs().max(1.0)
            }
        })
}

/// Typical values of `field`, sometimes hostile or beyond its range.
fn ranged(field: &'static str, typical: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![8 => typical, 1 => hostile(), 1 => beyond(field)]
}

/// Ordinary numbers, sometimes hostile or out-of-range ones.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![8 => -20.0..20.0f64, 1 => hostile(), 1 => out_of_range()]
}

/// A few `(index, field, value)` corruptions of an array of `len` entries of `fields` numbers
/// (none in about a third of the cases).
fn corruptions(len: usize, fields: usize) -> impl Strategy<Value = Vec<(usize, usize, f64)>> {
    prop_oneof![
        1 => Just(Vec::new()),
        2 => prop::collection::vec((0..len, 0..fields, hostile()), 1..4),
    ]
}

fn count(capacity: usize) -> impl Strategy<Value = u32> {
    prop_oneof![
        8 => 0..=capacity as u32,
        1 => Just(capacity as u32 + 1),
        1 => any::<u32>(),
    ]
}

fn stamp() -> impl Strategy<Value = u64> {
    prop_oneof![
        8 => 0..=NOW,
        1 => NOW..NOW + 2 * FUTURE_TOLERANCE_NS,
        1 => any::<u64>(),
    ]
}

fn header() -> impl Strategy<Value = Header> {
    (any::<u64>(), stamp()).prop_map(|(seq, stamp_ns)| Header { seq, stamp_ns })
}

fn snapshot() -> impl Strategy<Value = ObstacleSnapshot> {
    let wire = (
        (-20.0..20.0f64, -20.0..20.0f64, 0.01..3.0f64),
        (-0.4..0.4f64, -0.4..0.4f64),
    );
    (
        (header(), count(MAX_OBSTACLES)),
        prop_oneof![8 => 0..=OBSTACLES_KNOWN_FLAGS, 1 => any::<u32>()],
        prop_oneof![8 => 0.0..1.0f64, 1 => hostile()],
        prop_oneof![8 => 0.0..1.0f64, 1 => hostile()],
        prop::collection::vec(wire, MAX_OBSTACLES),
        corruptions(MAX_OBSTACLES, 5),
    )
        .prop_map(
            |((header, count), flags, period_s, speed_bound_mps, discs, bad)| {
                let mut m = ObstacleSnapshot {
                    header,
                    count,
                    flags,
                    period_s,
                    speed_bound_mps,
                    ..ObstacleSnapshot::default()
                };
                for (slot, ((x, y, r), (vx, vy))) in m.obstacles.iter_mut().zip(discs) {
                    *slot = ObstacleWire { x, y, r, vx, vy };
                }
                for (i, field, v) in bad {
                    let o = &mut m.obstacles[i];
                    *[&mut o.x, &mut o.y, &mut o.r, &mut o.vx, &mut o.vy][field] = v;
                }
                m
            },
        )
}

fn path() -> impl Strategy<Value = PlannedPath> {
    let ints = (
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
    );
    let metric = || prop_oneof![8 => 0.0..50.0f64, 1 => hostile()];
    (
        (header(), stamp(), stamp(), ints),
        (metric(), metric(), metric(), number()),
        (
            prop_oneof![8 => 0..=PATH_EVADE, 1 => any::<u32>()],
            prop_oneof![8 => 0u32..8, 1 => any::<u32>()],
            count(MAX_WAYPOINTS),
        ),
        prop::collection::vec((-20.0..20.0f64, -20.0..20.0f64), MAX_WAYPOINTS),
        corruptions(MAX_WAYPOINTS, 2),
    )
        .prop_map(|(h, f, codes, points, bad)| {
            let (header, obstacles_stamp_ns, state_stamp_ns, (a, b, c, d, e)) = h;
            let (cost, length_m, duration_s, min_clearance_m) = f;
            let (status, algorithm, count) = codes;
            let mut m = PlannedPath {
                header,
                obstacles_seq: a,
                obstacles_stamp_ns,
                state_seq: b,
                state_stamp_ns,
                goal_seq: c,
                cost,
                length_m,
                duration_s,
                min_clearance_m,
                planning_ns: d,
                evals: e,
                status,
                algorithm,
                count,
                ..PlannedPath::default()
            };
            for (slot, (x, y)) in m.waypoints.iter_mut().zip(points) {
                *slot = [x, y];
            }
            for (i, field, v) in bad {
                m.waypoints[i][field] = v;
            }
            m
        })
}

fn pose(theta: &'static str) -> impl Strategy<Value = PoseWire> {
    let pi = std::f64::consts::PI;
    (number(), number(), ranged(theta, -pi..pi)).prop_map(|(x, y, theta)| PoseWire { x, y, theta })
}

fn state() -> impl Strategy<Value = RobotState> {
    (
        (
            header(),
            pose("RobotState.odom.theta"),
            pose("RobotState.truth.theta"),
        ),
        (
            ranged("RobotState.v_mps", -1.0..1.0),
            ranged("RobotState.omega_radps", -4.0..4.0),
            number(),
            ranged("RobotState.goal_x/y", -20.0..20.0),
            ranged("RobotState.goal_x/y", -20.0..20.0),
            ranged("RobotState.min_clearance_m", -1.0..20.0),
        ),
        (prop_oneof![Just(NO_SEQ), any::<u64>()], any::<u64>()),
        (
            prop_oneof![3 => 0..=ROBOT_KNOWN_STATUS, 1 => any::<u32>()],
            any::<u32>(),
        ),
    )
        .prop_map(
            |((header, odom, truth), f, (goal_seq, path_seq), (status, collisions))| {
                let (v_mps, omega_radps, distance_m, goal_x, goal_y, min_clearance_m) = f;
                RobotState {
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
                    min_clearance_m,
                }
            },
        )
}

fn not_nan(values: &[f64]) -> bool {
    values.iter().all(|v| !v.is_nan())
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// One line of TOML-shaped noise: known and unknown keys, table headers, hostile values.
fn toml_line() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec![
        "name",
        "bounds",
        "start",
        "goal",
        "start_heading",
        "start_jitter",
        "goal_jitter",
        "x",
        "y",
        "r",
        "period_s",
        "radius",
        "max_step",
        "colour",
        "obstacles",
        "dynamics",
        "\"x\"",
        "obstacles.x",
        "dynamics.period_s",
    ]);
    let scalar = prop_oneof![
        number().prop_map(|v| format!("{v:?}")),
        prop::sample::select(vec![
            "nan",
            "+inf",
            "-inf",
            "-0.0",
            "1e400",
            "99999999999999999999",
            "0x10",
            "1_0.0",
            "true",
            "\"\"",
            "\"paper\"",
            "1979-05-27",
            "'a'",
            "\"\\u0000\"",
            "[]",
            "{}",
        ])
        .prop_map(str::to_owned),
    ];
    let array =
        prop::collection::vec(scalar.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", ")));
    let table = (scalar.clone(), scalar.clone(), scalar.clone())
        .prop_map(|(x, y, r)| format!("{{ x = {x}, y = {y}, r = {r} }}"));
    let value = prop_oneof![3 => scalar, 3 => array, 1 => table];
    prop_oneof![
        6 => (key, value).prop_map(|(k, v)| format!("{k} = {v}")),
        1 => Just("[[obstacles]]".to_owned()),
        1 => Just("[dynamics]".to_owned()),
        1 => Just("[obstacles]".to_owned()),
        1 => Just("# comment".to_owned()),
        1 => "[ -~]{0,12}",
    ]
}

/// A prefix of valid keys, so the noise often gets past the first missing key.
const HEAD: &str = "name = \"fuzz\"\nbounds = [-10.0, 10.0]\nstart = [0.0, 0.0]\n\
                    goal = [5.0, 5.0]\nstart_heading = 0.0\nstart_jitter = 0.5\n\
                    goal_jitter = 0.5\n";

fn check_parse(text: &str) -> Result<(), TestCaseError> {
    match Scenario::parse(text, FILE) {
        Ok(s) => {
            prop_assert!(s.validate().is_ok());
            prop_assert!(finite(&[
                s.lb,
                s.ub,
                s.start_heading,
                s.start_jitter,
                s.goal_jitter
            ]));
            prop_assert!(s.lb < s.ub && s.start_jitter >= 0.0 && s.goal_jitter >= 0.0);
            prop_assert!(s.obstacles.len() <= MAX_OBSTACLES);
            for p in [s.start, s.goal] {
                prop_assert!(finite(&[p.x, p.y]) && s.in_bounds(p));
                prop_assert!(!s.obstacles.iter().any(|o| o.contains(p)));
            }
            for o in &s.obstacles {
                prop_assert!(finite(&[o.x, o.y, o.r]) && o.r > 0.0);
            }
            if let Some(d) = s.dynamics {
                prop_assert!(finite(&[d.period_s, d.radius, d.max_step]));
                prop_assert!(d.period_s > 0.0 && d.radius > 0.0 && d.max_step >= 0.0);
                for (key, v) in [
                    ("dynamics.period_s", d.period_s),
                    ("dynamics.radius", d.radius),
                    ("dynamics.max_step", d.max_step),
                ] {
                    prop_assert!(ranges::scenario(key).contains(v), "{} = {}", key, v);
                }
                prop_assert!(d.max_step.min(2.0 * d.radius) / d.period_s <= MAX_SPEED_BOUND_MPS);
            }
            // Every accepted value lies in its documented range.
            for (key, v) in [
                ("bounds", s.lb),
                ("bounds", s.ub),
                ("start_heading", s.start_heading),
                ("start_jitter", s.start_jitter),
                ("goal_jitter", s.goal_jitter),
            ] {
                prop_assert!(ranges::scenario(key).contains(v), "{} = {}", key, v);
            }
            for o in &s.obstacles {
                prop_assert!(ranges::scenario("obstacles[i].r").contains(o.r));
                prop_assert!(o.x.abs() <= WORLD_LIMIT_M && o.y.abs() <= WORLD_LIMIT_M);
            }
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(msg.starts_with(FILE), "{}", msg);
            prop_assert!(!msg.contains('\n'), "not one line: {}", msg);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_bytes_as_scenario_text_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        check_parse(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn toml_shaped_noise_never_panics_and_accepted_files_obey_every_rule(
        lines in prop::collection::vec(toml_line(), 0..24),
        with_head in any::<bool>(),
    ) {
        let body = lines.join("\n");
        let text = if with_head { format!("{HEAD}{body}\n") } else { body };
        check_parse(&text)?;
    }

    #[test]
    fn snapshot_validate_accepts_only_finite_positive_discs(m in snapshot()) {
        if m.validate(NOW).is_ok() {
            prop_assert!(m.count as usize <= MAX_OBSTACLES);
            prop_assert!(m.header.stamp_ns <= NOW + FUTURE_TOLERANCE_NS);
            prop_assert!(m.flags & !OBSTACLES_KNOWN_FLAGS == 0);
            prop_assert!(m.period_s.is_finite() && m.period_s >= 0.0);
            prop_assert!((0.0..=MAX_SPEED_BOUND_MPS).contains(&m.speed_bound_mps));
            for o in m.moving() {
                prop_assert!(finite(&[o.vx, o.vy]));
                prop_assert!(o.speed() <= m.speed_bound_mps + 1e-9);
            }
            for d in m.discs() {
                prop_assert!(finite(&[d.x, d.y, d.r]) && d.r > 0.0);
                prop_assert!(d.x.abs() <= WORLD_LIMIT_M && d.y.abs() <= WORLD_LIMIT_M);
                prop_assert!(d.r <= WORLD_LIMIT_M);
            }
            prop_assert!(m.period_s <= 3600.0);
        }
    }

    #[test]
    fn path_validate_accepts_nothing_a_follower_could_trip_on(m in path()) {
        if m.validate(NOW).is_ok() {
            prop_assert!(m.count as usize <= MAX_WAYPOINTS);
            for s in [m.header.stamp_ns, m.obstacles_stamp_ns, m.state_stamp_ns] {
                prop_assert!(s <= NOW + FUTURE_TOLERANCE_NS);
            }
            prop_assert!(m.status <= PATH_EVADE && algorithm_name(m.algorithm).is_some());
            prop_assert!(not_nan(&[m.cost, m.length_m, m.duration_s, m.min_clearance_m]));
            prop_assert!(m.cost >= 0.0 && m.length_m >= 0.0 && m.duration_s >= 0.0);
            prop_assert!(m.points().all(|p: Point2| finite(&[p.x, p.y])));
            prop_assert!(m.points().all(|p| p.x.abs() <= WORLD_LIMIT_M && p.y.abs() <= WORLD_LIMIT_M));
            prop_assert!(!path_is_followable(m.status) || m.count >= 2);
        }
    }

    #[test]
    fn state_validate_accepts_no_nan_a_receiver_reads(m in state()) {
        if m.validate(NOW).is_ok() {
            prop_assert!(m.header.stamp_ns <= NOW + FUTURE_TOLERANCE_NS);
            let poses = [m.odom.x, m.odom.y, m.odom.theta, m.truth.x, m.truth.y, m.truth.theta];
            prop_assert!(finite(&poses) && finite(&[m.v_mps, m.omega_radps, m.distance_m]));
            prop_assert!(m.distance_m >= 0.0 && !m.min_clearance_m.is_nan());
            prop_assert!(m.status & !ROBOT_KNOWN_STATUS == 0);
            // The goal fields are read only when there is a goal (`RobotState::goal`).
            prop_assert!(m.goal().is_none_or(|g| finite(&[g.x, g.y])));
            // Every documented range holds (issue 15).
            let within = |field: &str, v: f64| ranges::message(field).contains(v);
            prop_assert!(within("RobotState.odom.theta", m.odom.theta));
            prop_assert!(within("RobotState.truth.theta", m.truth.theta));
            prop_assert!(within("RobotState.v_mps", m.v_mps));
            prop_assert!(within("RobotState.omega_radps", m.omega_radps));
            prop_assert!(within("RobotState.min_clearance_m", m.min_clearance_m));
            let goal_ok = m.goal().is_none_or(|g| {
                within("RobotState.goal_x/y", g.x) && within("RobotState.goal_x/y", g.y)
            });
            prop_assert!(goal_ok);
        }
    }

    #[test]
    fn goal_validate_accepts_only_finite_goals(h in header(), x in number(), y in number()) {
        let m = Goal::new(h, Point2::new(x, y));
        if m.validate(NOW).is_ok() {
            prop_assert!(finite(&[x, y]) && h.stamp_ns <= NOW + FUTURE_TOLERANCE_NS);
            prop_assert!(x.abs() <= WORLD_LIMIT_M && y.abs() <= WORLD_LIMIT_M);
        }
        // Inside the receiver's bounds, or rejected (issue 15: a goal at x = 1e9).
        if m.validate_within(NOW, [-10.0, 10.0]).is_ok() {
            prop_assert!((-10.0..=10.0).contains(&x) && (-10.0..=10.0).contains(&y));
        }
    }

    #[test]
    fn a_well_formed_value_outside_its_range_is_rejected_naming_the_key(
        row in 0..SCENARIO.len(),
        outside in prop_oneof![Just(-1.0), Just(1.0)],
        excess in prop_oneof![1e-9..1e-3f64, 1e-3..1.0f64, 1.0..1e9f64],
    ) {
        let r = &SCENARIO[row];
        // A number just or far beyond one bound (skipping an infinite or non-negative-integer one).
        let v = if outside < 0.0 && r.lo_open {
            r.lo
        } else if outside < 0.0 {
            r.lo - excess * r.lo.abs().max(1.0)
        } else {
            r.hi + excess * r.hi.abs().max(1.0)
        };
        prop_assume!(v.is_finite() && !r.contains(v));
        prop_assume!(!matches!(r.input, "name" | "obstacles") || v >= 0.0);
        let Some(text) = with_key(r.input, v) else { return Ok(()); };
        let e = Scenario::parse(&text, FILE).expect_err("out of range accepted");
        let key = r.input.replace("[i]", "[0]");
        prop_assert_eq!(e.key(), Some(key.as_str()), "{}", e);
        prop_assert!(!e.to_string().contains('\n'));
    }

    #[test]
    fn a_robot_state_with_one_field_beyond_its_range_is_rejected(
        field in prop::sample::select(vec![
            "RobotState.odom.theta",
            "RobotState.truth.theta",
            "RobotState.v_mps",
            "RobotState.omega_radps",
            "RobotState.goal_x/y",
            "RobotState.min_clearance_m",
        ]),
        v in prop_oneof![beyond("RobotState.v_mps"), beyond("RobotState.odom.theta"),
            beyond("RobotState.omega_radps"), beyond("RobotState.goal_x/y"),
            beyond("RobotState.min_clearance_m")],
    ) {
        prop_assume!(v.is_finite() && !ranges::message(field).contains(v));
        let mut m = RobotState { goal_seq: 0, ..RobotState::default() };
        prop_assert!(m.validate(NOW).is_ok());
        match field {
            "RobotState.odom.theta" => m.odom.theta = v,
            "RobotState.truth.theta" => m.truth.theta = v,
            "RobotState.v_mps" => m.v_mps = v,
            "RobotState.omega_radps" => m.omega_radps = v,
            "RobotState.goal_x/y" => m.goal_y = v,
            _ => m.min_clearance_m = v,
        }
        let e = m.validate(NOW).expect_err("out of range accepted");
        prop_assert_eq!(e.kind(), ipc_types::MessageErrorKind::OutOfRange, "{}", e);
    }

    #[test]
    fn seq_tracker_never_accepts_going_back_in_time_or_a_repeat(
        stream in prop::collection::vec((0u64..6, 0u64..6), 0..40),
    ) {
        let mut sut = SeqTracker::new();
        for (seq, stamp_ns) in stream {
            let h = Header { seq, stamp_ns };
            let before = sut.last();
            match sut.check(&h) {
                Ok(_) => {
                    if let Some(last) = before {
                        prop_assert!(h.stamp_ns >= last.stamp_ns, "{:?} after {:?}", h, last);
                        prop_assert!(h != last);
                        prop_assert!(h.seq > last.seq || h.stamp_ns > last.stamp_ns);
                    }
                    prop_assert_eq!(sut.last(), Some(h));
                }
                Err(_) => prop_assert_eq!(sut.last(), before),
            }
        }
    }
}

/// A valid dynamic scenario with one obstacle, `key` set to `v` (None: no number form).
fn with_key(key: &str, v: f64) -> Option<String> {
    let base = format!(
        "{HEAD}[[obstacles]]\nx = 2.5\ny = 0.0\nr = 1.0\n[dynamics]\nperiod_s = 0.2\nradius = 2.0\nmax_step = 0.1\n"
    );
    let line = match key {
        "name" => {
            let n = v.round();
            if !(0.0..=4096.0).contains(&n) || ranges::scenario("name").contains(n) {
                return None;
            }
            ("name", format!("name = {:?}", "n".repeat(n as usize)))
        }
        "bounds" if v < 0.0 => ("bounds", format!("bounds = [{v:?}, 10.0]")),
        "bounds" => ("bounds", format!("bounds = [-10.0, {v:?}]")),
        "start" => ("start", format!("start = [{v:?}, 0.0]")),
        "goal" => ("goal", format!("goal = [{v:?}, 5.0]")),
        "obstacles" => return None,
        k => {
            let short = k.rsplit('.').next().unwrap_or(k);
            (short, format!("{short} = {v:?}"))
        }
    };
    let (start, new) = line;
    let old = base
        .lines()
        .find(|l| l.starts_with(&format!("{start} =")))?;
    let text = format!("\n{base}").replacen(&format!("\n{old}\n"), &format!("\n{new}\n"), 1);
    Some(text[1..].to_owned())
}

/// The share of `n` values drawn from `strategy` that `accepted` says yes to.
fn acceptance<T: std::fmt::Debug>(
    strategy: impl Strategy<Value = T>,
    accepted: impl Fn(&T) -> bool,
    n: usize,
) -> f64 {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let hits = (0..n)
        .filter(|_| accepted(&strategy.new_tree(&mut runner).expect("a value").current()))
        .count();
    hits as f64 / n as f64
}

#[test]
fn the_generators_produce_both_accepted_and_rejected_input() {
    // Otherwise the properties above would hold vacuously.
    let shares = [
        (
            "snapshot",
            acceptance(snapshot(), |m| m.validate(NOW).is_ok(), 2000),
        ),
        (
            "path",
            acceptance(path(), |m| m.validate(NOW).is_ok(), 2000),
        ),
        (
            "state",
            acceptance(state(), |m| m.validate(NOW).is_ok(), 2000),
        ),
        (
            "scenario",
            acceptance(
                prop::collection::vec(toml_line(), 0..6),
                |l| Scenario::parse(&format!("{HEAD}{}\n", l.join("\n")), FILE).is_ok(),
                2000,
            ),
        ),
    ];
    for (what, share) in shares {
        println!("{what}: {share:.3} of the generated input accepted");
        assert!(
            (0.02..=0.98).contains(&share),
            "{what}: {share:.3} accepted"
        );
    }
}
