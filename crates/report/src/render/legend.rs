//! Where a map figure's legend goes: the place that covers the least of what matters.

use plotters::prelude::SeriesLabelPosition;
use plotters::style::IntoFont;
use rlpath_map::{segment_hits_open_rect, Map, Point, Rect};

use super::layout::{overlap_area, Layout};
use super::style::*;
use crate::fonts::FONT_FAMILY;

/// The legend position, among the four corners and four edge middles, that covers the
/// fewest path segments, then start/goal, then obstacle area (ties: the first listed), for
/// `paths` drawn over `map` with a legend line each (`labels`; empty paths get none).
pub(crate) fn choose_legend_position(
    map: &Map,
    paths: &[&[Point]],
    labels: &[String],
    layout: &Layout,
) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let font = (FONT_FAMILY, LEGEND_FONT).into_font();
    let mut text_w = 0.0f64;
    let mut line_h = LEGEND_FONT;
    for (points, label) in paths.iter().zip(labels) {
        if points.is_empty() {
            continue;
        }
        // Without the font, guess from the character count.
        let (tw, th) = font
            .box_size(label)
            .map(|(w, h)| (f64::from(w), f64::from(h)))
            .unwrap_or((
                label.chars().count() as f64 * LEGEND_FONT * 0.6,
                LEGEND_FONT,
            ));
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
                s += 500.0;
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
    let mut best = (f64::INFINITY, UpperRight);
    for pos in candidates {
        let s = score(&layout.legend_rect(&pos, size));
        if s < best.0 {
            best = (s, pos);
        }
    }
    best.1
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
        let pos = choose_legend_position(&map, &[&path[..]], &labels, &lay);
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
