//! [`GridAstar`]: A* on an 8-connected grid laid over the shrunk world.
//!
//! Grid nodes sit at `bounds.min + (i, j) * resolution` (clamped into the bounds). A node
//! may be used iff [`Map::point_free`] holds, and a move between neighbouring nodes iff
//! [`Map::segment_free`] holds: the environment's own swept-segment test, so a diagonal
//! move can never cut the corner of an obstacle. Steps cost their Euclidean length.
//!
//! The real start is joined to the nearest grid nodes it sees (a free straight segment),
//! searched ring by ring around its cell, and likewise the goal, so a plan is
//! `start, grid nodes..., goal` and the whole polyline is collision-free. Runs of grid
//! nodes in one direction are merged into single segments.
//!
//! The heuristic is the octile distance to the goal, lowered by the largest amount the
//! octile distance overestimates the straight last leg from a goal-joined node to the goal
//! (and never below the Euclidean distance), so it stays admissible and the search returns
//! a shortest path on this graph.

use pathfinding::prelude::astar;
use rlpath_map::{Map, Point};
use std::collections::HashMap;
use std::f64::consts::SQRT_2;

use crate::cost::Cost;
use crate::error::Error;
use crate::index::ObstacleIndex;
use crate::plan::{Plan, Planner};

/// The largest grid [`GridAstar`] builds; a finer resolution is an
/// [`InvalidConfig`](crate::ErrorKind::InvalidConfig) error rather than a memory blow-up.
pub const MAX_GRID_CELLS: usize = 25_000_000;

/// A* on an 8-connected occupancy grid. See the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridAstar {
    /// Distance between neighbouring grid nodes in world units. Must be finite, positive
    /// and coarse enough that the grid has at most [`MAX_GRID_CELLS`] nodes.
    /// Default [`GridAstar::DEFAULT_RESOLUTION`].
    pub resolution: f64,
}

impl GridAstar {
    /// The planner's name.
    pub const NAME: &'static str = "grid-astar";
    /// The default resolution, 0.1 world units (a 196 x 196 grid on the paper's maps).
    pub const DEFAULT_RESOLUTION: f64 = 0.1;

    /// A grid A* planner with this resolution (checked when planning).
    pub fn new(resolution: f64) -> Self {
        Self { resolution }
    }
}

impl Default for GridAstar {
    fn default() -> Self {
        Self::new(Self::DEFAULT_RESOLUTION)
    }
}

impl Planner for GridAstar {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// Plans on the grid. [`Plan::expanded`] counts the nodes A* expanded.
    ///
    /// # Errors
    /// [`InvalidConfig`](crate::ErrorKind::InvalidConfig) for an unusable resolution;
    /// [`NoPath`](crate::ErrorKind::NoPath) when the grid has no path (which, on maps
    /// with passages narrower than the resolution, does not prove the goal unreachable).
    fn plan(&self, map: &Map) -> Result<Plan, Error> {
        let grid = Grid::new(map, self.resolution)?;
        grid.plan()
    }
}

/// The grid over one map.
struct Grid<'m> {
    map: &'m Map,
    /// The collision test of every move: exactly [`Map::segment_free`], through buckets
    /// of the obstacles on maps with many of them.
    index: ObstacleIndex<'m>,
    origin: Point,
    max: Point,
    res: f64,
    nx: usize,
    ny: usize,
}

/// The eight neighbour offsets.
const MOVES: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

impl<'m> Grid<'m> {
    fn new(map: &'m Map, res: f64) -> Result<Self, Error> {
        if !(res.is_finite() && res > 0.0) {
            return Err(Error::invalid_config(
                "resolution",
                format!("expected a finite positive number, found {res}"),
            ));
        }
        let bounds = map.bounds();
        let count = |extent: f64| {
            let steps = extent / res;
            // Absorb rounding (19.5 / 0.1 = 194.99999999999997) so the far border is a node.
            (steps + steps * 1e-12).floor() + 1.0
        };
        let (nx, ny) = (count(bounds.width()), count(bounds.height()));
        let cells = nx * ny;
        // `cells` is finite here (`res` is finite and positive, the bounds are finite)
        // unless `extent / res` overflowed to infinity, which fails the test too.
        if !cells.is_finite() || cells > MAX_GRID_CELLS as f64 {
            return Err(Error::invalid_config(
                "resolution",
                format!(
                    "{res} gives a {nx} x {ny} grid over the {} x {} free world, \
                     more than {MAX_GRID_CELLS} nodes",
                    bounds.width(),
                    bounds.height()
                ),
            ));
        }
        Ok(Self {
            map,
            index: ObstacleIndex::new(map),
            origin: bounds.min,
            max: bounds.max,
            res,
            // Both are in [1, MAX_GRID_CELLS] and integral: the casts are exact.
            nx: nx as usize,
            ny: ny as usize,
        })
    }

