//! The final greedy path of every algorithm over a map (the paper's Figure 4), each
//! labelled with the seed it comes from and whether it succeeded, the classical planners'
//! paths of the comparison dashed beside them, and the exact shortest path dashed in grey
//! for reference; drawn by [`crate::render::render_map`].

use std::path::Path;

use plotters::style::RGBColor;
use rlpath_map::{Map, Point};

use super::display_name;
use crate::render::{render_map_shaded, PathOverlay, RenderError, Shading};

/// The colour of the exact shortest path.
pub const EXACT_COLOR: RGBColor = RGBColor(90, 90, 90);

/// One algorithm's greedy path on the map.
#[derive(Clone, Debug, PartialEq)]
pub struct GreedyPath {
    pub algo: String,
    /// The seed of the run it comes from.
    pub seed: u64,
    /// It reached the goal without collision.
    pub success: bool,
    pub color: RGBColor,
    pub points: Vec<Point>,
}

impl GreedyPath {
    /// The legend text (the figure appends the length).
    pub fn label(&self) -> String {
        format!(
            "{}, seed {}{}",
            display_name(&self.algo),
            self.seed,
            if self.success { "" } else { " (fails)" }
        )
    }
}

/// One classical planner's path on the map.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerPath {
    /// The planner as `--planners` names it (`astar`, `rrt-star`, ...).
    pub planner: String,
    /// The seed, for the sampling planners (rrt-star, prm).
    pub seed: Option<u64>,
    pub color: RGBColor,
    pub points: Vec<Point>,
}

impl PlannerPath {
    /// The legend text (the figure appends the length).
    pub fn label(&self) -> String {
        match self.seed {
            Some(seed) => format!("{}, seed {seed}", self.planner),
            None => self.planner.clone(),
        }
    }
}

/// Draws `paths` over `map`, the planners' paths dashed, and the exact shortest path
/// dashed in grey when given, to `out` (.png or .svg).
pub fn render_paths(
    map: &Map,
    paths: &[GreedyPath],
    planners: &[PlannerPath],
    exact: Option<&[Point]>,
    out: &Path,
) -> Result<(), RenderError> {
    let overlay = |label: String, points: &[Point], color: RGBColor, dashed: bool| PathOverlay {
        label,
        points: points.to_vec(),
        color,
        dashed,
    };
    let greedy = paths
        .iter()
        .map(|p| overlay(p.label(), &p.points, p.color, false));
    let planned = planners
        .iter()
        .map(|p| overlay(p.label(), &p.points, p.color, true));
    render_with_exact(map, greedy.chain(planned).collect(), exact, None, out)
}

/// Draws `overlays` over `map` and, when given, the exact shortest path dashed after them
/// (`rlpath eval --plot`, `rlpath train`'s path.png and the comparison's paths figures),
/// over `shading` when given (`rlpath navigate --subgoals sensed`: what the scans showed).
pub fn render_with_exact(
    map: &Map,
    mut overlays: Vec<PathOverlay>,
    exact: Option<&[Point]>,
    shading: Option<&Shading>,
    out: &Path,
) -> Result<(), RenderError> {
    if let Some(e) = exact {
        overlays.push(PathOverlay {
            label: "exact shortest".into(),
            points: e.to_vec(),
            color: EXACT_COLOR,
            dashed: true,
        });
    }
    render_map_shaded(map, &overlays, shading, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_name_the_seed_and_a_failure() {
        let mut p = GreedyPath {
            algo: "her-sac".into(),
            seed: 2,
            success: true,
            color: super::super::color(0),
            points: vec![],
        };
        assert_eq!(p.label(), "HER-SAC, seed 2");
        p.success = false;
        assert_eq!(p.label(), "HER-SAC, seed 2 (fails)");
    }

    #[test]
    fn planner_labels_name_the_seed_of_sampling_planners_only() {
        let mut p = PlannerPath {
            planner: "rrt-star".into(),
            seed: Some(3),
            color: super::super::color(0),
            points: vec![],
        };
        assert_eq!(p.label(), "rrt-star, seed 3");
        p.planner = "astar".into();
        p.seed = None;
        assert_eq!(p.label(), "astar");
    }
}
