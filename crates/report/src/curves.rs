//! Learning curves of one run (like the paper's Figures 5 and 6): return per episode and
//! steps per episode, each with its 20-episode moving average, and the greedy evaluations
//! (success or failure) along the top panel; for a run over many maps, whose evaluations
//! are rates over a fixed set of episodes, a third panel with their success rate and SPL
//! instead.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use rlpath_train::metrics::{moving_average, MOVING_AVERAGE_WINDOW as WINDOW};

use crate::fonts::FONT_FAMILY;
use crate::render::{render_figure, Drawable, RenderError};

/// What a learning-curve figure shows.
pub struct Curves<'a> {
    /// Figure title (e.g. "her-sac on map1, seed 0").
    pub title: String,
    /// Return of episodes 1, 2, ...
    pub returns: &'a [f64],
    /// Steps of episodes 1, 2, ...
    pub steps: &'a [f64],
    /// `(episode, success)` of each greedy evaluation.
    pub evals: &'a [(usize, bool)],
    /// The first evaluation episode from which every later one succeeded.
    pub solved_at: Option<usize>,
    /// `(episode, success rate, SPL)` of evaluations over many episodes (a run over many
    /// maps); empty for a run on one map.
    pub eval_rates: &'a [(usize, f64, f64)],
}

const SIZE: (u32, u32) = (1000, 760);

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The axes and grid of a panel over episodes.
fn draw_mesh<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, y_desc: &str) -> Result<(), String> {
    chart
        .configure_mesh()
        .x_desc("episode")
        .y_desc(y_desc)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .label_style((FONT_FAMILY, 15))
        .axis_desc_style((FONT_FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())
}

/// A panel's legend box at `position`.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT_FAMILY, 14))
        .draw()
        .map_err(|e| e.to_string())
}
/// The height of the panel of evaluation rates.
const RATES_HEIGHT: u32 = 330;

impl Curves<'_> {
    /// The figure's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        if self.eval_rates.is_empty() {
            SIZE
        } else {
            (SIZE.0, SIZE.1 + RATES_HEIGHT)
        }
    }

    /// Success rate and SPL of the evaluations, in percent.
    fn rates_panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let n = self.returns.len().max(1);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .margin_right(28)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(1f64..n as f64, 0f64..100f64)
            .map_err(err)?;
        draw_mesh(&mut chart, "evaluation (%)")?;
        let green = RGBColor(44, 160, 44);
        let purple = RGBColor(148, 103, 189);
        for (label, color, pick) in [
            ("success rate", green, 1usize),
            ("SPL x 100", purple, 2usize),
        ] {
            let pts: Vec<(f64, f64)> = self
                .eval_rates
                .iter()
                .map(|&(e, s, spl)| (e as f64, 100.0 * if pick == 1 { s } else { spl }))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    }
}

fn range(v: &[f64]) -> (f64, f64) {
    let lo = v
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::INFINITY, f64::min);
    let hi = v
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    // A flat curve still gets a readable axis.
    let pad = ((hi - lo) * 0.05)
        .max(hi.abs().max(lo.abs()).max(1.0) * 0.05)
        .max(2.5);
    (lo - pad, hi + pad)
}

impl Curves<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        values: &[f64],
        y_desc: &str,
        color: RGBColor,
        with_evals: bool,
    ) -> Result<(), String> {
        let n = values.len().max(1);
        let (lo, mut hi) = range(values);
        // Room above the curve for the row of evaluation markers.
        let marker_y = hi;
        if with_evals {
            hi += (hi - lo) * 0.06;
        }
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .margin_right(28)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(1f64..n as f64, lo..hi)
            .map_err(err)?;
        draw_mesh(&mut chart, y_desc)?;
        let pale = RGBColor(
            (color.0 as u16 * 2 / 5 + 153) as u8,
            (color.1 as u16 * 2 / 5 + 153) as u8,
            (color.2 as u16 * 2 / 5 + 153) as u8,
        );
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            v.iter()
                .enumerate()
                .map(|(i, &y)| ((i + 1) as f64, y))
                .collect()
        };
        chart
            .draw_series(LineSeries::new(pts(values), pale.stroke_width(1)))
            .map_err(err)?
            .label(format!("per episode ({y_desc})"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], pale.stroke_width(2))
            });
        chart
            .draw_series(LineSeries::new(
                pts(&moving_average(values, WINDOW)),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("{WINDOW}-episode moving average"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
            });
        if with_evals && !self.evals.is_empty() && self.eval_rates.is_empty() {
            let top = marker_y + (hi - marker_y) * 0.5;
            let green = RGBColor(44, 160, 44);
            let red = RGBColor(214, 39, 40);
            chart
                .draw_series(self.evals.iter().map(|&(e, ok)| {
                    Circle::new(
                        (e as f64, top),
                        3,
                        if ok { green.filled() } else { red.filled() },
                    )
                }))
                .map_err(err)?
                .label("greedy evaluation: success / failure")
                .legend(move |(x, y)| Circle::new((x + 12, y), 4, green.filled()));
        }
        if let (true, Some(s)) = (with_evals, self.solved_at) {
            chart
                .draw_series(LineSeries::new(
                    vec![(s as f64, lo), (s as f64, hi)],
                    RGBColor(44, 160, 44).stroke_width(1),
                ))
                .map_err(err)?
                .label(format!("solved at episode {s}"))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], RGBColor(44, 160, 44))
                });
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}

