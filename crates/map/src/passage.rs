//! [`Map::passage_width`]: how wide the free space is where a shortest path bends.
//!
//! An exact shortest path among grown rectangles bends only at their corners. At such a
//! corner `c` of a grown obstacle, the passage the path goes through lies outside the
//! obstacle, on the side of the corner's outward diagonal; its width is the distance from
//! `c` to the nearest other grown obstacle, or edge of the shrunk world, lying on that side.
//! That is the free width for the robot's centre (the obstacles are already grown by its
//! clearance): the width a policy must aim its steps through. Used to tell a user why a
//! run did not learn a map (a door narrower than one step, say).

use crate::map::Map;
use crate::math::Point;
use crate::rect::Rect;

/// Closer than this, a point touches a rectangle or an edge (the corners of grown
/// obstacles are computed, not stored, so equality is to rounding).
const TOUCH: f64 = 1e-9;

/// The distance from `p` to the closed rectangle `r` (0 inside), and the direction from
/// `p` to the nearest point of `r`.
fn to_rect(r: &Rect, p: Point) -> (f64, Point) {
    let q = Point::new(p.x.clamp(r.min.x, r.max.x), p.y.clamp(r.min.y, r.max.y));
    (p.dist(q), q - p)
}

impl Map {
    /// The width of the free passage at `corner`, a corner of a grown obstacle (see the
    /// [module docs](self)): the distance to the nearest other grown obstacle or shrunk
    /// world edge on the corner's outward side, infinite when there is none. `None` when
    /// `corner` is no free corner of a grown obstacle (a path's start or goal, say).
    pub fn passage_width(&self, corner: Point) -> Option<f64> {
        if !self.point_free(corner) {
            return None;
        }
        // The outward diagonal of the corner: from the obstacle's inside to its outside.
        let outward = self.grown_obstacles().iter().find_map(|r| {
            let sx = if (corner.x - r.min.x).abs() < TOUCH {
                -1.0
            } else if (corner.x - r.max.x).abs() < TOUCH {
                1.0
            } else {
                return None;
            };
            let sy = if (corner.y - r.min.y).abs() < TOUCH {
                -1.0
            } else if (corner.y - r.max.y).abs() < TOUCH {
                1.0
            } else {
                return None;
            };
            Some(Point::new(sx, sy))
        })?;
        let ahead = |d: Point| d.x * outward.x + d.y * outward.y > 0.0;
        let mut width = f64::INFINITY;
        for r in self.grown_obstacles() {
            let (d, dir) = to_rect(r, corner);
            if d > TOUCH && ahead(dir) {
                width = width.min(d);
            }
        }
        let b = self.bounds();
        for (d, dir) in [
            (corner.x - b.min.x, Point::new(-1.0, 0.0)),
            (b.max.x - corner.x, Point::new(1.0, 0.0)),
            (corner.y - b.min.y, Point::new(0.0, -1.0)),
            (b.max.y - corner.y, Point::new(0.0, 1.0)),
        ] {
            if d > TOUCH && ahead(dir) {
                width = width.min(d);
            }
        }
        Some(width)
    }

    /// The narrowest passage a path goes through at its bends: the smallest
    /// [`Map::passage_width`] over its interior points that are corners of grown obstacles,
    /// with the point. `None` when no interior point is one (a straight path).
    pub fn narrowest_passage(&self, path: &[Point]) -> Option<(Point, f64)> {
        let inner = path.get(1..path.len().saturating_sub(1)).unwrap_or(&[]);
        inner
            .iter()
            .filter_map(|&p| self.passage_width(p).map(|w| (p, w)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

#[cfg(test)]
mod tests {
    use crate::{Map, MapSpec, ObstacleSpec, Point};

    /// A wall across a 10 x 10 world at x in [4, 5], with a door of `door` between
    /// y = 7 and 7 + door; robot radius 0.25.
    fn door_map(door: f64) -> Map {
        Map::new(MapSpec {
            name: "door".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [9.0, 1.0],
            goal_tolerance: 0.5,
            obstacles: vec![
                ObstacleSpec {
                    min: [4.0, 0.0],
                    max: [5.0, 7.0],
                },
                ObstacleSpec {
                    min: [4.0, 7.0 + door],
                    max: [5.0, 10.0],
                },
            ],
            movers: Vec::new(),
        })
        .expect("valid map")
    }

    #[test]
    fn a_door_is_as_wide_as_it_is_free_for_the_centre() {
        let map = door_map(1.0);
        // The lower wall's grown top corners, facing the door: 1.0 - 2 * 0.25 free.
        for x in [3.75, 5.25] {
            let w = map.passage_width(Point::new(x, 7.25)).expect("a corner");
            assert!((w - 0.5).abs() < 1e-12, "{x}: {w}");
        }
        // The same corners seen from the upper wall.
        let w = map.passage_width(Point::new(3.75, 7.75)).expect("a corner");
        assert!((w - 0.5).abs() < 1e-12, "{w}");
        // Not a corner, or not free.
        assert_eq!(map.passage_width(Point::new(2.0, 2.0)), None);
        assert_eq!(map.passage_width(Point::new(4.5, 3.0)), None);
    }

    #[test]
    fn what_lies_behind_a_corner_does_not_narrow_it() {
        // A block near the world's bottom left: its top right corner looks up and right
        // into open space; the border below it and the wall beside it are behind.
        let map = Map::new(MapSpec {
            name: "block".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 9.0],
            goal: [9.0, 9.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [1.0, 0.5],
                max: [2.0, 1.5],
            }],
            movers: Vec::new(),
        })
        .expect("valid map");
        let w = map.passage_width(Point::new(2.25, 1.75)).expect("a corner");
        // Up to the top edge (9.75) or the right edge (9.75) of the shrunk world.
        assert!((w - 7.5).abs() < 1e-12, "{w}");
        // Its bottom left corner touches the bottom edge and looks left at the left edge,
        // 0.5 away: a slit between block and border.
        let w = map.passage_width(Point::new(0.75, 0.25)).expect("a corner");
        assert!((w - 0.5).abs() < 1e-12, "{w}");
    }

    #[test]
    fn the_narrowest_passage_of_a_path_is_its_tightest_bend() {
        let map = door_map(0.8);
        let path = [
            Point::new(1.0, 1.0),
            Point::new(3.75, 7.25),
            Point::new(5.25, 7.25),
            Point::new(9.0, 1.0),
        ];
        let (at, w) = map.narrowest_passage(&path).expect("two bends");
        assert!((w - 0.3).abs() < 1e-12, "{w}");
        assert_eq!(at.y, 7.25);
        assert_eq!(map.narrowest_passage(&path[..1]), None);
        assert_eq!(
            map.narrowest_passage(&[Point::new(1.0, 1.0), Point::new(1.0, 9.0)]),
            None
        );
    }
}
