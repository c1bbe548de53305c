//! Maps shared by the unit tests.

use rlpath_map::{Map, MapSpec, ObstacleSpec};

/// A 10 x 10 world with a wall from the bottom to y = 8 at x in [4, 5], the start (2, 2) on
/// its left and the goal (7, 2) on its right: the shortest path goes over the wall's top,
/// by its grown corners (3.75, 8.25) and (5.25, 8.25).
pub(crate) fn wall_map() -> Map {
    Map::new(MapSpec {
        name: "wall".into(),
        width: 10.0,
        height: 10.0,
        robot_radius: 0.25,
        start: [2.0, 2.0],
        goal: [7.0, 2.0],
        goal_tolerance: 0.5,
        obstacles: vec![ObstacleSpec {
            min: [4.0, 0.0],
            max: [5.0, 8.0],
        }],
        movers: Vec::new(),
    })
    .expect("a valid test map")
}
