//! Map figures in the style of the paper's Figures 3 and 4: the world on a square-pixel
//! grid, obstacles in black, their clearance outlines in grey, the start as a yellow disc,
//! the goal as a red disc inside its tolerance circle, and any number of paths on top.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::{Circle, DashedPathElement, EmptyElement, PathElement, Rectangle};
use plotters::prelude::{DrawingArea, DrawingAreaErrorKind, DrawingBackend, SeriesLabelPosition};
use plotters::series::DashedLineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle, TextStyle, BLACK, WHITE};
use rlpath_map::{polyline_length, Map, Point, Rect};

use super::layout::{clip, tick_label, Layout};
use super::legend::{
    best_legend_position, draw_legend_below, fill_sample, rows_below, Entry, Sample, Slot,
    COVERS_SOMETHING, SAMPLE_DASH,
};
use super::movers::{draw_movers, draw_robot};
use super::pipeline::{render_figure, Drawable, Format, RenderError};
use super::style::*;
use crate::fonts::FONT_FAMILY;

/// One path drawn over the map: a polyline through `points` with a marker at each one.
#[derive(Clone, Debug, PartialEq)]
pub struct PathOverlay {
    /// The legend text (the path's length is appended to it).
    pub label: String,
    /// The waypoints, in world coordinates; each must be finite and inside the world.
    pub points: Vec<Point>,
    pub color: RGBColor,
    /// Draw the line dashed (markers stay solid).
    pub dashed: bool,
}

/// Rectangles filled in one colour under the paths, with a legend entry of their own: the
/// cells a robot's own scans showed blocked (`rlpath navigate --subgoals sensed`).
#[derive(Clone, Debug, PartialEq)]
pub struct Shading {
    pub label: String,
    /// In world coordinates; clipped to the world where they pass its border.
    pub cells: Vec<Rect>,
    pub color: RGBColor,
}

/// Renders `map` with `overlays` on top to `out`: PNG (at most 800 x 800 px, cut to the
/// world's shape) or SVG, chosen by
/// the extension of `out` (case-insensitive). The file appears atomically or not at all;
/// an existing file at `out` is replaced. Movers are drawn where they are at step 0,
/// over their courses.
pub fn render_map(map: &Map, overlays: &[PathOverlay], out: &Path) -> Result<(), RenderError> {
    render_map_shaded(map, overlays, None, out)
}

/// [`render_map`] with `shading` drawn over the free space and under the obstacles and
/// paths.
pub fn render_map_shaded(
    map: &Map,
    overlays: &[PathOverlay],
    shading: Option<&Shading>,
    out: &Path,
) -> Result<(), RenderError> {
    Format::of(out)?;
    check_overlays(map, overlays)?;
    let figure = Figure::still(map, overlays, shading);
    render_figure(&figure, figure.layout().image, out)
}

/// One instant of an episode on a map figure: the movers at `time` and the robot at
/// `robot` (a disc of the robot's clearance radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    pub time: f64,
    pub robot: Option<Point>,
}

pub(crate) fn check_overlays(map: &Map, overlays: &[PathOverlay]) -> Result<(), RenderError> {
    let (w, h) = (map.width(), map.height());
    let inside = |p: &Point| p.is_finite() && (0.0..=w).contains(&p.x) && (0.0..=h).contains(&p.y);
    for o in overlays {
        if let Some((index, p)) = o.points.iter().enumerate().find(|(_, p)| !inside(p)) {
            return Err(RenderError::InvalidPoint {
                label: o.label.clone(),
                index,
                x: p.x,
                y: p.y,
                width: w,
                height: h,
            });
        }
    }
    Ok(())
}

/// Everything one figure needs, computed before any backend exists.
pub(crate) struct Figure<'a> {
    map: &'a Map,
    overlays: &'a [PathOverlay],
    /// Drawn only when it has cells.
    shading: Option<&'a Shading>,
    instant: Instant,
    /// Draw the static map only (no overlays, movers, robot or legend): the background of
    /// an animated SVG.
    background: bool,
    /// Legend text of each overlay.
    labels: Vec<String>,
    layout: Layout,
    legend: Legend,
}

/// Where the legend is drawn.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Legend {
    /// Inside the plot, where plotters puts it.
    Inside(SeriesLabelPosition),
    /// In the strip below the plot, each entry (the shading's first, then each drawn path's)
    /// at its slot relative to the strip's top-left corner.
    Below(Vec<Slot>),
}

