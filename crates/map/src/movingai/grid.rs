//! [`GridMap`]: a MovingAI `.map` grid, read with every error naming file, line and
//! column, and converted to a PathWorld [`Map`] (see the [module docs](super)).

use std::collections::VecDeque;

use super::cell::{Cell, CellRect};
use super::cover::{greedy_cover, run_cover};

use crate::error::{Error, ErrorKind};
use crate::map::{Map, MapSpec, ObstacleSpec, DEFAULT_GOAL_TOLERANCE};
use crate::math::Point;
use crate::rect::Rect;

/// The robot clearance of a map converted from a grid when none is given: a quarter of a
/// cell, so every one-cell corridor stays open (half a cell wide) and the converted map
/// keeps exactly the grid's connectivity.
pub const GRID_ROBOT_RADIUS: f64 = 0.25;

/// A MovingAI grid: `width` x `height` cells, each a terrain character of the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GridMap {
    name: String,
    width: usize,
    height: usize,
    /// Row-major from the top row, one terrain character per cell.
    cells: Vec<u8>,
}

/// The terrain characters a grid cell may hold, and whether each is passable.
pub(super) fn terrain(c: char) -> Option<bool> {
    match c {
        '.' | 'G' | 'S' => Some(true),
        '@' | 'O' | 'T' | 'W' => Some(false),
        _ => None,
    }
}

impl GridMap {
    /// A grid from its parts; `cells` holds `width * height` terrain characters.
    pub(super) fn from_parts(name: String, width: usize, height: usize, cells: Vec<u8>) -> Self {
        Self {
            name,
            width,
            height,
            cells,
        }
    }

    /// A grid whose cell `c` is passable (`.`) iff `passable(c)`, else blocked (`@`).
    pub fn from_fn(
        name: impl Into<String>,
        width: usize,
        height: usize,
        passable: impl Fn(Cell) -> bool,
    ) -> Self {
        let mut cells = Vec::with_capacity(width.saturating_mul(height));
        for y in 0..height {
            for x in 0..width {
                cells.push(if passable(Cell::new(x, y)) {
                    b'.'
                } else {
                    b'@'
                });
            }
        }
        Self {
            name: name.into(),
            width,
            height,
            cells,
        }
    }

    /// The map's name (a loaded file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// The terrain character of `cell`, `None` outside the grid.
    pub fn terrain(&self, cell: Cell) -> Option<char> {
        self.index(cell).map(|i| char::from(self.cells[i]))
    }

