//! Segment against the open interior of an axis-aligned rectangle (slab test).
//!
//! This is the collision test of PathWorld (PATHWORLD.md, "One step", item 3): a move
//! `p -> q` is blocked when any point of the closed segment lies strictly inside a grown
//! obstacle. Touching or sliding along an edge, or grazing a corner, is allowed.

use crate::math::Point;
use crate::rect::Rect;

/// Parameter interval `(t0, t1)` of the open slab `lo < p + t d < hi` along one axis.
///
/// For `d == 0` the interval is everything when `p` is strictly inside the slab and
/// empty otherwise, written without branches so that loops over many segments vectorise.
#[inline(always)]
fn slab(p: f64, d: f64, lo: f64, hi: f64) -> (f64, f64) {
    if d != 0.0 {
        let inv = 1.0 / d;
        let ta = (lo - p) * inv;
        let tb = (hi - p) * inv;
        (ta.min(tb), ta.max(tb))
    } else if lo < p && p < hi {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (f64::INFINITY, f64::NEG_INFINITY)
    }
}

/// The closed segment `p -> q` passes through the open interior of `r`.
///
/// Both end points are also tested directly, so rounding in the slab parameters can never
/// accept a move whose end lies inside the rectangle.
#[inline]
pub fn segment_hits_open_rect(p: Point, q: Point, r: &Rect) -> bool {
    let (tx0, tx1) = slab(p.x, q.x - p.x, r.min.x, r.max.x);
    let (ty0, ty1) = slab(p.y, q.y - p.y, r.min.y, r.max.y);
    let lo = tx0.max(ty0);
    let hi = tx1.min(ty1);
    (lo < hi && lo < 1.0 && hi > 0.0) || r.contains_open(q) || r.contains_open(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    const R: Rect = Rect::new(1.0, 1.0, 2.0, 2.0);

    #[test]
    fn crossing_through_the_middle_hits() {
        assert!(segment_hits_open_rect(p(0.0, 1.5), p(3.0, 1.5), &R));
    }

    #[test]
    fn sliding_along_an_edge_is_allowed() {
        assert!(!segment_hits_open_rect(p(0.0, 1.0), p(3.0, 1.0), &R));
        assert!(!segment_hits_open_rect(p(2.0, 0.0), p(2.0, 3.0), &R));
    }

    #[test]
    fn grazing_a_corner_is_allowed() {
        assert!(!segment_hits_open_rect(p(0.0, 2.0), p(2.0, 0.0), &R));
        assert!(!segment_hits_open_rect(p(1.0, 3.0), p(3.0, 1.0), &R));
    }

    #[test]
    fn ending_on_the_edge_is_allowed_entering_is_not() {
        assert!(!segment_hits_open_rect(p(0.0, 1.5), p(1.0, 1.5), &R));
        assert!(segment_hits_open_rect(p(0.0, 1.5), p(1.0001, 1.5), &R));
    }

    #[test]
    fn leaving_from_the_edge_outward_is_allowed() {
        assert!(!segment_hits_open_rect(p(1.0, 1.5), p(0.0, 1.5), &R));
        assert!(segment_hits_open_rect(p(1.0, 1.5), p(1.5, 1.5), &R));
    }

    #[test]
    fn segment_stopping_short_misses() {
        assert!(!segment_hits_open_rect(p(0.0, 1.5), p(0.9, 1.5), &R));
    }

    #[test]
    fn zero_length_segment_hits_only_inside() {
        assert!(segment_hits_open_rect(p(1.5, 1.5), p(1.5, 1.5), &R));
        assert!(!segment_hits_open_rect(p(1.0, 1.5), p(1.0, 1.5), &R));
    }

    #[test]
    fn thin_wall_cannot_be_tunnelled() {
        let wall = Rect::new(5.0, 0.0, 5.001, 10.0);
        assert!(segment_hits_open_rect(p(4.9, 5.0), p(5.9, 5.5), &wall));
    }
}
