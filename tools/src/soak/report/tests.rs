use super::*;
use crate::soak::figures::histogram_us;

fn usage(growth: i64) -> UsageFigures {
    UsageFigures {
        cpu_pct: 25.0,
        cpu_peak_interval_pct: 40.0,
        cpu_s: 15.0,
        rss_baseline_kb: 4000,
        rss_end_kb: (4000 + growth) as u64,
        rss_growth_kb: growth,
        rss_slope_kb_per_min: 0.0,
        peak_rss_kb: 4500,
        samples: 30,
    }
}

fn report(latency_ms: &[u64], overruns: u64, growth: i64, shm_growth: i64) -> Report {
    let mut h = histogram_us();
    for &ms in latency_ms {
        h.record(ms * 1000).unwrap();
    }
    let empty = Dist::of(&histogram_us(), "us", 1.0);
    let census = Census::default();
    Report {
        run: RunInfo {
            scenario: "paper-dynamic.toml".into(),
            namespace: "ns".into(),
            prefix: "pfx".into(),
            duration_s: 60.0,
            elapsed_s: 60.0,
            ended: "duration elapsed".into(),
            budget_ms: 50.0,
            period_ms: 200.0,
            obstacles: 4,
            max_step: None,
            seed: 0,
            lean: false,
            closing_s: 0.0,
            pin_planner: Some(1),
            pin_others: None,
            cpus: 2,
            loadavg_1m: (1.0, 1.0),
        },
        latency_ms: Dist::of(&h, "ms", 1e-3),
        early_latency_ms: Dist::of(&h, "ms", 1e-3),
        planning_ms: Dist::of(&h, "ms", 1e-3),
        overrun_ms: Dist::of(&histogram_us(), "ms", 1e-3),
        hop_us: Hops {
            obstacles: empty.clone(),
            path: empty.clone(),
            robot_state: empty,
        },
        counts: Counts {
            snapshots: 300,
            startup_snapshots: 1,
            planned: 297,
            planned_pct: 99.0,
            skipped: 0,
            superseded: 3,
            pending_at_end: 1,
            paths: 310,
            extra_replans: 13,
            goal_replans: 2,
            idle_at_goal: 1,
            stale_paths: 0,
            stale_max_behind: 0,
            overruns,
            paths_not_ok: 0,
            held_paths: 0,
            paths_not_ok_pct: 0.0,
            paths_by_status: by_status_names(&[300, 0, 0, 0, 6, 4]),
            early_paths: 5,
            early_by_status: by_status_names(&[3, 0, 0, 0, 0, 2]),
            rejected: 0,
            stop_events: 0,
            stops_stale: 0,
            stops_unsafe: 0,
            stops_no_path: 0,
            collisions: 0,
            contacts: vec![],
            min_clearance_m: 0.4,
            states: 3000,
            trips: TripStats::default(),
        },
        daemons: vec![DaemonReport {
            log: vec![],
            name: "planner-daemon".into(),
            pid: 1,
            cpus_allowed: "1".into(),
            usage: Some(usage(growth)),
            rss_series: vec![(0.0, 4000)],
            exit: "exit 0".into(),
            crashed: false,
        }],
        observer: Some(usage(0)),
        expected_planner_cpu_pct: 25.0,
        shm: ShmReport {
            roots: vec!["/dev/shm".into()],
            rule: "name starts with the prefix".into(),
            at_ready: census.clone(),
            start: census.clone(),
            end: census,
            growth_files: shm_growth,
            growth_bytes: 0,
            new_files: vec![],
            left_after_exit: 1,
            removed_after_exit: 1,
        },
        latency_series: LatencySeries {
            bin_s: 1.0,
            max_ms: vec![(0.5, 51.0)],
            mean_ms: vec![(0.5, 50.5)],
        },
        failures: vec![],
        recording: None,
    }
}

#[test]
fn dist_reports_percentiles_in_its_unit() {
    let mut h = histogram_us();
    for us in 1..=1000 {
        h.record(us * 100).unwrap();
    }
    let d = Dist::of(&h, "ms", 1e-3);
    assert_eq!(d.count, 1000);
    assert!((d.p50 - 50.0).abs() < 0.1, "{d:?}");
    assert!((d.p99 - 99.0).abs() < 0.1, "{d:?}");
    assert!((d.max - 100.0).abs() < 0.1, "{d:?}");
    assert_eq!(d.percentiles.len(), PERCENTILES.len());
    assert!(d.percentiles.windows(2).all(|w| w[0].1 <= w[1].1));
    assert!(Dist::of(&histogram_us(), "ms", 1e-3).p99.is_nan());
}

