//! [`Sight`]: which corners a point may see, so that the exact planner's searches test
//! the few corners near a point instead of all of them.
//!
//! Expanding a node of the visibility graph tests the straight move to every other node.
//! On a MovingAI grid of 256 x 256 cells that is some 20,000 tests per node and minutes per
//! search, though a point in a cluttered map sees only the corners near it. So before the
//! tests, the directions round the point are split into [`BINS`] equal sectors, and for each
//! sector a distance is found beyond which nothing in it can be seen:
//!
//! - a grown obstacle whose angular span (seen from the point) strictly contains a sector
//!   hides everything in that sector beyond the farthest point of the obstacle inside the
//!   sector: a straight move there crosses the obstacle's interior. That farthest point is
//!   a vertex of the obstacle cut by the sector's cone: where its two bounding rays leave
//!   the obstacle, or a corner of it inside the cone;
//! - the shrunk world bounds every sector the same way (no node lies outside it).
//!
//! The obstacles come from the buckets of [`ObstacleIndex`] in rings of growing distance,
//! until a ring lies beyond every sector's limit. A node is then a candidate when it lies
//! within the limit of its own sector or a neighbouring one (angles near a sector's edge
//! may round either way), and the margins (1e-7 radians inside each span, a relative 1e-9
//! on each distance) keep the bound on the safe side of rounding. The candidates are
//! returned in node order, so a search that tests only them makes the same moves in the
//! same order as one that tests every node: the same plan, bit for bit (tests compare
//! them, and check that no move the collision test accepts is ever left out).

use rlpath_map::{Point, Rect};
use std::f64::consts::PI;

use crate::index::ObstacleIndex;

/// Sectors round a point.
const BINS: usize = 256;
/// A sector's angle.
const WIDTH: f64 = 2.0 * PI / BINS as f64;
/// How far inside an obstacle's angular span a sector must lie to count as hidden by it.
const ANGLE_MARGIN: f64 = 1e-7;

/// The visibility bound of one map's nodes, with its scratch space. See the
/// [module docs](self).
#[derive(Clone, Debug)]
pub(crate) struct Sight {
    /// The nodes bucketed like the obstacles; None when the index has no buckets (few
    /// obstacles), and every node is a candidate.
    grid: Option<NodeGrid>,
    /// Per obstacle, the last search that took it into account.
    seen: Vec<u32>,
    search: u32,
    /// Per sector: the distance beyond which it hides everything.
    far: Vec<f64>,
    /// Per sector: the largest of its own and its neighbours' `far`.
    limit: Vec<f64>,
    /// The unit vectors of the sectors' edges (`BINS + 1`, the last the first again).
    edges: Vec<Point>,
}

#[derive(Clone, Debug)]
struct NodeGrid {
    origin: Point,
    size: f64,
    cols: usize,
    rows: usize,
    /// Bucket `b` holds `items[start[b] .. start[b + 1]]`, ascending.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl NodeGrid {
    fn new(nodes: &[Point], bounds: Rect, size: f64) -> Self {
        let origin = bounds.min;
        let cols = (((bounds.max.x - origin.x) / size).ceil() as usize).clamp(1, 4096);
        let rows = (((bounds.max.y - origin.y) / size).ceil() as usize).clamp(1, 4096);
        let mut g = Self {
            origin,
            size,
            cols,
            rows,
            start: vec![0; cols * rows + 1],
            items: vec![0; nodes.len()],
        };
        let buckets: Vec<usize> = nodes.iter().map(|&p| g.bucket(p)).collect();
        for &b in &buckets {
            g.start[b + 1] += 1;
        }
        for i in 1..g.start.len() {
            g.start[i] += g.start[i - 1];
        }
        let mut fill = g.start.clone();
        for (i, &b) in buckets.iter().enumerate() {
            g.items[fill[b]] = i as u32;
            fill[b] += 1;
        }
        g
    }

    fn cell(&self, v: f64, o: f64, n: usize) -> usize {
        (((v - o) / self.size).floor().max(0.0) as usize).min(n - 1)
    }

    fn bucket(&self, p: Point) -> usize {
        self.cell(p.y, self.origin.y, self.rows) * self.cols
            + self.cell(p.x, self.origin.x, self.cols)
    }

    /// Every node in a bucket that meets the square of half-side `r` round `p`.
    fn around(&self, p: Point, r: f64, mut f: impl FnMut(usize)) {
        let (c0, c1) = (
            self.cell(p.x - r, self.origin.x, self.cols),
            self.cell(p.x + r, self.origin.x, self.cols),
        );
        let (r0, r1) = (
            self.cell(p.y - r, self.origin.y, self.rows),
            self.cell(p.y + r, self.origin.y, self.rows),
        );
        for row in r0..=r1 {
            let (a, z) = (row * self.cols + c0, row * self.cols + c1);
            for &i in &self.items[self.start[a]..self.start[z + 1]] {
                f(i as usize);
            }
        }
    }
}

