//! The figures of `rlpath benchmark`, drawn from its results in memory (PNG and SVG
//! through [`crate::render::render_figure`]), beside its tables:
//!
//! - `success_by_group` and `spl_by_group`: grouped bars, a group per suite group (in the
//!   order they first appear), a bar per method: the success rate in %, the mean SPL;
//! - `success_by_length`: the success rate against the exact shortest path's length, the
//!   episodes in [`LENGTH_BINS`] bins of equal count, a line per method;
//! - `report.html` ([`page`]): the table, these figures and the example episodes step by
//!   step (animated SVGs), in one self-contained page;
//! - `metrics_by_speed` (runs at several mover speeds): success, collision and time-out
//!   rates and SPL against the speed, a line per method (`benchmark/speed.rs`);
//! - `example_paths`: the kept example episodes ([`Example`]), a panel each: the map, the
//!   policy methods' paths (the planners' without a policy) and the exact path dashed
//!   (drawn in `benchmark/examples.rs`).

mod examples;
pub mod page;
pub mod speed;

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use rlpath_experiment::benchmark::{summarise, EpisodeResult, Example};

use super::{
    caption, color, layout, legend_strip, padded_range, Grid, Sample, LEGEND_HEIGHT, TITLE_HEIGHT,
};
use crate::fonts::FONT_FAMILY;
use crate::render::{render_figure, Drawable};
use crate::ReportError;
use examples::ExampleGrid;

/// The figures' file stems (each is written as `.png` and `.svg`).
pub const SUCCESS_BY_GROUP: &str = "success_by_group";
pub const SPL_BY_GROUP: &str = "spl_by_group";
pub const SUCCESS_BY_LENGTH: &str = "success_by_length";
pub const EXAMPLE_PATHS: &str = "example_paths";
pub const METRICS_BY_SPEED: &str = "metrics_by_speed";
pub const METRICS_BY_COUNT: &str = "metrics_by_count";
/// Bins of the success-by-length figure (fewer with fewer distinct lengths).
pub const LENGTH_BINS: usize = 8;

/// Writes the benchmark's figures into `out` (created if needed), each as PNG and SVG,
/// atomically; returns the files written, PNG before SVG. No results, no figures; no
/// examples, no example figure.
///
/// # Errors
/// `out` cannot be created, or a figure cannot be drawn or written.
pub fn write_benchmark_figures(
    out: &Path,
    results: &[EpisodeResult],
    examples: &[Example],
) -> Result<Vec<PathBuf>, ReportError> {
    if results.is_empty() {
        return Ok(Vec::new());
    }
    std::fs::create_dir_all(out).map_err(|source| ReportError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    let mut write = |figure: &dyn Fn(&Path) -> Result<(), ReportError>, stem: &str| {
        for ext in ["png", "svg"] {
            let path = out.join(format!("{stem}.{ext}"));
            figure(&path)?;
            written.push(path);
        }
        Ok::<(), ReportError>(())
    };
    let methods = methods_of(results);
    for (stem, spl) in [(SUCCESS_BY_GROUP, false), (SPL_BY_GROUP, true)] {
        let bars = GroupBars::new(results, &methods, spl);
        write(&|p| Ok(render_figure(&bars, bars.size(), p)?), stem)?;
    }
    let lines = LengthLines::new(results, &methods);
    write(
        &|p| Ok(render_figure(&lines, lines.size(), p)?),
        SUCCESS_BY_LENGTH,
    )?;
    for (setting, stem) in [
        (speed::Setting::Speed, METRICS_BY_SPEED),
        (speed::Setting::Count, METRICS_BY_COUNT),
    ] {
        if let Some(lines) = speed::SpeedLines::new(results, &methods, setting) {
            write(&|p| Ok(render_figure(&lines, lines.size(), p)?), stem)?;
        }
    }
    if !examples.is_empty() {
        let grid = ExampleGrid {
            methods: &methods,
            examples,
        };
        write(
            &|p| Ok(render_figure(&grid, grid.size(), p)?),
            EXAMPLE_PATHS,
        )?;
    }
    Ok(written)
}

/// The methods in the order they first appear.
fn methods_of(results: &[EpisodeResult]) -> Vec<String> {
    let mut m: Vec<String> = Vec::new();
    for r in results {
        if !m.contains(&r.method) {
            m.push(r.method.clone());
        }
    }
    m
}

fn legend_of(methods: &[String], sample: fn(RGBColor) -> Sample) -> Vec<(Sample, String)> {
    methods
        .iter()
        .enumerate()
        .map(|(i, m)| (sample(color(i)), m.clone()))
        .collect()
}

fn text(size: u32, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, size).into_font()).pos(Pos::new(h, v))
}

