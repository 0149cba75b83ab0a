//! The tangent visibility graph and its search.
//!
//! Circles 0 and 1 are the start and the goal (radius 0), circle `k + 2` is disc `k`. Every
//! common tangent of two circles makes two graph nodes (its tangent points), joined by a
//! segment edge; the nodes of one circle, in angular order, are joined by arc edges.
//! A segment edge is kept when it keeps clear of every other disc (touching allowed up to
//! [`TOUCH_EPS`](super::TOUCH_EPS)) and of every wall; an arc edge when no other disc and no wall cuts the
//! circle between its two nodes. A node inside another disc is never reached: its segment
//! meets that disc and every arc into it crosses a cut. So overlapping discs need nothing else.
//!
//! The graph is built lazily during an A* search (Dijkstra on a binary heap, with the
//! Euclidean distance to the goal as a consistent heuristic, so the first goal node popped
//! is optimal): a circle's tangents, cuts and angular order are computed when the search
//! first settles one of its nodes, and a segment is tested against the discs when the
//! search first relaxes it. The answer is the same as with the full O(n^3) build.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use ipc_types::{Disc, Point2};

use super::geom::{
    Circle, Cut, Tangent, Wall, ccw_delta, circle_cut, common_tangents, dist, segment_clears,
    segment_hits_wall, wall_cuts,
};
use super::path::{Piece, ShortestPath};

const NONE: u32 = u32::MAX;

/// How the search reached a node.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Via {
    Source,
    Segment,
    ArcCcw,
    ArcCw,
}

/// A tangent point with its search state.
#[derive(Debug, Clone, Copy)]
struct Node {
    p: Point2,
    angle: f64,
    circle: u32,
    /// The other end of this node's tangent segment.
    partner: u32,
    /// Position in its circle's angular order (valid once the circle is active).
    pos: u32,
    /// The ccw arc from this node to the next one on its circle is free.
    arc_free: bool,
    g: f64,
    prev: u32,
    via: Via,
    closed: bool,
}

/// A heap entry, ordered so that `BinaryHeap` pops the smallest `f` first.
#[derive(Debug, Clone, Copy)]
struct Entry {
    f: f64,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

/// Reusable exact solver: keeps its graph and search buffers between solves, so repeated
/// solves allocate little beyond the returned path.
#[derive(Debug, Default)]
pub struct ExactSolver {
    circles: Vec<Circle>,
    pub(crate) walls: Vec<Wall>,
    nodes: Vec<Node>,
    on_circle: Vec<Vec<u32>>,
    active: Vec<bool>,
    swallowed: Vec<bool>,
    cuts: Vec<f64>,
    order: Vec<(f64, u32)>,
    /// The discs sorted by centre x, with their circle index, for the segment tests.
    by_x: Vec<(Circle, u32)>,
    max_r: f64,
    heap: BinaryHeap<Entry>,
    trail: Vec<u32>,
    /// Discs the last path touched, with the polar angle of the middle of its contact.
    pub(crate) touched: Vec<(usize, f64)>,
}

impl ExactSolver {
    /// A solver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Shortest path from `start` to `goal` avoiding `discs` and `self.walls`, inputs
    /// already validated. `None` when the goal cannot be reached.
    pub(crate) fn run(
        &mut self,
        start: Point2,
        goal: Point2,
        discs: &[Disc],
    ) -> Option<ShortestPath> {
        self.reset(start, goal, discs);
        if start == goal {
            let pieces = vec![Piece::Segment { a: start, b: goal }];
            return Some(ShortestPath {
                length: 0.0,
                pieces,
            });
        }
        self.active[0] = true;
        for j in 1..self.circles.len() {
            self.add_tangents(0, j);
        }
        for (i, node) in self
            .nodes
            .iter_mut()
            .enumerate()
            .filter(|(_, n)| n.circle == 0)
        {
            node.g = 0.0;
            node.via = Via::Source;
            self.heap.push(Entry {
                f: dist(node.p, goal),
                node: i as u32,
            });
        }
        while let Some(Entry { node: u, .. }) = self.heap.pop() {
            let ui = u as usize;
            if self.nodes[ui].closed {
                continue;
            }
            self.nodes[ui].closed = true;
            let circle = self.nodes[ui].circle as usize;
            if circle == 1 {
                return Some(self.path_to(u));
            }
            if circle >= 2 {
                if !self.active[circle] {
                    self.activate(circle);
                }
                self.relax_arcs(u, goal);
            }
            let v = self.nodes[ui].partner;
            if !self.nodes[v as usize].closed && self.segment_free(u, v) {
                let len = dist(self.nodes[ui].p, self.nodes[v as usize].p);
                self.relax(u, v, len, Via::Segment, goal);
            }
        }
        None
    }

