//! The exact shortest path: A* over the visibility graph of the grown obstacles' corners.
//!
//! In PathWorld the point robot moves among axis-aligned rectangles grown by its clearance,
//! inside the shrunk world. A shortest path in such a polygonal domain is a polyline that
//! bends only at reflex (convex-from-outside) vertices of the free space, and with
//! axis-aligned rectangles those are exactly the grown rectangles' corners that are free:
//! where two grown rectangles overlap or one meets the border, the new boundary vertices
//! have a free angle of 90 degrees and a shortest path never bends there. So the graph
//! whose nodes are start, goal and the free grown corners, with an edge wherever
//! [`Map::segment_free`] accepts the straight move, contains a shortest path, and A* with
//! the (consistent) Euclidean heuristic finds it.
//!
//! Because edges are tested with the environment's own collision test, sliding along a
//! grown edge and passing through a corner point (even the zero-width gap where two grown
//! rectangles touch only at a corner) are allowed exactly when the environment allows them.

use pathfinding::prelude::astar;
use rlpath_map::{Map, Point};
use std::collections::HashSet;

use crate::cost::Cost;
use crate::error::Error;
use crate::index::ObstacleIndex;
use crate::plan::{Plan, Planner};
use crate::sight::Sight;

/// The exact shortest-path planner (visibility graph + A*). See [`exact_shortest_path`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExactPlanner;

impl ExactPlanner {
    /// The planner's name.
    pub const NAME: &'static str = "exact";
}

impl Planner for ExactPlanner {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn plan(&self, map: &Map) -> Result<Plan, Error> {
        exact_shortest_path(map)
    }
}

/// The shortest collision-free path from `map.start()` to `map.goal()`.
///
/// [`Plan::expanded`] counts the visibility-graph nodes A* expanded. A node's successors
/// are every other node the straight move to which [`Map::segment_free`] accepts, in node
/// order; on maps with many obstacles that test runs through an
/// [`ObstacleIndex`] of the grown obstacles, which answers exactly as
/// [`Map::segment_free`] does, so the search and its result are the same, only faster.
/// For many queries on one map use [`VisibilityGraph`](crate::VisibilityGraph).
///
/// # Errors
/// [`ErrorKind::NoPath`](crate::ErrorKind::NoPath) when no collision-free path exists: the
/// goal is unreachable.
pub fn exact_shortest_path(map: &Map) -> Result<Plan, Error> {
    let index = ObstacleIndex::new(map);
    search(map, |p, q| index.segment_free(p, q), Some(&index))
}

/// A* over the visibility graph, edges tested with `segment_free` (which must answer as
/// [`Map::segment_free`]); with `index`, only to the nodes [`Sight`] says may be seen,
/// which are all those `segment_free` accepts, in the same order.
fn search(
    map: &Map,
    segment_free: impl Fn(Point, Point) -> bool,
    index: Option<&ObstacleIndex<'_>>,
) -> Result<Plan, Error> {
    let nodes = match index {
        Some(ix) => visibility_nodes(map, ix),
        None => visibility_nodes(map, &ObstacleIndex::new(map)),
    };
    let mut sight = index.map(|ix| (ix, Sight::new(ix, &nodes)));
    let mut near = Vec::new();
    let goal = map.goal();
    let mut expanded = 0usize;
    let found = astar(
        &START,
        |&i: &usize| {
            expanded += 1;
            let p = nodes[i];
            match &mut sight {
                Some((ix, s)) => s.candidates(ix, &nodes, p, &mut near),
                None => {
                    near.clear();
                    near.extend(0..nodes.len());
                }
            }
            near.iter()
                .filter(|&&j| j != i && segment_free(p, nodes[j]))
                .map(|&j| (j, Cost(p.dist(nodes[j]))))
                .collect::<Vec<_>>()
        },
        |&i: &usize| Cost(nodes[i].dist(goal)),
        |&i: &usize| i == GOAL,
    );
    let (path, _) = found.ok_or_else(|| Error::no_path(ExactPlanner::NAME))?;
    let waypoints = path.into_iter().map(|i| nodes[i]).collect();
    Ok(Plan::new(ExactPlanner::NAME, waypoints, expanded))
}

