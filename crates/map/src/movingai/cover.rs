//! Covers of a grid's blocked cells by disjoint rectangles, for
//! [`GridMap::blocked_rects`](super::GridMap::blocked_rects).

use super::cell::CellRect;

/// Greedy maximal rectangles over a `w x h` grid whose blocked cells are `blocked(x, y)`.
pub(super) fn greedy_cover(
    w: usize,
    h: usize,
    blocked: &dyn Fn(usize, usize) -> bool,
) -> Vec<CellRect> {
    let mut covered = vec![false; w * h];
    let mut rects = Vec::new();
    let free = |covered: &[bool], x: usize, y: usize| blocked(x, y) && !covered[y * w + x];
    for y in 0..h {
        for x in 0..w {
            if !free(&covered, x, y) {
                continue;
            }
            let mut x1 = x + 1;
            while x1 < w && free(&covered, x1, y) {
                x1 += 1;
            }
            let mut y1 = y + 1;
            while y1 < h && (x..x1).all(|xx| free(&covered, xx, y1)) {
                y1 += 1;
            }
            for yy in y..y1 {
                covered[yy * w + x..yy * w + x1].fill(true);
            }
            rects.push(CellRect {
                x,
                y,
                width: x1 - x,
                height: y1 - y,
            });
        }
    }
    rects
}

/// Horizontal runs of blocked cells, each merged with the runs of the same column span in
/// the rows below it.
pub(super) fn run_cover(
    w: usize,
    h: usize,
    blocked: &dyn Fn(usize, usize) -> bool,
) -> Vec<CellRect> {
    let mut rects: Vec<CellRect> = Vec::new();
    // Rectangles still growing: (x0, x1, index in `rects`), sorted by x0.
    let mut open: Vec<(usize, usize, usize)> = Vec::new();
    for y in 0..h {
        let mut runs = Vec::new();
        let mut x = 0;
        while x < w {
            if blocked(x, y) {
                let x0 = x;
                while x < w && blocked(x, y) {
                    x += 1;
                }
                runs.push((x0, x));
            } else {
                x += 1;
            }
        }
        let mut next = Vec::with_capacity(runs.len());
        let mut k = 0;
        for (x0, x1) in runs {
            while k < open.len() && open[k].0 < x0 {
                k += 1;
            }
            match open.get(k) {
                Some(&(a, b, i)) if a == x0 && b == x1 => {
                    rects[i].height += 1;
                    next.push((a, b, i));
                }
                _ => {
                    next.push((x0, x1, rects.len()));
                    rects.push(CellRect {
                        x: x0,
                        y,
                        width: x1 - x0,
                        height: 1,
                    });
                }
            }
        }
        open = next;
    }
    rects.sort_by_key(|r| (r.y, r.x));
    rects
}
