//! The fast cost kernel: polyline length and obstacle violation of one decision vector,
//! without allocation.
//!
//! The M samples are laid out in blocks of [`SLOTS`] consecutive samples; inside a block,
//! [`LANES`] runs of [`ROWS`] consecutive samples are processed side by side: slot
//! `r * LANES + q` (row r of lane q) of block b is sample `b SLOTS + q ROWS + r`, so one SIMD
//! lane follows one run. Every segment inside a run is the difference of two consecutive
//! rows in the same lane (no shuffles, every load matches an earlier aligned store); only
//! the first row's predecessors come from the neighbouring run. One block is one short piece
//! of the curve, so an obstacle touches as few blocks as possible. The last block is padded
//! by repeating the last sample (segments of length 0). A block's slots are
//! `base + sum_j w_j z_j` with the weights of the fixed end knots folded into the base.
//!
//! Violation: per block and lane, a disc is skipped when the closest point of the lane's
//! bounding box is not strictly inside it (rounding is monotone, so then no sample is);
//! otherwise the squared distances are compared, and a square root is taken only for the
//! blocks with a sample inside. Padding slots are not counted (`owned` weights).

use ipc_types::{Disc, Point2};

/// Portions of the path processed side by side (one per `f64` lane of an SSE2 register).
const LANES: usize = 2;
/// Rows per block.
const ROWS: usize = 5;
/// Slots per block.
const SLOTS: usize = ROWS * LANES;

/// One block's worth of one coordinate or weight, slot `r * LANES + q` = row r of portion q.
type Slots = [f64; SLOTS];

/// [`Slots`] on a cache line, so the vector loads are aligned.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Aligned(Slots);

/// An inflated obstacle prepared for the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Inflated {
    x: f64,
    y: f64,
    r2: f64,
    inv_r: f64,
    r: f64,
}

impl Inflated {
    /// `disc` with its radius grown by `clearance`.
    pub(crate) fn new(disc: &Disc, clearance: f64) -> Self {
        let r = disc.r + clearance;
        Self {
            x: disc.x,
            y: disc.y,
            r2: r * r,
            inv_r: 1.0 / r,
            r,
        }
    }
}

/// Fewer obstacles than this are scanned without the grid (the scan is cheaper).
const CULL_MIN: usize = 8;
/// Most 64-obstacle words a grid query holds (more obstacles: no grid).
const MAX_WORDS: usize = 4;
/// Most cells per side of the grid.
const MAX_CELLS: usize = 16;

/// The obstacles of one problem and, with [`CULL_MIN`] or more, a uniform grid over their
/// bounding box, built once per world: per cell, a bit mask of the obstacles whose bounding
/// box overlaps it. A block of samples visits only the obstacles of the cells its bounding
/// box overlaps, in index order, so the sum is the one of the full scan bit for bit (the
/// skipped obstacles are the ones the full scan finds not near: their bounding box misses
/// the block's, so no lane is near them).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Field {
    discs: Vec<Inflated>,
    grid: Option<Grid>,
}

#[derive(Debug, Clone, PartialEq)]
struct Grid {
    origin: [f64; 2],
    inv_cell: f64,
    cells: usize,
    words: usize,
    /// `cells * cells * words`, row-major by (cy, cx), then word.
    masks: Vec<u64>,
}

impl Grid {
    fn new(discs: &[Inflated]) -> Option<Self> {
        let words = discs.len().div_ceil(64);
        if discs.len() < CULL_MIN || words > MAX_WORDS {
            return None;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for d in discs {
            lo = [lo[0].min(d.x - d.r), lo[1].min(d.y - d.r)];
            hi = [hi[0].max(d.x + d.r), hi[1].max(d.y + d.r)];
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if !(span.is_finite() && span > 0.0) {
            return None;
        }
        let cells = ((discs.len() as f64).sqrt().ceil() as usize * 2).clamp(2, MAX_CELLS);
        let mut grid = Self {
            origin: lo,
            inv_cell: cells as f64 / span,
            cells,
            words,
            masks: vec![0; cells * cells * words],
        };
        for (i, d) in discs.iter().enumerate() {
            let (cx0, cx1) = grid.range(0, d.x - d.r, d.x + d.r);
            let (cy0, cy1) = grid.range(1, d.y - d.r, d.y + d.r);
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    grid.masks[(cy * cells + cx) * words + i / 64] |= 1 << (i % 64);
                }
            }
        }
        Some(grid)
    }

