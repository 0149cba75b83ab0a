//! The bridge's flags and their checks (every bad value: one line, exit 2).

use std::collections::BTreeSet;

use clap::Parser;
use node_runtime::BadInput;
use node_runtime::cli::{parse_namespace, parse_prefix};
use tools::record::wire::Kind;

/// One mirrored topic: the namespace and the topic (which decides the message type).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Route<'a> {
    /// The service namespace.
    pub namespace: &'a str,
    /// The topic.
    pub kind: Kind,
}

/// A `--export`/`--import` entry: `topic` (in `--namespace`) or `namespace/topic`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TopicRef {
    /// `None`: the `--namespace`.
    pub namespace: Option<String>,
    /// The topic.
    pub kind: Kind,
}

/// Mirror chosen topics of a namespace between this host's iceoryx2 domain and Zenoh.
#[derive(Debug, Clone, Parser)]
#[command(name = "bridge", version, about)]
#[command(group = clap::ArgGroup::new("link").required(true).args(["listen", "connect"]))]
pub struct Args {
    /// Service namespace of the topics (`replan/<NS>/<topic>`, in iceoryx2 and as Zenoh key).
    #[arg(long, value_parser = parse_namespace)]
    pub namespace: String,
    /// iceoryx2 prefix (domain); default: $REPLAN_IOX2_PREFIX or iceoryx2's own.
    #[arg(long, value_parser = parse_prefix)]
    pub iox_prefix: Option<String>,
    /// Zenoh endpoint to listen on, `tcp/HOST:PORT` (the other bridge connects here).
    #[arg(long, value_parser = parse_endpoint, conflicts_with = "connect")]
    pub listen: Option<String>,
    /// Zenoh endpoint of the other bridge, `tcp/HOST:PORT` (retried until it answers).
    #[arg(long, value_parser = parse_endpoint)]
    pub connect: Option<String>,
    /// Topics published in this domain to send to Zenoh: comma-separated `topic` or
    /// `namespace/topic`, topics obstacles, robot_state, path, goal.
    #[arg(long, value_delimiter = ',', value_parser = parse_topic)]
    pub export: Vec<TopicRef>,
    /// Topics received from Zenoh to publish in this domain (same form as --export).
    #[arg(long = "import", value_delimiter = ',', value_parser = parse_topic)]
    pub import: Vec<TopicRef>,
    /// Replace `header.stamp_ns` of every imported message by this host's CLOCK_MONOTONIC
    /// at arrival (two hosts: their monotonic clocks are unrelated). Off: exact bytes.
    #[arg(long)]
    pub restamp: bool,
}

/// Checks `tcp/HOST:PORT` (the only transport this build of Zenoh has).
pub fn parse_endpoint(s: &str) -> Result<String, String> {
    let Some(addr) = s.strip_prefix("tcp/") else {
        return Err(format!(
            "'{s}' is not tcp/HOST:PORT (this build speaks Zenoh over TCP only)"
        ));
    };
    match addr.rsplit_once(':') {
        Some((host, port)) if !host.is_empty() && port.parse::<u16>().is_ok() => {
            zenoh::config::EndPoint::try_from(s.to_owned())
                .map(|_| s.to_owned())
                .map_err(|e| format!("'{s}' is not a Zenoh endpoint: {e}"))
        }
        _ => Err(format!("'{s}' is not tcp/HOST:PORT with PORT in 0..=65535")),
    }
}

/// Parses `topic` or `namespace/topic`.
pub fn parse_topic(s: &str) -> Result<TopicRef, String> {
    let s = s.trim();
    let (namespace, topic) = match s.rsplit_once('/') {
        Some((ns, topic)) => (Some(parse_namespace(ns)?), topic),
        None => (None, s),
    };
    let kind = Kind::from_topic(topic).ok_or_else(|| {
        let known: Vec<&str> = Kind::ALL.iter().map(|k| k.topic()).collect();
        format!("'{topic}' is not a topic (one of {})", known.join(", "))
    })?;
    Ok(TopicRef { namespace, kind })
}

impl Args {
    /// The routes of `refs`, namespaces resolved.
    fn routes<'a>(&'a self, refs: &'a [TopicRef]) -> BTreeSet<Route<'a>> {
        refs.iter()
            .map(|r| Route {
                namespace: r.namespace.as_deref().unwrap_or(&self.namespace),
                kind: r.kind,
            })
            .collect()
    }

    /// The exported and the imported routes: at least one, none both (a bridge never sends
    /// back what it received: no loops).
    pub fn check(&self) -> Result<(Vec<Route<'_>>, Vec<Route<'_>>), BadInput> {
        let export = self.routes(&self.export);
        let import = self.routes(&self.import);
        if export.is_empty() && import.is_empty() {
            return Err(BadInput::new(
                "--export/--import",
                "name at least one topic to mirror (e.g. --export obstacles,path --import robot_state,goal)",
            ));
        }
        if let Some(both) = export.intersection(&import).next() {
            return Err(BadInput::new(
                "--export/--import",
                format!(
                    "{}/{} is both exported and imported (a bridge would send back what it received)",
                    both.namespace,
                    both.kind.topic()
                ),
            ));
        }
        Ok((export.into_iter().collect(), import.into_iter().collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Args, clap::Error> {
        Args::try_parse_from(std::iter::once("bridge").chain(args.iter().copied()))
    }

    #[test]
    fn endpoints_must_be_tcp_host_port() {
        assert!(parse_endpoint("tcp/127.0.0.1:7447").is_ok());
        assert!(parse_endpoint("tcp/robot.local:7447").is_ok());
        for bad in [
            "udp/127.0.0.1:7447",
            "tcp/127.0.0.1",
            "tcp/:7447",
            "tcp/h:99999",
            "x",
        ] {
            assert!(parse_endpoint(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn topics_resolve_in_the_namespace_or_their_own() {
        let a = parse(&[
            "--namespace",
            "ns",
            "--listen",
            "tcp/127.0.0.1:7447",
            "--export",
            "obstacles,path",
            "--import",
            "robot_state,other/path",
        ])
        .unwrap();
        let (export, import) = a.check().unwrap();
        assert_eq!(export.len(), 2);
        assert_eq!(import[0].namespace, "ns");
        assert!(
            import
                .iter()
                .any(|r| r.namespace == "other" && r.kind == Kind::Path)
        );
    }

    #[test]
    fn what_is_rejected() {
        let base = ["--namespace", "ns", "--listen", "tcp/127.0.0.1:7447"];
        let with = |extra: &[&str]| {
            let mut v: Vec<&str> = base.to_vec();
            v.extend_from_slice(extra);
            parse(&v)
        };
        assert!(with(&["--export", "bogus"]).is_err());
        assert!(with(&["--connect", "tcp/127.0.0.1:1", "--export", "path"]).is_err());
        assert!(parse(&["--namespace", "ns", "--export", "path"]).is_err());
        let overlap = with(&["--export", "path", "--import", "ns/path"]).unwrap();
        assert!(overlap.check().unwrap_err().reason.contains("both"));
        assert!(with(&[]).unwrap().check().is_err());
    }
}
