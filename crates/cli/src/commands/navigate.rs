//! `rlpath navigate`: one episode of a trained policy (by default the bundled navigator) on
//! any map, from any start to any goal.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use rlpath_experiment::{Control, Navigator, Subgoals};
use rlpath_map::Point;
use rlpath_planners::load_validated_map;
use rlpath_report::render::{Shading, SENSED_COLOR};
use serde_json::json;

use super::output::{map_json, print_json, waypoints_json};
use super::paths::{animate, draw_paths, PathKind};
use super::UsageError;
use rlpath_train::files::Which;

/// The legend of the cells the robot's scans showed blocked (`--subgoals sensed`).
pub const SENSED_LABEL: &str = "seen blocked (own scans)";

/// The bundled navigator, relative to the working directory or beside the executable's
/// repository.
pub const BUNDLED_POLICY: &str = "policies/navigator";

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    rlpath navigate --map maps/map2.toml --plot nav.png\n  \
    rlpath navigate --map ../shared/benchmarks/movingai/maze-32-32-4.map --subgoals exact --shield\n  \
    rlpath navigate --map my.toml --start 2,3 --goal 18,17 --json")]
pub struct Args {
    /// The map file (TOML, or a MovingAI `.map`).
    #[arg(long)]
    pub map: PathBuf,
    /// Start position `X,Y` in world units (default: the map's).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Point>,
    /// Goal position `X,Y` in world units (default: the map's).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub goal: Option<Point>,
    /// The policy: a run directory or a policy directory (default: the bundled navigator,
    /// policies/navigator).
    #[arg(long, value_name = "DIR")]
    pub policy: Option<PathBuf>,
    /// With a run directory as --policy: its best evaluated policy (`best.safetensors`)
    /// instead of its last checkpoint.
    #[arg(long)]
    pub best: bool,
    /// `exact` or `astar`: give the policy the next waypoint (the carrot, at most
    /// --lookahead ahead) of an exact shortest path or a grid A* path as its goal, a global
    /// plan with learned control (a step that would pass the carrot is cut to the
    /// carrot's distance, but not below 0.3); `replan`: the carrot on the exact path of
    /// the current snapshot (movers as obstacles), planned again every step; `sensed`: the carrot on
    /// an A* path through what the robot's own range scans have shown of the map so far
    /// (unseen space taken as free), for a map not known in advance; `none` (default):
    /// the goal itself.
    #[arg(long, default_value = "none", value_parser = ["none", "astar", "exact", "replan", "sensed"])]
    pub subgoals: String,
    /// With subgoals: how far ahead on the path the policy's goal (the carrot) may be,
    /// in world units (default: 1.25 for exact and astar, 1 for replan and sensed).
    #[arg(long, value_parser = positive_length)]
    pub lookahead: Option<f64>,
    /// Check each move before it is made: a move the policy chooses that would be blocked
    /// is replaced by the first free one among the policy's own exploring actions (or
    /// slid along the obstacle, or shortened to its free part), so the robot never runs
    /// into an obstacle; among movers a move must also leave a way of keeping clear of
    /// them for five more steps; a standstill is broken by exploring actions and a new
    /// subgoal path from where the robot stands.
    #[arg(long)]
    pub shield: bool,
    /// Take each greedy decision from the policy as it is, instead of the mean of its
    /// decisions in the eight quarter-turned and mirrored images of what it sees (the
    /// default for the transferable `ego` observation: more accurate moves, about 10
    /// microseconds more a decision; BENCHMARKS.md, "The navigator's decision averaged over
    /// the square's symmetries").
    #[arg(long)]
    pub no_symmetry: bool,
    /// Draw the map with the path taken and the exact shortest path (.png or .svg); under
    /// `--subgoals sensed` also, in orange, the cells the robot's own scans showed blocked.
    #[arg(long, value_name = "OUT")]
    pub plot: Option<PathBuf>,
    /// Draw the episode step by step, movers included: an animated .gif (a frame a step)
    /// or .svg (which browsers play).
    #[arg(long, value_name = "OUT")]
    pub animate: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the human summary.
    #[arg(long)]
    pub json: bool,
}

/// `X,Y` as a point.
pub fn parse_point(s: &str) -> Result<Point, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y] = parts.as_slice() else {
        return Err(format!("expected X,Y (two numbers), found `{s}`"));
    };
    let num = |v: &str| {
        v.parse::<f64>()
            .ok()
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("`{v}` is not a finite number"))
    };
    Ok(Point::new(num(x)?, num(y)?))
}

/// A positive, finite length (`--lookahead`).
pub fn positive_length(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "expected a positive number of world units, found `{s}`"
        )),
    }
}

