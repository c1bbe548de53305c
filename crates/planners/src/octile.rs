//! [`OctileSearch`]: shortest paths on a MovingAI grid exactly as the benchmarks define the
//! optimum.
//!
//! Nodes are the passable cells (at their centres, one cell apart); moves go to the 8
//! neighbours, a straight step costs 1 and a diagonal step sqrt(2), and a diagonal step is
//! not allowed when either of the two cells beside it (orthogonally adjacent to both
//! ends) is blocked: no corner cutting. This is the rule the `.scen` files' optimal
//! lengths were computed with (Sturtevant 2012).
//!
//! Two searches give the same optimum:
//!
//! - [`OctileSearch::shortest_astar`]: plain A* over the cells, the reference.
//! - [`OctileSearch::shortest`]: jump point search (Harabor & Grastien 2011), in its form
//!   without corner cutting (Harabor & Grastien 2014): A* over the same graph that prunes
//!   every neighbour a path through the parent reaches at least as cheaply, and jumps
//!   along straight and diagonal lines to the next cell where that pruning stops (a
//!   forced neighbour, the goal). Successors are pruned only where some other shortest
//!   path stays, so the length is the optimum; on the large game maps it expands tens of
//!   times fewer nodes.
//!
//! A path's cost is kept as two integers, its straight and its diagonal steps, and
//! compared as `straight + diagonal * sqrt(2)` (different counts never give the same
//! length, sqrt(2) being irrational; at the sizes of real maps two lengths differ by far
//! more than rounding). The heuristic is the octile distance, which is consistent, so the
//! first time the goal leaves the open list its cost is optimal. The open list is a binary
//! heap over flat per-cell arrays (the grid padded with a blocked border, so no move needs
//! a bounds test) that a search reuses: a generation stamp marks what the current query has
//! touched, so many queries on one grid allocate nothing after the first.

use rlpath_map::movingai::{Cell, GridMap};
use std::collections::BinaryHeap;

use crate::cost::Open;
use std::f64::consts::SQRT_2;

/// A shortest grid path: its length, its step counts and its cells.
#[derive(Clone, Debug, PartialEq)]
pub struct OctilePath {
    /// `straight + diagonal * sqrt(2)`.
    pub length: f64,
    /// Straight (unit) steps.
    pub straight: u64,
    /// Diagonal (sqrt(2)) steps.
    pub diagonal: u64,
    /// Every cell from start to goal, both included, each a step from the one before.
    pub cells: Vec<Cell>,
    /// Informational: how many nodes the search expanded.
    pub expanded: usize,
}

/// The 8 directions (dx, dy), straight ones first.
pub(crate) const DIRECTIONS: [(i8, i8); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

fn cost((straight, diagonal): (u64, u64)) -> f64 {
    straight as f64 + diagonal as f64 * SQRT_2
}

/// The octile distance between two cells: the cost of the shortest path on an empty grid.
pub fn octile_distance(a: Cell, b: Cell) -> f64 {
    let dx = a.x.abs_diff(b.x) as u64;
    let dy = a.y.abs_diff(b.y) as u64;
    cost((dx.max(dy) - dx.min(dy), dx.min(dy)))
}

/// Shortest paths on one grid, reusable for many queries. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct OctileSearch<'g> {
    grid: &'g GridMap,
    /// The padded width: a row of the arrays below is `width + 2` cells.
    pitch: usize,
    /// Per padded cell: passable (the border never is).
    passable: Vec<bool>,
    /// Per padded cell: the generation that last touched it, its best (straight,
    /// diagonal) steps, its parent, the direction it was reached in, whether it is closed.
    stamp: Vec<u32>,
    steps: Vec<(u64, u64)>,
    parent: Vec<usize>,
    came: Vec<(i8, i8)>,
    closed: Vec<bool>,
    generation: u32,
    heap: BinaryHeap<Open>,
}

