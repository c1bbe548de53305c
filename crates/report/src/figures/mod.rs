//! The comparison's figures, drawn from run records alone (PNG and SVG through
//! [`crate::render::render_figure`], text in the bundled font):
//!
//! - [`episodes`]: reward or steps per episode, one panel per (algorithm, map) in the
//!   paper's layout "(a) DDPG, map1", ...: the mean over seeds with a min-max band and its
//!   20-episode moving average;
//! - [`success`]: the fraction of seeds whose greedy evaluation succeeded, over episodes,
//!   one line per algorithm and one panel per map;
//! - [`paths`]: the final greedy path of every algorithm over a map, the exact shortest
//!   path dashed;
//! - [`benchmark`]: `rlpath benchmark`'s figures (success and SPL by group, success by
//!   path length, example episodes), from its results in memory.
//!
//! This module holds what they share: the palette, panel captions and letters, the grid
//! of panels, the legend strip and the over-seeds statistics.

pub mod benchmark;
pub mod episodes;
pub mod paths;
pub mod success;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::fonts::FONT_FAMILY;

/// Colours of algorithms, in order (Tableau 10 without its grey, kept for references).
pub const PALETTE: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of the `i`-th algorithm.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// `c` mixed with white: `amount` 0 is `c`, 1 is white.
pub fn lighten(c: RGBColor, amount: f64) -> RGBColor {
    let mix = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * amount).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// An algorithm's name as the paper writes it: `her-sac-v1` -> `HER-SAC-v1`.
pub fn display_name(algo: &str) -> String {
    algo.split('-')
        .map(|part| {
            if part.len() >= 2
                && part.starts_with('v')
                && part[1..].chars().all(|c| c.is_ascii_digit())
            {
                part.to_string()
            } else {
                part.to_uppercase()
            }
        })
        .collect::<Vec<_>>()
        .join("-")
}

/// The panel letter of the `i`-th panel: a, b, ..., z, aa, ab, ...
pub fn panel_letter(i: usize) -> String {
    let mut n = i;
    let mut s = Vec::new();
    loop {
        s.push(b'a' + (n % 26) as u8);
        if n < 26 {
            break;
        }
        n = n / 26 - 1;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
}

/// Per-episode statistics over seeds: `mean[i]`, `min[i]`, `max[i]` over the seeds that
/// have episode `i + 1`, and `count[i]` of them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Band {
    pub mean: Vec<f64>,
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    pub count: Vec<usize>,
}

impl Band {
    /// The statistics of `series` (one vector per seed, episode 1 first).
    pub fn of(series: &[Vec<f64>]) -> Self {
        let n = series.iter().map(Vec::len).max().unwrap_or(0);
        let mut b = Band::default();
        for i in 0..n {
            let vals: Vec<f64> = series.iter().filter_map(|s| s.get(i).copied()).collect();
            let k = vals.len();
            b.mean.push(vals.iter().sum::<f64>() / k as f64);
            b.min
                .push(vals.iter().copied().fold(f64::INFINITY, f64::min));
            b.max
                .push(vals.iter().copied().fold(f64::NEG_INFINITY, f64::max));
            b.count.push(k);
        }
        b
    }
}

/// A finite, padded value range covering `values` (a readable axis for flat data too).
pub fn padded_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(hi.abs().max(lo.abs()).max(1.0) * 0.02);
    (lo - pad, hi + pad)
}

/// The grid of panels: `rows x cols`, each `panel` pixels, below a title and a legend strip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub rows: usize,
    pub cols: usize,
    pub panel: (u32, u32),
}

/// Height of a figure's title line.
pub const TITLE_HEIGHT: u32 = 44;
/// Height of a figure's legend strip.
pub const LEGEND_HEIGHT: u32 = 34;
/// Height of a panel's caption line.
pub const CAPTION_HEIGHT: u32 = 28;

impl Grid {
    /// A grid of `rows x cols` panels, each at least `min_panel` pixels, the figure at
    /// least `min_width` wide.
    pub fn new(rows: usize, cols: usize, min_panel: (u32, u32), min_width: u32) -> Self {
        let (rows, cols) = (rows.max(1), cols.max(1));
        let w = min_panel.0.max(min_width.div_ceil(cols as u32));
        Self {
            rows,
            cols,
            panel: (w, min_panel.1),
        }
    }

    /// The figure's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (
            self.panel.0 * self.cols as u32,
            TITLE_HEIGHT + LEGEND_HEIGHT + self.panel.1 * self.rows as u32,
        )
    }
}

/// A figure's legend strip and its panels in reading order.
pub type Areas<DB> = (DrawingArea<DB, Shift>, Vec<DrawingArea<DB, Shift>>);

/// Draws the title, splits off the legend strip and returns (legend strip, panels in
/// reading order).
pub fn layout<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &Grid,
    title: &str,
) -> Result<Areas<DB>, String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (title_area, rest) = root.split_vertically(TITLE_HEIGHT);
    let (w, _) = title_area.dim_in_pixel();
    title_area
        .draw_text(
            title,
            &TextStyle::from((FONT_FAMILY, 24).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center)),
            ((w / 2) as i32, (TITLE_HEIGHT / 2) as i32),
        )
        .map_err(err)?;
    let (legend, body) = rest.split_vertically(LEGEND_HEIGHT);
    let panels = body.split_evenly((grid.rows, grid.cols));
    Ok((legend, panels))
}

