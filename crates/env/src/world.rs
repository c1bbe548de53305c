//! [`PathWorld`]: one instance of the task of PATHWORLD.md.

use std::sync::Arc;

use rlpath_map::{Map, Point};

use crate::config::{ActionClip, EnvConfig};
use crate::error::{Error, ErrorKind};
use crate::obs::{ObservationBuilder, ObservationConfig};
use crate::reward::RewardFn;
use crate::traits::{Env, GoalEnv, Step};

/// The point robot on a map: state, step, reward and episode statistics.
#[derive(Clone, Debug)]
pub struct PathWorld {
    map: Arc<Map>,
    config: EnvConfig,
    reward: RewardFn,
    obs: ObservationBuilder,
    start: Point,
    goal: Point,
    pos: Point,
    steps: u32,
    collisions: u32,
    path_length: f64,
    done: bool,
    /// The previous action in [-1, 1] (limited, over `max_action`); zeros at a reset.
    last_action: [f32; 2],
    /// Steps after which an episode is truncated (`config.max_steps`, or what `auto`
    /// gives on the current map).
    limit: u32,
    /// The scaled range readings at the previous step's position and time (for the
    /// observation's `changes`; empty without them).
    prev_readings: Vec<f32>,
    /// The positions at the episode's earlier steps (for the observation's `visits`;
    /// empty without them).
    trail: Vec<Point>,
}

impl PathWorld {
    /// A world on `map` with `config` and the default observation `(x, y, gx, gy)`.
    pub fn new(map: Arc<Map>, config: EnvConfig) -> Result<Self, Error> {
        Self::with_observation(map, config, ObservationConfig::Position)
    }

    /// A world with a chosen observation.
    pub fn with_observation(
        map: Arc<Map>,
        config: EnvConfig,
        observation: ObservationConfig,
    ) -> Result<Self, Error> {
        config.validate()?;
        let obs = ObservationBuilder::new(observation, &map)?;
        let reward = reward_fn(&config, &map);
        let (start, goal) = (map.start(), map.goal());
        let limit = config.max_steps.initial();
        Ok(Self {
            map,
            config,
            reward,
            obs,
            start,
            goal,
            pos: start,
            steps: 0,
            collisions: 0,
            path_length: 0.0,
            done: false,
            last_action: [0.0; 2],
            limit,
            prev_readings: Vec::new(),
            trail: Vec::new(),
        })
        .map(|mut w: Self| {
            w.reset();
            w
        })
    }

    /// Moves the world onto another map (training over a distribution of maps) and starts
    /// an episode from `start` towards `goal`. The observation keeps its kind; the reward
    /// takes the new map's goal tolerance.
    pub fn set_map(&mut self, map: Arc<Map>, start: Point, goal: Point) -> Result<(), Error> {
        check_free(&map, start, goal)?;
        self.obs = self.obs.for_map(&map);
        self.reward = reward_fn(&self.config, &map);
        self.map = map;
        self.start = start;
        self.goal = goal;
        self.reset();
        Ok(())
    }

    /// Sets the step limit of the next episodes (what `max_steps = "auto"` gives on a map).
    pub fn set_step_limit(&mut self, limit: u32) {
        self.limit = limit.max(1);
    }

    /// The step limit of the episodes.
    pub fn step_limit(&self) -> u32 {
        self.limit
    }

    pub fn map(&self) -> &Arc<Map> {
        &self.map
    }

    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The observation builder (pure: replay buffers scale relabelled goals with it).
    pub fn observation_builder(&self) -> &ObservationBuilder {
        &self.obs
    }

    /// Starts a new episode from `start` towards `goal` (for random starts and goals);
    /// both must be free positions of the map. Later [`Env::reset`] calls reuse them.
    pub fn reset_to(&mut self, start: Point, goal: Point) -> Result<(), Error> {
        check_free(&self.map, start, goal)?;
        self.start = start;
        self.goal = goal;
        self.reset();
        Ok(())
    }

    /// With the observation's `changes`: the readings where the robot is now, for the
    /// next observation's differences.
    fn remember_readings(&mut self) {
        if self.obs.changes().is_none() {
            return;
        }
        let n = self.obs.readings().len();
        self.prev_readings.resize(n, 0.0);
        self.obs.write_readings(
            &self.map,
            self.pos,
            f64::from(self.steps),
            &mut self.prev_readings,
        );
    }

    /// With the observation's `visits`: the sectors of the earlier positions round the
    /// robot.
    fn fill_visits(&self, obs: &mut [f32]) {
        if let Some(visits) = self.obs.visits() {
            self.obs
                .write_visits(self.pos, &self.trail, &mut obs[visits]);
        }
    }

    /// Writes each reading's change since the last step into the goal-free observation
    /// `obs` (which holds the current readings).
    fn fill_changes(&self, obs: &mut [f32]) {
        if let Some(changes) = self.obs.changes() {
            let readings = self.obs.readings();
            for (i, prev) in self.prev_readings.iter().enumerate() {
                obs[changes.start + i] = obs[readings.start + i] - prev;
            }
        }
    }

    /// The robot's position.
    pub fn position(&self) -> Point {
        self.pos
    }

    /// Steps taken in this episode.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// Blocked moves in this episode.
    pub fn collisions(&self) -> u32 {
        self.collisions
    }

