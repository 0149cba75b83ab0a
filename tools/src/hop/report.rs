//! What a hop run reports: per wait mode, four figures as percentiles in microseconds, as a
//! table or one JSON object.

use std::fmt::Write as _;

use hdrhistogram::Histogram;
use serde::Serialize;

/// One figure's distribution, in microseconds.
#[derive(Debug, Clone, Serialize)]
pub struct Figure {
    /// `ping_hop`, `pong_hop`, `round_trip` or `echo_turnaround`.
    pub figure: &'static str,
    /// Values recorded.
    pub count: u64,
    /// Median (µs).
    pub p50_us: f64,
    /// 90th percentile (µs).
    pub p90_us: f64,
    /// 99th percentile (µs).
    pub p99_us: f64,
    /// 99.9th percentile (µs).
    pub p999_us: f64,
    /// Largest value (µs).
    pub max_us: f64,
}

impl Figure {
    /// The percentiles of `h` (recorded in ns).
    pub fn from_ns(figure: &'static str, h: &Histogram<u64>) -> Self {
        let us = |q: f64| h.value_at_quantile(q) as f64 / 1e3;
        Self {
            figure,
            count: h.len(),
            p50_us: us(0.50),
            p90_us: us(0.90),
            p99_us: us(0.99),
            p999_us: us(0.999),
            max_us: h.max() as f64 / 1e3,
        }
    }
}

/// The figures of one wait mode.
#[derive(Debug, Clone, Serialize)]
pub struct ModeReport {
    /// `waitset` or `spin`.
    pub wait: &'static str,
    /// `local` (one iceoryx2 domain) or `bridge` (two domains joined by two bridges over
    /// Zenoh on loopback: every hop crosses both bridges).
    pub link: &'static str,
    /// Pings whose pong did not come back within the timeout.
    pub lost: u64,
    /// ping_hop, pong_hop, round_trip, echo_turnaround.
    pub figures: Vec<Figure>,
}

/// A whole hop run.
#[derive(Debug, Clone, Serialize)]
pub struct HopReport {
    /// `state`, `obstacles` or `path`.
    pub message: &'static str,
    /// Size of the message type (bytes), copied once into shared memory per send.
    pub bytes: usize,
    /// Pings per second.
    pub rate_hz: f64,
    /// Measured pings per mode.
    pub count: usize,
    /// Unmeasured pings before them.
    pub warmup: usize,
    /// CPUs of the main and the echo process, when pinned.
    pub pin: Option<[usize; 2]>,
    /// One entry per wait mode, in the order run.
    pub modes: Vec<ModeReport>,
}

/// The report as a table, one block per wait mode.
pub fn table(r: &HopReport) -> String {
    let mut s = String::new();
    let pin = r.pin.map_or("unpinned".to_string(), |[a, b]| {
        format!("pinned to CPUs {a},{b}")
    });
    let _ = writeln!(
        s,
        "hop: {} ({} B), {} Hz, {} pings after {} warm-up, {pin}",
        r.message, r.bytes, r.rate_hz, r.count, r.warmup
    );
    for m in &r.modes {
        let _ = writeln!(
            s,
            "\nwait = {}, link = {} (lost {})",
            m.wait, m.link, m.lost
        );
        let _ = writeln!(
            s,
            "{:<16} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9}",
            "figure (µs)", "count", "p50", "p90", "p99", "p99.9", "max"
        );
        for f in &m.figures {
            let _ = writeln!(
                s,
                "{:<16} {:>6} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1}",
                f.figure, f.count, f.p50_us, f.p90_us, f.p99_us, f.p999_us, f.max_us
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_are_in_microseconds_and_ordered() {
        let mut h = Histogram::<u64>::new_with_bounds(1, 60_000_000_000, 3).unwrap();
        for ns in 1..=1000u64 {
            h.record(ns * 1000).unwrap();
        }
        let f = Figure::from_ns("ping_hop", &h);
        assert_eq!(f.count, 1000);
        assert!((f.p50_us - 500.0).abs() < 1.0, "{f:?}");
        assert!(f.p50_us <= f.p90_us && f.p90_us <= f.p99_us && f.p99_us <= f.p999_us);
        assert!((f.max_us - 1000.0).abs() < 1.0, "{f:?}");
        let r = HopReport {
            message: "state",
            bytes: 1,
            rate_hz: 100.0,
            count: 1000,
            warmup: 0,
            pin: Some([0, 1]),
            modes: vec![ModeReport {
                wait: "spin",
                link: "local",
                lost: 0,
                figures: vec![f],
            }],
        };
        let t = table(&r);
        assert!(
            t.contains("pinned to CPUs 0,1") && t.contains("wait = spin"),
            "{t}"
        );
        assert!(
            t.lines()
                .any(|l| l.starts_with("ping_hop") && l.contains("500"))
        );
    }
}
