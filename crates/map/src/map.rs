//! [`MapSpec`] (what a map file says) and [`Map`] (a validated map with its grown obstacles
//! and the collision queries of PATHWORLD.md).

use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::error::{Error, ErrorKind};
use crate::math::Point;
use crate::mover::{Mover, MoverField, MoverSpec};
use crate::ray_rect::{ray_exit_rect, ray_rect};
use crate::rect::Rect;
use crate::segment_rect::Segment;

/// Default world width and height (PATHWORLD.md).
pub const DEFAULT_SIZE: f64 = 20.0;
/// Default robot clearance r.
pub const DEFAULT_ROBOT_RADIUS: f64 = 0.25;
/// Default goal tolerance (Euclidean).
pub const DEFAULT_GOAL_TOLERANCE: f64 = 0.5;

/// One obstacle as written in a map file (read by [`crate::parse_map`], which checks every
/// point's length; serialised by [`MapSpec::to_toml`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ObstacleSpec {
    /// Lower-left corner `[x_min, y_min]`.
    pub min: [f64; 2],
    /// Upper-right corner `[x_max, y_max]`.
    pub max: [f64; 2],
}

/// A map as written in a TOML file, before validation. Serialises back to the same format;
/// files are read by [`crate::parse_map`] (with every field and line named in errors).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapSpec {
    /// A short name used in run directory names and plots.
    pub name: String,
    /// World width W: the world is `[0, W] x [0, H]`.
    pub width: f64,
    /// World height H.
    pub height: f64,
    /// Clearance r kept from every obstacle and from the border.
    pub robot_radius: f64,
    /// Start position `[x, y]`.
    pub start: [f64; 2],
    /// Goal position `[x, y]`.
    pub goal: [f64; 2],
    /// The goal is reached within this Euclidean distance.
    pub goal_tolerance: f64,
    /// Static axis-aligned rectangular obstacles.
    pub obstacles: Vec<ObstacleSpec>,
    /// Moving rectangular obstacles (`[[movers]]`; absent from a file written without any).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub movers: Vec<MoverSpec>,
}

/// Which field of a [`MapSpec`] an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Width,
    Height,
    RobotRadius,
    Start,
    Goal,
    GoalTolerance,
    ObstacleMin(usize),
    ObstacleMax(usize),
    Obstacle(usize),
    /// A field of the `[[movers]]` table with this index.
    Mover(usize, MoverField),
}

impl Field {
    /// The field's path as a user writes it in the file.
    pub fn path(self) -> String {
        match self {
            Field::Width => "width".into(),
            Field::Height => "height".into(),
            Field::RobotRadius => "robot_radius".into(),
            Field::Start => "start".into(),
            Field::Goal => "goal".into(),
            Field::GoalTolerance => "goal_tolerance".into(),
            Field::ObstacleMin(i) => format!("obstacles[{i}].min"),
            Field::ObstacleMax(i) => format!("obstacles[{i}].max"),
            Field::Obstacle(i) => format!("obstacles[{i}]"),
            Field::Mover(i, f) => format!("movers[{i}]{}", f.suffix()),
        }
    }
}

impl MapSpec {
    /// Checks every rule of a valid map except reachability (which needs a planner: see
    /// `rlpath_planners::validate_reachable`). Returns the first problem and its field.
    pub fn check(&self) -> Result<(), (Field, ErrorKind)> {
        let positive = |field, value: f64| -> Result<(), (Field, ErrorKind)> {
            finite(field, value)?;
            if value <= 0.0 {
                return Err((
                    field,
                    ErrorKind::OutOfRange {
                        value,
                        expected: "a positive number",
                    },
                ));
            }
            Ok(())
        };
        positive(Field::Width, self.width)?;
        positive(Field::Height, self.height)?;
        finite(Field::RobotRadius, self.robot_radius)?;
        non_negative(Field::RobotRadius, self.robot_radius)?;
        let max_r = 0.5 * self.width.min(self.height);
        if self.robot_radius >= max_r {
            return Err((
                Field::RobotRadius,
                ErrorKind::OutOfRange {
                    value: self.robot_radius,
                    expected: "a clearance below half the world's smaller side",
                },
            ));
        }
        positive(Field::GoalTolerance, self.goal_tolerance)?;
        point(Field::Start, self.start)?;
        point(Field::Goal, self.goal)?;
        for (i, o) in self.obstacles.iter().enumerate() {
            point(Field::ObstacleMin(i), o.min)?;
            point(Field::ObstacleMax(i), o.max)?;
            if !(o.min[0] < o.max[0] && o.min[1] < o.max[1]) {
                return Err((
                    Field::Obstacle(i),
                    ErrorKind::EmptyObstacle {
                        min: o.min,
                        max: o.max,
                    },
                ));
            }
            let world = Rect::new(0.0, 0.0, self.width, self.height);
            if !world.overlaps_open(&rect_of(o)) {
                return Err((
                    Field::Obstacle(i),
                    ErrorKind::ObstacleOutsideWorld {
                        min: o.min,
                        max: o.max,
                    },
                ));
            }
        }
        let r = self.robot_radius;
        let bounds = Rect::new(r, r, self.width - r, self.height - r);
        for (field, p) in [(Field::Start, self.start), (Field::Goal, self.goal)] {
            let pt = Point::from(p);
            if !bounds.contains_closed(pt) {
                return Err((
                    field,
                    ErrorKind::OutsideWorld {
                        point: p,
                        bounds: [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y],
                    },
                ));
            }
            if let Some(i) = self
                .obstacles
                .iter()
                .position(|o| rect_of(o).grown(r).contains_open(pt))
            {
                return Err((
                    field,
                    ErrorKind::InsideObstacle {
                        point: p,
                        obstacle: i,
                    },
                ));
            }
        }
        for (i, m) in self.movers.iter().enumerate() {
            m.check(r, self.start.into(), self.goal.into())
                .map_err(|(f, kind)| (Field::Mover(i, f), kind))?;
        }
        let d = Point::from(self.start).dist(Point::from(self.goal));
        if d <= self.goal_tolerance {
            return Err((
                Field::Start,
                ErrorKind::StartAtGoal {
                    distance: d,
                    tolerance: self.goal_tolerance,
                },
            ));
        }
        Ok(())
    }
}

