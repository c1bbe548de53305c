//! Reward (or steps) per episode over seeds, one panel per (algorithm, map), lettered in
//! reading order as the paper's figures are ("(a) DDPG, map1"): a band from the minimum
//! to the maximum over seeds, the mean over seeds as a thin line and its 20-episode moving
//! average as a thick one. Rows are maps and columns algorithms (for more than four
//! algorithms, the other way round); every panel shares the axes' ranges, so panels
//! compare at a glance.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use rlpath_train::metrics::{moving_average, MOVING_AVERAGE_WINDOW};

use super::{
    caption, display_name, empty_note, int_label, layout, legend_strip, lighten, padded_range,
    panel_letter, value_label, Band, Grid, Sample,
};
use crate::fonts::FONT_FAMILY;
use crate::render::{render_figure, Drawable, RenderError};

/// The runs of one algorithm on one map: one series per seed (episode 1 first).
#[derive(Clone, Debug)]
pub struct Cell {
    pub algo: String,
    pub map: String,
    pub color: RGBColor,
    pub series: Vec<Vec<f64>>,
}

/// A per-episode figure over algorithms x maps.
#[derive(Clone, Debug)]
pub struct EpisodeFigure {
    pub title: String,
    /// The quantity's axis name ("return", "steps").
    pub y_desc: String,
    /// Algorithms and maps in display order.
    pub algos: Vec<String>,
    pub maps: Vec<String>,
    /// One per (algorithm, map) that has runs; a missing one is drawn as an empty panel.
    pub cells: Vec<Cell>,
    /// The value axis starts here (or lower, if the data go lower): 0 for counts.
    pub y_floor: Option<f64>,
}

/// At most this many algorithms go across a row; more, and rows are algorithms.
const MAX_ALGO_COLUMNS: usize = 4;
const PANEL: (u32, u32) = (520, 340);
const MIN_WIDTH: u32 = 900;

impl EpisodeFigure {
    /// Algorithms across (columns), maps down (rows): unless there are many algorithms.
    fn algos_across(&self) -> bool {
        self.algos.len() <= MAX_ALGO_COLUMNS
    }

    fn grid(&self) -> Grid {
        let (a, m) = (self.algos.len(), self.maps.len());
        if self.algos_across() {
            Grid::new(m, a, PANEL, MIN_WIDTH)
        } else {
            Grid::new(a, m, PANEL, MIN_WIDTH)
        }
    }

    /// The (algorithm, map) of each panel in reading order.
    fn panel_keys(&self) -> Vec<(&str, &str)> {
        let mut keys = Vec::new();
        if self.algos_across() {
            for m in &self.maps {
                for a in &self.algos {
                    keys.push((a.as_str(), m.as_str()));
                }
            }
        } else {
            for a in &self.algos {
                for m in &self.maps {
                    keys.push((a.as_str(), m.as_str()));
                }
            }
        }
        keys
    }

    /// The size of the figure in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.grid().size()
    }

    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        cell: &Cell,
        band: &Band,
        x_max: f64,
        y: (f64, f64),
    ) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .margin_right(20)
            .x_label_area_size(42)
            .y_label_area_size(60)
            .build_cartesian_2d(1f64..x_max, y.0..y.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("episode")
            .y_desc(self.y_desc.as_str())
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&int_label)
            .y_label_formatter(&value_label(y))
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 15))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(err)?;
        let x = |i: usize| (i + 1) as f64;
        if cell.series.len() > 1 {
            let mut outline: Vec<(f64, f64)> = band
                .max
                .iter()
                .enumerate()
                .map(|(i, &v)| (x(i), v))
                .collect();
            outline.extend(band.min.iter().enumerate().rev().map(|(i, &v)| (x(i), v)));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline,
                    lighten(cell.color, 0.78).filled(),
                )))
                .map_err(err)?;
        }
        let mean: Vec<(f64, f64)> = band
            .mean
            .iter()
            .enumerate()
            .map(|(i, &v)| (x(i), v))
            .collect();
        chart
            .draw_series(LineSeries::new(
                mean,
                lighten(cell.color, 0.45).stroke_width(1),
            ))
            .map_err(err)?;
        let smooth = moving_average(&band.mean, MOVING_AVERAGE_WINDOW);
        chart
            .draw_series(LineSeries::new(
                smooth.iter().enumerate().map(|(i, &v)| (x(i), v)),
                cell.color.stroke_width(3),
            ))
            .map_err(err)?;
        Ok(())
    }
}

