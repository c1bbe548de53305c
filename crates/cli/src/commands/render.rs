//! `rlpath render`: draw a map, optionally with a planned path.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use rlpath_planners::{load_validated_map, PlannerKind};
use rlpath_report::figures::color;
use rlpath_report::render::{render_map, PathOverlay};

use serde_json::json;

use super::output::{map_json, print_json, waypoints_json};
use super::planner_arg::planner_parser;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map file (TOML).
    #[arg(long)]
    pub map: PathBuf,
    /// Output image: .png or .svg.
    #[arg(long)]
    pub out: PathBuf,
    /// Draw the path of this planner too.
    #[arg(long, value_parser = planner_parser())]
    pub path: Option<PlannerKind>,
    /// Seed for `--path rrt-star` or `--path prm`.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Grid cell size for `--path astar`.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub resolution: f64,
    /// Print one JSON object on stdout (the output file, map, and the drawn path's planner,
    /// length and waypoints) instead of the one-line message.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (map, _) = load_validated_map(&args.map)?;
    let mut overlays = Vec::new();
    let mut drawn = None;
    if let Some(name) = args.path {
        let planner = name.build(args.resolution, args.seed);
        let plan = planner
            .plan(&map)
            .with_context(|| format!("{} on {}", planner.name(), args.map.display()))?;
        overlays.push(PathOverlay {
            label: plan.planner.to_string(),
            points: plan.waypoints.clone(),
            color: color(0),
            dashed: false,
        });
        drawn = Some(plan);
    }
    render_map(&map, &overlays, &args.out)?;
    if args.json {
        print_json(&json!({
            "out": args.out.display().to_string(),
            "map": map_json(&map),
            "path": drawn.map(|p| json!({
                "planner": p.planner,
                "length": p.length,
                "waypoints": waypoints_json(&p.waypoints),
            })),
        }));
    } else {
        println!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
