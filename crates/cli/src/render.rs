//! Map figures in the style of the paper's Figures 3 and 4: the world on a square-pixel
//! grid, obstacles in black, their clearance outlines in grey, the start as a yellow disc,
//! the goal as a red disc inside its tolerance circle, and any number of paths on top.
//!
//! [`render_map`] picks PNG or SVG by the output's extension, draws into memory, and
//! writes the file atomically (a temporary file in the same directory, then a rename), so
//! a failed or interrupted render never leaves a half-written figure behind.

use plotters::coord::Shift;
use plotters::element::{Circle, DashedPathElement, EmptyElement, PathElement, Rectangle};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DrawingArea, DrawingAreaErrorKind, DrawingBackend,
    IntoDrawingArea, SVGBackend, SeriesLabelPosition,
};
use plotters::series::DashedLineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle, TextStyle, BLACK, WHITE};
use rlpath_map::{polyline_length, segment_hits_open_rect, Map, Point, Rect};
use std::{io, path::Path, path::PathBuf};

use crate::fonts::{register_fonts, FontError, TextBackend, FONT_FAMILY};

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

/// The file extensions [`render_map`] accepts, matched case-insensitively.
pub const ALLOWED_EXTENSIONS: [&str; 2] = ["png", "svg"];

/// Why a figure could not be rendered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The output's extension names no supported format.
    #[error(
        "cannot render to {}: unsupported file extension (expected .png or .svg)",
        path.display()
    )]
    UnsupportedExtension { path: PathBuf },
    /// An overlay point is not finite or lies outside the world.
    #[error(
        "overlay `{label}`: point {index} ({x}, {y}) is not a finite point inside the world \
         [0, {width}] x [0, {height}]"
    )]
    InvalidPoint {
        label: String,
        index: usize,
        x: f64,
        y: f64,
        width: f64,
        height: f64,
    },
    /// Creating, writing or renaming the output (or its temporary file) failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// plotters failed while drawing.
    #[error("cannot draw the figure for {}: {message}", path.display())]
    Draw { path: PathBuf, message: String },
    /// The PNG encoder failed.
    #[error("cannot encode {} as PNG: {source}", path.display())]
    Encode {
        path: PathBuf,
        #[source]
        source: png::EncodingError,
    },
    #[error(transparent)]
    Font(#[from] FontError),
}

/// Renders `map` with `overlays` on top to `out`: PNG (800 x 800 px) or SVG, chosen by
/// the extension of `out` (case-insensitive). The file appears atomically or not at all;
/// an existing file at `out` is replaced.
pub fn render_map(map: &Map, overlays: &[PathOverlay], out: &Path) -> Result<(), RenderError> {
    Format::of(out)?;
    check_overlays(map, overlays)?;
    render_figure(&Figure::new(map, overlays), IMAGE_SIZE, out)
}

/// A figure that can draw itself on any plotters backend.
pub trait Drawable {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

impl Drawable for Figure<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        self.draw(root).map_err(|e| e.to_string())
    }
}

/// Renders `figure` at `size` pixels to `out` (.png with the bundled font, or .svg), in
/// memory first and then written atomically.
pub fn render_figure(
    figure: &impl Drawable,
    size: (u32, u32),
    out: &Path,
) -> Result<(), RenderError> {
    let format = Format::of(out)?;
    register_fonts()?;
    let draw_err = |message: String| RenderError::Draw {
        path: out.to_path_buf(),
        message,
    };
    let (w, h) = size;
    let bytes = match format {
        Format::Png => {
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let backend = TextBackend::new(BitMapBackend::with_buffer(&mut rgb, size))?;
                let root = backend.into_drawing_area();
                figure.draw_on(&root).map_err(draw_err)?;
                root.present().map_err(|e| draw_err(e.to_string()))?;
            }
            encode_png(&rgb, size).map_err(|source| RenderError::Encode {
                path: out.to_path_buf(),
                source,
            })?
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                figure.draw_on(&root).map_err(draw_err)?;
                root.present().map_err(|e| draw_err(e.to_string()))?;
            }
            svg.into_bytes()
        }
    };
    write_atomically(out, &bytes)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

impl Format {
    fn of(path: &Path) -> Result<Self, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(RenderError::UnsupportedExtension {
                path: path.to_path_buf(),
            }),
        }
    }
}

