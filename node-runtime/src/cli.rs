//! What every command-line tool of the workspace parses and prints the same way: points,
//! vectors, bounded numbers, namespaces and iceoryx2 prefixes as clap value parsers, and the
//! one-line error conventions (exit code 2 for a bad flag, the error chain on one line).

use std::process::ExitCode;

use std::path::PathBuf;

use ipc_types::scenario::Scenario;
use ipc_types::{Point2, Profile};

use crate::exit::BadInput;

/// Parses `"x,y"` into a point; both numbers must be finite (spaces allowed).
pub fn parse_point(s: &str) -> Result<Point2, String> {
    let v = parse_vector(s)?;
    match v.as_slice() {
        [x, y] => Ok(Point2::new(*x, *y)),
        _ => Err(format!("expected two numbers 'x,y', got '{s}'")),
    }
}

/// Parses a comma-separated list of finite numbers.
pub fn parse_vector(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .map(|part| {
            let part = part.trim();
            match part.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(format!("'{part}' is not a finite number (in '{s}')")),
                Err(_) => Err(format!("'{part}' is not a number (in '{s}')")),
            }
        })
        .collect()
}

/// A clap value parser of a number in `[lo, hi]`.
pub fn range_parser(lo: f64, hi: f64) -> impl Fn(&str) -> Result<f64, String> + Clone {
    move |s: &str| match s.trim().parse::<f64>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a number in [{lo}, {hi}]")),
    }
}

/// A clap value parser of a service namespace ([`ipc_types::validate_namespace`]).
pub fn parse_namespace(s: &str) -> Result<String, String> {
    ipc_types::validate_namespace(s)
        .map(|()| s.to_owned())
        .map_err(|e| e.to_string())
}

/// A clap value parser of an iceoryx2 prefix (a valid file name).
pub fn parse_prefix(s: &str) -> Result<String, String> {
    crate::transport::iceoryx_config(Some(s))
        .map(|_| s.to_owned())
        .map_err(|e| e.to_string())
}

/// The scenario file and its `--start` / `--goal` overrides: every binary that plans,
/// simulates or moves obstacles takes them.
#[derive(Debug, Clone, clap::Args)]
pub struct WorldArgs {
    /// Scenario file (TOML, SPEC §1).
    #[arg(long, default_value = "scenarios/paper-dynamic.toml")]
    pub scenario: PathBuf,
    /// Start override "x,y" (m).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Point2>,
    /// Goal override "x,y" (m): for a daemon, the goal until a goal message arrives.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<Point2>,
}

impl WorldArgs {
    /// The scenario file with the `--start` / `--goal` overrides applied. A bad file is a
    /// [`ipc_types::ScenarioError`], a bad override a [`BadInput`]: both exit 2.
    pub fn load_scenario(&self) -> anyhow::Result<Scenario> {
        let mut scenario = Scenario::load(&self.scenario)?;
        if let Some(p) = self.start {
            scenario = scenario
                .with_start(p)
                .map_err(|e| BadInput::new("--start", e))?;
        }
        if let Some(p) = self.goal {
            scenario = scenario
                .with_goal(p)
                .map_err(|e| BadInput::new("--goal", e))?;
        }
        Ok(scenario)
    }
}

/// `--profile cautious|lean` and its short form `--lean`: the dynamic safety profile
/// ([`ipc_types::profile`]) of every binary that plans or follows in a moving world.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct ProfileArgs {
    /// Dynamic safety profile: cautious (the default) or lean (the planner passes closer and
    /// the robot's safety layer looks at where obstacles are now: shorter trips, more
    /// contacts; docs/dynamic-tuning/README.md).
    #[arg(long, default_value = "cautious")]
    pub profile: Profile,
    /// Short for `--profile lean`.
    #[arg(long, conflicts_with = "profile")]
    pub lean: bool,
}

impl ProfileArgs {
    /// The profile the flags name.
    pub fn profile(&self) -> Profile {
        if self.lean {
            Profile::Lean
        } else {
            self.profile
        }
    }
}

/// The flags every daemon takes: the world, the namespace and the iceoryx2 domain.
#[derive(Debug, Clone, clap::Args)]
pub struct NodeArgs {
    /// The scenario and its overrides.
    #[command(flatten)]
    pub world: WorldArgs,
    /// Service namespace: topics are `replan/<NS>/...` (default: the scenario's name).
    #[arg(long, value_parser = parse_namespace)]
    pub namespace: Option<String>,
    /// iceoryx2 domain prefix (default: $REPLAN_IOX2_PREFIX, else iceoryx2's `iox2_`).
    #[arg(long, value_parser = parse_prefix)]
    pub iox_prefix: Option<String>,
}

impl NodeArgs {
    /// The scenario with its overrides ([`WorldArgs::load_scenario`]).
    pub fn load_scenario(&self) -> anyhow::Result<Scenario> {
        self.world.load_scenario()
    }

