//! `rlpath compare`: every algorithm x map x seed, in parallel, resumable, and the table.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rlpath_planners::load_validated_map;
use rlpath_train::{job_dir, run_jobs, table, write_table, Algo, Job, JobResult, RunConfig};
use serde_json::json;

use super::output::print_json;
use super::UsageError;

/// Shorthands for whole experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// The paper's three algorithms in its own formulation (ddpg, sac-v1, her-sac-v1) on
    /// maps/map1.toml and maps/map2.toml with configs/paper (paths from the working
    /// directory: run it from the repository's root). `--algos` adds algorithms beside them.
    Paper,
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
    /// Results directory: runs/ inside it, and table.md, table.csv.
    #[arg(long, default_value = "results/compare")]
    pub out: PathBuf,
    /// Print the table rows as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(mut args: Args) -> anyhow::Result<ExitCode> {
    if args.preset == Some(Preset::Paper) {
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
            args.config_dir = Some("configs/paper".into());
        }
    }
    if args.algos.is_empty() || args.maps.is_empty() || args.seeds == 0 {
        return Err(UsageError("compare needs --algos, --maps and --seeds >= 1".into()).into());
    }
    let mut maps = Vec::new();
    for p in &args.maps {
        let (m, plan) = load_validated_map(p)?;
        maps.push((Arc::new(m), plan.length));
    }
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
    std::fs::create_dir_all(args.out.join("runs"))?;
    let workers = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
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
    let results = run_jobs(&jobs, workers, &|i, r| {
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
    let mut summaries = Vec::new();
    let mut failures = 0;
    for r in results {
        match r {
            JobResult::Trained(s) | JobResult::Resumed(s) => summaries.push(s),
            JobResult::Failed(_) => failures += 1,
        }
    }
    let rows = table(&summaries);
    write_table(&args.out, &rows)?;
    if args.json {
        print_json(
            &json!({ "out": args.out.display().to_string(), "rows": rows, "failed_runs": failures }),
        );
    } else {
        print!("{}", std::fs::read_to_string(args.out.join("table.md"))?);
        println!(
            "wrote {} and table.csv",
            args.out.join("table.md").display()
        );
    }
    Ok(if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
