//! Many runs at once: every algorithm x map x seed as an independent single-threaded run,
//! `jobs` at a time, each a normal run directory `{out}/runs/{map}__{algo}__{seed}/`, and the
//! table of the paper's Table 4 over seeds.
//!
//! Resumable: a run whose `summary.json` exists and says `complete` is read back instead of
//! trained again; any other run (never started, or interrupted half-way) is trained from
//! the start, so nothing is half-counted.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use rlpath_map::{write_atomic, Map};

use crate::algo::Algo;
use crate::callback::Callback;
use crate::config::RunConfig;
use crate::error::TrainError;
use crate::records::Summary;
use crate::rundir::RunDir;
use crate::trainer::Trainer;

/// One run of a comparison.
#[derive(Clone)]
pub struct Job {
    pub algo: Algo,
    pub map: Arc<Map>,
    pub optimal_path_length: f64,
    pub config: RunConfig,
    pub dir: PathBuf,
}

/// The run directory of `algo` on `map` with `seed` under `out`.
pub fn job_dir(out: &Path, map: &str, algo: Algo, seed: u64) -> PathBuf {
    out.join("runs")
        .join(format!("{map}__{}__{seed}", algo.name()))
}

/// The summary of a finished run in `dir`, if it has one and it is complete.
pub fn finished(dir: &Path) -> Option<Summary> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let s: Summary = serde_json::from_str(&text).ok()?;
    s.complete.then_some(s)
}

/// How a job ended.
pub enum JobResult {
    /// Trained in this call.
    Trained(Summary),
    /// Read back from an earlier call.
    Resumed(Summary),
    Failed(TrainError),
}

/// Runs `jobs` on `workers` threads; `on_done(index, &result)` is called as each finishes
/// (from the worker's thread). Returns the results in job order.
pub fn run_jobs(
    jobs: &[Job],
    workers: usize,
    on_done: &(dyn Fn(usize, &JobResult) + Sync),
) -> Vec<JobResult> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<JobResult>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..workers.max(1).min(jobs.len().max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                let r = run_one(job);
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

fn run_one(job: &Job) -> JobResult {
    if let Some(s) = finished(&job.dir) {
        return JobResult::Resumed(s);
    }
    let result = (|| -> Result<Summary, TrainError> {
        std::fs::create_dir_all(&job.dir).map_err(|source| TrainError::Io {
            path: job.dir.clone(),
            source,
        })?;
        // A half-finished earlier attempt: its summary must not survive this one.
        let stale = job.dir.join("summary.json");
        if stale.exists() {
            std::fs::remove_file(&stale).map_err(|source| TrainError::Io {
                path: stale,
                source,
            })?;
        }
        let obs_dim = rlpath_env::PathWorld::with_observation(
            job.map.clone(),
            job.config.env.clone(),
            job.config.observation.clone(),
        )
        .map(|e| rlpath_env::Env::obs_dim(&e))?;
        let mut rundir = RunDir::open(job.dir.clone(), job.algo, &job.config, &job.map, obs_dim)?;
        let trainer = Trainer::new(
            job.algo,
            job.config.clone(),
            job.map.clone(),
            job.optimal_path_length,
        )?;
        let outcome = {
            let mut cbs: [&mut dyn Callback; 1] = [&mut rundir];
            trainer.run(&mut cbs)?
        };
        if let Some(e) = rundir.take_error() {
            return Err(e);
        }
        Ok(outcome.summary)
    })();
    match result {
        Ok(s) => JobResult::Trained(s),
        Err(e) => JobResult::Failed(e),
    }
}

/// Mean and sample standard deviation.
fn mean_std(v: &[f64]) -> Option<(f64, f64)> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Some((m, var.sqrt()))
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len();
    Some(if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    })
}

/// One row of the comparison table: an algorithm on a map over its seeds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    pub algo: String,
    pub map: String,
    pub seeds: usize,
    pub episodes: usize,
    pub solved: usize,
    pub final_success: usize,
    pub convergence_start: String,
    pub eventual_convergence: String,
    pub median_solved_at: String,
    pub path_length: String,
    pub optimal_path_length: f64,
    pub path_over_optimal: String,
    pub wall_seconds: String,
}