    fn reset(&mut self, start: Point2, goal: Point2, discs: &[Disc]) {
        self.circles.clear();
        self.circles.push(Circle { c: start, r: 0.0 });
        self.circles.push(Circle { c: goal, r: 0.0 });
        self.circles.extend(discs.iter().map(|d| Circle {
            c: d.centre(),
            r: d.r,
        }));
        self.by_x.clear();
        self.by_x
            .extend(self.circles.iter().zip(0..).skip(2).map(|(c, k)| (*c, k)));
        self.by_x
            .sort_unstable_by(|a, b| a.0.c.x.total_cmp(&b.0.c.x));
        self.max_r = discs.iter().map(|d| d.r).fold(0.0, f64::max);
        let n = self.circles.len();
        if self.on_circle.len() < n {
            self.on_circle.resize_with(n, Vec::new);
        }
        self.on_circle.iter_mut().for_each(Vec::clear);
        self.active.clear();
        self.active.resize(n, false);
        self.swallowed.clear();
        self.swallowed.resize(n, false);
        self.nodes.clear();
        self.heap.clear();
        self.touched.clear();
    }

    /// Adds the nodes of every common tangent of circles `i` and `j`.
    fn add_tangents(&mut self, i: usize, j: usize) {
        let (a, b) = (self.circles[i], self.circles[j]);
        let mut tangents = [Tangent::default(); 4];
        let n = common_tangents(a, b, &mut tangents);
        for t in &tangents[..n] {
            let (na, nb) = (self.nodes.len() as u32, self.nodes.len() as u32 + 1);
            self.push_node(t.pa, t.ta, i, nb);
            self.push_node(t.pb, t.tb, j, na);
        }
    }

    fn push_node(&mut self, p: Point2, angle: f64, circle: usize, partner: u32) {
        let id = self.nodes.len() as u32;
        self.nodes.push(Node {
            p,
            angle,
            circle: circle as u32,
            partner,
            pos: 0,
            arc_free: false,
            g: f64::INFINITY,
            prev: NONE,
            via: Via::Source,
            closed: false,
        });
        if circle >= 2 {
            self.on_circle[circle].push(id);
        }
    }

    /// Completes circle `ci`: its remaining tangents, its angular order, its free arcs.
    fn activate(&mut self, ci: usize) {
        for cj in 1..self.circles.len() {
            if cj != ci && !self.active[cj] {
                self.add_tangents(ci, cj);
            }
        }
        self.active[ci] = true;
        let me = self.circles[ci];
        self.cuts.clear();
        for k in 2..self.circles.len() {
            if k == ci {
                continue;
            }
            match circle_cut(me, self.circles[k]) {
                Cut::Clear => {}
                Cut::Swallowed => self.swallowed[ci] = true,
                Cut::Between(lo, hi) => self.cuts.extend([lo, hi]),
            }
        }
        if self.swallowed[ci] {
            return;
        }
        for wall in &self.walls {
            if wall.disc + 2 == ci {
                self.cuts.push(wall.angle);
            } else {
                wall_cuts(wall, me, &mut self.cuts);
            }
        }
        self.cuts.sort_unstable_by(f64::total_cmp);
        let mut list = std::mem::take(&mut self.on_circle[ci]);
        let nodes = &mut self.nodes;
        self.order.clear();
        self.order
            .extend(list.iter().map(|&id| (nodes[id as usize].angle, id)));
        self.order.sort_unstable_by_key(|o| o.0.to_bits()); // angles are >= 0
        list.clear();
        list.extend(self.order.iter().map(|o| o.1));
        let m = list.len();
        for (pos, &id) in list.iter().enumerate() {
            let from = nodes[id as usize].angle;
            let to = nodes[list[(pos + 1) % m] as usize].angle;
            let first_cut = self.cuts.partition_point(|&c| c < from);
            let blocked = if pos + 1 < m {
                self.cuts.get(first_cut).is_some_and(|&c| c <= to)
            } else {
                // the wrap-around arc, from the last angle through 2 pi to the first
                first_cut < self.cuts.len() || self.cuts.first().is_some_and(|&c| c <= to)
            };
            let node = &mut nodes[id as usize];
            node.pos = pos as u32;
            node.arc_free = m >= 2 && !blocked;
        }
        self.on_circle[ci] = list;
    }

