//! rlpath-planners: classical planners on PathWorld maps, the baselines the learned
//! policies are measured against.
//!
//! - [`Planner`]: the interface (`name`, `plan(&Map) -> Result<Plan, Error>`) behind which
//!   every planner sits; [`Plan`]: waypoints from the map's start exactly to its goal,
//!   their length and the search effort.
//! - [`ExactPlanner`] / [`exact_shortest_path`]: the exact shortest collision-free path,
//!   A* over the visibility graph of the grown obstacles' corners.
//! - [`VisibilityGraph`]: the same graph built once per map, for many start/goal queries
//!   (tangent edges only, cached).
//! - [`OctileSearch`] / [`octile_shortest_path`]: A* on a MovingAI grid with the
//!   benchmarks' own rule (8-connected, diagonal sqrt(2), no corner cutting), the optimum
//!   their scenario files publish.
//! - [`GridAstar`]: A* on an 8-connected grid of configurable resolution.
//! - [`RrtStar`]: RRT*, the asymptotically optimal rapidly-exploring random tree
//!   (Karaman & Frazzoli 2011), seeded and deterministic.
//! - [`Prm`]: a probabilistic roadmap (Kavraki et al. 1996) searched with A*, seeded and
//!   deterministic.
//! - [`Apf`]: gradient descent on an artificial potential field (Khatib 1986), a local
//!   method that reports [`ErrorKind::Stuck`] in the local minima it falls into.
//! - [`PlannerKind`]: the planners by name (`exact`, `astar`, `rrt-star`, `prm`, `apf`)
//!   and how each is built, shared by every front end.
//! - [`validate_reachable`] / [`load_validated_map`]: map loading with the reachability
//!   check the map crate leaves to a planner.
//! - [`Error`] / [`ErrorKind`]: no path, a stuck local planner, or an unusable
//!   configuration.
//!
//! Every planner tests its moves with [`rlpath_map::Map::segment_free`], the environment's
//! own collision test, so a plan is a path the environment accepts.

pub mod apf;
pub mod astar;
pub mod cell_search;
mod check;
mod cost;
pub mod error;
pub mod exact;
pub mod geodesic;
pub mod index;
pub mod kind;
pub mod octile;
pub mod plan;
pub mod prm;
pub mod reactive;
pub mod rrt_star;
mod sight;
#[cfg(test)]
mod testing;
pub mod validate;
pub mod visibility;

pub use apf::{Apf, APF_STUCK_WINDOW};
pub use astar::{GridAstar, MAX_GRID_CELLS};
pub use cell_search::CellSearch;
pub use error::{Error, ErrorKind};
pub use exact::{exact_shortest_path, ExactPlanner};
pub use geodesic::GoalDistance;
pub use index::ObstacleIndex;
pub use kind::PlannerKind;
pub use octile::{octile_distance, octile_shortest_path, OctilePath, OctileSearch};
pub use plan::{Plan, Planner};
pub use prm::{Prm, PRM_MAX_DRAWS_PER_SAMPLE};
pub use reactive::{Reactive, ReactiveKind};
pub use rrt_star::RrtStar;
pub use validate::{load_validated_map, validate_reachable};
pub use visibility::VisibilityGraph;
