//! rlpath-train: one training run, and every file it writes.
//!
//! - [`Trainer`]: the one off-policy loop for every [`Algo`], in named steps (restore,
//!   collect, learn, evaluate, checkpoint, summarise; see [`trainer`]); [`Outcome`].
//! - [`RunConfig`]: the whole configuration (TOML; defaults < file < `--set`, see
//!   [`config`]), always with its algorithm; [`ConfigError`].
//! - [`learner`]: the agent a configuration builds, and its discount.
//! - [`Callback`]: where records go ([`RunDir`] writes a run directory; [`Recorder`] keeps
//!   them in memory; [`StopWhen`] stops a run); [`EpisodeRecord`], [`EvalRecord`],
//!   [`UpdateInfo`], [`Summary`], [`History`].
//! - [`TrainState`]: the loop's whole state at a checkpoint, which [`Trainer::resume`]
//!   goes on from bit for bit; [`Streams`]: the run's five random streams.
//! - [`files`]: a run directory's files in one home ([`RunDir`], [`SavedRun`],
//!   `checkpoint.safetensors`, `state.bin`, the record files), each headed by the same
//!   [`RunIdentity`] and checked by [`RunIdentity::check`]; [`DirLock`]: one writer per
//!   directory.
//! - [`Diagnosis`]: why a run on one map ended without reaching its goal, and what to try.
//! - [`metrics`]: `solved_at`, `convergence_start`, `eventual_convergence`.
//! - [`greedy_rollout`]: the evaluation episode; [`saved_run_rollout`]: a saved run's
//!   greedy episode.
//!
//! Many runs (comparisons, tables, planners beside them) are `rlpath-experiment`'s.

pub mod algo;
pub mod callback;
pub mod config;
pub mod diagnosis;
pub mod error;
pub mod eval;
pub mod files;
pub mod identity;
pub mod learner;
pub mod lock;
pub mod metrics;
pub mod records;
pub mod state;
pub mod streams;
pub mod trainer;

pub use algo::Algo;
pub use callback::{Callback, Recorder, RunStart, Snapshot, StopWhen};
pub use config::{ConfigError, RunConfig, Schedule, TrainConfig, Warmup};
pub use diagnosis::Diagnosis;
pub use error::TrainError;
pub use eval::{greedy_rollout, saved_run_rollout, Rollout};
pub use files::{finished, timestamp, Resume, RunDir, SavedRun, StateError, STATE_FILE};
pub use identity::{RunFile, RunIdentity};
pub use lock::{DirLock, LOCK_FILE};
pub use records::{EpisodeRecord, EvalRecord, History, Summary, UpdateInfo};
pub use state::{BestPolicy, TrainState};
pub use streams::Streams;
pub use trainer::{Outcome, Trainer};
