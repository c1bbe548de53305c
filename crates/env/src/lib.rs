//! rlpath-env: the PathWorld environment of `shared/PATHWORLD.md`.
//!
//! - [`PathWorld`]: one point robot on a [`Map`](rlpath_map::Map): clipped actions,
//!   swept-segment collision (no tunnelling), blocked moves stay in place, rewards, the
//!   `terminated` / `truncated` split, path length.
//! - [`Env`] / [`GoalEnv`]: the traits later crates program against; [`Step`] is what a
//!   step returns.
//! - [`RewardFn`]: the pure, batchable reward that hindsight relabelling calls.
//! - [`ObservationConfig`] / [`ObservationBuilder`]: `(x, y, gx, gy)` scaled to [-1, 1],
//!   optionally with range sensors.
//! - [`VecPathWorld`] / [`VecStep`]: many instances stepped together (struct of arrays).
//! - [`EnvConfig`]: max_steps, rewards, action bound; [`Error`] for bad actions or settings.

pub mod config;
pub mod error;
pub mod obs;
pub mod reward;
pub mod traits;
pub mod vec;
pub mod world;

pub use config::{ActionClip, EnvConfig};
pub use error::{Error, ErrorKind};
pub use obs::{scale, unscale, ObservationBuilder, ObservationConfig};
pub use reward::RewardFn;
pub use traits::{Env, GoalEnv, Step};
pub use vec::{VecPathWorld, VecStep};
pub use world::{reward_fn, PathWorld};
