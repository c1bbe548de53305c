//! [`SensedPlan`]: subgoals for a map that is not known in advance (`--subgoals sensed`).
//!
//! The robot builds its own occupancy grid from a range scan at every step and plans on
//! it, taking what it has not seen as free (the "freespace assumption" of navigation in
//! unknown terrain: Koenig & Likhachev's D* Lite, 2002; Stentz's D*, 1994). The policy is
//! given a carrot `lookahead` ahead on that plan, as with `exact` and `astar`, but the plan
//! knows nothing of the map beyond what the scans have shown: it leads into a dead end
//! until the scans show the end, and is planned again then.
//!
//! - **The scan**: [`SCAN_RAYS`] rays, evenly spaced from angle 0, of the policy's own range
//!   (`observation.max_range`; [`SENSED_RANGE`] for a policy without readings), against the static obstacles grown by the robot's clearance
//!   and the world's border (the same free distances as the policy's readings: the
//!   configuration space of the robot's centre). Movers are the policy's and the shield's
//!   concern, as they are under `exact` and `astar`.
//! - **The grid**: cells of [`SENSED_RESOLUTION`] over the shrunk world (wider where that
//!   would make more than [`MAX_SENSED_CELLS`]). A cell is blocked
//!   once a ray has ended in it (the point just beyond the reading, on the obstacle's
//!   side), and so is every cell on the segment between the ends of two neighbouring rays
//!   that lie within [`JOIN_DISTANCE`] of each other (a wall seen from afar is a row of
//!   points; joined, it has no holes between them). Cells stay blocked: the obstacles
//!   the scan sees do not move.
//! - **The plan**: A* over the cells (8-connected, steps of length `res` and `res sqrt 2`,
//!   no corner cutting, the octile heuristic), from the robot's cell to the goal's (both
//!   usable whatever the scan says), its ends replaced by the robot's place and the goal.
//!   A step into a cell within [`SENSED_MARGIN`] of a blocked one costs [`NEAR_COST`]
//!   times as much (the heuristic stays admissible), so the plan keeps clear of walls
//!   where there is room and still goes through a narrow door.
//!   The plan is then cut straight wherever the grid allows: from each kept point to the
//!   last of the following points it reaches through cells that are free and clear of
//!   the margin (or on the plan), passing between two cells only where both are free, so
//!   the robot is not led along the 8-connected grid's 45-degree zigzags (post-smoothing
//!   of a grid path, as any-angle planners do; the cells crossed count as on the plan).
//!   It is planned again when a newly blocked cell lies on what remains of it, when the
//!   robot has strayed more than [`STRAY_DISTANCE`] from it, or on request (a standstill
//!   under the shield). With no way on the grid (every way closed by what was seen) the
//!   carrot is the goal itself.
//! - **The carrot**: the point `lookahead` along the plan from the robot's progress on it
//!   (the nearest plan point among the next stretch, never going back), or the goal once
//!   that is nearer along the plan.

use rlpath_map::{GridMap, Map, Point, Rect};

use rlpath_planners::CellSearch;

use super::grid_line::GridLine;
use super::subgoals::{along, densify, progress_from};

/// The scan's range for a policy without range readings.
pub const SENSED_RANGE: f64 = 5.0;
/// Rays of the mapping scan (one per degree, as a planar lidar's).
pub const SCAN_RAYS: usize = 360;
/// Side of a cell of the sensed grid, in world units (a door 0.8 wide leaves a robot of
/// radius 0.25 a band of 0.3 for its centre: at least two cells).
pub const SENSED_RESOLUTION: f64 = 0.1;
/// The most cells of a sensed grid: on a world larger than this many cells of
/// [`SENSED_RESOLUTION`] the cells are as much wider as it takes (a 1,024 x 1,024 game map:
/// cells of 0.52; den312d, 65 x 81, keeps 0.1). About 22 bytes a cell.
pub const MAX_SENSED_CELLS: usize = 4_000_000;
/// Ends of neighbouring rays at most this far apart are joined into a wall.
pub const JOIN_DISTANCE: f64 = 0.2;
/// Clearance the plan keeps from what the scans have seen where it can, in world units
/// (as [`super::SUBGOAL_MARGIN`] for the known map's plans).
pub const SENSED_MARGIN: f64 = 0.15;
/// A step into a cell within [`SENSED_MARGIN`] of a blocked one costs this many times its
/// length: narrow passages stay open, wide ones are crossed in their middle.
pub const NEAR_COST: f64 = 3.0;
/// The plan is made again when the robot is farther than this from it.
pub const STRAY_DISTANCE: f64 = 1.0;

