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
    /// with comparisons alone (the same condition [`SegmentBatch`] applies without a
    /// branch), so the slab arithmetic runs only for nearby rectangles.
    #[inline(always)]
    pub fn hits_open_rect(&self, r: &Rect) -> bool {
        if !bbox_overlaps([self.p.x, self.p.y], [self.q.x, self.q.y], r) {
            return false;
        }
        hit(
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
    (p[0].max(q[0]) > r.min.x)
        & (p[0].min(q[0]) < r.max.x)
        & (p[1].max(q[1]) > r.min.y)
        & (p[1].min(q[1]) < r.max.y)
}

/// The slab test on raw components: `p`, `q`, `d = q - p`, `inv = 1 / d`, restricted to
/// segments whose bounding box meets the interior (which also settles, without rounding,
/// every segment that stays on the far side of an edge line).
#[inline(always)]
fn hit(p: [f64; 2], q: [f64; 2], d: [f64; 2], inv: [f64; 2], r: &Rect) -> bool {
    let near = bbox_overlaps(p, q, r);
    let (tx0, tx1) = slab(p[0], q[0], d[0], inv[0], r.min.x, r.max.x);
    let (ty0, ty1) = slab(p[1], q[1], d[1], inv[1], r.min.y, r.max.y);
    let lo = tx0.max(ty0);
    let hi = tx1.min(ty1);
    let q_inside = (q[0] > r.min.x) & (q[0] < r.max.x) & (q[1] > r.min.y) & (q[1] < r.max.y);
    let p_inside = (p[0] > r.min.x) & (p[0] < r.max.x) & (p[1] > r.min.y) & (p[1] < r.max.y);
    near & ((lo < hi) & (lo < 1.0) & (hi > 0.0) | q_inside | p_inside)
}

/// Many segments as a struct of arrays, tested together against one rectangle at a time:
/// the same arithmetic as [`Segment::hits_open_rect`], laid out so the loop vectorises.
#[derive(Clone, Debug, Default)]
pub struct SegmentBatch {
    p: [Vec<f64>; 2],
    q: [Vec<f64>; 2],
    d: [Vec<f64>; 2],
    inv: [Vec<f64>; 2],
}

impl SegmentBatch {
    /// An empty batch with room for `n` segments.
    pub fn with_capacity(n: usize) -> Self {
        let v = || [Vec::with_capacity(n), Vec::with_capacity(n)];
        Self {
            p: v(),
            q: v(),
            d: v(),
            inv: v(),
        }
    }

    pub fn clear(&mut self) {
        for v in [&mut self.p, &mut self.q, &mut self.d, &mut self.inv] {
            v[0].clear();
            v[1].clear();
        }
    }

    pub fn len(&self) -> usize {
        self.p[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.p[0].is_empty()
    }

    /// Replaces the batch with the segments `(px[i], py[i]) -> (qx[i], qy[i])`.
    ///
    /// # Panics
    /// If the slices differ in length.
    #[inline(always)]
    pub fn set_from(&mut self, px: &[f64], py: &[f64], qx: &[f64], qy: &[f64]) {
        let n = px.len();
        assert!(py.len() == n && qx.len() == n && qy.len() == n);
        for v in [&mut self.p, &mut self.q, &mut self.d, &mut self.inv] {
            v[0].resize(n, 0.0);
            v[1].resize(n, 0.0);
        }
        self.p[0].copy_from_slice(px);
        self.p[1].copy_from_slice(py);
        self.q[0].copy_from_slice(qx);
        self.q[1].copy_from_slice(qy);
        for k in 0..2 {
            let (p, q) = (&self.p[k][..n], &self.q[k][..n]);
            let (d, inv) = (&mut self.d[k][..n], &mut self.inv[k][..n]);
            for i in 0..n {
                // The same arithmetic as `Segment::new`.
                d[i] = q[i] - p[i];
                inv[i] = 1.0 / d[i];
            }
        }
    }

    /// Appends the segment `p -> q`.
    #[inline]
    pub fn push(&mut self, p: Point, q: Point) {
        let s = Segment::new(p, q);
        for (k, (a, b)) in [(s.p.x, s.q.x), (s.p.y, s.q.y)].into_iter().enumerate() {
            self.p[k].push(a);
            self.q[k].push(b);
        }
        self.d[0].push(s.d.x);
        self.d[1].push(s.d.y);
        self.inv[0].push(s.inv.x);
        self.inv[1].push(s.inv.y);
    }

    /// `hit[i] |= segment i passes through the open interior of r`.
    ///
    /// Dispatches at run time to a build of the same loop for the widest vector unit the
    /// processor has (AVX-512, AVX2, or the baseline); the arithmetic and so the result
    /// are the same on every path (Rust never fuses multiply-adds on its own).
    ///
    /// # Panics
    /// If `hit` is shorter than the batch.
    pub fn or_hits_open_rect(&self, r: &Rect, hit_out: &mut [bool]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                // SAFETY: the target features were detected on this processor.
                return unsafe { self.or_hits_avx512(r, hit_out) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: as above.
                return unsafe { self.or_hits_avx2(r, hit_out) };
            }
        }
        self.or_hits_generic(r, hit_out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx512bw,avx512dq")]
    fn or_hits_avx512(&self, r: &Rect, hit_out: &mut [bool]) {
        self.or_hits_generic(r, hit_out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn or_hits_avx2(&self, r: &Rect, hit_out: &mut [bool]) {
        self.or_hits_generic(r, hit_out)
    }

    /// [`SegmentBatch::or_hits_open_rect`] without the run-time dispatch, inlined into the
    /// caller: for callers that dispatch a larger kernel themselves.
    #[inline(always)]
    pub fn or_hits_generic(&self, r: &Rect, hit_out: &mut [bool]) {
        let n = self.len();
        let (px, py) = (&self.p[0][..n], &self.p[1][..n]);
        let (qx, qy) = (&self.q[0][..n], &self.q[1][..n]);
        let (dx, dy) = (&self.d[0][..n], &self.d[1][..n]);
        let (ix, iy) = (&self.inv[0][..n], &self.inv[1][..n]);
        let out = &mut hit_out[..n];
        for i in 0..n {
            out[i] |= hit(
                [px[i], py[i]],
                [qx[i], qy[i]],
                [dx[i], dy[i]],
                [ix[i], iy[i]],
                r,
            );
        }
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
        if moving { ta.min(tb) } else { flat_lo },
        if moving { ta.max(tb) } else { -flat_lo },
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