    /// The cell of coordinate `v` on `axis`, clamped to the grid (monotone in `v`).
    #[inline(always)]
    fn cell(&self, axis: usize, v: f64) -> usize {
        let c = (v - self.origin[axis]) * self.inv_cell;
        // `as` saturates (negative and NaN to 0).
        (c as usize).min(self.cells - 1)
    }

    #[inline(always)]
    fn range(&self, axis: usize, lo: f64, hi: f64) -> (usize, usize) {
        (self.cell(axis, lo), self.cell(axis, hi))
    }

    /// The OR of the masks of the cells `[x0, x1] x [y0, y1]` overlaps, into `out`.
    #[inline(always)]
    fn query(&self, x: (f64, f64), y: (f64, f64), out: &mut [u64; MAX_WORDS]) {
        let (cx0, cx1) = self.range(0, x.0, x.1);
        let (cy0, cy1) = self.range(1, y.0, y.1);
        let w = self.words;
        for cy in cy0..=cy1 {
            let row = &self.masks[(cy * self.cells + cx0) * w..(cy * self.cells + cx1 + 1) * w];
            for cell in row.chunks_exact(w) {
                for (o, &m) in out.iter_mut().zip(cell) {
                    *o |= m;
                }
            }
        }
    }
}

impl Field {
    /// `obstacles` grown by `clearance`, with their grid.
    pub(crate) fn new(obstacles: &[Disc], clearance: f64) -> Self {
        let discs: Vec<Inflated> = obstacles
            .iter()
            .map(|d| Inflated::new(d, clearance))
            .collect();
        let grid = Grid::new(&discs);
        Self { discs, grid }
    }

    /// Number of obstacles.
    pub(crate) fn len(&self) -> usize {
        self.discs.len()
    }
}

/// The sampling basis laid out in blocks: per block `[base_x, base_y, w_1, .., w_n]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Blocks {
    handles: usize,
    samples: usize,
    arrays: Vec<Aligned>,
    /// Per block, 1 for the slot that counts its sample, 0 for a repeat.
    owned: Vec<Aligned>,
}

impl Blocks {
    /// Blocks from the dense basis `w` (row-major `samples x (handles + 2)`, see
    /// [`super::spline::basis`]) and the fixed end knots.
    pub(crate) fn new(w: &[f64], handles: usize, start: Point2, goal: Point2) -> Self {
        let knots = handles + 2;
        let samples = w.len() / knots;
        let blocks = samples.div_ceil(SLOTS);
        let mut arrays = vec![Aligned([0.0; SLOTS]); blocks * knots];
        let mut owned = vec![Aligned([0.0; SLOTS]); blocks];
        for (b, blk) in arrays.chunks_exact_mut(knots).enumerate() {
            for slot in 0..SLOTS {
                let i = sample_of(b, slot);
                if i < samples {
                    owned[b].0[slot] = 1.0;
                }
                // Slots past the end repeat the last sample.
                let s = i.min(samples - 1);
                let row = &w[s * knots..(s + 1) * knots];
                blk[0].0[slot] = row[0] * start.x + row[knots - 1] * goal.x;
                blk[1].0[slot] = row[0] * start.y + row[knots - 1] * goal.y;
                for j in 0..handles {
                    blk[2 + j].0[slot] = row[1 + j];
                }
            }
        }
        Self {
            handles,
            samples,
            arrays,
            owned,
        }
    }

    /// `(L, V)` of the decision vector `z = [x_1..x_n, y_1..y_n]` (`z.len() == 2n`, finite):
    /// polyline length and mean violation over the obstacles (0 with none).
    pub(crate) fn length_violation(&self, z: &[f64], obstacles: &Field) -> (f64, f64) {
        // Small handle counts get their own copy of the kernel (the sum over the handles
        // unrolled); the results are bit-identical to the general one.
        match self.handles {
            1 => self.kernel::<1>(z, obstacles),
            2 => self.kernel::<2>(z, obstacles),
            3 => self.kernel::<3>(z, obstacles),
            4 => self.kernel::<4>(z, obstacles),
            5 => self.kernel::<5>(z, obstacles),
            _ => self.kernel::<0>(z, obstacles),
        }
    }

