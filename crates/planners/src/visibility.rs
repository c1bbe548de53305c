//! [`VisibilityGraph`]: the exact planner's graph built once per map, for many
//! start/goal queries; and [`ObstacleIndex`], the collision test both use.
//!
//! The nodes are the free corners of the grown obstacles (as in [`crate::exact`]). Two
//! prunings keep maps with hundreds of rectangles (the MovingAI grids) fast, neither of
//! which changes a shortest path's length:
//!
//! - **Bending corners only.** A shortest path bends at a corner only round a rectangle
//!   it is a corner of, with free directions on both sides of that rectangle's quadrant
//!   (a wedge of less than 180 degrees round it). A corner lying on another rectangle's
//!   edge, or where the union of the rectangles is concave or straight, has none and is
//!   no node; the test is exact (sign comparisons on the 8 direction classes round the
//!   corner). On the MovingAI maps at radius 0, whose rectangles overlap, this halves the
//!   nodes.
//! - **Tangent edges only.** A shortest path bends at a corner only to wrap around the
//!   rectangle it is a corner of, so both path edges at the corner leave that rectangle's
//!   quadrant on one side of their line. For a lower-left or upper-right corner that
//!   holds iff the edge's `dx * dy <= 0`, for a lower-right or upper-left corner iff
//!   `dx * dy >= 0`; an edge failing it at either end corner is never part of a shortest
//!   path and is left out.
//! - **Lazy, cached edges.** A corner's edges to the other corners are found the first
//!   time a query expands it and kept for later queries; the start's and the goal's are
//!   found per query.
//!
//! [`ObstacleIndex`] buckets the grown obstacles on a uniform grid, so a segment is tested
//! only against the rectangles in the buckets it passes (with a margin), each with
//! [`Segment::hits_open_rect`], the test behind [`Map::segment_free`]: it answers exactly
//! as [`Map::segment_free`] does.

use rlpath_map::{Map, Point, Rect, Segment};
use std::cell::{OnceCell, RefCell};
use std::collections::{BinaryHeap, HashMap};

use crate::cost::Open;
use crate::error::Error;
use crate::plan::Plan;
use crate::sight::Sight;

/// The planner name of plans found on the visibility graph.
pub(crate) const PLANNER_NAME: &str = "exact";

/// Below this many grown obstacles [`ObstacleIndex`] tests them all, as
/// [`Map::segment_free`] does.
const INDEX_MIN_OBSTACLES: usize = 32;

/// A map's grown obstacles bucketed on a uniform grid, for fast segment tests that answer
/// exactly as [`Map::segment_free`]. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct ObstacleIndex<'m> {
    map: &'m Map,
    /// `None`: few obstacles, test them all.
    grid: Option<Buckets>,
}

#[derive(Clone, Debug)]
struct Buckets {
    origin: Point,
    size: f64,
    /// A margin larger than any rounding in the bucket arithmetic.
    margin: f64,
    cols: usize,
    rows: usize,
    /// Bucket `b` holds `items[start[b] .. start[b + 1]]`.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl Buckets {
    fn new(rects: &[Rect]) -> Self {
        let lo = rects.iter().fold(Point::new(f64::MAX, f64::MAX), |a, r| {
            Point::new(a.x.min(r.min.x), a.y.min(r.min.y))
        });
        let hi = rects.iter().fold(Point::new(f64::MIN, f64::MIN), |a, r| {
            Point::new(a.x.max(r.max.x), a.y.max(r.max.y))
        });
        let (w, h) = ((hi.x - lo.x).max(1e-9), (hi.y - lo.y).max(1e-9));
        let size = (w * h / rects.len() as f64).sqrt().max(w.max(h) / 1024.0);
        let cols = ((w / size).ceil() as usize).clamp(1, 1024);
        let rows = ((h / size).ceil() as usize).clamp(1, 1024);
        let mut b = Self {
            origin: lo,
            size,
            margin: 1e-7 * (1.0 + w.max(h) + lo.x.abs().max(lo.y.abs())),
            cols,
            rows,
            start: vec![0; cols * rows + 1],
            items: Vec::new(),
        };
        let spans: Vec<_> = rects
            .iter()
            .map(|r| {
                (
                    b.span(r.min.x, r.max.x, true),
                    b.span(r.min.y, r.max.y, false),
                )
            })
            .collect();
        for &((c0, c1), (r0, r1)) in &spans {
            for row in r0..=r1 {
                for col in c0..=c1 {
                    b.start[row * cols + col + 1] += 1;
                }
            }
        }
        for i in 1..b.start.len() {
            b.start[i] += b.start[i - 1];
        }
        let mut fill = b.start.clone();
        b.items = vec![0; b.start[cols * rows]];
        for (k, &((c0, c1), (r0, r1))) in spans.iter().enumerate() {
            for row in r0..=r1 {
                for col in c0..=c1 {
                    let slot = &mut fill[row * cols + col];
                    b.items[*slot] = k as u32;
                    *slot += 1;
                }
            }
        }
        b
    }

