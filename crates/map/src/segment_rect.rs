//! Segment against the open interior of an axis-aligned rectangle (slab test).
//!
//! This is the collision test of PathWorld (PATHWORLD.md, "One step", item 3): a move
//! `p -> q` is blocked when any point of the closed segment lies strictly inside a grown
//! obstacle. Touching or sliding along an edge, or grazing a corner, is allowed.

use crate::math::Point;
use crate::rect::Rect;

/// A segment `p -> q` prepared for many rectangle tests: its direction and the inverse
/// of each direction component are computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub p: Point,
    pub q: Point,
    d: Point,
    inv: Point,
}

impl Segment {
    #[inline(always)]
    pub fn new(p: Point, q: Point) -> Self {
        let d = q - p;
        Self {
            p,
            q,
            d,
            inv: Point::new(1.0 / d.x, 1.0 / d.y),
        }
    }

    /// The closed segment passes through the open interior of `r`.
    ///
    /// Written with selects instead of branches (`&`, `|` on `bool`s) so that loops over
    /// many segments vectorise; both end points are also tested directly, so rounding in
    /// the slab parameters can never accept a move whose end lies inside the rectangle.
    /// A segment whose bounding box misses the rectangle's interior is rejected first
    /// with comparisons alone (the condition [`or_hits_any`] applies to a whole block of
    /// segments), so the slab arithmetic runs only for nearby rectangles.
    #[inline(always)]
    pub fn hits_open_rect(&self, r: &Rect) -> bool {
        if !bbox_overlaps([self.p.x, self.p.y], [self.q.x, self.q.y], r) {
            return false;
        }
        hit(
            true,
            [self.p.x, self.p.y],
            [self.q.x, self.q.y],
            [self.d.x, self.d.y],
            [self.inv.x, self.inv.y],
            r,
        )
    }
}

/// The segment's bounding box meets the open interior of `r`: necessary for a hit, and
/// exact (no arithmetic, so no rounding).
#[inline(always)]
fn bbox_overlaps(p: [f64; 2], q: [f64; 2], r: &Rect) -> bool {
    (max(p[0], q[0]) > r.min.x)
        & (min(p[0], q[0]) < r.max.x)
        & (max(p[1], q[1]) > r.min.y)
        & (min(p[1], q[1]) < r.max.y)
}

/// The slab test on raw components: `p`, `q`, `d = q - p`, `inv = 1 / d`, restricted to
/// segments whose bounding box meets the interior (`near`, [`bbox_overlaps`]; which also
/// settles, without rounding, every segment that stays on the far side of an edge line).
///
/// No NaN reaches a `min` or `max` that counts: a slab parameter is NaN only for a
/// direction component of 0 (`0 * inf`), and those lanes take the flat interval instead.
#[inline(always)]
fn hit(near: bool, p: [f64; 2], q: [f64; 2], d: [f64; 2], inv: [f64; 2], r: &Rect) -> bool {
    let (tx0, tx1) = slab(p[0], q[0], d[0], inv[0], r.min.x, r.max.x);
    let (ty0, ty1) = slab(p[1], q[1], d[1], inv[1], r.min.y, r.max.y);
    let lo = max(tx0, ty0);
    let hi = min(tx1, ty1);
    let q_inside = (q[0] > r.min.x) & (q[0] < r.max.x) & (q[1] > r.min.y) & (q[1] < r.max.y);
    let p_inside = (p[0] > r.min.x) & (p[0] < r.max.x) & (p[1] > r.min.y) & (p[1] < r.max.y);
    near & ((lo < hi) & (lo < 1.0) & (hi > 0.0) | q_inside | p_inside)
}

/// Segments tested together in [`or_hits_any`]: one AVX-512 register of `f64`s.
pub const LANES: usize = 8;

