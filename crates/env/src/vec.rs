//! [`VecPathWorld`]: many PathWorld instances on one map, stepped together.
//!
//! State is kept as a struct of arrays and the collision test runs obstacle by obstacle
//! over a chunk of instances, so the inner loop is branch-free and vectorises. Each
//! instance follows exactly the rules of [`PathWorld`](crate::PathWorld) (the same
//! collision and reward functions are called), which a test checks step for step.
//! Finished instances are reset at once (auto-reset); their last position and episode
//! statistics are reported in [`VecStep`].

use std::sync::Arc;

use rlpath_map::{Map, Point, SegmentBatch};

use crate::config::EnvConfig;
use crate::error::{Error, ErrorKind};
use crate::obs::scale;
use crate::reward::RewardFn;
use crate::world::reward_fn;

/// Instances processed together in the collision loop (fits the L1 cache).
const CHUNK: usize = 256;

/// Per-instance outputs of one [`VecPathWorld::step`], preallocated and reused.
#[derive(Clone, Debug, Default)]
pub struct VecStep {
    pub reward: Vec<f64>,
    pub terminated: Vec<bool>,
    pub truncated: Vec<bool>,
    pub collided: Vec<bool>,
    /// Position after the step, before any auto-reset (the achieved goal).
    pub achieved_x: Vec<f64>,
    pub achieved_y: Vec<f64>,
    /// For instances whose episode ended in this step: its length in steps (else 0).
    pub episode_steps: Vec<u32>,
    /// For instances whose episode ended in this step: its path length (else 0).
    pub episode_path_length: Vec<f64>,
}

impl VecStep {
    /// Outputs for `n` instances.
    pub fn new(n: usize) -> Self {
        Self {
            reward: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            collided: vec![false; n],
            achieved_x: vec![0.0; n],
            achieved_y: vec![0.0; n],
            episode_steps: vec![0; n],
            episode_path_length: vec![0.0; n],
        }
    }
}

/// `n` PathWorld instances on one map with per-instance start and goal.
#[derive(Clone, Debug)]
pub struct VecPathWorld {
    map: Arc<Map>,
    config: EnvConfig,
    reward: RewardFn,
    start_x: Vec<f64>,
    start_y: Vec<f64>,
    goal_x: Vec<f64>,
    goal_y: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    steps: Vec<u32>,
    path_length: Vec<f64>,
    // scratch
    qx: Vec<f64>,
    qy: Vec<f64>,
    blocked: Vec<bool>,
    segs: SegmentBatch,
}

impl VecPathWorld {
    /// `n` instances, all starting at the map's start with the map's goal.
    pub fn new(map: Arc<Map>, config: EnvConfig, n: usize) -> Result<Self, Error> {
        config.validate()?;
        if n == 0 {
            return Err(Error::config("num_envs", "must be at least 1"));
        }
        let (s, g) = (map.start(), map.goal());
        Ok(Self {
            reward: reward_fn(&config, &map),
            map,
            config,
            start_x: vec![s.x; n],
            start_y: vec![s.y; n],
            goal_x: vec![g.x; n],
            goal_y: vec![g.y; n],
            x: vec![s.x; n],
            y: vec![s.y; n],
            steps: vec![0; n],
            path_length: vec![0.0; n],
            qx: vec![0.0; n],
            qy: vec![0.0; n],
            blocked: vec![false; n],
            segs: SegmentBatch::with_capacity(CHUNK),
        })
    }

