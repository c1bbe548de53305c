//! The subgoals of [`Navigator::run`](super::Navigator::run): what the policy is told of
//! the goal ([`Subgoals`]), the path the carrots lie on, and the carrot itself.

use rlpath_map::{Map, Point};
use rlpath_planners::{GridAstar, Planner};

use crate::error::ExperimentError;

/// How the policy is told where to go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Subgoals {
    /// The goal itself.
    None,
    /// Carrots on a grid A* path of `resolution` (world units), at most `lookahead` ahead.
    Astar { resolution: f64, lookahead: f64 },
    /// Carrots on the exact shortest path (the visibility graph), at most `lookahead`
    /// ahead.
    Exact { lookahead: f64 },
    /// Carrots `lookahead` ahead on the exact shortest path of the current snapshot,
    /// planned again every step: the static obstacles and every mover's box over the step
    /// (`rlpath_planners::reactive::snapshot`); on a map without movers, the exact path.
    Replan { lookahead: f64 },
    /// Carrots `lookahead` ahead on an A* path through what the robot's own scans have
    /// shown of the map, unseen space taken as free, planned again as the scans close it
    /// (`sensed`: for maps not known in advance; see [`super::sensed`]).
    Sensed { lookahead: f64 },
}

impl Subgoals {
    /// The default resolution of the subgoal grid, in world units.
    pub const DEFAULT_RESOLUTION: f64 = 0.25;
    /// How far ahead the carrot on a path planned in advance (`exact`, `astar`) is by
    /// default, in world units: a step and a quarter of the paper's robot (chosen on the
    /// families' validation split with decisions averaged over the symmetries, among
    /// movers and without; BENCHMARKS.md, "A carrot a step and a quarter ahead").
    pub const DEFAULT_LOOKAHEAD: f64 = 1.25;
    /// The default lookahead of the plans made again as the robot goes (`sensed`,
    /// `replan`): one step. Farther, `sensed` loses success (BENCHMARKS.md, the same
    /// section).
    pub const REPLANNED_LOOKAHEAD: f64 = 1.0;

    /// The default lookahead of the subgoals named `name` (see [`Subgoals::parse`]).
    pub fn default_lookahead(name: &str) -> f64 {
        match name {
            "sensed" | "replan" => Self::REPLANNED_LOOKAHEAD,
            _ => Self::DEFAULT_LOOKAHEAD,
        }
    }

    /// A* subgoals with the defaults.
    pub fn astar() -> Self {
        Subgoals::Astar {
            resolution: Self::DEFAULT_RESOLUTION,
            lookahead: Self::DEFAULT_LOOKAHEAD,
        }
    }

    /// Exact subgoals with the default lookahead.
    pub fn exact() -> Self {
        Subgoals::Exact {
            lookahead: Self::DEFAULT_LOOKAHEAD,
        }
    }

    /// `none`, `astar`, `exact`, `replan` or `sensed`, with the default resolution and this
    /// `lookahead` (none: [`Subgoals::default_lookahead`]).
    ///
    /// # Errors
    /// Another name.
    pub fn parse(name: &str, lookahead: Option<f64>) -> Result<Self, String> {
        let lookahead = lookahead.unwrap_or_else(|| Self::default_lookahead(name));
        match name {
            "none" => Ok(Subgoals::None),
            "astar" => Ok(Subgoals::Astar {
                resolution: Self::DEFAULT_RESOLUTION,
                lookahead,
            }),
            "exact" => Ok(Subgoals::Exact { lookahead }),
            "replan" => Ok(Subgoals::Replan { lookahead }),
            "sensed" => Ok(Subgoals::Sensed { lookahead }),
            other => Err(format!(
                "unknown subgoals `{other}`: expected none, astar, exact, replan or sensed"
            )),
        }
    }

    /// `none`, `astar`, `exact`, `replan` or `sensed`.
    pub fn name(self) -> &'static str {
        match self {
            Subgoals::None => "none",
            Subgoals::Astar { .. } => "astar",
            Subgoals::Exact { .. } => "exact",
            Subgoals::Replan { .. } => "replan",
            Subgoals::Sensed { .. } => "sensed",
        }
    }
}

