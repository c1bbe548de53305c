//! Rays against closed axis-aligned rectangles, for range sensors.

use crate::math::Point;
use crate::rect::Rect;

/// Distance along the ray `origin + t * dir` (t >= 0, `dir` need not be unit length: the
/// result is in units of `|dir|`) to the first point of the closed rectangle `r`, or `None`
/// when the ray misses it. An origin inside `r` gives `Some(0.0)`.
pub fn ray_rect(origin: Point, dir: Point, r: &Rect) -> Option<f64> {
    let mut t0 = 0.0f64;
    let mut t1 = f64::INFINITY;
    for (o, d, lo, hi) in [
        (origin.x, dir.x, r.min.x, r.max.x),
        (origin.y, dir.y, r.min.y, r.max.y),
    ] {
        if d == 0.0 {
            if o < lo || o > hi {
                return None;
            }
        } else {
            let ta = (lo - o) / d;
            let tb = (hi - o) / d;
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
        }
    }
    (t0 <= t1).then_some(t0)
}

/// Distance from `origin` along `dir` to the boundary of the closed box `bounds` from
/// inside (the world's border). `None` when `origin` is outside `bounds` or `dir` is zero.
pub fn ray_exit_rect(origin: Point, dir: Point, bounds: &Rect) -> Option<f64> {
    if !bounds.contains_closed(origin) || (dir.x == 0.0 && dir.y == 0.0) {
        return None;
    }
    let mut t = f64::INFINITY;
    for (o, d, lo, hi) in [
        (origin.x, dir.x, bounds.min.x, bounds.max.x),
        (origin.y, dir.y, bounds.min.y, bounds.max.y),
    ] {
        if d > 0.0 {
            t = t.min((hi - o) / d);
        } else if d < 0.0 {
            t = t.min((lo - o) / d);
        }
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_front_face() {
        let r = Rect::new(2.0, -1.0, 3.0, 1.0);
        assert_eq!(
            ray_rect(Point::new(0.0, 0.0), Point::new(1.0, 0.0), &r),
            Some(2.0)
        );
    }

    #[test]
    fn parallel_ray_outside_misses() {
        let r = Rect::new(2.0, 1.0, 3.0, 2.0);
        assert_eq!(
            ray_rect(Point::new(0.0, 0.0), Point::new(1.0, 0.0), &r),
            None
        );
    }

    #[test]
    fn behind_misses_inside_is_zero() {
        let r = Rect::new(2.0, -1.0, 3.0, 1.0);
        assert_eq!(
            ray_rect(Point::new(0.0, 0.0), Point::new(-1.0, 0.0), &r),
            None
        );
        assert_eq!(
            ray_rect(Point::new(2.5, 0.0), Point::new(-1.0, 0.0), &r),
            Some(0.0)
        );
    }

    #[test]
    fn exit_of_world() {
        let w = Rect::new(0.0, 0.0, 10.0, 10.0);
        assert_eq!(
            ray_exit_rect(Point::new(1.0, 1.0), Point::new(0.0, 1.0), &w),
            Some(9.0)
        );
        assert_eq!(
            ray_exit_rect(Point::new(-1.0, 1.0), Point::new(0.0, 1.0), &w),
            None
        );
    }
}