    /// The kernel for `N` handles (`N = 0`: any number).
    #[inline(always)]
    fn kernel<const N: usize>(&self, z: &[f64], field: &Field) -> (f64, f64) {
        let obstacles = &field.discs[..];
        let (zx, zy) = z.split_at(self.handles.min(z.len()));
        let stride = self.handles + 2;
        let mut len_acc = [0.0; LANES];
        let mut viol = 0.0;
        // The sample before the block (the previous block's last one).
        let mut carry: Option<(f64, f64)> = None;
        for (blk, owned) in self.arrays.chunks_exact(stride).zip(&self.owned) {
            let xs = weighted_sum::<N>(&blk[0], &blk[2..], zx);
            let ys = weighted_sum::<N>(&blk[1], &blk[2..], zy);
            // The first sample has no predecessor: its segment has length 0.
            let (cx, cy) = carry.unwrap_or((xs[0], ys[0]));
            let (px, py) = (run_predecessors(&xs, cx), run_predecessors(&ys, cy));
            let seg = row_lengths(&xs, &ys, px, py);
            for q in 0..LANES {
                len_acc[q] += seg[q];
            }
            carry = Some((xs[SLOTS - 1], ys[SLOTS - 1]));
            if !obstacles.is_empty() {
                viol += block_violation(&xs, &ys, owned, obstacles, field.grid.as_ref());
            }
        }
        let length = len_acc.iter().sum();
        let violation = if obstacles.is_empty() {
            0.0
        } else {
            viol / (self.samples as f64 * obstacles.len() as f64)
        };
        (length, violation)
    }
}

/// `base + sum_j ws[j] c[j]`, slot-wise, over `N` terms when `N > 0`, else over all.
/// Not inlined: inlined, the vectoriser recomputes the previous rows from shifted weights
/// instead of reusing these sums.
#[inline(never)]
fn weighted_sum<const N: usize>(base: &Aligned, ws: &[Aligned], c: &[f64]) -> Slots {
    let mut acc = base.0;
    let add = |acc: &mut Slots, w: &Aligned, cj: f64| {
        for (a, &w) in acc.iter_mut().zip(&w.0) {
            *a += w * cj;
        }
    };
    match (ws.first_chunk::<N>(), c.first_chunk::<N>()) {
        (Some(ws), Some(c)) if N > 0 => {
            for j in 0..N {
                add(&mut acc, &ws[j], c[j]);
            }
        }
        _ => {
            for (w, &cj) in ws.iter().zip(c) {
                add(&mut acc, w, cj);
            }
        }
    }
    acc
}

fn first_row(v: &Slots) -> [f64; LANES] {
    core::array::from_fn(|q| v[q])
}

/// Slot `slot` of block `b` holds this sample (before clamping to the last one).
fn sample_of(b: usize, slot: usize) -> usize {
    let (r, q) = (slot / LANES, slot % LANES);
    b * SLOTS + q * ROWS + r
}

/// Per lane, the sample before the run: the last row of the lane before, `carry` (the
/// sample before the block) for lane 0.
#[inline(always)]
fn run_predecessors(v: &Slots, carry: f64) -> [f64; LANES] {
    core::array::from_fn(|q| {
        if q == 0 {
            carry
        } else {
            v[SLOTS - LANES + q - 1]
        }
    })
}

/// Per lane, the summed lengths of the segments ending at the block's rows, the first one
/// starting at the previous row `(px, py)`.
#[inline(always)]
fn row_lengths(xs: &Slots, ys: &Slots, px: [f64; LANES], py: [f64; LANES]) -> [f64; LANES] {
    let mut acc = [0.0; LANES];
    for r in 0..ROWS {
        for q in 0..LANES {
            let s = r * LANES + q;
            let (ax, ay) = if r == 0 {
                (px[q], py[q])
            } else {
                (xs[s - LANES], ys[s - LANES])
            };
            let (dx, dy) = (xs[s] - ax, ys[s] - ay);
            acc[q] += (dx * dx + dy * dy).sqrt();
        }
    }
    acc
}

