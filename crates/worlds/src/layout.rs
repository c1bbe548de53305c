//! What a family's generator returns ([`Layout`], [`Failure`]) and the small pieces the
//! generators share: drawing numbers, rounding coordinates, cutting doors into walls.

use rand::Rng;
use rlpath_map::{Point, Rect};

/// Random coordinates and lengths are rounded to this (so map files read `3.47`, not
/// `3.4728172812`); positions derived from the world's size (maze cells) are not.
pub const QUANTUM: f64 = 0.01;

/// One layout of obstacles, with the start and goal when the family places them itself
/// (`doors`); `None` lets the generic pair drawing place them.
pub(crate) struct Layout {
    pub obstacles: Vec<Rect>,
    pub pair: Option<(Point, Point)>,
}

/// Why a layout attempt failed (counted, to name the likely parameter when all fail).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Failure {
    /// The obstacles (or doors) could not be placed in their tries.
    Placement,
    /// The family's own start/goal drawing found no pair far enough apart.
    PairTooClose,
}

/// `v` rounded to [`QUANTUM`].
pub(crate) fn q(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// `v` rounded up to [`QUANTUM`].
pub(crate) fn q_up(v: f64) -> f64 {
    (v * 100.0).ceil() / 100.0
}

/// A uniform draw from `[lo, hi]` (`lo` when the range is empty).
pub(crate) fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

/// A uniform draw from the inclusive count range `[min, max]`.
pub(crate) fn count<R: Rng + ?Sized>(rng: &mut R, r: [u32; 2]) -> u32 {
    if r[1] > r[0] {
        rng.random_range(r[0]..=r[1])
    } else {
        r[0]
    }
}

/// A door `[a, a + w]` on a stretch of wall `[lo, hi]` moved flush to an end of it when it
/// would leave a piece of wall shorter than `t` there (stubs of wall look odd and add
/// obstacles); its width is kept.
pub(crate) fn flush(a: f64, w: f64, lo: f64, hi: f64, t: f64) -> f64 {
    if a - lo < t {
        lo
    } else if hi - (a + w) < t {
        hi - w
    } else {
        a
    }
}

/// The parts of `[lo, hi]` outside every `gap` (doors), in order, each longer than
/// [`QUANTUM`] / 2.
pub(crate) fn pieces(lo: f64, hi: f64, gaps: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut gaps = gaps.to_vec();
    gaps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::with_capacity(gaps.len() + 1);
    let mut from = lo;
    for (a, b) in gaps {
        if a - from > QUANTUM / 2.0 {
            out.push((from, a.min(hi)));
        }
        from = from.max(b);
    }
    if hi - from > QUANTUM / 2.0 {
        out.push((from, hi));
    }
    out
}

/// A wall of thickness `[c0, c1]` across the other axis, cut by `gaps` along `[lo, hi]`:
/// vertical (`x` in `[c0, c1]`) when `vertical`, else horizontal.
pub(crate) fn wall(
    vertical: bool,
    c0: f64,
    c1: f64,
    lo: f64,
    hi: f64,
    gaps: &[(f64, f64)],
) -> Vec<Rect> {
    pieces(lo, hi, gaps)
        .into_iter()
        .map(|(a, b)| {
            if vertical {
                Rect::new(c0, a, c1, b)
            } else {
                Rect::new(a, c0, b, c1)
            }
        })
        .collect()
}

/// No grown obstacle reaches strictly inside the circle of radius `tol` round `g` (as
/// `Map::goal_region_is_free`).
pub(crate) fn goal_region_free(grown: &[Rect], g: Point, tol: f64) -> bool {
    grown.iter().all(|r| {
        let dx = (r.min.x - g.x).max(0.0).max(g.x - r.max.x);
        let dy = (r.min.y - g.y).max(0.0).max(g.y - r.max.y);
        dx * dx + dy * dy >= tol * tol
    })
}

/// `p` is a free place: inside `bounds` (closed) and in no grown obstacle's interior.
pub(crate) fn free(bounds: &Rect, grown: &[Rect], p: Point) -> bool {
    bounds.contains_closed(p) && !grown.iter().any(|g| g.contains_open(p))
}

/// Union-find over `0..n` (Kruskal's spanning trees of rooms and maze cells).
pub(crate) struct DisjointSets(Vec<usize>);

impl DisjointSets {
    pub fn new(n: usize) -> Self {
        DisjointSets((0..n).collect())
    }

    fn root(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }

    /// Joins the sets of `a` and `b`; false when they were one already.
    pub fn join(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra == rb {
            return false;
        }
        self.0[ra] = rb;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_cut_gaps_out_in_order() {
        let p = pieces(0.0, 10.0, &[(6.0, 7.0), (2.0, 3.0)]);
        assert_eq!(p, vec![(0.0, 2.0), (3.0, 6.0), (7.0, 10.0)]);
        assert_eq!(
            pieces(0.0, 10.0, &[(0.0, 1.0), (9.0, 10.0)]),
            vec![(1.0, 9.0)]
        );
        assert_eq!(pieces(0.0, 10.0, &[(0.0, 10.0)]), vec![]);
        let w = wall(true, 4.0, 4.5, 0.0, 10.0, &[(2.0, 3.0)]);
        assert_eq!(
            w,
            vec![
                Rect::new(4.0, 0.0, 4.5, 2.0),
                Rect::new(4.0, 3.0, 4.5, 10.0)
            ]
        );
    }

    #[test]
    fn doors_near_an_end_move_flush_to_it() {
        assert_eq!(flush(0.3, 1.0, 0.0, 10.0, 0.5), 0.0);
        assert_eq!(flush(8.7, 1.0, 0.0, 10.0, 0.5), 9.0);
        assert_eq!(flush(4.0, 1.0, 0.0, 10.0, 0.5), 4.0);
        assert_eq!(flush(0.2, 1.0, 0.0, 1.4, 0.5), 0.0);
    }

    #[test]
    fn disjoint_sets_join_once() {
        let mut d = DisjointSets::new(4);
        assert!(d.join(0, 1) && d.join(2, 3) && d.join(1, 3));
        assert!(!d.join(0, 2));
    }

    #[test]
    fn rounding_gives_short_decimals() {
        assert_eq!(q(3.4728), 3.47);
        assert_eq!(q_up(0.501), 0.51);
        assert_eq!(format!("{}", q(2.0 / 3.0)), "0.67");
    }
}
