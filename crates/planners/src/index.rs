//! [`ObstacleIndex`]: a map's grown obstacles bucketed on a uniform grid, the collision
//! test of the exact planner's searches and of the other planners on maps with many
//! obstacles.
//!
//! A segment is tested only against the rectangles in the buckets it passes (with a
//! margin), each with [`Segment::hits_open_rect`], the test behind [`Map::segment_free`]:
//! it answers exactly as [`Map::segment_free`] does.

use rlpath_map::{Map, Point, Rect, Segment};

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

    /// The buckets at Chebyshev distance `ring` (in buckets) from the bucket of `p`, each
    /// as its square and the rectangles in it (a rectangle may be in more than one); None
    /// when there is no such bucket.
    fn ring(&self, p: Point, ring: usize) -> Option<impl Iterator<Item = (Rect, &[u32])> + '_> {
        let (c, _) = self.span(p.x, p.x, true);
        let (r, _) = self.span(p.y, p.y, false);
        let (c, r, k) = (c as isize, r as isize, ring as isize);
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        if c - k < 0 && r - k < 0 && c + k >= cols && r + k >= rows {
            return None;
        }
        // The ring's top and bottom rows, then its sides between them (the one bucket of
        // `p` for ring 0).
        let rows_of = (c - k..=c + k).flat_map(move |col| [(col, r - k), (col, r + k)]);
        let sides = (r - k + 1..r + k).flat_map(move |row| [(c - k, row), (c + k, row)]);
        let cells = (k == 0)
            .then_some((c, r))
            .into_iter()
            .chain(rows_of.chain(sides).take_while(move |_| k != 0));
        Some(
            cells
                .filter(move |&(col, row)| (0..cols).contains(&col) && (0..rows).contains(&row))
                .map(move |(col, row)| {
                    let (x, y) = (
                        self.origin.x + col as f64 * self.size,
                        self.origin.y + row as f64 * self.size,
                    );
                    let b = row as usize * self.cols + col as usize;
                    (
                        Rect::new(x, y, x + self.size, y + self.size),
                        &self.items[self.start[b]..self.start[b + 1]],
                    )
                }),
        )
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
    pub(crate) fn blocked_directions(&self, p: Point) -> [[bool; 3]; 3] {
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
    pub(crate) fn may_bend(blocked: &[[bool; 3]; 3], (qx, qy): (i8, i8)) -> bool {
        let free = |dx: i8, dy: i8| !blocked[(dx + 1) as usize][(dy + 1) as usize];
        (free(0, qy) || free(-qx, qy)) && (free(qx, 0) || free(qx, -qy))
    }

    /// The side of the obstacle buckets (None: no buckets, few obstacles).
    pub(crate) fn bucket_size(&self) -> Option<f64> {
        self.grid.as_ref().map(|g| g.size)
    }

    /// The buckets at Chebyshev distance `ring` from the bucket of `p`, each as its square
    /// and the indices of the grown obstacles in it (an obstacle may be in more than one
    /// bucket and ring); None when there is no such bucket, and always without buckets.
    pub(crate) fn ring(
        &self,
        p: Point,
        ring: usize,
    ) -> Option<impl Iterator<Item = (Rect, &[u32])> + '_> {
        self.grid.as_ref().and_then(|g| g.ring(p, ring))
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