/// The sensed grid, the plan on it and the robot's progress along it. See the
/// [module docs](self).
pub(super) struct SensedPlan {
    grid: SensedGrid,
    /// Cells within [`SENSED_MARGIN`] of a blocked one: usable, at [`NEAR_COST`] times
    /// the length.
    near: Vec<bool>,
    /// Cell offsets `(di, dj)` within the margin.
    ring: Vec<(i64, i64)>,
    dirs: Vec<Point>,
    range: f64,
    readings: Vec<f64>,
    /// Where each ray of the last scan ended, if it hit something within the range.
    ends: Vec<Option<Point>>,
    /// The plan, robot's place (when planned) to goal; empty when there is none.
    path: Vec<Point>,
    /// The cells of the plan, marked with `plan_id` in `on_path`.
    on_path: Vec<u32>,
    plan_id: u32,
    progress: usize,
    /// A newly blocked cell lies on the plan, or there has been no plan yet.
    stale: bool,
    search: CellSearch,
}

impl SensedPlan {
    /// An empty grid over `map`'s shrunk world, scanning to `range`.
    pub(super) fn new(map: &Map, range: f64) -> Self {
        let b = map.bounds();
        // Coarser on worlds so large that cells of SENSED_RESOLUTION would pass the cap.
        let area = (b.max.x - b.min.x) * (b.max.y - b.min.y);
        let res = SENSED_RESOLUTION.max((area / MAX_SENSED_CELLS as f64).sqrt());
        let nx = (((b.max.x - b.min.x) / res).ceil() as usize).max(1);
        let ny = (((b.max.y - b.min.y) / res).ceil() as usize).max(1);
        let dirs = (0..SCAN_RAYS)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / SCAN_RAYS as f64;
                Point::new(a.cos(), a.sin())
            })
            .collect();
        let margin = SENSED_MARGIN;
        let k = (margin / res).ceil() as i64;
        let ring = (-k..=k)
            .flat_map(|di| (-k..=k).map(move |dj| (di, dj)))
            .filter(|&(di, dj)| {
                (di, dj) != (0, 0) && ((di * di + dj * dj) as f64).sqrt() * res <= margin + 1e-9
            })
            .collect();
        Self {
            grid: SensedGrid {
                origin: b.min,
                res,
                nx,
                ny,
                blocked: vec![false; nx * ny],
            },
            near: vec![false; nx * ny],
            ring,
            dirs,
            range,
            readings: vec![0.0; SCAN_RAYS],
            ends: vec![None; SCAN_RAYS],
            path: Vec::new(),
            on_path: vec![0; nx * ny],
            plan_id: 0,
            progress: 0,
            stale: true,
            search: CellSearch::new(nx * ny),
        }
    }

    fn block(&mut self, p: Point) {
        let c = self.grid.cell(p);
        if !self.grid.blocked[c] {
            self.grid.blocked[c] = true;
            if self.on_path[c] == self.plan_id && !self.path.is_empty() {
                self.stale = true;
            }
            let (i, j) = ((c % self.grid.nx) as i64, (c / self.grid.nx) as i64);
            for &(di, dj) in &self.ring {
                let (a, b) = (i + di, j + dj);
                if a >= 0 && b >= 0 && a < self.grid.nx as i64 && b < self.grid.ny as i64 {
                    self.near[b as usize * self.grid.nx + a as usize] = true;
                }
            }
        }
    }

    /// Every cell on the segment `p`-`q`, at steps of a third of a cell.
    fn block_segment(&mut self, p: Point, q: Point) {
        let k = (p.dist(q) / (self.grid.res / 3.0)).ceil().max(1.0) as usize;
        for s in 0..=k {
            let t = s as f64 / k as f64;
            self.block(p + (q - p) * t);
        }
    }

    /// One scan from `p`: the ends of the rays that hit something within the range, and
    /// the walls between neighbouring ends, blocked.
    pub(super) fn sense(&mut self, map: &Map, p: Point) {
        map.ray_distances(p, &self.dirs, self.range, &mut self.readings);
        // A hair beyond the reading: the cell on the obstacle's side of its boundary.
        let eps = 1e-6;
        for ((e, &d), &dir) in self.ends.iter_mut().zip(&self.readings).zip(&self.dirs) {
            *e = (d < self.range).then(|| p + dir * (d + eps));
        }
        for i in 0..SCAN_RAYS {
            if let Some(a) = self.ends[i] {
                self.block(a);
                if let Some(b) = self.ends[(i + 1) % SCAN_RAYS] {
                    if a.dist(b) <= JOIN_DISTANCE {
                        self.block_segment(a, b);
                    }
                }
            }
        }
    }

    /// Asks for a new plan at the next carrot (a standstill).
    pub(super) fn invalidate(&mut self) {
        self.stale = true;
    }

    /// The subgoal for the robot at `p` heading for `goal`, planning again first when the
    /// plan is stale or the robot has strayed from it.
    pub(super) fn carrot(&mut self, p: Point, goal: Point, lookahead: f64) -> Point {
        if !self.stale && !self.path.is_empty() {
            self.progress = progress_from(&self.path, self.progress, p);
            if self.path[self.progress].dist(p) > STRAY_DISTANCE {
                self.stale = true;
            }
        }
        if self.stale {
            self.replan(p, goal);
        }
        if self.path.is_empty() {
            return goal;
        }
        // `lookahead` along the plan from the robot, through the points after its progress.
        along(p, &self.path[self.progress + 1..], lookahead).unwrap_or(goal)
    }

    fn replan(&mut self, p: Point, goal: Point) {
        self.stale = false;
        self.progress = 0;
        self.plan_id = self.plan_id.wrapping_add(1);
        if self.plan_id == 0 {
            self.on_path.iter_mut().for_each(|v| *v = 0);
            self.plan_id = 1;
        }
        self.path.clear();
        let (s, g) = (self.grid.cell(p), self.grid.cell(goal));
        let Some(cells) = self.search.run(
            &self.grid.blocked,
            &self.near,
            NEAR_COST,
            (self.grid.nx, self.grid.ny),
            s,
            g,
            self.grid.res,
        ) else {
            return;
        };
        self.path.push(p);
        for &c in &cells {
            self.on_path[c] = self.plan_id;
        }
        let inner = cells.len().saturating_sub(1);
        for &c in cells.iter().take(inner).skip(1) {
            let q = self.grid.centre(c);
            self.path.push(q);
        }
        self.path.push(goal);
        self.smooth();
    }

    /// Whether every cell the segment `p`-`q` passes through (both sides where it passes
    /// a corner) is free and either clear of the margin or on the plan; with `mark`,
    /// marks them all as on the plan instead.
    fn clear(&mut self, p: Point, q: Point, mark: bool) -> bool {
        let g = &self.grid;
        let line = GridLine::new(g.origin, g.res, (g.nx, g.ny), p, q);
        line.all(|c| {
            if mark {
                self.on_path[c] = self.plan_id;
                true
            } else {
                !(self.grid.blocked[c] || (self.near[c] && self.on_path[c] != self.plan_id))
            }
        })
    }

    /// Straight cuts along the plan where the sensed grid allows them: from each kept
    /// point to the last of the plan's points after it that it reaches through free cells
    /// clear of the margin (or on the plan), one after another (module docs).
    fn smooth(&mut self) {
        if self.path.len() < 3 {
            return;
        }
        let path = std::mem::take(&mut self.path);
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut j = i + 1;
            while j + 1 < path.len() && self.clear(path[i], path[j + 1], false) {
                j += 1;
            }
            self.clear(path[i], path[j], true);
            out.push(path[j]);
            i = j;
        }
        // Points a cell apart again, as the grid path had: the robot's progress is the
        // nearest plan point, and its distance from the plan decides a new one.
        self.path = densify(&out, self.grid.res);
    }

    /// Whether the cell holding `p` has been seen blocked (tests).
    #[cfg(test)]
    pub(super) fn is_blocked(&self, p: Point) -> bool {
        self.grid.is_blocked(p)
    }

    /// What the scans have shown, for the episode's record.
    pub(super) fn into_grid(self) -> SensedGrid {
        self.grid
    }

    /// The current plan (tests).
    #[cfg(test)]
    pub(super) fn path(&self) -> &[Point] {
        &self.path
    }
}

