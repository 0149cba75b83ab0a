use proptest::prelude::*;

use super::*;

const FILE: &str = "test.toml";

const VALID: &str = r#"name = "t"
bounds = [-10.0, 10.0]
start = [0.0, 2.0]
goal = [6.0, 6.0]
start_heading = 0.0
start_jitter = 1.0
goal_jitter = 0.5

[dynamics]
period_s = 0.2
radius = 2.0
max_step = 0.1

[[obstacles]]
x = 2.5
y = 0.0
r = 1.0

[[obstacles]]
x = 4.0
y = 4.4
r = 1.5
"#;

fn scenarios_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// `VALID` with the first line starting with `prefix` replaced by `line`.
fn with_line(prefix: &str, line: &str) -> String {
    let mut done = false;
    VALID
        .lines()
        .map(|l| {
            if !done && l.starts_with(prefix) {
                done = true;
                line.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Asserts the error message names the file, the key and the value; returns it.
fn err_names(text: &str, key: &str, value: &str) -> String {
    let err = Scenario::parse(text, FILE).expect_err("must be rejected");
    let msg = err.to_string();
    assert!(msg.contains(FILE), "file missing in: {msg}");
    assert!(
        msg.contains(&format!("`{key}`")),
        "key `{key}` missing in: {msg}"
    );
    assert!(msg.contains(value), "value {value} missing in: {msg}");
    assert_eq!(err.key(), Some(key));
    assert_eq!(err.file(), FILE);
    msg
}

#[test]
fn both_paper_scenarios_load() {
    let s = Scenario::load(scenarios_dir().join("paper-static.toml")).unwrap();
    assert_eq!(s.name, "paper-static");
    assert_eq!((s.lb, s.ub), (-10.0, 10.0));
    assert_eq!(s.start, Point2::new(0.0, 2.0));
    assert_eq!(s.goal, Point2::new(6.0, 6.0));
    assert_eq!(s.obstacles.len(), 4);
    assert_eq!(s.obstacles[1], Disc::new(4.0, 4.4, 1.5));
    assert!(!s.is_dynamic());
    let d = Scenario::load(scenarios_dir().join("paper-dynamic.toml")).unwrap();
    assert_eq!(
        d.dynamics,
        Some(Dynamics {
            period_s: 0.2,
            radius: 2.0,
            max_step: 0.1
        })
    );
    assert_eq!(d.start, Point2::new(-4.5, -2.5));
    assert!(d.origin.ends_with("paper-dynamic.toml"));
}

#[test]
fn shared_scenarios_match_the_repo_copies() {
    for name in ["paper-static.toml", "paper-dynamic.toml"] {
        let shared = std::path::Path::new("/work/shared/scenarios").join(name);
        let Ok(shared) = Scenario::load(&shared) else {
            continue;
        }; // absent off the dev machines
        let repo = Scenario::load(scenarios_dir().join(name)).unwrap();
        assert_eq!(
            Scenario {
                origin: String::new(),
                ..shared
            },
            Scenario {
                origin: String::new(),
                ..repo
            }
        );
    }
}

#[test]
fn valid_text_parses_with_defaults_for_optional_tables() {
    let s = Scenario::parse(VALID, FILE).unwrap();
    assert_eq!(s.goal_jitter, 0.5);
    let minimal = VALID.split("\n[dynamics]").next().unwrap();
    let s = Scenario::parse(minimal, FILE).unwrap();
    assert!(s.obstacles.is_empty());
    assert_eq!(s.dynamics, None);
}

#[test]
fn missing_key_is_named() {
    let text = VALID.replace("goal = [6.0, 6.0]\n", "");
    err_names(&text, "goal", "(missing)");
    let text = VALID.replacen("r = 1.5\n", "", 1);
    err_names(&text, "obstacles[1].r", "(missing)");
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let text = with_line("start_heading", "start_headin = 0.3");
    let msg = err_names(&text, "start_headin", "0.3");
    assert!(msg.contains("test.toml:5:"), "{msg}");
    let text = VALID.replace("max_step = 0.1", "max_step = 0.1\nmax_stepp = 9");
    err_names(&text, "dynamics.max_stepp", "9");
    let text = VALID.replace("\nr = 1.0", "\nr = 1.0\nz = 4");
    err_names(&text, "obstacles[0].z", "4");
}

#[test]
fn wrong_type_is_named_with_line_and_column() {
    let msg = err_names(
        &with_line("start_jitter", r#"start_jitter = "one""#),
        "start_jitter",
        r#""one""#,
    );
    assert!(msg.contains("test.toml:6:16"), "{msg}");
    err_names(
        &with_line("start =", r#"start = [0.0, true]"#),
        "start",
        "true",
    );
    err_names(&with_line("name", "name = 3"), "name", "3");
    err_names(
        &VALID.replace("y = 4.4", "y = [4.4]"),
        "obstacles[1].y",
        "[4.4]",
    );
}

#[test]
fn wrong_array_length_is_rejected() {
    let msg = err_names(
        &with_line("start =", "start = [0.0, 2.0, 3.0]"),
        "start",
        "[0.0, 2.0, 3.0]",
    );
    assert!(msg.contains("test.toml:3"), "{msg}");
    err_names(&with_line("bounds", "bounds = [1.0]"), "bounds", "[1.0]");
}

#[test]
fn syntax_error_names_line_and_text() {
    let err = Scenario::parse(&with_line("goal", "goal = [6.0,"), FILE).unwrap_err();
    assert!(
        matches!(
            err,
            ScenarioError::Parse { line: 4, .. } | ScenarioError::Parse { line: 5, .. }
        ),
        "{err}"
    );
    assert!(err.to_string().contains(FILE));
}

#[test]
fn non_finite_numbers_are_rejected() {
    err_names(
        &with_line("start_heading", "start_heading = nan"),
        "start_heading",
        "NaN",
    );
    err_names(&with_line("goal", "goal = [inf, 6.0]"), "goal", "inf");
    err_names(
        &with_line("bounds", "bounds = [-inf, 10.0]"),
        "bounds",
        "-inf",
    );
    err_names(
        &VALID.replace("x = 2.5", "x = nan"),
        "obstacles[0].x",
        "NaN",
    );
    err_names(
        &VALID.replace("period_s = 0.2", "period_s = inf"),
        "dynamics.period_s",
        "inf",
    );
}

#[test]
fn non_positive_radius_is_rejected_with_its_line() {
    let msg = err_names(&VALID.replace("r = 1.5", "r = 0.0"), "obstacles[1].r", "0");
    assert!(
        msg.contains("test.toml:19"),
        "line of the [[obstacles]] table: {msg}"
    );
    err_names(
        &VALID.replace("\nr = 1.0", "\nr = -2"),
        "obstacles[0].r",
        "-2",
    );
}

#[test]
fn bounds_must_be_increasing() {
    let msg = err_names(
        &with_line("bounds", "bounds = [10.0, -10.0]"),
        "bounds",
        "[10, -10]",
    );
    assert!(msg.contains("lb must be < ub"));
    err_names(
        &with_line("bounds", "bounds = [1.0, 1.0]"),
        "bounds",
        "[1, 1]",
    );
}

#[test]
fn endpoints_outside_bounds_or_inside_obstacles_are_rejected() {
    err_names(
        &with_line("start =", "start = [0.0, 12.0]"),
        "start",
        "[0, 12]",
    );
    err_names(
        &with_line("goal", "goal = [-10.5, 0.0]"),
        "goal",
        "[-10.5, 0]",
    );
    let msg = err_names(
        &with_line("start =", "start = [2.5, 0.5]"),
        "start",
        "[2.5, 0.5]",
    );
    assert!(msg.contains("inside obstacles[0]"), "{msg}");
    err_names(&with_line("goal", "goal = [4.0, 4.0]"), "goal", "[4, 4]");
}

#[test]
fn negative_jitter_and_bad_dynamics_are_rejected() {
    err_names(
        &with_line("start_jitter", "start_jitter = -0.1"),
        "start_jitter",
        "-0.1",
    );
    err_names(
        &with_line("goal_jitter", "goal_jitter = -1"),
        "goal_jitter",
        "-1",
    );
    err_names(
        &VALID.replace("period_s = 0.2", "period_s = 0"),
        "dynamics.period_s",
        "0",
    );
    err_names(
        &VALID.replace("radius = 2.0", "radius = -2.0"),
        "dynamics.radius",
        "-2",
    );
    err_names(
        &VALID.replace("max_step = 0.1", "max_step = -0.1"),
        "dynamics.max_step",
        "-0.1",
    );
    assert!(Scenario::parse(&VALID.replace("max_step = 0.1", "max_step = 0"), FILE).is_ok());
}

#[test]
fn empty_name_is_rejected() {
    err_names(&with_line("name", r#"name = " ""#), "name", r#"" ""#);
}

#[test]
fn too_many_obstacles_are_rejected() {
    let mut text = VALID.split("\n[[obstacles]]").next().unwrap().to_owned();
    for i in 0..=MAX_OBSTACLES {
        text.push_str(&format!(
            "\n[[obstacles]]\nx = -9.0\ny = {}\nr = 0.1\n",
            -9.0 + 0.25 * i as f64
        ));
    }
    err_names(&text, "obstacles", "65 entries");
}

#[test]
fn unreadable_file_names_the_file() {
    let err = Scenario::load("/nonexistent/scenario.toml").unwrap_err();
    assert!(matches!(err, ScenarioError::Read { .. }));
    assert!(err.to_string().contains("/nonexistent/scenario.toml"));
}

#[test]
fn overrides_revalidate() {
    let s = Scenario::parse(VALID, FILE).unwrap();
    let moved = s
        .clone()
        .with_start(Point2::new(-3.0, -3.0))
        .unwrap()
        .with_goal(Point2::new(9.0, 9.0))
        .unwrap();
    assert_eq!(
        (moved.start, moved.goal),
        (Point2::new(-3.0, -3.0), Point2::new(9.0, 9.0))
    );
    let err = s.clone().with_goal(Point2::new(2.5, 0.0)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains(FILE) && msg.contains("`goal`") && msg.contains("[2.5, 0]"),
        "{msg}"
    );
    assert!(s.clone().with_start(Point2::new(f64::NAN, 0.0)).is_err());
    assert!(s.with_start(Point2::new(0.0, 11.0)).is_err());
}

/// A mutation of a text: insert, delete or replace at a byte position.
fn mutate(text: &str, pos: usize, len: usize, kind: u8, payload: &str) -> String {
    let floor = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let a = floor(pos % (text.len() + 1));
    let b = floor(a + len);
    match kind % 3 {
        0 => format!("{}{payload}{}", &text[..a], &text[a..]),
        1 => format!("{}{}", &text[..a], &text[b..]),
        _ => format!("{}{payload}{}", &text[..a], &text[b..]),
    }
}

fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_owned()),
        Just("-inf".to_owned()),
        Just("1e400".to_owned()),
        Just("-1".to_owned()),
        Just("0".to_owned()),
        Just("\"x\"".to_owned()),
        Just("[]".to_owned()),
        Just("[[obstacles]]\n".to_owned()),
        Just("[dynamics]\n".to_owned()),
        Just("=".to_owned()),
        Just("\n".to_owned()),
        any::<String>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_text_never_panics(text in any::<String>()) {
        let _ = Scenario::parse(&text, FILE);
    }

    #[test]
    fn mutations_of_a_valid_file_never_panic_and_accepted_ones_are_valid(
        muts in proptest::collection::vec((any::<usize>(), 0usize..12, any::<u8>(), token()), 1..4),
    ) {
        let mut text = VALID.to_owned();
        for (pos, len, kind, payload) in &muts {
            text = mutate(&text, *pos, *len, *kind, payload);
        }
        match Scenario::parse(&text, FILE) {
            Ok(s) => {
                prop_assert!(s.validate().is_ok());
                prop_assert!(s.in_bounds(s.start) && s.in_bounds(s.goal));
            }
            Err(e) => prop_assert!(e.to_string().contains(FILE)),
        }
    }
}
