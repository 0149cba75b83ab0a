//! Unit tests of the comparison.

use super::*;

fn path(seq: u64, stamp: u64, phase: u32, length_m: f64) -> PlannedPath {
    let mut p = PlannedPath::default();
    (p.obstacles_seq, p.obstacles_stamp_ns, p.phase, p.length_m) = (seq, stamp, phase, length_m);
    p.header.stamp_ns = stamp + 40_000_000;
    p
}

#[test]
fn the_last_final_path_of_a_replayed_snapshot_counts() {
    let mut c = Comparison::default();
    keep(
        &mut c.recorded,
        (3, 100),
        PathFacts::of(&path(3, 100, 0, 5.0)),
    );
    c.published(
        Header {
            seq: 3,
            stamp_ns: 100,
        },
        9_000,
    );
    c.observe(&path(3, 9_000, 0, 5.5)); // final
    c.observe(&path(3, 9_000, PATH_PHASE_EARLY, 9.0)); // a late early one does not replace it
    c.observe(&path(4, 7_777, 0, 1.0)); // planned on a snapshot the replay did not publish
    let cycles = c.cycles();
    assert_eq!(cycles.len(), 1);
    assert_eq!(cycles[0].replayed.map(|p| p.length_m), Some(5.5));
    assert_eq!(cycles[0].replayed.map(|p| p.latency_ms), Some(40.0));
    let s = c.summary();
    assert_eq!((s.both, s.same_status, s.recorded_only), (1, 1, 0));
    assert!((s.length_delta_m[0] - 0.5).abs() < 1e-12);
    assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.0);
    assert!(quantile(&[], 0.5).is_nan());
}
