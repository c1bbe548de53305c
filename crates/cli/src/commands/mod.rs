//! Subcommands: argument structs (clap derive) and the code that runs them.

mod check_map;
mod output;
mod plan;
mod render;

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
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::CheckMap(a) => check_map::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Render(a) => render::run(a),
    }
}
