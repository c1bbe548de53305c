//! [`GridLine`]: every cell of a uniform grid that a segment passes through.
//!
//! The traversal of Amanatides & Woo (1987): from the cell of one end, step to the
//! neighbouring column or row whose boundary the segment crosses first, until the cell of
//! the other end. Where the segment passes exactly through a cell corner (to 1e-12 of a
//! cell), both cells beside the corner come before the diagonal one, so a test over the
//! cells never lets a segment slip between two cells that touch only at that corner.
//! Points outside the grid count as in its border cells.

use rlpath_map::Point;

/// The cells of a segment on a grid. See the [module docs](self).
#[derive(Clone, Copy, Debug)]
pub(super) struct GridLine {
    cols: i64,
    rows: i64,
    /// The start's cell and the end's.
    from: (i64, i64),
    to: (i64, i64),
    /// Steps of +1 or -1 along each axis.
    step: (i64, i64),
    /// The segment's parameter at the first column and row boundary, and per cell.
    first: (f64, f64),
    per_cell: (f64, f64),
}

impl GridLine {
    /// The segment `p`-`q` on the grid of `size` cells (columns, rows) of side `res`
    /// from `origin`.
    pub(super) fn new(origin: Point, res: f64, size: (usize, usize), p: Point, q: Point) -> Self {
        let (cols, rows) = (size.0 as i64, size.1 as i64);
        let (x0, y0) = ((p.x - origin.x) / res, (p.y - origin.y) / res);
        let (x1, y1) = ((q.x - origin.x) / res, (q.y - origin.y) / res);
        let cell = |v: f64, n: i64| (v.floor() as i64).clamp(0, n - 1);
        let from = (cell(x0, cols), cell(y0, rows));
        let to = (cell(x1, cols), cell(y1, rows));
        let axis = |v: f64, d: f64, k: i64| -> (i64, f64, f64) {
            if d > 0.0 {
                (1, ((k + 1) as f64 - v) / d, 1.0 / d)
            } else if d < 0.0 {
                (-1, (v - k as f64) / -d, 1.0 / -d)
            } else {
                (1, f64::INFINITY, f64::INFINITY)
            }
        };
        let (sx, fx, px) = axis(x0, x1 - x0, from.0);
        let (sy, fy, py) = axis(y0, y1 - y0, from.1);
        Self {
            cols,
            rows,
            from,
            to,
            step: (sx, sy),
            first: (fx, fy),
            per_cell: (px, py),
        }
    }

    /// Whether `f` holds for every cell the segment passes through (its index, row by
    /// row), in order from the start; stops at the first that fails.
    pub(super) fn all(&self, mut f: impl FnMut(usize) -> bool) -> bool {
        let mut visit = |i: i64, j: i64| {
            !((0..self.cols).contains(&i) && (0..self.rows).contains(&j))
                || f((j * self.cols + i) as usize)
        };
        let (mut i, mut j) = self.from;
        let (mut tx, mut ty) = self.first;
        let (si, sj) = self.step;
        if !visit(i, j) {
            return false;
        }
        let steps = (self.to.0 - i).abs() + (self.to.1 - j).abs() + 2;
        for _ in 0..steps {
            if (i, j) == self.to {
                break;
            }
            if (tx - ty).abs() < 1e-12 {
                // Through a corner: both cells beside it, then the diagonal one.
                if !visit(i + si, j) || !visit(i, j + sj) {
                    return false;
                }
                i += si;
                j += sj;
                tx += self.per_cell.0;
                ty += self.per_cell.1;
            } else if tx < ty {
                i += si;
                tx += self.per_cell.0;
            } else {
                j += sj;
                ty += self.per_cell.1;
            }
            if !visit(i, j) {
                return false;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(p: Point, q: Point) -> Vec<(i64, i64)> {
        let line = GridLine::new(Point::new(0.0, 0.0), 1.0, (10, 10), p, q);
        let mut out = Vec::new();
        line.all(|c| {
            out.push(((c % 10) as i64, (c / 10) as i64));
            true
        });
        out
    }

    #[test]
    fn every_cell_a_dense_sampling_finds_is_visited_in_order() {
        for (p, q) in [
            ((0.5, 0.5), (7.3, 2.9)),
            ((9.2, 8.7), (1.1, 0.4)),
            ((3.5, 0.2), (3.5, 9.8)),
            ((0.3, 6.6), (9.9, 6.6)),
            ((2.2, 7.9), (8.8, 1.05)),
        ] {
            let (p, q) = (Point::new(p.0, p.1), Point::new(q.0, q.1));
            let got = cells(p, q);
            assert_eq!(got.first(), Some(&(p.x.floor() as i64, p.y.floor() as i64)));
            assert_eq!(got.last(), Some(&(q.x.floor() as i64, q.y.floor() as i64)));
            assert!(got
                .windows(2)
                .all(|w| (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs() == 1));
            for k in 0..=10_000 {
                let t = f64::from(k) / 10_000.0;
                let s = p + (q - p) * t;
                let c = (s.x.floor() as i64, s.y.floor() as i64);
                assert!(got.contains(&c), "{c:?} on {p:?}-{q:?}: {got:?}");
            }
        }
    }

    #[test]
    fn through_a_corner_both_cells_beside_it_come_first() {
        // The diagonal from (0.5, 0.5) to (2.5, 2.5) passes the corners (1, 1) and (2, 2).
        let got = cells(Point::new(0.5, 0.5), Point::new(2.5, 2.5));
        assert_eq!(
            got,
            vec![(0, 0), (1, 0), (0, 1), (1, 1), (2, 1), (1, 2), (2, 2)]
        );
        // Stopping at the first cell that fails.
        let line = GridLine::new(
            Point::new(0.0, 0.0),
            1.0,
            (10, 10),
            Point::new(0.5, 0.5),
            Point::new(2.5, 2.5),
        );
        let mut seen = 0;
        assert!(!line.all(|c| {
            seen += 1;
            c != 10 // (0, 1)
        }));
        assert_eq!(seen, 3);
    }
}