/// Sum over `obstacles` and the owned slots of `max(1 - d / R, 0)`; with a grid, only the
/// obstacles of the cells the block's bounding box overlaps are visited (same order).
fn block_violation(
    xs: &Slots,
    ys: &Slots,
    owned: &Aligned,
    obstacles: &[Inflated],
    grid: Option<&Grid>,
) -> f64 {
    let (x0, x1) = lane_bounds(xs);
    let (y0, y1) = lane_bounds(ys);
    let near = |o: &Inflated| {
        let mut near = false;
        for q in 0..LANES {
            let ex = o.x - clamp(o.x, x0[q], x1[q]);
            let ey = o.y - clamp(o.y, y0[q], y1[q]);
            near |= ex * ex + ey * ey < o.r2;
        }
        near
    };
    let mut sum = 0.0;
    let bx = (min_of(&x0), max_of(&x1));
    let by = (min_of(&y0), max_of(&y1));
    let finite = [bx.0, bx.1, by.0, by.1].iter().all(|v| !v.is_nan());
    match grid {
        Some(g) if finite => {
            let mut mask = [0u64; MAX_WORDS];
            g.query(bx, by, &mut mask);
            for (w, &bits) in mask[..g.words].iter().enumerate() {
                let mut b = bits;
                while b != 0 {
                    let o = &obstacles[w * 64 + b.trailing_zeros() as usize];
                    b &= b - 1;
                    if near(o) {
                        sum += disc_violation(xs, ys, owned, o);
                    }
                }
            }
        }
        _ => {
            for o in obstacles {
                if near(o) {
                    sum += disc_violation(xs, ys, owned, o);
                }
            }
        }
    }
    sum
}

/// Smallest lane entry (NaN if any is NaN).
#[inline(always)]
fn min_of(v: &[f64; LANES]) -> f64 {
    v.iter()
        .fold(v[0], |a, &b| if b < a || b.is_nan() { b } else { a })
}

/// Largest lane entry (NaN if any is NaN).
#[inline(always)]
fn max_of(v: &[f64; LANES]) -> f64 {
    v.iter()
        .fold(v[0], |a, &b| if b > a || b.is_nan() { b } else { a })
}

/// `sum_s owned_s max(1 - d_s / R, 0)` over the block's slots for one disc: the squared
/// distances first, then (only if one is inside) the branch-free sum.
#[inline(never)]
fn disc_violation(xs: &Slots, ys: &Slots, owned: &Aligned, o: &Inflated) -> f64 {
    let d2 = squared_distances(xs, ys, o.x, o.y);
    if !any_below(&d2, o.r2) {
        return 0.0;
    }
    let inv_r = o.inv_r;
    let mut acc = [0.0; LANES];
    for (row, own) in d2.chunks_exact(LANES).zip(owned.0.chunks_exact(LANES)) {
        for ((a, &d2), &w) in acc.iter_mut().zip(row).zip(own) {
            let v = 1.0 - d2.sqrt() * inv_r;
            *a += (if v > 0.0 { v } else { 0.0 }) * w;
        }
    }
    acc.iter().sum()
}

/// Squared distances of the slots to `(cx, cy)`.
#[inline(always)]
fn squared_distances(xs: &Slots, ys: &Slots, cx: f64, cy: f64) -> Slots {
    core::array::from_fn(|s| {
        let (dx, dy) = (xs[s] - cx, ys[s] - cy);
        dx * dx + dy * dy
    })
}

/// True when an entry is below `bound` (branch-free: compares, then one test).
#[inline(always)]
fn any_below(v: &Slots, bound: f64) -> bool {
    v.iter().fold(0u8, |any, &e| any | u8::from(e < bound)) != 0
}

/// Per lane, the smallest and largest entry over the rows (NaN entries are ignored).
#[inline(never)]
fn lane_bounds(v: &Slots) -> ([f64; LANES], [f64; LANES]) {
    let (mut lo, mut hi) = (first_row(v), first_row(v));
    for r in 1..ROWS {
        for q in 0..LANES {
            let e = v[r * LANES + q];
            lo[q] = if e < lo[q] { e } else { lo[q] };
            hi[q] = if e > hi[q] { e } else { hi[q] };
        }
    }
    (lo, hi)
}

