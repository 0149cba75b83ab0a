//! CPU time and memory of a process, from `/proc`, and its usage over a soak.
//!
//! CPU time is `utime + stime` (fields 14 and 15 of `/proc/<pid>/stat`, in clock ticks of
//! `sysconf(_SC_CLK_TCK)`); memory is `VmRSS` (resident now) and `VmHWM` (peak resident)
//! of `/proc/<pid>/status`, in kB. [`Usage`] keeps a bounded series of samples and derives
//! the mean CPU share, the busiest sampling interval, and RSS growth after a warm-up.

use serde::Serialize;

/// One reading of one process.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Seconds since the soak started.
    pub t_s: f64,
    /// CPU time used so far (user + system, s).
    pub cpu_s: f64,
    /// Resident set now (kB).
    pub rss_kb: u64,
    /// Peak resident set so far (kB).
    pub hwm_kb: u64,
}

/// `utime + stime` (ticks) from the text of `/proc/<pid>/stat`.
pub fn parse_stat_ticks(stat: &str) -> Option<u64> {
    // The command name (field 2) is in parentheses and may hold spaces: skip past the last ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut fields = rest.split_whitespace();
    // After ')' comes field 3 (state); utime is field 14, i.e. the 12th from here.
    let utime: u64 = fields.nth(11)?.parse().ok()?;
    let stime: u64 = fields.next()?.parse().ok()?;
    Some(utime + stime)
}

/// The value (kB) of `key` (e.g. `"VmRSS"`) in the text of `/proc/<pid>/status`.
pub fn parse_status_kb(status: &str, key: &str) -> Option<u64> {
    status.lines().find_map(|line| {
        let value = line.strip_prefix(key)?.strip_prefix(':')?;
        value.split_whitespace().next()?.parse().ok()
    })
}

/// The text value of `key` in `/proc/<pid>/status` (e.g. `Cpus_allowed_list`).
pub fn status_field(pid: u32, key: &str) -> Option<String> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status.lines().find_map(|line| {
        let value = line.strip_prefix(key)?.strip_prefix(':')?;
        Some(value.trim().to_string())
    })
}

/// Clock ticks per second of `/proc/<pid>/stat` times.
pub fn clock_ticks_per_s() -> f64 {
    #[allow(unsafe_code)]
    // SAFETY: sysconf reads a system constant; it has no memory-safety preconditions.
    let ticks = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    if ticks > 0 { ticks as f64 } else { 100.0 }
}

/// Reads `pid` now (`None` when it is gone or `/proc` is unreadable).
pub fn read(pid: u32, t_s: f64, ticks_per_s: f64) -> Option<Sample> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    Some(Sample {
        t_s,
        cpu_s: parse_stat_ticks(&stat)? as f64 / ticks_per_s,
        rss_kb: parse_status_kb(&status, "VmRSS")?,
        hwm_kb: parse_status_kb(&status, "VmHWM")?,
    })
}

/// At most this many samples are kept; beyond it every other one is dropped (the first and
/// the newest always stay), so a soak of any length keeps a bounded, evenly thinned series.
pub const MAX_SAMPLES: usize = 2048;

/// The samples of one process over a soak.
#[derive(Debug, Clone, Default)]
pub struct Usage {
    samples: Vec<Sample>,
    /// Largest CPU share (% of one core) over one sampling interval.
    peak_interval_pct: f64,
}

/// What [`Usage`] sums up to.
#[derive(Debug, Clone, Serialize)]
pub struct UsageFigures {
    /// Mean CPU share over the soak (% of one core).
    pub cpu_pct: f64,
    /// Largest CPU share over one sampling interval (% of one core).
    pub cpu_peak_interval_pct: f64,
    /// CPU time over the soak (s).
    pub cpu_s: f64,
    /// Resident set after the warm-up (kB): the growth baseline.
    pub rss_baseline_kb: u64,
    /// Resident set at the end (kB).
    pub rss_end_kb: u64,
    /// `rss_end_kb - rss_baseline_kb` (kB, may be negative).
    pub rss_growth_kb: i64,
    /// Least-squares RSS slope after the warm-up (kB per minute).
    pub rss_slope_kb_per_min: f64,
    /// Peak resident set (VmHWM, kB).
    pub peak_rss_kb: u64,
    /// Samples taken.
    pub samples: usize,
}

impl Usage {
    /// Adds a sample (in time order).
    pub fn push(&mut self, s: Sample) {
        if let Some(prev) = self.samples.last() {
            let dt = s.t_s - prev.t_s;
            if dt > 0.0 {
                let pct = 100.0 * (s.cpu_s - prev.cpu_s) / dt;
                self.peak_interval_pct = self.peak_interval_pct.max(pct);
            }
        }
        if self.samples.len() >= MAX_SAMPLES {
            let newest = self.samples.pop();
            let mut i = 0;
            self.samples.retain(|_| {
                i += 1;
                i % 2 == 1
            });
            self.samples.extend(newest);
        }
        self.samples.push(s);
    }

    /// The samples kept.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// `[t s, VmRSS kB]` of at most `n` samples, evenly thinned (the newest always kept).
    pub fn rss_series(&self, n: usize) -> Vec<(f64, u64)> {
        let step = self.samples.len().div_ceil(n.max(1)).max(1);
        let mut out: Vec<(f64, u64)> = self
            .samples
            .iter()
            .step_by(step)
            .map(|s| (s.t_s, s.rss_kb))
            .collect();
        if let Some(last) = self.samples.last()
            && out.last().is_none_or(|o| o.0 < last.t_s)
        {
            out.push((last.t_s, last.rss_kb));
        }
        out
    }

