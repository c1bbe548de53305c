//! Where a map figure's plot sits in its image, with one world unit the same number of
//! pixels in x and in y, and the small geometry the drawing needs.

use plotters::coord::Shift;
use plotters::prelude::{ChartBuilder, DrawingArea, DrawingBackend, SeriesLabelPosition};
use rlpath_map::{Point, Rect};

use super::style::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Margins {
    pub left: u32,
    pub right: u32,
    pub top: u32,
    pub bottom: u32,
}

/// Smallest margins around the plot + label areas (the top and right tick labels stick out
/// half their size past the plot).
pub(crate) const MIN_MARGIN: Margins = Margins {
    left: 8,
    right: 24,
    top: 12,
    bottom: 8,
};

/// Where the plot sits in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Layout {
    /// Margins of the chart inside the area below the title.
    pub margins: Margins,
    /// Size of the plotting area in pixels.
    pub plot: (u32, u32),
    /// Pixels per world unit, in x and in y alike.
    pub scale: f64,
    pub world: (f64, f64),
    /// Pixels kept free under the x axis's labels, for a legend below the plot.
    pub strip: u32,
    /// The image's size in pixels: at most [`IMAGE_SIZE`], cut to the plot's shape (a
    /// world twice as wide as high gets an image about half as high), but never below
    /// [`MIN_IMAGE_SIZE`].
    pub image: (u32, u32),
}