impl Sight {
    /// The bound for searches over `nodes` on the map of `index`.
    pub(crate) fn new(index: &ObstacleIndex<'_>, nodes: &[Point]) -> Self {
        let grid = index
            .bucket_size()
            .map(|size| NodeGrid::new(nodes, index.map().bounds(), size));
        let edges = (0..=BINS)
            .map(|b| {
                let a = -PI + b as f64 * WIDTH;
                Point::new(a.cos(), a.sin())
            })
            .collect();
        Self {
            grid,
            seen: vec![0; index.map().grown_obstacles().len()],
            search: 0,
            far: vec![f64::INFINITY; BINS],
            limit: vec![f64::INFINITY; BINS],
            edges,
        }
    }

    /// Fills `out` with the indices of the nodes the free point `p` may see, ascending:
    /// every node `q` whose move from `p` the collision test accepts is among them (`p`
    /// itself too, when it is a node).
    pub(crate) fn candidates(
        &mut self,
        index: &ObstacleIndex<'_>,
        nodes: &[Point],
        p: Point,
        out: &mut Vec<usize>,
    ) {
        out.clear();
        let Some(size) = self.grid.as_ref().map(|g| g.size) else {
            out.extend(0..nodes.len());
            return;
        };
        let reach = self.limits(index, p, size);
        // Within every sector's limit, no angle is needed.
        let everywhere = self.limit.iter().copied().fold(f64::INFINITY, f64::min);
        let may_see = |q: Point| {
            let d = q - p;
            let dist = p.dist(q);
            dist <= everywhere || dist <= self.limit[bin(fast_atan2(d.y, d.x))]
        };
        match &self.grid {
            Some(grid)
                if reach.is_finite()
                    && (2.0 * reach / size).powi(2) < (grid.cols * grid.rows) as f64 =>
            {
                grid.around(p, reach, |i| {
                    if may_see(nodes[i]) {
                        out.push(i);
                    }
                });
                out.sort_unstable();
            }
            _ => out.extend((0..nodes.len()).filter(|&i| may_see(nodes[i]))),
        }
    }

    /// Whether an obstacle in the bucket `square` may lower the limit of a sector it
    /// meets, seen from `p`: roughly, as a wrong answer costs only time (a bucket skipped
    /// leaves limits higher, which is always safe).
    fn may_lower(&self, p: Point, square: &Rect, size: f64) -> bool {
        let centre = Point::new(
            0.5 * (square.min.x + square.max.x),
            0.5 * (square.min.y + square.max.y),
        );
        let d = centre - p;
        let dist = p.dist(centre);
        let half = (0.75 * size / dist).min(PI) + WIDTH;
        let near = dist - 0.75 * size;
        let angle = fast_atan2(d.y, d.x) + PI;
        let a = ((angle - half) / WIDTH).floor() as i64;
        let z = ((angle + half) / WIDTH).ceil() as i64;
        (a..z).any(|b| self.far[b.rem_euclid(BINS as i64) as usize] > near)
    }

    /// Computes `far` and `limit` for `p`; returns the largest limit.
    fn limits(&mut self, index: &ObstacleIndex<'_>, p: Point, size: f64) -> f64 {
        let bounds = index.map().bounds();
        for b in 0..BINS {
            let (lo, hi) = (self.edges[b], self.edges[b + 1]);
            let mut d = exit(&bounds, p, lo).max(exit(&bounds, p, hi));
            for c in bounds.corners() {
                if in_cone(c - p, lo, hi) {
                    d = d.max(p.dist(c));
                }
            }
            self.far[b] = padded(d);
        }
        self.search = self.search.wrapping_add(1);
        if self.search == 0 {
            self.seen.fill(0);
            self.search = 1;
        }
        let grown = index.map().grown_obstacles();
        let mut reach = self.far.iter().copied().fold(0.0, f64::max);
        for ring in 0.. {
            if ring >= 1 && (ring - 1) as f64 * size > reach {
                break;
            }
            let Some(buckets) = index.ring(p, ring) else {
                break;
            };
            for (square, items) in buckets {
                if ring >= 2 && !self.may_lower(p, &square, size) {
                    continue;
                }
                for &k in items {
                    let k = k as usize;
                    if self.seen[k] != self.search {
                        self.seen[k] = self.search;
                        hide(&mut self.far, &self.edges, p, &grown[k]);
                    }
                }
            }
            reach = self.far.iter().copied().fold(0.0, f64::max);
        }
        for b in 0..BINS {
            let prev = self.far[(b + BINS - 1) % BINS];
            let next = self.far[(b + 1) % BINS];
            self.limit[b] = self.far[b].max(prev).max(next);
        }
        self.limit.iter().copied().fold(0.0, f64::max)
    }
}