    /// `--namespace`, else the scenario's name (which must then be a valid namespace).
    pub fn namespace(&self, scenario: &Scenario) -> Result<String, BadInput> {
        match &self.namespace {
            Some(ns) => Ok(ns.clone()),
            None => ipc_types::validate_namespace(&scenario.name)
                .map(|()| scenario.name.clone())
                .map_err(|e| {
                    BadInput::new(
                        "--namespace",
                        format!(
                            "the scenario name `{}` is no namespace ({e}); pass --namespace",
                            scenario.name
                        ),
                    )
                }),
        }
    }
}

/// An error and its causes on one line (`a: b: c`), skipping a cause its parent already
/// quotes.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = String::new();
    let mut next = Some(e);
    while let Some(err) = next {
        let cause = err.to_string();
        if !line.contains(&cause) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&cause);
        }
        next = err.source();
    }
    line
}

/// Reports a clap error as one line on stderr (`PROGRAM: error: ...`, naming the flag and
/// why) and returns exit code 2; `--help` and `--version` print as usual and return 0.
pub fn flag_error(program: &str, e: &clap::Error) -> ExitCode {
    if !e.use_stderr() {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    eprintln!("{program}: error: {}", flag_error_line(e));
    ExitCode::from(2)
}

/// The one line of a clap error: its first line, and when that ends with `:` (e.g. "the
/// following required arguments were not provided:") the indented lines it introduces.
fn flag_error_line(e: &clap::Error) -> String {
    let text = e.to_string();
    let mut lines = text.lines();
    let mut line = lines
        .next()
        .unwrap_or("bad arguments")
        .trim_start_matches("error: ")
        .to_string();
    if line.ends_with(':') {
        for more in lines.take_while(|l| l.starts_with("  ")) {
            line.push(' ');
            line.push_str(more.trim());
        }
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_argument_is_named_on_the_one_line() {
        #[derive(Debug, clap::Parser)]
        struct Args {
            #[arg(long)]
            out: String,
        }
        let e = <Args as clap::Parser>::try_parse_from(["x"]).unwrap_err();
        let line = flag_error_line(&e);
        assert!(line.contains("--out"), "{line}");
        assert!(!line.contains('\n'), "{line}");
    }

    #[test]
    fn parse_point_accepts_negative_and_spaces() {
        assert_eq!(parse_point("-4.5, -2.5").unwrap(), Point2::new(-4.5, -2.5));
    }

    #[test]
    fn parse_point_rejects_bad_input() {
        assert!(parse_point("1").is_err());
        assert!(parse_point("1,2,3").is_err());
        assert!(parse_point("1,nan").is_err());
        assert!(parse_point("a,b").unwrap_err().contains("'a'"));
    }

    #[test]
    fn range_parser_keeps_the_bounds() {
        let p = range_parser(0.0, 1.0);
        assert_eq!(p("0"), Ok(0.0));
        assert_eq!(p(" 1 "), Ok(1.0));
        for bad in ["-0.1", "1.5", "nan", "x"] {
            assert!(p(bad).unwrap_err().contains(bad), "{bad}");
        }
    }

    #[test]
    fn namespace_and_prefix_parsers_reject_bad_names() {
        assert_eq!(parse_namespace("soak_1").as_deref(), Ok("soak_1"));
        assert!(parse_namespace("a/b").is_err());
        assert!(parse_prefix("rp_1_").is_ok());
        assert!(parse_prefix("a/b").is_err());
    }

    #[test]
    fn the_profile_flags_name_one_profile() {
        #[derive(Debug, clap::Parser)]
        struct Args {
            #[command(flatten)]
            profile: ProfileArgs,
        }
        let parse = |argv: &[&str]| {
            <Args as clap::Parser>::try_parse_from(std::iter::once("x").chain(argv.iter().copied()))
                .map(|a| a.profile.profile())
        };
        assert_eq!(parse(&[]).unwrap(), Profile::Cautious);
        assert_eq!(parse(&["--lean"]).unwrap(), Profile::Lean);
        assert_eq!(parse(&["--profile", "lean"]).unwrap(), Profile::Lean);
        assert_eq!(
            parse(&["--profile", "cautious"]).unwrap(),
            Profile::Cautious
        );
        for bad in [
            &["--profile", "fast"][..],
            &["--lean", "--profile", "cautious"],
        ] {
            let e = parse(bad).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad:?}");
            assert!(flag_error_line(&e).contains("--profile"), "{bad:?}: {e}");
        }
    }

    #[derive(Debug)]
    struct Outer(std::io::Error);
    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "cannot open x: {}", self.0)
        }
    }
    impl std::error::Error for Outer {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn one_line_skips_a_cause_already_quoted() {
        let e = Outer(std::io::Error::other("denied"));
        assert_eq!(one_line(&e), "cannot open x: denied");
    }
}
