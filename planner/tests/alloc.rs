//! Proof that the hot loops allocate nothing: a counting global allocator around one `step`
//! of each of the six optimizers (N = 100, 6-D), around the driver's own loop, and around
//! `local::refine`.
#![allow(unsafe_code)] // a #[global_allocator] must `unsafe impl GlobalAlloc`

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use planner::optim::testfns::Rastrigin;
use planner::optim::{
    Algorithm, Allowance, Budget, Clock, Hho, HhoParams, Init, Optimizer, Rng, Swarm, build, local,
    minimize_observed,
};
use rand::SeedableRng;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

/// Counts allocations per thread (tests run on several threads), then defers to `System`.
struct Counting;

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards to `System` with the caller's arguments unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

fn optimizers() -> Vec<Box<dyn Optimizer>> {
    let mut all: Vec<_> = Algorithm::ALL.into_iter().map(build).collect();
    all.push(Box::new(
        Hho::new(HhoParams {
            clamp_dives: true,
            ..HhoParams::default()
        })
        .expect("valid parameters"),
    ));
    all
}

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v = std::hint::black_box(vec![0u8; 16]);
    assert_eq!((allocations() - before, v.len()), (1, 16));
}

#[test]
fn one_step_of_each_optimizer_allocates_nothing() {
    let f = Rastrigin::new(6);
    for mut opt in optimizers() {
        let mut rng = Rng::seed_from_u64(1);
        let mut s = Swarm::new(&f, 100);
        (0..100).for_each(|i| s.place_uniform(i, &mut rng));
        opt.init(&mut s, &f, &mut rng);
        for t in 0..40 {
            (s.t, s.tau) = (t, t as f64 / 40.0); // every phase: exploration early, dives late
            let before = allocations();
            opt.step(&mut s, &f, &mut rng);
            let n = allocations() - before;
            assert!(n == 0, "{}: {n} allocations in step {t}", opt.name());
        }
    }
}

#[test]
fn the_driver_loop_allocates_nothing_between_iterations() {
    let f = Rastrigin::new(6);
    for mut opt in optimizers() {
        let mut marks = [0u64; 30];
        let mut k = 0;
        let mut observe = |_: &Swarm| {
            marks[k] = allocations();
            k += 1;
        };
        let mut rng = Rng::seed_from_u64(2);
        let b = Allowance::new(Budget::Iterations(30), Clock::start());
        minimize_observed(&mut *opt, &f, Init::Uniform, 100, b, &mut rng, &mut observe);
        let extra: u64 = marks.windows(2).map(|w| w[1] - w[0]).sum();
        assert_eq!(
            extra,
            0,
            "{}: clock, stop check, step and curve allocated",
            opt.name()
        );
    }
}

#[test]
fn local_refine_allocates_nothing_after_scratch_creation() {
    let f = Rastrigin::new(6);
    let mut scratch = local::LocalScratch::new(6);
    let mut x = [1.3, -0.4, 2.2, 0.1, -3.0, 0.7];
    let mut fx = planner::optim::Objective::cost(&f, &x);
    let before = allocations();
    let used = local::refine(&f, &mut x, &mut fx, 2_000, &mut scratch);
    assert_eq!(allocations() - before, 0);
    assert!(used > 0);
}