/// `v` clamped to `[lo, hi]` (as packed max then min); never panics.
fn clamp(v: f64, lo: f64, hi: f64) -> f64 {
    let v = if v > lo { v } else { lo };
    if v < hi { v } else { hi }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::spline;

    #[test]
    fn lane_bounds_find_extremes_in_each_lane() {
        for s in 0..SLOTS {
            let mut v = [1.0; SLOTS];
            v[s] = -2.0;
            let (lo, hi) = lane_bounds(&v);
            let q = s % LANES;
            assert_eq!((lo[q], hi[q]), (-2.0, 1.0));
            assert_eq!((lo[1 - q], hi[1 - q]), (1.0, 1.0));
        }
    }

    #[test]
    fn blocks_cover_every_segment_and_sample_once() {
        // A straight line from (0,0) to (3,4) with equally spaced handles has length 5 for
        // every sample count, and every sample is owned by exactly one slot.
        for samples in [2, 3, 4, 15, 16, 17, 30, 31, 33, 100, 257] {
            let w = spline::basis(5, samples);
            let sut = Blocks::new(&w, 3, Point2::new(0.0, 0.0), Point2::new(3.0, 4.0));
            let z = [0.75, 1.5, 2.25, 1.0, 2.0, 3.0];
            let (l, v) = sut.length_violation(&z, &Field::new(&[], 0.0));
            assert!((l - 5.0).abs() < 1e-12, "samples {samples}: {l}");
            assert_eq!(v, 0.0);
            let owned: f64 = sut.owned.iter().flat_map(|m| m.0).sum();
            assert_eq!(owned, samples as f64);
        }
    }

    #[test]
    fn a_disc_around_everything_sees_every_sample_once() {
        // Path from (0,0) to (1,0); disc radius 100 at the origin: each sample contributes
        // 1 - x/100, the mean is 1 - mean(x)/100 = 1 - 0.5/100.
        for samples in [2, 3, 50, 99, 100] {
            let w = spline::basis(3, samples);
            let sut = Blocks::new(&w, 1, Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
            let field = Field::new(&[Disc::new(0.0, 0.0, 99.0)], 1.0);
            let (_, v) = sut.length_violation(&[0.5, 0.0], &field);
            assert!((v - (1.0 - 0.005)).abs() < 1e-14, "{samples}: {v}");
        }
    }

    #[test]
    fn the_grid_gives_the_full_scan_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for count in [8, 9, 20, 64, 65, 200, 256] {
            let discs: Vec<Disc> = (0..count)
                .map(|_| {
                    Disc::new(
                        rng.random_range(-10.0..10.0),
                        rng.random_range(-10.0..10.0),
                        rng.random_range(0.2..1.5),
                    )
                })
                .collect();
            let with = Field::new(&discs, 0.1);
            assert!(with.grid.is_some(), "{count}");
            let without = Field {
                grid: None,
                ..with.clone()
            };
            for handles in [3, 5, 8] {
                let w = spline::basis(handles + 2, 100);
                let sut = Blocks::new(&w, handles, Point2::new(-9.0, -9.0), Point2::new(9.0, 8.0));
                for _ in 0..50 {
                    let z: Vec<f64> = (0..2 * handles)
                        .map(|_| rng.random_range(-10.0..10.0))
                        .collect();
                    let (a, b) = (
                        sut.length_violation(&z, &with),
                        sut.length_violation(&z, &without),
                    );
                    assert_eq!(a.1.to_bits(), b.1.to_bits(), "{count} discs, n = {handles}");
                    assert_eq!(a.0.to_bits(), b.0.to_bits());
                }
            }
        }
        // Above 256 obstacles: no grid (the full scan).
        let many: Vec<Disc> = (0..300)
            .map(|i| Disc::new(i as f64 * 0.01, 0.0, 0.1))
            .collect();
        assert!(Field::new(&many, 0.0).grid.is_none());
    }
}
