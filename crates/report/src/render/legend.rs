//! Where a map figure's legend goes: the place that covers the least of what matters, or
//! below the plot when every place inside would cover a path, the start or the goal.

use plotters::coord::Shift;
use plotters::element::{Circle, DashedPathElement, PathElement, Rectangle};
use plotters::prelude::{DrawingArea, DrawingAreaErrorKind, DrawingBackend, SeriesLabelPosition};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, TextStyle};
use rlpath_map::{segment_hits_open_rect, Map, Point, Rect};

use super::layout::{overlap_area, Layout};
use super::style::*;
use crate::fonts::FONT_FAMILY;

/// A score at or above this covers a path point or segment (1,000 each) or the start or
/// goal (500); below it, only obstacle area (at most 100).
pub(crate) const COVERS_SOMETHING: f64 = 500.0;

/// The width and height in pixels of a legend line's text (guessed from the character
/// count without the font).
pub(crate) fn text_size(label: &str) -> (f64, f64) {
    (FONT_FAMILY, LEGEND_FONT)
        .into_font()
        .box_size(label)
        .map(|(w, h)| (f64::from(w), f64::from(h)))
        .unwrap_or((
            label.chars().count() as f64 * LEGEND_FONT * 0.6,
            LEGEND_FONT,
        ))
}

/// The legend position, among the four corners and four edge middles, that covers the
/// fewest path segments, then start/goal, then obstacle area (ties: the first listed), for
/// `paths` drawn over `map` with a legend line each (`labels`; empty paths get none), with
/// its score (see [`COVERS_SOMETHING`]).
pub(crate) fn best_legend_position(
    map: &Map,
    paths: &[&[Point]],
    labels: &[String],
    layout: &Layout,
) -> (SeriesLabelPosition, f64) {
    use SeriesLabelPosition::*;
    let mut text_w = 0.0f64;
    let mut line_h = LEGEND_FONT;
    for (points, label) in paths.iter().zip(labels) {
        if points.is_empty() {
            continue;
        }
        let (tw, th) = text_size(label);
        text_w = text_w.max(tw);
        line_h = line_h.max(th);
    }
    let lines = paths.iter().filter(|p| !p.is_empty()).count() as f64;
    let size = (
        text_w + f64::from(LEGEND_SAMPLE_AREA + 2 * LEGEND_MARGIN) + 4.0,
        lines * line_h * 1.3 + f64::from(2 * LEGEND_MARGIN) + 4.0,
    );
    // Markers reach this far (in world units) past their centre.
    let marker = f64::from(START_RADIUS.max(GOAL_RADIUS)) / layout.scale;
    let covers = |r: &Rect, p: Point| r.grown(marker).contains_closed(p);
    let score = |r: &Rect| -> f64 {
        let mut s = 0.0;
        for points in paths {
            s += 1000.0 * points.iter().filter(|&&p| covers(r, p)).count() as f64;
            s += 1000.0
                * points
                    .windows(2)
                    .filter(|seg| segment_hits_open_rect(seg[0], seg[1], r))
                    .count() as f64;
        }
        for p in [map.start(), map.goal()] {
            if r.grown(map.goal_tolerance().max(marker)).contains_closed(p) {
                s += COVERS_SOMETHING;
            }
        }
        let area = (r.width() * r.height()).max(f64::MIN_POSITIVE);
        let covered: f64 = map.obstacles().iter().map(|o| overlap_area(o, r)).sum();
        s + 100.0 * covered / area
    };
    let candidates = [
        UpperRight,
        UpperLeft,
        LowerRight,
        LowerLeft,
        UpperMiddle,
        LowerMiddle,
        MiddleRight,
        MiddleLeft,
    ];
    let mut best = (UpperRight, f64::INFINITY);
    for pos in candidates {
        let s = score(&layout.legend_rect(&pos, size));
        if s < best.1 {
            best = (pos, s);
        }
    }
    best
}

/// A legend line sample's dashes and gaps, in pixels (inside the plot and below it).
pub(crate) const SAMPLE_DASH: (u32, u32) = (7, 4);

/// The corners of a shading's legend sample (a filled box) whose line starts at `(x, y)`.
pub(crate) fn fill_sample(x: i32, y: i32) -> [(i32, i32); 2] {
    let half = MARKER_RADIUS * 2;
    [(x + 4, y - half), (x + LEGEND_SAMPLE as i32 - 4, y + half)]
}

