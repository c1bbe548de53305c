//! Evaluation success over training: at each evaluation episode, the fraction of seeds
//! whose greedy evaluation succeeded (reached the goal without collision, from
//! `evals.csv`); one line per algorithm, one panel per map.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    caption, display_name, empty_note, int_label, layout, legend_strip, panel_letter, Grid, Sample,
};
use crate::fonts::FONT_FAMILY;
use crate::render::{render_figure, Drawable, RenderError};

/// One algorithm's success rate on one map.
#[derive(Clone, Debug, PartialEq)]
pub struct SuccessCurve {
    pub algo: String,
    pub map: String,
    /// `(episode, fraction of seeds that succeeded, seeds evaluated)`, by episode.
    pub points: Vec<(usize, f64, usize)>,
}

impl SuccessCurve {
    /// The curve from each seed's evaluations, `(episode, success)` in episode order.
    pub fn from_seeds(algo: &str, map: &str, seeds: &[Vec<(usize, bool)>]) -> Self {
        let mut episodes: Vec<usize> = seeds.iter().flatten().map(|&(e, _)| e).collect();
        episodes.sort_unstable();
        episodes.dedup();
        let points = episodes
            .into_iter()
            .map(|e| {
                let at: Vec<bool> = seeds
                    .iter()
                    .filter_map(|s| s.iter().find(|&&(ep, _)| ep == e).map(|&(_, ok)| ok))
                    .collect();
                let ok = at.iter().filter(|&&b| b).count();
                (e, ok as f64 / at.len() as f64, at.len())
            })
            .collect();
        Self {
            algo: algo.to_string(),
            map: map.to_string(),
            points,
        }
    }
}

/// The success figure: panels per map, a line per algorithm.
#[derive(Clone, Debug)]
pub struct SuccessFigure {
    pub title: String,
    /// Algorithms in display order, with their colours.
    pub algos: Vec<(String, RGBColor)>,
    pub maps: Vec<String>,
    pub curves: Vec<SuccessCurve>,
}

const PANEL: (u32, u32) = (600, 380);
const MAX_COLUMNS: usize = 2;
const MIN_WIDTH: u32 = 900;

impl SuccessFigure {
    fn grid(&self) -> Grid {
        let n = self.maps.len().max(1);
        let cols = n.min(MAX_COLUMNS);
        Grid::new(n.div_ceil(cols), cols, PANEL, MIN_WIDTH)
    }

    /// The size of the figure in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.grid().size()
    }
}

impl Drawable for SuccessFigure {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let grid = self.grid();
        let (legend, panels) = layout(root, &grid, &self.title)?;
        legend_strip(
            &legend,
            &self
                .algos
                .iter()
                .map(|(a, c)| (Sample::LineMarker(*c), display_name(a)))
                .collect::<Vec<_>>(),
        )?;
        let x_max = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.0))
            .max()
            .unwrap_or(1)
            .max(2) as f64;
        for (i, (map, area)) in self.maps.iter().zip(&panels).enumerate() {
            let body = caption(area, &format!("({}) {map}", panel_letter(i)))?;
            let curves: Vec<(&SuccessCurve, RGBColor)> = self
                .algos
                .iter()
                .filter_map(|(a, c)| {
                    self.curves
                        .iter()
                        .find(|k| &k.algo == a && &k.map == map)
                        .map(|k| (k, *c))
                })
                .filter(|(k, _)| !k.points.is_empty())
                .collect();
            if curves.is_empty() {
                empty_note(&body, "no evaluations")?;
                continue;
            }
            let mut chart = ChartBuilder::on(&body)
                .margin(8)
                .margin_right(20)
                .x_label_area_size(42)
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..x_max, -0.04f64..1.04)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("episode")
                .y_desc("success rate over seeds")
                .x_labels(6)
                .y_labels(6)
                .x_label_formatter(&int_label)
                .y_label_formatter(&|v| format!("{:.0}%", v * 100.0))
                .label_style((FONT_FAMILY, 14))
                .axis_desc_style((FONT_FAMILY, 15))
                .light_line_style(WHITE)
                .bold_line_style(RGBColor(225, 225, 225))
                .draw()
                .map_err(err)?;
            // Earlier algorithms are drawn wider, later ones thinner on top, so coinciding
            // lines (every seed failing, or every seed succeeding) all stay visible.
            let n = curves.len();
            for (k, (curve, color)) in curves.into_iter().enumerate() {
                let under = (n - 1 - k) as u32;
                let width = (2 + 3 * under).min(14);
                let radius = (3 + 2 * under).min(10) as i32;
                let pts: Vec<(f64, f64)> = curve
                    .points
                    .iter()
                    .map(|&(e, f, _)| (e as f64, f))
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(width)))
                    .map_err(err)?;
                if pts.len() <= 60 {
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(|p| Circle::new(p, radius, color.filled())),
                        )
                        .map_err(err)?;
                }
            }
        }
        Ok(())
    }
}

/// Draws `figure` to `out` (.png or .svg).
pub fn render_success_figure(figure: &SuccessFigure, out: &Path) -> Result<(), RenderError> {
    render_figure(figure, figure.size(), out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_is_the_fraction_of_seeds_that_succeeded_at_each_evaluation() {
        let c = SuccessCurve::from_seeds(
            "sac",
            "m",
            &[
                vec![(10, false), (20, true), (30, true)],
                vec![(10, false), (20, false)],
            ],
        );
        assert_eq!(c.points, vec![(10, 0.0, 2), (20, 0.5, 2), (30, 1.0, 1)]);
    }

    #[test]
    fn renders_with_a_legend_of_algorithms() {
        let dir = tempfile::tempdir().unwrap();
        let f = SuccessFigure {
            title: "Success".into(),
            algos: vec![
                ("her-sac".into(), super::super::color(0)),
                ("sac".into(), super::super::color(1)),
            ],
            maps: vec!["map1".into(), "map2".into(), "map3".into()],
            curves: vec![SuccessCurve::from_seeds(
                "her-sac",
                "map1",
                &[vec![(10, false), (20, true)]],
            )],
        };
        assert_eq!(
            f.size().1,
            super::super::TITLE_HEIGHT + super::super::LEGEND_HEIGHT + 2 * PANEL.1
        );
        let svg = dir.path().join("s.svg");
        render_success_figure(&f, &svg).unwrap();
        render_success_figure(&f, &dir.path().join("s.png")).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("HER-SAC") && text.contains("(c) map3"));
        assert!(text.contains("no evaluations"));
    }
}
