//! [`Navigator`]: a trained policy run on any map, from any start to any goal, alone or as
//! the local controller under a global A* plan (`--subgoals astar`).
//!
//! A policy is a run directory, or a policy directory laid out as one (`config.toml`,
//! `map.toml`, `checkpoint.safetensors`): the bundled navigator under `policies/` is one.
//! An episode uses the policy's step and reward settings and its observation; its step
//! limit follows the map when the policy was trained with `max_steps = "auto"`.
//!
//! With subgoals, the policy is not given the goal but a *carrot* on a path to it planned
//! with [`SUBGOAL_MARGIN`] more clearance than the robot needs: the farthest point of the
//! path within `lookahead` of the robot and in its line of sight, at or after the robot's
//! progress along the path, and the goal itself once that is in reach. The path is the
//! exact shortest one (`exact`: the visibility graph) or a grid A* one (`astar`). The
//! episode still ends at the real goal.
//!
//! With the *shield* ([`Control::shield`]), a move the policy chooses that would be
//! blocked is not made: the policy's own exploring actions are drawn instead, up to
//! [`SHIELD_SAMPLES`] of them, and the first free one is taken; when none is free, the
//! chosen move slides along the obstacle (its x or its y part alone), or else is
//! shortened to the free part of it. The map is known (the readings come from it), so
//! this is a check of the move, a safety layer under a learned controller (Alshiekh et
//! al. 2018, "Safe reinforcement learning via shielding"); without it, a deterministic
//! policy whose move is blocked sees the same inputs again and repeats the blocked move
//! until the step limit. The shield also breaks standstills: when the last
//! `STALL_STEPS` (8) positions all lie within `STALL_RADIUS` (1) of the one before them,
//! the policy acts with its exploring (sampled) actions until it moves on, where a greedy
//! policy would dither in front of a narrow door for ever, and the subgoal path (if any)
//! is planned again from where the robot stands, at most once per `STALL_STEPS` steps.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use rlpath_agents::Agent;
use rlpath_env::{Env, GoalEnv, PathWorld};
use rlpath_map::{Map, Point};
use rlpath_planners::{GridAstar, Planner};
use rlpath_train::{RunConfig, SavedRun, Streams};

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
}

impl Subgoals {
    /// The default resolution of the subgoal grid, in world units.
    pub const DEFAULT_RESOLUTION: f64 = 0.25;
    /// How far ahead the carrot is by default, in world units (one step of the paper's
    /// robot: chosen on the families' validation split, BENCHMARKS.md).
    pub const DEFAULT_LOOKAHEAD: f64 = 1.0;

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

    /// `none`, `astar` or `exact` with the default resolution and this `lookahead`.
    ///
    /// # Errors
    /// Another name.
    pub fn parse(name: &str, lookahead: f64) -> Result<Self, String> {
        match name {
            "none" => Ok(Subgoals::None),
            "astar" => Ok(Subgoals::Astar {
                resolution: Self::DEFAULT_RESOLUTION,
                lookahead,
            }),
            "exact" => Ok(Subgoals::Exact { lookahead }),
            other => Err(format!(
                "unknown subgoals `{other}`: expected none, astar or exact"
            )),
        }
    }

    /// `none`, `astar` or `exact`.
    pub fn name(self) -> &'static str {
        match self {
            Subgoals::None => "none",
            Subgoals::Astar { .. } => "astar",
            Subgoals::Exact { .. } => "exact",
        }
    }
}

/// How a policy is run: what it is told of the goal, and whether the shield checks its
/// moves (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    pub subgoals: Subgoals,
    pub shield: bool,
}

impl Control {
    /// The policy alone: the goal itself, no shield.
    pub const PLAIN: Control = Control {
        subgoals: Subgoals::None,
        shield: false,
    };

    pub fn new(subgoals: Subgoals, shield: bool) -> Self {
        Self { subgoals, shield }
    }

