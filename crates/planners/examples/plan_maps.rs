//! Plans the bundled maps with every planner (RRT* and PRM with seed 0) and prints length,
//! waypoints and time, or the planner's error.
//!
//! `cargo run --release -p rlpath-planners --example plan_maps [MAP.toml ...]`

use rlpath_planners::{load_validated_map, Apf, ExactPlanner, GridAstar, Planner, Prm, RrtStar};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        let maps = concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps");
        paths = ["map1", "map2"].map(|m| format!("{maps}/{m}.toml")).into();
    }
    let planners: Vec<Box<dyn Planner>> = vec![
        Box::new(ExactPlanner),
        Box::new(GridAstar::new(0.1)),
        Box::new(GridAstar::new(0.25)),
        Box::new(RrtStar::default()),
        Box::new(Prm::default()),
        Box::new(Apf::default()),
    ];
    for path in &paths {
        let (map, _) = load_validated_map(path)?;
        println!(
            "{} (straight line {:.4})",
            map.name(),
            map.straight_line_length()
        );
        for planner in &planners {
            // Best of a few runs, so the time is the planner's, not a cold cache's.
            let mut best = f64::INFINITY;
            let mut plan = None;
            for _ in 0..5 {
                let t = Instant::now();
                let p = planner.plan(&map);
                best = best.min(t.elapsed().as_secs_f64());
                plan = Some(p);
            }
            if let Some(Err(e)) = &plan {
                println!("  {:<10} {e}  {:.3} ms", planner.name(), best * 1e3);
            }
            if let Some(Ok(p)) = plan {
                println!(
                    "  {:<10} length {:.4}  waypoints {:>3}  expanded {:>6}  {:.3} ms",
                    p.planner,
                    p.length,
                    p.waypoints.len(),
                    p.expanded,
                    best * 1e3
                );
            }
        }
    }
    Ok(())
}