impl<'a> Figure<'a> {
    pub(crate) fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The figure at `instant` instead of step 0.
    pub(crate) fn at(mut self, instant: Instant) -> Self {
        self.instant = instant;
        self
    }

    /// The static map alone.
    pub(crate) fn background(mut self) -> Self {
        self.background = true;
        self
    }

    pub(crate) fn new(map: &'a Map, overlays: &'a [PathOverlay]) -> Self {
        Self::with_shading(map, overlays, None)
    }

    pub(crate) fn with_shading(
        map: &'a Map,
        overlays: &'a [PathOverlay],
        shading: Option<&'a Shading>,
    ) -> Self {
        Self::with_legend_score(map, overlays, shading).0
    }

    /// [`Figure::with_shading`], and what its legend inside the plot covers
    /// ([`COVERS_SOMETHING`] and above: a path, the start or the goal).
    fn with_legend_score(
        map: &'a Map,
        overlays: &'a [PathOverlay],
        shading: Option<&'a Shading>,
    ) -> (Self, f64) {
        let shading = shading.filter(|s| !s.cells.is_empty());
        let layout = Layout::new(map.width(), map.height());
        let labels: Vec<String> = overlays
            .iter()
            .map(|o| {
                let len = polyline_length(&o.points);
                if o.label.is_empty() {
                    format!("length {len:.2}")
                } else {
                    format!("{}, length {len:.2}", o.label)
                }
            })
            .collect();
        let mut paths: Vec<&[Point]> = overlays.iter().map(|o| o.points.as_slice()).collect();
        // The shading's legend line counts, and its cells are kept clear as the paths are.
        let centres: Vec<Point> = shading
            .map(|s| s.cells.iter().map(Rect::centre).collect())
            .unwrap_or_default();
        let mut legend_labels = labels.clone();
        if let Some(s) = shading {
            paths.push(&centres);
            legend_labels.push(s.label.clone());
        }
        let (legend, legend_score) = best_legend_position(map, &paths, &legend_labels, &layout);
        let figure = Self {
            map,
            overlays,
            shading,
            instant: Instant {
                time: 0.0,
                robot: None,
            },
            background: false,
            labels,
            layout,
            legend: Legend::Inside(legend),
        };
        (figure, legend_score)
    }

    /// The figure of a still image: [`Figure::with_shading`], with the legend moved below
    /// the plot when every place inside would cover a path, the start or the goal (a
    /// serpentine's path fills the world). Animations keep the legend inside, so that
    /// their frames share one layout.
    pub(crate) fn still(
        map: &'a Map,
        overlays: &'a [PathOverlay],
        shading: Option<&'a Shading>,
    ) -> Self {
        let (mut figure, legend_score) = Self::with_legend_score(map, overlays, shading);
        let labels: Vec<String> = figure.entries().into_iter().map(|e| e.label).collect();
        // (No entries: no legend, wherever it would have gone.)
        if legend_score >= COVERS_SOMETHING && !labels.is_empty() {
            // The rows depend on the image's width, which the strip's height can narrow
            // (a tall world's plot shrinks with it): lay out again until they agree.
            let mut image_width = IMAGE_SIZE.0;
            let mut below = rows_below(&labels, f64::from(image_width - 2 * LEGEND_MARGIN));
            for _ in 0..3 {
                let strip = below.1.ceil() as u32;
                figure.layout = Layout::with_strip(map.width(), map.height(), strip);
                if figure.layout.image.0 == image_width {
                    break;
                }
                image_width = figure.layout.image.0;
                below = rows_below(&labels, f64::from(image_width - 2 * LEGEND_MARGIN));
            }
            figure.legend = Legend::Below(below.0);
        }
        figure
    }