    /// The bucket columns (or rows) that `[a, z]`, widened by the margin, meets.
    fn span(&self, a: f64, z: f64, x: bool) -> (usize, usize) {
        let (o, n) = if x {
            (self.origin.x, self.cols)
        } else {
            (self.origin.y, self.rows)
        };
        let idx = |v: f64| (((v - o) / self.size).floor().max(0.0) as usize).min(n - 1);
        (idx(a - self.margin), idx(z + self.margin))
    }

    /// Calls `f` with every rectangle in the buckets at Chebyshev distance `ring` (in
    /// buckets) from the bucket of `p` that `keep` accepts (given the bucket's square; a
    /// rectangle may come more than once); returns whether any such bucket exists.
    fn ring(
        &self,
        p: Point,
        ring: usize,
        mut keep: impl FnMut(Rect) -> bool,
        mut f: impl FnMut(usize),
    ) -> bool {
        let (c, _) = self.span(p.x, p.x, true);
        let (r, _) = self.span(p.y, p.y, false);
        let (c, r, k) = (c as isize, r as isize, ring as isize);
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        if c - k < 0 && r - k < 0 && c + k >= cols && r + k >= rows {
            return false;
        }
        let mut visit = |col: isize, row: isize| {
            if (0..cols).contains(&col) && (0..rows).contains(&row) {
                let (x, y) = (
                    self.origin.x + col as f64 * self.size,
                    self.origin.y + row as f64 * self.size,
                );
                if !keep(Rect::new(x, y, x + self.size, y + self.size)) {
                    return;
                }
                let b = row as usize * self.cols + col as usize;
                for &i in &self.items[self.start[b]..self.start[b + 1]] {
                    f(i as usize);
                }
            }
        };
        if k == 0 {
            visit(c, r);
            return true;
        }
        for col in c - k..=c + k {
            visit(col, r - k);
            visit(col, r + k);
        }
        for row in r - k + 1..r + k {
            visit(c - k, row);
            visit(c + k, row);
        }
        true
    }

    /// Calls `f` with every rectangle in a bucket the segment `p -> q` passes (a
    /// rectangle may come more than once), from `p`'s end on, until `f` returns true;
    /// returns whether it did.
    fn any(&self, p: Point, q: Point, mut f: impl FnMut(usize) -> bool) -> bool {
        let (x0, x1) = (p.x.min(q.x), p.x.max(q.x));
        let (c0, c1) = self.span(x0, x1, true);
        let walk = |lo: usize, hi: usize, up: bool| {
            (0..=hi - lo).map(move |k| if up { lo + k } else { hi - k })
        };
        for col in walk(c0, c1, p.x <= q.x) {
            // The segment's y range over this column (widened by the margin).
            let (ylo, yhi) = if c0 == c1 || q.x == p.x {
                (p.y.min(q.y), p.y.max(q.y))
            } else {
                let ca = (self.origin.x + col as f64 * self.size - self.margin).max(x0);
                let cb = (self.origin.x + (col + 1) as f64 * self.size + self.margin).min(x1);
                let y = |x: f64| p.y + (q.y - p.y) * ((x - p.x) / (q.x - p.x));
                let (ya, yb) = (y(ca), y(cb));
                (ya.min(yb), ya.max(yb))
            };
            let (r0, r1) = self.span(ylo, yhi, false);
            for row in walk(r0, r1, p.y <= q.y) {
                let b = row * self.cols + col;
                if self.items[self.start[b]..self.start[b + 1]]
                    .iter()
                    .any(|&k| f(k as usize))
                {
                    return true;
                }
            }
        }
        false
    }
}