/// How a legend entry shows what it names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sample {
    /// A path: a line (dashed or not) with a marker in its middle.
    Line { dashed: bool },
    /// Shaded cells: a filled box.
    Fill,
}

/// One line of a legend drawn below the plot.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Entry {
    pub label: String,
    pub color: RGBColor,
    pub sample: Sample,
}

/// Draws `entries` in the strip below the plot of `layout`, each at its slot.
pub(crate) fn draw_legend_below<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    entries: &[Entry],
    slots: &[Slot],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let top = layout.strip_top();
    let left = f64::from(LEGEND_MARGIN);
    let text_style = TextStyle::from((FONT_FAMILY, LEGEND_FONT).into_font())
        .pos(Pos::new(HPos::Left, VPos::Center));
    let sample = LEGEND_SAMPLE as i32;
    for (e, s) in entries.iter().zip(slots) {
        let x = (left + s.x).round() as i32;
        let y = (top + s.y + LEGEND_FONT * 0.65).round() as i32;
        match e.sample {
            Sample::Fill => {
                root.draw(&Rectangle::new(
                    fill_sample(x, y),
                    e.color.mix(SHADING_ALPHA).filled(),
                ))?;
            }
            Sample::Line { dashed } => {
                let line = e.color.stroke_width(PATH_WIDTH);
                let ends = vec![(x, y), (x + sample, y)];
                if dashed {
                    let (dash, gap) = SAMPLE_DASH;
                    root.draw(&DashedPathElement::new(ends, dash, gap, line))?;
                } else {
                    root.draw(&PathElement::new(ends, line))?;
                }
                root.draw(&Circle::new(
                    (x + sample / 2, y),
                    MARKER_RADIUS,
                    e.color.filled(),
                ))?;
            }
        }
        root.draw_text(&e.label, &text_style, (x + LEGEND_SAMPLE_AREA as i32, y))?;
    }
    Ok(())
}

/// One legend entry laid out below the plot: its top-left pixel in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Slot {
    pub x: f64,
    pub y: f64,
}

/// Entries of `labels` laid out in rows below the plot, each row centred on the image and
/// as full as fits in `width` pixels: the top-left pixel of each entry (relative to the
/// strip's top) and the strip's height.
pub(crate) fn rows_below(labels: &[String], width: f64) -> (Vec<Slot>, f64) {
    let gap = 2.0 * f64::from(LEGEND_MARGIN);
    let sizes: Vec<(f64, f64)> = labels
        .iter()
        .map(|l| {
            let (w, h) = text_size(l);
            (f64::from(LEGEND_SAMPLE_AREA) + w, h.max(LEGEND_FONT))
        })
        .collect();
    let line_h = sizes.iter().map(|s| s.1).fold(LEGEND_FONT, f64::max) * 1.3;
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = f64::INFINITY;
    for (i, (w, _)) in sizes.iter().enumerate() {
        if used + gap + w > width {
            rows.push(Vec::new());
            used = -gap;
        }
        used += gap + w;
        if let Some(row) = rows.last_mut() {
            row.push(i);
        }
    }
    let mut slots = vec![Slot { x: 0.0, y: 0.0 }; labels.len()];
    for (r, row) in rows.iter().enumerate() {
        let total: f64 =
            row.iter().map(|&i| sizes[i].0).sum::<f64>() + gap * row.len().saturating_sub(1) as f64;
        let mut x = ((width - total) / 2.0).max(0.0);
        for &i in row {
            slots[i] = Slot {
                x,
                y: f64::from(LEGEND_MARGIN) + r as f64 * line_h,
            };
            x += sizes[i].0 + gap;
        }
    }
    let height = rows.len() as f64 * line_h + 2.0 * f64::from(LEGEND_MARGIN);
    (slots, height)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::load_map;

    fn map1() -> Map {
        load_map(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml")).unwrap()
    }

    #[test]
    fn the_legend_avoids_the_path() {
        let map = map1();
        let lay = Layout::new(map.width(), map.height());
        // A path hugging the top edge: the legend must go below.
        let path = [Point::new(0.5, 19.5), Point::new(19.5, 19.5)];
        let labels = vec!["along the top, length 19.00".to_string()];
        let (pos, _) = best_legend_position(&map, &[&path[..]], &labels, &lay);
        assert!(
            !matches!(
                pos,
                SeriesLabelPosition::UpperLeft
                    | SeriesLabelPosition::UpperMiddle
                    | SeriesLabelPosition::UpperRight
            ),
            "{pos:?}"
        );
    }
}
