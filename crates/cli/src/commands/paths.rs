//! Drawing learned and planned paths over a map (the paper's Figure 4).

use std::path::Path;

use plotters::style::RGBColor;
use rlpath::render::{render_map, PathOverlay};
use rlpath_map::{Map, Point};

/// What a drawn path is.
pub enum PathKind<'a> {
    /// A learned policy's greedy path, labelled with the algorithm.
    Learned(&'a str),
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Draws `paths` over `map`, with the exact shortest path dashed when given.
pub fn draw_paths(
    map: &Map,
    paths: &[(PathKind<'_>, Vec<Point>)],
    exact: Option<&[Point]>,
    out: &Path,
) -> anyhow::Result<()> {
    let mut overlays: Vec<PathOverlay> = paths
        .iter()
        .enumerate()
        .map(|(i, (kind, pts))| PathOverlay {
            label: match kind {
                PathKind::Learned(name) => (*name).to_string(),
            },
            points: pts.clone(),
            color: COLORS[i % COLORS.len()],
            dashed: false,
        })
        .collect();
    if let Some(e) = exact {
        overlays.push(PathOverlay {
            label: "exact shortest".into(),
            points: e.to_vec(),
            color: RGBColor(90, 90, 90),
            dashed: true,
        });
    }
    render_map(map, &overlays, out)?;
    Ok(())
}