/// Index of the start among [`visibility_nodes`].
const START: usize = 0;
/// Index of the goal among [`visibility_nodes`].
const GOAL: usize = 1;

/// Start, goal, then every distinct free corner of the grown obstacles, tested through
/// `index` (exactly `Map::point_free`, without testing every obstacle).
fn visibility_nodes(map: &Map, index: &ObstacleIndex<'_>) -> Vec<Point> {
    let mut nodes = vec![map.start(), map.goal()];
    let mut seen: HashSet<(u64, u64)> = nodes.iter().map(|p| key(*p)).collect();
    for corner in map.grown_obstacles().iter().flat_map(|g| g.corners()) {
        if index.point_free(corner) && seen.insert(key(corner)) {
            nodes.push(corner);
        }
    }
    nodes
}

fn key(p: Point) -> (u64, u64) {
    // +0.0 turns -0.0 into 0.0, so the two zeros are one key.
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{bundled, corner_gap, map10, WALL};
    use crate::ErrorKind;

    #[test]
    fn map1_length_matches_the_spec() {
        let plan = exact_shortest_path(&bundled("map1")).unwrap();
        assert!((plan.length - 20.688).abs() < 1e-3, "{}", plan.length);
    }

    #[test]
    fn map2_length_matches_the_spec() {
        let plan = exact_shortest_path(&bundled("map2")).unwrap();
        assert!((plan.length - 21.502).abs() < 1e-3, "{}", plan.length);
    }

    #[test]
    fn bundled_plans_are_valid_and_longer_than_the_straight_line() {
        for name in ["map1", "map2"] {
            let map = bundled(name);
            let plan = exact_shortest_path(&map).unwrap();
            assert!(plan.is_valid_on(&map), "{name}: {plan:?}");
            assert!(plan.length > map.straight_line_length() + 1.0, "{name}");
            assert_eq!(plan.planner, "exact");
            assert!(plan.expanded > 0);
        }
    }

    #[test]
    fn free_straight_line_is_the_plan() {
        let map = map10(&[], [1.0, 1.0], [3.0, 9.0]);
        let plan = exact_shortest_path(&map).unwrap();
        assert_eq!(plan.waypoints, vec![map.start(), map.goal()]);
    }

    #[test]
    fn wall_across_the_world_gives_no_path() {
        let map = map10(&[WALL], [1.0, 1.0], [9.0, 9.0]);
        let e = exact_shortest_path(&map).unwrap_err();
        assert_eq!(*e.kind(), ErrorKind::NoPath { planner: "exact" });
    }

    #[test]
    fn wall_with_a_gap_is_passed_through_the_gap() {
        // A wall over x in [4, 5] from y = 0 to 8: the grown wall ends at y = 8.25 and the
        // shrunk world at 9.75, so the path bends around the grown corners (3.75, 8.25) and
        // (5.25, 8.25).
        let map = map10(&[[4.0, 0.0, 5.0, 8.0]], [1.0, 1.0], [9.0, 1.0]);
        let plan = exact_shortest_path(&map).unwrap();
        let a = Point::new(3.75, 8.25);
        let b = Point::new(5.25, 8.25);
        assert_eq!(plan.waypoints, vec![map.start(), a, b, map.goal()]);
        let want = map.start().dist(a) + 1.5 + b.dist(map.goal());
        assert!((plan.length - want).abs() < 1e-12);
    }

    #[test]
    fn zero_width_corner_gap_is_passed_straight_through_the_corner() {
        // The grown obstacles touch only at (4.75, 4.75), which lies on the straight line
        // from start to goal: the environment accepts that move, so the plan is that line.
        let map = corner_gap(0.0, [1.0, 8.5], [8.5, 1.0]);
        let plan = exact_shortest_path(&map).unwrap();
        assert!(plan.is_valid_on(&map));
        assert!((plan.length - 7.5 * 2f64.sqrt()).abs() < 1e-12, "{plan:?}");
    }

    #[test]
    fn zero_width_corner_gap_is_passed_with_a_bend_at_the_corner() {
        let map = corner_gap(0.0, [1.0, 8.0], [8.0, 1.0]);
        let plan = exact_shortest_path(&map).unwrap();
        let corner = Point::new(4.75, 4.75);
        assert_eq!(plan.waypoints, vec![map.start(), corner, map.goal()]);
        assert!(plan.is_valid_on(&map));
    }

    #[test]
    fn overlapping_corners_close_the_gap() {
        let map = corner_gap(0.01, [1.0, 8.0], [8.0, 1.0]);
        assert!(exact_shortest_path(&map).unwrap_err().is_no_path());
    }

    #[test]
    fn regression_move_ending_at_a_corner_from_outside() {
        // Found by tests/proptest_planners.rs: the collision test rejected the move from
        // (2.2099, 2.6973) to the corner (1.8668, 2.5) by rounding (d * (1 / d) < 1), so
        // the exact plan took a detour and grid A* beat it.
        let map = Map::new(rlpath_map::MapSpec {
            name: "regression".into(),
            width: 5.0,
            height: 5.0,
            robot_radius: 0.25,
            start: [0.5, 3.5],
            goal: [0.5, 0.5],
            goal_tolerance: 0.5,
            obstacles: vec![
                rlpath_map::ObstacleSpec {
                    min: [2.1167611198523315, 2.0],
                    max: [2.6167611198523315, 2.25],
                },
                rlpath_map::ObstacleSpec {
                    min: [0.4598633182546912, 2.9472654835966683],
                    max: [1.9598633182546912, 3.1972654835966683],
                },
            ],
            movers: Vec::new(),
        })
        .unwrap();
        let plan = exact_shortest_path(&map).unwrap();
        let corner = |i: usize, k: usize| map.grown_obstacles()[i].corners()[k];
        let want = vec![
            map.start(),
            corner(1, 2),
            corner(1, 1),
            corner(0, 3),
            map.goal(),
        ];
        assert_eq!(plan.waypoints, want);
        assert!((plan.length - 5.2789).abs() < 1e-4, "{}", plan.length);
    }

    /// The obstacle index changes nothing: on maps with many obstacles (MovingAI grids) the
    /// plan, its waypoints and its expansions are those of the plain collision test.
    #[test]
    fn the_obstacle_index_gives_the_same_plans() {
        let mut checked = 0;
        for (seed, robot_radius, map) in crate::testing::hashed_grids(24, 20, 22, 6) {
            assert!(map.grown_obstacles().len() >= 32, "the index is in use");
            let plain = search(&map, |p, q| map.segment_free(p, q), None);
            assert_eq!(
                exact_shortest_path(&map),
                plain,
                "seed {seed}, r {robot_radius}"
            );
            checked += 1;
        }
        assert!(checked >= 8, "{checked} maps");
        assert_eq!(ExactPlanner::NAME, crate::visibility::PLANNER_NAME);
    }

    #[test]
    fn corners_inside_other_obstacles_are_not_nodes() {
        // map1's first two obstacles overlap once grown: the corner (4.25, 8.75) of the
        // first lies inside the second and must not be a node.
        let map = bundled("map1");
        let nodes = visibility_nodes(&map, &ObstacleIndex::new(&map));
        assert!(nodes.iter().all(|&p| map.point_free(p)));
        assert!(!nodes.contains(&Point::new(4.25, 8.75)));
        assert!(nodes.len() < 2 + 4 * map.grown_obstacles().len());
    }
}