    /// The legend's lines in the order they are drawn below the plot: the shading's, then
    /// each drawn path's.
    fn entries(&self) -> Vec<Entry> {
        let shading = self.shading.map(|s| Entry {
            label: s.label.clone(),
            color: s.color,
            sample: Sample::Fill,
        });
        let paths = self
            .overlays
            .iter()
            .zip(&self.labels)
            .filter(|(o, _)| !o.points.is_empty())
            .map(|(o, l)| Entry {
                label: l.clone(),
                color: o.color,
                sample: Sample::Line { dashed: o.dashed },
            });
        shading.into_iter().chain(paths).collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let map = self.map;
        let (w, h) = (map.width(), map.height());
        let lay = &self.layout;
        root.fill(&WHITE)?;
        let (title_area, body) = root.split_vertically(TITLE_HEIGHT);
        let title_style = TextStyle::from((FONT_FAMILY, TITLE_FONT).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        title_area.draw_text(
            map.name(),
            &title_style,
            ((lay.image.0 / 2) as i32, (TITLE_HEIGHT / 2) as i32),
        )?;

        let mut chart = lay
            .chart_builder(&body)
            .build_cartesian_2d(0.0..w, 0.0..h)?;
        chart
            .configure_mesh()
            .x_labels(MAX_TICKS)
            .y_labels(MAX_TICKS)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style((FONT_FAMILY, TICK_FONT))
            .x_desc("x")
            .y_desc("y")
            .axis_desc_style((FONT_FAMILY, AXIS_DESC_FONT))
            .bold_line_style(GRID_COLOR)
            .light_line_style(WHITE.mix(0.0))
            .draw()?;

        // Clearance: the grown obstacles and the shrunk world, thin grey outlines.
        let thin_grey = ShapeStyle::from(CLEARANCE_COLOR).stroke_width(1);
        let bounds = map.bounds();
        chart.draw_series(
            map.grown_obstacles()
                .iter()
                .filter_map(|g| clip(g, w, h))
                .chain(
                    (bounds.min.x < bounds.max.x && bounds.min.y < bounds.max.y).then_some(bounds),
                )
                .map(|g| Rectangle::new([(g.min.x, g.min.y), (g.max.x, g.max.y)], thin_grey)),
        )?;
        if let (Some(s), false) = (self.shading, self.background) {
            let fill = s.color.mix(SHADING_ALPHA).filled();
            let anno = chart.draw_series(
                s.cells
                    .iter()
                    .filter_map(|r| clip(r, w, h))
                    .map(|r| Rectangle::new([(r.min.x, r.min.y), (r.max.x, r.max.y)], fill)),
            )?;
            anno.label(s.label.as_str())
                .legend(move |(x, y)| Rectangle::new(fill_sample(x, y), fill));
        }
        chart.draw_series(
            map.obstacles()
                .iter()
                .filter_map(|o| clip(o, w, h))
                .map(|o| Rectangle::new([(o.min.x, o.min.y), (o.max.x, o.max.y)], BLACK.filled())),
        )?;
        // The frame around the world.
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, 0.0), (w, h)],
            BLACK.stroke_width(1),
        )))?;

        // Goal tolerance: a circle in world units (exact, the axes have equal scale).
        let goal = map.goal();
        let tol = map.goal_tolerance();
        chart.draw_series(std::iter::once(PathElement::new(
            (0..=96)
                .map(|i| {
                    let t = f64::from(i) / 96.0 * std::f64::consts::TAU;
                    (goal.x + tol * t.cos(), goal.y + tol * t.sin())
                })
                .collect::<Vec<_>>(),
            GOAL_COLOR.stroke_width(1),
        )))?;

        if !self.background {
            draw_movers(&mut chart, map, self.instant.time)?;
        }
        let overlays = if self.background {
            &[][..]
        } else {
            self.overlays
        };
        for (o, label) in overlays.iter().zip(&self.labels) {
            if o.points.is_empty() {
                continue;
            }
            let color = o.color;
            let line = color.stroke_width(PATH_WIDTH);
            let pts = o.points.iter().map(|p| (p.x, p.y));
            let anno =
                if o.dashed {
                    chart.draw_series(DashedLineSeries::new(pts, DASH, DASH_GAP, line))?
                } else {
                    // One element per segment: a thick polyline that doubles back on itself (a
                    // policy dithering in place) gets miter joins that spike off the map.
                    chart.draw_series(o.points.windows(2).filter(|w| w[0] != w[1]).map(|w| {
                        PathElement::new(vec![(w[0].x, w[0].y), (w[1].x, w[1].y)], line)
                    }))?
                };
            let sample = LEGEND_SAMPLE as i32;
            anno.label(label.as_str());
            if o.dashed {
                let (dash, gap) = SAMPLE_DASH;
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + DashedPathElement::new(vec![(0, 0), (sample, 0)], dash, gap, line)
                        + Circle::new((sample / 2, 0), MARKER_RADIUS, color.filled())
                });
            } else {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (sample, 0)], line)
                        + Circle::new((sample / 2, 0), MARKER_RADIUS, color.filled())
                });
            }
            // A marker at every point, unless they would merge into a thick line (the
            // potential-field planner's hundreds of short steps).
            if o.points.len() <= MAX_MARKERS {
                chart.draw_series(
                    o.points
                        .iter()
                        .map(|p| Circle::new((p.x, p.y), MARKER_RADIUS, color.filled())),
                )?;
            }
        }

        // Start and goal on top of the paths that begin and end there.
        let start = map.start();
        chart.draw_series([
            Circle::new((start.x, start.y), START_RADIUS, START_COLOR.filled()),
            Circle::new((start.x, start.y), START_RADIUS, BLACK.stroke_width(2)),
            Circle::new((goal.x, goal.y), GOAL_RADIUS, GOAL_COLOR.filled()),
        ])?;
        if let (Some(p), false) = (self.instant.robot, self.background) {
            draw_robot(&mut chart, p, map.robot_radius())?;
        }

        let shaded = self.shading.is_some() && !self.background;
        if !shaded && overlays.iter().all(|o| o.points.is_empty()) {
            return Ok(());
        }
        match &self.legend {
            Legend::Below(slots) => draw_legend_below(root, &self.layout, &self.entries(), slots)?,
            Legend::Inside(position) => chart
                .configure_series_labels()
                .position(position.clone())
                .label_font((FONT_FAMILY, LEGEND_FONT))
                .legend_area_size(LEGEND_SAMPLE_AREA)
                .margin(LEGEND_MARGIN)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .draw()?,
        }
        Ok(())
    }
}

