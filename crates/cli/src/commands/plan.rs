//! `rlpath plan`: run a classical planner on a map.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use rlpath_planners::{load_validated_map, PlannerKind};
use rlpath_report::figures::color;
use rlpath_report::render::{render_map, PathOverlay};
use serde_json::json;

use super::output::{fmt_point, map_json, print_json, waypoints_json};
use super::planner_arg::planner_parser;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map file (TOML).
    #[arg(long)]
    pub map: PathBuf,
    /// Which planner to run.
    #[arg(long, value_parser = planner_parser(), default_value = "exact")]
    pub planner: PlannerKind,
    /// Grid cell size in world units (astar only).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub resolution: f64,
    /// Seed of the sampling planners (rrt-star, prm).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also draw the map with the path to this file (.png or .svg).
    #[arg(long, value_name = "OUT")]
    pub plot: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the human table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (map, optimal) = load_validated_map(&args.map)?;
    let planner = args.planner.build(args.resolution, args.seed);
    let t0 = Instant::now();
    let plan = planner
        .plan(&map)
        .with_context(|| format!("{} on {}", planner.name(), args.map.display()))?;
    let seconds = t0.elapsed().as_secs_f64();
    if let Some(out) = &args.plot {
        let overlay = PathOverlay {
            label: plan.planner.to_string(),
            points: plan.waypoints.clone(),
            color: color(0),
            dashed: false,
        };
        render_map(&map, &[overlay], out)?;
    }
    if args.json {
        print_json(&json!({
            "planner": plan.planner,
            "map": map_json(&map),
            "length": plan.length,
            "optimal_length": optimal.length,
            "length_over_optimal": plan.length / optimal.length,
            "waypoints": waypoints_json(&plan.waypoints),
            "expanded": plan.expanded,
            "seconds": seconds,
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
        }));
    } else {
        println!("planner     {}", plan.planner);
        println!("map         {} ({})", map.name(), args.map.display());
        println!(
            "length      {:.3}  (optimal {:.3}, ratio {:.4})",
            plan.length,
            optimal.length,
            plan.length / optimal.length
        );
        println!("time        {:.3} ms", seconds * 1e3);
        println!("waypoints   {}", plan.waypoints.len());
        for (i, p) in plan.waypoints.iter().enumerate() {
            println!("  {i:>3}  {}", fmt_point(*p));
        }
        if let Some(out) = &args.plot {
            println!("plot        {}", out.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