/// `mean ± std` of the defined values, with "k/n" when some seeds have none.
fn cell(values: &[Option<f64>], digits: usize) -> String {
    let defined: Vec<f64> = values.iter().flatten().copied().collect();
    let n = values.len();
    match mean_std(&defined) {
        None => format!("0/{n} defined"),
        Some((m, s)) => {
            let body = format!("{m:.digits$} ± {s:.digits$}");
            if defined.len() == n {
                body
            } else {
                format!("{body} ({}/{n})", defined.len())
            }
        }
    }
}

/// The table's rows from finished summaries, grouped by (algo, map) in first-seen order.
pub fn table(summaries: &[Summary]) -> Vec<Row> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for s in summaries {
        let k = (s.algo.clone(), s.map.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(algo, map)| {
            let g: Vec<&Summary> = summaries
                .iter()
                .filter(|s| s.algo == algo && s.map == map)
                .collect();
            let f = |x: Option<usize>| x.map(|v| v as f64);
            let solved: Vec<Option<f64>> = g.iter().map(|s| f(s.solved_at)).collect();
            let mut solved_vals: Vec<f64> = solved.iter().flatten().copied().collect();
            let ok: Vec<&&Summary> = g.iter().filter(|s| s.final_success).collect();
            Row {
                seeds: g.len(),
                episodes: g.first().map_or(0, |s| s.episodes),
                solved: solved_vals.len(),
                final_success: ok.len(),
                convergence_start: cell(
                    &g.iter().map(|s| f(s.convergence_start)).collect::<Vec<_>>(),
                    0,
                ),
                eventual_convergence: cell(
                    &g.iter()
                        .map(|s| f(s.eventual_convergence))
                        .collect::<Vec<_>>(),
                    0,
                ),
                median_solved_at: median(&mut solved_vals).map_or_else(
                    || format!("0/{} solved", g.len()),
                    |m| {
                        format!(
                            "{m:.0} ({}/{} solved)",
                            solved.iter().flatten().count(),
                            g.len()
                        )
                    },
                ),
                path_length: cell(
                    &g.iter()
                        .map(|s| s.final_success.then_some(s.final_path_length))
                        .collect::<Vec<_>>(),
                    3,
                ),
                optimal_path_length: g.first().map_or(f64::NAN, |s| s.optimal_path_length),
                path_over_optimal: cell(
                    &g.iter()
                        .map(|s| s.path_length_over_optimal)
                        .collect::<Vec<_>>(),
                    4,
                ),
                wall_seconds: cell(
                    &g.iter().map(|s| Some(s.wall_seconds)).collect::<Vec<_>>(),
                    1,
                ),
                algo,
                map,
            }
        })
        .collect()
}

/// `table.md` and `table.csv` into `out`.
pub fn write_table(out: &Path, rows: &[Row]) -> Result<(), TrainError> {
    let mut md = String::from(
        "| algorithm | map | seeds | training rounds | convergence start | eventual convergence | \
         median solved at | final success | path length | optimal | path / optimal | wall s |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {}/{} | {} | {:.3} | {} | {} |\n",
            r.algo,
            r.map,
            r.seeds,
            r.episodes,
            r.convergence_start,
            r.eventual_convergence,
            r.median_solved_at,
            r.final_success,
            r.seeds,
            r.path_length,
            r.optimal_path_length,
            r.path_over_optimal,
            r.wall_seconds
        );
    }
    let io = |path: PathBuf| move |source| TrainError::Io { path, source };
    let p = out.join("table.md");
    write_atomic(&p, md.as_bytes()).map_err(io(p.clone()))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| TrainError::Io {
            path: out.join("table.csv"),
            source: std::io::Error::other(e.to_string()),
        })?;
    }
    let bytes = w.into_inner().map_err(|e| TrainError::Io {
        path: out.join("table.csv"),
        source: std::io::Error::other(e.to_string()),
    })?;
    let p = out.join("table.csv");
    write_atomic(&p, &bytes).map_err(io(p.clone()))
}