    /// The method's name in tables: `navigator`, then `+astar` with subgoals and
    /// `+shield` with the shield.
    pub fn method_name(&self) -> String {
        let mut name = String::from("navigator");
        if self.subgoals != Subgoals::None {
            name.push('+');
            name.push_str(self.subgoals.name());
        }
        if self.shield {
            name.push_str("+shield");
        }
        name
    }
}

/// One navigation episode.
#[derive(Clone, Debug, PartialEq)]
pub struct NavEpisode {
    /// Reached the goal with no blocked move (PATHWORLD.md's success).
    pub success: bool,
    pub reached: bool,
    /// Blocked moves.
    pub collisions: u32,
    pub steps: u32,
    /// The step limit of the episode.
    pub step_limit: u32,
    /// Moves the shield changed (0 without it).
    pub shielded: u32,
    pub path_length: f64,
    /// Every position, from the start.
    pub waypoints: Vec<Point>,
    /// Seconds spent deciding (observation and network; the subgoal search excluded).
    pub decision_seconds: f64,
    /// Seconds of the subgoal search (0 without subgoals).
    pub planning_seconds: f64,
}

impl NavEpisode {
    /// Decisions per second over the episode.
    pub fn decisions_per_second(&self) -> f64 {
        if self.decision_seconds > 0.0 {
            f64::from(self.steps) / self.decision_seconds
        } else {
            0.0
        }
    }
}

/// A trained policy, ready to navigate. See the [module docs](self).
pub struct Navigator {
    dir: PathBuf,
    config: RunConfig,
    agent: Box<dyn Agent>,
    rng: rlpath_agents::AgentRng,
}

/// A standstill under the shield: this many steps ...
const STALL_STEPS: usize = 8;
/// ... all within this distance of where they started.
const STALL_RADIUS: f64 = 1.0;

/// How many of the policy's exploring actions the shield tries for a free move.
pub const SHIELD_SAMPLES: usize = 16;

