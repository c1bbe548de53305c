//! [`ExperimentPlan`]: a comparison as a library. An [`ExperimentSpec`] (what is asked for:
//! a preset, algorithms, maps, seeds, configurations, planners) becomes a plan (the maps
//! loaded and checked, every run's configuration resolved, the job grid, the manifest),
//! which [`ExperimentPlan::run`] carries out: the manifest written, the classical planners
//! first (alone on the machine, so their times are not those of a busy one), then the
//! training runs `workers` at a time; resumable (finished runs and planner records are read
//! back, interrupted runs go on from their last checkpoint) and stoppable (the `stop` test),
//! reporting progress through [`Event`]s.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rlpath_map::Map;
use rlpath_planners::{load_validated_map, PlannerKind};
use rlpath_train::{timestamp, Algo, DirLock, RunConfig};

use crate::error::ExperimentError;
use crate::jobs::{job_dir, run_jobs, Job, JobResult};
use crate::manifest::{Machine, Manifest, ManifestMap};
use crate::planner_runs::{plan_or_resume, planner_seeds, PlannerRecord};

/// Shorthands for whole experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// The paper's three algorithms in its own formulation (ddpg, sac-v1, her-sac-v1) on
    /// `maps/map1.toml` and `maps/map2.toml` with `configs/paper`.
    Paper,
    /// The same experiment with `configs/paper-plus`: the paper's protocol with rlpath's
    /// range readings and exploring starts added.
    PaperPlus,
}

impl Preset {
    /// The name written to the manifest, as given on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::PaperPlus => "paper-plus",
        }
    }

    /// The bundled configuration directory of the preset (from the repository's root).
    pub fn config_dir(self) -> &'static str {
        match self {
            Preset::Paper => "configs/paper",
            Preset::PaperPlus => "configs/paper-plus",
        }
    }

    /// The paper's algorithms, in its order.
    pub fn algos(self) -> [Algo; 3] {
        [Algo::Ddpg, Algo::SacV1, Algo::HerSacV1]
    }

    /// The paper's maps (from the repository's root).
    pub fn maps(self) -> [&'static str; 2] {
        ["maps/map1.toml", "maps/map2.toml"]
    }
}

/// What an experiment asks for, as the command line gives it.
#[derive(Clone, Debug)]
pub struct ExperimentSpec {
    /// A preset; the explicit fields add to it (`algos`) or replace it (`maps`,
    /// `config_dir`).
    pub preset: Option<Preset>,
    pub algos: Vec<Algo>,
    /// Map files.
    pub maps: Vec<PathBuf>,
    /// Seeds `0..seeds` of every algorithm and map.
    pub seeds: u64,
    /// Training episodes of every run (`--set episodes=N`).
    pub episodes: Option<usize>,
    /// A directory of per-algorithm configurations (`{dir}/{algo}.toml`).
    pub config_dir: Option<PathBuf>,
    /// `key=value` overrides of every run.
    pub sets: Vec<String>,
    /// Runs at a time (`None`: the number of cores).
    pub workers: Option<usize>,
    pub planners: Vec<PlannerKind>,
    /// Grid cell size of the astar planner.
    pub resolution: f64,
    /// The results directory.
    pub out: PathBuf,
}

/// A map of the experiment, with its exact shortest path's length.
#[derive(Clone, Debug)]
pub struct PlanMap {
    pub map: Arc<Map>,
    pub file: PathBuf,
    pub optimal_path_length: f64,
}

/// What [`ExperimentPlan::run`] reports as it goes.
pub enum Event<'a> {
    /// A planning run is done (or was read back: `reused`).
    Planned {
        record: &'a PlannerRecord,
        reused: bool,
    },
    /// A training run ended (or was read back, or stopped, or failed).
    RunEnded { job: &'a Job, result: &'a JobResult },
}

/// How an experiment's runs ended.
pub struct Outcome {
    /// In job order.
    pub results: Vec<JobResult>,
    /// Runs trained now or read back.
    pub finished: usize,
    /// Runs stopped by the `stop` test, or never started.
    pub stopped: usize,
    pub failed: usize,
}

/// An experiment ready to run: its maps, runs, planners and manifest.
pub struct ExperimentPlan {
    pub maps: Vec<PlanMap>,
    pub jobs: Vec<Job>,
    pub planners: Vec<PlannerKind>,
    pub seeds: u64,
    pub resolution: f64,
    /// Runs at a time.
    pub workers: usize,
    pub out: PathBuf,
    pub manifest: Manifest,
}

fn usage(message: impl Into<String>) -> ExperimentError {
    ExperimentError::Usage(message.into())
}

