//! The example episodes of a benchmark, a panel each: the map (obstacles in black, their
//! clearance outlines in grey, the start as a yellow disc, the goal as a red disc in its
//! tolerance circle), the policy methods' paths (the planners' when no policy ran; a
//! cross where a failed one ends) and the exact shortest path dashed in grey.

use plotters::coord::Shift;
use plotters::prelude::*;
use rlpath_experiment::benchmark::{Example, MethodPath};

use crate::figures::paths::EXACT_COLOR;
use crate::figures::{caption, color, int_label, layout, legend_strip, panel_letter, Grid, Sample};
use crate::fonts::FONT_FAMILY;
use crate::render::Drawable;

/// The example episodes: a panel each.
pub(super) struct ExampleGrid<'a> {
    /// Every method, for its colour.
    pub methods: &'a [String],
    pub examples: &'a [Example],
}

const EXAMPLE_PANEL: (u32, u32) = (440, 470);
const EXAMPLE_COLUMNS: usize = 3;

impl ExampleGrid<'_> {
    fn grid(&self) -> Grid {
        let n = self.examples.len().max(1);
        let cols = n.min(EXAMPLE_COLUMNS);
        Grid::new(n.div_ceil(cols), cols, EXAMPLE_PANEL, 760)
    }

    pub fn size(&self) -> (u32, u32) {
        self.grid().size()
    }

    /// The paths drawn: the policy methods' when there are any, else the planners' but
    /// the exact one (drawn dashed from [`Example::exact`]).
    fn drawn<'e>(&self, ex: &'e Example) -> Vec<&'e MethodPath> {
        let policy = self
            .examples
            .iter()
            .any(|e| e.paths.iter().any(|p| p.policy));
        ex.paths
            .iter()
            .filter(|p| {
                if policy {
                    p.policy
                } else {
                    p.method != "exact"
                }
            })
            .collect()
    }

    fn color_of(&self, method: &str) -> RGBColor {
        color(self.methods.iter().position(|m| m == method).unwrap_or(0))
    }
}

impl Drawable for ExampleGrid<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let grid = self.grid();
        let (legend, panels) = layout(root, &grid, "Example episodes")?;
        let mut entries: Vec<(Sample, String)> = Vec::new();
        for p in self.examples.iter().flat_map(|e| self.drawn(e)) {
            if !entries.iter().any(|(_, m)| *m == p.method) {
                entries.push((Sample::Line(self.color_of(&p.method), 3), p.method.clone()));
            }
        }
        entries.push((
            Sample::Line(EXACT_COLOR, 2),
            "exact shortest (dashed)".into(),
        ));
        let failed = self
            .examples
            .iter()
            .flat_map(|e| self.drawn(e))
            .any(|p| !p.success && !p.waypoints.is_empty());
        if failed {
            entries.push((
                Sample::Fill(WHITE),
                "\u{00d7} where a failed path ends".into(),
            ));
        }
        legend_strip(&legend, &entries)?;
        for (i, (ex, area)) in self.examples.iter().zip(&panels).enumerate() {
            let ep = &ex.episode;
            let name = ep.map.name();
            let place = if name.starts_with(&ep.group) {
                name.to_string()
            } else {
                format!("{}: {name}", ep.group)
            };
            let body = caption(
                area,
                &format!(
                    "({}) {place}, exact {:.1}",
                    panel_letter(i),
                    ep.optimal_length
                ),
            )?;
            self.panel(&body, ex).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

impl ExampleGrid<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        body: &DrawingArea<DB, Shift>,
        ex: &Example,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let ep = &ex.episode;
        let map = &ep.map;
        let (w, h) = (map.width(), map.height());
        // Equal scale in x and y: the plot fits the panel, the slack goes to the margins.
        const XL: u32 = 28;
        const YL: u32 = 36;
        const M: u32 = 8;
        let (pw, ph) = body.dim_in_pixel();
        let aw = pw.saturating_sub(YL + 3 * M).max(1);
        let ah = ph.saturating_sub(XL + 2 * M).max(1);
        let scale = (f64::from(aw) / w).min(f64::from(ah) / h);
        let sw = aw - ((w * scale).round() as u32).clamp(1, aw);
        let sh = ah - ((h * scale).round() as u32).clamp(1, ah);
        let mut chart = ChartBuilder::on(body)
            .margin_left(M + sw / 2)
            .margin_right(2 * M + sw - sw / 2)
            .margin_top(M + sh / 2)
            .margin_bottom(M + sh - sh / 2)
            .x_label_area_size(XL)
            .y_label_area_size(YL)
            .build_cartesian_2d(0.0..w, 0.0..h)?;
        chart
            .configure_mesh()
            .x_labels(5)
            .y_labels(5)
            .x_label_formatter(&int_label)
            .y_label_formatter(&int_label)
            .label_style((FONT_FAMILY, 12))
            .bold_line_style(RGBColor(236, 236, 236))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        let inside = |r: &rlpath_map::Rect| {
            let (x0, y0) = (r.min.x.max(0.0), r.min.y.max(0.0));
            let (x1, y1) = (r.max.x.min(w), r.max.y.min(h));
            (x0 < x1 && y0 < y1).then_some([(x0, y0), (x1, y1)])
        };
        let grey = RGBColor(170, 170, 170).stroke_width(1);
        chart.draw_series(
            map.grown_obstacles()
                .iter()
                .filter_map(inside)
                .map(|r| Rectangle::new(r, grey)),
        )?;
        chart.draw_series(
            map.obstacles()
                .iter()
                .filter_map(inside)
                .map(|r| Rectangle::new(r, BLACK.filled())),
        )?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, 0.0), (w, h)],
            BLACK.stroke_width(1),
        )))?;
        let (start, goal, tol) = (ep.start, ep.goal, map.goal_tolerance());
        chart.draw_series(std::iter::once(PathElement::new(
            (0..=64)
                .map(|i| {
                    let t = f64::from(i) / 64.0 * std::f64::consts::TAU;
                    (goal.x + tol * t.cos(), goal.y + tol * t.sin())
                })
                .collect::<Vec<_>>(),
            RGBColor(220, 20, 20).stroke_width(1),
        )))?;
        let drawn = self.drawn(ex);
        for p in &drawn {
            // One element per segment (a path doubling back gets no miter spikes).
            let line = self.color_of(&p.method).stroke_width(2);
            chart.draw_series(
                p.waypoints
                    .windows(2)
                    .filter(|s| s[0] != s[1])
                    .map(|s| PathElement::new(vec![(s[0].x, s[0].y), (s[1].x, s[1].y)], line)),
            )?;
        }
        if ex.exact.len() >= 2 {
            chart.draw_series(DashedLineSeries::new(
                ex.exact.iter().map(|p| (p.x, p.y)),
                8,
                5,
                EXACT_COLOR.stroke_width(2),
            ))?;
        }
        chart.draw_series([
            Circle::new((start.x, start.y), 6, RGBColor(255, 215, 0).filled()),
            Circle::new((start.x, start.y), 6, BLACK.stroke_width(2)),
            Circle::new((goal.x, goal.y), 6, RGBColor(220, 20, 20).filled()),
        ])?;
        for p in drawn.iter().filter(|p| !p.success) {
            if let Some(end) = p.waypoints.last() {
                let c = self.color_of(&p.method);
                chart.draw_series([
                    Cross::new((end.x, end.y), 7, WHITE.stroke_width(5)),
                    Cross::new((end.x, end.y), 7, c.stroke_width(3)),
                ])?;
            }
        }
        Ok(())
    }
}
