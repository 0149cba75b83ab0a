//! The planner keeps a bounded state across replans: a global allocator counting the bytes
//! that are live on this thread shows the same amount after plan 100 and after plan 400 of a
//! warm-started planner on a moving field (the daemon's loop without IPC). A per-cycle leak of
//! even a few bytes would show as hundreds of bytes here.
#![allow(unsafe_code)] // a #[global_allocator] must `unsafe impl GlobalAlloc`

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use ipc_types::{Disc, Point2};
use planner::optim::Budget;
use planner::plan::{Planner, PlannerConfig, World};

thread_local! {
    static LIVE: Cell<i64> = const { Cell::new(0) };
}

fn add(bytes: i64) {
    let _ = LIVE.try_with(|c| c.set(c.get() + bytes));
}

/// Counts live bytes per thread (tests run on several threads), then defers to `System`.
struct Counting;

// SAFETY: every method forwards to `System` with the caller's arguments unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            add(layout.size() as i64);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            add(layout.size() as i64);
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            add(new_size as i64 - layout.size() as i64);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        add(-(layout.size() as i64));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn live() -> i64 {
    LIVE.with(Cell::get)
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

#[test]
fn live_bytes_do_not_grow_across_replans() {
    let cfg = PlannerConfig {
        warm_start: true,
        ..PlannerConfig::default()
    };
    let mut sut = Planner::new(cfg, 3).expect("valid configuration");
    let goal = Point2::new(3.0, 1.5);
    let mut start = Point2::new(-4.5, -2.5);
    let mut plan = |k: usize, start: &mut Point2| {
        let discs = field(k);
        let world = World {
            start: *start,
            goal,
            obstacles: &discs,
        };
        let p = sut.plan(&world, Budget::Evaluations(2_000)).expect("plan");
        // Drive a little along the path, as the robot would; back to the start at the goal.
        let next = p.waypoints.get(3).copied().unwrap_or(goal);
        *start = if next.dist(goal) < 0.3 {
            Point2::new(-4.5, -2.5)
        } else {
            next
        };
        drop(p);
    };
    for k in 0..100 {
        plan(k, &mut start);
    }
    let after_100 = live();
    for k in 100..400 {
        plan(k, &mut start);
    }
    let after_400 = live();
    assert!(
        (after_400 - after_100).abs() <= 1024,
        "live bytes {after_100} after 100 plans, {after_400} after 400"
    );
}
