//! rlpath-replay: the replay buffers of the off-policy agents.
//!
//! - [`ReplayBuffer`]: a uniform ring buffer of single [`Transition`]s (plain experience
//!   replay; measured beside HER in the benchmarks, not used by the trainer: see its
//!   module).
//! - [`HerBuffer`]: hindsight experience replay over whole [`Episode`]s, relabelling goals
//!   at sample time ([`GoalStrategy`] `future` / `final` / `episode` / `random`, `k`) and
//!   recomputing rewards through the environment's pure
//!   [`RewardFn`](rlpath_env::RewardFn); configured by [`HerConfig`] with a [`Capacity`]
//!   in transitions or episodes. Its state lives in an [`EpisodeStore`] (a ring of
//!   [`StoredEpisode`]s with `O(log E)` uniform transition sampling).
//! - [`Batch`] (from `rlpath-core`): the minibatch both buffers fill in place (named
//!   fields, row-major, `terminated` kept apart from time-outs); [`HerSample`] /
//!   [`GoalSource`] describe where each relabelled row came from.
//! - [`priority`]: prioritised replay over a [`HerBuffer`]'s transitions (an option,
//!   [`PriorityConfig`]).
//! - [`Error`] / [`ErrorKind`]: every bad input is an error, never a panic.
//!
//! Buffer states serialize with serde (points as `[f64; 2]`) for resuming runs.

pub mod episode;
pub mod error;
pub mod her;
pub mod her_config;
pub mod priority;
pub mod store;
pub mod transition;

pub use episode::{Episode, StoredEpisode};
pub use error::{Error, ErrorKind};
pub use her::{GoalSource, HerBuffer, HerSample};
pub use her_config::{Capacity, GoalStrategy, HerConfig, Symmetry};
pub use priority::{PriorityConfig, PriorityState};
pub use store::EpisodeStore;
pub use transition::{ReplayBuffer, Transition};

pub use rlpath_core::{Batch, BatchError};
