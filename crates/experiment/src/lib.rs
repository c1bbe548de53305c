//! rlpath-experiment: many runs. What `rlpath compare` does, as a library.
//!
//! - [`ExperimentPlan`]: an [`ExperimentSpec`] (algorithms x maps x seeds, a [`Preset`],
//!   configurations, planners) planned and run: scheduling, resume, interrupts, progress
//!   as [`Event`]s ([`plan`]).
//! - [`jobs`]: training runs in parallel, resumable and stoppable ([`run_jobs`], [`Job`],
//!   [`JobResult`]).
//! - [`planner_runs`]: timed classical-planner runs kept as [`PlannerRecord`]s.
//! - [`table`]: the comparison table, the paper's Table 4 over seeds with the planners
//!   beside the learners ([`Row`]).
//! - [`results`]: a results directory read back ([`load_results`]); [`manifest`]: its
//!   `compare.json` ([`Manifest`]).
//! - [`benchmark`]: policies and planners on the same episodes (suites of map files,
//!   families, MovingAI scenarios), with success, collision and time-out rates and SPL.
//! - [`navigate`]: a trained policy run on any map ([`Navigator`]), alone or under exact
//!   or A* subgoals ([`Subgoals`]), with or without the shield ([`Control`]).
//! - [`single`]: one run as `rlpath train` makes it, new or resumed ([`SingleRun`]).
//! - [`ExperimentError`].
//!
//! One run is `rlpath-train`'s; figures and `report.html` are `rlpath-report`'s.

pub mod benchmark;
pub mod error;
pub mod jobs;
pub mod manifest;
pub mod navigate;
pub mod plan;
pub mod planner_runs;
pub mod results;
pub mod single;
pub mod table;

pub use error::ExperimentError;
pub use jobs::{job_dir, run_jobs, Job, JobResult};
pub use manifest::{shell_join, shell_quote, Machine, Manifest, ManifestMap, MANIFEST};
pub use navigate::{Control, NavEpisode, Navigator, Subgoals};
pub use plan::{Event, ExperimentPlan, ExperimentSpec, Outcome, PlanMap, Preset};
pub use planner_runs::{
    map_hash, plan_or_resume, planner_record_path, planner_seeds, run_planner, PlannerRecord,
};
pub use results::{load_results, load_run, LoadedRun, Results};
pub use single::{Resumed, SingleRun, Trained};
pub use table::{planner_rows, table, table_markdown, write_table, Row, RowKind, TABLE_HEADER};
