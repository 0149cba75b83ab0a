//! Exact shortest path: the paper-static scene, and seeded random fields of 16 and 64
//! discs (r in [0.3, 1.3] m, 20 x 20 m, start (0, 0), goal (20, 20)), non-overlapping and
//! overlapping; plus the homotopy alternatives (k = 4) on the paper scene and one
//! 64-disc field.
#![allow(missing_docs)] // criterion_group! defines an undocumented pub fn

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ipc_types::{Disc, Point2};
use planner::exact::ExactSolver;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const START: Point2 = Point2::new(0.0, 0.0);
const GOAL: Point2 = Point2::new(20.0, 20.0);

/// `n` discs with start and goal outside; pairwise disjoint when `overlap` is false.
fn field(n: usize, overlap: bool, seed: u64) -> Vec<Disc> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut discs: Vec<Disc> = Vec::with_capacity(n);
    while discs.len() < n {
        let d = Disc::new(
            rng.random_range(0.0..20.0),
            rng.random_range(0.0..20.0),
            rng.random_range(0.3..1.3),
        );
        let ends_clear = d.centre().dist(START) > d.r && d.centre().dist(GOAL) > d.r;
        let disjoint = overlap
            || discs
                .iter()
                .all(|e| e.centre().dist(d.centre()) > e.r + d.r);
        if ends_clear && disjoint {
            discs.push(d);
        }
    }
    discs
}

fn bench_exact(c: &mut Criterion) {
    let mut solver = ExactSolver::new();
    let paper = [
        Disc::new(2.5, 0.0, 1.0),
        Disc::new(4.0, 4.4, 1.5),
        Disc::new(7.0, 2.0, 1.2),
        Disc::new(1.0, 3.0, 0.8),
    ];
    let (s, g) = (Point2::new(0.0, 2.0), Point2::new(6.0, 6.0));
    c.bench_function("exact/paper-static", |b| {
        b.iter(|| solver.solve(black_box(s), black_box(g), black_box(&paper)))
    });
    c.bench_function("exact/paper-static-alternatives-k4", |b| {
        b.iter(|| solver.alternatives(black_box(s), black_box(g), black_box(&paper), 4))
    });
    for n in [16, 64] {
        for overlap in [false, true] {
            // several seeded fields per case, one solve of each per iteration
            let fields: Vec<Vec<Disc>> = (0..8)
                .map(|k| field(n, overlap, 1000 * n as u64 + k))
                .collect();
            let name = format!(
                "exact/{n}-{}-x8",
                if overlap { "overlapping" } else { "disjoint" }
            );
            c.bench_function(&name, |b| {
                b.iter(|| {
                    for f in &fields {
                        black_box(solver.solve(START, GOAL, black_box(f)).ok());
                    }
                })
            });
            if n == 64 && !overlap {
                c.bench_function("exact/64-disjoint-alternatives-k4", |b| {
                    b.iter(|| solver.alternatives(START, GOAL, black_box(&fields[0]), 4))
                });
            }
        }
    }
}

criterion_group!(benches, bench_exact);
criterion_main!(benches);