impl<'m> ObstacleIndex<'m> {
    /// The index of `map`'s grown obstacles (none when it has fewer than 32: then every
    /// test runs through all of them, as [`Map::segment_free`] does).
    pub fn new(map: &'m Map) -> Self {
        let grown = map.grown_obstacles();
        let grid = (grown.len() >= INDEX_MIN_OBSTACLES).then(|| Buckets::new(grown));
        Self { map, grid }
    }

    /// Exactly [`Map::segment_free`]`(p, q)`.
    pub fn segment_free(&self, p: Point, q: Point) -> bool {
        let Some(grid) = &self.grid else {
            return self.map.segment_free(p, q);
        };
        let bounds = self.map.bounds();
        if !(bounds.contains_closed(p) && bounds.contains_closed(q)) {
            return false;
        }
        let seg = Segment::new(p, q);
        let grown = self.map.grown_obstacles();
        !grid.any(p, q, |k| seg.hits_open_rect(&grown[k]))
    }

    /// Which of the 8 direction classes (the 4 axis directions and the 4 open quadrants,
    /// by the signs `(dx, dy)`, indexed `[dx + 1][dy + 1]`) lead from `p` straight into an
    /// obstacle's interior or out of the shrunk world. Exact: comparisons only.
    fn blocked_directions(&self, p: Point) -> [[bool; 3]; 3] {
        let mut blocked = [[false; 3]; 3];
        let b = self.map.bounds();
        let mut cone = |ok_x: &dyn Fn(i8) -> bool, ok_y: &dyn Fn(i8) -> bool| {
            for dx in -1i8..=1 {
                for dy in -1i8..=1 {
                    if ok_x(dx) && ok_y(dy) {
                        blocked[(dx + 1) as usize][(dy + 1) as usize] = true;
                    }
                }
            }
        };
        // Out of the world: a step beyond a border p lies on.
        cone(&|dx| p.x >= b.max.x && dx > 0, &|_| true);
        cone(&|dx| p.x <= b.min.x && dx < 0, &|_| true);
        cone(&|_| true, &|dy| p.y >= b.max.y && dy > 0);
        cone(&|_| true, &|dy| p.y <= b.min.y && dy < 0);
        let grown = self.map.grown_obstacles();
        let mut add = |k: usize| {
            let g = &grown[k];
            // Along one axis: a step of sign d stays strictly inside g's open interval.
            let side = |v: f64, lo: f64, hi: f64| {
                move |d: i8| (lo < v && v < hi) || (v == lo && d > 0) || (v == hi && d < 0)
            };
            let (sx, sy) = (side(p.x, g.min.x, g.max.x), side(p.y, g.min.y, g.max.y));
            if g.contains_closed(p) {
                cone(&sx, &sy);
            }
            false
        };
        match &self.grid {
            Some(grid) => {
                grid.any(p, p, &mut add);
            }
            None => (0..grown.len()).for_each(|k| {
                add(k);
            }),
        }
        blocked
    }

    /// A shortest path may bend at the free point `p` round a rectangle whose corner it is
    /// and whose interior lies in the quadrant of signs `q` from it: only if free
    /// directions on both sides of that quadrant make a wedge of less than 180 degrees
    /// round it (the axis direction bounding it, or the open quadrant beyond that, on
    /// each side). A corner on another rectangle's edge, at a concave corner of their
    /// union or on a straight stretch of its boundary has none.
    fn may_bend(blocked: &[[bool; 3]; 3], (qx, qy): (i8, i8)) -> bool {
        let free = |dx: i8, dy: i8| !blocked[(dx + 1) as usize][(dy + 1) as usize];
        (free(0, qy) || free(-qx, qy)) && (free(qx, 0) || free(qx, -qy))
    }