fn finite(field: Field, value: f64) -> Result<(), (Field, ErrorKind)> {
    if value.is_finite() {
        Ok(())
    } else {
        Err((field, ErrorKind::NonFinite { value }))
    }
}

fn non_negative(field: Field, value: f64) -> Result<(), (Field, ErrorKind)> {
    if value < 0.0 {
        Err((
            field,
            ErrorKind::OutOfRange {
                value,
                expected: "a non-negative number",
            },
        ))
    } else {
        Ok(())
    }
}

fn point(field: Field, p: [f64; 2]) -> Result<(), (Field, ErrorKind)> {
    for v in p {
        finite(field, v)?;
        non_negative(field, v)?;
    }
    Ok(())
}

fn rect_of(o: &ObstacleSpec) -> Rect {
    Rect::new(o.min[0], o.min[1], o.max[0], o.max[1])
}

/// A validated map: the world, the robot's clearance, start and goal, the obstacles and
/// the same obstacles grown by the clearance, which is what every query tests against.
#[derive(Clone, Debug)]
pub struct Map {
    spec: MapSpec,
    start: Point,
    goal: Point,
    obstacles: Vec<Rect>,
    grown: Vec<Rect>,
    bounds: Rect,
    movers: Vec<Mover>,
    source: Option<PathBuf>,
}

impl Map {
    /// Validates `spec` (all rules but reachability) and builds the map.
    pub fn new(spec: MapSpec) -> Result<Self, Error> {
        spec.check()
            .map_err(|(field, kind)| Error::new(kind).with_field(field.path()))?;
        let r = spec.robot_radius;
        let obstacles: Vec<Rect> = spec.obstacles.iter().map(rect_of).collect();
        let grown = obstacles.iter().map(|o| o.grown(r)).collect();
        Ok(Self {
            start: spec.start.into(),
            goal: spec.goal.into(),
            bounds: Rect::new(r, r, spec.width - r, spec.height - r),
            obstacles,
            grown,
            movers: spec.movers.iter().map(Mover::new).collect(),
            spec,
            source: None,
        })
    }

    /// Records the file the map came from, so later errors can name it.
    pub fn with_source(mut self, path: impl Into<PathBuf>) -> Self {
        self.source = Some(path.into());
        self
    }