    /// Number of instances.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Never true: a `VecPathWorld` has at least one instance.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn map(&self) -> &Arc<Map> {
        &self.map
    }

    /// Position of instance `i`.
    pub fn position(&self, i: usize) -> Point {
        Point::new(self.x[i], self.y[i])
    }

    /// Sets instance `i`'s start and goal (both must be free) and resets it.
    pub fn reset_instance_to(&mut self, i: usize, start: Point, goal: Point) -> Result<(), Error> {
        for (what, p) in [("start", start), ("goal", goal)] {
            if !(p.is_finite() && self.map.point_free(p)) {
                return Err(Error::new(ErrorKind::InvalidPosition {
                    what,
                    x: p.x,
                    y: p.y,
                }));
            }
        }
        self.start_x[i] = start.x;
        self.start_y[i] = start.y;
        self.goal_x[i] = goal.x;
        self.goal_y[i] = goal.y;
        self.reset_instance(i);
        Ok(())
    }

    fn reset_instance(&mut self, i: usize) {
        self.x[i] = self.start_x[i];
        self.y[i] = self.start_y[i];
        self.steps[i] = 0;
        self.path_length[i] = 0.0;
    }

    /// Resets every instance to its start.
    pub fn reset(&mut self) {
        for i in 0..self.len() {
            self.reset_instance(i);
        }
    }

    /// Writes every instance's input `(x, y, gx, gy)` (scaled), row-major `[n, 4]`.
    pub fn write_obs(&self, out: &mut [f32]) {
        let (w, h) = (self.map.width(), self.map.height());
        for (i, o) in out.chunks_exact_mut(4).take(self.len()).enumerate() {
            o[0] = scale(self.x[i], w);
            o[1] = scale(self.y[i], h);
            o[2] = scale(self.goal_x[i], w);
            o[3] = scale(self.goal_y[i], h);
        }
    }

    /// Steps every instance with `actions` (row-major `[n, 2]`), writing into `out`
    /// (which must have been made by `VecStep::new(self.len())`). A non-finite action
    /// anywhere is an error and no instance moves.
    pub fn step(&mut self, actions: &[f64], out: &mut VecStep) -> Result<(), Error> {
        let n = self.len();
        if actions.len() != 2 * n {
            return Err(Error::new(ErrorKind::ActionShape {
                expected: 2 * n,
                found: actions.len(),
            }));
        }
        if let Some(k) = actions.iter().position(|a| !a.is_finite()) {
            return Err(Error::new(ErrorKind::NonFiniteAction {
                instance: k / 2,
                component: k % 2,
                value: actions[k],
            }));
        }
        if out.reward.len() != n {
            *out = VecStep::new(n);
        }
        let m = self.config.max_action;
        for (i, a) in actions.chunks_exact(2).enumerate() {
            self.qx[i] = self.x[i] + a[0].clamp(-m, m);
            self.qy[i] = self.y[i] + a[1].clamp(-m, m);
        }
        let bounds = self.map.bounds();
        for lo in (0..n).step_by(CHUNK) {
            let hi = (lo + CHUNK).min(n);
            self.segs.clear();
            for i in lo..hi {
                let q = Point::new(self.qx[i], self.qy[i]);
                self.segs.push(Point::new(self.x[i], self.y[i]), q);
                self.blocked[i] = !bounds.contains_closed(q);
            }
            for g in self.map.grown_obstacles() {
                self.segs.or_hits_open_rect(g, &mut self.blocked[lo..hi]);
            }
        }
        let max_steps = self.config.max_steps;
        for i in 0..n {
            let collided = self.blocked[i];
            if !collided {
                // The same arithmetic as PathWorld: q = p + a, path length += |a|.
                let a = Point::new(actions[2 * i].clamp(-m, m), actions[2 * i + 1].clamp(-m, m));
                self.x[i] = self.qx[i];
                self.y[i] = self.qy[i];
                self.path_length[i] += a.norm();
            }
            self.steps[i] += 1;
            let pos = Point::new(self.x[i], self.y[i]);
            let goal = Point::new(self.goal_x[i], self.goal_y[i]);
            let terminated = self.reward.reached(pos, goal);
            let truncated = !terminated && self.steps[i] >= max_steps;
            out.reward[i] = self.reward.reward(pos, goal, collided);
            out.terminated[i] = terminated;
            out.truncated[i] = truncated;
            out.collided[i] = collided;
            out.achieved_x[i] = pos.x;
            out.achieved_y[i] = pos.y;
            if terminated || truncated {
                out.episode_steps[i] = self.steps[i];
                out.episode_path_length[i] = self.path_length[i];
                self.reset_instance(i);
            } else {
                out.episode_steps[i] = 0;
                out.episode_path_length[i] = 0.0;
            }
        }
        Ok(())
    }
}