/// Extra clearance the subgoal path keeps where it can, in world units: carrots on a path
/// that grazes the grown obstacles would lead the policy into their edges, and a wide
/// margin makes detours (0.15 chosen on the families' validation split, BENCHMARKS.md).
pub const SUBGOAL_MARGIN: f64 = 0.15;

/// The margins tried for the subgoal path, widest first: [`SUBGOAL_MARGIN`], then a thin
/// one for passages too narrow for it.
pub const SUBGOAL_MARGINS: [f64; 2] = [SUBGOAL_MARGIN, 0.05];

/// How much longer than the path at the robot's own clearance a path with a margin may
/// be and still be taken, in world units. Round the same obstacles a margin `m` adds
/// about `m` times the path's total turn (0.15 x pi = 0.47 for half a circle); more, and
/// the margin has closed a gap the robot fits through and sends it the long way round
/// (BENCHMARKS.md, "Subgoal paths that keep their way").
pub const SUBGOAL_DETOUR: f64 = 0.6;

/// The shortest step [`clip_to_carrot`] leaves, in world units. A carrot nearer than this
/// (at a corner, where the path beyond it is out of sight) would otherwise hold the robot
/// to steps too short to round the corner before the standstill rule takes over (0.3
/// chosen on the families' validation split, BENCHMARKS.md, "Steps that stop at the
/// carrot").
pub const CARROT_STEP_FLOOR: f64 = 0.3;

/// `action` (a move in world units from `pos`) shortened, in its own direction, to the
/// distance from `pos` to `carrot`, but not below [`CARROT_STEP_FLOOR`]; a shorter move is
/// left as it is. The policy aims at its goal only to within the goal's tolerance, and a
/// carrot on a planned path is not a goal to pass: a full step past a near carrot leaves
/// the path and costs the way back.
pub fn clip_to_carrot(action: &mut [f64], pos: Point, carrot: Point) {
    let reach = pos.dist(carrot).max(CARROT_STEP_FLOOR);
    let len = action.iter().map(|v| v * v).sum::<f64>().sqrt();
    if len > reach {
        let k = reach / len;
        for v in action.iter_mut() {
            *v *= k;
        }
    }
}

/// The path the subgoals follow, start to goal, planned with more clearance than the
/// robot's (keeping the start and goal free of it): the widest of [`SUBGOAL_MARGINS`] that
/// finds a way; or, with `narrow`, the widest whose path is at most [`SUBGOAL_DETOUR`]
/// longer than the path at the robot's own clearance, else that path (through a gap the
/// margins close). `narrow` is for the shield's first plan: the policy may not commit to
/// such a gap, and the shield's standstill rule then plans again without it. Planned by
/// the exact planner, or by a grid A* of `resolution` (which falls back on the exact
/// planner where a passage is too narrow for the grid's cells).
pub(super) fn subgoal_path(
    map: &Map,
    start: Point,
    goal: Point,
    resolution: Option<f64>,
    narrow: bool,
) -> Result<Vec<Point>, ExperimentError> {
    let m = map.with_start_goal(start, goal)?;
    let plan = |m: &Map| match resolution {
        Some(r) => GridAstar::new(r).plan(m),
        None => rlpath_planners::exact_shortest_path(m),
    };
    // The path at the robot's own clearance, planned only when it is needed.
    let tight = std::cell::OnceCell::new();
    let tight = || tight.get_or_init(|| plan(&m).ok());
    for margin in SUBGOAL_MARGINS {
        let mut wide = m.spec().clone();
        wide.robot_radius += margin;
        let Some(w) = Map::new(wide).ok().and_then(|w| plan(&w).ok()) else {
            continue;
        };
        if !narrow
            || tight()
                .as_ref()
                .is_none_or(|t| w.length <= t.length + SUBGOAL_DETOUR)
        {
            return Ok(densify(&w.waypoints, 0.25));
        }
    }
    if let Some(p) = tight() {
        return Ok(densify(&p.waypoints, 0.25));
    }
    let p = rlpath_planners::exact_shortest_path(&m).map_err(|e| {
        ExperimentError::Usage(format!("{}: no path for the subgoals: {e}", map.name()))
    })?;
    Ok(densify(&p.waypoints, 0.25))
}

