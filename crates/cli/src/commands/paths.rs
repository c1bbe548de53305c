//! Drawing learned and planned paths over a map (the paper's Figure 4).

use std::path::Path;

use rlpath_map::{Map, Point};
use rlpath_report::figures::{color, paths::render_with_exact};
use rlpath_report::render::{PathOverlay, Shading};

/// What a drawn path is.
pub enum PathKind<'a> {
    /// A learned policy's greedy path, labelled with the algorithm.
    Learned(&'a str),
    /// A path after [`rlpath_map::shortcut_path`]'s smoothing, labelled as such.
    Shortcut,
}

/// Draws `paths` over `map`, with the exact shortest path dashed when given, over
/// `shading` when given.
pub fn draw_paths(
    map: &Map,
    paths: &[(PathKind<'_>, Vec<Point>)],
    exact: Option<&[Point]>,
    shading: Option<&Shading>,
    out: &Path,
) -> anyhow::Result<()> {
    let overlays = paths
        .iter()
        .enumerate()
        .map(|(i, (kind, pts))| PathOverlay {
            label: match kind {
                PathKind::Learned(name) => (*name).to_string(),
                PathKind::Shortcut => "after shortcut smoothing".to_string(),
            },
            points: pts.clone(),
            color: color(i),
            dashed: false,
        })
        .collect();
    render_with_exact(map, overlays, exact, shading, out)?;
    Ok(())
}

/// Writes the episode `trajectory` (a position per step) on `map` as an animated .gif or
/// .svg, movers included.
pub fn animate(map: &Map, trajectory: &[Point], label: &str, out: &Path) -> anyhow::Result<()> {
    rlpath_report::render::render_animation(map, trajectory, label, color(0), out)?;
    Ok(())
}