/// The policy directory: the one given, else the bundled navigator.
pub fn policy_dir(given: Option<&Path>) -> anyhow::Result<PathBuf> {
    if let Some(p) = given {
        return Ok(p.to_path_buf());
    }
    let candidates = [
        PathBuf::from(BUNDLED_POLICY),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(BUNDLED_POLICY),
    ];
    candidates
        .iter()
        .find(|p| p.join("checkpoint.safetensors").is_file())
        .map(|p| {
            // The repository's copy by its plain path, not `.../crates/cli/../../policies`.
            if p.is_relative() {
                p.clone()
            } else {
                p.canonicalize().unwrap_or_else(|_| p.clone())
            }
        })
        .ok_or_else(|| {
            UsageError(format!(
                "no --policy given and the bundled navigator ({BUNDLED_POLICY}) is not here: \
                 run from the repository, or give --policy DIR"
            ))
            .into()
        })
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (map, _) = load_validated_map(&args.map)?;
    let start = args.start.unwrap_or(map.start());
    let goal = args.goal.unwrap_or(map.goal());
    let map = map
        .with_start_goal(start, goal)
        .with_context(|| format!("--start/--goal on {}", args.map.display()))?;
    let optimal = rlpath_planners::validate_reachable(&map)?;
    let dir = policy_dir(args.policy.as_deref())?;
    let which = if args.best { Which::Best } else { Which::Last };
    let mut nav = Navigator::load_which(&dir, which)
        .with_context(|| format!("loading the policy {}", dir.display()))?;
    nav.set_symmetric(!args.no_symmetry);
    if !nav.is_transferable() {
        eprintln!(
            "warning: {} observes absolute positions (observation kind is not \"ego\"): it \
             only means something on maps of the size it was trained on",
            dir.display()
        );
    }
    let subgoals = Subgoals::parse(&args.subgoals, args.lookahead).map_err(UsageError)?;
    let map = Arc::new(map);
    let control = Control::new(subgoals, args.shield);
    let ep = nav.run(&map, start, goal, optimal.length, control)?;
    // Labelled as the benchmark names the method: "navigator+sensed+shield", say.
    let label = control.method_name();
    if let Some(out) = &args.plot {
        // Under `sensed`, the robot's own map under its path: what its scans showed.
        let shading = ep.sensed.as_ref().map(|grid| Shading {
            label: SENSED_LABEL.into(),
            cells: grid.rects(),
            color: SENSED_COLOR,
        });
        draw_paths(
            &map,
            &[(PathKind::Learned(&label), ep.waypoints.clone())],
            Some(&optimal.waypoints),
            shading.as_ref(),
            out,
        )?;
    }
    if let Some(out) = &args.animate {
        animate(&map, &ep.trajectory, &label, out)?;
    }
    if args.json {
        print_json(&json!({
            "map": map_json(&map),
            "policy": dir.display().to_string(),
            "subgoals": subgoals.name(),
            "shield": args.shield,
            "symmetric": nav.is_symmetric(),
            "shielded_moves": ep.shielded,
            "success": ep.success,
            "reached": ep.reached,
            "collisions": ep.collisions,
            "steps": ep.steps,
            "step_limit": ep.step_limit,
            "path_length": ep.path_length,
            "optimal_length": optimal.length,
            "path_over_optimal": ep.success.then(|| ep.path_length / optimal.length),
            "decisions_per_second": ep.decisions_per_second(),
            "planning_seconds": ep.planning_seconds,
            "sensed_blocked_cells": ep.sensed.as_ref().map(|g| g.blocked_count()),
            "waypoints": waypoints_json(&ep.waypoints),
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
            "animation": args.animate.as_ref().map(|p| p.display().to_string()),
        }));
    } else {
        println!(
            "{} on {} ({}), subgoals {}{}",
            dir.display(),
            map.name(),
            args.map.display(),
            subgoals.name(),
            if args.shield { ", shield on" } else { "" }
        );
        println!(
            "  outcome         {}",
            if ep.success {
                "reaches the goal".to_string()
            } else if ep.reached {
                format!("reaches the goal after {} blocked moves", ep.collisions)
            } else {
                format!(
                    "does not reach the goal in {} steps ({} blocked moves)",
                    ep.step_limit, ep.collisions
                )
            }
        );
        println!(
            "  path length     {:.3} (optimal {:.3}{})",
            ep.path_length,
            optimal.length,
            if ep.success {
                format!(", ratio {:.4}", ep.path_length / optimal.length)
            } else {
                String::new()
            }
        );
        println!("  steps           {} of {}", ep.steps, ep.step_limit);
        if args.shield {
            println!("  shielded moves  {}", ep.shielded);
        }
        println!(
            "  decisions       {:.0} per second{}",
            ep.decisions_per_second(),
            if nav.is_symmetric() {
                " (each the mean over the 8 turned and mirrored images)"
            } else {
                ""
            }
        );
        if let Some(g) = &ep.sensed {
            println!(
                "  sensed map      {} cells of {} seen blocked",
                g.blocked_count(),
                g.resolution()
            );
        }
        if let Some(out) = &args.plot {
            println!("  plot            {}", out.display());
        }
        if let Some(out) = &args.animate {
            println!("  animation       {}", out.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