/// The carrot of [`Subgoals::Replan`] for the robot at `p` at time `t`: `lookahead` along
/// the snapshot's exact shortest path (the goal itself while there is none).
pub(super) fn replan_carrot(map: &Map, p: Point, goal: Point, t: f64, lookahead: f64) -> Point {
    let Some(path) = rlpath_planners::reactive::snapshot_path(map, p, goal, t) else {
        return goal;
    };
    match path.split_first() {
        Some((&first, rest)) => {
            along(first, rest, lookahead).unwrap_or_else(|| path.last().copied().unwrap_or(goal))
        }
        None => goal,
    }
}

/// The point `dist` along the polyline from `start` through `rest`, or `None` when the
/// polyline is shorter.
pub(super) fn along(start: Point, rest: &[Point], dist: f64) -> Option<Point> {
    let mut left = dist;
    let mut at = start;
    for &q in rest {
        let d = at.dist(q);
        if d >= left {
            return Some(at + (q - at) * (left / d));
        }
        left -= d;
        at = q;
    }
    None
}

/// The index of the point of `path` nearest `pos` among the 64 from `from` on (the first
/// of equals): a robot's progress along a path, which never goes back.
pub(super) fn progress_from(path: &[Point], from: usize, pos: Point) -> usize {
    let mut best = (f64::INFINITY, from);
    for (i, q) in path.iter().enumerate().skip(from).take(64) {
        let d = q.dist(pos);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

/// [`progress_from`] among the path points in the robot's line of sight: the nearest of
/// the 64 from `from` on that `map` shows from `pos` (the first of equals), or `from`
/// when none is. A point that is near but behind a wall is not progress: where the path
/// doubles back beyond a wall, the robot pushed off it (by a mover, or the shield) would
/// otherwise skip to the far side and be given a carrot it cannot see.
fn progress_in_sight(map: &Map, path: &[Point], from: usize, pos: Point) -> usize {
    let nearest = progress_from(path, from, pos);
    if map.segment_free(pos, path[nearest]) {
        return nearest;
    }
    let mut best: Option<(f64, usize)> = None;
    for (i, q) in path.iter().enumerate().skip(from).take(64) {
        let d = q.dist(pos);
        if best.is_none_or(|(b, _)| d < b) && map.segment_free(pos, *q) {
            best = Some((d, i));
        }
    }
    best.map_or(from, |(_, i)| i)
}

/// The polyline with points at most `step` apart.
pub(super) fn densify(points: &[Point], step: f64) -> Vec<Point> {
    let mut out = Vec::new();
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        let k = (p.dist(q) / step).ceil().max(1.0) as usize;
        for i in 0..k {
            let t = i as f64 / k as f64;
            out.push(Point::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)));
        }
    }
    if let Some(last) = points.last() {
        out.push(*last);
    }
    out
}

/// Progress along a subgoal path, and the carrot ahead of it.
pub(super) struct Carrot {
    path: Vec<Point>,
    /// The path point the robot has got to (never goes back).
    progress: usize,
}

impl Carrot {
    pub(super) fn new(path: Vec<Point>) -> Self {
        Self { path, progress: 0 }
    }