    /// Sum of the lengths of the accepted moves in this episode.
    pub fn path_length(&self) -> f64 {
        self.path_length
    }

    /// Where `action` would take the robot from where it is (the action checked and
    /// clipped as a step does), whether or not that move is free.
    ///
    /// # Errors
    /// As [`Env::step`]: an action of the wrong length or not finite.
    pub fn proposed(&self, action: &[f64]) -> Result<Point, Error> {
        let a = clip_action(action, self.config.max_action, self.config.action_clip, 0)?;
        Ok(self.pos + a)
    }

    /// The episode has ended (terminated or truncated).
    pub fn is_done(&self) -> bool {
        self.done
    }
}

/// The reward function a config and a map define.
pub fn reward_fn(config: &EnvConfig, map: &Map) -> RewardFn {
    RewardFn {
        r_goal: config.r_goal,
        r_collision: config.r_collision,
        r_step: config.r_step,
        tolerance: map.goal_tolerance(),
    }
}

/// Both `start` and `goal` are finite, free positions of `map`.
pub(crate) fn check_free(map: &Map, start: Point, goal: Point) -> Result<(), Error> {
    for (what, p) in [("start", start), ("goal", goal)] {
        if !(p.is_finite() && map.point_free(p)) {
            return Err(Error::new(ErrorKind::InvalidPosition {
                what,
                x: p.x,
                y: p.y,
            }));
        }
    }
    Ok(())
}

/// Checks an action and limits it as `clip` says.
pub(crate) fn clip_action(
    action: &[f64],
    max_action: f64,
    clip: ActionClip,
    instance: usize,
) -> Result<Point, Error> {
    if action.len() != 2 {
        return Err(Error::new(ErrorKind::ActionShape {
            expected: 2,
            found: action.len(),
        }));
    }
    for (component, &value) in action.iter().enumerate() {
        if !value.is_finite() {
            return Err(Error::new(ErrorKind::NonFiniteAction {
                instance,
                component,
                value,
            }));
        }
    }
    let (x, y) = clip.apply(action[0], action[1], max_action);
    Ok(Point::new(x, y))
}

impl Env for PathWorld {
    fn obs_dim(&self) -> usize {
        self.obs.dim() + self.obs.goal_dim()
    }

    fn action_dim(&self) -> usize {
        2
    }

    fn max_action(&self) -> f64 {
        self.config.max_action
    }

    fn reset(&mut self) {
        self.pos = self.start;
        self.steps = 0;
        self.collisions = 0;
        self.path_length = 0.0;
        self.done = false;
        self.last_action = [0.0; 2];
        self.remember_readings();
        self.trail.clear();
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, Error> {
        if self.done {
            return Err(Error::new(ErrorKind::EpisodeOver));
        }
        let a = clip_action(action, self.config.max_action, self.config.action_clip, 0)?;
        self.remember_readings();
        if self.obs.visits().is_some() {
            self.trail.push(self.pos);
        }
        let q = self.pos + a;
        let collided = !self.map.segment_free(self.pos, q);
        let to = if collided { self.pos } else { q };
        // Movers: the robot's motion during the step (staying put when blocked) against
        // theirs, in continuous time. A strike ends the episode where the step began.
        let struck = self
            .map
            .struck_by_mover(self.pos, to, f64::from(self.steps));
        let moved = if collided || struck {
            self.collisions += 1;
            0.0
        } else {
            self.pos = q;
            a.norm()
        };
        self.path_length += moved;
        self.steps += 1;
        let m = self.config.max_action;
        self.last_action = [(a.x / m) as f32, (a.y / m) as f32];
        let (reward, terminated) = if struck {
            (self.reward.r_collision, true)
        } else {
            (
                self.reward.reward(self.pos, self.goal, collided),
                self.reward.reached(self.pos, self.goal),
            )
        };
        let truncated = !terminated && self.steps >= self.limit;
        self.done = terminated || truncated;
        Ok(Step {
            reward,
            terminated,
            truncated,
            collided,
            struck,
            achieved: self.pos,
            moved,
        })
    }

    fn write_obs(&self, out: &mut [f32]) {
        let n = self.obs.dim();
        self.obs.write_observation(
            &self.map,
            self.pos,
            self.last_action,
            f64::from(self.steps),
            &mut out[..n],
        );
        self.fill_changes(&mut out[..n]);
        self.fill_visits(&mut out[..n]);
        self.obs
            .write_goal(self.pos, self.goal, &mut out[n..n + self.obs.goal_dim()]);
    }
}

impl GoalEnv for PathWorld {
    fn observation_dim(&self) -> usize {
        self.obs.dim()
    }

    fn goal_dim(&self) -> usize {
        self.obs.goal_dim()
    }

    fn achieved_goal(&self) -> Point {
        self.pos
    }

    fn desired_goal(&self) -> Point {
        self.goal
    }

    fn reward_fn(&self) -> RewardFn {
        self.reward
    }

    fn write_observation(&self, out: &mut [f32]) {
        self.obs.write_observation(
            &self.map,
            self.pos,
            self.last_action,
            f64::from(self.steps),
            out,
        );
        self.fill_changes(out);
        self.fill_visits(out);
    }

    fn write_goal(&self, at: Point, goal: Point, out: &mut [f32]) {
        self.obs.write_goal(at, goal, out);
    }
}