#[test]
fn thresholds_name_the_broken_figure() {
    let th = Thresholds {
        max_p99_ms: Some(52.0),
        max_overruns: Some(2),
        max_rss_growth_kb: Some(1024),
        min_planned_pct: Some(90.0),
        max_shm_growth: Some(0),
        ..Thresholds::default()
    };
    assert!(th.check(&report(&[50, 51], 2, 10, 0)).is_empty());
    let broken = th.check(&report(&[50, 60], 3, 2048, 1));
    assert_eq!(broken.len(), 4, "{broken:?}");
    assert!(broken[0].starts_with("latency_ms.p99"));
    assert!(broken[1].starts_with("counts.overruns"));
    assert!(broken[2].starts_with("planner-daemon: rss_growth_kb"));
    assert!(broken[3].starts_with("shm.growth_files"));
    // No latency at all cannot pass a latency limit.
    assert_eq!(th.check(&report(&[], 0, 0, 0)).len(), 1);
    assert!(
        Thresholds::default()
            .check(&report(&[], 9, 9999, 9))
            .is_empty()
    );
}

#[test]
fn contact_and_safety_thresholds_name_the_broken_figure() {
    let th = Thresholds {
        max_contacts: Some(0),
        max_not_ok_pct: Some(2.0),
        max_early_p99_ms: Some(10.0),
        ..Thresholds::default()
    };
    let mut r = report(&[50, 51], 0, 0, 0);
    assert_eq!(th.check(&r).len(), 1, "early p99 is 51 ms here");
    r.early_latency_ms = Dist::of(&histogram_us(), "ms", 1e-3);
    assert!(th.check(&r).is_empty(), "no early path: nothing to judge");
    r.counts.collisions = 1;
    r.counts.paths_not_ok_pct = 2.5;
    let broken = th.check(&r);
    assert_eq!(broken.len(), 2, "{broken:?}");
    assert!(broken[0].starts_with("counts.collisions"));
    assert!(broken[1].starts_with("counts.paths_not_ok_pct"));
}

#[test]
fn contacts_are_listed_in_the_table() {
    let mut r = report(&[50, 51], 0, 0, 0);
    let c = robot_sim::Contact {
        t_s: 12.5,
        at: ipc_types::Point2::new(1.0, 2.0),
        robot_speed: 0.0,
        obstacle: 3,
        obstacle_speed: 0.4,
        depth: 0.02,
        path_status: Some(ipc_types::PATH_OK),
        doing: robot_sim::Doing::Waiting,
    };
    r.counts.contacts.push(ContactReport::from(&c));
    let t = table(&r);
    assert!(
        t.contains("contact: t=12.50s v=0.00 obstacle 3 at 0.40 m/s depth 0.020 m waiting path OK"),
        "{t}"
    );
    assert!(r.counts.contacts[0].stopped);
}

#[test]
fn table_and_json_carry_every_figure() {
    let mut r = report(&[50, 51], 0, 0, 0);
    let t = table(&r);
    for needle in [
        "latency snapshot->path (ms)",
        "IPC hop path (us)",
        "planner-daemon",
        "soak (observer)",
        "snapshot->early path (ms)",
        "final paths 310 (OK 300, STANDOFF 6, EVADE 4)",
        "early paths 5 (OK 3, EVADE 2)",
        "result: ok",
    ] {
        assert!(t.contains(needle), "{needle} missing in\n{t}");
    }
    r.failures
        .push("counts.overruns = 3 > --max-overruns 2".into());
    assert!(table(&r).contains("FAILED: counts.overruns"));
    let v: serde_json::Value = serde_json::to_value(&r).unwrap();
    for key in [
        "run",
        "latency_ms",
        "planning_ms",
        "overrun_ms",
        "hop_us",
        "counts",
        "daemons",
        "shm",
        "latency_series",
        "failures",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert_eq!(v["latency_ms"]["percentiles"].as_array().unwrap().len(), 12);
    assert_eq!(
        (v["run"]["lean"].as_bool(), v["run"]["closing_s"].as_f64()),
        (Some(false), Some(0.0))
    );
    assert!(
        !table(&r).contains("profile"),
        "the default profile is not named"
    );
    (r.run.lean, r.run.closing_s) = (true, 0.3);
    assert!(
        table(&r).contains("obstacles, lean profile, closing horizon 0.3 s"),
        "{}",
        table(&r)
    );
}