    /// The subgoal for a robot at `pos`: the farthest path point from its progress on that
    /// is within `lookahead` and in sight (the nearest path point ahead when none is).
    pub(super) fn next(&mut self, map: &Map, pos: Point, lookahead: f64) -> Point {
        let Some(&goal) = self.path.last() else {
            return pos;
        };
        // Progress: the nearest path point in sight among the next stretch of the path.
        self.progress = progress_in_sight(map, &self.path, self.progress, pos);
        let mut carrot = self.path[self.progress];
        for &p in &self.path[self.progress..] {
            if p.dist(pos) > lookahead {
                break;
            }
            if map.segment_free(pos, p) {
                carrot = p;
            }
        }
        if goal.dist(pos) <= lookahead && map.segment_free(pos, goal) {
            goal
        } else {
            carrot
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigate::Control;

    #[test]
    fn a_step_past_the_carrot_stops_at_it_but_not_short_of_the_floor() {
        let p = Point::new(2.0, 3.0);
        // A full step towards (and past) a carrot 0.6 away: cut to 0.6, same direction.
        let mut a = [0.8, 0.6];
        clip_to_carrot(&mut a, p, Point::new(2.36, 3.48));
        assert!((a[0].hypot(a[1]) - 0.6).abs() < 1e-12, "{a:?}");
        assert!((a[1] / a[0] - 0.75).abs() < 1e-12, "{a:?}");
        // A carrot nearer than the floor: the step keeps CARROT_STEP_FLOOR.
        let mut a = [0.0, -1.0];
        clip_to_carrot(&mut a, p, Point::new(2.0, 2.9));
        assert_eq!(a, [0.0, -CARROT_STEP_FLOOR]);
        // A step shorter than the way to the carrot, or none, is left alone.
        for mut a in [[0.3, -0.2], [0.0, 0.0]] {
            let before = a;
            clip_to_carrot(&mut a, p, Point::new(5.0, 3.0));
            assert_eq!(a, before);
        }
    }

    #[test]
    fn progress_does_not_skip_through_a_wall_to_where_the_path_comes_back() {
        // A wall from the bottom up to y = 8; the path goes up its left face, over its top
        // and down its right face. A robot that had got to the top and was pushed back down
        // the left face is nearer the right face's points, through the wall, than the top's.
        let map = rlpath_map::parse_map(
            "width = 10\nheight = 10\nrobot_radius = 0.25\nstart = [4.1, 1]\ngoal = [5.9, 1]\n\
             [[obstacles]]\nmin = [4.5, 0]\nmax = [5.5, 8]\n",
            None,
        )
        .unwrap();
        let corners = [
            Point::new(4.1, 1.0),
            Point::new(4.1, 8.5),
            Point::new(5.9, 8.5),
            Point::new(5.9, 1.0),
        ];
        let path = densify(&corners, 0.25);
        let from = path
            .iter()
            .position(|&q| q == corners[1])
            .expect("the top-left corner");
        let pos = Point::new(4.2, 3.0);
        let blind = progress_from(&path, from, pos);
        assert!(path[blind].x > 5.5, "the nearest point is beyond the wall");
        let seen = progress_in_sight(&map, &path, from, pos);
        assert!(path[seen].x < 4.5, "{:?}", path[seen]);
        assert!(map.segment_free(pos, path[seen]));
        // The carrot stays on the robot's side of the wall too.
        let mut carrot = Carrot::new(path.clone());
        carrot.progress = from;
        let c = carrot.next(&map, pos, 1.0);
        assert!(c.x < 4.5 && map.segment_free(pos, c), "{c:?}");
        // In the open the two agree.
        assert_eq!(
            progress_in_sight(&map, &path, 0, Point::new(3.2, 2.0)),
            progress_from(&path, 0, Point::new(3.2, 2.0))
        );
    }

    #[test]
    fn densified_paths_keep_their_ends_and_spacing() {
        let p = densify(
            &[
                Point::new(0.0, 0.0),
                Point::new(1.0, 0.0),
                Point::new(1.0, 2.0),
            ],
            0.25,
        );
        assert_eq!(p.first(), Some(&Point::new(0.0, 0.0)));
        assert_eq!(p.last(), Some(&Point::new(1.0, 2.0)));
        assert!(p.windows(2).all(|w| w[0].dist(w[1]) <= 0.25 + 1e-12));
        assert_eq!(p.len(), 4 + 8 + 1);
    }

    #[test]
    fn subgoals_and_controls_are_named() {
        assert_eq!(Subgoals::parse("none", Some(1.0)), Ok(Subgoals::None));
        assert_eq!(
            Subgoals::parse("exact", None),
            Ok(Subgoals::Exact { lookahead: 1.25 })
        );
        assert_eq!(
            Subgoals::parse("sensed", None),
            Ok(Subgoals::Sensed { lookahead: 1.0 })
        );
        assert_eq!(Subgoals::parse("astar", None), Ok(Subgoals::astar()));
        assert_eq!(
            Subgoals::parse("exact", Some(2.0)),
            Ok(Subgoals::Exact { lookahead: 2.0 })
        );
        assert!(Subgoals::parse("rrt", None).unwrap_err().contains("rrt"));
        assert_eq!(Control::PLAIN.method_name(), "navigator");
        assert_eq!(
            Control::new(Subgoals::exact(), true).method_name(),
            "navigator+exact+shield"
        );
        assert_eq!(
            Control::new(Subgoals::astar(), false).method_name(),
            "navigator+astar"
        );
    }

    #[test]
    fn exact_subgoals_keep_the_margin_where_there_is_room() {
        // One block between start and goal: the path round it stays SUBGOAL_MARGIN
        // farther from it than the robot needs, and is free for the robot throughout.
        let map = rlpath_map::parse_map(
            "width = 10\nheight = 10\nstart = [1, 5]\ngoal = [9, 5]\n\
             [[obstacles]]\nmin = [4, 3]\nmax = [6, 7]\n",
            None,
        )
        .unwrap();
        let path = subgoal_path(&map, map.start(), map.goal(), None, true).unwrap();
        assert_eq!(path.last(), Some(&map.goal()));
        assert!(path.windows(2).all(|w| map.segment_free(w[0], w[1])));
        let top = path.iter().map(|p| p.y).fold(f64::MIN, f64::max);
        let bottom = path.iter().map(|p| p.y).fold(f64::MAX, f64::min);
        let clear = 7.0 + map.robot_radius() + SUBGOAL_MARGIN;
        let low = 3.0 - map.robot_radius() - SUBGOAL_MARGIN;
        assert!(
            (top - clear).abs() < 1e-9 || (bottom - low).abs() < 1e-9,
            "round the block at the margin: {top} {bottom}"
        );
    }

    /// A 10 x 10 world, a wall across x in [4, 5] with a gap of width `gap` above y = 5
    /// and the way round it above y = 8; start and goal level with the gap.
    fn gap_map(gap: f64) -> Map {
        rlpath_map::parse_map(
            &format!(
                "width = 10\nheight = 10\nrobot_radius = 0.25\nstart = [1, 5.3]\ngoal = [9, 5.3]\n\
                 [[obstacles]]\nmin = [4, 0]\nmax = [5, 5]\n\
                 [[obstacles]]\nmin = [4, {}]\nmax = [5, 8]\n",
                5.0 + gap
            ),
            None,
        )
        .unwrap()
    }

    /// The highest point of `path`.
    fn top(path: &[Point]) -> f64 {
        path.iter().map(|p| p.y).fold(f64::MIN, f64::max)
    }

    /// Every segment of `path` free for a robot `extra` wider than `map`'s.
    fn free_with(map: &Map, path: &[Point], extra: f64) -> bool {
        let mut spec = map.spec().clone();
        spec.robot_radius += extra;
        let m = Map::new(spec).unwrap();
        path.windows(2).all(|w| m.segment_free(w[0], w[1]))
    }

    #[test]
    fn a_margin_that_closes_the_gap_gives_way_to_a_thinner_one() {
        // A gap of 0.7: the robot (0.5 wide) fits, with the thin margin too (0.6), not
        // with SUBGOAL_MARGIN (0.8), whose path goes round the top, far longer. Narrow,
        // the subgoals keep the thin margin through the gap; otherwise the wide one round.
        let map = gap_map(0.7);
        let path = subgoal_path(&map, map.start(), map.goal(), None, true).unwrap();
        assert!(top(&path) < 6.0, "through the gap: {path:?}");
        assert!(
            free_with(&map, &path, SUBGOAL_MARGINS[1] - 1e-9),
            "{path:?}"
        );
        assert!(!free_with(&map, &path, SUBGOAL_MARGIN), "{path:?}");
        let round = subgoal_path(&map, map.start(), map.goal(), None, false).unwrap();
        assert!(top(&round) > 8.0, "{round:?}");
        assert!(free_with(&map, &round, SUBGOAL_MARGIN - 1e-9), "{round:?}");
    }

    #[test]
    fn a_gap_only_the_robot_fits_is_taken_only_when_narrow() {
        // A gap of 0.55: only the robot's own clearance fits. Narrow (the shield's first
        // plan), the subgoals go through it, the way round being far longer; otherwise
        // (no shield, or after a standstill) round the top with a margin.
        let map = gap_map(0.55);
        let narrow = subgoal_path(&map, map.start(), map.goal(), None, true).unwrap();
        assert!(top(&narrow) < 6.0, "through the gap: {narrow:?}");
        assert!(free_with(&map, &narrow, 0.0));
        assert!(!free_with(&map, &narrow, SUBGOAL_MARGINS[1]), "{narrow:?}");
        let wide = subgoal_path(&map, map.start(), map.goal(), None, false).unwrap();
        assert!(top(&wide) > 8.0, "round the wall: {wide:?}");
        assert!(free_with(&map, &wide, SUBGOAL_MARGIN - 1e-9), "{wide:?}");
        // With the grid's paths too.
        let grid = subgoal_path(&map, map.start(), map.goal(), Some(0.25), false).unwrap();
        assert!(top(&grid) > 8.0, "{grid:?}");
    }

    #[test]
    fn a_passage_too_narrow_for_the_grid_still_gets_subgoals() {
        // A wall across x in [4, 5] with a gap whose free band for the robot's centre,
        // y in [5.26, 5.37], holds no grid point at resolution 0.25.
        let map = rlpath_map::parse_map(
            "width = 10\nheight = 10\nstart = [1, 5]\ngoal = [9, 5]\n\
             [[obstacles]]\nmin = [4, 0]\nmax = [5, 5.01]\n\
             [[obstacles]]\nmin = [4, 5.62]\nmax = [5, 10]\n",
            None,
        )
        .unwrap();
        assert!(
            GridAstar::new(0.25).plan(&map).is_err(),
            "the grid misses it"
        );
        let path = subgoal_path(&map, map.start(), map.goal(), Some(0.25), false).unwrap();
        assert_eq!(path.first(), Some(&map.start()));
        assert_eq!(path.last(), Some(&map.goal()));
        assert!(path.windows(2).all(|w| map.segment_free(w[0], w[1])));
    }

    #[test]
    fn the_carrot_moves_ahead_and_never_back() {
        let map = rlpath_map::parse_map(
            "width = 10\nheight = 10\nstart = [1, 1]\ngoal = [9, 1]\n",
            None,
        )
        .unwrap();
        let path = densify(&[Point::new(1.0, 1.0), Point::new(9.0, 1.0)], 0.25);
        let mut c = Carrot::new(path);
        let a = c.next(&map, Point::new(1.0, 1.0), 3.0);
        assert!((a.x - 4.0).abs() < 1e-9, "{a:?}");
        let b = c.next(&map, Point::new(5.0, 1.2), 3.0);
        assert!((b.x - 7.75).abs() < 1e-9, "{b:?}");
        let back = c.next(&map, Point::new(1.0, 1.0), 3.0);
        assert!(back.x >= 5.0, "progress is kept: {back:?}");
        assert_eq!(
            c.next(&map, Point::new(7.0, 1.0), 3.0),
            Point::new(9.0, 1.0)
        );
    }
}
