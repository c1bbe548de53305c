//! [`CellSearch`]: A* over the cells of an occupancy grid (the robot's own map of
//! `rlpath navigate --subgoals sensed`): 8-connected, steps of length `res` and
//! `res sqrt 2`, no corner cutting, a step into a cell marked *near* (an obstacle) dearer
//! by a factor, the octile heuristic (admissible: costs only grow); its buffers kept
//! between searches, so a search allocates nothing but its result.

use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;

use crate::cost::Open;
use crate::octile::DIRECTIONS;

/// A* over a grid's cells, with its buffers kept between searches. See the
/// [module docs](self).
#[derive(Clone, Debug)]
pub struct CellSearch {
    g: Vec<f64>,
    parent: Vec<u32>,
    /// The search a cell's `g` and `parent` belong to.
    stamp: Vec<u32>,
    closed: Vec<u32>,
    id: u32,
    heap: BinaryHeap<Open>,
}

impl CellSearch {
    /// Buffers for grids of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self {
            g: vec![0.0; cells],
            parent: vec![0; cells],
            stamp: vec![0; cells],
            closed: vec![0; cells],
            id: 0,
            heap: BinaryHeap::new(),
        }
    }

    /// The cells (row-major indices of an `nx x ny` grid) of a cheapest path from `s` to
    /// `t`, both ends included, over the cells not `blocked` (`s` and `t` always usable),
    /// a step into a `near` cell costing `near_cost` times its length (below 1 taken as 1,
    /// which keeps the heuristic admissible); `None`
    /// when no path joins them.
    ///
    /// # Panics
    /// When `blocked` or `near` has not `nx * ny` cells, or `s` or `t` is not one of them.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &mut self,
        blocked: &[bool],
        near: &[bool],
        near_cost: f64,
        (nx, ny): (usize, usize),
        s: usize,
        t: usize,
        res: f64,
    ) -> Option<Vec<usize>> {
        assert!(blocked.len() == nx * ny && near.len() == nx * ny && s < nx * ny && t < nx * ny);
        if self.g.len() < nx * ny {
            *self = CellSearch::new(nx * ny);
        }
        let near_cost = near_cost.max(1.0);
        self.id = self.id.wrapping_add(1);
        if self.id == 0 {
            self.stamp.iter_mut().for_each(|v| *v = 0);
            self.closed.iter_mut().for_each(|v| *v = 0);
            self.id = 1;
        }
        let id = self.id;
        let (ti, tj) = ((t % nx) as i64, (t / nx) as i64);
        let h = |c: usize| {
            let dx = ((c % nx) as i64 - ti).unsigned_abs() as f64;
            let dy = ((c / nx) as i64 - tj).unsigned_abs() as f64;
            res * (dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy))
        };
        let free = |c: usize| c == s || c == t || !blocked[c];
        self.heap.clear();
        self.g[s] = 0.0;
        self.stamp[s] = id;
        self.parent[s] = s as u32;
        self.heap.push(Open {
            f: h(s),
            g: 0.0,
            node: s,
        });
        while let Some(Open { g, node: cell, .. }) = self.heap.pop() {
            if self.closed[cell] == id {
                continue;
            }
            self.closed[cell] = id;
            if cell == t {
                let mut cells = vec![t];
                let mut c = t;
                while c != s {
                    c = self.parent[c] as usize;
                    cells.push(c);
                }
                cells.reverse();
                return Some(cells);
            }
            let (i, j) = ((cell % nx) as i64, (cell / nx) as i64);
            for (di, dj) in DIRECTIONS {
                let (di, dj) = (i64::from(di), i64::from(dj));
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                    continue;
                }
                let n = b as usize * nx + a as usize;
                if !free(n) || self.closed[n] == id {
                    continue;
                }
                let diagonal = di != 0 && dj != 0;
                if diagonal {
                    // No corner cutting: both cells beside the diagonal usable.
                    let side1 = j as usize * nx + a as usize;
                    let side2 = b as usize * nx + i as usize;
                    if !free(side1) || !free(side2) {
                        continue;
                    }
                }
                let step = if diagonal { res * SQRT_2 } else { res };
                let ng = g + if near[n] { step * near_cost } else { step };
                if self.stamp[n] != id || ng < self.g[n] {
                    self.stamp[n] = id;
                    self.g[n] = ng;
                    self.parent[n] = cell as u32;
                    self.heap.push(Open {
                        f: ng + h(n),
                        g: ng,
                        node: n,
                    });
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_finds_shortest_octile_paths_without_cutting_corners() {
        // 5 x 5 cells, a blocked cell at (2, 2) on the diagonal from (0, 0) to (4, 4): the
        // path goes round it, never past its corners, as short as a brute force finds.
        let (nx, ny) = (5, 5);
        let mut blocked = vec![false; nx * ny];
        blocked[2 * nx + 2] = true;
        let mut s = CellSearch::new(nx * ny);
        let none = vec![false; nx * ny];
        let cells = s
            .run(&blocked, &none, 1.0, (nx, ny), 0, 4 * nx + 4, 1.0)
            .unwrap();
        assert_eq!(cells.first(), Some(&0));
        assert_eq!(cells.last(), Some(&(4 * nx + 4)));
        assert!(!cells.contains(&(2 * nx + 2)));
        let mut len = 0.0;
        for w in cells.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (di, dj) = ((a % nx).abs_diff(b % nx), (a / nx).abs_diff(b / nx));
            assert!(di <= 1 && dj <= 1);
            if di == 1 && dj == 1 {
                // Never past a blocked corner.
                assert!(!blocked[(a / nx) * nx + b % nx] && !blocked[(b / nx) * nx + a % nx]);
                len += SQRT_2;
            } else {
                len += 1.0;
            }
        }
        assert!((len - brute_force(&blocked, nx, ny)).abs() < 1e-9, "{len}");
        // Walled off: no path.
        let mut wall = vec![false; nx * ny];
        for j in 0..ny {
            wall[j * nx + 2] = true;
        }
        assert!(s.run(&wall, &none, 1.0, (nx, ny), 0, 4, 1.0).is_none());
    }

    #[test]
    fn near_cells_are_avoided_where_a_detour_is_cheaper_and_crossed_where_not() {
        // A row of 9 cells x 3: the middle row is the straight way from (0, 1) to (8, 1).
        let (nx, ny) = (9, 3);
        let blocked = vec![false; nx * ny];
        let mut near = vec![false; nx * ny];
        for i in 2..7 {
            near[nx + i] = true;
        }
        let mut s = CellSearch::new(nx * ny);
        let (from, to) = (nx, nx + 8);
        // Dear near cells: round them by the top or bottom row.
        let cells = s
            .run(&blocked, &near, 3.0, (nx, ny), from, to, 1.0)
            .unwrap();
        assert!(cells.iter().all(|&c| !near[c]), "{cells:?}");
        // Cheap ones (a factor of 1): straight through.
        let cells = s
            .run(&blocked, &near, 1.0, (nx, ny), from, to, 1.0)
            .unwrap();
        assert_eq!(cells, (nx..nx + 9).collect::<Vec<_>>());
        // The other rows blocked: through the near cells whatever they cost.
        let mut walls = vec![true; nx * ny];
        for i in 0..nx {
            walls[nx + i] = false;
        }
        let cells = s.run(&walls, &near, 10.0, (nx, ny), from, to, 1.0).unwrap();
        assert_eq!(cells.len(), 9);
    }

    /// Bellman-Ford over the same moves: the shortest length from cell 0 to the last.
    fn brute_force(blocked: &[bool], nx: usize, ny: usize) -> f64 {
        let n = nx * ny;
        let mut d = vec![f64::INFINITY; n];
        d[0] = 0.0;
        for _ in 0..n {
            for c in 0..n {
                if blocked[c] || !d[c].is_finite() {
                    continue;
                }
                let (i, j) = ((c % nx) as i64, (c / nx) as i64);
                for di in -1i64..=1 {
                    for dj in -1i64..=1 {
                        let (a, b) = (i + di, j + dj);
                        if (di, dj) == (0, 0) || a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64
                        {
                            continue;
                        }
                        let m = b as usize * nx + a as usize;
                        if blocked[m] {
                            continue;
                        }
                        let diag = di != 0 && dj != 0;
                        if diag
                            && (blocked[j as usize * nx + a as usize]
                                || blocked[b as usize * nx + i as usize])
                        {
                            continue;
                        }
                        let w = if diag { SQRT_2 } else { 1.0 };
                        d[m] = d[m].min(d[c] + w);
                    }
                }
            }
        }
        d[n - 1]
    }
}
