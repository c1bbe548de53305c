//! `rlpath check-map FILE`: validate a map and print its summary.

use std::path::PathBuf;
use std::process::ExitCode;

use rlpath_planners::load_validated_map;
use serde_json::json;

use super::output::{fmt_num, fmt_point, map_json, print_json, waypoints_json};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map file (TOML) to check.
    pub file: PathBuf,
    /// Print one JSON object on stdout instead of the human summary
    /// (`{"valid": false, "error": ...}` for an invalid map).
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (map, plan) = match load_validated_map(&args.file) {
        Ok(ok) => ok,
        Err(e) => {
            if args.json {
                print_json(&json!({
                    "valid": false,
                    "file": args.file.display().to_string(),
                    "error": e.to_string(),
                    "field": e.field(),
                    "line": e.line(),
                }));
            } else {
                eprintln!("error: {e}");
            }
            return Ok(ExitCode::from(1));
        }
    };
    if args.json {
        let mut v = map_json(&map);
        v["valid"] = json!(true);
        v["optimal_length"] = json!(plan.length);
        v["optimal_waypoints"] = waypoints_json(&plan.waypoints);
        print_json(&v);
    } else {
        println!("{} ({}): valid", map.name(), args.file.display());
        println!(
            "  world         {} x {}, robot radius {}, goal tolerance {}",
            fmt_num(map.width()),
            fmt_num(map.height()),
            fmt_num(map.robot_radius()),
            fmt_num(map.goal_tolerance())
        );
        println!("  start         {}", fmt_point(map.start()));
        println!("  goal          {}", fmt_point(map.goal()));
        println!("  obstacles     {}", map.obstacles().len());
        if !map.movers().is_empty() {
            println!(
                "  movers        {} (the optimal path below ignores them)",
                map.movers().len()
            );
        }
        println!("  straight line {:.3}", map.straight_line_length());
        println!(
            "  optimal path  {:.3} (exact shortest path, {} waypoints)",
            plan.length,
            plan.waypoints.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}
