//! Movers and the robot on a map figure at one instant: each mover's course as a thin
//! dashed line, its rectangle where it is at that time, and the robot as a disc of its
//! clearance radius (world units, so it is to scale).

use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::element::{PathElement, Polygon, Rectangle};
use plotters::prelude::{ChartContext, DrawingAreaErrorKind, DrawingBackend};
use plotters::series::DashedLineSeries;
use plotters::style::{Color, RGBColor, ShapeStyle, BLACK};
use rlpath_map::{Map, Point};

/// A mover's fill and its course's colour.
pub const MOVER_COLOR: RGBColor = RGBColor(235, 125, 25);
/// The robot's disc in animations.
pub const ROBOT_COLOR: RGBColor = RGBColor(31, 119, 180);

type Chart<'a, 'b, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws every mover of `map` at time `t`, over its course.
pub(crate) fn draw_movers<DB: DrawingBackend>(
    chart: &mut Chart<'_, '_, DB>,
    map: &Map,
    t: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let course = ShapeStyle::from(MOVER_COLOR.mix(0.6)).stroke_width(1);
    for m in map.movers() {
        let pts = m.course().iter().map(|p| (p.x, p.y));
        chart.draw_series(DashedLineSeries::new(pts, 6, 4, course))?;
    }
    chart.draw_series(map.movers().iter().flat_map(|m| {
        let r = m.rect_at(t, 0.0);
        let corners = [(r.min.x, r.min.y), (r.max.x, r.max.y)];
        [
            Rectangle::new(corners, MOVER_COLOR.mix(0.85).filled()),
            Rectangle::new(corners, BLACK.stroke_width(1)),
        ]
    }))?;
    Ok(())
}

/// Draws the robot at `p` as a disc of `radius` world units (at least a few pixels' worth
/// through its outline).
pub(crate) fn draw_robot<DB: DrawingBackend>(
    chart: &mut Chart<'_, '_, DB>,
    p: Point,
    radius: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let r = radius.max(0.15);
    let disc: Vec<(f64, f64)> = (0..48)
        .map(|i| {
            let a = f64::from(i) / 48.0 * std::f64::consts::TAU;
            (p.x + r * a.cos(), p.y + r * a.sin())
        })
        .collect();
    let mut outline = disc.clone();
    outline.push(disc[0]);
    chart.draw_series(std::iter::once(Polygon::new(disc, ROBOT_COLOR.filled())))?;
    chart.draw_series(std::iter::once(PathElement::new(
        outline,
        BLACK.stroke_width(1),
    )))?;
    Ok(())
}