    /// The side of the obstacle buckets (None: no buckets, few obstacles).
    pub(crate) fn bucket_size(&self) -> Option<f64> {
        self.grid.as_ref().map(|g| g.size)
    }

    /// Calls `f` with every grown obstacle in the buckets at Chebyshev distance `ring`
    /// from the bucket of `p` that `keep` accepts, given the bucket's square (an obstacle
    /// may come more than once, and in more than one ring); returns whether any such
    /// bucket exists. Always false without buckets.
    pub(crate) fn ring(
        &self,
        p: Point,
        ring: usize,
        keep: impl FnMut(Rect) -> bool,
        f: impl FnMut(usize),
    ) -> bool {
        self.grid.as_ref().is_some_and(|g| g.ring(p, ring, keep, f))
    }

    /// The map the index is of.
    pub(crate) fn map(&self) -> &'m Map {
        self.map
    }

    /// Exactly [`Map::point_free`]`(p)`.
    pub fn point_free(&self, p: Point) -> bool {
        let Some(grid) = &self.grid else {
            return self.map.point_free(p);
        };
        let grown = self.map.grown_obstacles();
        self.map.bounds().contains_closed(p) && !grid.any(p, p, |k| grown[k].contains_open(p))
    }
}

/// Which tangent directions a corner node allows (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Tangents {
    /// A lower-left or upper-right corner: edges with `dx * dy <= 0`.
    falling: bool,
    /// A lower-right or upper-left corner: edges with `dx * dy >= 0`.
    rising: bool,
}

impl Tangents {
    pub(crate) fn allows(self, d: Point) -> bool {
        let (sx, sy) = (d.x > 0.0, d.y > 0.0);
        if d.x == 0.0 || d.y == 0.0 {
            true
        } else if sx == sy {
            self.rising
        } else {
            self.falling
        }
    }
}

/// The exact planner's visibility graph of one map, for many queries. See the
/// [module docs](self).
#[derive(Debug)]
pub struct VisibilityGraph<'m> {
    map: &'m Map,
    pub(crate) index: ObstacleIndex<'m>,
    pub(crate) nodes: Vec<Point>,
    pub(crate) tangents: Vec<Tangents>,
    /// Per corner, once computed: the corners it sees along tangent edges, with lengths.
    edges: Vec<OnceCell<Vec<(u32, f64)>>>,
    /// Which corners a point may see (all those it does see, in node order).
    sight: RefCell<Sight>,
}