impl<'g> OctileSearch<'g> {
    /// A search over `grid` (its arrays are allocated once, here).
    pub fn new(grid: &'g GridMap) -> Self {
        let pitch = grid.width() + 2;
        let n = pitch * (grid.height() + 2);
        let mut passable = vec![false; n];
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                passable[(y + 1) * pitch + x + 1] = grid.passable(Cell::new(x, y));
            }
        }
        Self {
            grid,
            pitch,
            passable,
            stamp: vec![0; n],
            steps: vec![(0, 0); n],
            parent: vec![0; n],
            came: vec![(0, 0); n],
            closed: vec![false; n],
            generation: 0,
            heap: BinaryHeap::new(),
        }
    }

    /// The shortest path from `start` to `goal` by jump point search, `None` when either
    /// is not a passable cell of the grid or no path joins them.
    pub fn shortest(&mut self, start: Cell, goal: Cell) -> Option<OctilePath> {
        self.search(start, goal, true)
    }

    /// The shortest path from `start` to `goal` by plain A* over the cells (the
    /// reference [`OctileSearch::shortest`] is checked against).
    pub fn shortest_astar(&mut self, start: Cell, goal: Cell) -> Option<OctilePath> {
        self.search(start, goal, false)
    }

    fn node(&self, c: Cell) -> Option<usize> {
        if !(c.x < self.grid.width() && c.y < self.grid.height()) {
            return None;
        }
        let i = (c.y + 1) * self.pitch + c.x + 1;
        self.passable[i].then_some(i)
    }

    fn cell(&self, i: usize) -> Cell {
        Cell::new(i % self.pitch - 1, i / self.pitch - 1)
    }

    /// The index offset of one step in direction `(dx, dy)`.
    fn offset(&self, (dx, dy): (i8, i8)) -> isize {
        dy as isize * self.pitch as isize + dx as isize
    }

    fn step(&self, i: usize, d: (i8, i8)) -> usize {
        i.wrapping_add_signed(self.offset(d))
    }

    /// The step from `i` in direction `d` is allowed: onto a passable cell and, if
    /// diagonal, with both cells beside it passable.
    fn can_step(&self, i: usize, d: (i8, i8)) -> bool {
        let p = &self.passable;
        p[self.step(i, d)]
            && (d.0 == 0 || d.1 == 0 || p[self.step(i, (d.0, 0))] && p[self.step(i, (0, d.1))])
    }

    fn search(&mut self, start: Cell, goal: Cell, jump: bool) -> Option<OctilePath> {
        let s = self.node(start)?;
        let t = self.node(goal)?;
        self.next_generation();
        self.heap.clear();
        self.touch(s, (0, 0), s, (0, 0));
        self.heap.push(Open {
            f: octile_distance(start, goal),
            g: 0.0,
            node: s,
        });
        let mut expanded = 0;
        let mut succ = Vec::with_capacity(8);
        while let Some(Open { g, node: i, .. }) = self.heap.pop() {
            if self.closed[i] || g > cost(self.steps[i]) {
                continue;
            }
            self.closed[i] = true;
            expanded += 1;
            if i == t {
                return Some(self.path(s, t, expanded));
            }
            succ.clear();
            if jump {
                for d in self.directions(i) {
                    if let Some((j, k)) = self.jump(i, d, t) {
                        succ.push((j, k, d));
                    }
                }
            } else {
                for d in DIRECTIONS {
                    if self.can_step(i, d) {
                        succ.push((self.step(i, d), 1, d));
                    }
                }
            }
            let here = self.steps[i];
            for &(j, k, d) in &succ {
                let steps = if d.0 != 0 && d.1 != 0 {
                    (here.0, here.1 + k)
                } else {
                    (here.0 + k, here.1)
                };
                let g = cost(steps);
                if self.stamp[j] == self.generation && (self.closed[j] || g >= cost(self.steps[j]))
                {
                    continue;
                }
                self.touch(j, steps, i, d);
                self.heap.push(Open {
                    f: g + octile_distance(self.cell(j), goal),
                    g,
                    node: j,
                });
            }
        }
        None
    }

    /// The directions jump point search follows from node `i`: all 8 from the start; the
    /// two straight parts and the diagonal itself after a diagonal step; after a straight
    /// step, straight on, and sideways (straight and diagonal forward) on each side where
    /// the cell beside `i` is passable but the one beside its predecessor blocked (a
    /// forced neighbour: no path through the predecessor reaches it as cheaply).
    fn directions(&self, i: usize) -> Vec<(i8, i8)> {
        let (dx, dy) = self.came[i];
        let p = &self.passable;
        match (dx, dy) {
            (0, 0) => DIRECTIONS.to_vec(),
            (0, _) | (_, 0) => {
                let mut out = vec![(dx, dy)];
                for side in [1i8, -1] {
                    let across = if dx == 0 { (side, 0) } else { (0, side) };
                    let behind = (across.0 - dx, across.1 - dy);
                    if p[self.step(i, across)] && !p[self.step(i, behind)] {
                        out.push(across);
                        out.push((across.0 + dx, across.1 + dy));
                    }
                }
                out
            }
            _ => vec![(dx, 0), (0, dy), (dx, dy)],
        }
    }

    /// From node `i` in direction `d`: the next jump point (the goal, a cell with a forced
    /// neighbour, or, going diagonally, a cell from which a straight jump finds one) and
    /// how many steps away it is; `None` when the line ends at a wall first.
    fn jump(&self, i: usize, d: (i8, i8), goal: usize) -> Option<(usize, u64)> {
        let pitch = self.pitch as isize;
        if d.0 == 0 || d.1 == 0 {
            let side = if d.0 == 0 { 1 } else { pitch };
            return self.jump_straight(i, self.offset(d), side, goal);
        }
        let (ox, oy) = (d.0 as isize, d.1 as isize * pitch);
        let p = &self.passable;
        let at = |c: usize, o: isize| c.wrapping_add_signed(o);
        let mut c = i;
        let mut k = 0;
        loop {
            if !(p[at(c, ox)] && p[at(c, oy)] && p[at(c, ox + oy)]) {
                return None;
            }
            c = at(c, ox + oy);
            k += 1;
            if c == goal
                || self.jump_straight(c, ox, pitch, goal).is_some()
                || self.jump_straight(c, oy, 1, goal).is_some()
            {
                return Some((c, k));
            }
        }
    }

    /// [`OctileSearch::jump`] along a straight line: steps of index offset `step`, the
    /// cells beside the line `side` away. Stops at the goal or at a cell beside which one
    /// side is passable but blocked beside its predecessor (a forced neighbour).
    fn jump_straight(
        &self,
        i: usize,
        step: isize,
        side: isize,
        goal: usize,
    ) -> Option<(usize, u64)> {
        let p = &self.passable;
        let at = |c: usize, o: isize| c.wrapping_add_signed(o);
        let mut c = i;
        let mut k = 0;
        loop {
            let next = at(c, step);
            if !p[next] {
                return None;
            }
            c = next;
            k += 1;
            if c == goal
                || p[at(c, side)] && !p[at(c, side - step)]
                || p[at(c, -side)] && !p[at(c, -side - step)]
            {
                return Some((c, k));
            }
        }
    }

    /// Starts a new query: cells stamped with an older generation count as untouched.
    fn next_generation(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
    }

    fn touch(&mut self, i: usize, steps: (u64, u64), parent: usize, came: (i8, i8)) {
        if self.stamp[i] != self.generation {
            self.stamp[i] = self.generation;
            self.closed[i] = false;
        }
        self.steps[i] = steps;
        self.parent[i] = parent;
        self.came[i] = came;
    }

    /// The path to `t`, every cell of it (jump points are joined by straight or diagonal
    /// lines).
    fn path(&self, s: usize, t: usize, expanded: usize) -> OctilePath {
        let mut cells = vec![self.cell(t)];
        let mut i = t;
        while i != s {
            let p = self.parent[i];
            let d = self.came[i];
            let back = (-d.0, -d.1);
            let mut c = i;
            while c != p {
                c = self.step(c, back);
                cells.push(self.cell(c));
            }
            i = p;
        }
        cells.reverse();
        let (straight, diagonal) = self.steps[t];
        OctilePath {
            length: cost((straight, diagonal)),
            straight,
            diagonal,
            cells,
            expanded,
        }
    }
}