/// `atan2(y, x)` to within 2e-5 radians (a minimax polynomial for atan on [0, 1]), for
/// sector lookups, where each sector's limit is its neighbours' too (`limit`): an
/// angle off by less than a sector finds a limit at least as high.
fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let (r, swap) = if ay > ax {
        (ax / ay, true)
    } else {
        (ay / ax, false)
    };
    let r2 = r * r;
    let mut a = r
        * (0.999_977_26
            + r2 * (-0.332_623_47
                + r2 * (0.193_543_46
                    + r2 * (-0.116_432_87 + r2 * (0.052_653_32 + r2 * -0.011_721_20)))));
    if swap {
        a = 0.5 * PI - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// The sector of the angle `a` (radians, in [-pi, pi]).
fn bin(a: f64) -> usize {
    (((a + PI) / WIDTH).floor().max(0.0) as usize).min(BINS - 1)
}

/// A distance with a margin for rounding.
fn padded(d: f64) -> f64 {
    d * (1.0 + 1e-9) + 1e-9
}

/// Whether the direction `d` lies in the closed cone from the unit vector `lo`
/// counter-clockwise to `hi` (less than a half turn apart), with a margin for rounding.
fn in_cone(d: Point, lo: Point, hi: Point) -> bool {
    let cross = |a: Point, b: Point| a.x * b.y - a.y * b.x;
    let tol = 1e-9 * (d.x.abs() + d.y.abs());
    cross(lo, d) >= -tol && cross(d, hi) >= -tol
}

/// How far the ray from `p` along the unit vector `u` goes before it leaves `r`, for a
/// ray that starts inside `r` (closed) or crosses its interior.
fn exit(r: &Rect, p: Point, u: Point) -> f64 {
    let axis = |lo: f64, hi: f64, v: f64, du: f64| {
        if du > 0.0 {
            (hi - v) / du
        } else if du < 0.0 {
            (lo - v) / du
        } else {
            f64::INFINITY
        }
    };
    axis(r.min.x, r.max.x, p.x, u.x)
        .min(axis(r.min.y, r.max.y, p.y, u.y))
        .max(0.0)
}

/// The angular span of the rectangle `r` seen from `p` (outside its interior): where it
/// starts, counted from the angle -pi (so perhaps below 0 or above 2 pi), and its width
/// (at most pi). None when `p` lies inside `r`.
fn span(p: Point, r: &Rect) -> Option<(f64, f64)> {
    let centre = Point::new(0.5 * (r.min.x + r.max.x), 0.5 * (r.min.y + r.max.y));
    let towards = (centre - p).y.atan2((centre - p).x);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in r.corners() {
        let d = c - p;
        if d.x == 0.0 && d.y == 0.0 {
            continue; // p is this corner: the span is the other three's
        }
        let mut o = d.y.atan2(d.x) - towards;
        if o > PI {
            o -= 2.0 * PI;
        } else if o < -PI {
            o += 2.0 * PI;
        }
        lo = lo.min(o);
        hi = hi.max(o);
    }
    (lo <= hi && hi - lo <= PI + 1e-12).then_some((towards + lo + PI, hi - lo))
}

/// Lowers `far` in every sector the grown obstacle `r` hides from `p` (module docs).
fn hide(far: &mut [f64], edges: &[Point], p: Point, r: &Rect) {
    let corners = r.corners();
    let Some((u0, width)) = span(p, r) else {
        return; // p inside r, which a free point never is: hide nothing
    };
    let first = ((u0 + ANGLE_MARGIN) / WIDTH).ceil() as i64;
    let end = ((u0 + width - ANGLE_MARGIN) / WIDTH).floor() as i64;
    for b in first..end {
        let s = b.rem_euclid(BINS as i64) as usize;
        let (e0, e1) = (edges[s], edges[s + 1]);
        let mut d = exit(r, p, e0).max(exit(r, p, e1));
        for c in corners {
            if in_cone(c - p, e0, e1) {
                d = d.max(p.dist(c));
            }
        }
        far[s] = far[s].min(padded(d));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::Map;

    #[test]
    fn the_fast_angle_is_within_a_fiftieth_of_a_sector() {
        for i in 0..20_000 {
            let a = -PI + 2.0 * PI * f64::from(i) / 20_000.0;
            for r in [1e-3, 1.0, 300.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                let err = (fast_atan2(y, x) - y.atan2(x)).abs();
                let err = err.min(2.0 * PI - err);
                assert!(err < WIDTH / 50.0, "{a}: {err}");
            }
        }
        assert_eq!(fast_atan2(0.0, 0.0), 0.0);
    }

    /// Checks, from every corner of `map` and from the free ones of `extra`, that no
    /// corner the collision test lets a straight move reach is left out of the
    /// candidates, and that they come in order; returns how many were left out in all.
    fn check_no_visible_node_is_left_out(map: &Map, extra: &[Point]) -> usize {
        let index = ObstacleIndex::new(map);
        let nodes: Vec<Point> = map
            .grown_obstacles()
            .iter()
            .flat_map(|g| g.corners())
            .filter(|&c| map.point_free(c))
            .collect();
        let mut sight = Sight::new(&index, &nodes);
        let mut out = Vec::new();
        let mut pruned = 0;
        let from = nodes.iter().chain(extra).copied();
        for p in from.filter(|&p| map.point_free(p)) {
            sight.candidates(&index, &nodes, p, &mut out);
            assert!(out.windows(2).all(|w| w[0] < w[1]), "ascending");
            for (j, &q) in nodes.iter().enumerate() {
                if map.segment_free(p, q) {
                    assert!(out.binary_search(&j).is_ok(), "{p:?} sees {q:?}");
                }
            }
            pruned += nodes.len() - out.len();
        }
        pruned
    }

    /// Random grids (about a fifth blocked) at radius 0 and 0.25: from random free points
    /// and from every corner, no node the collision test lets a straight move reach is
    /// left out of the candidates.
    #[test]
    fn no_visible_node_is_left_out() {
        let mut checked = 0;
        for (seed, _, map) in crate::testing::hashed_grids(48, 40, 20, 4) {
            assert!(ObstacleIndex::new(&map).bucket_size().is_some());
            let extra: Vec<Point> = (0..60)
                .map(|i| {
                    let f = |k: u64| ((seed * 131 + i * 17 + k) % 997) as f64 / 997.0;
                    Point::new(48.0 * f(1), 40.0 * f(500))
                })
                .collect();
            assert!(
                check_no_visible_node_is_left_out(&map, &extra) > 0,
                "the bound prunes"
            );
            checked += 1;
        }
        assert!(checked >= 6, "{checked} maps");
    }

    /// Rectangles anywhere (on the 0.25 lattice half the time, where grown edges touch and
    /// corners meet), overlapping or not, 32 to 90 of them: the same check.
    mod random_rectangles {
        use super::*;
        use proptest::prelude::*;
        use rlpath_map::{Map, MapSpec, ObstacleSpec};

        fn coord(hi: f64) -> impl Strategy<Value = f64> {
            prop_oneof![
                (0..=(hi * 4.0) as u32).prop_map(|k| f64::from(k) * 0.25),
                0.0..hi
            ]
        }

        fn obstacle() -> impl Strategy<Value = ObstacleSpec> {
            (coord(29.0), coord(29.0), coord(4.0), coord(4.0)).prop_map(|(x, y, w, h)| {
                ObstacleSpec {
                    min: [x, y],
                    max: [(x + w + 0.1).min(30.0), (y + h + 0.1).min(30.0)],
                }
            })
        }

        proptest! {
            // About 4 s in the test profile; no failure file (a failure prints its input).
            #![proptest_config(ProptestConfig {
                cases: 64,
                failure_persistence: None,
                ..ProptestConfig::default()
            })]

            #[test]
            fn no_visible_node_is_left_out(
                obstacles in prop::collection::vec(obstacle(), 32..90),
                robot_radius in prop_oneof![Just(0.0), Just(0.25), 0.0..0.5f64],
                points in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 20),
                clustered in any::<bool>(),
            ) {
                // The start and goal play no part; obstacles over them are left out.
                let (start, goal) = ([0.6, 0.6], [29.4, 29.4]);
                let r = robot_radius;
                let over = |o: &ObstacleSpec, p: [f64; 2]| {
                    (0..2).all(|k| o.min[k] - r <= p[k] && p[k] <= o.max[k] + r)
                };
                let mut obstacles = obstacles;
                if clustered {
                    // All in the middle third of the world: the buckets cover only that,
                    // and points outside them look in from afar.
                    for o in &mut obstacles {
                        for k in 0..2 {
                            o.min[k] = 10.0 + o.min[k] / 3.0;
                            o.max[k] = 10.0 + o.max[k] / 3.0;
                        }
                    }
                }
                obstacles.retain(|o| !over(o, start) && !over(o, goal));
                let spec = MapSpec {
                    name: "rects".into(),
                    width: 30.0,
                    height: 30.0,
                    robot_radius,
                    start,
                    goal,
                    goal_tolerance: 0.5,
                    obstacles,
                    movers: Vec::new(),
                };
                let Ok(map) = Map::new(spec) else {
                    return Ok(());
                };
                prop_assume!(ObstacleIndex::new(&map).bucket_size().is_some());
                let extra: Vec<Point> = points.iter().map(|&(x, y)| Point::new(x, y)).collect();
                check_no_visible_node_is_left_out(&map, &extra);
            }
        }
    }
}
