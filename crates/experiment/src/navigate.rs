//! [`Navigator`]: a trained policy run on any map, from any start to any goal, alone or as
//! the local controller under a global A* plan (`--subgoals astar`).
//!
//! A policy is a run directory, or a policy directory laid out as one (`config.toml`,
//! `map.toml`, `checkpoint.safetensors`): the bundled navigator under `policies/` is one.
//! An episode uses the policy's step and reward settings and its observation; its step
//! limit follows the map when the policy was trained with `max_steps = "auto"`.
//!
//! With subgoals, the policy is not given the goal but a *carrot* on a shortest grid path
//! to it: the farthest point of the path within `lookahead` of the robot and in its line
//! of sight, at or after the robot's progress along the path, and the goal itself once
//! that is in reach. The episode still ends at the real goal.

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
}

impl Subgoals {
    /// The default resolution of the subgoal grid, in world units.
    pub const DEFAULT_RESOLUTION: f64 = 0.25;
    /// How far ahead the carrot is by default, in world units.
    pub const DEFAULT_LOOKAHEAD: f64 = 3.0;

    /// A* subgoals with the defaults.
    pub fn astar() -> Self {
        Subgoals::Astar {
            resolution: Self::DEFAULT_RESOLUTION,
            lookahead: Self::DEFAULT_LOOKAHEAD,
        }
    }

    /// `none` or `astar`.
    pub fn name(self) -> &'static str {
        match self {
            Subgoals::None => "none",
            Subgoals::Astar { .. } => "astar",
        }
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
    /// `optimal_length` long (for the step limit of `max_steps = "auto"`).
    ///
    /// # Errors
    /// A start or goal that is not free; no grid path for the subgoals.
    pub fn run(
        &mut self,
        map: &Arc<Map>,
        start: Point,
        goal: Point,
        optimal_length: f64,
        subgoals: Subgoals,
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
        let mut path = match subgoals {
            Subgoals::None => None,
            Subgoals::Astar {
                resolution,
                lookahead,
            } => Some((
                Carrot::new(subgoal_path(map, start, goal, resolution)?),
                lookahead,
            )),
        };
        let planning_seconds = t_plan.elapsed().as_secs_f64();
        let (od, n) = (env.observation_dim(), env.obs_dim());
        let mut obs = vec![0.0f32; n];
        let mut a = vec![0.0f32; env.action_dim()];
        let mut action = vec![0.0f64; env.action_dim()];
        let m = env.max_action();
        let mut waypoints = vec![env.position()];
        let mut decision_seconds = 0.0;
        loop {
            let t = Instant::now();
            match path.as_mut() {
                None => env.write_obs(&mut obs),
                Some((carrot, lookahead)) => {
                    let target = carrot.next(map, env.position(), *lookahead);
                    env.write_observation(&mut obs[..od]);
                    env.write_goal(env.position(), target, &mut obs[od..]);
                }
            }
            self.agent.act(&obs, false, &mut self.rng, &mut a);
            decision_seconds += t.elapsed().as_secs_f64();
            for (o, &v) in action.iter_mut().zip(&a) {
                *o = f64::from(v) * m;
            }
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
                    path_length: env.path_length(),
                    waypoints,
                    decision_seconds,
                    planning_seconds,
                });
            }
        }
    }
}

/// Extra clearance the subgoal path keeps where it can, in world units: carrots on a path
/// that grazes the grown obstacles would lead the policy into their edges.
pub const SUBGOAL_MARGIN: f64 = 0.25;

/// The grid A* path the subgoals follow: planned with [`SUBGOAL_MARGIN`] more clearance
/// than the robot's (keeping the start and goal free of it), or with the robot's own
/// clearance where the wider one finds no way.
fn subgoal_path(
    map: &Map,
    start: Point,
    goal: Point,
    resolution: f64,
) -> Result<Vec<Point>, ExperimentError> {
    let m = map.with_start_goal(start, goal)?;
    let planner = GridAstar::new(resolution);
    let mut wide = m.spec().clone();
    wide.robot_radius += SUBGOAL_MARGIN;
    if let Ok(w) = Map::new(wide) {
        if let Ok(plan) = planner.plan(&w) {
            return Ok(densify(&plan.waypoints, 0.25));
        }
    }
    let plan = planner.plan(&m).map_err(|e| {
        ExperimentError::Usage(format!(
            "{}: no grid path for the subgoals at resolution {resolution}: {e}",
            map.name()
        ))
    })?;
    Ok(densify(&plan.waypoints, 0.25))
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