/// `blocked[i] |= the closed segment (px[i], py[i]) -> (qx[i], qy[i]) passes through the
/// open interior of one of rects`, for every `i`: the same arithmetic as
/// [`Segment::hits_open_rect`], so the same answers, laid out for vector units.
///
/// Segments go in blocks of [`LANES`], held in registers while every rectangle is tried;
/// a rectangle that no segment of the block comes near (the exact bounding-box test) is
/// skipped without the slab arithmetic. Inline into a caller built for the processor's
/// widest vector unit (with `#[target_feature]`).
///
/// # Panics
/// If the slices differ in length.
#[inline(always)]
pub fn or_hits_any(
    px: &[f64],
    py: &[f64],
    qx: &[f64],
    qy: &[f64],
    rects: &[Rect],
    blocked: &mut [bool],
) {
    let n = blocked.len();
    assert!(
        px.len() == n && py.len() == n && qx.len() == n && qy.len() == n,
        "or_hits_any: slices differ in length"
    );
    let whole = n - n % LANES;
    for b in (0..whole).step_by(LANES) {
        let lane = |v: &[f64]| -> [f64; LANES] {
            let mut a = [0.0; LANES];
            a.copy_from_slice(&v[b..b + LANES]);
            a
        };
        let (p0, p1, q0, q1) = (lane(px), lane(py), lane(qx), lane(qy));
        let mut d0 = [0.0; LANES];
        let mut d1 = [0.0; LANES];
        let mut i0 = [0.0; LANES];
        let mut i1 = [0.0; LANES];
        let mut lo0 = [0.0; LANES];
        let mut lo1 = [0.0; LANES];
        let mut hi0 = [0.0; LANES];
        let mut hi1 = [0.0; LANES];
        for l in 0..LANES {
            // The same arithmetic as `Segment::new`.
            d0[l] = q0[l] - p0[l];
            d1[l] = q1[l] - p1[l];
            i0[l] = 1.0 / d0[l];
            i1[l] = 1.0 / d1[l];
            lo0[l] = min(p0[l], q0[l]);
            lo1[l] = min(p1[l], q1[l]);
            hi0[l] = max(p0[l], q0[l]);
            hi1[l] = max(p1[l], q1[l]);
        }
        let mut acc = [0u8; LANES];
        for (a, &h) in acc.iter_mut().zip(&blocked[b..b + LANES]) {
            *a = u8::from(h);
        }
        for r in rects {
            let mut near = [0u8; LANES];
            for l in 0..LANES {
                near[l] = u8::from(
                    (hi0[l] > r.min.x)
                        & (lo0[l] < r.max.x)
                        & (hi1[l] > r.min.y)
                        & (lo1[l] < r.max.y),
                );
            }
            if u64::from_ne_bytes(near) == 0 {
                continue;
            }
            for l in 0..LANES {
                acc[l] |= u8::from(hit(
                    near[l] != 0,
                    [p0[l], p1[l]],
                    [q0[l], q1[l]],
                    [d0[l], d1[l]],
                    [i0[l], i1[l]],
                    r,
                ));
            }
        }
        for (h, &a) in blocked[b..b + LANES].iter_mut().zip(&acc) {
            *h = a != 0;
        }
    }
    for i in whole..n {
        let s = Segment::new(Point::new(px[i], py[i]), Point::new(qx[i], qy[i]));
        blocked[i] |= rects.iter().any(|r| s.hits_open_rect(r));
    }
}

/// The smaller of two numbers that are never NaN here, as one compare and select (which
/// vectorises to a single instruction; `f64::min` adds NaN handling around it).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The larger of two numbers that are never NaN here (see [`min`]).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// Parameter interval `(t0, t1)` of the open slab `lo < p + t d < hi` along one axis
/// (`d = q - p`, `inv = 1 / d`). For `d == 0` the interval is everything when `p` is
/// strictly inside the slab and empty otherwise.
#[inline(always)]
fn slab(p: f64, q: f64, d: f64, inv: f64, lo: f64, hi: f64) -> (f64, f64) {
    let ta = param(lo, p, q, inv);
    let tb = param(hi, p, q, inv);
    let inside = (lo < p) & (p < hi);
    let flat_lo = if inside {
        f64::NEG_INFINITY
    } else {
        f64::INFINITY
    };
    let moving = d != 0.0;
    (
        if moving { min(ta, tb) } else { flat_lo },
        if moving { max(ta, tb) } else { -flat_lo },
    )
}

/// The parameter `t` at which `p + t (q - p)` reaches `v`, exactly 0 when `v` is `p` and
/// exactly 1 when `v` is `q`. `(v - p) * inv` alone can round `d * (1 / d)` to
/// 0.9999999999999999, which made a move ending exactly at a rectangle's corner from
/// outside count as entering it (and `0 * inv` is NaN for a subnormal `d`).
#[inline(always)]
fn param(v: f64, p: f64, q: f64, inv: f64) -> f64 {
    let t = (v - p) * inv;
    let t = if v == q { 1.0 } else { t };
    if v == p {
        0.0
    } else {
        t
    }
}

/// The closed segment `p -> q` passes through the open interior of `r`
/// (one-off form of [`Segment::hits_open_rect`]).
#[inline]
pub fn segment_hits_open_rect(p: Point, q: Point, r: &Rect) -> bool {
    Segment::new(p, q).hits_open_rect(r)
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
    fn ending_exactly_at_a_corner_from_outside_is_allowed() {
        // Found by rlpath-planners' property test: 1 / d rounded so that d * (1 / d) < 1.
        let r = Rect::new(1.8667611198523315, 1.75, 2.8667611198523315, 2.5);
        let from = p(2.2098633182546914, 2.6972654835966683);
        let corner = p(r.min.x, r.max.y);
        assert!(!segment_hits_open_rect(from, corner, &r));
        assert!(!segment_hits_open_rect(corner, from, &r));
        // Every approach to the top-left corner from above the rectangle stays outside it.
        for i in 1..60 {
            for j in 1..60 {
                let from = p(
                    R.min.x + 0.0137 * f64::from(i),
                    R.max.y + 0.0291 * f64::from(j),
                );
                let corner = p(R.min.x, R.max.y);
                assert!(!segment_hits_open_rect(from, corner, &R), "{from:?}");
            }
        }
    }

    #[test]
    fn subnormal_move_from_the_edge_into_the_rectangle_hits() {
        // 1 / 1e-310 overflows to infinity, and 0 * infinity is NaN.
        let r = Rect::new(0.0, 1.0, 1.0, 2.0);
        assert!(segment_hits_open_rect(p(0.0, 0.0), p(1e-310, 3.0), &r));
    }

    #[test]
    fn thin_wall_cannot_be_tunnelled() {
        let wall = Rect::new(5.0, 0.0, 5.001, 10.0);
        assert!(segment_hits_open_rect(p(4.9, 5.0), p(5.9, 5.5), &wall));
    }
}
