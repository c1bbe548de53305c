//! `rlpath compare`: every algorithm x map x seed, in parallel, resumable, and the table.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rlpath::interrupt;
use rlpath::report::manifest::{Machine, Manifest, ManifestMap};
use rlpath::report::{generate, REPORT_HTML};
use rlpath_planners::{load_validated_map, GridAstar, PlannerKind};
use rlpath_train::rundir::timestamp;
use rlpath_train::{
    job_dir, plan_or_resume, planner_seeds, run_jobs, Algo, DirLock, Job, JobResult, RunConfig,
};
use serde_json::json;

use super::output::print_json;
use super::planner_arg::planner_parser;
use super::UsageError;

/// Shorthands for whole experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// The paper's three algorithms in its own formulation (ddpg, sac-v1, her-sac-v1) on
    /// maps/map1.toml and maps/map2.toml with configs/paper (paths from the working
    /// directory: run it from the repository's root). `--algos` adds algorithms beside them.
    Paper,
    /// The same experiment with configs/paper-plus: the paper's protocol with rlpath's range
    /// readings and exploring starts added.
    PaperPlus,
}

impl Preset {
    /// The name written to the manifest, as given on the command line.
    fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::PaperPlus => "paper-plus",
        }
    }

    /// The bundled configuration directory of the preset.
    fn config_dir(self) -> &'static str {
        match self {
            Preset::Paper => "configs/paper",
            Preset::PaperPlus => "configs/paper-plus",
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A preset experiment; explicit options add to it (--algos) or replace it (--maps,
    /// --config-dir).
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// Comma-separated algorithms (see `rlpath train --help`).
    #[arg(long, value_delimiter = ',', value_parser = |s: &str| s.parse::<Algo>())]
    pub algos: Vec<Algo>,
    /// Comma-separated map files.
    #[arg(long, value_delimiter = ',')]
    pub maps: Vec<PathBuf>,
    /// Seeds 0..N for every algorithm and map.
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// Training episodes of every run (same as `--set episodes=N`).
    #[arg(long)]
    pub episodes: Option<usize>,
    /// A directory of per-algorithm configurations (`{dir}/{algo}.toml`, e.g.
    /// configs/paper); without it every run uses rlpath's defaults.
    #[arg(long)]
    pub config_dir: Option<PathBuf>,
    /// Override one configuration key in every run. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Runs at a time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Comma-separated classical planners to add to the table, each on every map:
    /// exact, astar, rrt-star, prm, apf (the sampling planners rrt-star and prm once per
    /// seed 0..N, the others once).
    #[arg(long, value_delimiter = ',', value_parser = planner_parser())]
    pub planners: Vec<PlannerKind>,
    /// Grid cell size of the astar planner, in world units.
    #[arg(long, default_value_t = GridAstar::DEFAULT_RESOLUTION, allow_negative_numbers = true)]
    pub resolution: f64,
    /// Results directory: runs/ and planners/ inside it, compare.json, table.md,
    /// table.csv, the figures (PNG and SVG) and report.html.
    #[arg(long, default_value = "results/compare")]
    pub out: PathBuf,
    /// Print the table rows as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(mut args: Args) -> anyhow::Result<ExitCode> {
    let argv: Vec<String> = std::env::args().collect();
    if let Some(preset) = args.preset {
        let mut algos = vec![Algo::Ddpg, Algo::SacV1, Algo::HerSacV1];
        algos.extend(
            args.algos
                .iter()
                .copied()
                .filter(|a| !matches!(a, Algo::Ddpg | Algo::SacV1 | Algo::HerSacV1)),
        );
        args.algos = algos;
        if args.maps.is_empty() {
            args.maps = vec!["maps/map1.toml".into(), "maps/map2.toml".into()];
        }
        if args.config_dir.is_none() {
            args.config_dir = Some(preset.config_dir().into());
        }
    }
    if args.algos.is_empty() || args.maps.is_empty() || args.seeds == 0 {
        return Err(UsageError("compare needs --algos, --maps and --seeds >= 1".into()).into());
    }
    if !(args.resolution.is_finite() && args.resolution > 0.0) {
        return Err(UsageError(format!(
            "--resolution must be a positive number, found {}",
            args.resolution
        ))
        .into());
    }
    let mut maps = Vec::new();
    for p in &args.maps {
        let (m, plan) = load_validated_map(p)?;
        if maps
            .iter()
            .any(|(o, _): &(Arc<rlpath_map::Map>, f64)| o.name() == m.name())
        {
            return Err(UsageError(format!(
                "{}: a second map named `{}`: map names must differ (they name the runs)",
                p.display(),
                m.name()
            ))
            .into());
        }
        maps.push((Arc::new(m), plan.length));
    }
    interrupt::install().map_err(anyhow::Error::msg)?;
    let mut sets = args.sets.clone();
    if let Some(e) = args.episodes {
        sets.push(format!("episodes={e}"));
    }
    let mut jobs = Vec::new();
    for &algo in &args.algos {
        let file = args
            .config_dir
            .as_ref()
            .map(|d| d.join(format!("{}.toml", algo.name())));
        if let Some(f) = &file {
            if !f.is_file() {
                return Err(UsageError(format!(
                    "{}: no configuration for `{algo}` in --config-dir",
                    f.display()
                ))
                .into());
            }
        }
        for (map, optimal) in &maps {
            for seed in 0..args.seeds {
                let mut s = sets.clone();
                s.push(format!("seed={seed}"));
                let config = RunConfig::resolve(file.as_deref(), &s)
                    .map_err(|e| UsageError(e.to_string()))?;
                jobs.push(Job {
                    algo,
                    map: map.clone(),
                    optimal_path_length: *optimal,
                    dir: job_dir(&args.out, map.name(), algo, seed),
                    config,
                });
            }
        }
    }
    let runs_dir = args.out.join("runs");
    std::fs::create_dir_all(&runs_dir)
        .with_context(|| format!("cannot create {}", runs_dir.display()))?;
    // One comparison per results directory at a time; held until the end.
    let _lock = DirLock::acquire(&args.out)?;
    let workers = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let manifest = Manifest {
        rlpath_version: env!("CARGO_PKG_VERSION").to_string(),
        argv,
        started: timestamp(),
        working_directory: std::env::current_dir()
            .map_or_else(|_| String::new(), |d| d.display().to_string()),
        preset: args.preset.map(|p| p.name().to_string()),
        algos: args.algos.iter().map(|a| a.name().to_string()).collect(),
        maps: maps
            .iter()
            .zip(&args.maps)
            .map(|((m, optimal), file)| ManifestMap {
                name: m.name().to_string(),
                file: file.display().to_string(),
                optimal_path_length: *optimal,
            })
            .collect(),
        seeds: args.seeds,
        episodes: args.episodes,
        config_dir: args.config_dir.as_ref().map(|d| d.display().to_string()),
        sets,
        planners: args.planners.iter().map(|k| k.name().to_string()).collect(),
        planner_resolution: args.resolution,
        jobs: workers,
        out: args.out.display().to_string(),
        machine: Machine::detect(),
    };
    manifest.write(&args.out)?;
    let stop = || interrupt::requested().is_some();
    // Planners first, alone on the machine, so their times are not those of a busy one.
    for &kind in &args.planners {
        for (map, optimal) in &maps {
            for seed in planner_seeds(kind, args.seeds) {
                if stop() {
                    break;
                }
                let (rec, reused) =
                    plan_or_resume(&args.out, map, *optimal, kind, args.resolution, seed)?;
                if !args.json {
                    eprintln!(
                        "{kind} {} seed {seed}: {}{}",
                        map.name(),
                        match (&rec.failure, rec.length) {
                            (Some(why), _) => format!("FAILED: {why}"),
                            (None, Some(l)) => format!("length {l:.3}, {:.3} ms", rec.planning_ms),
                            (None, None) => "no path".into(),
                        },
                        if reused { " (already done)" } else { "" }
                    );
                }
            }
        }
    }
    let bar = ProgressBar::with_draw_target(
        Some(jobs.len() as u64),
        if args.json {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    bar.set_style(
        ProgressStyle::with_template(
            "compare [{elapsed_precise}] {wide_bar} {pos}/{len} runs, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let results = run_jobs(&jobs, workers, &stop, &|i, r| {
        let j = &jobs[i];
        let line = match r {
            JobResult::Trained(s) => format!(
                "{} {} seed {}: solved at {}, final {}, {:.1} s",
                j.algo,
                j.map.name(),
                j.config.seed,
                s.solved_at.map_or("never".into(), |e| e.to_string()),
                if s.final_success {
                    "success"
                } else {
                    "failure"
                },
                s.wall_seconds
            ),
            JobResult::Resumed(_) => format!(
                "{} {} seed {}: already done",
                j.algo,
                j.map.name(),
                j.config.seed
            ),
            JobResult::Interrupted(s) => format!(
                "{} {} seed {}: stopped after {} episodes (incomplete; a rerun resumes it)",
                j.algo,
                j.map.name(),
                j.config.seed,
                s.episodes
            ),
            JobResult::NotStarted => String::new(),
            JobResult::Failed(e) => format!(
                "{} {} seed {}: FAILED: {e}",
                j.algo,
                j.map.name(),
                j.config.seed
            ),
        };
        // A hidden bar (no terminal) prints nothing: the per-run lines still go to stderr.
        if bar.is_hidden() {
            if !args.json {
                eprintln!("{line}");
            }
        } else {
            bar.println(line);
        }
        bar.inc(1);
    });
    bar.finish_and_clear();
    let (mut done, mut failures, mut stopped) = (0, 0, 0);
    for r in &results {
        match r {
            JobResult::Trained(_) | JobResult::Resumed(_) => done += 1,
            JobResult::Interrupted(_) | JobResult::NotStarted => stopped += 1,
            JobResult::Failed(_) => failures += 1,
        }
    }
    if let Some(sig) = interrupt::requested() {
        let msg = format!(
            "interrupted by {}: {done} of {} runs finished, {stopped} stopped or not started; \
             rerun the same command to resume",
            interrupt::signal_name(sig),
            jobs.len()
        );
        if args.json {
            print_json(&json!({
                "out": args.out.display().to_string(),
                "interrupted": interrupt::signal_name(sig),
                "finished_runs": done,
                "stopped_runs": stopped,
                "failed_runs": failures,
            }));
        }
        eprintln!("{msg}");
        return Ok(ExitCode::from(interrupt::exit_code(sig)));
    }
    let report = generate(&args.out)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        print_json(&json!({
            "out": args.out.display().to_string(),
            "rows": report.rows,
            "failed_runs": failures,
            "warnings": report.warnings,
            "files": report.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        print!("{}", std::fs::read_to_string(args.out.join("table.md"))?);
        println!(
            "wrote {} (with table.csv, {} figures as PNG and SVG, compare.json)",
            args.out.join(REPORT_HTML).display(),
            report.figures.len()
        );
    }
    Ok(if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
