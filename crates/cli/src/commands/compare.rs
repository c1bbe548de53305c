//! `rlpath compare`: every algorithm x map x seed, in parallel, resumable, and the table.

use std::path::PathBuf;
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rlpath_experiment::{Event, ExperimentPlan, ExperimentSpec, JobResult, Preset};
use rlpath_planners::{GridAstar, PlannerKind};
use rlpath_report::{generate, REPORT_HTML};
use rlpath_train::Algo;
use serde_json::json;

use super::output::print_json;
use super::planner_arg::planner_parser;
use crate::interrupt;

/// Shorthands for whole experiments (the flag's values).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PresetArg {
    /// The paper's three algorithms in its own formulation (ddpg, sac-v1, her-sac-v1) on
    /// maps/map1.toml and maps/map2.toml with configs/paper (paths from the working
    /// directory: run it from the repository's root). `--algos` adds algorithms beside them.
    Paper,
    /// The same experiment with configs/paper-plus: the paper's protocol with rlpath's range
    /// readings and exploring starts added.
    PaperPlus,
}

impl From<PresetArg> for Preset {
    fn from(p: PresetArg) -> Self {
        match p {
            PresetArg::Paper => Preset::Paper,
            PresetArg::PaperPlus => Preset::PaperPlus,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A preset experiment; explicit options add to it (--algos) or replace it (--maps,
    /// --config-dir).
    #[arg(long, value_enum)]
    pub preset: Option<PresetArg>,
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

/// One line about a planning run, for the terminal.
fn planned_line(e: &Event<'_>) -> Option<String> {
    let Event::Planned { record, reused } = e else {
        return None;
    };
    Some(format!(
        "{} {} seed {}: {}{}",
        record.planner,
        record.map,
        record.seed,
        match (&record.failure, record.length) {
            (Some(why), _) => format!("FAILED: {why}"),
            (None, Some(l)) => format!("length {l:.3}, {:.3} ms", record.planning_ms),
            (None, None) => "no path".into(),
        },
        if *reused { " (already done)" } else { "" }
    ))
}

/// One line about a training run that ended, for the terminal (none for one never
/// started).
fn run_line(e: &Event<'_>) -> Option<String> {
    let Event::RunEnded { job, result } = e else {
        return None;
    };
    let (algo, map, seed) = (job.algo(), job.map.name(), job.seed());
    Some(match result {
        JobResult::Trained(s) => format!(
            "{algo} {map} seed {seed}: solved at {}, final {}, {:.1} s",
            s.solved_at.map_or("never".into(), |e| e.to_string()),
            if s.final_success {
                "success"
            } else {
                "failure"
            },
            s.wall_seconds
        ),
        JobResult::Resumed(_) => format!("{algo} {map} seed {seed}: already done"),
        JobResult::Interrupted(s) => format!(
            "{algo} {map} seed {seed}: stopped after {} episodes (incomplete; a rerun resumes it)",
            s.episodes
        ),
        JobResult::NotStarted => return None,
        JobResult::Failed(e) => format!("{algo} {map} seed {seed}: FAILED: {e}"),
    })
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let argv: Vec<String> = std::env::args().collect();
    let spec = ExperimentSpec {
        preset: args.preset.map(Preset::from),
        algos: args.algos,
        maps: args.maps,
        seeds: args.seeds,
        episodes: args.episodes,
        config_dir: args.config_dir,
        sets: args.sets,
        workers: args.jobs,
        planners: args.planners,
        resolution: args.resolution,
        out: args.out,
    };
    let plan = ExperimentPlan::new(spec, argv)?;
    interrupt::install().map_err(anyhow::Error::msg)?;
    let out = plan.out().to_path_buf();
    let bar = ProgressBar::with_draw_target(
        Some(plan.jobs.len() as u64),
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
    let stop = || interrupt::requested().is_some();
    let on_event = |e: Event<'_>| {
        if let Some(line) = planned_line(&e) {
            if !args.json {
                eprintln!("{line}");
            }
            return;
        }
        if let Some(line) = run_line(&e) {
            // A hidden bar (no terminal) prints nothing: the per-run lines still go to
            // stderr.
            if bar.is_hidden() {
                if !args.json {
                    eprintln!("{line}");
                }
            } else {
                bar.println(line);
            }
        }
        if matches!(e, Event::RunEnded { .. }) {
            bar.inc(1);
        }
    };
    let outcome = plan.run(&stop, &on_event)?;
    bar.finish_and_clear();
    if let Some(sig) = interrupt::requested() {
        let msg = format!(
            "interrupted by {}: {} of {} runs finished, {} stopped or not started; rerun the \
             same command to resume",
            interrupt::signal_name(sig),
            outcome.finished,
            plan.jobs.len(),
            outcome.stopped
        );
        if args.json {
            print_json(&json!({
                "out": out.display().to_string(),
                "interrupted": interrupt::signal_name(sig),
                "finished_runs": outcome.finished,
                "stopped_runs": outcome.stopped,
                "failed_runs": outcome.failed,
            }));
        }
        eprintln!("{msg}");
        return Ok(ExitCode::from(interrupt::exit_code(sig)));
    }
    let report = generate(&out)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        print_json(&json!({
            "out": out.display().to_string(),
            "rows": report.rows,
            "failed_runs": outcome.failed,
            "warnings": report.warnings,
            "files": report.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        print!("{}", std::fs::read_to_string(out.join("table.md"))?);
        println!(
            "wrote {} (with table.csv, {} figures as PNG and SVG, compare.json)",
            out.join(REPORT_HTML).display(),
            report.figures.len()
        );
    }
    Ok(if outcome.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
