//! Subcommands: argument structs (clap derive) and the code that runs them.

mod benchmark;
mod check_map;
mod compare;
mod eval;
mod gen_maps;
mod navigate;
mod output;
mod paths;
mod plan;
mod planner_arg;
mod progress;
mod render;
mod report;
mod train;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// rlpath: learn mobile-robot path planning with deep reinforcement learning.
///
/// A point robot among rectangular obstacles on a 2-D plane (PathWorld). Maps are TOML
/// files; two are bundled in maps/ (map1.toml, map2.toml, from the HER-SAC paper).
#[derive(Debug, Parser)]
#[command(name = "rlpath", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a map file and print its summary (size, obstacles, optimal path length).
    ///
    /// Exit status 0 when the map is valid, 1 with the error (file, line, field) otherwise.
    CheckMap(check_map::Args),
    /// Plan a path on a map with a classical planner and print its length and waypoints.
    Plan(plan::Args),
    /// Draw a map (obstacles black, start yellow, goal red), optionally with a path.
    Render(render::Args),
    /// Train an agent on a map; writes a run directory (configuration, episodes.csv,
    /// evals.csv, summary.json, checkpoint, path.png, curves.png).
    ///
    /// Ctrl-C (SIGINT) or SIGTERM stops it at the next episode boundary: the checkpoint
    /// and records are written, summary.json says complete = false, exit status 130 / 143.
    /// `--resume RUN_DIR` goes on with a stopped or killed run from its last checkpoint
    /// (state.bin, saved every train.checkpoint_every episodes and at the end) and ends
    /// exactly as an uninterrupted run would.
    ///
    /// A run directory has one writer: a second process pointed at it (a second --resume)
    /// refuses with the first one's pid (lock file rlpath.lock). Training that diverges (a
    /// NaN or infinite loss, Q-value or parameter) stops with an error naming the network
    /// and the update, keeping the last good checkpoint (exit status 1).
    Train(train::Args),
    /// Run the greedy policy of a trained run and print (and draw) its path.
    ///
    /// Exit status 0 when it reaches the goal without collision, 1 otherwise.
    Eval(eval::Args),
    /// Train every algorithm x map x seed (in parallel, resumable; Ctrl-C stops cleanly)
    /// and write the paper's Table 4 over seeds (table.md, table.csv), with classical
    /// planners beside the learners (--planners), the figures and report.html.
    ///
    /// Exit status 0 when every run finished, 1 when one failed, 130 / 143 when stopped by
    /// SIGINT / SIGTERM (rerun the same command to resume: interrupted runs go on from
    /// their last checkpoint). A second compare (or report) on the same --out refuses
    /// while the first runs (lock file rlpath.lock).
    Compare(compare::Args),
    /// Rebuild a comparison's table.md, table.csv, figures and report.html from its results
    /// directory (runs/, planners/, compare.json), without training.
    ///
    /// Exit status 1 when the directory holds no complete run; incomplete runs are skipped
    /// with a warning naming them.
    Report(report::Args),
    /// Generate a set of maps of one family (sparse, clutter, rooms, maze, doors, crossing) into a
    /// directory: one map file each (start, goal, obstacles), family.toml, index.csv.
    ///
    /// Map `i` of a split under a seed is always the same map; train, test and validation
    /// maps never coincide. Every map is valid and its goal reachable (`rlpath check-map`
    /// accepts it). Nothing is written when a map cannot be generated (exit status 1) or
    /// a parameter is bad (exit status 2, the error names it).
    GenMaps(gen_maps::Args),
    /// Navigate one map with a trained policy (by default the bundled navigator, trained
    /// on generated map families): from the map's start (or --start) to its goal (or
    /// --goal), alone or under a global plan (--subgoals exact|astar, or sensed: planned on
    /// what the robot's own scans have shown, for a map not known in advance), with or
    /// without the shield (--shield); prints success, path length against the exact
    /// optimum, steps and decisions per second, and draws it. `--subgoals exact --shield`
    /// is the most reliable mode (BENCHMARKS.md, "The navigator").
    ///
    /// Exit status 0 when the episode ran (whether or not it reached the goal: see
    /// `success` in --json), 1 for an unusable map or policy.
    Navigate(navigate::Args),
    /// Benchmark a policy and classical planners on the same episodes: map families'
    /// test splits, MovingAI scenario files, directories of map files. Per method and
    /// group: success, collision and time-out rates, SPL, path / optimal, time per
    /// decision (table.md, table.csv, table.json, episodes.csv in --out).
    Benchmark(benchmark::Args),
}

/// A usage error found after argument parsing (a bad configuration): exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Whether `e` is a usage error (exit status 2): a [`UsageError`], a bad configuration, or
/// an experiment that cannot be run as asked.
pub fn is_usage(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<UsageError>()
            || c.is::<rlpath_train::ConfigError>()
            || c.downcast_ref::<rlpath_experiment::ExperimentError>()
                .is_some_and(|x| x.is_usage())
            || matches!(
                c.downcast_ref::<rlpath_train::TrainError>(),
                Some(rlpath_train::TrainError::Config(_))
            )
    })
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::CheckMap(a) => check_map::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Render(a) => render::run(a),
        Command::Train(a) => train::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Report(a) => report::run(a),
        Command::GenMaps(a) => gen_maps::run(a),
        Command::Navigate(a) => navigate::run(a),
        Command::Benchmark(a) => benchmark::run(a),
    }
}