fn check_overlays(map: &Map, overlays: &[PathOverlay]) -> Result<(), RenderError> {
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

// ---------------------------------------------------------------------------------------
// Layout: every size in pixels, fixed so that one world unit is the same number of pixels
// in x and in y.

const IMAGE_SIZE: (u32, u32) = (800, 800);
const TITLE_HEIGHT: u32 = 46;
const TITLE_FONT: f64 = 26.0;
const AXIS_DESC_FONT: f64 = 22.0;
const TICK_FONT: f64 = 17.0;
const LEGEND_FONT: f64 = 17.0;
/// Room left of the plot for the y tick labels and the "y".
const Y_LABEL_AREA: u32 = 62;
/// Room below the plot for the x tick labels and the "x".
const X_LABEL_AREA: u32 = 58;
/// Smallest margins around the plot + label areas (the top and right tick labels stick out
/// half their size past the plot).
const MIN_MARGIN: Margins = Margins {
    left: 8,
    right: 24,
    top: 12,
    bottom: 8,
};
const MAX_TICKS: usize = 11;
const START_RADIUS: i32 = 8;
const GOAL_RADIUS: i32 = 8;
const MARKER_RADIUS: i32 = 3;
/// Paths with more points than this are drawn without a marker at each (a greedy
/// episode has at most 101 points at the default 100 steps).
const MAX_MARKERS: usize = 150;
const PATH_WIDTH: u32 = 2;
const DASH: u32 = 10;
const DASH_GAP: u32 = 6;
const LEGEND_MARGIN: u32 = 8;
/// Length of the line sample in a legend entry, and the room reserved for it.
const LEGEND_SAMPLE: u32 = 36;
const LEGEND_SAMPLE_AREA: u32 = LEGEND_SAMPLE + 10;
/// plotters puts the legend this far inside the plot's edge.
const LEGEND_INSET: f64 = 5.0;

const START_COLOR: RGBColor = RGBColor(255, 215, 0);
const GOAL_COLOR: RGBColor = RGBColor(220, 20, 20);
const CLEARANCE_COLOR: RGBColor = RGBColor(150, 150, 150);
const GRID_COLOR: RGBColor = RGBColor(228, 228, 228);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Margins {
    left: u32,
    right: u32,
    top: u32,
    bottom: u32,
}

/// Where the plot sits in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    /// Margins of the chart inside the area below the title.
    margins: Margins,
    /// Size of the plotting area in pixels.
    plot: (u32, u32),
    /// Pixels per world unit, in x and in y alike.
    scale: f64,
    world: (f64, f64),
}

impl Layout {
    fn new(width: f64, height: f64) -> Self {
        let m = MIN_MARGIN;
        let avail_w = IMAGE_SIZE.0 - Y_LABEL_AREA - m.left - m.right;
        let avail_h = IMAGE_SIZE.1 - TITLE_HEIGHT - X_LABEL_AREA - m.top - m.bottom;
        let scale = (f64::from(avail_w) / width).min(f64::from(avail_h) / height);
        // At least one pixel, at most what is available (guards rounding and odd sizes).
        let px = |len: f64, avail: u32| ((len * scale).round() as u32).clamp(1, avail);
        let plot = (px(width, avail_w), px(height, avail_h));
        let (slack_w, slack_h) = (avail_w - plot.0, avail_h - plot.1);
        Self {
            margins: Margins {
                left: m.left + slack_w / 2,
                right: m.right + slack_w - slack_w / 2,
                top: m.top + slack_h / 2,
                bottom: m.bottom + slack_h - slack_h / 2,
            },
            plot,
            scale,
            world: (width, height),
        }
    }

    /// Top-left pixel of the plotting area in the image.
    #[cfg(test)]
    fn plot_origin(&self) -> (i32, i32) {
        (
            (self.margins.left + Y_LABEL_AREA) as i32,
            (TITLE_HEIGHT + self.margins.top) as i32,
        )
    }

    /// The image pixel showing world point `p` (to within a pixel of plotters' rounding).
    #[cfg(test)]
    fn pixel_of(&self, p: Point) -> (i32, i32) {
        let (x0, y0) = self.plot_origin();
        let sx = f64::from(self.plot.0) / self.world.0;
        let sy = f64::from(self.plot.1) / self.world.1;
        (
            x0 + (p.x * sx).floor() as i32,
            y0 + ((self.world.1 - p.y) * sy).floor() as i32,
        )
    }