impl Layout {
    /// A chart on `body` (the image below the title) with this layout's margins and label
    /// areas: its plotting area is exactly [`Layout::plot`] pixels.
    pub fn chart_builder<'a, 'b, DB: DrawingBackend>(
        &self,
        body: &'a DrawingArea<DB, Shift>,
    ) -> ChartBuilder<'a, 'b, DB> {
        let mut b = ChartBuilder::on(body);
        b.margin_left(self.margins.left)
            .margin_right(self.margins.right)
            .margin_top(self.margins.top)
            .margin_bottom(self.margins.bottom)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA);
        b
    }

    pub fn new(width: f64, height: f64) -> Self {
        Self::with_strip(width, height, 0)
    }

    /// [`Layout::new`] with `strip` pixels kept free below the x axis's labels (the plot
    /// shrinks only as far as the image's free margin does not already give them).
    pub fn with_strip(width: f64, height: f64, strip: u32) -> Self {
        let m = MIN_MARGIN;
        let avail_w = IMAGE_SIZE.0 - Y_LABEL_AREA - m.left - m.right;
        let full_h = IMAGE_SIZE.1 - TITLE_HEIGHT - X_LABEL_AREA - m.top - m.bottom;
        // Keep at least half the height for the plot, however long the legend.
        let strip = strip.min(full_h / 2);
        let avail_h = full_h - strip;
        let scale = (f64::from(avail_w) / width).min(f64::from(avail_h) / height);
        // At least one pixel, at most what is available (guards rounding and odd sizes).
        let px = |len: f64, avail: u32| ((len * scale).round() as u32).clamp(1, avail);
        let plot = (px(width, avail_w), px(height, avail_h));
        let (slack_w, slack_h) = (avail_w - plot.0, avail_h - plot.1);
        // The image loses the slack it does not need to stay at its least size.
        let image = (
            (IMAGE_SIZE.0 - slack_w).max(MIN_IMAGE_SIZE.0),
            (IMAGE_SIZE.1 - slack_h).max(MIN_IMAGE_SIZE.1),
        );
        let slack_w = image.0 - (IMAGE_SIZE.0 - slack_w);
        let slack_h = image.1 - (IMAGE_SIZE.1 - slack_h);
        Self {
            margins: Margins {
                left: m.left + slack_w / 2,
                right: m.right + slack_w - slack_w / 2,
                top: m.top + slack_h / 2,
                bottom: m.bottom + strip + slack_h - slack_h / 2,
            },
            plot,
            scale,
            world: (width, height),
            strip,
            image,
        }
    }

    /// The image row where the strip below the x axis's labels begins.
    pub fn strip_top(&self) -> f64 {
        let (_, y0) = self.plot_origin();
        f64::from(y0) + f64::from(self.plot.1) + f64::from(X_LABEL_AREA)
    }

    /// Top-left pixel of the plotting area in the image.
    pub fn plot_origin(&self) -> (i32, i32) {
        (
            (self.margins.left + Y_LABEL_AREA) as i32,
            (TITLE_HEIGHT + self.margins.top) as i32,
        )
    }

    /// The image position of world point `p`, in fractional pixels.
    pub fn position_of(&self, p: Point) -> (f64, f64) {
        let (x0, y0) = self.plot_origin();
        let sx = f64::from(self.plot.0) / self.world.0;
        let sy = f64::from(self.plot.1) / self.world.1;
        (
            f64::from(x0) + p.x * sx,
            f64::from(y0) + (self.world.1 - p.y) * sy,
        )
    }

    /// The image pixel showing world point `p` (to within a pixel of plotters' rounding).
    #[cfg(test)]
    pub fn pixel_of(&self, p: Point) -> (i32, i32) {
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
    pub fn legend_rect(&self, pos: &SeriesLabelPosition, size: (f64, f64)) -> Rect {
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
pub(crate) fn tick_label(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round())
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

pub(crate) fn clip(r: &Rect, w: f64, h: f64) -> Option<Rect> {
    let c = Rect::new(
        r.min.x.max(0.0),
        r.min.y.max(0.0),
        r.max.x.min(w),
        r.max.y.min(h),
    );
    (c.min.x < c.max.x && c.min.y < c.max.y).then_some(c)
}

pub(crate) fn overlap_area(a: &Rect, b: &Rect) -> f64 {
    let dx = a.max.x.min(b.max.x) - a.min.x.max(b.min.x);
    let dy = a.max.y.min(b.max.y) - a.min.y.max(b.min.y);
    dx.max(0.0) * dy.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::{BitMapBackend, IntoDrawingArea};

    #[test]
    fn the_layout_matches_the_plotting_area_plotters_builds() {
        for (w, h, strip) in [
            (20.0, 20.0, 0),
            (30.0, 10.0, 0),
            (5.0, 17.0, 0),
            (20.0, 20.0, 90),
            (30.0, 10.0, 90),
            (5.0, 17.0, 2000),
        ] {
            let lay = Layout::with_strip(w, h, strip);
            let (iw, ih) = lay.image;
            assert!(
                iw <= IMAGE_SIZE.0 && ih <= IMAGE_SIZE.1,
                "{w} x {h}: {:?}",
                lay.image
            );
            assert!(iw >= MIN_IMAGE_SIZE.0 && ih >= MIN_IMAGE_SIZE.1);
            let mut rgb = vec![0u8; (iw * ih * 3) as usize];
            let root = BitMapBackend::with_buffer(&mut rgb, lay.image).into_drawing_area();
            let (_, body) = root.split_vertically(TITLE_HEIGHT);
            let chart = lay
                .chart_builder(&body)
                .build_cartesian_2d(0.0..w, 0.0..h)
                .unwrap();
            let area = chart.plotting_area();
            assert_eq!(area.dim_in_pixel(), lay.plot, "{w} x {h}");
            // The strip lies below the plot and its labels, inside the image.
            assert!(lay.strip <= strip);
            let bottom = lay.strip_top() + f64::from(lay.strip);
            assert!(bottom <= f64::from(ih), "{w} x {h}: {bottom}");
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
    fn tick_labels_are_integers_when_they_can_be() {
        assert_eq!(tick_label(&20.0), "20");
        assert_eq!(tick_label(&0.0), "0");
        assert_eq!(tick_label(&2.5), "2.5");
        assert_eq!(tick_label(&0.30000000000000004), "0.3");
    }
}