impl Drawable for EpisodeFigure {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let grid = self.grid();
        let (legend, panels) = layout(root, &grid, &self.title)?;
        let grey = RGBColor(90, 90, 90);
        let seeds = self.cells.iter().map(|c| c.series.len()).max().unwrap_or(0);
        legend_strip(
            &legend,
            &[
                (
                    Sample::Fill(lighten(grey, 0.78)),
                    "min–max over seeds".into(),
                ),
                (
                    Sample::Line(lighten(grey, 0.45), 1),
                    "mean over seeds".into(),
                ),
                (
                    Sample::Line(grey, 3),
                    format!("its {MOVING_AVERAGE_WINDOW}-episode moving average"),
                ),
            ],
        )?;
        let bands: Vec<Band> = self.cells.iter().map(|c| Band::of(&c.series)).collect();
        let x_max = bands.iter().map(|b| b.mean.len()).max().unwrap_or(1).max(2) as f64;
        let mut y = padded_range(
            bands
                .iter()
                .flat_map(|b| b.min.iter().chain(&b.max).copied()),
        );
        if let Some(floor) = self.y_floor {
            y.0 = y.0.min(floor);
        }
        for (i, ((algo, map), area)) in self.panel_keys().into_iter().zip(&panels).enumerate() {
            let found = self
                .cells
                .iter()
                .zip(&bands)
                .find(|(c, _)| c.algo == algo && c.map == map);
            let n = found.map_or(0, |(c, _)| c.series.len());
            let text = format!(
                "({}) {}, {map}{}",
                panel_letter(i),
                display_name(algo),
                match (n, seeds) {
                    (0, _) => String::new(),
                    (1, _) => " — 1 seed".to_string(),
                    (n, _) => format!(" — {n} seeds"),
                }
            );
            let body = caption(area, &text)?;
            match found {
                Some((cell, band)) if !band.mean.is_empty() => {
                    self.panel(&body, cell, band, x_max, y)?
                }
                _ => empty_note(&body, "no complete runs")?,
            }
        }
        Ok(())
    }
}

/// Draws `figure` to `out` (.png or .svg).
pub fn render_episode_figure(figure: &EpisodeFigure, out: &Path) -> Result<(), RenderError> {
    render_figure(figure, figure.size(), out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(algos: usize) -> EpisodeFigure {
        let algos: Vec<String> = (0..algos).map(|i| format!("algo{i}")).collect();
        let maps = vec!["map1".to_string(), "map2".to_string()];
        let mut cells = Vec::new();
        for (k, a) in algos.iter().enumerate() {
            for m in &maps[..1] {
                cells.push(Cell {
                    algo: a.clone(),
                    map: m.clone(),
                    color: super::super::color(k),
                    series: (0..3)
                        .map(|s| {
                            (0..50)
                                .map(|e| -100.0 + e as f64 + s as f64 * 5.0)
                                .collect()
                        })
                        .collect(),
                });
            }
        }
        EpisodeFigure {
            title: "Reward per episode".into(),
            y_desc: "return".into(),
            algos,
            maps,
            cells,
            y_floor: None,
        }
    }

    #[test]
    fn layout_puts_algorithms_across_unless_there_are_many() {
        let f = figure(3);
        assert_eq!(f.grid().rows, 2);
        assert_eq!(f.grid().cols, 3);
        assert_eq!(f.panel_keys()[1], ("algo1", "map1"));
        let f = figure(6);
        assert_eq!((f.grid().rows, f.grid().cols), (6, 2));
        assert_eq!(f.panel_keys()[1], ("algo0", "map2"));
    }

    #[test]
    fn renders_to_png_and_svg_with_captions_and_empty_panels() {
        let dir = tempfile::tempdir().unwrap();
        let f = figure(3);
        render_episode_figure(&f, &dir.path().join("r.png")).unwrap();
        let svg = dir.path().join("r.svg");
        render_episode_figure(&f, &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("(a) ALGO0, map1 — 3 seeds"), "captions");
        assert!(text.contains("(d) ALGO0, map2"));
        assert!(text.contains("no complete runs"));
        assert!(text.contains("moving average"));
    }
}