    /// The newest sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }

    /// Figures over the samples; the RSS baseline is the first sample at or after
    /// `warmup_s` (the newest when none is that late).
    pub fn figures(&self, warmup_s: f64) -> Option<UsageFigures> {
        let (first, last) = (self.samples.first()?, self.samples.last()?);
        let wall = last.t_s - first.t_s;
        let cpu_s = last.cpu_s - first.cpu_s;
        let steady: Vec<&Sample> = self.samples.iter().filter(|s| s.t_s >= warmup_s).collect();
        let base = steady.first().copied().unwrap_or(last);
        Some(UsageFigures {
            cpu_pct: if wall > 0.0 {
                100.0 * cpu_s / wall
            } else {
                0.0
            },
            cpu_peak_interval_pct: self.peak_interval_pct,
            cpu_s,
            rss_baseline_kb: base.rss_kb,
            rss_end_kb: last.rss_kb,
            rss_growth_kb: last.rss_kb as i64 - base.rss_kb as i64,
            rss_slope_kb_per_min: slope(&steady) * 60.0,
            peak_rss_kb: self.samples.iter().map(|s| s.hwm_kb).max().unwrap_or(0),
            samples: self.samples.len(),
        })
    }
}

/// Least-squares slope of RSS (kB) against time (s); 0 with fewer than two distinct times.
fn slope(samples: &[&Sample]) -> f64 {
    let n = samples.len() as f64;
    if samples.len() < 2 {
        return 0.0;
    }
    let mt = samples.iter().map(|s| s.t_s).sum::<f64>() / n;
    let mr = samples.iter().map(|s| s.rss_kb as f64).sum::<f64>() / n;
    let (mut num, mut den) = (0.0, 0.0);
    for s in samples {
        num += (s.t_s - mt) * (s.rss_kb as f64 - mr);
        den += (s.t_s - mt).powi(2);
    }
    if den > 0.0 { num / den } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STAT: &str = "1234 (my (odd) name) S 1 1234 1234 0 -1 4194560 500 0 0 0 \
                        150 25 0 0 20 0 3 0 100 12345678 900 18446744073709551615";

    #[test]
    fn stat_ticks_are_utime_plus_stime_past_a_tricky_name() {
        assert_eq!(parse_stat_ticks(STAT), Some(175));
        assert_eq!(parse_stat_ticks("garbage"), None);
        assert_eq!(parse_stat_ticks("1 (x) S 1 2"), None);
    }

    #[test]
    fn status_fields_parse_in_kb() {
        let status = "Name:\tx\nVmHWM:\t  2048 kB\nVmRSS:\t  1024 kB\n";
        assert_eq!(parse_status_kb(status, "VmRSS"), Some(1024));
        assert_eq!(parse_status_kb(status, "VmHWM"), Some(2048));
        assert_eq!(parse_status_kb(status, "VmSwap"), None);
    }

    #[test]
    fn reads_this_process() {
        let s = read(std::process::id(), 0.0, clock_ticks_per_s()).expect("own /proc");
        assert!(s.rss_kb > 0 && s.hwm_kb >= s.rss_kb);
        assert!(status_field(std::process::id(), "Cpus_allowed_list").is_some());
        assert!(read(u32::MAX, 0.0, 100.0).is_none());
    }

    fn sample(t: f64, cpu: f64, rss: u64) -> Sample {
        Sample {
            t_s: t,
            cpu_s: cpu,
            rss_kb: rss,
            hwm_kb: rss + 100,
        }
    }

    #[test]
    fn figures_give_cpu_share_growth_and_slope() {
        let mut u = Usage::default();
        // 10 % of a core for 60 s; RSS grows 1 kB/s after a warm-up jump.
        u.push(sample(0.0, 0.0, 500));
        for i in 1..=60 {
            let t = f64::from(i);
            let cpu = if i == 30 { 0.1 * t + 0.5 } else { 0.1 * t };
            u.push(sample(t, cpu, 1000 + i as u64));
        }
        let f = u.figures(10.0).unwrap();
        assert!((f.cpu_pct - 10.0).abs() < 1e-9, "{f:?}");
        assert!(f.cpu_peak_interval_pct > 50.0, "{f:?}");
        assert_eq!(f.rss_baseline_kb, 1010);
        assert_eq!(f.rss_end_kb, 1060);
        assert_eq!(f.rss_growth_kb, 50);
        assert!((f.rss_slope_kb_per_min - 60.0).abs() < 1e-6, "{f:?}");
        assert_eq!(f.peak_rss_kb, 1160);
    }

    #[test]
    fn samples_stay_bounded_and_keep_both_ends() {
        let mut u = Usage::default();
        for i in 0..(3 * MAX_SAMPLES) {
            u.push(sample(i as f64, 0.0, 1));
        }
        assert!(u.samples().len() <= MAX_SAMPLES);
        let series = u.rss_series(300);
        assert!(
            series.len() <= 301 && series.len() >= 150,
            "{}",
            series.len()
        );
        assert_eq!(series.last().unwrap().0, (3 * MAX_SAMPLES - 1) as f64);
        assert_eq!(u.samples()[0].t_s, 0.0);
        assert_eq!(u.last().unwrap().t_s, (3 * MAX_SAMPLES - 1) as f64);
        assert!(u.figures(0.0).is_some());
        assert!(Usage::default().figures(0.0).is_none());
    }
}