    fn relax_arcs(&mut self, u: u32, goal: Point2) {
        let node = self.nodes[u as usize];
        let ci = node.circle as usize;
        if self.swallowed[ci] {
            return;
        }
        let list = &self.on_circle[ci];
        let m = list.len();
        if m < 2 {
            return;
        }
        let r = self.circles[ci].r;
        let next = list[(node.pos as usize + 1) % m];
        let prev = list[(node.pos as usize + m - 1) % m];
        let next_len = r * ccw_delta(node.angle, self.nodes[next as usize].angle);
        let prev_free = self.nodes[prev as usize].arc_free;
        let prev_len = r * ccw_delta(self.nodes[prev as usize].angle, node.angle);
        if node.arc_free {
            self.relax(u, next, next_len, Via::ArcCcw, goal);
        }
        if prev_free {
            self.relax(u, prev, prev_len, Via::ArcCw, goal);
        }
    }

    fn relax(&mut self, u: u32, v: u32, len: f64, via: Via, goal: Point2) {
        let g = self.nodes[u as usize].g + len;
        let node = &mut self.nodes[v as usize];
        if !node.closed && g < node.g {
            node.g = g;
            node.prev = u;
            node.via = via;
            self.heap.push(Entry {
                f: g + dist(node.p, goal),
                node: v,
            });
        }
    }

    /// The segment between nodes `u` and `v` keeps clear of every other disc and every wall.
    /// Only discs whose centre x lies within the largest radius of the segment's x-range
    /// are tested (binary search in `by_x`).
    fn segment_free(&self, u: u32, v: u32) -> bool {
        let (nu, nv) = (&self.nodes[u as usize], &self.nodes[v as usize]);
        let (a, b) = (nu.p, nv.p);
        let (x0, x1) = (a.x.min(b.x) - self.max_r, a.x.max(b.x) + self.max_r);
        let first = self.by_x.partition_point(|d| d.0.c.x < x0);
        let discs_clear = self.by_x[first..]
            .iter()
            .take_while(|d| d.0.c.x <= x1)
            .all(|&(c, k)| k == nu.circle || k == nv.circle || segment_clears(a, b, c.c, c.r));
        discs_clear && !self.walls.iter().any(|w| segment_hits_wall(a, b, w))
    }

    /// Signed sweep of the arc edge by which the search reached `b` from `a`.
    fn arc_sweep(a: &Node, b: &Node) -> f64 {
        if b.via == Via::ArcCcw {
            ccw_delta(a.angle, b.angle)
        } else {
            -ccw_delta(b.angle, a.angle)
        }
    }

    /// Walks back from goal node `end`, building the pieces and the touched-disc list.
    fn path_to(&mut self, end: u32) -> ShortestPath {
        self.trail.clear();
        let mut at = end;
        while at != NONE {
            self.trail.push(at);
            at = self.nodes[at as usize].prev;
        }
        self.trail.reverse();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut last_arc = NONE; // circle of the last piece when it is an arc
        // the current contact with a disc: circle, first angle, sweep so far
        let mut contact: Option<(u32, f64, f64)> = None;
        for w in self.trail.windows(2) {
            let (a, b) = (&self.nodes[w[0] as usize], &self.nodes[w[1] as usize]);
            if b.via == Via::Segment {
                if let Some((ci, first, sweep)) = contact.take() {
                    self.touched.push((ci as usize - 2, first + sweep / 2.0));
                }
                if b.circle >= 2 {
                    contact = Some((b.circle, b.angle, 0.0));
                }
                if a.p != b.p {
                    pieces.push(Piece::Segment { a: a.p, b: b.p });
                    last_arc = NONE;
                }
                continue;
            }
            let sweep = Self::arc_sweep(a, b);
            if let Some((_, _, s)) = &mut contact {
                *s += sweep;
            }
            if sweep == 0.0 {
                continue;
            }
            if let Some(Piece::Arc { sweep: s, .. }) = pieces.last_mut()
                && last_arc == a.circle
                && s.signum() == sweep.signum()
            {
                *s += sweep;
                continue;
            }
            let c = self.circles[a.circle as usize];
            pieces.push(Piece::Arc {
                centre: c.c,
                radius: c.r,
                start_angle: a.angle,
                sweep,
            });
            last_arc = a.circle;
        }
        if let Some((ci, first, sweep)) = contact {
            self.touched.push((ci as usize - 2, first + sweep / 2.0));
        }
        if pieces.is_empty() {
            let (s, t) = (self.circles[0].c, self.circles[1].c);
            pieces.push(Piece::Segment { a: s, b: t });
        }
        ShortestPath {
            length: self.nodes[end as usize].g,
            pieces,
        }
    }
}