    /// A rectangle of `size` pixels placed in the plot as plotters places a legend at
    /// `pos`, in world coordinates.
    fn legend_rect(&self, pos: &SeriesLabelPosition, size: (f64, f64)) -> Rect {
        use SeriesLabelPosition::*;
        let (pw, ph) = (f64::from(self.plot.0), f64::from(self.plot.1));
        let left = match pos {
            UpperLeft | MiddleLeft | LowerLeft => LEGEND_INSET,
            UpperMiddle | MiddleMiddle | LowerMiddle => (pw - size.0) / 2.0,
            _ => pw - size.0 - LEGEND_INSET,
        };
        let top = match pos {
            UpperLeft | UpperMiddle | UpperRight => LEGEND_INSET,
            MiddleLeft | MiddleMiddle | MiddleRight => (ph - size.1) / 2.0,
            _ => ph - size.1 - LEGEND_INSET,
        };
        let (w, h) = (self.world.0, self.world.1);
        let sx = w / pw;
        let sy = h / ph;
        Rect::new(
            left * sx,
            h - (top + size.1) * sy,
            (left + size.0) * sx,
            h - top * sy,
        )
    }
}

/// Tick label: integers as integers, anything else with up to two decimals.
fn tick_label(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round())
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn clip(r: &Rect, w: f64, h: f64) -> Option<Rect> {
    let c = Rect::new(
        r.min.x.max(0.0),
        r.min.y.max(0.0),
        r.max.x.min(w),
        r.max.y.min(h),
    );
    (c.min.x < c.max.x && c.min.y < c.max.y).then_some(c)
}

fn overlap_area(a: &Rect, b: &Rect) -> f64 {
    let dx = a.max.x.min(b.max.x) - a.min.x.max(b.min.x);
    let dy = a.max.y.min(b.max.y) - a.min.y.max(b.min.y);
    dx.max(0.0) * dy.max(0.0)
}

// ---------------------------------------------------------------------------------------
// Drawing.

/// Everything one figure needs, computed before any backend exists.
struct Figure<'a> {
    map: &'a Map,
    overlays: &'a [PathOverlay],
    /// Legend text of each overlay.
    labels: Vec<String>,
    layout: Layout,
    legend: SeriesLabelPosition,
}

impl<'a> Figure<'a> {
    fn new(map: &'a Map, overlays: &'a [PathOverlay]) -> Self {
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
        let legend = choose_legend_position(map, overlays, &labels, &layout);
        Self {
            map,
            overlays,
            labels,
            layout,
            legend,
        }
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
            ((IMAGE_SIZE.0 / 2) as i32, (TITLE_HEIGHT / 2) as i32),
        )?;

        let mut chart = ChartBuilder::on(&body)
            .margin_left(lay.margins.left)
            .margin_right(lay.margins.right)
            .margin_top(lay.margins.top)
            .margin_bottom(lay.margins.bottom)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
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

        for (o, label) in self.overlays.iter().zip(&self.labels) {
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
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + DashedPathElement::new(vec![(0, 0), (sample, 0)], 7, 4, line)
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

        if self.overlays.iter().any(|o| !o.points.is_empty()) {
            chart
                .configure_series_labels()
                .position(self.legend.clone())
                .label_font((FONT_FAMILY, LEGEND_FONT))
                .legend_area_size(LEGEND_SAMPLE_AREA)
                .margin(LEGEND_MARGIN)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .draw()?;
        }
        Ok(())
    }
}