impl ExperimentPlan {
    /// Expands the preset, loads and checks every map (its goal must be reachable; names
    /// must differ, they name the runs), resolves every run's configuration and builds the
    /// job grid and the manifest (`argv` is the command line, kept in it).
    ///
    /// # Errors
    /// [`ExperimentError::Usage`] or [`ExperimentError::Config`] for what cannot be run as
    /// asked, [`ExperimentError::Map`] for an unusable map.
    pub fn new(mut spec: ExperimentSpec, argv: Vec<String>) -> Result<Self, ExperimentError> {
        if let Some(preset) = spec.preset {
            let mut algos = preset.algos().to_vec();
            let extra: Vec<Algo> = spec
                .algos
                .iter()
                .copied()
                .filter(|a| !algos.contains(a))
                .collect();
            algos.extend(extra);
            spec.algos = algos;
            if spec.maps.is_empty() {
                spec.maps = preset.maps().map(PathBuf::from).to_vec();
            }
            if spec.config_dir.is_none() {
                spec.config_dir = Some(preset.config_dir().into());
            }
        }
        if spec.algos.is_empty() || spec.maps.is_empty() || spec.seeds == 0 {
            return Err(usage("compare needs --algos, --maps and --seeds >= 1"));
        }
        if !(spec.resolution.is_finite() && spec.resolution > 0.0) {
            return Err(usage(format!(
                "--resolution must be a positive number, found {}",
                spec.resolution
            )));
        }
        let mut maps: Vec<PlanMap> = Vec::new();
        for p in &spec.maps {
            let (m, plan) = load_validated_map(p)?;
            if maps.iter().any(|o| o.map.name() == m.name()) {
                return Err(usage(format!(
                    "{}: a second map named `{}`: map names must differ (they name the runs)",
                    p.display(),
                    m.name()
                )));
            }
            maps.push(PlanMap {
                map: Arc::new(m),
                file: p.clone(),
                optimal_path_length: plan.length,
            });
        }
        let mut sets = spec.sets.clone();
        if let Some(e) = spec.episodes {
            sets.push(format!("episodes={e}"));
        }
        let mut jobs = Vec::new();
        for &algo in &spec.algos {
            let file = spec
                .config_dir
                .as_ref()
                .map(|d| d.join(format!("{}.toml", algo.name())));
            if let Some(f) = &file {
                if !f.is_file() {
                    return Err(usage(format!(
                        "{}: no configuration for `{algo}` in --config-dir",
                        f.display()
                    )));
                }
            }
            for m in &maps {
                for seed in 0..spec.seeds {
                    let mut s = sets.clone();
                    s.push(format!("seed={seed}"));
                    let config = RunConfig::resolve(Some(algo), file.as_deref(), &s)?;
                    jobs.push(Job {
                        map: m.map.clone(),
                        optimal_path_length: m.optimal_path_length,
                        dir: job_dir(&spec.out, m.map.name(), algo, seed),
                        config,
                    });
                }
            }
        }
        let workers = spec
            .workers
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let manifest = Manifest {
            rlpath_version: env!("CARGO_PKG_VERSION").to_string(),
            argv,
            started: timestamp(),
            working_directory: std::env::current_dir()
                .map_or_else(|_| String::new(), |d| d.display().to_string()),
            preset: spec.preset.map(|p| p.name().to_string()),
            algos: spec.algos.iter().map(|a| a.name().to_string()).collect(),
            maps: maps
                .iter()
                .map(|m| ManifestMap {
                    name: m.map.name().to_string(),
                    file: m.file.display().to_string(),
                    optimal_path_length: m.optimal_path_length,
                })
                .collect(),
            seeds: spec.seeds,
            episodes: spec.episodes,
            config_dir: spec.config_dir.as_ref().map(|d| d.display().to_string()),
            sets,
            planners: spec.planners.iter().map(|k| k.name().to_string()).collect(),
            planner_resolution: spec.resolution,
            jobs: workers,
            out: spec.out.display().to_string(),
            machine: Machine::detect(),
        };
        Ok(Self {
            maps,
            jobs,
            planners: spec.planners,
            seeds: spec.seeds,
            resolution: spec.resolution,
            workers,
            out: spec.out,
            manifest,
        })
    }

    /// The results directory.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Runs the experiment in its results directory, which it locks for the whole time (a
    /// second experiment on it refuses at once): writes the manifest, plans with every
    /// classical planner, then trains every run. Once `stop()` is true no new run or
    /// planning starts and running runs end at their next episode boundary.
    ///
    /// # Errors
    /// A results directory that cannot be made or locked, a manifest or planner record
    /// that cannot be written. A run that fails is a [`JobResult::Failed`], not an error.
    pub fn run(
        &self,
        stop: &(dyn Fn() -> bool + Sync),
        on_event: &(dyn Fn(Event<'_>) + Sync),
    ) -> Result<Outcome, ExperimentError> {
        let runs_dir = self.out.join("runs");
        std::fs::create_dir_all(&runs_dir).map_err(|e| ExperimentError::io(&runs_dir, e))?;
        // One experiment per results directory at a time; held until the end.
        let _lock = DirLock::acquire(&self.out)?;
        self.manifest.write(&self.out)?;
        'planning: for &kind in &self.planners {
            for m in &self.maps {
                for seed in planner_seeds(kind, self.seeds) {
                    if stop() {
                        break 'planning;
                    }
                    let (record, reused) = plan_or_resume(
                        &self.out,
                        &m.map,
                        m.optimal_path_length,
                        kind,
                        self.resolution,
                        seed,
                    )?;
                    on_event(Event::Planned {
                        record: &record,
                        reused,
                    });
                }
            }
        }
        let results = run_jobs(&self.jobs, self.workers, stop, &|i, result| {
            on_event(Event::RunEnded {
                job: &self.jobs[i],
                result,
            });
        });
        let (mut finished, mut failed, mut stopped) = (0, 0, 0);
        for r in &results {
            match r {
                JobResult::Trained(_) | JobResult::Resumed(_) => finished += 1,
                JobResult::Interrupted(_) | JobResult::NotStarted => stopped += 1,
                JobResult::Failed(_) => failed += 1,
            }
        }
        Ok(Outcome {
            results,
            finished,
            stopped,
            failed,
        })
    }
}