    fn len(&self) -> usize {
        self.nx * self.ny
    }

    fn cell(&self, id: usize) -> (i64, i64) {
        ((id % self.nx) as i64, (id / self.nx) as i64)
    }

    fn id(&self, i: i64, j: i64) -> Option<usize> {
        let inside = (0..self.nx as i64).contains(&i) && (0..self.ny as i64).contains(&j);
        inside.then(|| j as usize * self.nx + i as usize)
    }

    fn point(&self, id: usize) -> Point {
        let (i, j) = self.cell(id);
        Point::new(
            (self.origin.x + i as f64 * self.res).min(self.max.x),
            (self.origin.y + j as f64 * self.res).min(self.max.y),
        )
    }

    /// Free neighbour moves out of node `id`.
    fn neighbours(&self, id: usize) -> impl Iterator<Item = (usize, Cost)> + '_ {
        let (i, j) = self.cell(id);
        let p = self.point(id);
        MOVES.iter().filter_map(move |&(di, dj)| {
            let n = self.id(i + di, j + dj)?;
            let q = self.point(n);
            self.index.segment_free(p, q).then(|| (n, Cost(p.dist(q))))
        })
    }

    /// Grid nodes joined to `p` by a free segment, with the segment's length: every such
    /// node in the first ring of cells around `p` that has one, and in the ring after it.
    /// Empty when `p` sees no node at all.
    fn links(&self, p: Point) -> Vec<(usize, f64)> {
        let cell = |v: f64, o: f64, n: usize| {
            ((v - o) / self.res).floor().clamp(0.0, n as f64 - 1.0) as i64
        };
        let (ci, cj) = (
            cell(p.x, self.origin.x, self.nx),
            cell(p.y, self.origin.y, self.ny),
        );
        let mut found = Vec::new();
        let mut last_ring = None;
        for k in 0.. {
            for (i, j) in ring(ci, cj, k) {
                if let Some(id) = self.id(i, j) {
                    let q = self.point(id);
                    if self.index.segment_free(p, q) {
                        found.push((id, p.dist(q)));
                    }
                }
            }
            if last_ring.is_none() && !found.is_empty() {
                last_ring = Some(k + 1);
            }
            let covers_grid = ci - k <= 0
                && cj - k <= 0
                && ci + 1 + k >= self.nx as i64 - 1
                && cj + 1 + k >= self.ny as i64 - 1;
            if last_ring == Some(k) || covers_grid {
                break;
            }
        }
        found
    }

    fn plan(&self) -> Result<Plan, Error> {
        let map = self.map;
        let (start, goal) = (map.start(), map.goal());
        let no_path = || Error::no_path(GridAstar::NAME);
        let start_links = self.links(start);
        let goal_links: HashMap<usize, f64> = self.links(goal).into_iter().collect();
        if start_links.is_empty() || goal_links.is_empty() {
            return Err(no_path());
        }
        let octile = |p: Point| {
            let (dx, dy) = ((goal.x - p.x).abs(), (goal.y - p.y).abs());
            dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy)
        };
        let slack = goal_links
            .iter()
            .map(|(&id, &d)| octile(self.point(id)) - d)
            .fold(0.0, f64::max);
        let (start_id, goal_id) = (self.len(), self.len() + 1);
        let mut expanded = 0usize;
        let found = astar(
            &start_id,
            |&id: &usize| {
                expanded += 1;
                let mut next: Vec<(usize, Cost)> = Vec::with_capacity(9);
                if id == start_id {
                    next.extend(start_links.iter().map(|&(n, d)| (n, Cost(d))));
                } else if id < self.len() {
                    next.extend(self.neighbours(id));
                    if let Some(&d) = goal_links.get(&id) {
                        next.push((goal_id, Cost(d)));
                    }
                }
                next
            },
            |&id: &usize| {
                if id < self.len() {
                    let p = self.point(id);
                    Cost(p.dist(goal).max(octile(p) - slack))
                } else {
                    Cost(0.0)
                }
            },
            |&id: &usize| id == goal_id,
        );
        let (path, _) = found.ok_or_else(no_path)?;
        let cells = path.get(1..path.len().saturating_sub(1)).unwrap_or(&[]);
        let waypoints = self.waypoints(cells);
        Ok(Plan::new(GridAstar::NAME, waypoints, expanded))
    }

    /// `start, cells..., goal` with straight runs merged (see [`merge_collinear`]).
    fn waypoints(&self, cells: &[usize]) -> Vec<Point> {
        let map = self.map;
        let points: Vec<Point> = std::iter::once(map.start())
            .chain(cells.iter().map(|&id| self.point(id)))
            .chain(std::iter::once(map.goal()))
            .collect();
        merge_collinear(map, &points)
    }
}

