//! The look of map figures: sizes in pixels (the largest and least image, the title, the
//! label areas, markers and lines), font sizes and colours.

use plotters::style::RGBColor;

/// The largest image; a map figure's is cut to its world's shape ([`super::layout::Layout`]).
pub(crate) const IMAGE_SIZE: (u32, u32) = (800, 800);
/// The least image, room enough for the title and a legend.
pub(crate) const MIN_IMAGE_SIZE: (u32, u32) = (480, 320);
pub(crate) const TITLE_HEIGHT: u32 = 46;
pub(crate) const TITLE_FONT: f64 = 26.0;
pub(crate) const AXIS_DESC_FONT: f64 = 22.0;
pub(crate) const TICK_FONT: f64 = 17.0;
pub(crate) const LEGEND_FONT: f64 = 17.0;
/// Room left of the plot for the y tick labels and the "y".
pub(crate) const Y_LABEL_AREA: u32 = 62;
/// Room below the plot for the x tick labels and the "x".
pub(crate) const X_LABEL_AREA: u32 = 58;
pub(crate) const MAX_TICKS: usize = 11;
pub(crate) const START_RADIUS: i32 = 8;
pub(crate) const GOAL_RADIUS: i32 = 8;
pub(crate) const MARKER_RADIUS: i32 = 3;
/// Paths with more points than this are drawn without a marker at each (a greedy
/// episode has at most 101 points at the default 100 steps).
pub(crate) const MAX_MARKERS: usize = 150;
pub(crate) const PATH_WIDTH: u32 = 2;
pub(crate) const DASH: u32 = 10;
pub(crate) const DASH_GAP: u32 = 6;
pub(crate) const LEGEND_MARGIN: u32 = 8;
/// Length of the line sample in a legend entry, and the room reserved for it.
pub(crate) const LEGEND_SAMPLE: u32 = 36;
pub(crate) const LEGEND_SAMPLE_AREA: u32 = LEGEND_SAMPLE + 10;
/// plotters puts the legend this far inside the plot's edge.
pub(crate) const LEGEND_INSET: f64 = 5.0;

pub(crate) const START_COLOR: RGBColor = RGBColor(255, 215, 0);
pub(crate) const GOAL_COLOR: RGBColor = RGBColor(220, 20, 20);
pub(crate) const CLEARANCE_COLOR: RGBColor = RGBColor(150, 150, 150);
pub(crate) const GRID_COLOR: RGBColor = RGBColor(228, 228, 228);
/// Opacity of a [`super::map::Shading`]'s fill.
pub(crate) const SHADING_ALPHA: f64 = 0.55;
/// The colour of the cells a robot's scans showed blocked.
pub const SENSED_COLOR: RGBColor = RGBColor(240, 140, 30);
