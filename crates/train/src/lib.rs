//! rlpath-train: the off-policy training loop and everything a run writes.
//!
//! - [`Trainer`]: one loop for every [`Algo`] (collect an episode, store it, update on the
//!   paper's per-episode schedule or per step, evaluate greedily every `eval_every`).
//! - [`RunConfig`]: the whole configuration (TOML; defaults < file < `--set`).
//! - [`Callback`]: where records go ([`RunDir`] writes a run directory; [`Recorder`] keeps
//!   them in memory); [`EpisodeRecord`], [`EvalRecord`], [`Summary`].
//! - [`metrics`]: `solved_at`, `convergence_start`, `eventual_convergence`.
//! - [`greedy_rollout`]: the evaluation episode; [`SavedRun`]: a run directory read back.

pub mod algo;
pub mod callback;
pub mod compare;
pub mod config;
pub mod error;
pub mod eval;
pub mod metrics;
pub mod records;
pub mod rundir;
pub mod trainer;

pub use algo::Algo;
pub use callback::{Callback, Recorder, RunStart, UpdateInfo};
pub use compare::{finished, job_dir, run_jobs, table, write_table, Job, JobResult, Row};
pub use config::{ConfigError, RunConfig, Schedule, TrainConfig, Warmup};
pub use error::TrainError;
pub use eval::{greedy_rollout, Rollout};
pub use records::{EpisodeRecord, EvalRecord, Summary};
pub use rundir::{CheckpointInfo, RunDir, SavedRun};
pub use trainer::{Outcome, Streams, Trainer};
