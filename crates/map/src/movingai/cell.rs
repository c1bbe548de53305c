//! [`Cell`] and [`CellRect`]: places on a MovingAI grid, in its coordinates.

/// A cell of a grid in MovingAI's coordinates: `x` the column from the left, `y` the row
/// from the top (both from 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    pub x: usize,
    pub y: usize,
}

impl Cell {
    pub const fn new(x: usize, y: usize) -> Self {
        Self { x, y }
    }
}

/// A rectangle of cells: columns `x .. x + width`, rows `y .. y + height` (rows from the
/// top, as in the file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    pub x: usize,
    pub y: usize,
    pub width: usize,
    pub height: usize,
}

impl CellRect {
    /// `cell` lies in the rectangle.
    pub fn contains(&self, cell: Cell) -> bool {
        let within = |v: usize, lo: usize, len: usize| v >= lo && v - lo < len;
        within(cell.x, self.x, self.width) && within(cell.y, self.y, self.height)
    }
}
