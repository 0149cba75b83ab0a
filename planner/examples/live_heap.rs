//! Live heap against resident set over many warm-started replans on the daemon's 50 ms time
//! budget, in one process: a counting global allocator reports the bytes in use, `/proc`
//! the RSS, every 1/20 of the run.
//!
//! `cargo run --release -p planner-daemon --example live_heap -- [PLANS, default 2000]`
#![allow(unsafe_code)] // a #[global_allocator] must `unsafe impl GlobalAlloc`

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicI64, Ordering};
use std::time::Duration;

use ipc_types::{Disc, Point2};
use planner::optim::Budget;
use planner::plan::{Planner, PlannerConfig, World};

static LIVE: AtomicI64 = AtomicI64::new(0);

/// Counts the bytes in use, then defers to `System`.
struct Counting;

// SAFETY: every method forwards to `System` with the caller's arguments unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE.fetch_add(l.size() as i64, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as i64, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        LIVE.fetch_add(n as i64 - l.size() as i64, Ordering::Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// `paper-dynamic`'s field, each obstacle moved along its own small circle at step `k`.
fn field(k: usize) -> [Disc; 4] {
    let homes = [
        (-2.0, -4.0, 1.0),
        (-2.0, 2.0, 1.5),
        (1.0, 0.0, 1.2),
        (-6.0, 0.0, 0.8),
    ];
    core::array::from_fn(|i| {
        let (x, y, r) = homes[i];
        let a = 0.05 * k as f64 + i as f64;
        Disc::new(x + 0.8 * a.cos(), y + 0.8 * a.sin(), r)
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plans: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 2000,
    };
    let cfg = PlannerConfig {
        warm_start: true,
        ..PlannerConfig::default()
    };
    let mut sut = Planner::new(cfg, 3)?;
    let (home, goal) = (Point2::new(-4.5, -2.5), Point2::new(3.0, 1.5));
    let mut start = home;
    let every = (plans / 20).max(1);
    for k in 0..plans {
        let discs = field(k);
        let world = World {
            start,
            goal,
            obstacles: &discs,
        };
        let p = sut.plan(&world, Budget::Time(Duration::from_millis(50)))?;
        // Drive a little along the path, as the robot would; back home at the goal.
        let next = p.waypoints.get(3).copied().unwrap_or(goal);
        start = if next.dist(goal) < 0.3 { home } else { next };
        if k % every == 0 {
            println!(
                "plan {k:6}  live heap {:8} B  rss {:6} kB",
                LIVE.load(Ordering::Relaxed),
                rss_kb().unwrap_or(0)
            );
        }
    }
    println!(
        "end          live heap {:8} B  rss {:6} kB",
        LIVE.load(Ordering::Relaxed),
        rss_kb().unwrap_or(0)
    );
    Ok(())
}
