//! Many runs at once: every algorithm x map x seed as an independent single-threaded run,
//! `workers` at a time, each a normal run directory `{out}/runs/{map}__{algo}__{seed}/` (the
//! table over seeds is in [`crate::table`]).
//!
//! Resumable: a run whose `summary.json` exists and says `complete` is read back instead of
//! trained again; a run interrupted half-way goes on from its last checkpoint's
//! `state.bin` (when it was made by the same algorithm and configuration), ending exactly
//! as if it had not stopped; any other run is trained from the start.
//!
//! Stoppable: when the `stop` test of [`run_jobs`] turns true, no new run starts and every
//! running one ends at its next episode boundary, its summary marked incomplete.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use rlpath_map::Map;
use rlpath_train::Trainer;
use rlpath_train::{finished, Algo, Callback, RunConfig, RunDir, StopWhen, Summary, TrainError};

/// One run of a comparison: its configuration (with its algorithm and seed), map and
/// directory.
#[derive(Clone)]
pub struct Job {
    pub map: Arc<Map>,
    pub optimal_path_length: f64,
    pub config: RunConfig,
    pub dir: PathBuf,
}

impl Job {
    pub fn algo(&self) -> Algo {
        self.config.algo
    }

    pub fn seed(&self) -> u64 {
        self.config.seed
    }
}

/// The run directory of `algo` on `map` with `seed` under `out`.
pub fn job_dir(out: &Path, map: &str, algo: Algo, seed: u64) -> PathBuf {
    out.join("runs")
        .join(format!("{map}__{}__{seed}", algo.name()))
}

/// How a job ended.
pub enum JobResult {
    /// Trained in this call.
    Trained(Summary),
    /// Read back from an earlier call.
    Resumed(Summary),
    /// Stopped early by the `stop` test: its run directory holds an incomplete summary.
    Interrupted(Summary),
    /// Never started: `stop` was true before its turn came.
    NotStarted,
    Failed(TrainError),
}

/// Runs `jobs` on `workers` threads, each run's updates on as many threads as the cores
/// left per worker allow (at most 2, the two critics; the results do not depend on it:
/// `Trainer::with_threads`); `on_done(index, &result)` is called as each finishes
/// (from the worker's thread). Once `stop()` returns true no further job starts (those
/// left are [`JobResult::NotStarted`], without a call to `on_done`) and running jobs stop
/// at their next episode boundary ([`JobResult::Interrupted`]). Returns the results in job
/// order.
pub fn run_jobs(
    jobs: &[Job],
    workers: usize,
    stop: &(dyn Fn() -> bool + Sync),
    on_done: &(dyn Fn(usize, &JobResult) + Sync),
) -> Vec<JobResult> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<JobResult>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let workers = workers.max(1).min(jobs.len().max(1));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = (cores / workers).clamp(1, 2);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                if stop() {
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(JobResult::NotStarted);
                    }
                    continue;
                }
                let r = run_one(job, stop, threads);
                on_done(i, &r);
                if let Ok(mut all) = results.lock() {
                    all[i] = Some(r);
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|r| {
            r.unwrap_or(JobResult::Failed(TrainError::Io {
                path: PathBuf::new(),
                source: std::io::Error::other("a worker thread panicked"),
            }))
        })
        .collect()
}

fn run_one(job: &Job, stop: &(dyn Fn() -> bool + Sync), threads: usize) -> JobResult {
    if let Some(s) = finished(&job.dir) {
        return JobResult::Resumed(s);
    }
    let result = (|| -> Result<Summary, TrainError> {
        // Locks the directory; an interrupted attempt of the same run is resumed from its
        // last checkpoint, anything else there is cleared first.
        let (mut rundir, state) = RunDir::open_or_resume(job.dir.clone(), &job.config, &job.map)?;
        let trainer = Trainer::new(job.config.clone(), job.map.clone(), job.optimal_path_length)?
            .with_threads(threads);
        let mut stopper = StopWhen(stop);
        let outcome = {
            let mut cbs: [&mut dyn Callback; 2] = [&mut rundir, &mut stopper];
            match state {
                Some(st) => trainer.resume(st, &mut cbs)?,
                None => trainer.run(&mut cbs)?,
            }
        };
        if let Some(e) = rundir.take_error() {
            return Err(e);
        }
        Ok(outcome.summary)
    })();
    match result {
        Ok(s) if !s.complete && stop() => JobResult::Interrupted(s),
        Ok(s) => JobResult::Trained(s),
        Err(e) => JobResult::Failed(e),
    }
}
