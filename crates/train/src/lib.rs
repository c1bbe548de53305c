//! rlpath-train: the off-policy training loop and everything a run writes.
//!
//! - [`Trainer`]: one loop for every [`Algo`] (collect an episode, store it, update on the
//!   paper's per-episode schedule or per step, evaluate greedily every `eval_every`).
//! - [`RunConfig`]: the whole configuration (TOML; defaults < file < `--set`).
//! - [`Callback`]: where records go ([`RunDir`] writes a run directory; [`Recorder`] keeps
//!   them in memory); [`EpisodeRecord`], [`EvalRecord`], [`Summary`], [`History`].
//! - [`TrainState`]: the loop's whole state at a checkpoint (`state.bin`), which
//!   [`Trainer::resume`] goes on from bit for bit; [`DirLock`]: one writer per directory.
//! - [`metrics`]: `solved_at`, `convergence_start`, `eventual_convergence`.
//! - [`greedy_rollout`]: the evaluation episode; [`SavedRun`]: a run directory read back,
//!   [`saved_run_rollout`]: its checkpoint's greedy episode.
//! - [`compare`]: many runs in parallel, resumable and stoppable ([`run_jobs`]);
//!   [`planner_runs`]: timed classical-planner runs kept as [`PlannerRecord`]s;
//!   [`table`]: the comparison table ([`Row`]); [`results`]: a results directory read
//!   back ([`load_results`]).

pub mod algo;
pub mod callback;
pub mod compare;
pub mod config;
pub mod error;
pub mod eval;
pub mod lock;
pub mod metrics;
pub mod planner_runs;
pub mod records;
pub mod results;
pub mod rundir;
pub mod state;
pub mod table;
pub mod trainer;

pub use algo::Algo;
pub use callback::{Callback, Checkpoint, Recorder, RunStart, StopWhen, UpdateInfo};
pub use compare::{finished, job_dir, run_jobs, Job, JobResult};
pub use config::{ConfigError, RunConfig, Schedule, TrainConfig, Warmup};
pub use error::TrainError;
pub use eval::{greedy_rollout, saved_run_rollout, Rollout};
pub use lock::{DirLock, LOCK_FILE};
pub use planner_runs::{
    plan_or_resume, planner_record_path, planner_seeds, run_planner, PlannerRecord,
};
pub use records::{EpisodeRecord, EvalRecord, History, Summary};
pub use results::{load_results, load_run, LoadedRun, Results};
pub use rundir::{CheckpointInfo, Resume, RunDir, SavedRun, CHECKPOINT_FORMAT};
pub use state::{StateError, TrainState, STATE_FILE, STATE_FORMAT};
pub use table::{planner_rows, table, table_markdown, write_table, Row, RowKind, TABLE_HEADER};
pub use trainer::{Outcome, Streams, Trainer};