/// Success rate or SPL per (method, group): grouped bars.
struct GroupBars {
    title: &'static str,
    spl: bool,
    methods: Vec<String>,
    /// Group names with their episode counts.
    groups: Vec<(String, usize)>,
    /// `values[method][group]`, in [0, 1].
    values: Vec<Vec<Option<f64>>>,
}

const BAR_PX: u32 = 26;
const GROUP_GAP_PX: u32 = 34;
const MAX_BAR_PX: f64 = 70.0;
const BARS_HEIGHT: u32 = 470;

impl GroupBars {
    fn new(results: &[EpisodeResult], methods: &[String], spl: bool) -> Self {
        let summaries = summarise(results);
        let mut groups: Vec<(String, usize)> = Vec::new();
        for r in results {
            if !groups.iter().any(|(g, _)| *g == r.group) {
                let n = results
                    .iter()
                    .filter(|x| x.group == r.group && x.method == r.method)
                    .count();
                groups.push((r.group.clone(), n));
            }
        }
        let values = methods
            .iter()
            .map(|m| {
                groups
                    .iter()
                    .map(|(g, _)| {
                        summaries
                            .iter()
                            .find(|s| &s.method == m && &s.group == g)
                            .map(|s| if spl { s.spl } else { s.success_rate })
                    })
                    .collect()
            })
            .collect();
        Self {
            title: if spl {
                "SPL by group"
            } else {
                "Success rate by group"
            },
            spl,
            methods: methods.to_vec(),
            groups,
            values,
        }
    }

    fn label(&self, g: usize) -> String {
        let (name, n) = &self.groups[g];
        format!("{name} (n={n})")
    }

    /// Pixels per group: its bars and a gap, or its label.
    fn group_px(&self) -> u32 {
        let label = (0..self.groups.len())
            .map(|g| self.label(g).chars().count() as u32 * 9 + 16)
            .max()
            .unwrap_or(0);
        (self.methods.len() as u32 * BAR_PX + GROUP_GAP_PX).max(label)
    }

    fn size(&self) -> (u32, u32) {
        let w = (110 + self.groups.len() as u32 * self.group_px()).max(760);
        (w, TITLE_HEIGHT + LEGEND_HEIGHT + BARS_HEIGHT)
    }
}

impl Drawable for GroupBars {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let (w, _) = self.size();
        let grid = Grid {
            rows: 1,
            cols: 1,
            panel: (w, BARS_HEIGHT),
        };
        let (legend, panels) = layout(root, &grid, self.title)?;
        legend_strip(&legend, &legend_of(&self.methods, Sample::Fill))?;
        let n = self.groups.len();
        // Percent for the success rate; the top leaves room for the values over the bars.
        let scale = if self.spl { 1.0 } else { 100.0 };
        let mut chart = ChartBuilder::on(&panels[0])
            .margin(10)
            .margin_right(24)
            .x_label_area_size(52)
            .y_label_area_size(66)
            .build_cartesian_2d(-0.5f64..n as f64 - 0.5, 0f64..1.12 * scale)
            .map_err(err)?;
        // Group i is centred on x = i: ticks at the integers, labelled with the groups.
        let label = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
                self.label(i as usize)
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&label)
            .y_labels(6)
            .y_label_formatter(&|v| {
                if self.spl {
                    format!("{v:.1}")
                } else {
                    format!("{v:.0}")
                }
            })
            .x_desc("suite group (episodes per method)")
            .y_desc(if self.spl {
                "SPL (0 to 1)"
            } else {
                "success rate (%)"
            })
            .label_style((FONT_FAMILY, 15))
            .axis_desc_style((FONT_FAMILY, 16))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(err)?;
        // Bars share 80 % of their group's width, each at most MAX_BAR_PX wide.
        let m = self.methods.len().max(1);
        let group_px = f64::from(chart.plotting_area().dim_in_pixel().0) / n.max(1) as f64;
        let bw = (0.8 / m as f64).min(MAX_BAR_PX / group_px);
        let bar_px = group_px * bw;
        let value_style = text(12, HPos::Center, VPos::Bottom);
        for (k, row) in self.values.iter().enumerate() {
            for (g, v) in row.iter().enumerate() {
                let Some(v) = v else { continue };
                let x0 = g as f64 - bw * m as f64 / 2.0 + k as f64 * bw;
                let (lo, hi) = (x0 + bw * 0.08, x0 + bw * 0.92);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(lo, 0.0), (hi, v * scale)],
                        color(k).filled(),
                    )))
                    .map_err(err)?;
                // The value over the bar, where it fits.
                if bar_px >= if self.spl { 28.0 } else { 20.0 } {
                    let t = if self.spl {
                        format!("{v:.2}")
                    } else {
                        format!("{:.0}", v * 100.0)
                    };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            t,
                            (x0 + bw / 2.0, v * scale + 0.01 * scale),
                            value_style.clone(),
                        )))
                        .map_err(err)?;
                }
            }
        }
        Ok(())
    }
}