/// The shortest grid path from `start` to `goal` ([`OctileSearch::shortest`] of a new
/// search; use one [`OctileSearch`] for many queries on one grid).
pub fn octile_shortest_path(grid: &GridMap, start: Cell, goal: Cell) -> Option<OctilePath> {
    OctileSearch::new(grid).shortest(start, goal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn grid(rows: &[&str]) -> GridMap {
        let (w, h) = (rows[0].len(), rows.len());
        GridMap::from_fn("t", w, h, |c| rows[c.y].as_bytes()[c.x] == b'.')
    }

    /// Both searches, checked to agree on the steps; the path's cells are a walk of legal
    /// moves whose steps add up to its length.
    fn both(g: &GridMap, a: Cell, b: Cell) -> Option<OctilePath> {
        let mut s = OctileSearch::new(g);
        let jps = s.shortest(a, b);
        let astar = s.shortest_astar(a, b);
        let steps = |p: &Option<OctilePath>| p.as_ref().map(|p| (p.straight, p.diagonal));
        assert_eq!(steps(&jps), steps(&astar), "{a:?} -> {b:?}");
        for p in jps.iter().chain(astar.iter()) {
            assert_eq!(p.cells.first(), Some(&a));
            assert_eq!(p.cells.last(), Some(&b));
            let (mut straight, mut diagonal) = (0, 0);
            for w in p.cells.windows(2) {
                let (dx, dy) = (w[0].x.abs_diff(w[1].x), w[0].y.abs_diff(w[1].y));
                assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "{:?}", p.cells);
                assert!(g.passable(w[1]));
                if dx + dy == 2 {
                    let beside = [Cell::new(w[1].x, w[0].y), Cell::new(w[0].x, w[1].y)];
                    assert!(beside.iter().all(|&c| g.passable(c)), "corner cut");
                    diagonal += 1;
                } else {
                    straight += 1;
                }
            }
            assert_eq!((straight, diagonal), (p.straight, p.diagonal));
        }
        jps
    }

    #[test]
    fn empty_grid_is_the_octile_distance() {
        let g = grid(&["......", "......", "......"]);
        let p = both(&g, Cell::new(0, 0), Cell::new(5, 2)).unwrap();
        assert_eq!((p.straight, p.diagonal), (3, 2));
        assert!((p.length - (3.0 + 2.0 * SQRT_2)).abs() < 1e-12);
        assert_eq!(p.cells.len(), 6);
        assert_eq!(p.length, octile_distance(Cell::new(0, 0), Cell::new(5, 2)));
    }

    #[test]
    fn no_corner_cutting() {
        // The diagonal (0,0) -> (1,1) would pass the blocked (1,0): two straight steps.
        let g = grid(&[".@", ".."]);
        let p = both(&g, Cell::new(0, 0), Cell::new(1, 1)).unwrap();
        assert_eq!((p.straight, p.diagonal), (2, 0));
        // Diagonally touching blocked cells close the gap between them.
        let g = grid(&[".@", "@."]);
        assert!(both(&g, Cell::new(0, 0), Cell::new(1, 1)).is_none());
    }

    #[test]
    fn a_wall_is_walked_around() {
        let g = grid(&["...", ".@.", ".@.", "..."]);
        let p = both(&g, Cell::new(0, 1), Cell::new(2, 2)).unwrap();
        // Round the top, (0,1) (0,0) (1,0) (2,0) (2,1) (2,2), or the bottom: 5 straight
        // steps either way, every diagonal being beside the wall.
        assert_eq!((p.straight, p.diagonal), (5, 0));
    }

    #[test]
    fn blocked_or_outside_ends_have_no_path_and_reuse_works() {
        let g = grid(&["..", ".@"]);
        let mut s = OctileSearch::new(&g);
        assert!(s.shortest(Cell::new(0, 0), Cell::new(1, 1)).is_none());
        assert!(s.shortest(Cell::new(0, 0), Cell::new(5, 0)).is_none());
        assert!(s.shortest_astar(Cell::new(2, 0), Cell::new(0, 0)).is_none());
        let a = s.shortest(Cell::new(0, 1), Cell::new(1, 0)).unwrap();
        let b = s.shortest(Cell::new(0, 1), Cell::new(1, 0)).unwrap();
        assert_eq!(a, b);
        assert_eq!((a.straight, a.diagonal), (2, 0));
        let same = s.shortest(Cell::new(0, 0), Cell::new(0, 0)).unwrap();
        assert_eq!((same.length, same.cells.len()), (0.0, 1));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Jump point search finds the plain A* optimum on random grids.
        #[test]
        fn jump_point_search_matches_astar(
            w in 1usize..14,
            h in 1usize..14,
            density in 0.0f64..0.45,
            seed in any::<u64>(),
        ) {
            let bits = |i: usize| {
                let z = seed.wrapping_add(i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
                ((z ^ (z >> 29)).wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 11) as f64
                    / (1u64 << 53) as f64
            };
            let g = GridMap::from_fn("p", w, h, |c| bits(c.y * w + c.x) >= density);
            let cells: Vec<Cell> =
                (0..w * h).map(|i| g.cell(i)).filter(|&c| g.passable(c)).collect();
            for (k, &a) in cells.iter().enumerate().step_by(3) {
                for &b in cells.iter().skip(k % 5).step_by(4) {
                    both(&g, a, b);
                }
            }
        }
    }
}