/// The legend position, among the four corners and four edge middles, that covers the
/// fewest path segments, then start/goal, then obstacle area (ties: the first listed).
fn choose_legend_position(
    map: &Map,
    overlays: &[PathOverlay],
    labels: &[String],
    layout: &Layout,
) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let font = (FONT_FAMILY, LEGEND_FONT).into_font();
    let mut text_w = 0.0f64;
    let mut line_h = LEGEND_FONT;
    for (o, label) in overlays.iter().zip(labels) {
        if o.points.is_empty() {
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
    let lines = overlays.iter().filter(|o| !o.points.is_empty()).count() as f64;
    let size = (
        text_w + f64::from(LEGEND_SAMPLE_AREA + 2 * LEGEND_MARGIN) + 4.0,
        lines * line_h * 1.3 + f64::from(2 * LEGEND_MARGIN) + 4.0,
    );
    // Markers reach this far (in world units) past their centre.
    let marker = f64::from(START_RADIUS.max(GOAL_RADIUS)) / layout.scale;
    let covers = |r: &Rect, p: Point| r.grown(marker).contains_closed(p);
    let score = |r: &Rect| -> f64 {
        let mut s = 0.0;
        for o in overlays {
            s += 1000.0 * o.points.iter().filter(|&&p| covers(r, p)).count() as f64;
            s += 1000.0
                * o.points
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

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(bytes)
}

fn write_atomically(out: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    rlpath_map::write_atomic(out, bytes).map_err(|source| RenderError::Io {
        path: out.to_path_buf(),
        source,
    })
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
    fn the_layout_matches_the_plotting_area_plotters_builds() {
        for (w, h) in [(20.0, 20.0), (30.0, 10.0), (5.0, 17.0)] {
            let lay = Layout::new(w, h);
            let mut rgb = vec![0u8; (IMAGE_SIZE.0 * IMAGE_SIZE.1 * 3) as usize];
            let root = BitMapBackend::with_buffer(&mut rgb, IMAGE_SIZE).into_drawing_area();
            let (_, body) = root.split_vertically(TITLE_HEIGHT);
            let chart = ChartBuilder::on(&body)
                .margin_left(lay.margins.left)
                .margin_right(lay.margins.right)
                .margin_top(lay.margins.top)
                .margin_bottom(lay.margins.bottom)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(0.0..w, 0.0..h)
                .unwrap();
            let area = chart.plotting_area();
            assert_eq!(area.dim_in_pixel(), lay.plot, "{w} x {h}");
            let (xr, yr) = area.get_pixel_range();
            assert_eq!((xr.start, yr.start), lay.plot_origin());
            // Equal aspect: one world unit is the same number of pixels both ways.
            let sx = f64::from(lay.plot.0) / w;
            let sy = f64::from(lay.plot.1) / h;
            assert!((sx - sy).abs() < 0.5 / w.min(h) + 0.05, "{sx} vs {sy}");
            // plotters maps the corners where pixel_of says.
            let (px, py) = chart.backend_coord(&(w * 0.25, h * 0.75));
            let (qx, qy) = lay.pixel_of(Point::new(w * 0.25, h * 0.75));
            assert!((px - qx).abs() <= 1 && (py - qy).abs() <= 1);
        }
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
        assert_eq!((img.0, img.1), IMAGE_SIZE);
        let lay = Layout::new(map.width(), map.height());
        for o in map.obstacles() {
            let c = Point::new((o.min.x + o.max.x) / 2.0, (o.min.y + o.max.y) / 2.0);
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
    fn tick_labels_are_integers_when_they_can_be() {
        assert_eq!(tick_label(&20.0), "20");
        assert_eq!(tick_label(&0.0), "0");
        assert_eq!(tick_label(&2.5), "2.5");
        assert_eq!(tick_label(&0.30000000000000004), "0.3");
    }

    #[test]
    fn the_legend_avoids_the_path() {
        let map = map1();
        let lay = Layout::new(map.width(), map.height());
        // A path hugging the top edge: the legend must go below.
        let path = PathOverlay {
            label: "along the top".into(),
            points: vec![Point::new(0.5, 19.5), Point::new(19.5, 19.5)],
            color: BLACK,
            dashed: false,
        };
        let labels = vec!["along the top, length 19.00".to_string()];
        let pos = choose_legend_position(&map, std::slice::from_ref(&path), &labels, &lay);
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

    #[test]
    fn formats_follow_the_extension_case_insensitively() {
        assert_eq!(Format::of(Path::new("a/b.PNG")).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("b.Svg")).unwrap(), Format::Svg);
        for ext in ALLOWED_EXTENSIONS {
            assert!(
                Format::of(&Path::new("f").with_extension(ext)).is_ok(),
                "{ext}"
            );
        }
        for bad in ["b.jpg", "b", "b.png.txt", "dir/"] {
            assert!(Format::of(Path::new(bad)).is_err(), "{bad}");
        }
    }
}