/// A bin of the success-by-length figure.
#[derive(Clone, Debug, PartialEq)]
pub struct LengthBin {
    /// The least and greatest exact length of its episodes.
    pub lo: f64,
    pub hi: f64,
    /// The mean exact length of its episodes (the figure's x).
    pub centre: f64,
    pub episodes: usize,
}

/// `lengths` (one per episode) in at most `bins` bins of about equal count, by value: a
/// bin starts at a length and holds every episode of that length.
pub fn length_bins(lengths: &[f64], bins: usize) -> Vec<LengthBin> {
    let mut l: Vec<f64> = lengths.iter().copied().filter(|v| v.is_finite()).collect();
    l.sort_by(f64::total_cmp);
    let n = l.len();
    if n == 0 || bins == 0 {
        return Vec::new();
    }
    let k = bins.min(n);
    let mut starts: Vec<f64> = vec![l[0]];
    for j in 1..k {
        let e = l[j * n / k];
        if e > *starts.last().unwrap_or(&f64::NEG_INFINITY) {
            starts.push(e);
        }
    }
    starts
        .iter()
        .enumerate()
        .map(|(j, &lo)| {
            let next = starts.get(j + 1).copied().unwrap_or(f64::INFINITY);
            let inside: Vec<f64> = l.iter().copied().filter(|&v| v >= lo && v < next).collect();
            LengthBin {
                lo,
                hi: inside.last().copied().unwrap_or(lo),
                centre: inside.iter().sum::<f64>() / inside.len().max(1) as f64,
                episodes: inside.len(),
            }
        })
        .collect()
}

/// The bin of `v` among `bins` (as [`length_bins`] made them).
fn bin_of(bins: &[LengthBin], v: f64) -> Option<usize> {
    bins.iter().rposition(|b| v >= b.lo)
}

/// Success rate per length bin: a line per method.
struct LengthLines {
    methods: Vec<String>,
    bins: Vec<LengthBin>,
    /// `rates[method][bin]`, in [0, 1].
    rates: Vec<Vec<Option<f64>>>,
}

const LINES_PANEL: (u32, u32) = (900, 470);

impl LengthLines {
    fn new(results: &[EpisodeResult], methods: &[String]) -> Self {
        // Every method runs every episode: the first one's results are the episodes.
        let lengths: Vec<f64> = results
            .iter()
            .filter(|r| r.method == methods[0])
            .map(|r| r.optimal_length)
            .collect();
        let bins = length_bins(&lengths, LENGTH_BINS);
        let rates = methods
            .iter()
            .map(|m| {
                let mut ok = vec![(0usize, 0usize); bins.len()];
                for r in results.iter().filter(|r| &r.method == m) {
                    if let Some(b) = bin_of(&bins, r.optimal_length) {
                        ok[b].0 += usize::from(r.success);
                        ok[b].1 += 1;
                    }
                }
                ok.iter()
                    .map(|&(s, n)| (n > 0).then(|| s as f64 / n as f64))
                    .collect()
            })
            .collect();
        Self {
            methods: methods.to_vec(),
            bins,
            rates,
        }
    }

