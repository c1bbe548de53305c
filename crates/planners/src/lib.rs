//! rlpath-planners: classical planners on PathWorld maps, the baselines the learned
//! policies are measured against.
//!
//! - [`Planner`]: the interface (`name`, `plan(&Map) -> Result<Plan, Error>`) behind which
//!   every planner sits; [`Plan`]: waypoints from the map's start exactly to its goal,
//!   their length and the search effort.
//! - [`ExactPlanner`] / [`exact_shortest_path`]: the exact shortest collision-free path,
//!   A* over the visibility graph of the grown obstacles' corners.
//! - [`GridAstar`]: A* on an 8-connected grid of configurable resolution.
//! - [`validate_reachable`] / [`load_validated_map`]: map loading with the reachability
//!   check the map crate leaves to a planner.
//! - [`Error`] / [`ErrorKind`]: no path, or an unusable configuration.
//!
//! Every planner tests its moves with [`rlpath_map::Map::segment_free`], the environment's
//! own collision test, so a plan is a path the environment accepts.

pub mod astar;
mod cost;
pub mod error;
pub mod exact;
pub mod plan;
#[cfg(test)]
mod testing;
pub mod validate;

pub use astar::{GridAstar, MAX_GRID_CELLS};
pub use error::{Error, ErrorKind};
pub use exact::{exact_shortest_path, ExactPlanner};
pub use plan::{Plan, Planner};
pub use validate::{load_validated_map, validate_reachable};