/// `points` without repeated points and without the middle point of any three that go on
/// in one direction (to within 1e-9 rad), as long as the merged segment still passes
/// [`Map::segment_free`]. The first and last points are kept, so the polyline's ends,
/// its collision-freedom and (up to rounding) its length are unchanged.
fn merge_collinear(map: &Map, points: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if out.last() == Some(&p) {
            continue;
        }
        if let [.., a, b] = out[..] {
            let (u, v) = (b - a, p - b);
            let cross = u.x * v.y - u.y * v.x;
            let dot = u.x * v.x + u.y * v.y;
            if dot > 0.0 && cross.abs() <= 1e-9 * u.norm() * v.norm() && map.segment_free(a, p) {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

/// The cells at Chebyshev distance `k` from the 2 x 2 block of nodes around a point whose
/// cell is `(ci, cj)`; for `k = 0` the block itself. May include cells outside the grid.
fn ring(ci: i64, cj: i64, k: i64) -> impl Iterator<Item = (i64, i64)> {
    let (i0, i1, j0, j1) = (ci - k, ci + 1 + k, cj - k, cj + 1 + k);
    let rows = [j0, j1]
        .into_iter()
        .flat_map(move |j| (i0..=i1).map(move |i| (i, j)));
    let cols = [i0, i1]
        .into_iter()
        .flat_map(move |i| (j0 + 1..j1).map(move |j| (i, j)));
    rows.chain(cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::exact_shortest_path;
    use crate::testing::{bundled, corner_gap, map10, WALL};
    use crate::ErrorKind;

    #[test]
    fn bundled_maps_within_ten_percent_of_exact() {
        for name in ["map1", "map2"] {
            let map = bundled(name);
            let exact = exact_shortest_path(&map).unwrap().length;
            let plan = GridAstar::default().plan(&map).unwrap();
            assert!(plan.is_valid_on(&map), "{name}: {plan:?}");
            assert!(
                plan.length >= exact - 1e-9,
                "{name}: {} < {exact}",
                plan.length
            );
            assert!(
                plan.length <= 1.1 * exact,
                "{name}: {} vs {exact}",
                plan.length
            );
            assert_eq!(plan.planner, "grid-astar");
        }
    }

    #[test]
    fn straight_runs_are_merged() {
        // Start and goal on one grid row with nothing between: one segment.
        let map = map10(&[], [1.25, 1.25], [8.75, 1.25]);
        let plan = GridAstar::new(0.5).plan(&map).unwrap();
        assert_eq!(plan.waypoints, vec![map.start(), map.goal()]);
        assert_eq!(plan.length, 7.5);
    }

    #[test]
    fn off_grid_start_and_goal_are_joined() {
        let map = map10(&[[4.0, 0.0, 5.0, 8.0]], [1.03, 1.07], [8.91, 1.13]);
        let plan = GridAstar::new(0.25).plan(&map).unwrap();
        assert!(plan.is_valid_on(&map), "{plan:?}");
        let exact = exact_shortest_path(&map).unwrap().length;
        assert!(plan.length >= exact && plan.length < 1.1 * exact);
        // Merging left only the bends: no three consecutive points on one line.
        assert!(plan.waypoints.len() < 12, "{:?}", plan.waypoints);
        for w in plan.waypoints.windows(3) {
            let (u, v) = (w[1] - w[0], w[2] - w[1]);
            assert!((u.x * v.y - u.y * v.x).abs() > 1e-9, "{w:?}");
        }
    }

    #[test]
    fn wall_across_the_world_gives_no_path() {
        let map = map10(&[WALL], [1.0, 1.0], [9.0, 9.0]);
        let e = GridAstar::default().plan(&map).unwrap_err();
        assert_eq!(
            *e.kind(),
            ErrorKind::NoPath {
                planner: "grid-astar"
            }
        );
    }

    #[test]
    fn zero_width_corner_gap_on_the_grid_is_passed() {
        // The touching corner (4.75, 4.75) is the grid node (18, 18) at resolution 0.25,
        // computed exactly: the grid path goes through it like the environment allows.
        let map = corner_gap(0.0, [1.0, 8.0], [8.0, 1.0]);
        let plan = GridAstar::new(0.25).plan(&map).unwrap();
        assert!(plan.is_valid_on(&map));
        assert!(plan.waypoints.contains(&Point::new(4.75, 4.75)));
        let exact = exact_shortest_path(&map).unwrap().length;
        assert!(plan.length >= exact && plan.length < 1.1 * exact);
    }

    #[test]
    fn closed_corner_gap_gives_no_path() {
        let map = corner_gap(0.01, [1.0, 8.0], [8.0, 1.0]);
        assert!(GridAstar::new(0.25).plan(&map).unwrap_err().is_no_path());
    }

    #[test]
    fn invalid_resolutions_are_errors() {
        let map = map10(&[], [1.0, 1.0], [9.0, 9.0]);
        for res in [
            0.0,
            -0.1,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-4,
            1e-300,
            f64::MIN_POSITIVE,
        ] {
            let e = GridAstar::new(res).plan(&map).unwrap_err();
            assert!(
                matches!(
                    e.kind(),
                    ErrorKind::InvalidConfig {
                        field: "resolution",
                        ..
                    }
                ),
                "{res}: {e}"
            );
        }
    }

    #[test]
    fn largest_allowed_grid_is_accepted_without_planning() {
        let map = map10(&[], [1.0, 1.0], [9.0, 9.0]);
        // 9.5 / 0.002 + 1 = 4751 nodes a side: 22.6 million, just under the cap.
        assert!(Grid::new(&map, 0.002).is_ok());
        assert!(Grid::new(&map, 0.0019).is_err());
    }

    #[test]
    fn resolution_coarser_than_the_world_still_plans() {
        let map = map10(&[], [1.0, 1.0], [9.0, 9.0]);
        let plan = GridAstar::new(100.0).plan(&map).unwrap();
        assert!(plan.is_valid_on(&map));
    }

    #[test]
    fn far_border_is_a_grid_node() {
        let map = bundled("map1");
        let grid = Grid::new(&map, 0.1).unwrap();
        assert_eq!((grid.nx, grid.ny), (196, 196));
        assert_eq!(grid.point(grid.len() - 1), Point::new(19.75, 19.75));
    }

    #[test]
    fn merge_keeps_bends_and_ends() {
        let map = map10(&[], [1.0, 1.0], [9.0, 9.0]);
        let p = Point::new;
        let pts = [
            p(1.0, 1.0),
            p(1.0, 1.0),
            p(2.0, 1.0),
            p(3.0, 1.0),
            p(3.0, 2.0),
            p(9.0, 9.0),
        ];
        let want = vec![p(1.0, 1.0), p(3.0, 1.0), p(3.0, 2.0), p(9.0, 9.0)];
        assert_eq!(merge_collinear(&map, &pts), want);
        // Going back along the same line is not merged.
        let back = [p(1.0, 1.0), p(3.0, 1.0), p(2.0, 1.0)];
        assert_eq!(merge_collinear(&map, &back).len(), 3);
    }

    #[test]
    fn ring_visits_each_cell_once() {
        let mut cells: Vec<_> = (0..3).flat_map(|k| ring(5, 5, k)).collect();
        let n = cells.len();
        cells.sort_unstable();
        cells.dedup();
        assert_eq!(cells.len(), n);
        assert_eq!(n, 36);
    }
}
