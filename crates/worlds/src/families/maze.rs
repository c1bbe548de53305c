//! `maze`: corridors on a grid of cells, carved as a perfect maze.
//!
//! The world holds `nx = floor((W + t) / (c + t))` cells across and `ny` likewise up
//! (`c` = `corridor_width`, `t` = `wall_thickness`); the cells are then stretched evenly
//! to fill the world, so a corridor is at least `c` wide, and the outer cells lie against
//! the border (the border is the maze's outer wall). Every wall between two cells starts
//! closed; randomised depth-first search (`dfs`, from a random cell) or randomised
//! Kruskal (`kruskal`) opens exactly enough of them to join all cells by one way each;
//! then each wall still closed is opened with probability `loops`. A closed wall covers
//! its cell side and the two `t x t` junction squares at its ends, so walls meeting at a
//! junction leave no gap; consecutive closed walls on one grid line are one obstacle.

use rand::seq::SliceRandom;
use rand::Rng;
use rlpath_core::FieldError;
use rlpath_map::Rect;

use crate::checks::{above, within};
use crate::layout::{DisjointSets, Failure, Layout};
use crate::spec::{FamilySpec, MazeAlgorithm, MAZE_CORRIDOR_WIDTH, MAZE_LOOPS};

/// The most cells a maze may have.
pub const MAX_CELLS: usize = 10_000;

/// Cells across and up for a world of `w x h`.
fn cells(w: f64, h: f64, c: f64, t: f64) -> (usize, usize) {
    let n = |len: f64| ((len + t) / (c + t)).floor().max(0.0) as usize;
    (n(w), n(h))
}

pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    let c = spec.corridor_width.unwrap_or(MAZE_CORRIDOR_WIDTH);
    let t = spec.wall_thickness_or_default();
    let side = spec.width.min(spec.height);
    above("maps.wall_thickness", t, 0.0, side / 4.0)?;
    above("maps.corridor_width", c, 0.0, side)?;
    if c <= 2.0 * spec.robot_radius {
        return Err(FieldError::new(
            "maps.corridor_width",
            format!(
                "must be wider than the robot (2 x robot_radius = {}), found {c}",
                2.0 * spec.robot_radius
            ),
        ));
    }
    within("maps.loops", spec.loops.unwrap_or(MAZE_LOOPS), 0.0, 1.0)?;
    let (nx, ny) = cells(spec.width, spec.height, c, t);
    if nx * ny < 2 {
        return Err(FieldError::new(
            "maps.corridor_width",
            format!(
                "{c} with wall_thickness {t} leaves room for {nx} x {ny} cells in the {} x {} \
                 world: a maze needs at least two; use narrower corridors or thinner walls",
                spec.width, spec.height
            ),
        ));
    }
    if nx * ny > MAX_CELLS {
        return Err(FieldError::new(
            "maps.corridor_width",
            format!("{c} gives {nx} x {ny} cells, more than {MAX_CELLS}: use wider corridors"),
        ));
    }
    Ok(())
}

/// Which walls stay closed: `v[i][j]` between cells `(i, j)` and `(i + 1, j)`, `h[i][j]`
/// between `(i, j)` and `(i, j + 1)`.
struct Walls {
    v: Vec<Vec<bool>>,
    h: Vec<Vec<bool>>,
}

impl Walls {
    fn closed(nx: usize, ny: usize) -> Self {
        Walls {
            v: vec![vec![true; ny]; nx.saturating_sub(1)],
            h: vec![vec![true; ny.saturating_sub(1)]; nx],
        }
    }

    /// Opens the wall between neighbouring cells `a` and `b`.
    fn open(&mut self, a: (usize, usize), b: (usize, usize)) {
        if a.1 == b.1 {
            self.v[a.0.min(b.0)][a.1] = false;
        } else {
            self.h[a.0][a.1.min(b.1)] = false;
        }
    }
}

fn neighbours(c: (usize, usize), nx: usize, ny: usize) -> Vec<(usize, usize)> {
    let (i, j) = c;
    let mut out = Vec::with_capacity(4);
    if i > 0 {
        out.push((i - 1, j));
    }
    if i + 1 < nx {
        out.push((i + 1, j));
    }
    if j > 0 {
        out.push((i, j - 1));
    }
    if j + 1 < ny {
        out.push((i, j + 1));
    }
    out
}

fn carve_dfs<R: Rng + ?Sized>(rng: &mut R, walls: &mut Walls, nx: usize, ny: usize) {
    let mut seen = vec![vec![false; ny]; nx];
    let start = (rng.random_range(0..nx), rng.random_range(0..ny));
    seen[start.0][start.1] = true;
    let mut stack = vec![start];
    while let Some(&c) = stack.last() {
        let open: Vec<_> = neighbours(c, nx, ny)
            .into_iter()
            .filter(|n| !seen[n.0][n.1])
            .collect();
        if open.is_empty() {
            stack.pop();
            continue;
        }
        let n = open[rng.random_range(0..open.len())];
        walls.open(c, n);
        seen[n.0][n.1] = true;
        stack.push(n);
    }
}

