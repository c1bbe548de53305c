//! MovingAI grid benchmarks (Sturtevant 2012, <https://movingai.com/benchmarks/>): `.map`
//! grids as PathWorld maps, and `.scen` scenario files.
//!
//! # The `.map` format
//!
//! ```text
//! type octile
//! height 4
//! width 6
//! map
//! ......
//! .@@...
//! .@@.T.
//! ......
//! ```
//!
//! Four header lines (`height` and `width` may come in either order), then exactly
//! `height` rows of `width` characters: `.`, `G`, `S` are passable, `@`, `O`, `T`, `W`
//! blocked; nothing else is accepted. LF or CRLF line ends; empty lines after the grid
//! are ignored. Every error names the file, line and column ([`parse_grid_map`]).
//!
//! # Coordinates: a grid as a [`Map`]
//!
//! MovingAI's cell `(x, y)` is column `x` from the left and row `y` from the *top*
//! ([`Cell`]). Each cell is a unit square; PathWorld's y points up, so cell `(x, y)` is
//! the world square `[x, x + 1] x [H - 1 - y, H - y]` and its centre is
//! `(x + 0.5, H - y - 0.5)` ([`GridMap::centre`]; [`GridMap::cell_at`] is the inverse).
//! The world is `W x H`; the blocked cells become few disjoint rectangles that cover
//! exactly them ([`GridMap::blocked_rects`]). The robot's clearance is
//! [`GRID_ROBOT_RADIUS`] (a quarter cell) unless [`GridMapOptions`] says otherwise, the
//! goal tolerance 0.5.
//!
//! With a positive clearance the grown rectangles overlap wherever blocked cells touch,
//! so the free space is exactly the set of points at L-infinity distance at least `r`
//! from every blocked cell, and two cells are joined in it iff they are joined on the
//! grid. With clearance 0 disjoint rectangles would only touch, and the environment's
//! collision test (open interiors only) would let a move slide along the seam between two
//! of them, through a wall; so a map of radius 0 gets the overlapping
//! [`GridMap::seam_free_rects`] instead. Two ways through remain at radius 0, which the
//! grid forbids: where two blocked cells meet only at a corner (a gap of zero width), and
//! along the world's border over blocked cells on it (the border is free to slide along,
//! and a map's obstacles cannot reach below 0). Radius 0 is therefore a lower bound on
//! the grid's geometry, not the same map; any positive radius is exact.
//!
//! # Start and goal
//!
//! A `.map` has none. [`load_movingai_map`] (and [`crate::load_map`] for a `.map` path)
//! takes the **start** at the first cell, in reading order (rows from the top, each left
//! to right), of the largest 4-connected component of passable cells (the first such
//! component on a tie), and the **goal** at the cell of that component farthest from the
//! start in 4-connected steps (the first in reading order on a tie). Diagonal moves that
//! may not cut corners connect the same cells as 4-connected moves. Other cells are given
//! with [`GridMapOptions::start`] / [`GridMapOptions::goal`] (cells; given only one, the
//! other is the cell of its component farthest from it), or any world points with
//! [`Map::with_start_goal`](crate::Map::with_start_goal). A grid with no two connected passable cells is an error
//! ([`ErrorKind::NoStartGoal`](crate::ErrorKind::NoStartGoal)).
//!
//! # The `.scen` format
//!
//! The line `version 1` (or `version 1.0`), then rows of 9 tab-separated fields: bucket,
//! map file name, map width, map height, start x, start y, goal x, goal y, optimal length
//! (cells in MovingAI's coordinates). The optimal length is that of an 8-connected
//! shortest path with straight steps 1 and diagonal steps sqrt(2), no diagonal step
//! beside a blocked cell. The map is found beside the scenario file
//! ([`ScenarioFile::map_path`]); [`load_scenarios`] reads both and checks every row
//! against the map.

mod cell;
mod cover;
mod grid;
mod read;
mod scen;

use std::path::Path;

pub use cell::{Cell, CellRect};
pub use grid::{GridMap, GridMapOptions, GRID_ROBOT_RADIUS};
pub use read::{load_grid_map, parse_grid_map};
pub use scen::{load_scenarios, load_scenarios_with_map, Scenario, ScenarioFile};

use crate::error::Error;
use crate::map::Map;

/// Reads a MovingAI `.map` file as a [`Map`] with the default conversion (see the module
/// docs): clearance [`GRID_ROBOT_RADIUS`], goal tolerance 0.5, the start and goal of
/// [`GridMap::default_start_goal`].
///
/// # Errors
/// Every error of [`load_grid_map`], [`GridMap::to_map`] (naming the file).
pub fn load_movingai_map(path: impl AsRef<Path>) -> Result<Map, Error> {
    load_movingai_map_with(path, &GridMapOptions::default())
}

/// Reads a MovingAI `.map` file as a [`Map`] converted with `options`.
///
/// # Errors
/// Every error of [`load_grid_map`], [`GridMap::to_map`] (naming the file).
pub fn load_movingai_map_with(
    path: impl AsRef<Path>,
    options: &GridMapOptions,
) -> Result<Map, Error> {
    let path = path.as_ref();
    let grid = load_grid_map(path)?;
    let map = grid.to_map(options).map_err(|e| e.or_file(Some(path)))?;
    Ok(map.with_source(path))
}