    fn size(&self) -> (u32, u32) {
        Grid::new(1, 1, LINES_PANEL, 0).size()
    }
}

impl Drawable for LengthLines {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let grid = Grid::new(1, 1, LINES_PANEL, 0);
        let (legend, panels) = layout(root, &grid, "Success rate by exact shortest path length")?;
        legend_strip(&legend, &legend_of(&self.methods, Sample::LineMarker))?;
        let episodes: usize = self.bins.iter().map(|b| b.episodes).sum();
        let body = caption(
            &panels[0],
            &format!(
                "{episodes} episodes in {} bins of about equal count (shaded), each at its mean length",
                self.bins.len()
            ),
        )?;
        let x = padded_range(self.bins.iter().flat_map(|b| [b.lo, b.hi]));
        let mut chart = ChartBuilder::on(&body)
            .margin(10)
            .margin_right(24)
            .x_label_area_size(48)
            .y_label_area_size(66)
            .build_cartesian_2d(x.0..x.1, -4f64..104.0)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("exact shortest path length (world units)")
            .y_desc("success rate (%)")
            .x_labels(10)
            .y_labels(6)
            .x_label_formatter(&super::value_label(x))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FONT_FAMILY, 15))
            .axis_desc_style((FONT_FAMILY, 16))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(err)?;
        // Each bin's range of lengths (to the next bin's least), shaded in turn.
        chart
            .draw_series(self.bins.iter().enumerate().map(|(j, b)| {
                let grey = if j.is_multiple_of(2) { 236 } else { 247 };
                let end = self.bins.get(j + 1).map_or(b.hi, |next| next.lo);
                Rectangle::new(
                    [(b.lo, -4.0), (end.max(b.lo + 1e-9), 104.0)],
                    RGBColor(grey, grey, grey).filled(),
                )
            }))
            .map_err(err)?;
        let n = self.methods.len();
        for (k, row) in self.rates.iter().enumerate() {
            let pts: Vec<(f64, f64)> = self
                .bins
                .iter()
                .zip(row)
                .filter_map(|(b, r)| r.map(|r| (b.centre, 100.0 * r)))
                .collect();
            draw_method_line(&mut chart, k, n, pts)?;
        }
        Ok(())
    }
}

/// Method `k` of `n`'s line through `pts`, with a marker at each: earlier methods wider,
/// later ones thinner on top, so that coinciding lines stay visible.
fn draw_method_line<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    k: usize,
    n: usize,
    pts: Vec<(f64, f64)>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let under = (n - 1 - k) as u32;
    let (width, radius) = ((2 + 2 * under).min(8), (4 + 2 * under).min(10) as i32);
    let c = color(k);
    chart
        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(width)))
        .map_err(err)?;
    chart
        .draw_series(pts.into_iter().map(|p| Circle::new(p, radius, c.filled())))
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_hold_about_equal_counts_and_every_episode_of_a_length() {
        let l: Vec<f64> = (0..16).map(f64::from).collect();
        let b = length_bins(&l, 8);
        assert_eq!(b.len(), 8);
        assert!(b.iter().all(|b| b.episodes == 2));
        assert_eq!((b[0].lo, b[0].hi, b[0].centre), (0.0, 1.0, 0.5));
        assert_eq!(bin_of(&b, 15.0), Some(7));
        assert_eq!(bin_of(&b, 2.0), Some(1));
        // Ties: fewer bins, none empty, every episode in one.
        let b = length_bins(&[3.0, 3.0, 3.0, 3.0, 5.0, 7.0], 4);
        assert_eq!(b.iter().map(|b| b.episodes).sum::<usize>(), 6);
        assert!(b.iter().all(|b| b.episodes > 0));
        assert_eq!(b[0].episodes, 4);
        assert!(length_bins(&[], 8).is_empty());
        assert_eq!(length_bins(&[2.0], 8).len(), 1);
    }
}