impl Navigator {
    /// Loads the policy of a run or policy directory.
    ///
    /// # Errors
    /// A missing or damaged `config.toml`, `map.toml` or checkpoint, named.
    pub fn load(dir: &Path) -> Result<Self, ExperimentError> {
        let saved = SavedRun::load(dir, None)?;
        let agent = saved.agent()?;
        let rng = Streams::new(saved.config.seed).act;
        Ok(Self {
            dir: dir.to_path_buf(),
            config: saved.config,
            agent,
            rng,
        })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Whether the policy's inputs carry over to maps it was not trained on (the `ego`
    /// observation); a position observation only means something on maps of its size.
    pub fn is_transferable(&self) -> bool {
        self.config.observation.is_transferable()
    }

    /// One greedy episode on `map` from `start` to `goal`, whose exact shortest path is
    /// `optimal_length` long (for the step limit of `max_steps = "auto"`). The shield's
    /// draws come from a stream seeded by the policy's seed afresh for each episode, so an
    /// episode does not depend on the ones run before it.
    ///
    /// # Errors
    /// A start or goal that is not free; no grid path for the subgoals.
    pub fn run(
        &mut self,
        map: &Arc<Map>,
        start: Point,
        goal: Point,
        optimal_length: f64,
        control: Control,
    ) -> Result<NavEpisode, ExperimentError> {
        let mut env = PathWorld::with_observation(
            map.clone(),
            self.config.env.clone(),
            self.config.observation.clone(),
        )
        .map_err(rlpath_train::TrainError::from)?;
        env.reset_to(start, goal)
            .map_err(rlpath_train::TrainError::from)?;
        let step_limit = self
            .config
            .env
            .max_steps
            .limit(optimal_length, env.max_action());
        env.set_step_limit(step_limit);
        let t_plan = Instant::now();
        // The carrot, its lookahead and the grid's resolution (none: exact paths).
        let mut path = match control.subgoals {
            Subgoals::None => None,
            Subgoals::Astar {
                resolution,
                lookahead,
            } => Some((
                Carrot::new(subgoal_path(map, start, goal, Some(resolution))?),
                lookahead,
                Some(resolution),
            )),
            Subgoals::Exact { lookahead } => Some((
                Carrot::new(subgoal_path(map, start, goal, None)?),
                lookahead,
                None,
            )),
        };
        let mut planning_seconds = t_plan.elapsed().as_secs_f64();
        let mut replanned_at = 0usize;
        let (od, n) = (env.observation_dim(), env.obs_dim());
        let mut obs = vec![0.0f32; n];
        let mut a = vec![0.0f32; env.action_dim()];
        let mut action = vec![0.0f64; env.action_dim()];
        let m = env.max_action();
        let mut waypoints = vec![env.position()];
        let mut decision_seconds = 0.0;
        let mut shielded = 0u32;
        self.rng = Streams::new(self.config.seed).act;
        loop {
            // A standstill: the last STALL_STEPS positions all within STALL_RADIUS of
            // the one before them; the policy's exploring actions then, until it leaves,
            // and a new subgoal path from where it stands (once per STALL_STEPS steps).
            let n = waypoints.len();
            let stalled = control.shield
                && n > STALL_STEPS
                && waypoints[n - STALL_STEPS..]
                    .iter()
                    .all(|p| p.dist(waypoints[n - 1 - STALL_STEPS]) < STALL_RADIUS);
            if let Some((carrot, _, resolution)) = path.as_mut() {
                if stalled && n >= replanned_at + STALL_STEPS {
                    let t_plan = Instant::now();
                    if let Ok(p) = subgoal_path(map, env.position(), goal, *resolution) {
                        *carrot = Carrot::new(p);
                    }
                    planning_seconds += t_plan.elapsed().as_secs_f64();
                    replanned_at = n;
                }
            }
            let t = Instant::now();
            match path.as_mut() {
                None => env.write_obs(&mut obs),
                Some((carrot, lookahead, _)) => {
                    let target = carrot.next(map, env.position(), *lookahead);
                    env.write_observation(&mut obs[..od]);
                    env.write_goal(env.position(), target, &mut obs[od..]);
                }
            }
            self.agent.act(&obs, stalled, &mut self.rng, &mut a);
            for (o, &v) in action.iter_mut().zip(&a) {
                *o = f64::from(v) * m;
            }
            if control.shield && !self.shield_move(&env, &obs, &mut action)? {
                shielded += 1;
            }
            decision_seconds += t.elapsed().as_secs_f64();
            let s = env.step(&action).map_err(rlpath_train::TrainError::from)?;
            if !s.collided {
                waypoints.push(s.achieved);
            }
            if s.done() {
                return Ok(NavEpisode {
                    success: s.terminated && env.collisions() == 0,
                    reached: s.terminated,
                    collisions: env.collisions(),
                    steps: env.steps(),
                    step_limit,
                    shielded,
                    path_length: env.path_length(),
                    waypoints,
                    decision_seconds,
                    planning_seconds,
                });
            }
        }
    }
}

impl Navigator {
    /// The shield's check of `action` (world units) at the robot's place: `true` when its
    /// move is free; otherwise `action` is replaced by a free one (see the
    /// [module docs](self)) and `false` is returned.
    fn shield_move(
        &mut self,
        env: &PathWorld,
        obs: &[f32],
        action: &mut [f64],
    ) -> Result<bool, ExperimentError> {
        let map = env.map().clone();
        let p = env.position();
        let free = |env: &PathWorld, action: &[f64]| -> Result<bool, ExperimentError> {
            let q = env
                .proposed(action)
                .map_err(rlpath_train::TrainError::from)?;
            Ok(map.segment_free(p, q))
        };
        if free(env, action)? {
            return Ok(true);
        }
        let m = env.max_action();
        let mut a = vec![0.0f32; action.len()];
        let mut tried = vec![0.0f64; action.len()];
        for _ in 0..SHIELD_SAMPLES {
            self.agent.act(obs, true, &mut self.rng, &mut a);
            for (o, &v) in tried.iter_mut().zip(&a) {
                *o = f64::from(v) * m;
            }
            if free(env, &tried)? {
                action.copy_from_slice(&tried);
                return Ok(false);
            }
        }
        // Sliding along the obstacle (all of them are axis-aligned): the move's larger
        // component alone, then the other.
        let mut axes = [[action[0], 0.0], [0.0, action[1]]];
        if action[1].abs() > action[0].abs() {
            axes.swap(0, 1);
        }
        for slide in axes {
            if slide != [0.0, 0.0] && free(env, &slide)? {
                action.copy_from_slice(&slide);
                return Ok(false);
            }
        }
        // The free part of the chosen move: the move is free up to some fraction of it
        // and blocked beyond, so halve the interval between the two.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let part: Vec<f64> = action.iter().map(|v| v * mid).collect();
            if free(env, &part)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        for v in action.iter_mut() {
            *v *= lo;
        }
        Ok(false)
    }
}

/// Extra clearance the subgoal path keeps where it can, in world units: carrots on a path
/// that grazes the grown obstacles would lead the policy into their edges, and a wide
/// margin makes detours (0.15 chosen on the families' validation split, BENCHMARKS.md).
pub const SUBGOAL_MARGIN: f64 = 0.15;

/// The path the subgoals follow, start to goal: planned with [`SUBGOAL_MARGIN`] more
/// clearance than the robot's (keeping the start and goal free of it), or with the
/// robot's own clearance where the wider one finds no way; by the exact planner, or by a
/// grid A* of `resolution` (which falls back on the exact planner where a passage is too
/// narrow for the grid's cells).
fn subgoal_path(
    map: &Map,
    start: Point,
    goal: Point,
    resolution: Option<f64>,
) -> Result<Vec<Point>, ExperimentError> {
    let m = map.with_start_goal(start, goal)?;
    let plan = |m: &Map| match resolution {
        Some(r) => GridAstar::new(r).plan(m),
        None => rlpath_planners::exact_shortest_path(m),
    };
    let mut wide = m.spec().clone();
    wide.robot_radius += SUBGOAL_MARGIN;
    if let Ok(w) = Map::new(wide) {
        if let Ok(p) = plan(&w) {
            return Ok(densify(&p.waypoints, 0.25));
        }
    }
    if let Ok(p) = plan(&m) {
        return Ok(densify(&p.waypoints, 0.25));
    }
    let p = rlpath_planners::exact_shortest_path(&m).map_err(|e| {
        ExperimentError::Usage(format!("{}: no path for the subgoals: {e}", map.name()))
    })?;
    Ok(densify(&p.waypoints, 0.25))
}

/// The polyline with points at most `step` apart.
fn densify(points: &[Point], step: f64) -> Vec<Point> {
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
struct Carrot {
    path: Vec<Point>,
    /// The path point the robot has got to (never goes back).
    progress: usize,
}

impl Carrot {
    fn new(path: Vec<Point>) -> Self {
        Self { path, progress: 0 }
    }

    /// The subgoal for a robot at `pos`: the farthest path point from its progress on that
    /// is within `lookahead` and in sight (the nearest path point ahead when none is).
    fn next(&mut self, map: &Map, pos: Point, lookahead: f64) -> Point {
        let Some(&goal) = self.path.last() else {
            return pos;
        };
        // Progress: the nearest path point among the next stretch of the path.
        let window = (self.progress..self.path.len()).take(64);
        let mut best = (f64::INFINITY, self.progress);
        for i in window {
            let d = self.path[i].dist(pos);
            if d < best.0 {
                best = (d, i);
            }
        }
        self.progress = best.1;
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
        assert_eq!(Subgoals::parse("none", 1.0), Ok(Subgoals::None));
        assert_eq!(
            Subgoals::parse("exact", 2.0),
            Ok(Subgoals::Exact { lookahead: 2.0 })
        );
        assert!(Subgoals::parse("rrt", 1.0).unwrap_err().contains("rrt"));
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
        let path = subgoal_path(&map, map.start(), map.goal(), None).unwrap();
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
        let path = subgoal_path(&map, map.start(), map.goal(), Some(0.25)).unwrap();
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