fn carve_kruskal<R: Rng + ?Sized>(rng: &mut R, walls: &mut Walls, nx: usize, ny: usize) {
    let mut all = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            if i + 1 < nx {
                all.push(((i, j), (i + 1, j)));
            }
            if j + 1 < ny {
                all.push(((i, j), (i, j + 1)));
            }
        }
    }
    all.shuffle(rng);
    let mut sets = DisjointSets::new(nx * ny);
    for (a, b) in all {
        if sets.join(a.0 * ny + a.1, b.0 * ny + b.1) {
            walls.open(a, b);
        }
    }
}

/// Runs of consecutive `true` in `closed`, as inclusive index pairs.
fn runs(closed: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, &c) in closed.iter().enumerate() {
        match (c, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((s, k - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, closed.len() - 1));
    }
    out
}

pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    let c = spec.corridor_width.unwrap_or(MAZE_CORRIDOR_WIDTH);
    let t = spec.wall_thickness_or_default();
    let (w, h) = (spec.width, spec.height);
    let (nx, ny) = cells(w, h, c, t);
    let mut walls = Walls::closed(nx, ny);
    match spec.algorithm.unwrap_or(MazeAlgorithm::Dfs) {
        MazeAlgorithm::Dfs => carve_dfs(rng, &mut walls, nx, ny),
        MazeAlgorithm::Kruskal => carve_kruskal(rng, &mut walls, nx, ny),
    }
    let loops = spec.loops.unwrap_or(MAZE_LOOPS);
    if loops > 0.0 {
        for wall in walls.v.iter_mut().chain(walls.h.iter_mut()).flatten() {
            if *wall && rng.random_bool(loops) {
                *wall = false;
            }
        }
    }
    // Cell k spans [k (cw + t), k (cw + t) + cw] across, likewise up.
    let cw = (w - (nx as f64 - 1.0) * t) / nx as f64;
    let ch = (h - (ny as f64 - 1.0) * t) / ny as f64;
    let x0 = |i: usize| i as f64 * (cw + t);
    let y0 = |j: usize| j as f64 * (ch + t);
    let mut obstacles = Vec::new();
    for (i, line) in walls.v.iter().enumerate() {
        for (a, b) in runs(line) {
            let lo = (y0(a) - t).max(0.0);
            let hi = (y0(b) + ch + t).min(h);
            obstacles.push(Rect::new(x0(i) + cw, lo, x0(i + 1), hi));
        }
    }
    // Horizontal walls along grid line j: h[i][j] for every i.
    for j in 0..ny.saturating_sub(1) {
        let line: Vec<bool> = (0..nx).map(|i| walls.h[i][j]).collect();
        for (a, b) in runs(&line) {
            let lo = (x0(a) - t).max(0.0);
            let hi = (x0(b) + cw + t).min(w);
            obstacles.push(Rect::new(lo, y0(j) + ch, hi, y0(j + 1)));
        }
    }
    Ok(Layout {
        obstacles,
        pair: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Family;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn open_count(w: &Walls) -> usize {
        w.v.iter().chain(&w.h).flatten().filter(|c| !**c).count()
    }

    #[test]
    fn both_carvers_open_a_spanning_tree() {
        for seed in 0..5 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut w = Walls::closed(6, 4);
            carve_dfs(&mut rng, &mut w, 6, 4);
            assert_eq!(open_count(&w), 6 * 4 - 1);
            let mut w = Walls::closed(6, 4);
            carve_kruskal(&mut rng, &mut w, 6, 4);
            assert_eq!(open_count(&w), 6 * 4 - 1);
        }
    }

    #[test]
    fn runs_merge_consecutive_walls() {
        assert_eq!(runs(&[true, true, false, true]), vec![(0, 1), (3, 3)]);
        assert_eq!(runs(&[false, false]), vec![]);
    }

    #[test]
    fn corridors_narrower_than_the_robot_or_a_one_cell_world_are_refused() {
        let spec = FamilySpec {
            corridor_width: Some(0.5),
            ..FamilySpec::new(Family::Maze)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.corridor_width");
        let spec = FamilySpec {
            width: 10.0,
            height: 10.0,
            corridor_width: Some(9.0),
            ..FamilySpec::new(Family::Maze)
        };
        let e = validate(&spec).unwrap_err();
        assert!(e.reason.contains("1 x 1 cells"), "{e}");
    }
}