    /// `cell` is inside the grid and passable (`.`, `G` or `S`).
    pub fn passable(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| {
            let c = self.cells[i];
            c == b'.' || c == b'G' || c == b'S'
        })
    }

    /// How many cells are passable.
    pub fn passable_count(&self) -> usize {
        (0..self.cells.len())
            .filter(|&i| self.passable(self.cell(i)))
            .count()
    }

    /// The row-major index of `cell`, `None` outside the grid.
    pub fn index(&self, cell: Cell) -> Option<usize> {
        (cell.x < self.width && cell.y < self.height).then(|| cell.y * self.width + cell.x)
    }

    /// The cell of a row-major index (which must be below `width * height`).
    pub fn cell(&self, index: usize) -> Cell {
        Cell::new(index % self.width.max(1), index / self.width.max(1))
    }

    /// The world point at the centre of `cell`: `(x + 0.5, height - y - 0.5)` (the world's
    /// y points up, the grid's rows down).
    pub fn centre(&self, cell: Cell) -> Point {
        Point::new(
            cell.x as f64 + 0.5,
            self.height as f64 - cell.y as f64 - 0.5,
        )
    }

    /// The cell whose square `[x, x + 1) x [H - 1 - y, H - y)` holds the world point `p`,
    /// `None` outside the grid (or for a non-finite point).
    pub fn cell_at(&self, p: Point) -> Option<Cell> {
        if !(p.is_finite() && p.x >= 0.0 && p.y >= 0.0) {
            return None;
        }
        let (x, row_up) = (p.x.floor(), p.y.floor());
        if x >= self.width as f64 || row_up >= self.height as f64 {
            return None;
        }
        Some(Cell::new(x as usize, self.height - 1 - row_up as usize))
    }

    /// The world square of a rectangle of cells: `[x, x + w] x [H - y - h, H - y]`.
    pub fn world_rect(&self, r: CellRect) -> Rect {
        let h = self.height as f64;
        let (x, y) = (r.x as f64, r.y as f64);
        Rect::new(x, h - y - r.height as f64, x + r.width as f64, h - y)
    }

    /// The blocked cells as few disjoint rectangles that cover exactly them.
    ///
    /// Four cheap covers are built and the one with fewest rectangles kept (the first of
    /// them on a tie): greedy maximal rectangles (at the first uncovered blocked cell in
    /// reading order, the longest run to the right, then as many rows down as the whole
    /// run allows), the same on the transposed grid, and horizontal runs merged down
    /// consecutive rows with the same column span, and that transposed. The result is in
    /// reading order of the rectangles' top-left cells.
    pub fn blocked_rects(&self) -> Vec<CellRect> {
        let (w, h) = (self.width, self.height);
        let rows = |x: usize, y: usize| !self.passable(Cell::new(x, y));
        let cols = |x: usize, y: usize| !self.passable(Cell::new(y, x));
        let transpose = |rs: Vec<CellRect>| -> Vec<CellRect> {
            let mut rs: Vec<CellRect> = rs
                .into_iter()
                .map(|r| CellRect {
                    x: r.y,
                    y: r.x,
                    width: r.height,
                    height: r.width,
                })
                .collect();
            rs.sort_by_key(|r| (r.y, r.x));
            rs
        };
        let candidates = [
            greedy_cover(w, h, &rows),
            transpose(greedy_cover(h, w, &cols)),
            run_cover(w, h, &rows),
            transpose(run_cover(h, w, &cols)),
        ];
        candidates
            .into_iter()
            .reduce(|best, c| if c.len() < best.len() { c } else { best })
            .unwrap_or_default()
    }

    /// The blocked cells as rectangles that may overlap, such that any two side-by-side
    /// blocked cells lie in one rectangle: the horizontal runs of [`GridMap::blocked_rects`]'s
    /// run cover and the vertical runs of its transpose, together (each rectangle once, in
    /// reading order of their top-left cells).
    ///
    /// This is the cover a map with robot radius 0 needs: the environment forbids only the
    /// open interior of each rectangle, so a move may slide along the seam where two
    /// disjoint rectangles touch; here every seam between blocked cells lies inside one
    /// rectangle. (Two blocked cells that touch only at a corner still leave a gap of
    /// zero width there, which a point robot may pass.)
    pub fn seam_free_rects(&self) -> Vec<CellRect> {
        let (w, h) = (self.width, self.height);
        let rows = |x: usize, y: usize| !self.passable(Cell::new(x, y));
        let cols = |x: usize, y: usize| !self.passable(Cell::new(y, x));
        let mut rects = run_cover(w, h, &rows);
        rects.extend(run_cover(h, w, &cols).into_iter().map(|r| CellRect {
            x: r.y,
            y: r.x,
            width: r.height,
            height: r.width,
        }));
        rects.sort_by_key(|r| (r.y, r.x, r.width, r.height));
        rects.dedup();
        rects
    }

    /// The cell of the largest 4-connected component of passable cells that comes first in
    /// reading order (the component coming first on a tie), and the component's size.
    /// (Moves with diagonals that may not cut corners connect the same cells.)
    pub fn first_of_largest_component(&self) -> Option<(Cell, usize)> {
        let mut seen = vec![false; self.cells.len()];
        let mut best: Option<(Cell, usize)> = None;
        for i in 0..self.cells.len() {
            let cell = self.cell(i);
            if seen[i] || !self.passable(cell) {
                continue;
            }
            let size = self.bfs(cell, &mut seen).len();
            if best.is_none_or(|(_, s)| size > s) {
                best = Some((cell, size));
            }
        }
        best
    }

    /// The cell of `from`'s component farthest from it in 4-connected steps (the first in
    /// reading order on a tie), `None` when `from` is blocked or alone.
    pub fn farthest_from(&self, from: Cell) -> Option<Cell> {
        if !self.passable(from) {
            return None;
        }
        let mut seen = vec![false; self.cells.len()];
        let order = self.bfs(from, &mut seen);
        let far = order.last().map(|&(_, d)| d)?;
        let goal = order
            .iter()
            .filter(|&&(_, d)| d == far)
            .map(|&(i, _)| i)
            .min()?;
        (far > 0).then(|| self.cell(goal))
    }

    /// The default start and goal: the start is the first cell in reading order of the
    /// largest connected component, the goal the cell of that component farthest from it
    /// ([`GridMap::farthest_from`]).
    ///
    /// # Errors
    /// [`ErrorKind::NoStartGoal`] when no component has two cells.
    pub fn default_start_goal(&self) -> Result<(Cell, Cell), Error> {
        let none = || Error::new(ErrorKind::NoStartGoal);
        let (start, _) = self.first_of_largest_component().ok_or_else(none)?;
        let goal = self.farthest_from(start).ok_or_else(none)?;
        Ok((start, goal))
    }

    /// Breadth-first search from a passable cell: every cell reached (row-major index) with
    /// its distance in steps, in the order reached; marks them in `seen`.
    fn bfs(&self, from: Cell, seen: &mut [bool]) -> Vec<(usize, usize)> {
        let mut order = Vec::new();
        let mut queue = VecDeque::new();
        if let Some(i) = self.index(from) {
            seen[i] = true;
            queue.push_back((i, 0));
        }
        while let Some((i, d)) = queue.pop_front() {
            order.push((i, d));
            let c = self.cell(i);
            let around = [
                (c.x.wrapping_sub(1), c.y),
                (c.x + 1, c.y),
                (c.x, c.y.wrapping_sub(1)),
                (c.x, c.y + 1),
            ];
            for (x, y) in around {
                let n = Cell::new(x, y);
                if let Some(j) = self.index(n) {
                    if !seen[j] && self.passable(n) {
                        seen[j] = true;
                        queue.push_back((j, d + 1));
                    }
                }
            }
        }
        order
    }

    /// The map spec of this grid (see the [module docs](super)): world `width x height`,
    /// the blocked cells as [`GridMap::blocked_rects`], start and goal at the centres of
    /// the cells `options` gives or chooses. For robot radius 0 the blocked cells are
    /// [`GridMap::seam_free_rects`] instead.
    ///
    /// # Errors
    /// A start or goal cell outside the grid or blocked (field `start` or `goal`), or
    /// [`ErrorKind::NoStartGoal`].
    pub fn to_spec(&self, options: &GridMapOptions) -> Result<MapSpec, Error> {
        for (field, cell) in [("start", options.start), ("goal", options.goal)] {
            if let Some(cell) = cell {
                self.check_endpoint(cell).map_err(|e| e.with_field(field))?;
            }
        }
        let none = || Error::new(ErrorKind::NoStartGoal);
        let (start, goal) = match (options.start, options.goal) {
            (Some(s), Some(g)) => (s, g),
            (Some(s), None) => (s, self.farthest_from(s).ok_or_else(none)?),
            (None, Some(g)) => (self.farthest_from(g).ok_or_else(none)?, g),
            (None, None) => self.default_start_goal()?,
        };
        let rects = if options.robot_radius == 0.0 {
            self.seam_free_rects()
        } else {
            self.blocked_rects()
        };
        let obstacles = rects
            .into_iter()
            .map(|r| {
                let r = self.world_rect(r);
                ObstacleSpec {
                    min: r.min.to_array(),
                    max: r.max.to_array(),
                }
            })
            .collect();
        Ok(MapSpec {
            name: self.name.clone(),
            width: self.width as f64,
            height: self.height as f64,
            robot_radius: options.robot_radius,
            start: self.centre(start).to_array(),
            goal: self.centre(goal).to_array(),
            goal_tolerance: options.goal_tolerance,
            obstacles,
            movers: Vec::new(),
        })
    }

    /// The validated map of [`GridMap::to_spec`].
    ///
    /// # Errors
    /// [`GridMap::to_spec`]'s and [`Map::new`]'s.
    pub fn to_map(&self, options: &GridMapOptions) -> Result<Map, Error> {
        Map::new(self.to_spec(options)?)
    }

    /// `cell` may be a start or goal: inside the grid and passable.
    ///
    /// # Errors
    /// [`ErrorKind::CellOutOfBounds`] or [`ErrorKind::CellBlocked`].
    pub fn check_endpoint(&self, cell: Cell) -> Result<(), Error> {
        match self.terrain(cell) {
            None => Err(Error::new(ErrorKind::CellOutOfBounds {
                x: cell.x,
                y: cell.y,
                width: self.width,
                height: self.height,
            })),
            Some(found) if !self.passable(cell) => Err(Error::new(ErrorKind::CellBlocked {
                x: cell.x,
                y: cell.y,
                found,
            })),
            Some(_) => Ok(()),
        }
    }
}

/// How a [`GridMap`] becomes a [`Map`]: the robot's clearance, the goal tolerance, and the
/// start and goal cells (`None`: chosen, see [`GridMap::to_spec`] and the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridMapOptions {
    /// Default [`GRID_ROBOT_RADIUS`].
    pub robot_radius: f64,
    /// Default 0.5, as for map files.
    pub goal_tolerance: f64,
    pub start: Option<Cell>,
    pub goal: Option<Cell>,
}

impl Default for GridMapOptions {
    fn default() -> Self {
        Self {
            robot_radius: GRID_ROBOT_RADIUS,
            goal_tolerance: DEFAULT_GOAL_TOLERANCE,
            start: None,
            goal: None,
        }
    }
}
