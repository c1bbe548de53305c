//! rlpath-env: the PathWorld environment of `docs/PATHWORLD.md`.
//!
//! - [`PathWorld`]: one point robot on a [`Map`](rlpath_map::Map): clipped actions,
//!   swept-segment collision (no tunnelling), blocked moves stay in place, rewards, the
//!   `terminated` / `truncated` split, path length.
//! - [`Env`] / [`GoalEnv`]: the traits later crates program against; [`Step`] is what a
//!   step returns.
//! - [`RewardFn`]: the pure, batchable reward that hindsight relabelling calls.
//! - [`ObservationConfig`] / [`ObservationBuilder`]: `(x, y, gx, gy)` scaled to [-1, 1],
//!   optionally with range sensors.
//! - [`StartGoalDistribution`]: where training episodes start and which goal they head
//!   for (the map's own, exploring starts, near-goal starts, random goals).
//! - [`VecPathWorld`] / [`VecStep`]: many instances stepped together (struct of arrays,
//!   SIMD); the environment-step benchmark measures it, and the Python vector environment
//!   is to step it. The trainer steps one [`PathWorld`].
//! - [`EnvConfig`]: max_steps, rewards, action bound; [`Error`] for bad actions or settings.

pub mod config;
pub mod error;
pub mod obs;
pub mod reward;
pub mod starts;
pub mod traits;
pub mod vec;
pub mod world;

pub use config::{optimal_steps, ActionClip, EnvConfig, MaxSteps};
pub use error::{Error, ErrorKind};
pub use obs::{scale, unscale, Dihedral, ObservationBuilder, ObservationConfig, Visits};
pub use reward::RewardFn;
pub use starts::{near_goal_point, random_free_point, StartGoalDistribution};
pub use traits::{Env, GoalEnv, Step};
pub use vec::{VecPathWorld, VecStep};
pub use world::{reward_fn, PathWorld};
