//! `rlpath render`: draw a map, optionally with a planned path.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use rlpath::render::{render_map, PathOverlay};
use rlpath_planners::load_validated_map;

use super::plan::PlannerName;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map file (TOML).
    #[arg(long)]
    pub map: PathBuf,
    /// Output image: .png or .svg.
    #[arg(long)]
    pub out: PathBuf,
    /// Draw the path of this planner too.
    #[arg(long, value_enum)]
    pub path: Option<PlannerName>,
    /// Grid cell size for `--path astar`.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub resolution: f64,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (map, _) = load_validated_map(&args.map)?;
    let mut overlays = Vec::new();
    if let Some(name) = args.path {
        let planner = name.build(args.resolution);
        let plan = planner
            .plan(&map)
            .with_context(|| format!("{} on {}", planner.name(), args.map.display()))?;
        overlays.push(PathOverlay {
            label: plan.planner.to_string(),
            points: plan.waypoints,
            color: plotters::style::RGBColor(31, 119, 180),
            dashed: false,
        });
    }
    render_map(&map, &overlays, &args.out)?;
    println!("wrote {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}