/// The robot's own occupancy grid at the end of an episode under `--subgoals sensed`: the
/// cells its scans showed blocked (see the [module docs](self)), over the world shrunk by
/// the robot's clearance. What `rlpath navigate --plot` draws under the path.
#[derive(Clone, Debug, PartialEq)]
pub struct SensedGrid {
    origin: Point,
    res: f64,
    nx: usize,
    ny: usize,
    blocked: Vec<bool>,
}

impl SensedGrid {
    /// The side of a cell, in world units.
    pub fn resolution(&self) -> f64 {
        self.res
    }

    /// How many cells were seen blocked.
    pub fn blocked_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// Whether the cell holding `p` was seen blocked (a point outside the grid: the
    /// nearest cell's answer).
    pub fn is_blocked(&self, p: Point) -> bool {
        self.blocked[self.cell(p)]
    }

    /// The blocked cells as few rectangles in world coordinates (covering exactly the
    /// blocked cells; the last row and column may pass the shrunk world's edge by less
    /// than a cell).
    pub fn rects(&self) -> Vec<Rect> {
        let grid = GridMap::from_fn("sensed", self.nx, self.ny, |c| {
            !self.blocked[c.y * self.nx + c.x]
        });
        let (o, r) = (self.origin, self.res);
        grid.blocked_rects()
            .into_iter()
            .map(|c| {
                Rect::new(
                    o.x + c.x as f64 * r,
                    o.y + c.y as f64 * r,
                    o.x + (c.x + c.width) as f64 * r,
                    o.y + (c.y + c.height) as f64 * r,
                )
            })
            .collect()
    }

