//! The fast cost kernel: polyline length and obstacle violation of one decision vector,
//! without allocation.
//!
//! The samples are produced in blocks of [`LANES`] slots. Slot 0 of a block repeats the last
//! sample of the previous block (slot 0 of block 0 repeats sample 0), slots `1..LANES` hold the
//! next `LANES - 1` samples; slots past the last sample repeat it. So every consecutive
//! sample pair is exactly one in-block difference (padding adds zero-length differences), the
//! per-block arrays have a fixed size the compiler vectorises, and stack scratch is two
//! `[f64; LANES]`. The weights of the fixed end knots are folded into per-slot base values.
//!
//! Violation: a block is skipped for a disc when the closest point of the block's bounding box
//! is not strictly inside the disc (then, with rounding monotone, no sample is); otherwise
//! squared distances are compared and a square root is taken only for samples inside.

use ipc_types::{Disc, Point2};

/// Slots per block (a power of two).
pub(crate) const LANES: usize = 16;
const NEW: usize = LANES - 1;

/// An inflated obstacle prepared for the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Inflated {
    x: f64,
    y: f64,
    r2: f64,
    inv_r: f64,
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
        }
    }
}

/// The sampling basis in blocks: per block, `[base_x, base_y, w_1, .., w_n]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Blocks {
    handles: usize,
    samples: usize,
    arrays: Vec<[f64; LANES]>,
    /// Number of new samples in each block (slots `1..=valid[b]`).
    valid: Vec<usize>,
}

impl Blocks {
    /// Blocks from the dense basis `w` (row-major `samples x (handles + 2)`, see
    /// [`super::spline::basis`]) and the fixed end knots.
    pub(crate) fn new(w: &[f64], handles: usize, start: Point2, goal: Point2) -> Self {
        let knots = handles + 2;
        let samples = w.len() / knots;
        let count = samples.div_ceil(NEW);
        let mut arrays = vec![[0.0; LANES]; count * (handles + 2)];
        let mut valid = Vec::with_capacity(count);
        for b in 0..count {
            valid.push(NEW.min(samples - b * NEW));
            let blk = &mut arrays[b * knots..(b + 1) * knots];
            for slot in 0..LANES {
                let i = (b * NEW + slot).saturating_sub(1).min(samples - 1);
                let row = &w[i * knots..(i + 1) * knots];
                blk[0][slot] = row[0] * start.x + row[knots - 1] * goal.x;
                blk[1][slot] = row[0] * start.y + row[knots - 1] * goal.y;
                for j in 0..handles {
                    blk[2 + j][slot] = row[1 + j];
                }
            }
        }
        Self {
            handles,
            samples,
            arrays,
            valid,
        }
    }

    /// `(L, V)` of the decision vector `z = [x_1..x_n, y_1..y_n]` (`z.len() == 2n`, finite):
    /// polyline length and mean violation over the obstacles (0 with none).
    pub(crate) fn length_violation(&self, z: &[f64], obstacles: &[Inflated]) -> (f64, f64) {
        let (zx, zy) = z.split_at(self.handles.min(z.len()));
        let mut len_acc = [0.0; NEW];
        let mut viol = 0.0;
        for (blk, &valid) in self.arrays.chunks_exact(self.handles + 2).zip(&self.valid) {
            let (mut xs, mut ys) = (blk[0], blk[1]);
            for ((w, &ax), &ay) in blk[2..].iter().zip(zx).zip(zy) {
                for i in 0..LANES {
                    xs[i] += w[i] * ax;
                    ys[i] += w[i] * ay;
                }
            }
            for i in 0..NEW {
                let (dx, dy) = (xs[i + 1] - xs[i], ys[i + 1] - ys[i]);
                len_acc[i] += (dx * dx + dy * dy).sqrt();
            }
            if !obstacles.is_empty() {
                viol += block_violation(&xs, &ys, valid, obstacles);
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

/// Sum over `obstacles` and slots `1..=valid` of `max(1 - d / R, 0)`.
fn block_violation(
    xs: &[f64; LANES],
    ys: &[f64; LANES],
    valid: usize,
    obstacles: &[Inflated],
) -> f64 {
    let (x0, x1) = min_max(xs);
    let (y0, y1) = min_max(ys);
    let mut sum = 0.0;
    for o in obstacles {
        let ex = o.x - clamp(o.x, x0, x1);
        let ey = o.y - clamp(o.y, y0, y1);
        if ex * ex + ey * ey >= o.r2 {
            continue;
        }
        for (&x, &y) in xs.iter().zip(ys).skip(1).take(valid) {
            let (dx, dy) = (x - o.x, y - o.y);
            let d2 = dx * dx + dy * dy;
            if d2 < o.r2 {
                sum += 1.0 - d2.sqrt() * o.inv_r;
            }
        }
    }
    sum
}

/// `v` clamped to `[lo, hi]`; never panics (NaN bounds give `v` or a bound).
fn clamp(v: f64, lo: f64, hi: f64) -> f64 {
    if v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

/// Smallest and largest entry, by a pairwise tree that compiles to packed min/max.
fn min_max(v: &[f64; LANES]) -> (f64, f64) {
    let (mut lo, mut hi) = (*v, *v);
    let mut width = LANES;
    while width > 1 {
        width /= 2;
        for i in 0..width {
            lo[i] = if lo[i + width] < lo[i] {
                lo[i + width]
            } else {
                lo[i]
            };
            hi[i] = if hi[i + width] > hi[i] {
                hi[i + width]
            } else {
                hi[i]
            };
        }
    }
    (lo[0], hi[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::spline;

    #[test]
    fn min_max_finds_extremes_anywhere() {
        for k in 0..LANES {
            let mut v = [1.0; LANES];
            v[k] = -2.0;
            v[(k + 5) % LANES] = 7.0;
            assert_eq!(min_max(&v), (-2.0, 7.0));
        }
    }

    #[test]
    fn blocks_cover_every_sample_pair_once() {
        // A straight line from (0,0) to (3,4) with equally spaced handles has length 5 for
        // every sample count, and every sample sits in exactly one valid slot.
        for samples in [2, 3, 15, 16, 17, 30, 31, 100, 257] {
            let w = spline::basis(5, samples);
            let sut = Blocks::new(&w, 3, Point2::new(0.0, 0.0), Point2::new(3.0, 4.0));
            let z = [0.75, 1.5, 2.25, 1.0, 2.0, 3.0];
            let (l, v) = sut.length_violation(&z, &[]);
            assert!((l - 5.0).abs() < 1e-12, "samples {samples}: {l}");
            assert_eq!(v, 0.0);
            assert_eq!(sut.valid.iter().sum::<usize>(), samples);
        }
    }

    #[test]
    fn a_disc_around_everything_sees_every_sample() {
        // Path from (0,0) to (1,0); disc radius 100 at the origin: each sample contributes
        // 1 - x/100, the mean is 1 - mean(x)/100 = 1 - 0.5/100.
        let w = spline::basis(3, 100);
        let sut = Blocks::new(&w, 1, Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
        let disc = Inflated::new(&Disc::new(0.0, 0.0, 99.0), 1.0);
        let (_, v) = sut.length_violation(&[0.5, 0.0], &[disc]);
        assert!((v - (1.0 - 0.005)).abs() < 1e-14, "{v}");
    }
}
