//! `rlpath eval RUN_DIR`: load a run's checkpoint and run its greedy policy.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use rlpath_map::polyline_length;
use rlpath_planners::{load_validated_map, validate_reachable};
use rlpath_train::files::Which;
use rlpath_train::metrics::smoothed_path;
use rlpath_train::{saved_run_rollout, SavedRun};
use serde_json::json;

use super::output::{fmt_point, print_json, waypoints_json};
use super::paths::{animate, draw_paths, PathKind};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run directory written by `rlpath train`.
    pub run_dir: PathBuf,
    /// Evaluate on this map instead of the run's own (`map.toml` in the run directory).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Draw the greedy path (and the exact shortest path, dashed) to this .png or .svg.
    #[arg(long, value_name = "OUT")]
    pub plot: Option<PathBuf>,
    /// Draw the episode step by step, movers included: an animated .gif (a frame a step)
    /// or .svg (which browsers play).
    #[arg(long, value_name = "OUT")]
    pub animate: Option<PathBuf>,
    /// Evaluate the run's best policy (`best.safetensors`: the evaluation with the shortest
    /// successful greedy path, or over many maps the highest SPL) instead of its last
    /// checkpoint.
    #[arg(long)]
    pub best: bool,
    /// Print one JSON object on stdout instead of the human table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let other = match &args.map {
        Some(p) => Some(load_validated_map(p)?.0),
        None => None,
    };
    let which = if args.best { Which::Best } else { Which::Last };
    let saved = SavedRun::load_which(&args.run_dir, other, which)
        .with_context(|| format!("loading the run {}", args.run_dir.display()))?;
    let optimal = validate_reachable(&saved.map)?;
    let map = Arc::new(saved.map.clone());
    let r = saved_run_rollout(&saved, optimal.length)?;
    // The post-processed path, as `summary.json`'s `final_shortcut_length` has it.
    let shortcut = smoothed_path(&map, r.success(), &r.waypoints);
    let another_way = shortcut.as_deref().and_then(|cut| {
        rlpath_train::metrics::another_way(&map, polyline_length(cut), optimal.length)
    });
    if let Some(out) = &args.plot {
        let mut paths = vec![(PathKind::Learned(saved.algo.name()), r.waypoints.clone())];
        if let Some(cut) = &shortcut {
            paths.push((PathKind::Shortcut, cut.clone()));
        }
        draw_paths(&map, &paths, Some(&optimal.waypoints), None, out)?;
    }
    if let Some(out) = &args.animate {
        animate(&map, &r.trajectory, saved.algo.name(), out)?;
    }
    if args.json {
        print_json(&json!({
            "run_dir": args.run_dir.display().to_string(),
            "algo": saved.algo.name(),
            "map": map.name(),
            "episode": saved.identity.episode,
            "checkpoint": if args.best { "best" } else { "last" },
            "success": r.success(),
            "reached": r.reached,
            "collisions": r.collisions,
            "steps": r.steps,
            "return": r.ret,
            "path_length": r.path_length,
            "optimal_length": optimal.length,
            "shortcut_length": shortcut.as_deref().map(polyline_length),
            "waypoints": waypoints_json(&r.waypoints),
            "shortcut_waypoints": shortcut.as_deref().map(waypoints_json),
            "another_way": another_way,
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
            "animation": args.animate.as_ref().map(|p| p.display().to_string()),
        }));
    } else {
        println!(
            "{} on {} ({} after episode {})",
            saved.algo,
            map.name(),
            if args.best {
                "best policy, evaluated"
            } else {
                "checkpoint"
            },
            saved.identity.episode
        );
        println!("  success      {}", if r.success() { "yes" } else { "no" });
        println!("  reached      {}", r.reached);
        println!("  collisions   {}", r.collisions);
        println!("  steps        {}", r.steps);
        println!(
            "  path length  {:.3} (optimal {:.3})",
            r.path_length, optimal.length
        );
        if let Some(cut) = &shortcut {
            let cut = polyline_length(cut);
            println!(
                "  shortcut     {cut:.3} (the path after shortcut smoothing: a post-processing, \
                 not what the policy drove)"
            );
            let figure = if args.plot.is_some() {
                "the plot"
            } else {
                "--plot"
            };
            if let Some(way) = &another_way {
                println!(
                    "  another way  {}",
                    super::train::another_way_note(way, figure)
                );
            }
        }
        println!("  waypoints    {}", r.waypoints.len());
        for (i, p) in r.waypoints.iter().enumerate() {
            println!("    {i:>3}  {}", fmt_point(*p));
        }
        if let Some(out) = &args.plot {
            println!("  plot         {}", out.display());
        }
        if let Some(out) = &args.animate {
            println!("  animation    {}", out.display());
        }
    }
    Ok(if r.success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