    /// The cell holding `p` (clamped into the grid).
    fn cell(&self, p: Point) -> usize {
        let i = ((p.x - self.origin.x) / self.res).floor().max(0.0) as usize;
        let j = ((p.y - self.origin.y) / self.res).floor().max(0.0) as usize;
        j.min(self.ny - 1) * self.nx + i.min(self.nx - 1)
    }

    fn centre(&self, c: usize) -> Point {
        let (i, j) = (c % self.nx, c / self.nx);
        Point::new(
            self.origin.x + (i as f64 + 0.5) * self.res,
            self.origin.y + (j as f64 + 0.5) * self.res,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall_map() -> Map {
        // A wall across the middle with one door near its right end.
        rlpath_map::parse_map(
            "width = 20\nheight = 20\nstart = [3, 3]\ngoal = [3, 17]\nrobot_radius = 0.25\n\
             [[obstacles]]\nmin = [0, 9.5]\nmax = [16, 10.5]\n\
             [[obstacles]]\nmin = [17, 9.5]\nmax = [20, 10.5]\n",
            None,
        )
        .unwrap()
    }

    #[test]
    fn an_unseen_map_is_planned_as_free() {
        let map = wall_map();
        let mut plan = SensedPlan::new(&map, 5.0);
        // Nothing sensed: the straight way up.
        let c = plan.carrot(map.start(), map.goal(), 1.0);
        assert!(
            (c.x - 3.0).abs() < 0.15 && (c.y - 4.0).abs() < 0.15,
            "{c:?}"
        );
        assert!(plan.path().iter().all(|q| (q.x - 3.0).abs() < 0.1));
    }

    #[test]
    fn a_seen_wall_is_solid_and_its_door_stays_open() {
        let map = wall_map();
        let mut plan = SensedPlan::new(&map, 5.0);
        // From below the wall, near the door: the wall's grown face (y = 9.25) blocked
        // along the scan, the door's band (x in [16.25, 16.75]) not.
        let p = Point::new(14.0, 7.0);
        plan.sense(&map, p);
        for x in [11.0, 12.0, 13.0, 14.0, 15.0, 15.5] {
            assert!(plan.is_blocked(Point::new(x, 9.26)), "wall at x = {x}");
        }
        assert!(!plan.is_blocked(Point::new(16.5, 9.5)), "the door");
        assert!(!plan.is_blocked(Point::new(14.0, 8.0)), "free space");
        // To a goal above the door, the plan goes through it, every step of it on free
        // cells (to the map's goal, above the wall's unseen left part, it would go round
        // there: unseen is free).
        plan.invalidate();
        plan.carrot(p, Point::new(18.0, 17.0), 1.0);
        let path = plan.path();
        assert!(path
            .iter()
            .any(|q| q.y > 9.0 && q.y < 11.0 && q.x > 16.25 && q.x < 16.75));
        assert!(path.iter().skip(1).all(|q| !plan.is_blocked(*q)));
    }

    #[test]
    fn the_plan_is_cut_straight_but_never_between_two_blocked_cells() {
        let map = wall_map();
        let mut plan = SensedPlan::new(&map, 5.0);
        // Nothing seen: a goal off the grid's eight directions is one straight segment
        // away, not a 45-degree run and a straight one.
        let (p, goal) = (Point::new(2.0, 2.0), Point::new(8.0, 5.0));
        plan.carrot(p, goal, 1.0);
        let path = plan.path();
        assert_eq!((path[0], path[path.len() - 1]), (p, goal));
        let along = |q: Point| (q - p).x * (goal - p).y - (q - p).y * (goal - p).x;
        assert!(
            path.iter().all(|&q| along(q).abs() < 1e-9),
            "on the line: {path:?}"
        );
        // Two cells blocked diagonally, touching at one corner, margins out of the way
        // (every cell counted as on the plan): a segment that crosses the seam a hair
        // from that corner clips a blocked cell and is refused; one beside them is not.
        let (o, r) = (plan.grid.origin, plan.grid.res);
        let centre = |i: f64, j: f64| Point::new(o.x + (i + 0.5) * r, o.y + (j + 0.5) * r);
        plan.block(centre(50.0, 50.0));
        plan.block(centre(51.0, 51.0));
        let id = plan.plan_id;
        plan.on_path.fill(id);
        let corner = Point::new(o.x + 51.0 * r, o.y + 51.0 * r) + Point::new(0.002, 0.002);
        // (Points sampled along it a third of a cell apart all miss that blocked sliver.)
        let (a, b) = (
            corner + Point::new(-0.31, 0.31),
            corner + Point::new(0.27, -0.27),
        );
        assert!(!plan.clear(a, b, false), "across the seam");
        assert!(
            plan.clear(centre(40.0, 60.0), centre(60.0, 62.0), false),
            "beside them"
        );
    }

    #[test]
    fn a_plan_that_runs_into_a_newly_seen_wall_is_made_again() {
        let map = wall_map();
        let mut plan = SensedPlan::new(&map, 5.0);
        let p = Point::new(3.0, 3.0);
        plan.sense(&map, p);
        // Nothing within 5 of (3, 3) but the border: the plan goes straight up.
        let first = plan.carrot(p, map.goal(), 1.0);
        assert!((first.x - 3.0).abs() < 0.15, "{first:?}");
        // Up to (3, 7): the wall is seen for 4.46 either side (5 away at the ends), the
        // plan crosses it, and is made again, round the seen part's right end.
        let q = Point::new(3.0, 7.0);
        plan.sense(&map, q);
        plan.carrot(q, map.goal(), 1.0);
        assert!(plan.path().iter().skip(1).all(|r| !plan.is_blocked(*r)));
        assert!(
            plan.path().iter().any(|r| r.x > 7.45),
            "round the seen part of the wall"
        );
    }

    #[test]
    fn the_grid_s_rectangles_cover_exactly_the_blocked_cells() {
        let map = wall_map();
        let mut plan = SensedPlan::new(&map, 5.0);
        plan.sense(&map, Point::new(14.0, 7.0));
        plan.sense(&map, Point::new(3.0, 12.0));
        let grid = plan.into_grid();
        let rects = grid.rects();
        assert!(grid.blocked_count() > 100, "{}", grid.blocked_count());
        assert!(
            rects.len() < grid.blocked_count() / 4,
            "{} rectangles",
            rects.len()
        );
        let mut covered = 0;
        for c in 0..grid.nx * grid.ny {
            let p = grid.centre(c);
            let inside = rects.iter().filter(|r| r.contains_open(p)).count();
            assert_eq!(inside > 0, grid.blocked[c], "cell {c} at {p:?}");
            covered += inside;
        }
        // Disjoint: each blocked cell in one rectangle.
        assert_eq!(covered, grid.blocked_count());
    }

    #[test]
    fn a_huge_world_gets_wider_cells_not_a_huge_grid() {
        let map = rlpath_map::parse_map(
            "width = 2000\nheight = 1000\nstart = [1, 1]\ngoal = [1999, 999]\n",
            None,
        )
        .unwrap();
        let plan = SensedPlan::new(&map, 5.0);
        assert!(plan.grid.nx * plan.grid.ny <= MAX_SENSED_CELLS + plan.grid.nx + plan.grid.ny + 1);
        assert!(plan.grid.res > SENSED_RESOLUTION);
        let small = SensedPlan::new(&wall_map(), 5.0);
        assert_eq!(small.grid.res, SENSED_RESOLUTION);
    }

    #[test]
    fn a_goal_walled_off_by_what_was_seen_gives_the_goal_itself() {
        // The goal in a closed box: once the box is seen there is no way, and the carrot
        // is the goal.
        let map = rlpath_map::parse_map(
            "width = 10\nheight = 10\nstart = [2, 2]\ngoal = [8, 8]\nrobot_radius = 0.1\n\
             [[obstacles]]\nmin = [6, 6]\nmax = [10, 6.5]\n\
             [[obstacles]]\nmin = [6, 6]\nmax = [6.5, 10]\n",
            None,
        )
        .unwrap();
        let mut plan = SensedPlan::new(&map, 8.0);
        plan.sense(&map, Point::new(5.0, 5.0));
        plan.sense(&map, Point::new(8.0, 5.0));
        plan.sense(&map, Point::new(5.0, 8.0));
        assert_eq!(
            plan.carrot(Point::new(5.0, 5.0), Point::new(8.0, 8.0), 1.0),
            Point::new(8.0, 8.0)
        );
        assert!(plan.path().is_empty());
    }
}