impl Drawable for Curves<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (title, body) = root.split_vertically(40);
        title
            .draw_text(
                &self.title,
                &TextStyle::from((FONT_FAMILY, 22).into_font()).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ),
                ),
                ((SIZE.0 / 2) as i32, 20),
            )
            .map_err(|e| e.to_string())?;
        let (top, rest) = body.split_vertically((SIZE.1 - 40) / 2);
        self.panel(&top, self.returns, "return", RGBColor(31, 119, 180), true)?;
        if self.eval_rates.is_empty() {
            return self.panel(&rest, self.steps, "steps", RGBColor(255, 127, 14), false);
        }
        let (middle, bottom) = rest.split_vertically((SIZE.1 - 40) / 2);
        self.panel(&middle, self.steps, "steps", RGBColor(255, 127, 14), false)?;
        self.rates_panel(&bottom)
    }
}

/// Draws the learning curves to `out` (.png or .svg).
pub fn render_curves(curves: &Curves<'_>, out: &Path) -> Result<(), RenderError> {
    render_figure(curves, curves.size(), out)
}

/// The two figures of a finished run, in its directory: `path.png` (the final greedy path
/// over the map, after shortcut smoothing too when it succeeded, the exact shortest path
/// dashed) and `curves.png` (these curves from its
/// records). `rlpath train` and `rlpath.train` both draw them; returns their paths.
///
/// # Errors
/// A figure that cannot be drawn or written.
pub fn draw_run_figures(
    rundir: &rlpath_train::RunDir,
    map: &rlpath_map::Map,
    optimal: &[rlpath_map::Point],
    outcome: &rlpath_train::Outcome,
    over_maps: bool,
) -> Result<(std::path::PathBuf, std::path::PathBuf), RenderError> {
    use rlpath_train::files::{CURVES_FIGURE, PATH_FIGURE};
    let summary = &outcome.summary;
    let plot = rundir.path().join(PATH_FIGURE);
    let mut overlays = vec![crate::render::PathOverlay {
        label: summary.algo.clone(),
        points: outcome.final_rollout.waypoints.clone(),
        color: crate::figures::color(0),
        dashed: false,
    }];
    // The post-processed path where the run has one (a success on a static map),
    // labelled as such.
    if let Some(cut) = &outcome.final_shortcut {
        overlays.push(crate::render::PathOverlay {
            label: "after shortcut smoothing".to_string(),
            points: cut.clone(),
            color: crate::figures::color(1),
            dashed: false,
        });
    }
    crate::figures::paths::render_with_exact(map, overlays, Some(optimal), None, &plot)?;
    let curves_png = rundir.path().join(CURVES_FIGURE);
    let returns: Vec<f64> = rundir.episodes().iter().map(|e| e.ret).collect();
    let steps: Vec<f64> = rundir
        .episodes()
        .iter()
        .map(|e| f64::from(e.steps))
        .collect();
    let evals: Vec<(usize, bool)> = rundir
        .evals()
        .iter()
        .map(|e| (e.episode, e.success))
        .collect();
    // A run over many maps evaluates on many episodes: its rates are what to plot.
    let eval_rates: Vec<(usize, f64, f64)> = if over_maps {
        rundir
            .evals()
            .iter()
            .map(|e| (e.episode, e.success_rate, e.spl))
            .collect()
    } else {
        Vec::new()
    };
    render_curves(
        &Curves {
            title: format!("{} on {}, seed {}", summary.algo, summary.map, summary.seed),
            returns: &returns,
            steps: &steps,
            evals: &evals,
            solved_at: summary.solved_at,
            eval_rates: &eval_rates,
        },
        &curves_png,
    )?;
    Ok((plot, curves_png))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_render_to_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let returns: Vec<f64> = (0..120).map(|i| -100.0 + i as f64).collect();
        let steps: Vec<f64> = (0..120).map(|i| 100.0 - (i as f64) * 0.5).collect();
        let evals: Vec<(usize, bool)> = (1..=12).map(|k| (10 * k, k > 6)).collect();
        let c = Curves {
            title: "her-sac on test".into(),
            returns: &returns,
            steps: &steps,
            evals: &evals,
            solved_at: Some(70),
            eval_rates: &[],
        };
        let png = dir.path().join("c.png");
        render_curves(&c, &png).unwrap();
        assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
        let svg = dir.path().join("c.svg");
        render_curves(&c, &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("solved at episode 70") && text.contains("moving average"));
    }

    #[test]
    fn empty_curves_still_render() {
        let dir = tempfile::tempdir().unwrap();
        let c = Curves {
            title: "empty".into(),
            returns: &[],
            steps: &[],
            evals: &[],
            eval_rates: &[(50, 0.2, 0.15), (100, 0.4, 0.33)],
            solved_at: None,
        };
        render_curves(&c, &dir.path().join("e.png")).unwrap();
    }
}