fn key(p: Point) -> (u64, u64) {
    // +0.0 turns -0.0 into 0.0, so the two zeros are one key.
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

impl<'m> VisibilityGraph<'m> {
    /// The graph of `map`: its free grown corners where a shortest path may bend round
    /// the rectangle they are a corner of, in the order of [`Map::grown_obstacles`] and
    /// their [`Rect::corners`], each once.
    pub fn new(map: &'m Map) -> Self {
        let index = ObstacleIndex::new(map);
        let mut nodes = Vec::new();
        let mut tangents: Vec<Tangents> = Vec::new();
        let mut seen: HashMap<(u64, u64), usize> = HashMap::new();
        // corners(): lower-left, lower-right, upper-right, upper-left; the rectangle lies
        // in the quadrant of these signs from each.
        const INWARD: [(i8, i8); 4] = [(1, 1), (-1, 1), (-1, -1), (1, -1)];
        for g in map.grown_obstacles() {
            for (k, corner) in g.corners().into_iter().enumerate() {
                if !index.point_free(corner) {
                    continue;
                }
                let blocked = index.blocked_directions(corner);
                if !ObstacleIndex::may_bend(&blocked, INWARD[k]) {
                    continue;
                }
                let i = *seen.entry(key(corner)).or_insert_with(|| {
                    nodes.push(corner);
                    tangents.push(Tangents::default());
                    nodes.len() - 1
                });
                if k % 2 == 0 {
                    tangents[i].falling = true;
                } else {
                    tangents[i].rising = true;
                }
            }
        }
        let edges = nodes.iter().map(|_| OnceCell::new()).collect();
        let sight = RefCell::new(Sight::new(&index, &nodes));
        Self {
            map,
            index,
            nodes,
            tangents,
            edges,
            sight,
        }
    }

    /// How many corner nodes the graph has.
    pub fn corner_count(&self) -> usize {
        self.nodes.len()
    }

    /// The map the graph is of.
    pub fn map(&self) -> &'m Map {
        self.map
    }

    /// The nodes `p` may see, ascending ([`Sight::candidates`]).
    fn near(&self, p: Point) -> Vec<usize> {
        let mut out = Vec::new();
        self.sight
            .borrow_mut()
            .candidates(&self.index, &self.nodes, p, &mut out);
        out
    }

    /// The corners node `i` sees along tangent edges (computed once).
    pub(crate) fn corner_edges(&self, i: usize) -> &[(u32, f64)] {
        self.edges[i].get_or_init(|| {
            let p = self.nodes[i];
            let t = self.tangents[i];
            self.near(p)
                .into_iter()
                .filter(|&j| j != i)
                .filter_map(|j| {
                    let q = self.nodes[j];
                    let d = q - p;
                    let ok =
                        t.allows(d) && self.tangents[j].allows(d) && self.index.segment_free(p, q);
                    ok.then(|| (j as u32, p.dist(q)))
                })
                .collect()
        })
    }

    /// The shortest collision-free path from `start` to `goal` (any free points of the
    /// map), its length the same as [`crate::exact_shortest_path`]'s for a map with that
    /// start and goal. [`Plan::expanded`] counts the nodes A* expanded.
    ///
    /// # Errors
    /// [`ErrorKind::NoPath`](crate::ErrorKind::NoPath) when no collision-free path joins
    /// them, or either is not a free point of the map.
    pub fn shortest(&self, start: Point, goal: Point) -> Result<Plan, Error> {
        let none = || Error::no_path(PLANNER_NAME);
        if !(self.map.point_free(start) && self.map.point_free(goal)) {
            return Err(none());
        }
        let n = self.nodes.len();
        let (s, t) = (n, n + 1);
        let point = |i: usize| match i {
            i if i == s => start,
            i if i == t => goal,
            i => self.nodes[i],
        };
        let mut g = vec![f64::INFINITY; n + 2];
        let mut parent = vec![usize::MAX; n + 2];
        let mut closed = vec![false; n + 2];
        let mut heap = BinaryHeap::new();
        g[s] = 0.0;
        heap.push(Open {
            f: start.dist(goal),
            g: 0.0,
            node: s,
        });
        let mut expanded = 0;
        let mut relax = |heap: &mut BinaryHeap<Open>, g: &mut [f64], from: usize, to: usize, w| {
            let cand = g[from] + w;
            if cand < g[to] {
                g[to] = cand;
                parent[to] = from;
                heap.push(Open {
                    f: cand + point(to).dist(goal),
                    g: cand,
                    node: to,
                });
            }
        };
        while let Some(Open { node: u, g: gu, .. }) = heap.pop() {
            if closed[u] || gu > g[u] {
                continue;
            }
            closed[u] = true;
            expanded += 1;
            if u == t {
                break;
            }
            let p = point(u);
            if self.index.segment_free(p, goal) && (u == s || self.tangents[u].allows(goal - p)) {
                relax(&mut heap, &mut g, u, t, p.dist(goal));
            }
            if u == s {
                // The first expansion: nothing else is closed yet.
                for j in self.near(p) {
                    let q = self.nodes[j];
                    if self.tangents[j].allows(q - p) && self.index.segment_free(p, q) {
                        relax(&mut heap, &mut g, u, j, p.dist(q));
                    }
                }
            } else {
                for &(j, w) in self.corner_edges(u) {
                    if !closed[j as usize] {
                        relax(&mut heap, &mut g, u, j as usize, w);
                    }
                }
            }
        }
        if !closed[t] {
            return Err(none());
        }
        let mut path = vec![goal];
        let mut i = t;
        while i != s {
            i = parent[i];
            path.push(point(i));
        }
        path.reverse();
        Ok(Plan::new(PLANNER_NAME, path, expanded))
    }
}