/// What a legend entry's sample looks like.
#[derive(Clone, Copy, Debug)]
pub enum Sample {
    /// A line of this width.
    Line(RGBColor, u32),
    /// A line with a marker.
    LineMarker(RGBColor),
    /// A filled box.
    Fill(RGBColor),
}

/// Draws legend entries side by side, centred in `area` (on more lines, in a smaller
/// font, when they do not fit on one).
pub fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Sample, String)],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    const SAMPLE: i32 = 30;
    const GAP: i32 = 26;
    let (w, h) = area.dim_in_pixel();
    let measure = |size: u32| -> (TextStyle, Vec<i32>) {
        let style = TextStyle::from((FONT_FAMILY, size).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        let widths = entries
            .iter()
            .map(|(_, text)| {
                let tw = area
                    .estimate_text_size(text, &style)
                    .map_or(text.len() as u32 * size / 2, |s| s.0);
                SAMPLE + 8 + tw as i32
            })
            .collect();
        (style, widths)
    };
    // One line when it fits; else lines of a smaller font, each as full as it goes.
    let (mut style, mut widths) = measure(16);
    let line_width = |ws: &[i32]| ws.iter().sum::<i32>() + GAP * (ws.len() as i32 - 1).max(0);
    let mut lines: Vec<std::ops::Range<usize>> = Vec::new();
    if line_width(&widths) <= w as i32 - 8 {
        lines.push(0..entries.len());
    } else {
        (style, widths) = measure(13);
        let mut start = 0;
        for i in 0..entries.len() {
            if i > start && line_width(&widths[start..=i]) > w as i32 - 8 {
                lines.push(start..i);
                start = i;
            }
        }
        lines.push(start..entries.len());
    }
    let n = lines.len() as i32;
    for (row, range) in lines.into_iter().enumerate() {
        let total = line_width(&widths[range.clone()]);
        let mut x = ((w as i32 - total) / 2).max(4);
        let y = (h as i32 * (2 * row as i32 + 1)) / (2 * n);
        for ((sample, text), width) in entries[range.clone()].iter().zip(&widths[range]) {
            match *sample {
                Sample::Line(c, width) => area.draw(&PathElement::new(
                    vec![(x, y), (x + SAMPLE, y)],
                    c.stroke_width(width),
                )),
                Sample::LineMarker(c) => area
                    .draw(&PathElement::new(
                        vec![(x, y), (x + SAMPLE, y)],
                        c.stroke_width(2),
                    ))
                    .and_then(|_| area.draw(&Circle::new((x + SAMPLE / 2, y), 4, c.filled()))),
                Sample::Fill(c) => area.draw(&Rectangle::new(
                    [(x, y - 6), (x + SAMPLE, y + 6)],
                    c.filled(),
                )),
            }
            .map_err(err)?;
            area.draw_text(text, &style, (x + SAMPLE + 8, y))
                .map_err(err)?;
            x += width + GAP;
        }
    }
    Ok(())
}

/// Draws a panel's caption on its top line and returns the area below it.
pub fn caption<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    let (top, rest) = panel.split_vertically(CAPTION_HEIGHT);
    let (w, _) = top.dim_in_pixel();
    top.draw_text(
        text,
        &TextStyle::from((FONT_FAMILY, 18).into_font()).pos(Pos::new(HPos::Center, VPos::Center)),
        ((w / 2) as i32, (CAPTION_HEIGHT / 2 + 2) as i32),
    )
    .map_err(|e| e.to_string())?;
    Ok(rest)
}

/// A centred note in an otherwise empty panel.
pub fn empty_note<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    area.draw_text(
        text,
        &TextStyle::from((FONT_FAMILY, 16).into_font())
            .color(&RGBColor(120, 120, 120))
            .pos(Pos::new(HPos::Center, VPos::Center)),
        ((w / 2) as i32, (h / 2) as i32),
    )
    .map_err(|e| e.to_string())
}

/// Episode axis ticks: whole numbers.
pub fn int_label(v: &f64) -> String {
    format!("{v:.0}")
}

/// Value ticks: whole numbers when the range is wide, two decimals otherwise.
pub fn value_label(range: (f64, f64)) -> impl Fn(&f64) -> String {
    let wide = (range.1 - range.0) >= 10.0;
    move |v: &f64| {
        if wide {
            format!("{v:.0}")
        } else {
            let s = format!("{v:.2}");
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_letters_and_bands() {
        assert_eq!(display_name("her-sac-v1"), "HER-SAC-v1");
        assert_eq!(display_name("ddpg"), "DDPG");
        assert_eq!(panel_letter(0), "a");
        assert_eq!(panel_letter(5), "f");
        assert_eq!(panel_letter(25), "z");
        assert_eq!(panel_letter(26), "aa");
        assert_eq!(panel_letter(27), "ab");
        let b = Band::of(&[vec![1.0, 2.0, 3.0], vec![3.0, 4.0]]);
        assert_eq!(b.mean, vec![2.0, 3.0, 3.0]);
        assert_eq!(b.min, vec![1.0, 2.0, 3.0]);
        assert_eq!(b.max, vec![3.0, 4.0, 3.0]);
        assert_eq!(b.count, vec![2, 2, 1]);
        assert_eq!(lighten(RGBColor(0, 100, 255), 0.5), RGBColor(128, 178, 255));
        let (lo, hi) = padded_range([5.0, 5.0]);
        assert!(lo < 5.0 && hi > 5.0);
        assert_eq!(padded_range([f64::NAN]), (0.0, 1.0));
    }
}