    /// The file the map was read from, if any.
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }

    /// The specification this map was built from (serialisable back to a map file).
    pub fn spec(&self) -> &MapSpec {
        &self.spec
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    pub fn width(&self) -> f64 {
        self.spec.width
    }

    pub fn height(&self) -> f64 {
        self.spec.height
    }

    pub fn robot_radius(&self) -> f64 {
        self.spec.robot_radius
    }

    pub fn goal_tolerance(&self) -> f64 {
        self.spec.goal_tolerance
    }

    pub fn start(&self) -> Point {
        self.start
    }

    pub fn goal(&self) -> Point {
        self.goal
    }

    /// The obstacles as given.
    pub fn obstacles(&self) -> &[Rect] {
        &self.obstacles
    }

    /// The moving obstacles ([`crate::mover`]).
    pub fn movers(&self) -> &[Mover] {
        &self.movers
    }

    /// The obstacles grown by the robot's clearance.
    pub fn grown_obstacles(&self) -> &[Rect] {
        &self.grown
    }

    /// The world shrunk by the clearance: where the point robot may be.
    pub fn bounds(&self) -> Rect {
        self.bounds
    }

    /// No grown obstacle reaches strictly inside the goal's tolerance circle (so the
    /// shortest path to the goal region is the shortest path to the goal less the
    /// tolerance).
    pub fn goal_region_is_free(&self) -> bool {
        let g = self.goal;
        let tol = self.goal_tolerance();
        self.grown.iter().all(|r| {
            let dx = (r.min.x - g.x).max(0.0).max(g.x - r.max.x);
            let dy = (r.min.y - g.y).max(0.0).max(g.y - r.max.y);
            dx * dx + dy * dy >= tol * tol
        })
    }

    /// Length of the straight line from start to goal (a lower bound on any path).
    pub fn straight_line_length(&self) -> f64 {
        self.start.dist(self.goal)
    }

    /// `p` is a place the robot may be: inside the shrunk world (boundary included) and not
    /// strictly inside any grown obstacle.
    pub fn point_free(&self, p: Point) -> bool {
        self.bounds.contains_closed(p) && !self.grown.iter().any(|g| g.contains_open(p))
    }

    /// The index of the first grown obstacle whose interior the segment `p -> q` enters.
    pub fn blocking_obstacle(&self, p: Point, q: Point) -> Option<usize> {
        let seg = Segment::new(p, q);
        self.grown.iter().position(|g| seg.hits_open_rect(g))
    }

    /// The move `p -> q` is collision-free: both ends inside the shrunk world (which is
    /// convex, so the whole segment is) and no grown obstacle's interior touched.
    pub fn segment_free(&self, p: Point, q: Point) -> bool {
        self.bounds.contains_closed(p)
            && self.bounds.contains_closed(q)
            && self.blocking_obstacle(p, q).is_none()
    }

    /// The same map with another start and goal (world points), validated again; it keeps
    /// its source file.
    ///
    /// # Errors
    /// [`Map::new`]'s for the new start or goal (field `start` or `goal`), naming the map's
    /// file.
    pub fn with_start_goal(&self, start: Point, goal: Point) -> Result<Map, Error> {
        let mut spec = self.spec.clone();
        spec.start = start.to_array();
        spec.goal = goal.to_array();
        let moved = Map::new(spec).map_err(|e| e.or_file(self.source()))?;
        Ok(match self.source() {
            Some(p) => moved.with_source(p),
            None => moved,
        })
    }

    /// Free distance from `p` along the unit vector `dir` to the first grown obstacle or
    /// the shrunk world's border, capped at `max_range` (a range sensor's reading).
    pub fn ray_distance(&self, p: Point, dir: Point, max_range: f64) -> f64 {
        self.ray_among(p, dir, max_range, self.grown.iter())
    }

    /// [`Map::ray_distance`] against the grown obstacles `among` only.
    fn ray_among<'a>(
        &self,
        p: Point,
        dir: Point,
        max_range: f64,
        among: impl Iterator<Item = &'a Rect>,
    ) -> f64 {
        let mut best = ray_exit_rect(p, dir, &self.bounds).unwrap_or(0.0);
        for g in among {
            if let Some(t) = ray_rect(p, dir, g) {
                // A ray that only touches the boundary from outside does not enter.
                best = best.min(t);
            }
        }
        best.clamp(0.0, max_range)
    }

    /// [`Map::ray_distance`] along each of `dirs` (unit vectors) into `out`, the same
    /// numbers, faster on maps of many obstacles: only the grown obstacles that reach into
    /// the square of half-side `max_range` (and a hair) around `p` are tried, since a
    /// farther one can only be hit beyond the cap.
    pub fn ray_distances(&self, p: Point, dirs: &[Point], max_range: f64, out: &mut [f64]) {
        const MAX_NEAR: usize = 256;
        let reach = max_range * (1.0 + 1e-9) + 1e-9;
        let (lo, hi) = (
            Point::new(p.x - reach, p.y - reach),
            Point::new(p.x + reach, p.y + reach),
        );
        // The near obstacles with their distance from `p`, nearest first: a ray hits an
        // obstacle no nearer than that distance, so once it exceeds the ray's best hit
        // (or the cap) the rest cannot change the reading.
        let mut near = [(0.0f64, 0u32); MAX_NEAR];
        let mut n = 0;
        for (i, g) in self.grown.iter().enumerate() {
            if g.max.x >= lo.x && g.min.x <= hi.x && g.max.y >= lo.y && g.min.y <= hi.y {
                if n == MAX_NEAR {
                    // Too many to list: every obstacle, as `ray_distance` does.
                    for (o, d) in out.iter_mut().zip(dirs) {
                        *o = self.ray_distance(p, *d, max_range);
                    }
                    return;
                }
                let dx = (g.min.x - p.x).max(0.0).max(p.x - g.max.x);
                let dy = (g.min.y - p.y).max(0.0).max(p.y - g.max.y);
                near[n] = (dx.hypot(dy), i as u32);
                n += 1;
            }
        }
        let near = &mut near[..n];
        near.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for (o, dir) in out.iter_mut().zip(dirs) {
            let mut best = ray_exit_rect(p, *dir, &self.bounds).unwrap_or(0.0);
            for &(d, i) in near.iter() {
                // (A hair of slack for the rounding of `d` and of the hit's distance.)
                if d > best.min(max_range) * (1.0 + 1e-12) + 1e-12 {
                    break;
                }
                if let Some(t) = ray_rect(p, *dir, &self.grown[i as usize]) {
                    best = best.min(t);
                }
            }
            *o = best.clamp(0.0, max_range);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_distances_equal_ray_distance_bit_for_bit() {
        // A 30 x 30 world with a grid of small blocks, rays of ranges from short to long.
        let obstacles = (0..36)
            .map(|k| {
                let (x, y) = (2.0 + 4.5 * (k % 6) as f64, 2.0 + 4.5 * (k / 6) as f64);
                ObstacleSpec {
                    min: [x, y],
                    max: [x + 1.0 + 0.1 * (k % 3) as f64, y + 0.7],
                }
            })
            .collect();
        let map = Map::new(MapSpec {
            name: "grid".into(),
            width: 30.0,
            height: 30.0,
            start: [1.0, 1.0],
            goal: [29.0, 29.0],
            obstacles,
            ..spec()
        })
        .unwrap();
        let dirs: Vec<Point> = (0..32)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 32.0;
                Point::new(a.cos(), a.sin())
            })
            .collect();
        let mut out = vec![0.0; 32];
        // Points spread over the world, and points on the grown obstacles' edges and
        // corners (where a hit's distance is 0 or ties with the obstacle's distance).
        let mut points: Vec<Point> = (0..400)
            .map(|i| {
                Point::new(
                    0.3 + 0.0731 * i as f64 % 29.4,
                    0.3 + 0.1379 * i as f64 % 29.4,
                )
            })
            .collect();
        for g in &map.grown {
            let c = g.centre();
            for (x, y) in [
                (g.min.x, g.min.y),
                (g.max.x, g.max.y),
                (g.min.x, c.y),
                (c.x, g.max.y),
                (g.max.x + 0.5, c.y),
                (c.x, g.min.y - 1.0),
            ] {
                points.push(Point::new(x, y));
            }
        }
        for p in points {
            for range in [0.5, 3.0, 5.0, 40.0] {
                map.ray_distances(p, &dirs, range, &mut out);
                for (d, o) in dirs.iter().zip(&out) {
                    assert_eq!(
                        o.to_bits(),
                        map.ray_distance(p, *d, range).to_bits(),
                        "{p:?} {d:?} {range}"
                    );
                }
            }
        }
    }

    fn spec() -> MapSpec {
        MapSpec {
            name: "t".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [9.0, 9.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [4.0, 0.0],
                max: [5.0, 6.0],
            }],
            movers: Vec::new(),
        }
    }

    #[test]
    fn valid_spec_builds() {
        let m = Map::new(spec()).unwrap();
        assert_eq!(m.grown_obstacles()[0], Rect::new(3.75, -0.25, 5.25, 6.25));
        assert!(!m.segment_free(Point::new(1.0, 1.0), Point::new(8.0, 1.0)));
        assert!(m.segment_free(Point::new(1.0, 7.0), Point::new(8.0, 7.0)));
    }

    #[test]
    fn border_blocks() {
        let m = Map::new(spec()).unwrap();
        assert!(!m.segment_free(Point::new(1.0, 1.0), Point::new(0.2, 1.0)));
        assert!(m.segment_free(Point::new(1.0, 1.0), Point::new(0.25, 1.0)));
    }

    #[test]
    fn ray_distance_sees_obstacle_and_border() {
        let m = Map::new(spec()).unwrap();
        let d = m.ray_distance(Point::new(1.0, 1.0), Point::new(1.0, 0.0), 100.0);
        assert!((d - 2.75).abs() < 1e-12);
        let d = m.ray_distance(Point::new(1.0, 1.0), Point::new(0.0, 1.0), 100.0);
        assert!((d - 8.75).abs() < 1e-12);
        let d = m.ray_distance(Point::new(1.0, 1.0), Point::new(0.0, 1.0), 3.0);
        assert_eq!(d, 3.0);
    }
}
