//! Axis-aligned rectangles: obstacles and their grown (configuration-space) form.

use crate::math::Point;

/// An axis-aligned rectangle given by its min and max corner.
///
/// Obstacles are closed sets in the file, but the robot may touch a grown obstacle's
/// edge: only the *open* interior is forbidden, so the queries here come in an
/// open form ([`Rect::contains_open`]) and a closed one ([`Rect::contains_closed`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub min: Point,
    pub max: Point,
}

impl Rect {
    pub const fn new(x_min: f64, y_min: f64, x_max: f64, y_max: f64) -> Self {
        Self {
            min: Point::new(x_min, y_min),
            max: Point::new(x_max, y_max),
        }
    }

    /// The rectangle grown by `r` in x and in y (the Minkowski sum with the robot's square
    /// footprint of half-width `r`). A negative `r` shrinks it.
    pub fn grown(&self, r: f64) -> Rect {
        Rect::new(
            self.min.x - r,
            self.min.y - r,
            self.max.x + r,
            self.max.y + r,
        )
    }

    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }

    /// The middle of the rectangle.
    pub fn centre(&self) -> Point {
        Point::new(
            0.5 * (self.min.x + self.max.x),
            0.5 * (self.min.y + self.max.y),
        )
    }

    /// `p` lies strictly inside (the boundary is not inside). Branch-free, so it vectorises.
    pub fn contains_open(&self, p: Point) -> bool {
        (p.x > self.min.x) & (p.x < self.max.x) & (p.y > self.min.y) & (p.y < self.max.y)
    }

    /// `p` lies inside or on the boundary.
    pub fn contains_closed(&self, p: Point) -> bool {
        (p.x >= self.min.x) & (p.x <= self.max.x) & (p.y >= self.min.y) & (p.y <= self.max.y)
    }

    /// The four corners, counter-clockwise from `min`.
    pub fn corners(&self) -> [Point; 4] {
        [
            self.min,
            Point::new(self.max.x, self.min.y),
            self.max,
            Point::new(self.min.x, self.max.y),
        ]
    }

    /// The two rectangles share interior points.
    pub fn overlaps_open(&self, o: &Rect) -> bool {
        self.min.x < o.max.x && o.min.x < self.max.x && self.min.y < o.max.y && o.min.y < self.max.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_is_not_open_interior() {
        let r = Rect::new(0.0, 0.0, 1.0, 1.0);
        assert!(!r.contains_open(Point::new(0.0, 0.5)));
        assert!(r.contains_closed(Point::new(0.0, 0.5)));
        assert!(r.contains_open(Point::new(0.5, 0.5)));
    }

    #[test]
    fn grown_adds_radius_on_every_side() {
        let r = Rect::new(1.0, 2.0, 3.0, 4.0).grown(0.25);
        assert_eq!(r, Rect::new(0.75, 1.75, 3.25, 4.25));
    }
}
