//! [`Plan`] (a planned path) and the [`Planner`] trait every planner implements.

use rlpath_map::{polyline_length, Map, Point};

use crate::error::Error;

/// A collision-free path from a map's start to its goal, as found by one planner.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The [`Planner::name`] of the planner that found it.
    pub planner: &'static str,
    /// The polyline: the first point is exactly `map.start()`, the last exactly
    /// `map.goal()`, and every segment between consecutive points is
    /// [`Map::segment_free`].
    pub waypoints: Vec<Point>,
    /// The length of the polyline ([`polyline_length`] of `waypoints`), in world units.
    pub length: f64,
    /// Informational: how many nodes the planner's search expanded.
    pub expanded: usize,
}

impl Plan {
    /// A plan through `waypoints`, its `length` computed from them.
    pub fn new(planner: &'static str, waypoints: Vec<Point>, expanded: usize) -> Self {
        let length = polyline_length(&waypoints);
        Self {
            planner,
            waypoints,
            length,
            expanded,
        }
    }

    /// The plan is a valid answer on `map`: it starts at the start, ends at the goal and
    /// every segment passes [`Map::segment_free`] (the environment's own collision test).
    pub fn is_valid_on(&self, map: &Map) -> bool {
        let ends = self.waypoints.first() == Some(&map.start())
            && self.waypoints.last() == Some(&map.goal());
        ends && self
            .waypoints
            .windows(2)
            .all(|w| map.segment_free(w[0], w[1]))
    }
}

/// A path planner on PathWorld maps.
///
/// Object safe, so planners can be chosen at run time (`Box<dyn Planner>`): the exact
/// visibility-graph planner ([`ExactPlanner`](crate::ExactPlanner)), grid A*
/// ([`GridAstar`](crate::GridAstar)), RRT* ([`RrtStar`](crate::RrtStar)), PRM
/// ([`Prm`](crate::Prm)) and the artificial potential field ([`Apf`](crate::Apf)).
pub trait Planner {
    /// A short stable name, used in reports and in [`Plan::planner`].
    fn name(&self) -> &'static str;

    /// Plans a path from `map.start()` to `map.goal()`.
    ///
    /// # Errors
    /// [`ErrorKind::NoPath`](crate::ErrorKind::NoPath) when the planner finds no path,
    /// [`ErrorKind::InvalidConfig`](crate::ErrorKind::InvalidConfig) when its
    /// configuration cannot be used on this map.
    fn plan(&self, map: &Map) -> Result<Plan, Error>;
}