impl Drawable for Figure<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        self.draw(root).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::load_map;

    fn map1() -> Map {
        load_map(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml")).unwrap()
    }

    fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    fn pixel(img: &(u32, u32, Vec<u8>), (x, y): (i32, i32)) -> [u8; 3] {
        let i = (y as usize * img.0 as usize + x as usize) * 3;
        [img.2[i], img.2[i + 1], img.2[i + 2]]
    }

    #[test]
    fn obstacles_are_black_the_goal_red_the_start_yellow_and_free_space_white() {
        let map = map1();
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("map1.png");
        let path = PathOverlay {
            label: "test".into(),
            points: vec![map.start(), Point::new(19.0, 1.0), map.goal()],
            color: RGBColor(0, 90, 200),
            dashed: false,
        };
        render_map(&map, &[path], &out).unwrap();
        let img = decode(&out);
        let lay = Layout::new(map.width(), map.height());
        assert_eq!((img.0, img.1), lay.image);
        // A square world: the image's full height, and no wider than the plot needs.
        assert_eq!(lay.image.1, IMAGE_SIZE.1);
        assert!(lay.image.0 < IMAGE_SIZE.0 && lay.image.0 > IMAGE_SIZE.0 * 9 / 10);
        for o in map.obstacles() {
            let c = o.centre();
            assert_eq!(pixel(&img, lay.pixel_of(c)), [0, 0, 0], "obstacle at {c:?}");
        }
        let [r, g, b] = pixel(&img, lay.pixel_of(map.goal()));
        assert!(r > 180 && g < 80 && b < 80, "goal pixel {:?}", [r, g, b]);
        let [r, g, b] = pixel(&img, lay.pixel_of(map.start()));
        assert!(r > 200 && g > 180 && b < 80, "start pixel {:?}", [r, g, b]);
        // A point on the path, away from any waypoint: the overlay's colour.
        let [r, g, b] = pixel(&img, lay.pixel_of(Point::new(10.0, 1.0)));
        assert!(b > 150 && r < 60, "path pixel {:?}", [r, g, b]);
        // Free space off the grid lines.
        assert_eq!(
            pixel(&img, lay.pixel_of(Point::new(10.5, 5.5))),
            [255, 255, 255]
        );
    }

    #[test]
    fn a_path_that_fills_the_world_puts_the_legend_below_the_plot() {
        let map = map1();
        let dir = tempfile::tempdir().unwrap();
        // A serpentine through every row of the world: each place inside covers some of it.
        let mut points = Vec::new();
        for k in 0..20 {
            let y = 0.5 + f64::from(k);
            let (a, b) = if k % 2 == 0 { (0.5, 19.5) } else { (19.5, 0.5) };
            points.push(Point::new(a, y));
            points.push(Point::new(b, y));
        }
        let overlays = [
            PathOverlay {
                label: "serpentine".into(),
                points,
                color: RGBColor(0, 90, 200),
                dashed: false,
            },
            PathOverlay {
                label: "straight".into(),
                points: vec![map.start(), map.goal()],
                color: RGBColor(90, 90, 90),
                dashed: true,
            },
        ];
        let still = Figure::still(&map, &overlays, None);
        let Legend::Below(slots) = &still.legend else {
            panic!("legend inside: {:?}", still.legend);
        };
        assert_eq!(slots.len(), 2);
        let lay = *still.layout();
        assert!(lay.strip > 0 && lay.plot.1 < Layout::new(20.0, 20.0).plot.1);
        // A short path leaves a corner free: the legend stays inside, the layout as before.
        let short = [PathOverlay {
            points: vec![map.start(), map.goal()],
            ..overlays[1].clone()
        }];
        let inside = Figure::still(&map, &short, None);
        assert!(matches!(inside.legend, Legend::Inside(_)));
        assert_eq!(*inside.layout(), Layout::new(20.0, 20.0));
        // No paths, no legend: the plain layout too.
        assert_eq!(
            *Figure::still(&map, &[], None).layout(),
            Layout::new(20.0, 20.0)
        );

        let out = dir.path().join("below.png");
        render_map(&map, &overlays, &out).unwrap();
        let img = decode(&out);
        assert_eq!((img.0, img.1), lay.image);
        // The first entry's line sample is drawn in its colour in the strip.
        let top = lay.strip_top();
        let sample = |i: usize| {
            let s = slots[i];
            let x = (f64::from(LEGEND_MARGIN) + s.x) as i32 + LEGEND_SAMPLE as i32 / 4;
            let y = (top + s.y + LEGEND_FONT * 0.65).round() as i32;
            pixel(&img, (x, y))
        };
        let [r, g, b] = sample(0);
        assert!(
            b > 150 && r < 60 && g < 140,
            "legend sample {:?}",
            [r, g, b]
        );
        // The plot's paths stay where the layout puts them.
        let [r, g, b] = pixel(&img, lay.pixel_of(Point::new(10.0, 0.5)));
        assert!(b > 150 && r < 60, "path pixel {:?}", [r, g, b]);
        let svg = dir.path().join("below.svg");
        render_map(&map, &overlays, &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("serpentine, length") && text.contains("straight, length"));
    }

    #[test]
    fn a_shading_fills_its_cells_under_the_obstacles_and_has_a_legend_line() {
        let map = map1();
        let dir = tempfile::tempdir().unwrap();
        // One cell in free space, one over an obstacle (drawn over: stays black).
        let o = map.obstacles()[0];
        let shading = Shading {
            label: "seen by the scans".into(),
            cells: vec![Rect::new(10.2, 5.2, 10.8, 5.8), o],
            color: RGBColor(240, 140, 30),
        };
        let out = dir.path().join("shaded.png");
        render_map_shaded(&map, &[], Some(&shading), &out).unwrap();
        let img = decode(&out);
        let lay = Layout::new(map.width(), map.height());
        let [r, g, b] = pixel(&img, lay.pixel_of(Point::new(10.5, 5.5)));
        assert!(
            r > 230 && (150..230).contains(&g) && b < 170,
            "shaded {:?}",
            [r, g, b]
        );
        let c = o.centre();
        assert_eq!(pixel(&img, lay.pixel_of(c)), [0, 0, 0]);
        let svg = dir.path().join("shaded.svg");
        render_map_shaded(&map, &[], Some(&shading), &svg).unwrap();
        assert!(std::fs::read_to_string(&svg)
            .unwrap()
            .contains("seen by the scans"));
        // No cells: the plain figure, byte for byte.
        let (a, b) = (dir.path().join("a.svg"), dir.path().join("b.svg"));
        let empty = Shading {
            cells: Vec::new(),
            ..shading
        };
        render_map_shaded(&map, &[], Some(&empty), &a).unwrap();
        render_map(&map, &[], &b).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    }
}
